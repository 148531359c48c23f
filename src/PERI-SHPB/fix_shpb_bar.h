/* -*- c++ -*- ----------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(shpb/bar,FixShpbBar);
// clang-format on
#else

#ifndef LMP_FIX_SHPB_BAR_H
#define LMP_FIX_SHPB_BAR_H

#include "fix.h"

#include "shpb_bar_properties.h"
#include "shpb_contact_law.h"

#include <memory>
#include <string>
#include <vector>

namespace PeriShpb {
class BarSolver;
class DiscSurface;
class Pulse;
}    // namespace PeriShpb

namespace LAMMPS_NS {

// One elastic Hopkinson bar (incident or transmitted) as an exact 1D wave field, pressed
// against the specimen atoms of the fix group through a contact law on its end face (a
// named sub-model, shpb_contact_laws.def): on particle centres (penalty) or on points of
// the specimen's true surface, each carried by the particles around it.
class FixShpbBar : public Fix {
 public:
  FixShpbBar(class LAMMPS *, int, char **);
  ~FixShpbBar() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  void post_run() override;
  int modify_param(int, char **) override;
  double compute_scalar() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  void reset_dt() override;

  bool incident() const { return role == INCIDENT; }
  // Brings the incident wave to the specimen without spending specimen steps (incident bar
  // only; idempotent). Returns the number of bar steps it took in all.
  long fast_forward();
  // Bar clock minus LAMMPS simulation time: both bars share the incident bar's.
  double time_offset() const { return offset; }

 protected:
  enum { INCIDENT, TRANSMITTED };
  enum { FAR_FREE, FAR_NONREFLECTING };

  int role, axis, side;    // side +1: bar below the specimen along axis, pushing towards +axis
  PeriShpb::BarProperties props;
  std::unique_ptr<PeriShpb::BarSolver> bar;
  std::unique_ptr<PeriShpb::Pulse> pulse;
  std::vector<double> gauge_distance;
  int far_end;
  int dispersion;
  double dispersion_diameter;    // diameter of the dispersion relation; 0 = the bar's
  double poisson_dispersion;
  double pulse_at;    // distance from the specimen end at which the pulse is the incident
                      // wave (< 0: not given, the far end of the bar grid)
  double face0;       // reference face position along the axis
  int face_given;
  double center[2];    // bar axis position in the two transverse coordinates
  int center_given;
  // the contact law: its name and arguments as given, the law resolved at the first set-up
  std::string law_name;
  std::vector<double> law_args;
  std::unique_ptr<PeriShpb::ContactLaw> law;
  std::unique_ptr<PeriShpb::DiscSurface> surface;    // the true surface, if given
  double specimen_youngs, specimen_poisson;
  double ramp;    // on/off ramp of the law (m; 0: the law's default)
  double points_per_spacing, spread, spread_length, sector;    // spread_length > 0 wins
  // Contact points, the same list on every rank: reference coordinate along the axis, the
  // measure a traction acts on (projected area, or volume for particle centres), the
  // in-plane coordinate across the axis; each carried by owners (CSR: atom tag, weight
  // summing to 1 per point, the owner's reference coordinate along the axis, its volume).
  std::vector<double> point_ref, point_measure, point_transverse;
  std::vector<long> owner_start;
  std::vector<tagint> owner_tag;
  std::vector<double> owner_weight, owner_ref, owner_volume;
  std::vector<double> point_sums, point_gap;    // work arrays of a step
  // what still carries each point: per owner entry its weight times its carried share
  // (carried_share; 0 when not owned here), per point their sum, the share of the point's
  // area that still bears load; the point sits at their weighted mean displacement.
  // owner_local: each entry's local index this step (-1: not owned here), from locate_points
  std::vector<double> point_weight, owner_carry;
  std::vector<int> owner_local;
  std::vector<double> peak_penetration;    // rank 0: the points at the largest force
  double force_peak;
  double width_moment, width_extent;    // loaded half-widths at the last step
  double lead;                          // fast-forward stops this far ahead of the specimen end
  std::string output_file;
  int output_each_run;    // write output_file after every run (else on fix_modify write_output)

  int geometry_done;    // face and axis position fixed (at the first set-up)
  long ff_steps;        // bar steps taken before the first specimen step
  int ff_done;
  double offset;
  double force_last;        // compressive force on the bar end at the last step (N)
  double contact_energy;    // penalty energy, as energy density (LAMMPS PERI convention)
  double ncontact;
  class FixPeriDG *family;    // the specimen's bond family (fix peri/dg), if any
  double departed;            // an owner moved further than this across the axis has left
  std::vector<double> restart_state;
  std::vector<double> restart_contact;    // the contact section of a restart record
  std::string restart_law;                // the law it names, and its coefficients
  std::vector<double> restart_coeff;

  void build_bar();
  double face_position(double end_displacement) const;
  double lammps_time() const;
  void write_gauges();
  void dispersed_pulse(double, std::vector<double> &, std::vector<double> &) const;
  double pulse_distance() const;
  void transverse_axes(int &t1, int &t2) const;
  bool in_cross_section(const double *) const;
  double dispersion_radius() const
  {
    return 0.5 * (dispersion_diameter > 0.0 ? dispersion_diameter : props.diameter);
  }
  void build_contact_points(double spacing);
  void restore_contact_points(const double *record, size_t n);
  std::vector<double> pack_contact() const;
  void locate_points(double s_free);
  // the share of its weight that owned atom i carries (PeriShpb::carried_share)
  double carried_share(int i) const;
  void apply_contact(double force);
  void write_contact(const std::string &file) const;
  PeriShpb::ContactSetting contact_setting(double spacing) const;
  int transverse_axis() const;
};

}    // namespace LAMMPS_NS

#endif
#endif
