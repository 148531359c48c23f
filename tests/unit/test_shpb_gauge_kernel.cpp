// Unit tests of the virtual strain gauge kernel (no LAMMPS): slab and strip selection by
// reference position, face layers, and the strain from the two mean end displacements.
#include "shpb_gauge_kernel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace PeriShpb;

namespace {

GaugeGeometry disc_gauge()
{
  GaugeGeometry g;
  g.direction = 0;    // x: tension direction of a disc loaded along y
  g.normal = 2;       // on a z face
  g.center[0] = 1.0;
  g.center[1] = 2.0;
  g.center[2] = 3.0;
  g.length = 3e-3;
  g.width = 5e-4;
  g.face_lo = 2.999;
  g.face_hi = 3.001;
  return g;
}

struct Particle {
  double x0[3];
  double u[3];
};

// a simple-cubic block of spacing h centred on c, displaced by u = grad_u (x0 - origin)
std::vector<Particle> block(const double *c, double h, int n, const double grad_u[3][3],
                            const double *origin)
{
  std::vector<Particle> out;
  for (int i = -n; i <= n; i++)
    for (int j = -n; j <= n; j++)
      for (int k = -2; k <= 2; k++) {
        Particle p;
        p.x0[0] = c[0] + i * h;
        p.x0[1] = c[1] + j * h;
        p.x0[2] = c[2] + k * h;
        for (int a = 0; a < 3; a++) {
          p.u[a] = 0.0;
          for (int b = 0; b < 3; b++) p.u[a] += grad_u[a][b] * (p.x0[b] - origin[b]);
        }
        out.push_back(p);
      }
  return out;
}

GaugeSums measure(const GaugeGeometry &g, const std::vector<Particle> &ps)
{
  GaugeSums s;
  for (const auto &p : ps) {
    const int slabs = gauge_slabs(g, p.x0);
    if (slabs) s.add(slabs, p.x0[g.direction] - g.center[g.direction], p.u[g.direction]);
  }
  return s;
}

}    // namespace

TEST(GaugeAxes, LateralAxisIsTheThirdOne)
{
  EXPECT_EQ(gauge_lateral_axis(0, 2), 1);
  EXPECT_EQ(gauge_lateral_axis(1, 2), 0);
  EXPECT_EQ(gauge_lateral_axis(0, 1), 2);
  EXPECT_EQ(gauge_lateral_axis(2, 0), 1);
  EXPECT_EQ(gauge_lateral_axis(2, 2), -1);
  EXPECT_EQ(gauge_lateral_axis(3, 0), -1);
}

TEST(GaugeSelection, EndSlabsAtPlusMinusHalfLength)
{
  const GaugeGeometry g = disc_gauge();
  const double in_plus[3] = {1.0 + 1.5e-3 + 4e-4, 2.0, 3.0};
  const double in_minus[3] = {1.0 - 1.5e-3 - 4e-4, 2.0 - 4e-4, 3.0};
  const double between[3] = {1.0, 2.0, 3.0};
  const double beyond[3] = {1.0 + 1.5e-3 + 6e-4, 2.0, 3.0};
  EXPECT_EQ(gauge_slabs(g, in_plus), 2);
  EXPECT_EQ(gauge_slabs(g, in_minus), 1);
  EXPECT_EQ(gauge_slabs(g, between), 0);
  EXPECT_EQ(gauge_slabs(g, beyond), 0);
}

TEST(GaugeSelection, LateralStripLimitsTheEnds)
{
  const GaugeGeometry g = disc_gauge();
  const double off_strip[3] = {1.0 + 1.5e-3, 2.0 + 6e-4, 3.0};
  const double on_strip[3] = {1.0 + 1.5e-3, 2.0 - 5e-4, 3.0};    // exactly on the edge: in
  EXPECT_EQ(gauge_slabs(g, off_strip), 0);
  EXPECT_EQ(gauge_slabs(g, on_strip), 2);
}

TEST(GaugeSelection, EdgeCountsInDespiteRoundOff)
{
  EXPECT_TRUE(gauge_within(5e-4, 5e-4));
  EXPECT_TRUE(gauge_within(-5e-4 * (1.0 + 1e-12), 5e-4));
  EXPECT_FALSE(gauge_within(5e-4 * (1.0 + 1e-6), 5e-4));
}

TEST(GaugeSelection, OverlappingSlabsShareParticles)
{
  GaugeGeometry g = disc_gauge();
  g.length = 4e-4;    // < 2 W
  const double mid[3] = {1.0, 2.0, 3.0};
  EXPECT_EQ(gauge_slabs(g, mid), 3);
}

TEST(GaugeSelection, FaceLayers)
{
  GaugeGeometry g = disc_gauge();
  const double bottom[3] = {1.0 + 1.5e-3, 2.0, 2.999 + 5e-4};    // one width above lo: in
  const double middle[3] = {1.0 + 1.5e-3, 2.0, 3.0};
  const double top[3] = {1.0 + 1.5e-3, 2.0, 3.001 - 1e-4};
  g.face = GaugeFace::NONE;
  EXPECT_EQ(gauge_slabs(g, bottom), 2);
  EXPECT_EQ(gauge_slabs(g, middle), 2);
  EXPECT_EQ(gauge_slabs(g, top), 2);
  g.face = GaugeFace::LO;
  EXPECT_EQ(gauge_slabs(g, bottom), 2);
  EXPECT_EQ(gauge_slabs(g, middle), 0);
  EXPECT_EQ(gauge_slabs(g, top), 0);
  g.face = GaugeFace::HI;
  EXPECT_EQ(gauge_slabs(g, bottom), 0);
  EXPECT_EQ(gauge_slabs(g, middle), 0);
  EXPECT_EQ(gauge_slabs(g, top), 2);
}

TEST(GaugeSelection, GaugeAlongTheNormalSelectsNothing)
{
  GaugeGeometry g = disc_gauge();
  g.direction = 2;
  EXPECT_EQ(gauge_slabs(g, g.center), 0);
}

TEST(GaugeSums, MeansAndSpan)
{
  GaugeSums s;
  EXPECT_FALSE(s.complete());
  s.add(1, -1.5e-3, 1.0);
  s.add(1, -1.5e-3, 3.0);
  EXPECT_FALSE(s.complete());
  s.add(2, 1.5e-3, 10.0);
  s.add(3, 0.0, 7.0);    // in both slabs
  EXPECT_TRUE(s.complete());
  EXPECT_DOUBLE_EQ(s.v[GaugeSums::N_MINUS], 3.0);
  EXPECT_DOUBLE_EQ(s.v[GaugeSums::N_PLUS], 2.0);
  EXPECT_DOUBLE_EQ(s.displacement_difference(), 8.5 - 11.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.span(), 0.75e-3 + 1e-3);
}

TEST(GaugeStrain, DisplacementDifferenceOverSpan)
{
  EXPECT_DOUBLE_EQ(gauge_strain(3e-6, 3e-3), 1e-3);
  EXPECT_DOUBLE_EQ(gauge_strain(-1.5e-6, 3e-3), -5e-4);
}

// any homogeneous deformation: the gauge reads exactly the normal strain along its direction,
// whatever the shear and the transverse strains
TEST(GaugeStrain, HomogeneousFieldGivesItsNormalStrain)
{
  const GaugeGeometry g = disc_gauge();
  const double h = 2.5e-4;
  const double grad_u[3][3] = {{1.2e-3, 4e-4, -3e-4}, {7e-4, -2e-4, 1e-4}, {5e-4, 2e-4, -6e-4}};
  const double origin[3] = {0.3, -0.2, 0.1};    // a rigid translation on top
  const auto ps = block(g.center, h, 10, grad_u, origin);
  const GaugeSums s = measure(g, ps);
  ASSERT_TRUE(s.complete());
  // slabs of half-width W = 2h about +-L/2 = +-6h: 5 planes each, 5 rows, 5 layers
  EXPECT_DOUBLE_EQ(s.v[GaugeSums::N_PLUS], 125.0);
  EXPECT_DOUBLE_EQ(s.v[GaugeSums::N_MINUS], 125.0);
  EXPECT_NEAR(s.span(), 3e-3, 1e-15);
  EXPECT_NEAR(gauge_strain(s.displacement_difference(), s.span()), 1.2e-3, 1e-15);
}

TEST(GaugeStrain, OtherComponentsReadZero)
{
  GaugeGeometry g = disc_gauge();
  const double h = 2.5e-4;
  const double origin[3] = {0.0, 0.0, 0.0};
  const double shear_and_transverse[3][3] = {{0.0, 5e-3, 2e-3}, {1e-3, 3e-3, 0.0}, {0, 0, 4e-3}};
  const auto ps = block(g.center, h, 10, shear_and_transverse, origin);
  EXPECT_NEAR(gauge_strain(measure(g, ps).displacement_difference(), 3e-3), 0.0, 1e-15);
}

// a gauge whose ends do not sit symmetrically on the lattice: dividing by the nominal length
// would be wrong by the asymmetry, the span of the slab centroids is exact
TEST(GaugeStrain, SpanCorrectsAnOffLatticeLength)
{
  GaugeGeometry g = disc_gauge();
  const double h = 2.5e-4;
  g.length = 2.9e-3;    // 11.6 h
  g.width = h;
  const double eps[3][3] = {{2e-3, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  const auto ps = block(g.center, h, 10, eps, g.center);
  const GaugeSums s = measure(g, ps);
  ASSERT_TRUE(s.complete());
  EXPECT_GT(std::fabs(s.span() - g.length), 1e-5);
  EXPECT_NEAR(gauge_strain(s.displacement_difference(), s.span()), 2e-3, 1e-15);
  EXPECT_GT(std::fabs(gauge_strain(s.displacement_difference(), g.length) - 2e-3), 1e-6);
}

TEST(GaugeStrain, LinearGradientAlongTheNormalFollowsTheFace)
{
  // u_x = eps (1 + k (z - z_c)) (x - x_c): the strain along x depends on the layer
  GaugeGeometry g = disc_gauge();
  const double h = 2.5e-4, eps = 1e-3, k = 400.0;
  g.width = h;
  g.face_lo = g.center[2] - 2 * h;
  g.face_hi = g.center[2] + 2 * h;
  std::vector<Particle> ps;
  const double zero[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  for (auto p : block(g.center, h, 10, zero, g.center)) {
    p.u[0] = eps * (1.0 + k * (p.x0[2] - g.center[2])) * (p.x0[0] - g.center[0]);
    ps.push_back(p);
  }
  auto strain = [&](GaugeFace f) {
    g.face = f;
    const GaugeSums s = measure(g, ps);
    return gauge_strain(s.displacement_difference(), s.span());
  };
  // lo: layers -2h, -h (mean -1.5 h); hi: +h, +2h; none: all five (mean 0)
  EXPECT_NEAR(strain(GaugeFace::NONE), eps, 1e-15);
  EXPECT_NEAR(strain(GaugeFace::LO), eps * (1.0 - 1.5 * k * h), 1e-15);
  EXPECT_NEAR(strain(GaugeFace::HI), eps * (1.0 + 1.5 * k * h), 1e-15);
}

// A curved field u = eps x + beta x^3 (the strain of a Brazilian disc falls off along the
// diameter): a foil gauge reads (u(L/2) - u(-L/2)) / L. Read at the gauge ends (each slab's
// line through two lattice planes), the reading stays within 1% of that at every lattice
// offset, and is closer by at least 1.5 times than the slab centroids' reading at its worst offset.
TEST(GaugeStrain, EndPointReadingFollowsTheGaugeNotTheLattice)
{
  GaugeGeometry g = disc_gauge();
  const double h = 4e-4, eps = 1e-3, beta = -30.0;    // strain falls 27% from 0 to 1.5 mm
  g.width = h;
  const double L = g.length;
  const double truth = (eps * L + beta * L * L * L / 4.0) / L;
  const double zero[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  double worst_end = 0.0, worst_centroid = 0.0;
  for (double offset : {0.0, 0.25, 0.5, 0.75}) {
    double origin[3] = {g.center[0] + offset * h, g.center[1], g.center[2]};
    std::vector<Particle> ps;
    for (auto p : block(origin, h, 10, zero, origin)) {
      const double xi = p.x0[0] - g.center[0];
      p.u[0] = eps * xi + beta * xi * xi * xi;
      ps.push_back(p);
    }
    const GaugeSums s = measure(g, ps);
    ASSERT_TRUE(s.complete());
    EXPECT_DOUBLE_EQ(s.measured_length(L), L);
    worst_end = std::max(worst_end, std::fabs(s.strain(L) / truth - 1.0));
    worst_centroid =
        std::max(worst_centroid, std::fabs(s.displacement_difference() / s.span() / truth - 1.0));
  }
  EXPECT_LT(worst_end, 0.01);
  EXPECT_LT(1.5 * worst_end, worst_centroid)
      << worst_end << " " << worst_centroid;    // 0.71% vs 1.38%
}

// a slab with a single lattice plane has no line: the reading falls back to the centroids
TEST(GaugeSums, OnePlanePerSlabFallsBackToTheSpan)
{
  GaugeSums s;
  s.add(1, -1.5e-3, 1.0);
  s.add(1, -1.5e-3, 3.0);
  s.add(2, 1.5e-3, 10.0);
  s.add(2, 1.5e-3, 12.0);
  double u;
  EXPECT_FALSE(s.displacement_at(0, -1.5e-3, u));
  EXPECT_DOUBLE_EQ(s.strain(3e-3), 9.0 / 3e-3);
  EXPECT_DOUBLE_EQ(s.measured_length(3e-3), 3e-3);
  s.add(2, 1.7e-3, 13.0);    // the plus slab gets a line, the minus slab still has none
  EXPECT_TRUE(s.displacement_at(1, 1.5e-3, u));
  EXPECT_DOUBLE_EQ(s.strain(3e-3), s.displacement_difference() / s.span());
}
