// Unit tests of the pure PMB kernels (no LAMMPS): micro-modulus, critical stretch (Eq 3.5),
// G_c laws (Eq 4.1), material records and the small inline helpers.
#include "peri_material.h"
#include "peri_pmb_kernels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace PeriShpb;

TEST(MicroModulus, ThreeDimensionalFromBulkModulus)
{
  // c = 18 k / (pi delta^4), k = E / (3 (1 - 2 nu)), nu = 1/4
  const double E = 500e9, delta = 1.5e-4;
  const double k = E / (3.0 * (1.0 - 0.5));
  EXPECT_DOUBLE_EQ(micro_modulus_3d(E, delta), 18.0 * k / (PI * std::pow(delta, 4)));
}

TEST(MicroModulus, PlaneStressScalesWithThickness)
{
  const double E = 70e9, delta = 3e-3;
  EXPECT_NEAR(micro_modulus_2d(E, delta, 1e-3) / micro_modulus_2d(E, delta, 2e-3), 2.0, 1e-14);
  EXPECT_DOUBLE_EQ(micro_modulus_2d(E, delta, 1e-3), 9.0 * E / (PI * 1e-3 * std::pow(delta, 3)));
}

TEST(MicroModulus, YoungsModulusOfMicroModulusInvertsBothForms)
{
  const double E = 500e9, delta = 1.5e-3, h = 5e-3;
  EXPECT_NEAR(youngs_modulus_of_micro_modulus(micro_modulus_3d(E, delta), delta, 3, 0.0) / E, 1.0,
              1e-14);
  EXPECT_NEAR(youngs_modulus_of_micro_modulus(micro_modulus_2d(E, delta, h), delta, 2, h) / E, 1.0,
              1e-14);
}

TEST(MicroModulus, RejectsNonPositiveInput)
{
  EXPECT_THROW(micro_modulus_3d(-1.0, 1e-3), std::invalid_argument);
  EXPECT_THROW(micro_modulus_3d(1e9, 0.0), std::invalid_argument);
  EXPECT_THROW(micro_modulus_2d(1e9, 1e-3, 0.0), std::invalid_argument);
}

TEST(CriticalStretch, InvertsEq35)
{
  const double E = 500e9, delta = 1.5e-4, gc = 43.80;
  const double c = micro_modulus_3d(E, delta);
  const double s0 = critical_stretch_3d(gc, c, delta);
  // Eq 3.5: G_c = pi c s0^2 delta^5 / 10
  EXPECT_NEAR(PI * c * s0 * s0 * std::pow(delta, 5) / 10.0, gc, 1e-12 * gc);
  // s0 = sqrt(5 G_c / (6 E delta)) for the 3D micro-modulus
  EXPECT_NEAR(s0, std::sqrt(5.0 * gc / (6.0 * E * delta)), 1e-12 * s0);
  EXPECT_NEAR(critical_stretch_sq_per_gc(3, c, delta, 0.0) * gc, s0 * s0, 1e-12 * s0 * s0);
}

TEST(CriticalStretch, PlaneStressMatchesBobaruForm)
{
  // s0 = sqrt(4 pi G_c / (9 E delta)) for c = 9E/(pi h delta^3)
  const double E = 72e9, delta = 1e-3, h = 2e-3, gc = 135.0;
  const double c = micro_modulus_2d(E, delta, h);
  EXPECT_NEAR(critical_stretch_2d(gc, c, delta, h), std::sqrt(4.0 * PI * gc / (9.0 * E * delta)),
              1e-12);
}

TEST(FractureToughness, PaperValue)
{
  // 4.68 MPa m^0.5 and 500 GPa give the paper's 43.80 J/m^2 only without (1 - nu^2)
  EXPECT_NEAR(gc_from_fracture_toughness(4.68e6, 500e9, 0.25, false), 43.80, 0.01);
  EXPECT_LT(gc_from_fracture_toughness(4.68e6, 500e9, 0.25, true), 43.80 * 0.95);
}

TEST(GcLaw, LinearEq41At1348)
{
  const GcLaw law = GcLaw::create("linear", {27.13, 43.80});
  EXPECT_NEAR(law(13.48), 409.5, 0.05);
  EXPECT_NEAR(law(13.48), 27.13 * 13.48 + 43.80, 1e-12);
  EXPECT_DOUBLE_EQ(law(0.0), 43.80);
  EXPECT_DOUBLE_EQ(law(-13.48), law(13.48));    // a magnitude
}

TEST(GcLaw, PowerAndConstant)
{
  const GcLaw p = GcLaw::create("power", {40.0, 10.0, 0.5});
  EXPECT_DOUBLE_EQ(p(0.0), 40.0);
  EXPECT_NEAR(p(40.0), 40.0 * (1.0 + 2.0), 1e-12);
  EXPECT_DOUBLE_EQ(GcLaw::create("constant", {12.5})(1e6), 12.5);
  EXPECT_FALSE(GcLaw().defined());
  EXPECT_DOUBLE_EQ(GcLaw()(3.0), 0.0);
}

TEST(GcLaw, ParseAndErrors)
{
  EXPECT_NEAR(GcLaw::parse({"linear", "27.13", "43.80"})(1.0), 70.93, 1e-12);
  EXPECT_THROW(GcLaw::parse({"constant", "-4"}), std::invalid_argument);
  EXPECT_THROW(GcLaw::parse({"linear", "1"}), std::invalid_argument);
  EXPECT_THROW(GcLaw::parse({"exponential", "1", "2"}), std::invalid_argument);
  EXPECT_THROW(GcLaw::parse({"power", "1", "0", "1"}), std::invalid_argument);
  EXPECT_THROW(GcLaw::parse({"constant", "abc"}), std::invalid_argument);
  EXPECT_THROW(GcLaw::create("linear", {-1.0, 43.8}), std::invalid_argument);
  EXPECT_THROW(GcLaw::create("linear", {1.0}), std::invalid_argument);
  try {
    GcLaw::parse({"exponential"});
    FAIL() << "no exception";
  } catch (std::invalid_argument &e) {
    // names the unknown law and the known ones with their arguments
    const std::string what = e.what();
    EXPECT_NE(what.find("exponential"), std::string::npos);
    EXPECT_NE(what.find("linear a b"), std::string::npos);
  }
}

TEST(GcLaw, RegistryNamesEveryLawWithItsWordCount)
{
  const std::vector<std::string> names = GcLaw::names();
  ASSERT_EQ(names.size(), 3u);
  EXPECT_EQ(GcLaw::nwords("constant"), 2);
  EXPECT_EQ(GcLaw::nwords("linear"), 3);
  EXPECT_EQ(GcLaw::nwords("power"), 4);
  EXPECT_EQ(GcLaw::nwords("exponential"), -1);
  for (const auto &n : names) EXPECT_GT(GcLaw::nwords(n), 1) << n;
}

// what a restart file records (name and coefficients) makes the same law again
TEST(GcLaw, NameAndCoefficientsRoundTrip)
{
  const GcLaw law = GcLaw::create("power", {43.8, 20.0, 1.5});
  EXPECT_EQ(law.name(), "power");
  const GcLaw back = GcLaw::create(law.name(), law.coefficients());
  EXPECT_DOUBLE_EQ(back(33.0), law(33.0));
  EXPECT_EQ(back.describe(), law.describe());
}

TEST(Material, ParsesLineAndDefaults)
{
  const PeriMaterial m = parse_material({"ZrB2-SiC", "density", "4750", "youngs", "500e9", "kic",
                                         "4.68e6", "gc", "linear", "27.13", "43.80"});
  EXPECT_EQ(m.name, "ZrB2-SiC");
  EXPECT_DOUBLE_EQ(m.density, 4750.0);
  EXPECT_DOUBLE_EQ(m.youngs, 500e9);
  EXPECT_NEAR(m.gc_law(13.48), 409.5, 0.05);
  // no gc law: G_c = K_IC^2 / E
  const PeriMaterial k = parse_material({"X", "youngs", "500e9", "kic", "4.68e6"});
  EXPECT_NEAR(k.gc_law(100.0), 43.80, 0.01);
}

TEST(Material, Errors)
{
  EXPECT_THROW(parse_material({"X", "youngs"}), std::invalid_argument);
  EXPECT_THROW(parse_material({"X", "youngs", "-5"}), std::invalid_argument);
  EXPECT_THROW(parse_material({"X", "kic", "4e6"}), std::invalid_argument);       // no E
  EXPECT_THROW(parse_material({"X", "youngs", "1e9"}), std::invalid_argument);    // no G_c
  EXPECT_THROW(parse_material({"X", "youngs", "1e9", "colour", "red"}), std::invalid_argument);
  EXPECT_THROW(parse_material({"X", "youngs", "1e9", "gc", "linear", "1"}), std::invalid_argument);
}

// the bond loop's kinematics (peri_bond_kernel.h calls these with SIMD vectors; here with
// doubles, test_peri_bond_table.cpp with vectors)
TEST(Kinematics, StretchWithoutDivision)
{
  // s = r (1/r0 - 1/r) is r/r0 - 1
  for (double r : {0.98e-3, 1.0e-3, 1.0007e-3, 1.3e-3}) {
    const double r0 = 1e-3, rsq = r * r;
    const double s = stretch_from(1.0 / r0 - 1.0 / r, rsq, 1.0 / r);
    EXPECT_NEAR(s, r / r0 - 1.0, 1e-15) << r;
  }
  EXPECT_DOUBLE_EQ(squared_length(3.0, 4.0, 12.0), 169.0);
}

TEST(Kinematics, StretchRate)
{
  // bond along x stretching at 2 m/s over r0 = 1 mm: ds/dt = 2000 1/s
  EXPECT_NEAR(stretch_rate(1e-3, 0.0, 0.0, 2.0, 0.0, 0.0, 1e3, 1e3), 2000.0, 1e-9);
  // transverse motion does not stretch to first order
  EXPECT_DOUBLE_EQ(stretch_rate(1e-3, 0.0, 0.0, 0.0, 5.0, 0.0, 1e3, 1e3), 0.0);
  // (xi . dv) / (r r0) for a bond out of the axes
  const double dx = 3e-4, dy = -4e-4, dz = 12e-4, r = 13e-4, r0 = 12.9e-4;
  EXPECT_NEAR(stretch_rate(dx, dy, dz, 1.0, 2.0, -0.5, 1.0 / r, 1.0 / r0),
              (dx * 1.0 + dy * 2.0 - dz * 0.5) / (r * r0), 1e-9);
}

TEST(Kinematics, BondEnergyIsHalfCSquaredStretchLength)
{
  EXPECT_DOUBLE_EQ(pmb_bond_energy(2.0, 0.01, 3.0), 0.5 * 2.0 * 1e-4 * 3.0);
}

TEST(Kinematics, SmoothingIsExactExponential)
{
  // a step input of 1 seen for time t through tau gives 1 - exp(-t/tau), whatever dt is
  double coarse = 0.0, fine = 0.0;
  for (int n = 0; n < 10; n++) coarse = smooth_rate(coarse, 1.0, 0.1, 0.5);
  for (int n = 0; n < 1000; n++) fine = smooth_rate(fine, 1.0, 0.001, 0.5);
  EXPECT_NEAR(coarse, 1.0 - std::exp(-2.0), 1e-14);
  EXPECT_NEAR(fine, 1.0 - std::exp(-2.0), 1e-12);
  EXPECT_DOUBLE_EQ(smooth_rate(3.0, 7.0, 0.1, 0.0), 7.0);
}

TEST(Contact, DistanceAndForce)
{
  EXPECT_DOUBLE_EQ(contact_distance(1.0, 1.35, 0.5), 0.675);
  EXPECT_DOUBLE_EQ(contact_distance(0.5, 1.35, 1.0), 0.45);
  EXPECT_LT(contact_force(1.0, 1.0, 0.4, 0.45), 0.0);
}

TEST(HorizonScale, LinearRampAtTheHorizon)
{
  const double lc = 1.0, delta = 3.0;
  EXPECT_DOUBLE_EQ(lammps_horizon_volume_scale(2.0, delta, lc), 1.0);
  EXPECT_NEAR(lammps_horizon_volume_scale(3.0, delta, lc), 0.5, 1e-15);
  EXPECT_NEAR(lammps_horizon_volume_scale(2.5, delta, lc), 1.0, 1e-15);
  EXPECT_NEAR(lammps_horizon_volume_scale(3.5, delta, lc), 0.0, 1e-15);
}
