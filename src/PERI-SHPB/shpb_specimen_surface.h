/* -*- c++ -*- ----------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)

   The true surface of a cylindrical specimen (a Brazilian disc, optionally with loading
   flats), sampled where it faces a bar, and the kernel that spreads a surface point over
   the particles around it. No LAMMPS dependency (tests/unit/test_contact.cpp).
------------------------------------------------------------------------- */

#ifndef PERI_SHPB_SPECIMEN_SURFACE_H
#define PERI_SHPB_SPECIMEN_SURFACE_H

#include <vector>

namespace PeriShpb {

struct SurfaceSample {
  double position[3];    // on the true surface (m)
  double area;           // its share of the surface, projected on the bar face (m^2)
  double transverse;     // in-plane coordinate across the loading axis, from the pole (m)
};

// The lateral surface of a cylinder given as LAMMPS's `region cylinder dim c1 c2 radius lo
// hi` gives it: axis `dim` (0, 1, 2 for x, y, z), c1 c2 the centre in the other two
// coordinates in x, y, z order, extent lo..hi along the axis. flat_angle > 0 (radians) cuts
// two loading flats across the loading axis, each subtending flat_angle at the centre (the
// flattened Brazilian disc; 2 alpha in the literature).
class DiscSurface {
 public:
  DiscSurface(int dim, double c1, double c2, double radius, double lo, double hi,
              double flat_angle = 0.0);

  // Points of the surface within sector_angle (radians, from the centre) of the pole that
  // faces a bar along load_axis (!= dim); side +1: the bar lies below the specimen along
  // load_axis and pushes towards +load_axis, -1: above. Spaced about `spacing` along the
  // outline and the axis; their areas add up to the projected area of that part exactly.
  std::vector<SurfaceSample> facing(int load_axis, int side, double sector_angle,
                                    double spacing) const;

  double radius() const { return radius_; }
  double flat_angle() const { return flat_angle_; }
  int axis() const { return dim_; }
  double length() const { return hi_ - lo_; }
  // the position of the pole (the first point the bar touches) along load_axis
  double pole(int load_axis, int side) const;

 private:
  int dim_;
  double c1_, c2_, radius_, lo_, hi_, flat_angle_;
  double centre(int axis) const;
};

// Wendland's C2 kernel (1 - r)^4 (4 r + 1), r = distance / support, zero for r >= 1: the
// weight with which a surface point is carried by a particle at that distance (normalised
// over the particles by the caller). Smooth in the particle positions, so that the load a
// particle takes changes smoothly when the lattice moves under the surface.
double spread_weight(double distance, double support);

// The share of its weight with which a particle still carries the surface points it was
// given: its intact share (1 - damage), so that a particle crushed at the contact fades out
// of them as its bonds break, and 0 once it has moved further than `departed` across the
// loading axis (transverse_sq: the square of that movement), ejected from the contact with
// whatever bonds it keeps. Without it a particle squeezed out of the contact drags its points
// with it, a fraction of a millimetre where the loaded surface moves micrometres.
double carried_share(double intact_fraction, double transverse_sq, double departed);

}    // namespace PeriShpb

#endif
