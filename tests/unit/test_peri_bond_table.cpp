// Unit tests of the vectorised bond loop (no LAMMPS): the BondTable layout and the kernels
// the pair style calls (peri_bond_kernel.h), against a plain loop over every bond with a
// square root and a division, on a lattice block, a jittered (irregular) particle set, and
// with ghost particles.
#include "peri_bond_kernel.h"
#include "peri_bond_table.h"
#include "peri_pmb_kernels.h"
#include "peri_simd.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <utility>
#include <vector>

using namespace PeriShpb;

namespace {

// deterministic numbers in [0, 1)
struct Lcg {
  std::uint64_t s = 88172645463325252ull;
  double next()
  {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return (double) (s >> 11) * (1.0 / 9007199254740992.0);
  }
};

// A particle set with its bonds in the builder's input form, owned particles first.
struct Body {
  int nown = 0, nall = 0;
  double h = 1e-4;
  std::vector<double> x, x0, v, vol;
  std::vector<int> start, partner;
  std::vector<double> r0, weight, factor;
};

// an nx ny nz block of spacing h, horizon m h; jitter moves the reference positions by up to
// jitter * h; the current positions add a smooth strain of about `strain`; the particles with
// x >= split * nx * h become ghosts (their own bonds are not listed)
Body make_body(int nx, int ny, int nz, double m, double jitter, double strain, double split = 1.1,
               bool corrected = false)
{
  Body b;
  Lcg rng;
  const double h = b.h;
  std::vector<double> ref;
  std::vector<int> is_ghost;
  for (int k = 0; k < nz; k++)
    for (int j = 0; j < ny; j++)
      for (int i = 0; i < nx; i++) {
        const double p[3] = {i * h + jitter * h * (rng.next() - 0.5),
                             j * h + jitter * h * (rng.next() - 0.5),
                             k * h + jitter * h * (rng.next() - 0.5)};
        ref.insert(ref.end(), p, p + 3);
        is_ghost.push_back(i >= split * nx);
      }
  const int n = (int) is_ghost.size();
  // owned first, ghosts after
  std::vector<int> order;
  for (int a = 0; a < n; a++)
    if (!is_ghost[a]) order.push_back(a);
  b.nown = (int) order.size();
  for (int a = 0; a < n; a++)
    if (is_ghost[a]) order.push_back(a);
  b.nall = n;
  for (int a : order) {
    for (int d = 0; d < 3; d++) b.x0.push_back(ref[3 * a + d]);
    b.vol.push_back(h * h * h * (0.9 + 0.2 * rng.next()));
  }
  const double L = nx * h;
  for (int a = 0; a < n; a++) {
    const double *p = &b.x0[3 * a];
    b.x.push_back(p[0] + strain * L * 0.3 * std::sin(2.1 * p[0] / L + p[1] / L));
    b.x.push_back(p[1] + strain * L * 0.2 * std::cos(1.3 * p[2] / L));
    b.x.push_back(p[2] + strain * L * 0.25 * std::sin(1.7 * p[0] / L - 0.4 * p[2] / L));
    for (int d = 0; d < 3; d++) b.v.push_back(rng.next() - 0.5);
  }
  const double delta = m * h;
  b.start.assign(b.nown + 1, 0);
  for (int i = 0; i < b.nown; i++) {
    for (int j = 0; j < n; j++) {
      if (j == i) continue;
      const double d[3] = {b.x0[3 * j] - b.x0[3 * i], b.x0[3 * j + 1] - b.x0[3 * i + 1],
                           b.x0[3 * j + 2] - b.x0[3 * i + 2]};
      const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      if (r > delta) continue;
      b.partner.push_back(j);
      b.r0.push_back(r);
      // a weight that depends on the bond only (the same from both ends)
      b.weight.push_back(r > delta - 0.5 * h ? 0.5 : 1.0);
      b.factor.push_back(corrected ? 1.0 + 0.3 * std::sin(1e4 * r) * std::sin(1e4 * r) : 1.0);
    }
    b.start[i + 1] = (int) b.partner.size();
  }
  return b;
}

// the builder's input: rows of the per-bond arrays, slots within them
struct Input {
  std::vector<const double *> r0, weight, factor;
  std::vector<std::uint16_t> slot;
  std::vector<int> type;
  BondTableInput in;
};

Input input_of(const Body &b)
{
  Input a;
  for (int i = 0; i < b.nown; i++) {
    a.r0.push_back(b.r0.data() + b.start[i]);
    a.weight.push_back(b.weight.data() + b.start[i]);
    a.factor.push_back(b.factor.data() + b.start[i]);
    for (int k = b.start[i]; k < b.start[i + 1]; k++) a.slot.push_back(k - b.start[i]);
  }
  a.type.assign(b.nall, 1);
  BondTableInput &in = a.in;
  in.nown = b.nown;
  in.nall = b.nall;
  in.x = b.x.data();
  in.spacing = b.h;
  in.start = b.start.data();
  in.partner = b.partner.data();
  in.slot = a.slot.data();
  in.r0 = a.r0.data();
  in.weight = a.weight.data();
  in.factor = a.factor.data();
  in.type = a.type.data();
  in.ntypes = 1;
  return a;
}

constexpr double C = 1e22;    // micro-modulus

// Every input bond appears once in the table, with its reference length (to r0_tol,
// relative) and its weight class; each bond of the family once.
void expect_every_bond_once(const BondTable &t, const Body &b, double r0_tol)
{
  EXPECT_EQ(t.nbonds() * 2, b.partner.size());
  std::multiset<std::pair<int, int>> seen;
  for (const auto &ch : t.chunks())
    for (int c = ch.col_begin; c < ch.col_end; c++)
      for (int l = 0; l < BondTable::WIDTH; l++) {
        if (!(t.columns()[c].mask & (1u << l))) continue;
        const int i = t.slot_atom()[ch.first + l], j = t.slot_atom()[t.partner(c, l)];
        seen.insert({std::min(i, j), std::max(i, j)});
        bool found = false;
        for (int k = b.start[i]; k < b.start[i + 1]; k++)
          if (b.partner[k] == j)
            found = std::fabs(b.r0[k] - t.r0(c, l)) <= r0_tol * b.r0[k] &&
                b.weight[k] == t.classes()[t.columns()[c].cls].weight;
        EXPECT_TRUE(found);
      }
  EXPECT_EQ(seen.size(), t.nbonds());
  for (const auto &p : seen) EXPECT_EQ(seen.count(p), 1u);
}

// the loop's per-slot arrays for a body
struct Slots {
  std::vector<double> x, y, z, vol, fx, fy, fz;
  BondSlots view;
  Slots(const BondTable &t, const Body &b)
  {
    const size_t n = t.nslot() + simd::WIDTH;
    for (auto *a : {&x, &y, &z, &vol, &fx, &fy, &fz}) a->assign(n, 0.0);
    for (int p = 0; p < t.nslot(); p++) {
      const int i = t.slot_atom()[p];
      x[p] = b.x[3 * i], y[p] = b.x[3 * i + 1], z[p] = b.x[3 * i + 2], vol[p] = b.vol[i];
    }
    view = {x.data(), y.data(), z.data(), vol.data(), fx.data(), fy.data(), fz.data()};
  }
};

std::vector<double> class_cw(const BondTable &t)
{
  std::vector<double> cw;
  for (const auto &c : t.classes()) cw.push_back(C * c.weight);
  return cw;
}

// the plain loop: every bond of every owned particle, sqrt and division
struct Reference {
  std::vector<double> f;                 // 3 per owned particle
  std::set<std::pair<int, int>> over;    // (i, j) with s > threshold, owned i
  double energy = 0.0;                   // sum over owned i of V_j w
};

template <class Broken>
Reference reference(const Body &b, Broken broken, const std::set<std::pair<int, int>> &skip = {})
{
  Reference ref;
  ref.f.assign(3 * b.nown, 0.0);
  for (int i = 0; i < b.nown; i++)
    for (int k = b.start[i]; k < b.start[i + 1]; k++) {
      const int j = b.partner[k];
      if (skip.count({std::min(i, j), std::max(i, j)})) continue;
      const double d[3] = {b.x[3 * i] - b.x[3 * j], b.x[3 * i + 1] - b.x[3 * j + 1],
                           b.x[3 * i + 2] - b.x[3 * j + 2]};
      const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const double s = r / b.r0[k] - 1.0;
      const double cwg = C * b.weight[k] * b.factor[k];
      for (int a = 0; a < 3; a++) ref.f[3 * i + a] += -cwg * b.vol[j] * s / r * d[a];
      ref.energy += b.vol[j] * 0.5 * cwg * s * s * b.r0[k];
      if (broken(i, j, k, s, d, r)) ref.over.insert({i, j});
    }
  return ref;
}

double max_force_difference(const BondTable &t, const Slots &s, const Reference &ref)
{
  double fmax = 0.0, dmax = 0.0;
  for (int p = 0; p < t.nown(); p++) {
    const int i = t.slot_atom()[p];
    const double mine[3] = {s.fx[p], s.fy[p], s.fz[p]};
    for (int a = 0; a < 3; a++) {
      fmax = std::max(fmax, std::fabs(ref.f[3 * i + a]));
      dmax = std::max(dmax, std::fabs(mine[a] - ref.f[3 * i + a]));
    }
  }
  EXPECT_GT(fmax, 0.0);
  return dmax / fmax;
}

// the broken lanes as (i, j) local indices, both orders for a bond between owned particles
std::set<std::pair<int, int>> broken_pairs(const BondTable &t, const std::vector<BrokenLanes> &br)
{
  std::set<std::pair<int, int>> out;
  for (const auto &b : br)
    for (int l = 0; l < simd::WIDTH; l++) {
      if (!(b.lanes & (1u << l))) continue;
      const int i = t.slot_atom()[b.first + l];
      const int pj = t.partner(b.column, l);
      const int j = t.slot_atom()[pj];
      out.insert({i, j});
      if (pj < t.nown()) out.insert({j, i});
    }
  return out;
}

template <class Criterion>
void run_loop(const BondTable &t, Slots &s, const std::vector<double> &cw, const Criterion &c,
              std::vector<BrokenLanes> &broken)
{
  broken.clear();
  if (t.corrected())
    bond_loop<true>(t, s.view, cw.data(), c, broken);
  else
    bond_loop<false>(t, s.view, cw.data(), c, broken);
}

}    // namespace

/* ---------------------------------------------------------------------- */

TEST(Simd, ReciprocalSquareRootToAFewUlp)
{
  double worst = 0.0;
  for (int k = 0; k < 4000; k++) {
    const double x = std::pow(10.0, -20.0 + 0.01 * k + 1e-3 * std::sin(k));
    double in[simd::WIDTH];
    for (int l = 0; l < simd::WIDTH; l++) in[l] = x * (1.0 + 0.1 * l);
    const simd::Vec y = simd::rsqrt(simd::Vec::load(in));
    for (int l = 0; l < simd::WIDTH; l++)
      worst = std::max(worst, std::fabs(y.lane(l) * std::sqrt(in[l]) - 1.0));
  }
  std::printf("%s: largest relative error of rsqrt %.2e\n", simd::name(), worst);
  EXPECT_LT(worst, 4.0 * DBL_EPSILON);
}

TEST(Simd, KinematicsTemplatesAgreeForVectorsAndDoubles)
{
  double dx[simd::WIDTH], dy[simd::WIDTH], dz[simd::WIDTH], r0[simd::WIDTH];
  for (int l = 0; l < simd::WIDTH; l++) {
    dx[l] = 1e-4 * (1 + l), dy[l] = -2e-4 + 1e-5 * l, dz[l] = 3e-5 * l;
    // bonds stretched by about 1e-3
    r0[l] = std::sqrt(dx[l] * dx[l] + dy[l] * dy[l] + dz[l] * dz[l]) * (1.0 - 1e-3 * (1 + l));
  }
  using simd::Vec;
  const Vec vx = Vec::load(dx), vy = Vec::load(dy), vz = Vec::load(dz), vr0 = Vec::load(r0);
  const Vec rsq = squared_length(vx, vy, vz);
  const Vec inv_r = simd::rsqrt(rsq), inv_r0 = Vec::set1(1.0) / vr0;
  const Vec s = stretch_from(inv_r0 - inv_r, rsq, inv_r);
  const Vec sdot = stretch_rate(vx, vy, vz, vy, vz, vx, inv_r, inv_r0);
  for (int l = 0; l < simd::WIDTH; l++) {
    const double r = std::sqrt(dx[l] * dx[l] + dy[l] * dy[l] + dz[l] * dz[l]);
    EXPECT_NEAR(s.lane(l), r / r0[l] - 1.0, 4e-16);
    EXPECT_NEAR(sdot.lane(l), (dx[l] * dy[l] + dy[l] * dz[l] + dz[l] * dx[l]) / (r * r0[l]),
                1e-12 * std::fabs(sdot.lane(l)));
  }
}

TEST(BondTable, EveryBondOnceLatticeColumnsContiguous)
{
  const Body b = make_body(14, 11, 9, 3.0001, 0.0, 0.0);
  BondTable t;
  t.build(input_of(b).in);
  expect_every_bond_once(t, b, 0.0);
  // a lattice without ghosts: partners of a column are consecutive slots
  EXPECT_DOUBLE_EQ(t.contiguous_share(), 1.0);
  EXPECT_EQ(t.classes().size(), 2u);    // two weights, one type pair
  const double bytes = t.bytes() / t.nbonds();
  std::printf("%s: %.2f bytes per bond, lanes %.0f%% full\n", simd::name(), bytes,
              100.0 * t.lane_fill());
  if (BondTable::WIDTH >= 4) EXPECT_LE(bytes, 12.0);
  // a lattice's lengths fit a column's float offsets to the last bit
  for (const auto &col : t.columns()) EXPECT_FALSE(col.kind & BondTable::WIDE);
}

// Every bond its own weight class (a jittered lattice, weights from the bond's length): each
// bond of a chunk opens a column of its own, so a cell's chain of open columns grows while the
// builder walks it. The walk once held a pointer into that chain across the growth of its
// storage: built with -fsanitize=address, that builder fails here with a heap-use-after-free
// (and a run that had lost particles crashed in it, bench/bench_boundary.py at dx = 1 mm).
TEST(BondTable, EveryBondOnceWhenEachBondIsItsOwnClass)
{
  Body b = make_body(9, 8, 7, 3.0001, 0.3, 0.0);
  for (size_t k = 0; k < b.weight.size(); k++) b.weight[k] = 0.5 + b.r0[k] / (3.0001 * b.h);
  BondTable t;
  t.build(input_of(b).in);
  std::set<double> weights(b.weight.begin(), b.weight.end());
  EXPECT_EQ(t.classes().size(), weights.size());
  expect_every_bond_once(t, b, 1e-12);
}

TEST(BondLoop, ForcesMatchPlainLoopOnALattice)
{
  const Body b = make_body(13, 10, 9, 3.0001, 0.0, 2e-4);
  BondTable t;
  t.build(input_of(b).in);
  Slots s(t, b);
  const std::vector<double> cw = class_cw(t);
  std::vector<double> s0(cw.size(), 1.0);
  GlobalCriterion crit;
  crit.s0 = s0.data();
  std::vector<BrokenLanes> broken;
  run_loop(t, s, cw, crit, broken);
  const Reference ref = reference(b, [](int, int, int, double, const double *, double) {
    return false;
  });
  EXPECT_LT(max_force_difference(t, s, ref), 1e-11);
  EXPECT_TRUE(broken.empty());
}

TEST(BondLoop, IrregularSetWithGhostsAndCorrection)
{
  // jittered reference positions: r0 differs bond by bond, partners are scattered, and a
  // third of the block is ghosts of another rank
  for (bool corrected : {false, true}) {
    const Body b = make_body(12, 9, 8, 3.0001, 0.4, 3e-3, 0.66, corrected);
    BondTable t;
    t.build(input_of(b).in);
    EXPECT_LT(t.nown(), t.nslot());
    EXPECT_EQ(t.corrected(), corrected);
    if (BondTable::WIDTH > 1) {
      // scattered partners need their indices, jittered lengths a double per lane
      EXPECT_LT(t.contiguous_share(), 1.0);
      int wide = 0;
      for (const auto &col : t.columns()) wide += (col.kind & BondTable::WIDE) != 0;
      EXPECT_GT(wide, 0);
    }
    Slots s(t, b);
    const std::vector<double> cw = class_cw(t);
    // a threshold between the smallest and largest stretch: some bonds break
    std::vector<double> s0(cw.size(), 2e-3);
    GlobalCriterion crit;
    crit.s0 = s0.data();
    std::vector<BrokenLanes> broken;
    run_loop(t, s, cw, crit, broken);
    const Reference ref = reference(b, [&](int, int, int k, double st, const double *, double) {
      return st > 2e-3 / std::sqrt(b.factor[k]);
    });
    EXPECT_LT(max_force_difference(t, s, ref), 1e-11);
    const auto mine = broken_pairs(t, broken);
    EXPECT_GT(ref.over.size(), 10u);
    EXPECT_LT(ref.over.size(), b.partner.size() / 2);
    // the reference lists a bond at its owned ends
    std::set<std::pair<int, int>> mine_owned;
    for (auto p : mine)
      if (p.first < b.nown) mine_owned.insert(p);
    EXPECT_EQ(mine_owned, ref.over);
  }
}

TEST(BondLoop, ClearedLanesCarryNoForce)
{
  const Body b = make_body(10, 9, 8, 3.0001, 0.2, 3e-3);
  BondTable t;
  t.build(input_of(b).in);
  Slots s(t, b);
  const std::vector<double> cw = class_cw(t);
  std::vector<double> s0(cw.size(), 2e-3);
  GlobalCriterion crit;
  crit.s0 = s0.data();
  std::vector<BrokenLanes> broken;
  run_loop(t, s, cw, crit, broken);
  ASSERT_FALSE(broken.empty());
  // break them as the pair style's second pass does, and run again: no forces from them,
  // and nothing more breaks
  const auto pairs = broken_pairs(t, broken);
  std::set<std::pair<int, int>> gone;
  for (auto p : pairs) gone.insert({std::min(p.first, p.second), std::max(p.first, p.second)});
  for (const auto &br : broken) t.columns()[br.column].mask &= (std::uint16_t) ~br.lanes;
  std::fill(s.fx.begin(), s.fx.end(), 0.0);
  std::fill(s.fy.begin(), s.fy.end(), 0.0);
  std::fill(s.fz.begin(), s.fz.end(), 0.0);
  run_loop(t, s, cw, crit, broken);
  EXPECT_TRUE(broken.empty());
  const Reference ref = reference(
      b,
      [](int, int, int, double, const double *, double) {
        return false;
      },
      gone);
  EXPECT_LT(max_force_difference(t, s, ref), 1e-11);
}

TEST(BondLoop, LocalRateCriterionAndRates)
{
  const Body b = make_body(11, 9, 8, 3.0001, 0.3, 3e-3, 0.7);
  BondTable t;
  t.build(input_of(b).in);
  Slots s(t, b);
  const std::vector<double> cw = class_cw(t);
  const size_t n = s.x.size();
  std::vector<double> vx(n, 0.0), vy(n, 0.0), vz(n, 0.0), gc(n, 0.0), rate(n, 0.0);
  std::vector<double> gc_of(b.nall);
  for (int i = 0; i < b.nall; i++) gc_of[i] = 40.0 + 30.0 * std::fabs(std::sin(0.37 * i));
  for (int p = 0; p < t.nslot(); p++) {
    const int i = t.slot_atom()[p];
    vx[p] = b.v[3 * i], vy[p] = b.v[3 * i + 1], vz[p] = b.v[3 * i + 2], gc[p] = gc_of[i];
  }
  const double k = 1.2e-7 / 50.0;    // s0^2 per G_c: s0 about 1.1e-3
  std::vector<double> half_k(cw.size(), 0.5 * k);
  LocalRateCriterion crit;
  crit.vx = vx.data(), crit.vy = vy.data(), crit.vz = vz.data(), crit.gc = gc.data();
  crit.rate = rate.data();
  crit.half_k = half_k.data();
  std::vector<BrokenLanes> broken;
  run_loop(t, s, cw, crit, broken);

  std::vector<double> rate_ref(b.nown, 0.0);
  const Reference ref =
      reference(b, [&](int i, int j, int q, double st, const double *d, double r) {
        const double dv[3] = {b.v[3 * i] - b.v[3 * j], b.v[3 * i + 1] - b.v[3 * j + 1],
                              b.v[3 * i + 2] - b.v[3 * j + 2]};
        rate_ref[i] =
            std::max(rate_ref[i], (d[0] * dv[0] + d[1] * dv[1] + d[2] * dv[2]) / (r * b.r0[q]));
        return st > 0.0 && st * st > k * 0.5 * (gc_of[i] + gc_of[j]);
      });
  EXPECT_LT(max_force_difference(t, s, ref), 1e-11);
  double worst = 0.0;
  for (int p = 0; p < t.nown(); p++)
    worst = std::max(worst,
                     std::fabs(rate[p] - rate_ref[t.slot_atom()[p]]) /
                         std::max(rate_ref[t.slot_atom()[p]], 1e-300));
  EXPECT_LT(worst, 1e-12);
  const auto mine = broken_pairs(t, broken);
  EXPECT_GT(ref.over.size(), 5u);
  for (auto p : ref.over)
    if (p.first < b.nown) EXPECT_TRUE(mine.count(p)) << p.first << " " << p.second;
  for (auto p : mine)
    if (p.first < b.nown) EXPECT_TRUE(ref.over.count(p)) << p.first << " " << p.second;
}

TEST(BondLoop, CompatCriterionAndNextCriticalStretch)
{
  const Body b = make_body(10, 9, 8, 3.0001, 0.0, 3e-3);
  BondTable t;
  t.build(input_of(b).in);
  Slots s(t, b);
  const std::vector<double> cw = class_cw(t);
  const size_t n = s.x.size();
  std::vector<double> s0(n, 0.0), next(n, -DBL_MAX);
  std::vector<double> s0_of(b.nall);
  for (int i = 0; i < b.nall; i++) s0_of[i] = 1e-3 * (1.0 + 0.5 * std::sin(0.7 * i));
  for (int p = 0; p < t.nslot(); p++) s0[p] = s0_of[t.slot_atom()[p]];
  std::vector<double> s00(cw.size(), 5e-4), alpha(cw.size(), 0.25);
  CompatCriterion crit;
  crit.s0 = s0.data(), crit.s0_next = next.data(), crit.s00 = s00.data(), crit.alpha = alpha.data();
  std::vector<BrokenLanes> broken;
  run_loop(t, s, cw, crit, broken);

  std::vector<double> next_ref(b.nown, -DBL_MAX);
  const Reference ref = reference(b, [&](int i, int j, int, double st, const double *, double) {
    next_ref[i] = std::max(next_ref[i], 5e-4 - 0.25 * st);
    return st > std::min(s0_of[i], s0_of[j]);
  });
  EXPECT_LT(max_force_difference(t, s, ref), 1e-11);
  for (int p = 0; p < t.nown(); p++) EXPECT_NEAR(next[p], next_ref[t.slot_atom()[p]], 1e-15);
  EXPECT_GT(ref.over.size(), 5u);
  EXPECT_EQ(broken_pairs(t, broken), ref.over);
}

TEST(BondLoop, EnergyPassMatchesPlainLoop)
{
  const Body b = make_body(10, 8, 7, 3.0001, 0.3, 2e-3, 0.7, true);
  BondTable t;
  t.build(input_of(b).in);
  Slots s(t, b);
  const std::vector<double> cw = class_cw(t);
  double energy = 0.0;
  bond_energy_loop(t, s.view, cw.data(),
                   [&](int pi, int pj, double ei, double ej, double, const double *) {
                     energy += ei;
                     if (pj < t.nown()) energy += ej;
                   });
  const Reference ref = reference(b, [](int, int, int, double, const double *, double) {
    return false;
  });
  EXPECT_NEAR(energy, ref.energy, 1e-12 * ref.energy);
}

// the loop's own energy and virial (the steps that tally them globally) against the scalar
// pass, on a set with ghosts and a correction; the forces are those of the loop without them
TEST(BondLoop, EnergyAndVirialInTheLoop)
{
  const Body b = make_body(11, 9, 8, 3.0001, 0.3, 2e-3, 0.7, true);
  BondTable t;
  t.build(input_of(b).in);
  Slots s(t, b), plain(t, b);
  const std::vector<double> cw = class_cw(t);
  std::vector<double> s0(cw.size(), 1.0);
  GlobalCriterion crit;
  crit.s0 = s0.data();
  std::vector<BrokenLanes> broken;
  BondEnergy ev;
  bond_loop<true, true>(t, s.view, cw.data(), crit, broken, &ev);
  bond_loop<true, false>(t, plain.view, cw.data(), crit, broken);
  EXPECT_EQ(s.fx, plain.fx);    // bit for bit
  EXPECT_EQ(s.fz, plain.fz);
  double energy = 0.0, virial[6] = {0, 0, 0, 0, 0, 0};
  bond_energy_loop(t, s.view, cw.data(),
                   [&](int, int pj, double ei, double ej, double fpair, const double *d) {
                     const int ends = pj < t.nown() ? 2 : 1;
                     energy += 0.5 * (ei + (ends == 2 ? ej : 0.0));
                     const double v[6] = {d[0] * d[0], d[1] * d[1], d[2] * d[2],
                                          d[0] * d[1], d[0] * d[2], d[1] * d[2]};
                     for (int k = 0; k < 6; k++) virial[k] += 0.5 * ends * v[k] * fpair;
                   });
  EXPECT_GT(energy, 0.0);
  EXPECT_NEAR(ev.energy, energy, 1e-12 * energy);
  double vmax = 0.0;
  for (double v : virial) vmax = std::max(vmax, std::fabs(v));
  for (int k = 0; k < 6; k++) EXPECT_NEAR(ev.virial[k], virial[k], 1e-12 * vmax) << k;
}

TEST(StableTimeStep, StiffnessSumsAreEachBondCountedAtItsOwnedEnds)
{
  // irregular set, ghosts, micro-modulus factors: the table's sums against the bond list
  for (bool corrected : {false, true}) {
    const Body b = make_body(12, 9, 8, 3.0001, 0.4, 3e-3, 0.66, corrected);
    BondTable t;
    t.build(input_of(b).in);
    Slots s(t, b);
    const std::vector<double> cw = class_cw(t);
    std::vector<double> sum(t.nown());
    bond_stiffness_sums(t, s.vol.data(), cw.data(), sum.data());
    double worst = 0.0;
    for (int p = 0; p < t.nown(); p++) {
      const int i = t.slot_atom()[p];
      double expect = 0.0;
      for (int k = b.start[i]; k < b.start[i + 1]; k++)
        expect += C * b.weight[k] * b.factor[k] * b.vol[b.partner[k]] / b.r0[k];
      ASSERT_GT(expect, 0.0);
      worst = std::max(worst, std::fabs(sum[p] - expect) / expect);
    }
    EXPECT_LT(worst, 1e-12);
  }
}

TEST(StableTimeStep, ContinuumLimitOfThePMBBody)
{
  // An interior point of a simple cubic lattice with m = delta / h = 6, c of the 3d PMB
  // (nu = 1/4): sum_j V_j c / |xi| tends to c 2 pi delta^2 = 24 E / delta^2, so the stable
  // step tends to delta / (c0 sqrt(12)) = 0.289 m h / c0 (0.87 h / c0 at m = 3)
  const double E = 500e9, rho = 4750.0, h = 1e-4, m = 6.0, delta = m * h;
  const double c = micro_modulus_3d(E, delta);
  EXPECT_NEAR(c * 2.0 * M_PI * delta * delta, 24.0 * E / (delta * delta),
              1e-9 * 24.0 * E / (delta * delta));
  double sum = 0.0;
  const int reach = (int) m;
  for (int i = -reach; i <= reach; i++)
    for (int j = -reach; j <= reach; j++)
      for (int k = -reach; k <= reach; k++) {
        const double r = h * std::sqrt((double) (i * i + j * j + k * k));
        if (r == 0.0 || r > delta) continue;
        sum += c * h * h * h / r;
      }
  const double dt = pmb_stable_time_step(rho, sum);
  const double continuum = delta / (std::sqrt(E / rho) * std::sqrt(12.0));
  // the lattice sum of 1/r over the sphere is within a few per cent of the integral
  EXPECT_NEAR(dt / continuum, 1.0, 0.05);
  // the exact relation, and a point without bonds
  EXPECT_DOUBLE_EQ(pmb_stable_time_step(rho, 8.0 * rho), 0.5);
  EXPECT_TRUE(std::isinf(pmb_stable_time_step(rho, 0.0)));
}
