/* ----------------------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)

   fix shpb/bar: an incident or transmitted Hopkinson bar as an exact 1D wave field
   (PeriShpb::BarSolver) in penalty contact with the specimen atoms of the fix group.
------------------------------------------------------------------------- */

#include "fix_shpb_bar.h"

#include "shpb_bar_solver.h"
#include "shpb_dispersion.h"
#include "shpb_pulse.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "modify.h"
#include "potential_file_reader.h"
#include "tokenizer.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

using namespace LAMMPS_NS;
using namespace FixConst;

static constexpr int NSTATE = 9;    // fix scalars stored in a restart after the bar state
// with dispersion the pulse starts this fraction of the bar transit time late, leaving room
// for the part of the dispersed wave that arrives ahead of the 1D transit
static constexpr double DISPERSION_LEAD = 0.05;

/* ---------------------------------------------------------------------- */

FixShpbBar::FixShpbBar(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), role(INCIDENT), axis(0), side(1), far_end(FAR_FREE), dispersion(0),
    dispersion_diameter(0.0), poisson_dispersion(0.3), pulse_at(-1.0), face0(0.0),
    face_given(0), center{0.0, 0.0}, center_given(0),
    stiffness(0.0), stiffness_used(0.0), lead(-1.0), output_each_run(1), geometry_done(0), ff_steps(0), ff_done(0), offset(0.0),
    force_last(0.0), contact_energy(0.0), ncontact(0.0)
{
  if (narg < 5) utils::missing_cmd_args(FLERR, "fix shpb/bar (incident|transmitted x|y|z)", error);
  if (strcmp(arg[3], "incident") == 0) role = INCIDENT;
  else if (strcmp(arg[3], "transmitted") == 0) role = TRANSMITTED;
  else error->all(FLERR, "Fix shpb/bar role must be 'incident' or 'transmitted', not '{}'", arg[3]);
  if (strcmp(arg[4], "x") == 0) axis = 0;
  else if (strcmp(arg[4], "y") == 0) axis = 1;
  else if (strcmp(arg[4], "z") == 0) axis = 2;
  else error->all(FLERR, "Fix shpb/bar axis must be x, y or z, not '{}'", arg[4]);
  if (axis == 2 && domain->dimension == 2) error->all(FLERR, "Fix shpb/bar axis z in a 2d run");
  side = (role == INCIDENT) ? 1 : -1;

  std::string file = "SHPB-bars.txt", name = "steel-19mm";
  int far_end_given = 0;
  std::vector<std::pair<std::string, double>> overrides;
  std::string pulse_kind;
  std::vector<double> pulse_args;
  std::string pulse_file;

  int iarg = 5;
  auto need = [&](int n, const char *what) {
    if (iarg + n > narg) utils::missing_cmd_args(FLERR, std::string("fix shpb/bar ") + what, error);
  };
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (key == "side") {
      need(2, "side");
      if (strcmp(arg[iarg + 1], "lo") == 0) side = 1;
      else if (strcmp(arg[iarg + 1], "hi") == 0) side = -1;
      else error->all(FLERR, "Fix shpb/bar side must be lo or hi, not '{}'", arg[iarg + 1]);
      iarg += 2;
    } else if (key == "file") {
      need(2, "file");
      file = arg[iarg + 1];
      iarg += 2;
    } else if (key == "bar") {
      need(2, "bar");
      name = arg[iarg + 1];
      iarg += 2;
    } else if (key == "length" || key == "diameter" || key == "density" || key == "youngs" ||
               key == "poisson") {
      need(2, key.c_str());
      overrides.emplace_back(key, utils::numeric(FLERR, arg[iarg + 1], false, lmp));
      iarg += 2;
    } else if (key == "pulse") {
      need(2, "pulse");
      pulse_kind = arg[iarg + 1];
      int n = 0;
      if (pulse_kind == "halfsine") n = 2;
      else if (pulse_kind == "trapezoid") n = 4;
      else if (pulse_kind == "table") n = 1;
      else
        error->all(FLERR,
                   "Fix shpb/bar pulse must be 'halfsine AMP DURATION', 'trapezoid AMP RISE "
                   "PLATEAU FALL' or 'table FILE', not '{}'",
                   pulse_kind);
      if (iarg + 2 + n > narg)
        utils::missing_cmd_args(FLERR, "fix shpb/bar pulse " + pulse_kind, error);
      if (pulse_kind == "table") pulse_file = arg[iarg + 2];
      else
        for (int k = 0; k < n; k++)
          pulse_args.push_back(utils::numeric(FLERR, arg[iarg + 2 + k], false, lmp));
      iarg += 2 + n;
    } else if (key == "far_end") {
      need(2, "far_end");
      if (strcmp(arg[iarg + 1], "free") == 0) far_end = FAR_FREE;
      else if (strcmp(arg[iarg + 1], "nonreflecting") == 0) far_end = FAR_NONREFLECTING;
      else error->all(FLERR, "Fix shpb/bar far_end must be free or nonreflecting");
      far_end_given = 1;
      iarg += 2;
    } else if (key == "gauge") {
      need(2, "gauge");
      gauge_distance.push_back(utils::numeric(FLERR, arg[iarg + 1], false, lmp));
      iarg += 2;
    } else if (key == "face") {
      need(2, "face");
      face0 = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      face_given = 1;
      iarg += 2;
    } else if (key == "center") {
      need(3, "center");
      center[0] = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      center[1] = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      center_given = 1;
      iarg += 3;
    } else if (key == "stiffness") {
      need(2, "stiffness");
      stiffness = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (stiffness <= 0.0) error->all(FLERR, "Fix shpb/bar stiffness must be > 0");
      iarg += 2;
    } else if (key == "lead") {
      need(2, "lead");
      lead = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (lead < 0.0) error->all(FLERR, "Fix shpb/bar lead must be >= 0");
      iarg += 2;
    } else if (key == "dispersion") {
      need(2, "dispersion");
      dispersion = utils::logical(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else if (key == "dispersion_diameter") {
      need(2, "dispersion_diameter");
      dispersion_diameter = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (dispersion_diameter <= 0.0)
        error->all(FLERR, "Fix shpb/bar dispersion_diameter must be > 0, got {}",
                   dispersion_diameter);
      iarg += 2;
    } else if (key == "pulse_at") {
      need(2, "pulse_at");
      pulse_at = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (pulse_at < 0.0)
        error->all(FLERR,
                   "Fix shpb/bar pulse_at must be >= 0, got {} (the distance from the bar end "
                   "that touches the specimen)",
                   pulse_at);
      iarg += 2;
    } else if (key == "output") {
      need(2, "output");
      output_file = arg[iarg + 1];
      iarg += 2;
    } else if (key == "output_each_run") {
      need(2, "output_each_run");
      output_each_run = utils::logical(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else {
      error->all(FLERR,
                 "Unknown fix shpb/bar keyword '{}' (known: side file bar length diameter "
                 "density youngs poisson pulse far_end gauge face center stiffness lead "
                 "dispersion dispersion_diameter pulse_at output output_each_run)",
                 key);
    }
  }

  // bar properties: the named bar of the bar file, then keyword overrides
  std::vector<double> packed(5, 0.0);
  if (comm->me == 0) {
    bool found = false;
    try {
      PotentialFileReader reader(lmp, file, "shpb/bar bar file");
      char *line;
      while ((line = reader.next_line())) {
        std::vector<std::string> words = Tokenizer(line).as_vector();
        if (words.empty() || words[0] != name) continue;
        props = PeriShpb::parse_bar_properties(words);
        found = true;
        break;
      }
    } catch (std::invalid_argument &e) {
      error->one(FLERR, "Fix shpb/bar bar file {}: {}", file, e.what());
    }
    if (!found)
      error->one(FLERR,
                 "Fix shpb/bar: bar '{}' not found in {} (bin/lmp sets LAMMPS_POTENTIALS to "
                 "the package's potentials/; or give 'file PATH')",
                 name, file);
    packed = {props.length, props.diameter, props.density, props.youngs, props.poisson};
  }
  MPI_Bcast(packed.data(), 5, MPI_DOUBLE, 0, world);
  props.name = name;
  props.length = packed[0];
  props.diameter = packed[1];
  props.density = packed[2];
  props.youngs = packed[3];
  props.poisson = packed[4];
  for (const auto &kv : overrides) PeriShpb::set_bar_property(props, kv.first, kv.second);
  try {
    props.validate();
  } catch (std::invalid_argument &e) {
    error->all(FLERR, "Fix shpb/bar: {}", e.what());
  }
  poisson_dispersion = props.poisson;

  if (gauge_distance.empty()) gauge_distance.push_back(0.5 * props.length);
  for (double d : gauge_distance)
    if (d < 0.0 || d > props.length)
      error->all(FLERR,
                 "Fix shpb/bar gauge at {} m lies outside the {} m bar (distances are measured "
                 "from the end that touches the specimen)",
                 d, props.length);

  if (role == INCIDENT) {
    if (pulse_kind.empty())
      error->all(FLERR, "Fix shpb/bar incident needs 'pulse halfsine|trapezoid|table ...'");
    try {
      if (pulse_kind == "halfsine")
        pulse = std::make_unique<PeriShpb::Pulse>(
            PeriShpb::Pulse::half_sine(pulse_args[0], pulse_args[1]));
      else if (pulse_kind == "trapezoid")
        pulse = std::make_unique<PeriShpb::Pulse>(PeriShpb::Pulse::trapezoid(
            pulse_args[0], pulse_args[1], pulse_args[2], pulse_args[3]));
      else
        pulse = std::make_unique<PeriShpb::Pulse>(PeriShpb::Pulse::from_file(pulse_file));
    } catch (std::invalid_argument &e) {
      error->all(FLERR, "Fix shpb/bar pulse: {}", e.what());
    }
    if (far_end_given)
      error->all(FLERR, "Fix shpb/bar: the incident bar's far end is driven by the pulse; "
                        "far_end applies to the transmitted bar");
    if (pulse_at > props.length)
      error->all(FLERR,
                 "Fix shpb/bar pulse_at {} m lies beyond the far end of the {} m bar (give the "
                 "distance of the pulse's gauge from the end that touches the specimen)",
                 pulse_at, props.length);
  } else if (!pulse_kind.empty()) {
    error->all(FLERR, "Fix shpb/bar: only the incident bar takes a pulse");
  } else if (pulse_at >= 0.0) {
    error->all(FLERR, "Fix shpb/bar: pulse_at applies to the incident bar, which takes the pulse");
  }

  scalar_flag = 1;
  extscalar = 0;
  vector_flag = 1;
  size_vector = 8;
  extvector = 0;
  global_freq = 1;
  restart_global = 1;
  energy_global_flag = 1;
  dynamic_group_allow = 0;
}

/* ---------------------------------------------------------------------- */

FixShpbBar::~FixShpbBar() = default;

int FixShpbBar::setmask()
{
  return POST_FORCE;
}

/* ---------------------------------------------------------------------- */

void FixShpbBar::init()
{
  int nincident = 0;
  for (auto *f : modify->get_fix_by_style("^shpb/bar$")) {
    auto *other = dynamic_cast<FixShpbBar *>(f);
    if (other && other->incident()) nincident++;
  }
  if (nincident > 1) error->all(FLERR, "Fix shpb/bar: only one incident bar may be defined");
  if (!bar) build_bar();
  else if (update->dt != bar->time_step())
    error->all(FLERR, "Fix shpb/bar: the timestep changed since the bar was built ({} s)",
               bar->time_step());
}

void FixShpbBar::reset_dt()
{
  if (bar && update->dt != bar->time_step())
    error->all(FLERR,
               "Fix shpb/bar cannot follow a change of timestep: its bar grid is fixed by dt");
}

/* ----------------------------------------------------------------------
   the bar grid follows the time step: dx = c0 dt makes the 1D solver exact
------------------------------------------------------------------------- */

void FixShpbBar::build_bar()
{
  try {
    bar = std::make_unique<PeriShpb::BarSolver>(props.youngs, props.density, props.area(),
                                                props.length, update->dt);
  } catch (std::invalid_argument &e) {
    error->all(FLERR, "Fix shpb/bar: {}", e.what());
  }
  if (role == INCIDENT) {
    if (dispersion) {
      // the specimen sees the pulse after it travelled from where it was given: dispersed
      // over L, or over a with pulse_at a
      std::vector<double> t, s;
      dispersed_pulse(pulse_distance(), t, s);
      bar->set_far_end_driven(PeriShpb::Pulse::table(t, s));
    } else {
      bar->set_far_end_driven(*pulse);
    }
  } else if (far_end == FAR_NONREFLECTING) {
    bar->set_far_end_non_reflecting();
  } else {
    bar->set_far_end_free();
  }
  for (double d : gauge_distance) {
    if (d > bar->effective_length())
      error->all(FLERR, "Fix shpb/bar gauge at {} m lies outside the bar ({} m on its grid)", d,
                 bar->effective_length());
    bar->add_gauge(d);
  }
  if (lead < 0.0) lead = 5.0 * bar->cell_size();

  if (!restart_state.empty()) {
    const size_t nbar = restart_state.size() - NSTATE;
    std::vector<double> state(restart_state.begin(), restart_state.begin() + nbar);
    try {
      bar->unpack(state);
    } catch (std::invalid_argument &e) {
      error->all(FLERR, "Fix shpb/bar restart: {} (same bar, dt and gauges are needed)",
                 e.what());
    }
    const double *extra = &restart_state[nbar];
    face0 = extra[0];
    center[0] = extra[1];
    center[1] = extra[2];
    ff_steps = (long) extra[3];
    ff_done = (int) extra[4];
    offset = extra[5];
    force_last = extra[6];
    stiffness_used = (stiffness > 0.0) ? stiffness : extra[7];
    face_given = center_given = geometry_done = 1;
    // the gauges live in the bar state: the input must ask for the same ones
    bool same = bar->gauge_count() == (int) gauge_distance.size();
    for (int g = 0; same && g < bar->gauge_count(); g++)
      same = fabs(bar->gauge(g).distance_from_specimen_end - gauge_distance[g]) <=
          1e-12 * props.length;
    if (!same)
      error->all(FLERR, "Fix shpb/bar {}: the gauges differ from those in the restart file", id);
    restart_state.clear();
  }
}

/* ----------------------------------------------------------------------
   the pulse after travelling `distance` with the first Pochhammer-Chree mode, relative to
   the 1D transit, sampled on the bar's time step; long enough for its slowest content.
   A negative distance undoes a travel (Backward): the content then arrives earlier, and the
   table starts before bar time 0 to hold it.
------------------------------------------------------------------------- */

void FixShpbBar::dispersed_pulse(double distance, std::vector<double> &t,
                                 std::vector<double> &s) const
{
  PeriShpb::PochhammerChreeDispersion pc(props.poisson, dispersion_radius(), props.wave_speed());
  const auto &group = pc.table_group_velocity_ratio();
  const double slowest = props.wave_speed() * *std::min_element(group.begin(), group.end());
  const double z = fabs(distance);
  const double lag = z * (1.0 / slowest - 1.0 / props.wave_speed());
  const double dt = update->dt;
  // the dispersed wave starts smoothly a little ahead of its 1D arrival: the pulse is
  // started DISPERSION_LEAD (of the bar's transit) later so that this part is kept
  const double t_lead = DISPERSION_LEAD * props.length / props.wave_speed();
  const long ahead = distance < 0.0 ? (long) std::ceil(1.2 * lag / dt) : 0;
  const long n = ahead + (long) std::ceil((t_lead + pulse->end_time() + 1.2 * lag) / dt) + 2;
  t.resize(n);
  s.resize(n);
  for (long k = 0; k < n; k++) {
    t[k] = (k - ahead) * dt;
    s[k] = pulse->value(t[k] - t_lead);
  }
  s = pc.propagate(s, dt, z,
                   distance < 0.0 ? PeriShpb::PropagationDirection::Backward
                                  : PeriShpb::PropagationDirection::Forward);
}

/* ----------------------------------------------------------------------
   distance from the specimen end at which the pulse is the incident wave
------------------------------------------------------------------------- */

double FixShpbBar::pulse_distance() const
{
  return pulse_at >= 0.0 ? pulse_at : bar->effective_length();
}

/* ---------------------------------------------------------------------- */

void FixShpbBar::transverse_axes(int &t1, int &t2) const
{
  t1 = (axis + 1) % 3;
  t2 = (axis + 2) % 3;
}

double FixShpbBar::face_position(double end_displacement) const
{
  // the bar moves towards the specimen: +axis for a bar on the lo side
  return face0 + side * end_displacement;
}

double FixShpbBar::lammps_time() const
{
  return update->atime + (update->ntimestep - update->atimestep) * update->dt;
}

/* ----------------------------------------------------------------------
   bring the incident wave to the specimen in bar steps alone
------------------------------------------------------------------------- */

long FixShpbBar::fast_forward()
{
  if (ff_done) return ff_steps;
  const long max_steps = 4 * bar->cell_count() + 16;
  ff_steps = bar->fast_forward(lead, max_steps);
  ff_done = 1;
  offset = bar->time() - lammps_time();
  if (comm->me == 0)
    utils::logmesg(lmp,
                   "fix shpb/bar {}: incident wave brought within {:.4g} m of the specimen in "
                   "{} bar steps ({:.4g} s), no specimen steps spent\n",
                   id, lead, ff_steps, bar->time());
  return ff_steps;
}

/* ---------------------------------------------------------------------- */

void FixShpbBar::setup(int /*vflag*/)
{
  double **x = atom->x;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  int t1, t2;
  transverse_axes(t1, t2);

  if (!geometry_done) {
    // face on the outermost specimen atom, bar axis through the group's centroid
    double lo = 1e300, hi = -1e300, sum[3] = {0.0, 0.0, 0.0}, all[3];
    for (int i = 0; i < nlocal; i++)
      if (mask[i] & groupbit) {
        lo = MIN(lo, x[i][axis]);
        hi = MAX(hi, x[i][axis]);
        sum[0] += x[i][t1];
        sum[1] += x[i][t2];
        sum[2] += 1.0;
      }
    double glo, ghi;
    MPI_Allreduce(&lo, &glo, 1, MPI_DOUBLE, MPI_MIN, world);
    MPI_Allreduce(&hi, &ghi, 1, MPI_DOUBLE, MPI_MAX, world);
    MPI_Allreduce(sum, all, 3, MPI_DOUBLE, MPI_SUM, world);
    if (all[2] == 0.0) error->all(FLERR, "Fix shpb/bar {}: the fix group has no atoms", id);
    if (!face_given) face0 = (side > 0) ? glo : ghi;
    if (!center_given) {
      center[0] = all[0] / all[2];
      center[1] = all[1] / all[2];
    }
    geometry_done = 1;
  }

  // some specimen atom must lie in front of the face, within the bar's cross-section
  const double radius = 0.5 * props.diameter;
  const double face = face_position(bar->end_displacement());
  double infront = 0.0, mass = 0.0, count = 0.0;
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) {
      if (!in_cross_section(x[i])) continue;
      if (side * (x[i][axis] - face) >= -1e-12 * MAX(1.0, fabs(face))) infront += 1.0;
      mass += atom->rmass ? atom->rmass[i] : atom->mass[atom->type[i]];
      count += 1.0;
    }
  double local[3] = {infront, mass, count}, global[3];
  MPI_Allreduce(local, global, 3, MPI_DOUBLE, MPI_SUM, world);
  if (global[0] == 0.0)
    error->all(FLERR,
               "Fix shpb/bar {}: no specimen atoms in front of the bar face at {} along {} "
               "within the bar radius {} of ({}, {})",
               id, face, "xyz"[axis], radius, center[0], center[1]);

  if (stiffness_used == 0.0) {
    // as stiff as the specimen allows without limiting its time step: omega dt = 0.32 for a
    // particle on the penalty spring (mass density rho, force density K per penetration)
    const double density = global[1] / global[2];
    stiffness_used = (stiffness > 0.0) ? stiffness : 0.1 * density / (update->dt * update->dt);
  }

  if (!ff_done) {
    if (role == INCIDENT) {
      fast_forward();
    } else {
      // keep the transmitted bar on the incident bar's clock
      long n = 0;
      for (auto *f : modify->get_fix_by_style("^shpb/bar$")) {
        auto *other = dynamic_cast<FixShpbBar *>(f);
        if (other && other != this && other->incident()) {
          n = other->fast_forward();
          break;
        }
      }
      for (long k = 0; k < n; k++) bar->step(0.0);
      ff_steps = n;
      ff_done = 1;
      offset = bar->time() - lammps_time();
    }
  }

  // contact forces of the current configuration (the bar is not advanced in set-up)
  double totals[3];
  apply_contact(side * face, totals);
  contact_energy = totals[1];
  ncontact = totals[2];
}

/* ----------------------------------------------------------------------
   contact and bar step solved together (implicit in the bar): the end moves as
   u = u* - c F with c = dt/(2Z), and the penalty force is affine in the face position
   over the contact set, so F follows in closed form; stable for any contact stiffness
------------------------------------------------------------------------- */

void FixShpbBar::post_force(int /*vflag*/)
{
  double **x = atom->x;
  int *mask = atom->mask;
  double *vfrac = atom->vfrac;
  const int nlocal = atom->nlocal;
  const int peri = atom->peri_flag;
  const double dt = update->dt;
  const double k = stiffness_used;

  // trapezoidal end displacement: u_new = u_star - compliance * F
  const double v_free = bar->predicted_end_velocity(0.0);
  const double u_star = bar->end_displacement() + 0.5 * dt * (bar->end_velocity() + v_free);
  const double compliance = 0.5 * dt / bar->impedance();

  // The contact set depends on the face and the face on the force: start from the face the
  // last force predicts and repeat until the set no longer changes (one or two passes; a
  // stiff contact needs them, as its penetration is of the order of compliance * force).
  // Along side, an atom's penetration is s_face - s_i.
  const double s_face0 = side * face0;
  double s_face = s_face0 + u_star - compliance * force_last;
  double previous[3] = {-1.0, 0.0, 0.0};
  for (int iter = 0; iter < 20; iter++) {
    double local[3] = {0.0, 0.0, 0.0};    // sum of V_i, of V_i s_i, and the count
    for (int i = 0; i < nlocal; i++)
      if (mask[i] & groupbit) {
        if (!in_cross_section(x[i])) continue;
        const double s_i = side * x[i][axis];
        if (s_face - s_i <= 0.0) continue;
        const double vol = peri ? vfrac[i] : 1.0;
        local[0] += vol;
        local[1] += vol * s_i;
        local[2] += 1.0;
      }
    double sums[3];
    MPI_Allreduce(local, sums, 3, MPI_DOUBLE, MPI_SUM, world);
    MPI_Bcast(sums, 3, MPI_DOUBLE, 0, world);
    // F = k (S (s_face0 + u) - Q) with u = u_star - compliance F
    const double force_linear =
        k * (sums[0] * (s_face0 + u_star) - sums[1]) / (1.0 + k * sums[0] * compliance);
    s_face = s_face0 + u_star - compliance * MAX(force_linear, 0.0);
    if (sums[2] == previous[2] && sums[0] == previous[0] && sums[1] == previous[1]) break;
    for (int m = 0; m < 3; m++) previous[m] = sums[m];
  }

  double totals[3];
  apply_contact(s_face, totals);
  force_last = totals[0];
  contact_energy = totals[1];
  ncontact = totals[2];
  bar->step(force_last);
}

/* ----------------------------------------------------------------------
   penalty force on every group atom of the bar's cross-section past the face (s_face is
   the face position times side); totals = force on the bar (the sum of what the atoms got:
   PERI forces are force densities, so an atom pushes with K pen V), penalty energy,
   atoms in contact, the same on every rank bit for bit so that every rank's bar stays
   identical
------------------------------------------------------------------------- */

void FixShpbBar::apply_contact(double s_face, double *totals)
{
  double **x = atom->x;
  double **f = atom->f;
  int *mask = atom->mask;
  double *vfrac = atom->vfrac;
  const int peri = atom->peri_flag;
  const double k = stiffness_used;
  double local[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i < atom->nlocal; i++)
    if ((mask[i] & groupbit) && in_cross_section(x[i])) {
      const double pen = s_face - side * x[i][axis];
      if (pen <= 0.0) continue;
      const double fdens = k * pen;
      f[i][axis] += side * fdens;
      local[0] += fdens * (peri ? vfrac[i] : 1.0);
      local[1] += 0.5 * fdens * pen;
      local[2] += 1.0;
    }
  MPI_Allreduce(local, totals, 3, MPI_DOUBLE, MPI_SUM, world);
  MPI_Bcast(totals, 3, MPI_DOUBLE, 0, world);
}

bool FixShpbBar::in_cross_section(const double *xi) const
{
  int t1, t2;
  transverse_axes(t1, t2);
  const double d1 = xi[t1] - center[0], d2 = xi[t2] - center[1];
  return d1 * d1 + d2 * d2 <= 0.25 * props.diameter * props.diameter;
}

/* ---------------------------------------------------------------------- */

double FixShpbBar::compute_scalar()
{
  return contact_energy;
}

/* ----------------------------------------------------------------------
   1 gauge strain (first gauge), 2 interface force (N, compressive > 0), 3 end
   displacement and 4 end velocity (towards the specimen), 5 energy in the bar (J),
   6 bar clock (s), 7 face position, 8 particles in contact
------------------------------------------------------------------------- */

double FixShpbBar::compute_vector(int n)
{
  switch (n) {
    case 0:
      return bar->strain_at(gauge_distance[0]);
    case 1:
      return force_last;
    case 2:
      return bar->end_displacement();
    case 3:
      return bar->end_velocity();
    case 4:
      return bar->energy();
    case 5:
      return bar->time();
    case 6:
      return face_position(bar->end_displacement());
    default:
      return ncontact;
  }
}

/* ---------------------------------------------------------------------- */

void FixShpbBar::post_run()
{
  if (!output_file.empty() && output_each_run) write_gauges();
}

/* ----------------------------------------------------------------------
   fix_modify ID write_output: the gauge file now, for decks that run in many short runs
   with output_each_run no (writing, with its record extension, after each would cost more
   than the runs)
------------------------------------------------------------------------- */

int FixShpbBar::modify_param(int narg, char **arg)
{
  if (narg < 1 || strcmp(arg[0], "write_output") != 0) return 0;
  if (output_file.empty())
    error->all(FLERR, "Fix_modify {} write_output: fix shpb/bar has no output file (keyword "
                      "output FILE)", id);
  if (!bar)
    error->all(FLERR, "Fix_modify {} write_output: no run yet, the bar has no record", id);
  write_gauges();
  return 1;
}

/* ----------------------------------------------------------------------
   gauge records up to the last time they are determined by the run: a wave leaving the
   specimen end at the end of the run reaches a gauge at distance a only a/c0 later, so a
   copy of the bar is advanced alone for that long
------------------------------------------------------------------------- */

void FixShpbBar::write_gauges()
{
  if (comm->me != 0) return;
  PeriShpb::BarSolver ext(*bar);
  const double a_min = *std::min_element(gauge_distance.begin(), gauge_distance.end());
  const double a_max = *std::max_element(gauge_distance.begin(), gauge_distance.end());
  const long nsteps = (long) std::ceil(a_max / bar->cell_size()) + 1;
  for (long k = 0; k < nsteps; k++) ext.step(force_last);
  const double t_valid = bar->time() + a_min / bar->wave_speed();

  const int ng = ext.gauge_count();
  std::vector<std::vector<double>> toward(ng), away(ng);
  for (int g = 0; g < ng; g++) {
    toward[g] = ext.gauge(g).strain_toward_specimen;
    away[g] = ext.gauge(g).strain_away_from_specimen;
  }
  double t_trusted = 1e300;    // with dispersion, the end of what the continuation leaves alone
  if (dispersion) {
    // The wave leaving the specimen has travelled a to the gauge. The incident wave at a
    // gauge is the pulse dispersed over L - a (pulse_at p: over p - a, undone if negative);
    // it is computed from the pulse itself, since undoing the last a of the solver's
    // dispersion would need its record beyond the end of the run. Far-end reflections on a
    // transmitted bar are left undispersed.
    PeriShpb::PochhammerChreeDispersion pc(props.poisson, dispersion_radius(), props.wave_speed());
    const auto &time = ext.gauge(0).time;
    for (int g = 0; g < ng; g++) {
      const double a = gauge_distance[g];
      // The away wave is known up to the time the last wave leaving the specimen reaches the
      // gauge; it is usually still large there (a reflected wave after the specimen broke).
      // Zero padding would make that a step to 0, whose dispersed precursor corrupts the end
      // of the record: continue it smoothly instead, and drop the end of the record that the
      // continuation still reaches (a few Airy scales of the smoothing of a front).
      const double t_known = bar->time() + a / bar->wave_speed();
      size_t n = 0;
      while (n < time.size() && time[n] <= t_known * (1.0 + 1e-12)) n++;
      std::vector<double> known(away[g].begin(), away[g].begin() + n);
      known =
          pc.propagate_record(known, bar->time_step(), a, PeriShpb::PropagationDirection::Forward);
      std::copy(known.begin(), known.end(), away[g].begin());
      const double reach =
          pc.continuation_reach(bar->time_step(), a, PeriShpb::PropagationDirection::Forward);
      if (n > 0) t_trusted = MIN(t_trusted, time[n - 1] - reach + 0.5 * bar->time_step());
      if (role != INCIDENT) continue;
      std::vector<double> tp, sp;
      dispersed_pulse(pulse_distance() - a, tp, sp);
      // the 1D bar's delay: the pulse enters at the far end whatever pulse_at is
      const double delay = (bar->effective_length() - a) / bar->wave_speed();
      for (size_t k = 0; k < time.size(); k++) {
        // strain of a compressive stress pulse, interpolated on the pulse table
        const double tk = time[k] - delay;
        double value = 0.0;
        if (tk >= tp.front() && tk <= tp.back()) {
          const double u = (tk - tp.front()) / bar->time_step();
          const size_t i = MIN((size_t) u, sp.size() - 2);
          const double w = u - (double) i;
          value = (1.0 - w) * sp[i] + w * sp[i + 1];
        }
        toward[g][k] = -value / props.youngs;
      }
    }
  }

  FILE *fp = fopen(output_file.c_str(), "w");
  if (!fp) error->one(FLERR, "Fix shpb/bar cannot write gauge file {}: {}", output_file,
                      utils::getsyserror());
  fmt::print(fp, "# fix shpb/bar {}: {} bar '{}' L={} m d={} m rho={} E={} nu={}\n", id,
             role == INCIDENT ? "incident" : "transmitted", props.name, props.length,
             props.diameter, props.density, props.youngs, props.poisson);
  fmt::print(fp, "# time is the bar clock = LAMMPS time + {:.17g} s; dispersion {}; bar grid "
                 "length {:.17g} m, time step {:.17g} s\n",
             offset, dispersion ? "yes" : "no", bar->effective_length(), bar->time_step());
  fmt::print(fp, "# pulse start on the bar clock: {:.17g} s",
             dispersion ? DISPERSION_LEAD * props.length / props.wave_speed() : 0.0);
  if (role == INCIDENT && pulse_at >= 0.0)
    fmt::print(fp, "; the pulse is the incident wave at {} m from the specimen (pulse_at)",
               pulse_at);
  fmt::print(fp, "\n");
  fmt::print(fp, "# gauge distances from the specimen end (m):");
  for (double d : gauge_distance) fmt::print(fp, " {}", d);
  fmt::print(fp, "\n# strains tension-positive; toward/away = waves travelling toward or away "
                 "from the specimen\ntime_s");
  for (int g = 0; g < ng; g++)
    fmt::print(fp, ",gauge{}_strain,gauge{}_toward_specimen,gauge{}_away_from_specimen", g + 1,
               g + 1, g + 1);
  fmt::print(fp, "\n");
  const auto &time = ext.gauge(0).time;
  for (size_t k = 0; k < time.size(); k++) {
    if (time[k] > t_valid * (1.0 + 1e-12) || time[k] > t_trusted) break;
    fmt::print(fp, "{:.12g}", time[k]);
    for (int g = 0; g < ng; g++)
      fmt::print(fp, ",{:.12g},{:.12g},{:.12g}", toward[g][k] + away[g][k], toward[g][k],
                 away[g][k]);
    fmt::print(fp, "\n");
  }
  fclose(fp);
}

/* ---------------------------------------------------------------------- */

void FixShpbBar::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  // LAMMPS hands restart() the bytes without their count: lead with the bar state's length
  const std::vector<double> state = bar->pack();
  std::vector<double> record;
  record.push_back((double) state.size());
  record.insert(record.end(), state.begin(), state.end());
  const double extra[NSTATE] = {face0,   center[0],  center[1],      (double) ff_steps,
                                (double) ff_done, offset, force_last, stiffness_used, 0.0};
  record.insert(record.end(), extra, extra + NSTATE);
  int size = (int) (record.size() * sizeof(double));
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(record.data(), sizeof(double), record.size(), fp);
}

void FixShpbBar::restart(char *buf)
{
  auto list = (double *) buf;
  const size_t nbar = (size_t) list[0];
  restart_state.assign(list + 1, list + 1 + nbar + NSTATE);
  bar.reset();
}
