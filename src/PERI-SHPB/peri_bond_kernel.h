/* -*- c++ -*- ----------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)

   The bond loop over a BondTable (peri_bond_table.h), written once for every vector width
   (peri_simd.h) and every breaking criterion. Nothing here depends on LAMMPS
   (tests/unit/test_peri_bond_table.cpp checks it against a plain loop).

   Per bond, with xi = x_i - x_j, r = |xi|, reference length r0 and stretch s = r/r0 - 1:
     force density on i     f_i += -c w G V_j (1/r0 - 1/r) xi          (Eq 3.7: c s V_j / r)
     force density on j     f_j -= -c w G V_i (1/r0 - 1/r) xi
   so a bond costs one reciprocal square root (1/r0 is one IEEE division, which the loop's
   latency hides); s = r (1/r0 - 1/r) follows from it for the breaking test. (A bond at rest has a stretch of round-off size, ~1e-16,
   and a force to match.) The criterion decides which lanes break; they are returned, not
   acted on: the caller's second pass over them does the bookkeeping and clears their mask
   bits.
------------------------------------------------------------------------- */

#ifndef PERI_SHPB_PERI_BOND_KERNEL_H
#define PERI_SHPB_PERI_BOND_KERNEL_H

#include "peri_bond_table.h"
#include "peri_pmb_kernels.h"
#include "peri_simd.h"

#include <cfloat>
#include <cmath>
#include <vector>

// the bond loop's pieces must be inlined into it: out of line, a column's vectors go through
// memory (the compiler's heuristics do not always see that)
#if defined(__GNUC__)
#define PERI_SHPB_ALWAYS_INLINE __attribute__((always_inline)) inline
#define PERI_SHPB_LAMBDA_INLINE __attribute__((always_inline))
#else
#define PERI_SHPB_ALWAYS_INLINE inline
#define PERI_SHPB_LAMBDA_INLINE
#endif

namespace PeriShpb {

// per-slot arrays of the loop (BondTable::slot_atom order), each with WIDTH entries of
// padding at the end
struct BondSlots {
  const double *x = nullptr, *y = nullptr, *z = nullptr;    // positions
  const double *vol = nullptr;                              // volumes
  double *fx = nullptr, *fy = nullptr, *fz = nullptr;       // force densities, accumulated
};

// energy and virial of the bonds a loop evaluated, as a full neighbor list tallies them
// (each end's share: ev_tally_full's halves): energy = sum over bond ends of V_other w / 2,
// virial_ab = sum over bond ends of del_a del_b fpair / 2
struct BondEnergy {
  double energy = 0.0;
  double virial[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
};

// lanes that broke in one column: the column, the slot of its chunk's lane 0, the lanes
struct BrokenLanes {
  int column;
  int first;
  unsigned lanes;
};

namespace bond_access {
  using simd::Mask;
  using simd::Vec;

  // partners of a column at consecutive slots j, j+1, ...
  struct Contiguous {
    Mask m;
    int j;
    // the lanes whose partner is owned (slot below nown)
    Mask owned(int nown) const
    {
      const int n = nown - j;
      return m & simd::first_lanes(n < 0 ? 0 : (n > simd::WIDTH ? simd::WIDTH : n));
    }
    Vec load(const double *a) const { return Vec::load(m, a + j); }
    void add(double *a, Vec v) const { (Vec::load(m, a + j) + v).store(m, a + j); }
    void max(double *a, Vec v) const { simd::max(Vec::load(m, a + j), v).store(m, a + j); }
  };
  // partners anywhere (distinct within the column)
  struct Gathered {
    Mask m;
    const int *index;
    Mask owned(int nown) const { return simd::index_below(m, index, nown); }
    Vec load(const double *a) const { return Vec::gather(m, a, index); }
    void add(double *a, Vec v) const { (Vec::gather(m, a, index) + v).scatter(m, a, index); }
    void max(double *a, Vec v) const
    {
      simd::max(Vec::gather(m, a, index), v).scatter(m, a, index);
    }
  };
}    // namespace bond_access

// what the criteria see of a bond
struct BondGeometry {
  simd::Vec dx, dy, dz;    // x_i - x_j
  simd::Vec s;             // stretch
  simd::Vec inv_r, inv_r0;
};

/* ----------------------------------------------------------------------
   Breaking criteria. Each holds per-slot arrays of its own and per-class coefficients, and
   has: a per-chunk state of the lanes (Lanes, begin/end), and bond() returning the lanes
   that break. crit is the bond's critical-stretch scale 1/sqrt(G) (1 without a correction).
------------------------------------------------------------------------- */

// s > s0 of the type pair (Eq 3.6; s0 from the global rate's G_c, Eq 3.5)
struct GlobalCriterion {
  const double *s0 = nullptr;    // per weight class
  struct Lanes {};
  Lanes begin(simd::Mask, int) const { return {}; }
  void end(const Lanes &, simd::Mask, int) const {}
  template <class Access>
  simd::Mask bond(Lanes &, const Access &, simd::Mask m, const BondGeometry &b, int cls,
                  simd::Vec crit) const
  {
    return m & (b.s > simd::Vec::set1(s0[cls]) * crit);
  }
};

// local strain rate: s^2 > s0^2 = K (G_c,i + G_c,j) / 2 with G_c of each end's own rate;
// tracks the largest stretch rate ds/dt = (xi . dv) / (r r0) of each end's intact bonds
struct LocalRateCriterion {
  const double *vx = nullptr, *vy = nullptr, *vz = nullptr;    // per slot
  const double *gc = nullptr;                                  // per slot
  double *rate = nullptr;            // per slot: largest stretch rate, -DBL_MAX to start
  const double *half_k = nullptr;    // per weight class: s0^2 / G_c / 2
  struct Lanes {
    simd::Vec vx, vy, vz, gc, rate;
  };
  Lanes begin(simd::Mask lanes, int p) const
  {
    using simd::Vec;
    return {Vec::load(lanes, vx + p), Vec::load(lanes, vy + p), Vec::load(lanes, vz + p),
            Vec::load(lanes, gc + p), Vec::set1(-DBL_MAX)};
  }
  void end(const Lanes &st, simd::Mask lanes, int p) const
  {
    simd::max(simd::Vec::load(lanes, rate + p), st.rate).store(lanes, rate + p);
  }
  template <class Access>
  simd::Mask bond(Lanes &st, const Access &j, simd::Mask m, const BondGeometry &b, int cls,
                  simd::Vec crit) const
  {
    using simd::Vec;
    const Vec dvx = st.vx - j.load(vx), dvy = st.vy - j.load(vy), dvz = st.vz - j.load(vz);
    const Vec sdot = stretch_rate(b.dx, b.dy, b.dz, dvx, dvy, dvz, b.inv_r, b.inv_r0);
    const Vec seen = simd::select(m, sdot, Vec::set1(-DBL_MAX));
    st.rate = simd::max(st.rate, seen);
    j.max(rate, seen);
    const Vec gc_sum = st.gc + j.load(gc);
    const Vec limit = Vec::set1(half_k[cls]) * gc_sum * crit * crit;
    return m & (b.s > Vec::zero()) & (b.s * b.s > limit);
  }
};

// pair_style peri/pmb's adaptive criterion: s > min(s0_i, s0_j) of the previous step, and
// s0 of the next step = max over intact bonds of s00 - alpha s
struct CompatCriterion {
  const double *s0 = nullptr;                       // per slot, this step
  double *s0_next = nullptr;                        // per slot, -DBL_MAX to start
  const double *s00 = nullptr, *alpha = nullptr;    // per weight class
  struct Lanes {
    simd::Vec s0, next;
  };
  Lanes begin(simd::Mask lanes, int p) const
  {
    return {simd::Vec::load(lanes, s0 + p), simd::Vec::set1(-DBL_MAX)};
  }
  void end(const Lanes &st, simd::Mask lanes, int p) const
  {
    simd::max(simd::Vec::load(lanes, s0_next + p), st.next).store(lanes, s0_next + p);
  }
  template <class Access>
  simd::Mask bond(Lanes &st, const Access &j, simd::Mask m, const BondGeometry &b, int cls,
                  simd::Vec) const
  {
    using simd::Vec;
    const Vec candidate = simd::fnma(Vec::set1(alpha[cls]), b.s, Vec::set1(s00[cls]));
    const Vec seen = simd::select(m, candidate, Vec::set1(-DBL_MAX));
    st.next = simd::max(st.next, seen);
    j.max(s0_next, seen);
    return m & (b.s > simd::min(st.s0, j.load(s0)));
  }
};

/* ---------------------------------------------------------------------- */

// what the loop reads, as plain pointers it can keep in registers
struct BondLoopData {
  const double *__restrict x, *__restrict y, *__restrict z, *__restrict vol;
  double *fx, *fy, *fz;
  const BondTable::Column *__restrict cols;
  const int *__restrict jindex;
  const float *__restrict r0_offset;
  const double *__restrict wide_r0, *__restrict factor;
  const float *__restrict crit;
  const double *__restrict cw;
  int nown;
};

// a break found by the loop, recorded out of its way
[[gnu::noinline]] inline void record_break(std::vector<BrokenLanes> &broken, int c, int first,
                                           unsigned lanes)
{
  broken.push_back({c, first, lanes});
}

// one column, in two halves: geometry and bond force (no memory written), then the partner
// updates and the criterion; the loop interleaves the first halves of two columns, whose
// long chains (the reciprocal square root) would otherwise leave the core idle
template <bool CORRECTED, class Access> struct ColumnWork {
  Access j;
  int c, cls;
  BondGeometry b;
  simd::Vec g, crit, modulus, r0;

  PERI_SHPB_ALWAYS_INLINE ColumnWork(const BondLoopData &d, int c_, const Access &j_,
                                     const simd::Vec (&xi)[4]) :
      j(j_),
      c(c_), cls(d.cols[c_].cls)
  {
    using simd::Vec;
    constexpr int W = simd::WIDTH;
    b.dx = xi[0] - j.load(d.x);
    b.dy = xi[1] - j.load(d.y);
    b.dz = xi[2] - j.load(d.z);
    // lanes without a bond may hold anything, infinities included: every use is masked
    const Vec rsq = squared_length(b.dx, b.dy, b.dz);
    b.inv_r = simd::rsqrt(rsq);
    const BondTable::Column &col = d.cols[c];
    r0 = (col.kind & BondTable::WIDE)
        ? Vec::load(d.wide_r0 + col.wide)
        : Vec::set1(col.r0) + Vec::load(simd::first_lanes(W), d.r0_offset + (size_t) c * W);
    b.inv_r0 = Vec::set1(1.0) / r0;
    const Vec s_over_r = b.inv_r0 - b.inv_r;
    b.s = stretch_from(s_over_r, rsq, b.inv_r);
    modulus = Vec::set1(d.cw[cls]);
    crit = Vec::set1(1.0);
    if (CORRECTED) {
      modulus = modulus * Vec::load(d.factor + (size_t) c * W);
      crit = Vec::load(simd::first_lanes(W), d.crit + (size_t) c * W);
    }
    // c w G (1/r0 - 1/r), zero in lanes without a bond (whatever they hold)
    g = simd::select(j.m, modulus * s_over_r, Vec::zero());
  }

  // EV: ev[0] accumulates the energy, ev[1..6] the virial (see BondEnergy)
  template <bool EV, class Criterion>
  PERI_SHPB_ALWAYS_INLINE void finish(const BondLoopData &d, const simd::Vec (&xi)[4],
                                      simd::Vec (&fi)[3], simd::Vec (&ev)[7],
                                      typename Criterion::Lanes &lanes, const Criterion &criterion,
                                      int first, std::vector<BrokenLanes> &broken) const
  {
    using simd::Vec;
    const Vec vj = j.load(d.vol);
    const Vec gi = g * vj, gj = g * xi[3];
    fi[0] = simd::fnma(b.dx, gi, fi[0]);
    fi[1] = simd::fnma(b.dy, gi, fi[1]);
    fi[2] = simd::fnma(b.dz, gi, fi[2]);
    j.add(d.fx, b.dx * gj);
    j.add(d.fy, b.dy * gj);
    j.add(d.fz, b.dz * gj);
    if (EV) {
      // the owned end i always counts; j only if it is owned too (a ghost's owner counts it)
      const simd::Mask jown = j.owned(d.nown);
      const Vec w = simd::select(j.m, Vec::set1(0.5) * modulus * b.s * b.s * r0, Vec::zero());
      ev[0] = simd::fma(Vec::set1(0.5) * w, vj + simd::select(jown, xi[3], Vec::zero()), ev[0]);
      const Vec q = Vec::set1(-0.5) * gi * xi[3] *
          simd::select(jown, Vec::set1(2.0), Vec::set1(1.0));    // del del fpair / 2
      ev[1] = simd::fma(b.dx * b.dx, q, ev[1]);
      ev[2] = simd::fma(b.dy * b.dy, q, ev[2]);
      ev[3] = simd::fma(b.dz * b.dz, q, ev[3]);
      ev[4] = simd::fma(b.dx * b.dy, q, ev[4]);
      ev[5] = simd::fma(b.dx * b.dz, q, ev[5]);
      ev[6] = simd::fma(b.dy * b.dz, q, ev[6]);
    }
    const simd::Mask breaks = criterion.bond(lanes, j, j.m, b, cls, crit);
    if (simd::any(breaks)) record_break(broken, c, first, breaks.bits());
  }
};

// The bond forces of every intact bond of the table, accumulated into a.fx/fy/fz, and the
// lanes the criterion breaks (appended to broken). cw: c w of each weight class. EV: also the
// energy and virial, added to *ev (the forces are the same either way).
template <bool CORRECTED, bool EV = false, class Criterion>
void bond_loop(const BondTable &table, const BondSlots &a, const double *cw,
               const Criterion &criterion, std::vector<BrokenLanes> &broken,
               BondEnergy *ev = nullptr)
{
  using simd::Mask;
  using simd::Vec;
  using Contiguous = bond_access::Contiguous;
  using Gathered = bond_access::Gathered;
  const BondLoopData d{a.x,
                       a.y,
                       a.z,
                       a.vol,
                       a.fx,
                       a.fy,
                       a.fz,
                       table.columns().data(),
                       table.jindex().data(),
                       table.r0_offset().data(),
                       table.wide_r0().data(),
                       CORRECTED ? table.factor().data() : nullptr,
                       CORRECTED ? table.crit_scale().data() : nullptr,
                       cw,
                       table.nown()};
  const Criterion crit = criterion;    // a local copy: its pointers stay in registers
  Vec acc[7];
  for (Vec &v : acc) v = Vec::zero();
  for (const BondTable::Chunk &ch : table.chunks()) {
    const int p = ch.first;
    const Mask lanes = simd::first_lanes(ch.lanes);
    const Vec xi[4] = {Vec::load(lanes, d.x + p), Vec::load(lanes, d.y + p),
                       Vec::load(lanes, d.z + p), Vec::load(lanes, d.vol + p)};
    Vec fi[3] = {Vec::zero(), Vec::zero(), Vec::zero()};
    typename Criterion::Lanes st = crit.begin(lanes, p);
    // one column of either kind
    auto single = [&](int k) PERI_SHPB_LAMBDA_INLINE {
      const BondTable::Column &col = d.cols[k];
      const Mask m = Mask::from_bits(col.mask);
      if (!(col.kind & BondTable::GATHER))
        ColumnWork<CORRECTED, Contiguous>(d, k, Contiguous{m, col.j}, xi)
            .template finish<EV>(d, xi, fi, acc, st, crit, p, broken);
      else
        ColumnWork<CORRECTED, Gathered>(d, k, Gathered{m, d.jindex + col.j}, xi)
            .template finish<EV>(d, xi, fi, acc, st, crit, p, broken);
    };
    int c = ch.col_begin;
    for (; c + 1 < ch.col_end; c += 2) {
      const BondTable::Column &c0 = d.cols[c], &c1 = d.cols[c + 1];
      if (!(c0.kind & BondTable::GATHER) && !(c1.kind & BondTable::GATHER)) {
        const ColumnWork<CORRECTED, Contiguous> w0(d, c, Contiguous{Mask::from_bits(c0.mask), c0.j},
                                                   xi);
        const ColumnWork<CORRECTED, Contiguous> w1(d, c + 1,
                                                   Contiguous{Mask::from_bits(c1.mask), c1.j}, xi);
        w0.template finish<EV>(d, xi, fi, acc, st, crit, p, broken);
        w1.template finish<EV>(d, xi, fi, acc, st, crit, p, broken);
      } else {
        single(c);
        single(c + 1);
      }
    }
    if (c < ch.col_end) single(c);
    const Contiguous own{lanes, p};
    own.add(d.fx, fi[0]);
    own.add(d.fy, fi[1]);
    own.add(d.fz, fi[2]);
    crit.end(st, lanes, p);
  }
  if (EV) {
    for (int l = 0; l < simd::WIDTH; l++) {
      ev->energy += acc[0].lane(l);
      for (int k = 0; k < 6; k++) ev->virial[k] += acc[k + 1].lane(l);
    }
  }
}

/* ----------------------------------------------------------------------
   Energies and virials (a separate scalar pass, on the steps that tally them): for each
   intact bond, tally(pi, pj, e_i, e_j, fpair, xi) with e_i = V_j w and e_j = V_i w, where
   w = c w G s^2 r0 / 2 is the bond micro-potential (Eq 3.3), and fpair = -c w G V_i V_j s / r
   (ev_tally_full halves both, as a full neighbor list needs)
------------------------------------------------------------------------- */

template <class Tally>
void bond_energy_loop(const BondTable &table, const BondSlots &a, const double *cw, Tally &&tally)
{
  constexpr int W = simd::WIDTH;
  const auto &cols = table.columns();
  const double *factor = table.corrected() ? table.factor().data() : nullptr;
  for (const BondTable::Chunk &ch : table.chunks())
    for (int c = ch.col_begin; c < ch.col_end; c++)
      for (int l = 0; l < W; l++) {
        if (!(cols[c].mask & (1u << l))) continue;
        const int pi = ch.first + l, pj = table.partner(c, l);
        const double del[3] = {a.x[pi] - a.x[pj], a.y[pi] - a.y[pj], a.z[pi] - a.z[pj]};
        const double r = std::sqrt(squared_length(del[0], del[1], del[2]));
        // (r - r0) / r0: no offset from the rounding of 1/r0, so that the virial of many
        // bonds does not sum a bias
        const double bond_r0 = table.r0(c, l);
        const double s = (r - bond_r0) / bond_r0;
        const double modulus = cw[cols[c].cls] * (factor ? factor[(size_t) c * W + l] : 1.0);
        const double w = pmb_bond_energy(modulus, s, bond_r0);
        const double fpair = -modulus * s / r * a.vol[pi] * a.vol[pj];
        tally(pi, pj, w * a.vol[pj], w * a.vol[pi], fpair, del);
      }
}

/* ----------------------------------------------------------------------
   Per owned slot, the sum over its intact bonds of V_j c w G / r0: the stiffness that bounds
   the stable time step (pmb_stable_time_step). A bond between two owned particles is stored
   once and counts at both ends; a bond to a ghost counts at the owned end (the ghost's owner
   counts it from its side). sum: table.nown() entries, overwritten.
------------------------------------------------------------------------- */

inline void bond_stiffness_sums(const BondTable &table, const double *vol, const double *cw,
                                double *sum)
{
  constexpr int W = simd::WIDTH;
  const auto &cols = table.columns();
  const double *factor = table.corrected() ? table.factor().data() : nullptr;
  const int nown = table.nown();
  for (int p = 0; p < nown; p++) sum[p] = 0.0;
  for (const BondTable::Chunk &ch : table.chunks())
    for (int c = ch.col_begin; c < ch.col_end; c++)
      for (int l = 0; l < W; l++) {
        if (!(cols[c].mask & (1u << l))) continue;
        const int pi = ch.first + l, pj = table.partner(c, l);
        const double k =
            cw[cols[c].cls] * (factor ? factor[(size_t) c * W + l] : 1.0) / table.r0(c, l);
        sum[pi] += k * vol[pj];
        if (pj < nown) sum[pj] += k * vol[pi];
      }
}

}    // namespace PeriShpb

#endif
