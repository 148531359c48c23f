// Contact laws, the implicit contact solve and the sampled disc surface (no LAMMPS).
#include "shpb_contact_law.h"
#include "shpb_specimen_surface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace PeriShpb;

namespace {

ContactSetting paper_setting()
{
  ContactSetting s;
  s.bar_youngs = 190e9;
  s.bar_poisson = 0.3;
  s.specimen_youngs = 500e9;
  s.specimen_poisson = 0.25;
  s.surface_radius = 0.005;
  s.spacing = 4e-4;
  s.density = 4750.0;
  s.time_step = 2e-8;
  return s;
}

}    // namespace

TEST(ContactLaw, ContactModulusOfSteelOnZrB2SiC)
{
  const double expected = 1.0 / ((1.0 - 0.09) / 190e9 + (1.0 - 0.0625) / 500e9);
  EXPECT_NEAR(contact_modulus(190e9, 0.3, 500e9, 0.25), expected, 1e-6 * expected);
  EXPECT_NEAR(expected, 150.05e9, 0.01e9);    // the E* of about 150 GPa
  EXPECT_THROW(contact_modulus(0.0, 0.3, 500e9, 0.25), std::invalid_argument);
  EXPECT_THROW(contact_modulus(190e9, 0.5, 500e9, 0.25), std::invalid_argument);
}

TEST(ContactLaw, RegistryNamesArgumentsAndErrors)
{
  const auto names = contact_law_names();
  ASSERT_EQ(names.size(), 4u);
  EXPECT_EQ(names[0], "penalty");
  EXPECT_EQ(contact_law_argument_count("penalty"), 1);
  EXPECT_EQ(contact_law_argument_count("foundation"), 1);
  EXPECT_EQ(contact_law_argument_count("hertz"), 0);
  EXPECT_EQ(contact_law_argument_count("hertz/interface"), 1);
  try {
    contact_law_argument_count("glue");
    FAIL() << "an unknown law must throw";
  } catch (std::invalid_argument &e) {
    EXPECT_NE(std::string(e.what()).find("known: penalty, foundation, hertz, hertz/interface"),
              std::string::npos);
  }
  const ContactSetting s = paper_setting();
  EXPECT_THROW(create_contact_law("hertz", {1.0}, s), std::invalid_argument);
  EXPECT_THROW(create_contact_law("penalty", {}, s), std::invalid_argument);
  EXPECT_THROW(create_contact_law("penalty", {-1.0}, s), std::invalid_argument);
  EXPECT_THROW(create_contact_law("foundation", {0.0}, s), std::invalid_argument);
  EXPECT_THROW(create_contact_law("foundation", {NAN}, s), std::invalid_argument);
  ContactSetting no_specimen = s;
  no_specimen.specimen_youngs = 0.0;
  EXPECT_THROW(create_contact_law("hertz", {}, no_specimen), std::invalid_argument);
  ContactSetting no_surface = s;
  no_surface.surface_radius = 0.0;
  EXPECT_THROW(create_contact_law("hertz", {}, no_surface), std::invalid_argument);
  EXPECT_THROW(create_contact_law("hertz/interface", {1e14}, no_surface), std::invalid_argument);
  EXPECT_THROW(create_contact_law("hertz/interface", {1e14}, no_specimen), std::invalid_argument);
  EXPECT_THROW(create_contact_law("hertz/interface", {0.0}, s), std::invalid_argument);
  EXPECT_THROW(create_contact_law("hertz/interface", {INFINITY}, s), std::invalid_argument);
}

TEST(ContactLaw, PenaltyAutomaticStiffnessAndSupport)
{
  const ContactSetting s = paper_setting();
  auto law = create_contact_law("penalty", {0.0}, s);
  EXPECT_EQ(law->support(), ContactSupport::ParticleCentres);
  EXPECT_DOUBLE_EQ(law->coefficients()[0], 0.1 * 4750.0 / (2e-8 * 2e-8));
  EXPECT_EQ(create_contact_law("hertz", {}, s)->support(), ContactSupport::TrueSurface);
  EXPECT_EQ(create_contact_law("foundation", {1e14}, s)->support(), ContactSupport::TrueSurface);
}

// traction = d energy / dg and stiffness = d traction / dg for every law, across the ramp
TEST(ContactLaw, TractionStiffnessEnergyConsistent)
{
  const ContactSetting s = paper_setting();
  for (const std::string name : {"penalty", "foundation", "hertz", "hertz/interface"}) {
    auto law = create_contact_law(
        name, name == "hertz" ? std::vector<double>{} : std::vector<double>{3e14}, s);
    EXPECT_EQ(law->traction(-1e-6), 0.0) << name;
    EXPECT_EQ(law->energy(0.0), 0.0) << name;
    for (double g : {1e-8, 2e-7, 3.9e-7, 4.1e-7, 1e-6, 3e-5}) {
      const double h = 1e-4 * g;
      const double dw = (law->energy(g + h) - law->energy(g - h)) / (2 * h);
      const double dq = (law->traction(g + h) - law->traction(g - h)) / (2 * h);
      EXPECT_NEAR(dw, law->traction(g), 1e-6 * law->traction(g)) << name << " g " << g;
      EXPECT_NEAR(dq, law->stiffness(g), 1e-5 * law->stiffness(g)) << name << " g " << g;
    }
  }
}

TEST(ContactLaw, HertzRampIsContinuousAndFinite)
{
  const ContactSetting s = paper_setting();
  auto law = create_contact_law("hertz", {}, s);
  const double ramp = 1e-3 * s.spacing, modulus = law->coefficients()[0];
  EXPECT_DOUBLE_EQ(law->coefficients()[2], ramp);
  const double c = modulus / std::sqrt(2.0 * s.surface_radius);
  EXPECT_NEAR(law->traction(ramp * (1 - 1e-12)), c * std::sqrt(ramp), 1e-9 * c * std::sqrt(ramp));
  EXPECT_NEAR(law->stiffness(ramp * (1 - 1e-12)), 0.5 * c / std::sqrt(ramp),
              1e-6 * c / std::sqrt(ramp));
  EXPECT_NEAR(law->stiffness(1e-300), 1.5 * c / std::sqrt(ramp), 1e-9 * c / std::sqrt(ramp));
  EXPECT_NEAR(law->traction(4e-5), c * std::sqrt(4e-5), 1e-12 * c);
}

// A cylinder of radius R pressed by a flat to an approach g0: the law's pressure over the
// profile g(x) = g0 - x^2/(2R) is Hertz's (load, half-width and second moment)
TEST(ContactLaw, HertzLineContactClosedForm)
{
  ContactSetting s = paper_setting();
  s.ramp = 1e-12;    // ramp negligible against g0
  auto law = create_contact_law("hertz", {}, s);
  const double R = s.surface_radius, modulus = law->coefficients()[0], g0 = 3e-5;
  const double a = std::sqrt(2.0 * R * g0);
  const int n = 200000;
  double load = 0.0, moment = 0.0;
  for (int k = 0; k < n; k++) {
    const double x = -1.5 * a + (k + 0.5) * 3.0 * a / n, dx = 3.0 * a / n;
    const double p = law->traction(g0 - x * x / (2.0 * R));
    load += p * dx;
    moment += p * x * x * dx;
  }
  EXPECT_NEAR(load, 3.14159265358979 * modulus * a * a / (4.0 * R), 1e-4 * load);
  // Hertz's half-width from the load: a = sqrt(4 P' R / (pi E*))
  EXPECT_NEAR(std::sqrt(4.0 * load * R / (3.14159265358979 * modulus)), a, 1e-4 * a);
  // an elliptical pressure has <x^2> = a^2 / 4
  EXPECT_NEAR(2.0 * std::sqrt(moment / load), a, 1e-3 * a);
}

// Hertz in series with an interface: the two compliances add (g = p/K + 2R p^2/E*^2), the
// stiffness at first contact is K, and the law tends to Hertz (stiff K) and to a foundation
// of stiffness K (soft K)
TEST(ContactLaw, HertzInterfaceSeriesAndLimits)
{
  ContactSetting s = paper_setting();
  s.ramp = 1e-12;
  auto hertz = create_contact_law("hertz", {}, s);
  const double modulus = hertz->coefficients()[0], R = s.surface_radius;
  for (double k : {1e12, 3e14, 1e17}) {
    auto law = create_contact_law("hertz/interface", {k}, s);
    EXPECT_EQ(law->support(), ContactSupport::TrueSurface);
    EXPECT_DOUBLE_EQ(law->stiffness(1e-300), k);
    for (double g : {1e-9, 1e-7, 1e-5}) {
      const double p = law->traction(g);
      EXPECT_NEAR(p / k + 2.0 * R * p * p / (modulus * modulus), g, 1e-12 * g) << k << " " << g;
      EXPECT_LT(p, hertz->traction(g));
      EXPECT_LT(p, k * g);
    }
  }
  auto stiff = create_contact_law("hertz/interface", {1e22}, s);
  EXPECT_NEAR(stiff->traction(2e-5), hertz->traction(2e-5), 1e-4 * hertz->traction(2e-5));
  auto soft = create_contact_law("hertz/interface", {1e9}, s);
  EXPECT_NEAR(soft->traction(2e-5), 1e9 * 2e-5, 1e-4 * 1e9 * 2e-5);
}

TEST(ContactSolve, PenaltyClosedFormAndLimits)
{
  const ContactSetting s = paper_setting();
  auto law = create_contact_law("penalty", {1e18}, s);
  const std::vector<double> measure = {1e-10, 2e-10, 1e-10, 3e-10};
  const std::vector<double> gap = {4e-6, 1e-6, -2e-6, 2.5e-6};
  EXPECT_EQ(solve_contact_force(*law, measure, {-1e-6, -2e-6, -1e-9, 0.0}, 1e-9, 10.0), 0.0);
  // no compliance: the force at the given penetrations
  const double f0 = 1e18 * (1e-10 * 4e-6 + 2e-10 * 1e-6 + 3e-10 * 2.5e-6);
  EXPECT_NEAR(solve_contact_force(*law, measure, gap, 0.0, 0.0), f0, 1e-12 * f0);
  // with compliance c the active set is found and F = k (sum V g) / (1 + k c sum V) on it
  const double c = 2e-9;
  const double force = solve_contact_force(*law, measure, gap, c, 0.0);
  double sum = 0.0, expected_active = 0.0, sum_v = 0.0;
  for (size_t i = 0; i < gap.size(); i++) {
    const double g = gap[i] - c * force;
    if (g > 0.0) {
      sum += measure[i] * law->traction(g);
      sum_v += measure[i];
      expected_active += measure[i] * gap[i];
    }
  }
  EXPECT_NEAR(force, sum, 1e-12 * force);
  EXPECT_NEAR(force, 1e18 * expected_active / (1.0 + 1e18 * c * sum_v), 1e-12 * force);
  EXPECT_LT(force, f0);
  EXPECT_THROW(solve_contact_force(*law, measure, {1.0}, c, 0.0), std::invalid_argument);
  EXPECT_THROW(solve_contact_force(*law, measure, gap, -1.0, 0.0), std::invalid_argument);
}

TEST(ContactSolve, HertzResidualAtRoundOffWhateverTheGuess)
{
  const ContactSetting s = paper_setting();
  auto law = create_contact_law("hertz", {}, s);
  std::vector<double> measure, gap;
  for (int k = 0; k < 400; k++) {
    const double x = -1e-3 + k * 5e-6;
    measure.push_back(5e-6 * 1e-4);
    gap.push_back(4e-5 - x * x / (2.0 * s.surface_radius));
  }
  const double compliance = 0.5e-8 / 2.0e4;    // dt / (2 Z) of a steel bar, order of magnitude
  double reference = -1.0;
  for (double guess : {0.0, 1.0, 1e4, 1e9}) {
    const double force = solve_contact_force(*law, measure, gap, compliance, guess);
    double sum = 0.0;
    for (size_t i = 0; i < gap.size(); i++)
      sum += measure[i] * law->traction(gap[i] - compliance * force);
    EXPECT_NEAR(force, sum, 1e-12 * force) << "guess " << guess;
    if (reference < 0.0) reference = force;
    EXPECT_NEAR(force, reference, 1e-12 * reference);
  }
}

TEST(DiscSurface, ArcSamplesLieOnTheCircleAndTileTheProjectedArea)
{
  // the paper's disc as the decks make it: region cylinder z 0 0 0.005 0 0.005
  const DiscSurface disc(2, 0.0, 0.0, 0.005, 0.0, 0.005);
  const double sector = 30.0 * 3.14159265358979 / 180.0;
  for (int side : {1, -1}) {
    const auto samples = disc.facing(1, side, sector, 1e-4);
    double area = 0.0;
    for (const auto &s : samples) {
      EXPECT_NEAR(std::hypot(s.position[0], s.position[1]), 0.005, 1e-15);
      EXPECT_LT(side * s.position[1], 0.0);    // on the bar's side of the disc
      EXPECT_GT(s.position[2], 0.0);
      EXPECT_LT(s.position[2], 0.005);
      EXPECT_DOUBLE_EQ(s.transverse, s.position[0]);
      area += s.area;
    }
    EXPECT_NEAR(area, 2.0 * 0.005 * std::sin(sector) * 0.005, 1e-18);
    EXPECT_DOUBLE_EQ(disc.pole(1, side), -side * 0.005);
  }
}

// The spacing the fix passes comes from a sum over the particles, whose last bits depend on
// the number of ranks: the samples must not. 5 mm is 50 pieces of 0.1 mm whichever side of
// 1e-4 the spacing's round-off falls (a plain ceil made it 51 on two ranks).
TEST(DiscSurface, SampleCountsDoNotDependOnTheSpacingsLastBits)
{
  const DiscSurface disc(2, 0.0, 0.0, 0.005, 0.0, 0.005);
  const double sector = 30.0 * 3.14159265358979 / 180.0;
  const size_t exact = disc.facing(1, 1, sector, 1e-4).size();
  EXPECT_EQ(exact % 50, 0u);    // whole rows of 50 points through the thickness
  for (double ulps : {-4.0, -1.0, 1.0, 4.0}) {
    const double h = 1e-4 * (1.0 + ulps * 2.2e-16);
    EXPECT_EQ(disc.facing(1, 1, sector, h).size(), exact) << ulps;
  }
  // a real change of the spacing still changes the sampling
  EXPECT_GT(disc.facing(1, 1, sector, 0.99e-4).size(), exact);
}

TEST(DiscSurface, FlatsAndAxisConventions)
{
  // axis y: c1 c2 are x and z; loading along z
  const double alpha2 = 20.0 * 3.14159265358979 / 180.0;    // 2 alpha = 20 degrees
  const DiscSurface disc(1, 1.0, 2.0, 0.01, -0.5, 0.5, alpha2);
  const auto samples = disc.facing(2, 1, 0.6, 5e-4);
  double flat_area = 0.0, area = 0.0;
  for (const auto &s : samples) {
    area += s.area;
    if (std::fabs(s.transverse) < 0.01 * std::sin(0.5 * alpha2)) {
      EXPECT_NEAR(s.position[2], 2.0 - 0.01 * std::cos(0.5 * alpha2), 1e-15);
      flat_area += s.area;
    }
  }
  EXPECT_NEAR(flat_area, 2.0 * 0.01 * std::sin(0.5 * alpha2) * 1.0, 1e-15);
  EXPECT_NEAR(area, 2.0 * 0.01 * std::sin(0.6) * 1.0, 1e-12 * area);
  EXPECT_DOUBLE_EQ(disc.pole(2, 1), 2.0 - 0.01 * std::cos(0.5 * alpha2));
  EXPECT_THROW(disc.facing(1, 1, 0.5, 1e-4), std::invalid_argument);    // along the axis
  EXPECT_THROW(disc.facing(2, 1, 0.1, 1e-4), std::invalid_argument);    // sector inside the flat
  EXPECT_THROW(disc.facing(2, 0, 0.5, 1e-4), std::invalid_argument);
  EXPECT_THROW(DiscSurface(3, 0, 0, 1, 0, 1), std::invalid_argument);
  EXPECT_THROW(DiscSurface(2, 0, 0, -1, 0, 1), std::invalid_argument);
  EXPECT_THROW(DiscSurface(2, 0, 0, 1, 1, 0), std::invalid_argument);
}

TEST(DiscSurface, SpreadWeightIsASmoothCompactKernel)
{
  EXPECT_DOUBLE_EQ(spread_weight(0.0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(spread_weight(1.0, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(spread_weight(2.0, 1.0), 0.0);
  double previous = 1.0;
  for (int k = 1; k < 100; k++) {
    const double w = spread_weight(0.01 * k, 1.0);
    EXPECT_LT(w, previous);
    previous = w;
  }
  // C2 at the support: value and slope vanish
  EXPECT_LT(spread_weight(0.999, 1.0), 1e-10);
}

// An owner of contact points carries its intact share, and nothing once it has moved further
// than `departed` across the loading axis, whatever bonds it keeps
TEST(DiscSurface, CarriedShareFadesWithDamageAndEndsOnEjection)
{
  const double spacing = 3e-4;
  EXPECT_DOUBLE_EQ(carried_share(1.0, 0.0, spacing), 1.0);
  EXPECT_DOUBLE_EQ(carried_share(0.25, 0.0, spacing), 0.25);
  EXPECT_DOUBLE_EQ(carried_share(0.0, 0.0, spacing), 0.0);
  // round-off of a damage just outside [0, 1] stays a share
  EXPECT_DOUBLE_EQ(carried_share(1.0 + 1e-16, 0.0, spacing), 1.0);
  EXPECT_DOUBLE_EQ(carried_share(-1e-16, 0.0, spacing), 0.0);
  // elastic movement of the loaded surface (micrometres) keeps it; a spacing ends it
  EXPECT_DOUBLE_EQ(carried_share(0.8, 1e-6 * 1e-6, spacing), 0.8);
  EXPECT_DOUBLE_EQ(carried_share(0.8, 0.99 * spacing * spacing, spacing), 0.8);
  EXPECT_DOUBLE_EQ(carried_share(0.8, 1.01 * spacing * spacing, spacing), 0.0);
  EXPECT_DOUBLE_EQ(carried_share(1.0, 1e6, INFINITY), 1.0);
}
