// Unit tests of the bond-family kernels (no LAMMPS): Gauss-Legendre partial-volume weights
// against an accurate reference fraction, their lattice sums, and the Madenci-Oterkus surface
// correction on a simple-cubic block.
#include "peri_pmb_kernels.h"
#include "peri_quadrature.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

using namespace PeriShpb;

namespace {

double norm3(const double *v)
{
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

double relative_error(double value, double exact)
{
  return (value - exact) / exact;
}

// Deterministic scatter of offsets over and around the horizon shell (no RNG state to seed).
std::vector<std::vector<double>> sample_offsets(double horizon, int dimension)
{
  std::vector<std::vector<double>> out;
  for (int m = 0; m < 400; m++) {
    const double t = 0.6180339887498949 * m - std::floor(0.6180339887498949 * m);
    const double u = 0.7548776662466927 * m - std::floor(0.7548776662466927 * m);
    const double v = 0.5698402909980532 * m - std::floor(0.5698402909980532 * m);
    const double r = (horizon + 1.0) * t;
    const double polar = std::acos(1.0 - 2.0 * u), azimuth = 2.0 * PI * v;
    if (dimension == 2)
      out.push_back({r * std::cos(azimuth), r * std::sin(azimuth), 0.0});
    else
      out.push_back({r * std::sin(polar) * std::cos(azimuth),
                     r * std::sin(polar) * std::sin(azimuth), r * std::cos(polar)});
  }
  return out;
}

// Bond family of one point in the flat layout the energy kernels take.
struct Family {
  std::vector<double> bond_vectors, volumes, weights;
  std::vector<int> partners;    // block index of each partner (block families only)
  int size() const { return static_cast<int>(weights.size()); }
  void add(const double *xi, double volume, double weight, int partner)
  {
    bond_vectors.insert(bond_vectors.end(), xi, xi + 3);
    volumes.push_back(volume);
    weights.push_back(weight);
    partners.push_back(partner);
  }
};

// Which lattice offsets a point keeps: all (bulk), x >= 0 (on the face of a half space), or
// all components >= 0 (at the corner of an octant).
bool whole_space(const int *)
{
  return true;
}
bool half_space(const int *offset)
{
  return offset[0] >= 0;
}
bool octant(const int *offset)
{
  return offset[0] >= 0 && offset[1] >= 0 && offset[2] >= 0;
}

// Family of a point of the lattice whose partners are restricted to offsets passing `keep`.
Family lattice_family(double horizon, double spacing, int points_per_axis,
                      bool (*keep)(const int *))
{
  Family family;
  const double volume = spacing * spacing * spacing;
  for (const LatticePartner &p : lattice_partners(horizon, spacing, points_per_axis, 3))
    if (keep(p.offset)) family.add(p.xi, volume, p.weight, -1);
  return family;
}

// Simple-cubic block of edge x edge x edge points; each point's family is the lattice family
// clipped to the block.
struct LatticeBlock {
  int edge;
  std::vector<Family> families;
  int index(int i, int j, int k) const { return (i * edge + j) * edge + k; }
};

LatticeBlock make_block(int edge, double horizon, double spacing, int points_per_axis)
{
  LatticeBlock block;
  block.edge = edge;
  block.families.resize(edge * edge * edge);
  const std::vector<LatticePartner> offsets =
      lattice_partners(horizon, spacing, points_per_axis, 3);
  const double volume = spacing * spacing * spacing;
  for (int i = 0; i < edge; i++)
    for (int j = 0; j < edge; j++)
      for (int k = 0; k < edge; k++) {
        Family &family = block.families[block.index(i, j, k)];
        for (const LatticePartner &p : offsets) {
          const int a = i + p.offset[0], b = j + p.offset[1], c = k + p.offset[2];
          if (a < 0 || b < 0 || c < 0 || a >= edge || b >= edge || c >= edge) continue;
          family.add(p.xi, volume, p.weight, block.index(a, b, c));
        }
      }
  return block;
}

double uncorrected_energy(const Family &f, double micro_modulus, const double *strain)
{
  return pd_strain_energy_density(f.size(), f.bond_vectors.data(), f.volumes.data(),
                                  f.weights.data(), micro_modulus, strain);
}

}    // namespace

/* ----------------------------------------------------------------------
   Gauss-Legendre rule
------------------------------------------------------------------------- */

TEST(GaussLegendre, IntegratesPolynomialsUpToDegreeTwoNMinusOne)
{
  for (int n = 1; n <= 16; n++) {
    const GaussLegendreRule rule = gauss_legendre_rule(n);
    ASSERT_EQ(rule.nodes.size(), static_cast<size_t>(n));
    for (int degree = 0; degree < 2 * n; degree++) {
      double sum = 0.0;
      for (int i = 0; i < n; i++) sum += rule.weights[i] * std::pow(rule.nodes[i], degree);
      const double exact = degree % 2 ? 0.0 : 2.0 / (degree + 1);
      EXPECT_NEAR(sum, exact, 1e-13) << "n = " << n << ", degree " << degree;
    }
    for (int i = 0; i < n; i++) EXPECT_EQ(rule.nodes[i], -rule.nodes[n - 1 - i]);
  }
  EXPECT_THROW(gauss_legendre_rule(0), std::invalid_argument);
}

/* ----------------------------------------------------------------------
   Partial-volume weights
------------------------------------------------------------------------- */

TEST(PartialVolume, WeightsLieInUnitInterval)
{
  const double h = 1.0, delta = 3.015;
  for (int dimension : {2, 3})
    for (int n : {1, 2, 3, 4, 6, 8}) {
      const PartialVolumeQuadrature rule(n, dimension);
      for (const auto &xi : sample_offsets(delta, dimension)) {
        const double w = rule.weight(xi.data(), delta, h);
        EXPECT_GE(w, 0.0);
        EXPECT_LE(w, 1.0);
        const double f = partial_volume_fraction_reference(xi.data(), delta, h, dimension);
        EXPECT_GE(f, 0.0);
        EXPECT_LE(f, 1.0);
      }
    }
}

TEST(PartialVolume, OnePointRuleIsAllInOrOutCount)
{
  const double h = 1.0, delta = 3.0;
  for (int dimension : {2, 3}) {
    for (const auto &xi : sample_offsets(delta, dimension)) {
      const double expected = norm3(xi.data()) <= delta ? 1.0 : 0.0;
      EXPECT_EQ(partial_volume_weight(xi.data(), delta, h, 1, dimension), expected);
    }
    // a partner exactly on the horizon counts, as |xi| <= delta does
    const double on_horizon[3] = {3.0, 0.0, 0.0};
    EXPECT_EQ(partial_volume_weight(on_horizon, delta, h, 1, dimension), 1.0);
  }
}

TEST(PartialVolume, WhollyInsideIsOneAndWhollyOutsideIsZero)
{
  const double h = 1.0, delta = 3.0;
  const double inside[3] = {1.0, 1.0, 1.0};        // farthest corner |1.5 (1,1,1)| = 2.60
  const double far_3d[3] = {3.0, 2.0, 2.0};        // nearest corner |(2.5, 1.5, 1.5)| = 3.28
  const double grazing_2d[3] = {3.0, 2.0, 0.0};    // nearest corner |(2.5, 1.5)| = 2.92
  const double grazing_3d[3] = {3.0, 2.0, 1.0};    // nearest corner |(2.5, 1.5, 0.5)| = 2.96
  for (int n : {1, 2, 3, 4, 6, 8}) {
    EXPECT_EQ(partial_volume_weight(inside, delta, h, n, 3), 1.0);
    EXPECT_EQ(partial_volume_weight(far_3d, delta, h, n, 3), 0.0);
    EXPECT_EQ(partial_volume_weight(inside, delta, h, n, 2), 1.0);
  }
  EXPECT_EQ(partial_volume_fraction_reference(inside, delta, h, 3), 1.0);
  EXPECT_EQ(partial_volume_fraction_reference(far_3d, delta, h, 3), 0.0);
  // centres beyond the horizon whose cells still reach a sliver inside it
  EXPECT_GT(partial_volume_fraction_reference(grazing_2d, delta, h, 2), 0.0);
  EXPECT_LT(partial_volume_fraction_reference(grazing_2d, delta, h, 2), 0.01);
  EXPECT_GT(partial_volume_fraction_reference(grazing_3d, delta, h, 3), 0.0);
  EXPECT_EQ(partial_volume_weight(grazing_3d, delta, h, 1, 3), 0.0);
}

TEST(PartialVolume, SymmetricOffsetsGiveEqualWeights)
{
  const double h = 1.0, delta = 3.015;
  const double base[3] = {3.0, 1.0, 0.5};
  const int permutations[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  const double reference = partial_volume_fraction_reference(base, delta, h, 3);
  for (int n : {2, 3, 6}) {
    const PartialVolumeQuadrature rule(n, 3);
    const double expected = rule.weight(base, delta, h);
    for (const auto &perm : permutations)
      for (int signs = 0; signs < 8; signs++) {
        double xi[3];
        for (int k = 0; k < 3; k++) xi[k] = ((signs >> k) & 1 ? -1.0 : 1.0) * base[perm[k]];
        EXPECT_NEAR(rule.weight(xi, delta, h), expected, 1e-14);
        if (n == 2) {
          EXPECT_NEAR(partial_volume_fraction_reference(xi, delta, h, 3), reference, 1e-12);
        }
      }
  }
}

/* ----------------------------------------------------------------------
   Reference fraction
------------------------------------------------------------------------- */

TEST(ReferenceFraction, DiscRectangleAreaIsExact)
{
  EXPECT_NEAR(disc_rectangle_area(1.0, 0.0, 2.0, 0.0, 2.0), PI / 4.0, 1e-15);
  EXPECT_NEAR(disc_rectangle_area(1.0, -2.0, 2.0, 0.0, 2.0), PI / 2.0, 1e-15);
  // strip |y| <= a through the disc: 2 (a sqrt(1 - a^2) + asin a)
  const double a = 0.5;
  EXPECT_NEAR(disc_rectangle_area(1.0, -a, a, -2.0, 2.0),
              2.0 * (a * std::sqrt(1.0 - a * a) + std::asin(a)), 1e-15);
  EXPECT_EQ(disc_rectangle_area(0.0, -1.0, 1.0, -1.0, 1.0), 0.0);
}

TEST(ReferenceFraction, OctantOfBallInCornerCell)
{
  // the cell [0, h]^3 holds one eighth of a ball of radius <= h centred at its corner
  const double h = 2.0, xi[3] = {1.0, 1.0, 1.0};
  for (double radius : {0.3 * h, 0.9 * h, 1.0 * h})
    EXPECT_NEAR(partial_volume_fraction_reference(xi, radius, h, 3),
                PI * radius * radius * radius / (6.0 * h * h * h), 1e-12);
}

TEST(ReferenceFraction, CellCentredOnTheSurfaceOfALargeSphereIsAboutHalf)
{
  // inside fraction = 1/2 - <rho^2>/(2 R h) - <rho^4>/(8 R^3 h) + ..., rho^2 = y^2 + z^2 over the
  // cell face: <rho^2> = h^2/6, <rho^4> = 7 h^4/180
  const double h = 1.0;
  for (double radius : {100.0, 1000.0}) {
    const double xi[3] = {radius, 0.0, 0.0};
    const double f = partial_volume_fraction_reference(xi, radius, h, 3);
    EXPECT_NEAR(f, 0.5, 1e-2);
    const double expansion =
        0.5 - h / (12.0 * radius) - 7.0 * h * h * h / (180.0 * 8.0 * radius * radius * radius);
    EXPECT_NEAR(f, expansion, 1e-11) << "R = " << radius;
  }
}

TEST(ReferenceFraction, BallOfRadiusZeroGivesZero)
{
  const double origin[3] = {0.0, 0.0, 0.0}, xi[3] = {0.5, 0.0, 0.0};
  for (int dimension : {2, 3}) {
    EXPECT_EQ(partial_volume_fraction_reference(origin, 0.0, 1.0, dimension), 0.0);
    EXPECT_EQ(partial_volume_fraction_reference(xi, 0.0, 1.0, dimension), 0.0);
  }
}

TEST(ReferenceFraction, CellsTileTheHorizonExactly)
{
  // the lattice cells tile space, so exact fractions must add up to the horizon volume: a
  // check of the reference on every cut cell at once (target 1e-10)
  for (int dimension : {2, 3})
    for (double delta : {3.0, 3.015, 4.0}) {
      const double sum = lattice_horizon_volume(delta, 1.0, REFERENCE_PARTIAL_VOLUME, dimension);
      EXPECT_NEAR(relative_error(sum, continuum_horizon_volume(delta, dimension)), 0.0, 1e-12)
          << "dimension " << dimension << ", delta " << delta;
    }
}

/* ----------------------------------------------------------------------
   Convergence of the Gauss rule
------------------------------------------------------------------------- */

TEST(PartialVolumeConvergence, PerCellErrorFallsWithPointsPerAxis)
{
  const double delta = 3.015, h = 1.0;
  const std::vector<LatticePartner> exact = lattice_partners(delta, h, REFERENCE_PARTIAL_VOLUME, 3);
  auto rms_error = [&](int n) {
    const PartialVolumeQuadrature rule(n, 3);
    double sum_sq = 0.0;
    int cut = 0;
    for (const LatticePartner &p : exact) {
      if (p.weight >= 1.0) continue;
      const double e = rule.weight(p.xi, delta, h) - p.weight;
      sum_sq += e * e;
      cut++;
    }
    return std::sqrt(sum_sq / cut);
  };
  // measured: 0.25 (n=1), 3.3e-2 (2), 1.8e-2 (4), 5.0e-3 (8), 2.8e-3 (16), 1.5e-4 (32)
  EXPECT_LT(rms_error(2), rms_error(1) / 5.0);
  EXPECT_LT(rms_error(8), rms_error(2) / 5.0);
  EXPECT_LT(rms_error(32), rms_error(4) / 10.0);
}

TEST(PartialVolumeConvergence, LatticeSumApproachesSphereVolume)
{
  const double h = 1.0;
  const int orders[] = {1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 64};
  std::printf("relative error of sum_j w_ij V_j (self cell included) vs (4/3) pi delta^3\n");
  for (double delta : {3.0, 3.015, 4.0}) {
    const double exact = continuum_horizon_volume(delta, 3);
    double worst_low = 0.0, worst_high = 0.0;    // n in 2..8 and n in 24..64
    std::printf("  delta = %5.3f h:", delta);
    for (int n : orders) {
      const double e = relative_error(lattice_horizon_volume(delta, h, n, 3), exact);
      std::printf(" n=%d %+.1e", n, e);
      if (n == 1) {
        EXPECT_GT(std::fabs(e), 4e-2);    // the plain count is off by 4-9 %
      }
      if (n >= 2 && n <= 8) worst_low = std::max(worst_low, std::fabs(e));
      if (n >= 24) worst_high = std::max(worst_high, std::fabs(e));
    }
    std::printf("\n");
    EXPECT_LT(worst_high, 5e-4);
    EXPECT_LT(worst_high, worst_low / 10.0);
  }
}

TEST(PartialVolumeConvergence, TwoDimensionalSumApproachesDiscArea)
{
  for (double delta : {3.0, 3.015, 4.0}) {
    const double exact = continuum_horizon_volume(delta, 2);
    EXPECT_GT(std::fabs(relative_error(lattice_horizon_volume(delta, 1.0, 1, 2), exact)), 1e-2);
    EXPECT_LT(std::fabs(relative_error(lattice_horizon_volume(delta, 1.0, 64, 2), exact)), 1e-3);
  }
}

/* ----------------------------------------------------------------------
   Lattice partners
------------------------------------------------------------------------- */

TEST(LatticePartners, OnePointRuleGivesThePlainFamily)
{
  const double h = 0.5, delta = 3.0001 * h;
  int expected = 0;
  for (int i = -4; i <= 4; i++)
    for (int j = -4; j <= 4; j++)
      for (int k = -4; k <= 4; k++)
        if ((i || j || k) && std::sqrt(i * i + j * j + k * k) * h <= delta) expected++;
  const std::vector<LatticePartner> family = lattice_partners(delta, h, 1, 3);
  EXPECT_EQ(static_cast<int>(family.size()), expected);
  for (size_t m = 0; m < family.size(); m++) {
    EXPECT_EQ(family[m].weight, 1.0);
    if (m) { EXPECT_LE(family[m - 1].distance, family[m].distance); }
  }
}

TEST(LatticePartners, PartialCellsBeyondTheHorizonAreIncluded)
{
  const double h = 1.0, delta = 3.0001;
  const std::vector<LatticePartner> family = lattice_partners(delta, h, 3, 3);
  const double reach = delta + 0.5 * std::sqrt(3.0) * h;
  bool beyond = false;
  double volume = h * h * h;    // the cell of the point itself
  for (const LatticePartner &p : family) {
    EXPECT_GT(p.weight, 0.0);
    EXPECT_LE(p.distance, reach);
    EXPECT_FALSE(p.offset[0] == 0 && p.offset[1] == 0 && p.offset[2] == 0);
    if (p.distance > delta) beyond = true;    // e.g. (3, 1, 0): cell reaches in to 2.55
    volume += p.weight * h * h * h;
  }
  EXPECT_TRUE(beyond);
  EXPECT_NEAR(volume, lattice_horizon_volume(delta, h, 3, 3), 1e-12);
}

/* ----------------------------------------------------------------------
   Strain energy densities
------------------------------------------------------------------------- */

TEST(StrainEnergy, ClassicalUniaxialStrainValues)
{
  const double E = 500e9, eps = 1e-3;
  const double directions[3][3] = {{1, 0, 0}, {1, 1, 1}, {0.3, -2.0, 0.7}};
  for (const auto &d : directions) {
    double strain[9];
    uniaxial_strain_tensor(d, eps, strain);
    EXPECT_NEAR(classical_strain_energy_density(E, strain, 3), 0.6 * E * eps * eps,
                1e-12 * E * eps * eps);
  }
  const double in_plane[3] = {1.0, 2.0, 0.0};
  double strain[9];
  uniaxial_strain_tensor(in_plane, eps, strain);
  EXPECT_NEAR(classical_strain_energy_density(E, strain, 2), 9.0 / 16.0 * E * eps * eps,
              1e-12 * E * eps * eps);
}

TEST(StrainEnergy, PdEnergyOfTwoBondsByHand)
{
  // W = (1/2) sum (1/2) c s^2 |xi| V w with s = n.strain.n
  const double bonds[6] = {2.0, 0.0, 0.0, 0.0, 3.0, 4.0};
  const double volumes[2] = {0.5, 0.25}, weights[2] = {1.0, 0.4}, factors[2] = {2.0, 3.0};
  const double axis[3] = {1.0, 0.0, 0.0}, c = 7.0, eps = 0.01;
  double strain[9];
  uniaxial_strain_tensor(axis, eps, strain);
  const double first = eps * eps * 2.0 * 0.5 * 1.0;    // the second bond has n_x = 0
  EXPECT_NEAR(pd_strain_energy_density(2, bonds, volumes, weights, c, strain), 0.25 * c * first,
              1e-15);
  EXPECT_NEAR(pd_strain_energy_density(2, bonds, volumes, weights, c, strain, factors),
              0.25 * c * 2.0 * first, 1e-15);
  const double diagonal[3] = {0.0, 3.0, 4.0};    // along the second bond
  uniaxial_strain_tensor(diagonal, eps, strain);
  EXPECT_NEAR(pd_strain_energy_density(2, bonds, volumes, nullptr, c, strain),
              0.25 * c * eps * eps * 5.0 * 0.25, 1e-15);
}

TEST(StrainEnergy, LatticeBulkMicroModulusApproachesContinuumValue)
{
  // 12E/(pi delta^4) assumes the family is the exact ball; on a lattice the bond lengths are
  // taken at cell centres and the own cell is missing, so even exact partial volumes need a
  // c that differs by O((h/delta)^2): measured 0.978 (delta = 3h), 0.988 (4h), 0.995 (6h)
  const double E = 500e9, h = 1e-4;
  double previous_gap = 1.0;
  for (double m : {3.0001, 4.0001, 6.0001}) {
    const double ratio = lattice_bulk_micro_modulus(E, m * h, h, REFERENCE_PARTIAL_VOLUME, 3) /
        micro_modulus_3d(E, m * h);
    const double gap = std::fabs(ratio - 1.0);
    EXPECT_LT(gap, previous_gap);
    EXPECT_LT(gap, 0.03);
    previous_gap = gap;
  }
  // n = 3 at delta = 3h, the block below: 0.9867
  EXPECT_NEAR(lattice_bulk_micro_modulus(E, 3.0001 * h, h, 3, 3) / micro_modulus_3d(E, 3.0001 * h),
              0.9867, 1e-3);
  // 2D: scales like micro_modulus_2d with the thickness
  EXPECT_NEAR(lattice_bulk_micro_modulus(E, 3.0001 * h, h, 3, 2, 2e-3) /
                  lattice_bulk_micro_modulus(E, 3.0001 * h, h, 3, 2, 1e-3),
              0.5, 1e-12);
}

TEST(StrainEnergy, SimpleCubicFamilyIsSlightlyAnisotropic)
{
  // A lattice family has cubic, not isotropic, symmetry: calibrated along an axis, it errs under
  // strain along the diagonal. This sets the floor of what any interior point can reach.
  const double diagonal[3] = {1.0, 1.0, 1.0};
  double strain[9];
  uniaxial_strain_tensor(diagonal, 1e-3, strain);
  auto diagonal_error = [&](double delta, int n) {
    const Family f = lattice_family(delta, 1.0, n, whole_space);
    const double c = lattice_bulk_micro_modulus(1.0, delta, 1.0, n, 3);
    return relative_error(uncorrected_energy(f, c, strain),
                          classical_strain_energy_density(1.0, strain, 3));
  };
  // measured +0.98 % (n = 3), -0.75 % (reference) at delta = 3h; -0.24 % (reference) at 4h
  EXPECT_LT(std::fabs(diagonal_error(3.0001, 3)), 1.2e-2);
  EXPECT_LT(std::fabs(diagonal_error(3.0001, REFERENCE_PARTIAL_VOLUME)), 1e-2);
  EXPECT_LT(std::fabs(diagonal_error(4.0001, REFERENCE_PARTIAL_VOLUME)), 5e-3);
}

/* ----------------------------------------------------------------------
   Surface correction factors and their combination
------------------------------------------------------------------------- */

TEST(SurfaceCorrection, EllipsoidalCombinationLimits)
{
  const double g[3] = {1.7, 1.2, 2.5};
  const double axes[3][3] = {{1, 0, 0}, {0, -2, 0}, {0, 0, 0.3}};
  for (int k = 0; k < 3; k++) EXPECT_NEAR(ellipsoidal_bond_factor(axes[k], g), g[k], 1e-15);
  const double equal[3] = {1.4, 1.4, 1.4}, oblique[3] = {0.3, -1.2, 2.2};
  EXPECT_NEAR(ellipsoidal_bond_factor(oblique, equal), 1.4, 1e-14);
  // in between for oblique bonds
  const double G = ellipsoidal_bond_factor(oblique, g);
  EXPECT_GT(G, 1.2);
  EXPECT_LT(G, 2.5);

  const double gi[3] = {2.0, 1.4, 1.4}, gj[3] = {1.0, 1.2, 1.6};
  double combined[3];
  combine_point_factors(gi, gj, combined);
  EXPECT_DOUBLE_EQ(combined[0], 1.5);
  EXPECT_DOUBLE_EQ(combined[1], 1.3);
  EXPECT_DOUBLE_EQ(combined[2], 1.5);
  const double along_x[3] = {2.0, 0.0, 0.0};
  EXPECT_DOUBLE_EQ(bond_modulus_factor(along_x, gi, gj), 1.5);
  EXPECT_DOUBLE_EQ(bond_modulus_factor(oblique, gi, gj), bond_modulus_factor(oblique, gj, gi));
  const double zero[3] = {0.0, 0.0, 0.0};
  EXPECT_THROW(ellipsoidal_bond_factor(zero, g), std::invalid_argument);
}

TEST(SurfaceCorrection, CriticalStretchKeepsBondBreakingEnergy)
{
  const double c = micro_modulus_3d(500e9, 1.5e-4);
  const double s0 = critical_stretch_3d(43.8, c, 1.5e-4);
  for (double G : {1.0, 1.3, 2.0, 4.1}) {
    const double s0_bond = corrected_critical_stretch(s0, G);
    EXPECT_NEAR(G * c * s0_bond * s0_bond, c * s0 * s0, 1e-12 * c * s0 * s0);
  }
  EXPECT_THROW(corrected_critical_stretch(s0, 0.0), std::invalid_argument);
}

TEST(SurfaceCorrection, HalfSpaceFaceAndCornerFactors)
{
  const double h = 1.0, delta = 3.0001, E = 1.0;
  const double c = lattice_bulk_micro_modulus(E, delta, h, 3, 3);
  auto factors = [&](const Family &f, double *g) {
    surface_correction_factors(f.size(), f.bond_vectors.data(), f.volumes.data(), f.weights.data(),
                               c, E, 3, g);
  };
  double bulk[3], face[3], corner[3];
  factors(lattice_family(delta, h, 3, whole_space), bulk);
  factors(lattice_family(delta, h, 3, half_space), face);
  factors(lattice_family(delta, h, 3, octant), corner);
  for (int k = 0; k < 3; k++) EXPECT_NEAR(bulk[k], 1.0, 1e-12);
  // bonds in the face plane carry no x energy, so the face point keeps exactly half of it
  EXPECT_NEAR(face[0], 2.0, 1e-12);
  EXPECT_NEAR(face[1], face[2], 1e-12);
  EXPECT_GT(face[1], 1.0);
  EXPECT_LT(face[1], face[0]);
  for (int k = 0; k < 3; k++) EXPECT_GT(corner[k], face[0]);
  EXPECT_NEAR(corner[0], corner[1], 1e-12);
  EXPECT_NEAR(corner[0], corner[2], 1e-12);
}

TEST(SurfaceCorrection, TwoDimensionalEdgeFactors)
{
  const double h = 1.0, delta = 3.0001, E = 1.0, thickness = 0.1;
  const double c = lattice_bulk_micro_modulus(E, delta, h, 3, 2, thickness);
  Family bulk, edge;
  for (const LatticePartner &p : lattice_partners(delta, h, 3, 2)) {
    bulk.add(p.xi, h * h * thickness, p.weight, -1);
    if (p.offset[0] >= 0) edge.add(p.xi, h * h * thickness, p.weight, -1);
  }
  double g[3];
  surface_correction_factors(bulk.size(), bulk.bond_vectors.data(), bulk.volumes.data(),
                             bulk.weights.data(), c, E, 2, g);
  EXPECT_NEAR(g[0], 1.0, 1e-12);
  EXPECT_NEAR(g[1], 1.0, 1e-12);
  EXPECT_EQ(g[2], 1.0);
  surface_correction_factors(edge.size(), edge.bond_vectors.data(), edge.volumes.data(),
                             edge.weights.data(), c, E, 2, g);
  EXPECT_NEAR(g[0], 2.0, 1e-12);
  EXPECT_GT(g[1], 1.0);
}

/* ----------------------------------------------------------------------
   A 12 x 12 x 12 simple-cubic block, delta = 3.0001 h, n = 3 weights
------------------------------------------------------------------------- */

class SurfaceCorrectedBlock : public ::testing::Test {
 protected:
  static constexpr int EDGE = 12;
  static constexpr double H = 1e-4, DELTA = 3.0001 * H, E = 500e9;

  void SetUp() override
  {
    block = make_block(EDGE, DELTA, H, 3);
    micro_modulus = lattice_bulk_micro_modulus(E, DELTA, H, 3, 3);
    factors.resize(3 * block.families.size());
    for (size_t p = 0; p < block.families.size(); p++) {
      const Family &f = block.families[p];
      surface_correction_factors(f.size(), f.bond_vectors.data(), f.volumes.data(),
                                 f.weights.data(), micro_modulus, E, 3, &factors[3 * p]);
    }
  }

  const double *g(int i, int j, int k) const { return &factors[3 * block.index(i, j, k)]; }

  // corrected and uncorrected relative errors of the energy density at point (i, j, k)
  void energy_errors(int i, int j, int k, const double *strain, double &corrected,
                     double &uncorrected) const
  {
    const int p = block.index(i, j, k);
    const Family &f = block.families[p];
    std::vector<double> bond_factors(f.size());
    for (int b = 0; b < f.size(); b++)
      bond_factors[b] =
          bond_modulus_factor(&f.bond_vectors[3 * b], &factors[3 * p], &factors[3 * f.partners[b]]);
    const double classical = classical_strain_energy_density(E, strain, 3);
    corrected = relative_error(pd_strain_energy_density(f.size(), f.bond_vectors.data(),
                                                        f.volumes.data(), f.weights.data(),
                                                        micro_modulus, strain, bond_factors.data()),
                               classical);
    uncorrected = relative_error(uncorrected_energy(f, micro_modulus, strain), classical);
  }

  LatticeBlock block;
  double micro_modulus = 0.0;
  std::vector<double> factors;
};

TEST_F(SurfaceCorrectedBlock, FactorsInsideOnFacesAndAtCorners)
{
  const double *interior = g(6, 6, 6), *face = g(0, 6, 6), *corner = g(0, 0, 0);
  for (int k = 0; k < 3; k++) EXPECT_NEAR(interior[k], 1.0, 1e-10);
  EXPECT_GT(face[0], 1.0);
  EXPECT_NEAR(face[1], face[2], 1e-12);
  for (int k = 0; k < 3; k++) EXPECT_GT(corner[k], face[0]);
  std::printf("g interior %.4f, face (x=0) %.4f %.4f %.4f, corner %.4f\n", interior[0], face[0],
              face[1], face[2], corner[0]);

  // with the continuum micro-modulus the interior is off by the lattice's own 1.3 %
  const Family &f = block.families[block.index(6, 6, 6)];
  double continuum[3];
  surface_correction_factors(f.size(), f.bond_vectors.data(), f.volumes.data(), f.weights.data(),
                             micro_modulus_3d(E, DELTA), E, 3, continuum);
  EXPECT_NEAR(continuum[0], micro_modulus / micro_modulus_3d(E, DELTA), 1e-12);
}

TEST_F(SurfaceCorrectedBlock, DiagonalUniaxialStrainEnergy)
{
  // A strain the factors were not computed from. Measured (corrected / uncorrected):
  //   interior (6,6,6)  +1.27 % / +0.98 %   (the 0.98 % is the lattice's own anisotropy, and
  //                                          partners at index 9 already carry g_x = 1.11)
  //   face (0,6,6)     -17.7 % / -40.7 %
  //   edge (0,0,6)      -3.1 % / -50.7 %
  //   corner (0,0,0)   +36.6 % / -52.7 %
  // The Madenci-Oterkus combination cannot reach 0.5 % / 2 % here: averaging g_i with the
  // smaller g_j of deeper partners leaves a face point 27 % soft even under the x strain the
  // factors were computed from.
  const double diagonal[3] = {1.0, 1.0, 1.0};
  double strain[9];
  uniaxial_strain_tensor(diagonal, 1e-3, strain);
  struct Probe {
    const char *name;
    int i, j, k;
    double corrected_bound;    // |corrected| < bound
    double improvement;        // |corrected| < improvement |uncorrected| (0: not checked)
  };
  const Probe probes[] = {{"interior", 6, 6, 6, 1.5e-2, 0.0},
                          {"face", 0, 6, 6, 0.20, 0.5},
                          {"edge", 0, 0, 6, 0.05, 0.1}};
  for (const Probe &probe : probes) {
    double corrected, uncorrected;
    energy_errors(probe.i, probe.j, probe.k, strain, corrected, uncorrected);
    std::printf("%-8s (%d,%d,%d): W_PD/W_cl - 1 = %+.2f %% corrected, %+.2f %% uncorrected\n",
                probe.name, probe.i, probe.j, probe.k, 100 * corrected, 100 * uncorrected);
    EXPECT_LT(std::fabs(corrected), probe.corrected_bound) << probe.name;
    if (probe.improvement > 0.0) {
      EXPECT_LT(std::fabs(corrected), probe.improvement * std::fabs(uncorrected)) << probe.name;
    }
  }
}

/* ----------------------------------------------------------------------
   isotropic surface correction: the sign-constrained fit of per-bond factors
------------------------------------------------------------------------- */

TEST(IsotropicCorrection, QuarticProductIsFourthPowerOfCosine)
{
  const double a[3] = {0.3, -1.2, 0.7}, b[3] = {-0.5, 0.4, 2.0};
  double ta[QUARTIC_COMPONENTS], tb[QUARTIC_COMPONENTS];
  quartic_monomials(a, ta);
  quartic_monomials(b, tb);
  const double cosine = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / (norm3(a) * norm3(b));
  EXPECT_NEAR(quartic_inner(ta, tb), std::pow(cosine, 4), 1e-14);
  EXPECT_NEAR(quartic_inner(ta, ta), 1.0, 1e-14);
  // even in n, bit for bit: both ends of a bond see the same monomials
  const double minus_a[3] = {-a[0], -a[1], -a[2]};
  double tm[QUARTIC_COMPONENTS];
  quartic_monomials(minus_a, tm);
  for (int m = 0; m < QUARTIC_COMPONENTS; m++) EXPECT_EQ(tm[m], ta[m]);
  const double zero[3] = {0.0, 0.0, 0.0};
  EXPECT_THROW(quartic_monomials(zero, ta), std::invalid_argument);
}

TEST(IsotropicCorrection, IsotropicStiffnessGivesClassicalEnergy)
{
  // C : d d d d = lambda + 2 mu = 3 lambda = 1.2 E for every direction; W = 0.6 E eps^2
  const double youngs = 2.0;
  double c[QUARTIC_COMPONENTS];
  isotropic_bond_stiffness(youngs, c);
  for (const auto &d : sample_offsets(1.0, 3)) {
    if (norm3(d.data()) == 0.0) continue;
    double t[QUARTIC_COMPONENTS];
    quartic_monomials(d.data(), t);
    double strain[9];
    uniaxial_strain_tensor(d.data(), 1.0, strain);
    EXPECT_NEAR(0.5 * quartic_inner(c, t), classical_strain_energy_density(youngs, strain), 1e-13);
  }
}

TEST(IsotropicCorrection, PlaneStressStiffnessGivesClassicalEnergy)
{
  // 2d: in-plane uniaxial strain along d stores (9/16) E eps^2 whatever d
  const double youngs = 3.0;
  double c[QUARTIC_COMPONENTS];
  isotropic_bond_stiffness(youngs, c, 2);
  for (const auto &d : sample_offsets(1.0, 2)) {
    if (norm3(d.data()) == 0.0) continue;
    double t[QUARTIC_COMPONENTS];
    quartic_monomials(d.data(), t);
    double strain[9];
    uniaxial_strain_tensor(d.data(), 1.0, strain);
    EXPECT_NEAR(0.5 * quartic_inner(c, t), classical_strain_energy_density(youngs, strain, 2),
                1e-13);
  }
  EXPECT_THROW(isotropic_bond_stiffness(youngs, c, 1), std::invalid_argument);
}

TEST(IsotropicCorrection, UpdateIsSymmetricAndBounded)
{
  const double v[3] = {1.0, 2.0, 2.0};
  double t[QUARTIC_COMPONENTS], ri[QUARTIC_COMPONENTS], rj[QUARTIC_COMPONENTS],
      ki[QUARTIC_COMPONENTS], kj[QUARTIC_COMPONENTS];
  quartic_monomials(v, t);
  for (int m = 0; m < QUARTIC_COMPONENTS; m++) {
    ri[m] = 0.1 * std::sin(m + 1.0);
    rj[m] = 0.3 * std::cos(2.0 * m);
    ki[m] = kj[m] = 2.0 * t[m];
  }
  const double fij = isotropic_fit_update(0.7, t, ri, rj, ki, kj, 1.3, 1e-3, 0.05);
  const double fji = isotropic_fit_update(0.7, t, rj, ri, kj, ki, 1.3, 1e-3, 0.05);
  EXPECT_EQ(fij, fji);
  // a point far too stiff drives the factor down to the bound, never below it
  for (int m = 0; m < QUARTIC_COMPONENTS; m++) ri[m] = rj[m] = 100.0 * t[m];
  EXPECT_EQ(isotropic_fit_update(0.7, t, ri, rj, ki, kj, 1.3, 1e-3, 0.05), 0.05);
  // at the bulk with no residual the factor stays 1
  for (int m = 0; m < QUARTIC_COMPONENTS; m++) ri[m] = rj[m] = 0.0;
  EXPECT_EQ(isotropic_fit_update(0.7, t, ri, rj, ki, kj, 1.0, 1e-3, 0.05), 1.0);
  EXPECT_EQ(isotropic_fit_momentum(0), 0.0);
  EXPECT_GT(isotropic_fit_momentum(10), isotropic_fit_momentum(9));
  EXPECT_LT(isotropic_fit_momentum(1000), 1.0);
}

// In the bulk of the lattice every point is alike (R_i = R_j): the sweeps must make the cubic
// lattice sum of gauss 3 isotropic (it is 2.4% off along the body diagonal) with positive factors.
TEST(IsotropicCorrection, BulkLatticeBecomesIsotropic)
{
  const double youngs = 1.0, spacing = 1.0, horizon = 3.0;
  const double c = micro_modulus_3d(youngs, horizon);
  const std::vector<LatticePartner> family = lattice_partners(horizon, spacing, 3, 3);
  const size_t nb = family.size();
  std::vector<double> a(nb), f(nb, 1.0), y(nb, 1.0), next(nb);
  std::vector<std::vector<double>> t(nb, std::vector<double>(QUARTIC_COMPONENTS));
  double target[QUARTIC_COMPONENTS], k[QUARTIC_COMPONENTS] = {}, r[QUARTIC_COMPONENTS];
  isotropic_bond_stiffness(youngs, target);
  for (size_t b = 0; b < nb; b++) {
    a[b] = 0.5 * c * family[b].distance * spacing * spacing * spacing * family[b].weight;
    quartic_monomials(family[b].xi, t[b].data());
    for (int m = 0; m < QUARTIC_COMPONENTS; m++) k[m] += a[b] * t[b][m];
  }
  auto residual = [&](const std::vector<double> &factor, double *out) {
    for (int m = 0; m < QUARTIC_COMPONENTS; m++) out[m] = -target[m];
    for (size_t b = 0; b < nb; b++)
      for (int m = 0; m < QUARTIC_COMPONENTS; m++) out[m] += a[b] * factor[b] * t[b][m];
  };
  residual(f, r);
  const double initial = std::sqrt(quartic_inner(r, r) / quartic_inner(target, target));
  for (int sweep = 0; sweep < 200; sweep++) {
    residual(y, r);
    for (size_t b = 0; b < nb; b++)
      next[b] = isotropic_fit_update(a[b], t[b].data(), r, r, k, k, y[b], 1e-3, 0.05);
    const double beta = isotropic_fit_momentum(sweep);
    for (size_t b = 0; b < nb; b++) {
      y[b] = next[b] + beta * (next[b] - f[b]);
      f[b] = next[b];
    }
  }
  residual(f, r);
  const double final_error = std::sqrt(quartic_inner(r, r) / quartic_inner(target, target));
  std::printf("bulk gauss 3 lattice: |D - C|/|C| %.2e -> %.2e\n", initial, final_error);
  EXPECT_GT(initial, 1e-2);
  EXPECT_LT(final_error, 1e-4);
  for (size_t b = 0; b < nb; b++) EXPECT_GE(f[b], 0.05);
  // the body-diagonal energy is now the classical one
  const double d[3] = {1.0, 1.0, 1.0};
  double td[QUARTIC_COMPONENTS], dsum[QUARTIC_COMPONENTS];
  quartic_monomials(d, td);
  residual(f, dsum);
  for (int m = 0; m < QUARTIC_COMPONENTS; m++) dsum[m] += target[m];
  EXPECT_NEAR(0.5 * quartic_inner(dsum, td) / (0.6 * youngs), 1.0, 1e-4);
}

TEST(IsotropicCorrection, MonomialsFollowTheirExponents)
{
  // component m is n_x^p n_y^q n_z^r in the documented order (p descending, then q)
  const double v[3] = {0.3, -1.1, 0.6};
  const double len = norm3(v);
  const double n[3] = {v[0] / len, v[1] / len, v[2] / len};
  double t[QUARTIC_COMPONENTS];
  quartic_monomials(v, t);
  int m = 0;
  for (int p = 4; p >= 0; p--)
    for (int q = 4 - p; q >= 0; q--, m++)
      EXPECT_NEAR(t[m], std::pow(n[0], p) * std::pow(n[1], q) * std::pow(n[2], 4 - p - q), 1e-15)
          << p << q;
  EXPECT_EQ(m, QUARTIC_COMPONENTS);
}

// A spacing that divides the horizon puts a shell of partners exactly at delta. Distances
// from positions (origin + k dx, as create_atoms makes them) land on either side of delta by
// round-off; with the family's tolerance every particle gets the whole shell, wherever it
// sits, and no partner of the next shell.
TEST(FamilyCutoff, WholeShellAtTheHorizonWhateverTheRoundOff)
{
  const double delta = 1.2e-3;
  // the study's spacings as the decks give them (quick, default, fine)
  const double spacings[3] = {4e-4, 3e-4, 2.4e-4};
  for (int m : {3, 4, 5}) {
    const double dx = spacings[m - 3];
    int expected = 0;    // lattice points with 0 < i^2 + j^2 + k^2 <= m^2
    for (int i = -m; i <= m; i++)
      for (int j = -m; j <= m; j++)
        for (int k = -m; k <= m; k++) {
          const int n = i * i + j * j + k * k;
          if (n > 0 && n <= m * m) expected++;
        }
    for (int site = 0; site < 40; site++) {
      const double origin[3] = {(site % 7) * dx - 0.005, (site / 7) * dx - 0.005, 0.0};
      int with_tolerance = 0, exact = 0;
      for (int i = -m - 1; i <= m + 1; i++)
        for (int j = -m - 1; j <= m + 1; j++)
          for (int k = -m - 1; k <= m + 1; k++) {
            if (i == 0 && j == 0 && k == 0) continue;
            const double xi[3] = {(origin[0] + (i + site % 7) * dx) - (origin[0] + (site % 7) * dx),
                                  (origin[1] + j * dx) - origin[1], k * dx};
            const double rsq = xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2];
            if (rsq <= family_cutoff_sq(delta, false)) with_tolerance++;
            if (rsq <= family_cutoff_sq(delta, true)) exact++;
          }
      EXPECT_EQ(with_tolerance, expected) << "m " << m << " site " << site;
      // LAMMPS's exact test, kept for the compatibility rule, loses part of the shell: at
      // m = 3, 3 x (1.2e-3 / 3) rounds above 1.2e-3, so the partners (0, 0, +-3) drop out
      if (m == 3) EXPECT_LT(exact, expected) << "site " << site;
    }
  }
  EXPECT_DOUBLE_EQ(family_cutoff_sq(2.0, true), 4.0);
  EXPECT_NEAR(family_cutoff_sq(2.0, false), 4.0 * (1 + 2 * FAMILY_CUTOFF_TOLERANCE), 1e-15);
}
