/* -*- c++ -*- ----------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(shpb/gauge,ComputeShpbGauge);
// clang-format on
#else

#ifndef LMP_COMPUTE_SHPB_GAUGE_H
#define LMP_COMPUTE_SHPB_GAUGE_H

#include "compute.h"
#include "shpb_gauge_kernel.h"

namespace LAMMPS_NS {

// Virtual strain gauge on the specimen: the mean engineering strain along one axis over a
// gauge length, from the displacements x - x0 of the particles at the gauge's two ends.
// Global scalar = strain; global vector = strain, particles used, displacement difference,
// reference span.
class ComputeShpbGauge : public Compute {
 public:
  ComputeShpbGauge(class LAMMPS *, int, char **);
  ~ComputeShpbGauge() override;
  void init() override;
  double compute_scalar() override;
  void compute_vector() override;

 protected:
  PeriShpb::GaugeGeometry geom;
  int center_user;     // 1 if 'center' was given, else the group's centroid of x0
  int width_user;      // 1 if 'width' was given, else cbrt(mean particle volume)
  int placed;          // 1 once the first init has placed the gauge: it stays there
  int read_at_ends;    // 1: displacements read at the gauge ends (reading ends)

  void place();
  void measure(PeriShpb::GaugeSums &);
  void check_slabs(const PeriShpb::GaugeSums &);
};

}    // namespace LAMMPS_NS

#endif
#endif
