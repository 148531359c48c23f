/* ----------------------------------------------------------------------
   PERI-SHPB: the sampled true surface of a disc specimen (see shpb_specimen_surface.h).
------------------------------------------------------------------------- */

#include "shpb_specimen_surface.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace PeriShpb {

DiscSurface::DiscSurface(int dim, double c1, double c2, double radius, double lo, double hi,
                         double flat_angle) :
    dim_(dim),
    c1_(c1), c2_(c2), radius_(radius), lo_(lo), hi_(hi), flat_angle_(flat_angle)
{
  if (dim < 0 || dim > 2) throw std::invalid_argument("disc surface: axis must be x, y or z");
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw std::invalid_argument("disc surface: radius must be > 0");
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi))
    throw std::invalid_argument("disc surface: the extent along the axis must have hi > lo");
  if (!std::isfinite(c1) || !std::isfinite(c2))
    throw std::invalid_argument("disc surface: the centre must be finite");
  if (!(flat_angle >= 0.0 && flat_angle < 2.0))
    throw std::invalid_argument("disc surface: the flat angle must be in [0, 2) radians");
}

double DiscSurface::centre(int axis) const
{
  // c1, c2 are the two coordinates other than dim, in x, y, z order
  const int first = dim_ == 0 ? 1 : 0;
  return axis == first ? c1_ : c2_;
}

double DiscSurface::pole(int load_axis, int side) const
{
  return centre(load_axis) - side * radius_ * std::cos(0.5 * flat_angle_);
}

namespace {

  // The number of pieces of at most `spacing` that cover `length`: a length that is a whole
  // number of spacings to round-off is that many pieces. The spacing comes from a sum over the
  // particles, whose last bits depend on the number of ranks: a plain ceil made the 5 mm disc
  // 50 rows of points on one rank and 51 on two (the contact then differed by 2e-6 before any
  // damage and 0.18% at the peak).
  long intervals(double length, double spacing)
  {
    return std::max(1L, (long) std::ceil(length / spacing * (1.0 - 1e-9)));
  }

}    // namespace

std::vector<SurfaceSample> DiscSurface::facing(int load_axis, int side, double sector_angle,
                                               double spacing) const
{
  if (load_axis == dim_ || load_axis < 0 || load_axis > 2)
    throw std::invalid_argument("disc surface: the loading axis must be across the disc axis");
  if (side != 1 && side != -1) throw std::invalid_argument("disc surface: side must be +1 or -1");
  if (!(spacing > 0.0)) throw std::invalid_argument("disc surface: spacing must be > 0");
  const double alpha = 0.5 * flat_angle_;
  if (!(sector_angle > alpha && sector_angle <= 0.5 * 3.14159265358979323846))
    throw std::invalid_argument("disc surface: the sector must lie between the flat's half "
                                "angle and 90 degrees");
  const int t_axis = 3 - dim_ - load_axis;
  const double cb = centre(load_axis), ct = centre(t_axis);

  const long nz = intervals(hi_ - lo_, spacing);
  const double dz = (hi_ - lo_) / (double) nz;
  std::vector<SurfaceSample> samples;
  auto add_row = [&](double b, double t, double projected_width) {
    for (long k = 0; k < nz; k++) {
      SurfaceSample s;
      s.position[dim_] = lo_ + (k + 0.5) * dz;
      s.position[load_axis] = b;
      s.position[t_axis] = t;
      s.area = projected_width * dz;
      s.transverse = t - ct;
      samples.push_back(s);
    }
  };

  // the flat: b fixed, uniform in t
  if (alpha > 0.0) {
    const double half = radius_ * std::sin(alpha);
    const long n = intervals(2.0 * half, spacing);
    const double dt = 2.0 * half / (double) n;
    for (long j = 0; j < n; j++)
      add_row(cb - side * radius_ * std::cos(alpha), ct - half + (j + 0.5) * dt, dt);
  }
  // the arcs, phi from the pole: b = cb - side R cos phi, t = ct +- R sin phi; a piece
  // [phi1, phi2] projects onto R (sin phi2 - sin phi1) of the face
  const double arc = radius_ * (sector_angle - alpha);
  const long n = intervals(arc, spacing);
  const double dphi = (sector_angle - alpha) / (double) n;
  for (int sign : {-1, 1})
    for (long j = 0; j < n; j++) {
      const double p1 = alpha + j * dphi, p2 = p1 + dphi, p = 0.5 * (p1 + p2);
      add_row(cb - side * radius_ * std::cos(p), ct + sign * radius_ * std::sin(p),
              radius_ * (std::sin(p2) - std::sin(p1)));
    }
  return samples;
}

double spread_weight(double distance, double support)
{
  const double r = distance / support;
  if (!(r < 1.0)) return 0.0;
  const double m = 1.0 - r;
  return m * m * m * m * (4.0 * r + 1.0);
}

double carried_share(double intact_fraction, double transverse_sq, double departed)
{
  if (transverse_sq > departed * departed) return 0.0;
  return std::min(std::max(intact_fraction, 0.0), 1.0);
}

}    // namespace PeriShpb
