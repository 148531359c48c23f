/* -*- c++ -*- ----------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)

   Pure geometry and arithmetic of the virtual strain gauge of compute shpb/gauge:
   which particles the two ends of a foil gauge bonded to the specimen average over, and
   the gauge strain from their mean displacements. Nothing here depends on LAMMPS
   (tests/unit/test_shpb_gauge_kernel.cpp).

   He et al., section 2: a BF120-3AA gauge (3 mm grid) at the disc centre measures the
   strain along the tension direction, perpendicular to the loading; Fig. 5 takes the
   strain rate from the slope of its strain-time curve.
------------------------------------------------------------------------- */

#ifndef PERI_SHPB_SHPB_GAUGE_KERNEL_H
#define PERI_SHPB_SHPB_GAUGE_KERNEL_H

#include <cmath>

namespace PeriShpb {

// A particle whose distance from a slab or strip centre equals the half-width up to this
// fraction of the half-width counts as inside: lattice planes that lie exactly on a slab
// boundary are then all in, instead of in or out by the round-off of their coordinates.
constexpr double GAUGE_EDGE_TOLERANCE = 1e-9;

enum class GaugeFace { NONE, LO, HI };

struct GaugeGeometry {
  int direction = 0;                   // axis d the gauge measures along (0 = x, 1 = y, 2 = z)
  int normal = 2;                      // axis normal to the specimen face the gauge lies on
  GaugeFace face = GaugeFace::NONE;    // which face along 'normal' it is bonded to
  double center[3] = {0.0, 0.0, 0.0};
  double length = 0.0;    // nominal gauge length L
  double width = 0.0;     // half-thickness W of the end slabs, the lateral strip and the face layer
  double face_lo = 0.0, face_hi = 0.0;    // extreme reference coordinates along 'normal'
};

// The in-plane axis t across the gauge: neither the gauge direction nor the face normal.
// -1 if direction and normal are the same axis (no gauge plane).
inline int gauge_lateral_axis(int direction, int normal)
{
  if (direction == normal || direction < 0 || direction > 2 || normal < 0 || normal > 2) return -1;
  return 3 - direction - normal;
}

inline bool gauge_within(double distance, double halfwidth)
{
  return std::fabs(distance) <= halfwidth * (1.0 + GAUGE_EDGE_TOLERANCE);
}

// True if reference position x0 lies in the gauge's lateral strip |x0_t - c_t| <= W and, for a
// gauge bonded to a face, within W of that face (by reference position).
inline bool gauge_in_footprint(const GaugeGeometry &g, const double *x0)
{
  const int t = gauge_lateral_axis(g.direction, g.normal);
  if (t < 0) return false;
  if (!gauge_within(x0[t] - g.center[t], g.width)) return false;
  if (g.face == GaugeFace::LO) return gauge_within(x0[g.normal] - g.face_lo, g.width);
  if (g.face == GaugeFace::HI) return gauge_within(g.face_hi - x0[g.normal], g.width);
  return true;
}

// Which end slab reference position x0 belongs to: bit 1 = the slab |x0_d - (c_d + L/2)| <= W,
// bit 0 = the slab |x0_d - (c_d - L/2)| <= W (both bits if the slabs overlap, L < 2W), 0 = none.
inline int gauge_slabs(const GaugeGeometry &g, const double *x0)
{
  if (!gauge_in_footprint(g, x0)) return 0;
  const int d = g.direction;
  const double half = 0.5 * g.length;
  int bits = 0;
  if (gauge_within(x0[d] - (g.center[d] + half), g.width)) bits |= 2;
  if (gauge_within(x0[d] - (g.center[d] - half), g.width)) bits |= 1;
  return bits;
}

// Per-slab sums a rank accumulates and MPI_Allreduce adds up: index 0 = the slab at c_d - L/2,
// 1 = the slab at c_d + L/2. Laid out as one array of doubles so that one reduction does it.
// Besides the means, each slab's sums of xi^2 and u xi give the least-squares line u(xi)
// through its particles, so that the displacement can be read at the gauge end itself.
struct GaugeSums {
  enum {
    U_MINUS,
    U_PLUS,
    X0_MINUS,
    X0_PLUS,
    N_MINUS,
    N_PLUS,
    XX_MINUS,
    XX_PLUS,
    UX_MINUS,
    UX_PLUS,
    SIZE
  };
  double v[SIZE] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};

  // Add a particle of reference coordinate xi_d = x0_d - c_d (relative to the gauge centre,
  // so that the span keeps its digits far from the origin) and displacement u_d.
  void add(int slabs, double xi_d, double u_d)
  {
    for (int k = 0; k < 2; k++)
      if (slabs & (1 << k)) {
        v[U_MINUS + k] += u_d;
        v[X0_MINUS + k] += xi_d;
        v[N_MINUS + k] += 1.0;
        v[XX_MINUS + k] += xi_d * xi_d;
        v[UX_MINUS + k] += u_d * xi_d;
      }
  }
  bool complete() const { return v[N_MINUS] > 0.0 && v[N_PLUS] > 0.0; }
  // mean u_d at c + L/2 minus mean u_d at c - L/2
  double displacement_difference() const { return v[U_PLUS] / v[N_PLUS] - v[U_MINUS] / v[N_MINUS]; }
  // reference distance between the centroids of the two slabs along d: the length over which
  // the displacement difference is measured; L when the slabs are symmetric about c_d +- L/2
  double span() const { return v[X0_PLUS] / v[N_PLUS] - v[X0_MINUS] / v[N_MINUS]; }

  // The displacement of slab k (0: minus, 1: plus) at reference coordinate xi on its
  // least-squares line; false if its particles do not spread along d (one lattice plane):
  // then only the slab's mean is known.
  bool displacement_at(int k, double xi, double &u) const
  {
    const double n = v[N_MINUS + k], sx = v[X0_MINUS + k], sxx = v[XX_MINUS + k];
    const double su = v[U_MINUS + k], sux = v[UX_MINUS + k];
    const double spread = n * sxx - sx * sx;    // n^2 times the variance of xi
    if (!(n > 1.0) || !(spread > 1e-12 * n * sxx)) return false;
    const double slope = (n * sux - sx * su) / spread;
    u = su / n + slope * (xi - sx / n);
    return true;
  }

  // Strain of a gauge of length L: the displacements read at the gauge ends +-L/2 from each
  // slab's line, so that the reading does not depend on where the lattice planes fall
  // relative to the ends; where a slab holds one plane only, its mean over the span of the
  // slab centroids (the reading of a lattice-aligned gauge).
  double strain(double length) const
  {
    double minus, plus;
    if (displacement_at(0, -0.5 * length, minus) && displacement_at(1, 0.5 * length, plus))
      return (plus - minus) / length;
    return displacement_difference() / span();
  }
  // the length the strain is measured over: L, or the span of the slab centroids
  double measured_length(double length) const
  {
    double u;
    return displacement_at(0, -0.5 * length, u) && displacement_at(1, 0.5 * length, u) ? length
                                                                                       : span();
  }
};

// Engineering strain of the gauge: displacement difference over the reference span.
inline double gauge_strain(double displacement_difference, double span)
{
  return displacement_difference / span;
}

}    // namespace PeriShpb

#endif
