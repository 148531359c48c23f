/* ----------------------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)

   fix shpb/bar: an incident or transmitted Hopkinson bar as an exact 1D wave field
   (PeriShpb::BarSolver) in penalty contact with the specimen atoms of the fix group.
------------------------------------------------------------------------- */

#include "fix_shpb_bar.h"

#include "fix_peri_dg.h"
#include "peri_atom_lookup.h"

#include "shpb_bar_solver.h"
#include "shpb_dispersion.h"
#include "shpb_pulse.h"
#include "shpb_specimen_surface.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "math_const.h"
#include "memory.h"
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
using MathConst::MY_PI;

static constexpr int NSTATE = 9;    // fix scalars stored in a restart after the bar state
// with dispersion the pulse starts this fraction of the bar transit time late, leaving room
// for the part of the dispersed wave that arrives ahead of the 1D transit
static constexpr double DISPERSION_LEAD = 0.05;

/* ---------------------------------------------------------------------- */

FixShpbBar::FixShpbBar(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), role(INCIDENT), axis(0), side(1), far_end(FAR_FREE), dispersion(0),
    dispersion_diameter(0.0), poisson_dispersion(0.3), pulse_at(-1.0), face0(0.0),
    face_given(0), center{0.0, 0.0}, center_given(0), law_name("penalty"), law_args{0.0},
    specimen_youngs(0.0), specimen_poisson(0.25), ramp(0.0), points_per_spacing(4.0), spread(2.0),
    spread_length(0.0), sector(30.0), force_peak(0.0), width_moment(0.0), width_extent(0.0),
    lead(-1.0), output_each_run(1), geometry_done(0), ff_steps(0), ff_done(0), offset(0.0),
    force_last(0.0), contact_energy(0.0), ncontact(0.0), family(nullptr), departed(INFINITY)
{
  if (narg < 5) utils::missing_cmd_args(FLERR, "fix shpb/bar (incident|transmitted x|y|z)", error);
  if (strcmp(arg[3], "incident") == 0)
    role = INCIDENT;
  else if (strcmp(arg[3], "transmitted") == 0)
    role = TRANSMITTED;
  else
    error->all(FLERR, "Fix shpb/bar role must be 'incident' or 'transmitted', not '{}'", arg[3]);
  if (strcmp(arg[4], "x") == 0)
    axis = 0;
  else if (strcmp(arg[4], "y") == 0)
    axis = 1;
  else if (strcmp(arg[4], "z") == 0)
    axis = 2;
  else
    error->all(FLERR, "Fix shpb/bar axis must be x, y or z, not '{}'", arg[4]);
  if (axis == 2 && domain->dimension == 2) error->all(FLERR, "Fix shpb/bar axis z in a 2d run");
  side = (role == INCIDENT) ? 1 : -1;

  std::string file = "SHPB-bars.txt", name = "steel-19mm";
  int far_end_given = 0;
  std::vector<std::pair<std::string, double>> overrides;
  std::string pulse_kind;
  std::vector<double> pulse_args;
  std::string pulse_file;
  int contact_given = 0, surface_given = 0, surface_dim = 0;
  double surface_args[5] = {0.0, 0.0, 0.0, 0.0, 0.0}, flat_deg = 0.0;

  int iarg = 5;
  auto need = [&](int n, const char *what) {
    if (iarg + n > narg) utils::missing_cmd_args(FLERR, std::string("fix shpb/bar ") + what, error);
  };
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (key == "side") {
      need(2, "side");
      if (strcmp(arg[iarg + 1], "lo") == 0)
        side = 1;
      else if (strcmp(arg[iarg + 1], "hi") == 0)
        side = -1;
      else
        error->all(FLERR, "Fix shpb/bar side must be lo or hi, not '{}'", arg[iarg + 1]);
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
      if (pulse_kind == "halfsine")
        n = 2;
      else if (pulse_kind == "trapezoid")
        n = 4;
      else if (pulse_kind == "table")
        n = 1;
      else
        error->all(FLERR,
                   "Fix shpb/bar pulse must be 'halfsine AMP DURATION', 'trapezoid AMP RISE "
                   "PLATEAU FALL' or 'table FILE', not '{}'",
                   pulse_kind);
      if (iarg + 2 + n > narg)
        utils::missing_cmd_args(FLERR, "fix shpb/bar pulse " + pulse_kind, error);
      if (pulse_kind == "table")
        pulse_file = arg[iarg + 2];
      else
        for (int k = 0; k < n; k++)
          pulse_args.push_back(utils::numeric(FLERR, arg[iarg + 2 + k], false, lmp));
      iarg += 2 + n;
    } else if (key == "far_end") {
      need(2, "far_end");
      if (strcmp(arg[iarg + 1], "free") == 0)
        far_end = FAR_FREE;
      else if (strcmp(arg[iarg + 1], "nonreflecting") == 0)
        far_end = FAR_NONREFLECTING;
      else
        error->all(FLERR, "Fix shpb/bar far_end must be free or nonreflecting");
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
      // the original keyword: the same as contact penalty K
      need(2, "stiffness");
      if (contact_given)
        error->all(FLERR, "Fix shpb/bar: give either 'stiffness K' or 'contact ...', not both");
      law_args = {utils::numeric(FLERR, arg[iarg + 1], false, lmp)};
      if (law_args[0] <= 0.0) error->all(FLERR, "Fix shpb/bar stiffness must be > 0");
      contact_given = 1;
      iarg += 2;
    } else if (key == "contact") {
      need(2, "contact");
      if (contact_given)
        error->all(FLERR, "Fix shpb/bar: give either 'stiffness K' or 'contact ...', once");
      law_name = arg[iarg + 1];
      int nargs = 0;
      try {
        nargs = PeriShpb::contact_law_argument_count(law_name);
      } catch (std::invalid_argument &e) {
        error->all(FLERR, "Fix shpb/bar contact: {}", e.what());
      }
      if (iarg + 2 + nargs > narg)
        error->all(FLERR, "Fix shpb/bar contact {}: missing argument(s); usage: {}", law_name,
                   PeriShpb::contact_law_usage(law_name));
      law_args.clear();
      for (int k = 0; k < nargs; k++) {
        if (!utils::is_double(arg[iarg + 2 + k]))
          error->all(FLERR, "Fix shpb/bar contact {}: '{}' is not a number; usage: {}", law_name,
                     arg[iarg + 2 + k], PeriShpb::contact_law_usage(law_name));
        law_args.push_back(utils::numeric(FLERR, arg[iarg + 2 + k], false, lmp));
      }
      contact_given = 1;
      iarg += 2 + nargs;
    } else if (key == "surface") {
      need(8, "surface cylinder DIM C1 C2 RADIUS LO HI");
      if (strcmp(arg[iarg + 1], "cylinder") != 0)
        error->all(FLERR,
                   "Fix shpb/bar surface: only 'cylinder DIM C1 C2 RADIUS LO HI' (as "
                   "region cylinder takes them) is known, not '{}'",
                   arg[iarg + 1]);
      const std::string dim = arg[iarg + 2];
      if (dim != "x" && dim != "y" && dim != "z")
        error->all(FLERR, "Fix shpb/bar surface cylinder: the axis must be x, y or z, not '{}'",
                   dim);
      surface_dim = dim[0] - 'x';
      for (int k = 0; k < 5; k++)
        surface_args[k] = utils::numeric(FLERR, arg[iarg + 3 + k], false, lmp);
      surface_given = 1;
      iarg += 8;
    } else if (key == "flat") {
      need(2, "flat");
      flat_deg = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (flat_deg < 0.0 || flat_deg >= 90.0)
        error->all(FLERR,
                   "Fix shpb/bar flat: the loading angle 2 alpha must be in [0, 90) "
                   "degrees, got {}",
                   flat_deg);
      iarg += 2;
    } else if (key == "specimen") {
      need(3, "specimen YOUNGS POISSON");
      specimen_youngs = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      specimen_poisson = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      if (specimen_youngs <= 0.0 || specimen_poisson <= -1.0 || specimen_poisson >= 0.5)
        error->all(FLERR,
                   "Fix shpb/bar specimen: Young's modulus must be > 0 (Pa) and "
                   "Poisson's ratio in (-1, 0.5), got {} {}",
                   specimen_youngs, specimen_poisson);
      iarg += 3;
    } else if (key == "ramp") {
      need(2, "ramp");
      ramp = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (ramp <= 0.0) error->all(FLERR, "Fix shpb/bar ramp must be > 0 (m), got {}", ramp);
      iarg += 2;
    } else if (key == "points") {
      need(2, "points");
      points_per_spacing = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (points_per_spacing < 1.0 || points_per_spacing > 64.0)
        error->all(FLERR,
                   "Fix shpb/bar points (surface points per particle spacing) must be "
                   "in [1, 64], got {}",
                   points_per_spacing);
      iarg += 2;
    } else if (key == "spread") {
      need(2, "spread");
      spread = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (spread < 0.75 || spread > 5.0)
        error->all(FLERR,
                   "Fix shpb/bar spread (kernel radius in particle spacings) must be in "
                   "[0.75, 5], got {}",
                   spread);
      iarg += 2;
    } else if (key == "spread_length") {
      need(2, "spread_length");
      spread_length = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (spread_length <= 0.0)
        error->all(FLERR, "Fix shpb/bar spread_length must be > 0 (distance units), got {}",
                   spread_length);
      iarg += 2;
    } else if (key == "sector") {
      need(2, "sector");
      sector = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (sector <= 0.0 || sector > 90.0)
        error->all(FLERR, "Fix shpb/bar sector must be in (0, 90] degrees, got {}", sector);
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
                 "density youngs poisson pulse far_end gauge face center stiffness contact "
                 "surface flat specimen ramp points spread spread_length sector lead dispersion "
                 "dispersion_diameter pulse_at output output_each_run)",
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
        pulse = std::make_unique<PeriShpb::Pulse>(
            PeriShpb::Pulse::trapezoid(pulse_args[0], pulse_args[1], pulse_args[2], pulse_args[3]));
      else
        pulse = std::make_unique<PeriShpb::Pulse>(PeriShpb::Pulse::from_file(pulse_file));
    } catch (std::invalid_argument &e) {
      error->all(FLERR, "Fix shpb/bar pulse: {}", e.what());
    }
    if (far_end_given)
      error->all(FLERR,
                 "Fix shpb/bar: the incident bar's far end is driven by the pulse; "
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

  if (surface_given) {
    if (surface_dim == axis)
      error->all(FLERR, "Fix shpb/bar surface cylinder: its axis must be across the bar axis {}",
                 "xyz"[axis]);
    try {
      surface = std::make_unique<PeriShpb::DiscSurface>(
          surface_dim, surface_args[0], surface_args[1], surface_args[2], surface_args[3],
          surface_args[4], flat_deg * MY_PI / 180.0);
    } catch (std::invalid_argument &e) {
      error->all(FLERR, "Fix shpb/bar surface: {}", e.what());
    }
    if (sector * MY_PI / 180.0 <= 0.5 * surface->flat_angle())
      error->all(FLERR,
                 "Fix shpb/bar: the sector ({} degrees) must reach beyond the flat's "
                 "half angle ({} degrees)",
                 sector, 0.5 * flat_deg);
  } else if (flat_deg > 0.0) {
    error->all(FLERR, "Fix shpb/bar flat: the flats cut the surface, give 'surface cylinder ...'");
  }
  if (law_name != "penalty") {
    if (!surface)
      error->all(FLERR,
                 "Fix shpb/bar contact {} acts on the specimen's true surface: give "
                 "'surface cylinder DIM C1 C2 RADIUS LO HI' (the disc's region)",
                 law_name);
    if (domain->dimension != 3)
      error->all(FLERR,
                 "Fix shpb/bar contact {} needs a 3d specimen; use contact penalty in "
                 "2d",
                 law_name);
  }

  scalar_flag = 1;
  extscalar = 0;
  vector_flag = 1;
  size_vector = 10;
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
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR,
               "Fix shpb/bar does not work with run_style respa (it acts in post_force, "
               "which respa does not call): use run_style verlet");
  int nincident = 0;
  for (auto *f : modify->get_fix_by_style("^shpb/bar$")) {
    auto *other = dynamic_cast<FixShpbBar *>(f);
    if (!other) continue;
    if (other->incident()) nincident++;
    if (other == this) continue;
    // a test is one bar on each side of the specimen, along one axis
    if (other->axis != axis)
      error->all(FLERR,
                 "Fix shpb/bar {} lies along {}, fix shpb/bar {} along {}: both bars of a "
                 "test lie along one axis",
                 id, "xyz"[axis], other -> id, "xyz"[other->axis]);
    if (other->side == side)
      error->all(FLERR,
                 "Fix shpb/bar {} and {} are both on the {} side of the specimen: the "
                 "incident and the transmitted bar face each other (side lo / hi)",
                 id, other->id, side > 0 ? "lo" : "hi");
  }
  if (nincident > 1) error->all(FLERR, "Fix shpb/bar: only one incident bar may be defined");
  family = nullptr;
  for (auto *f : modify->get_fix_list())
    if ((family = dynamic_cast<FixPeriDG *>(f))) break;
  if (!bar)
    build_bar();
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
      error->all(FLERR, "Fix shpb/bar restart: {} (same bar, dt and gauges are needed)", e.what());
    }
    const double *extra = &restart_state[nbar];
    face0 = extra[0];
    center[0] = extra[1];
    center[1] = extra[2];
    ff_steps = (long) extra[3];
    ff_done = (int) extra[4];
    offset = extra[5];
    force_last = extra[6];
    force_peak = extra[7];
    face_given = center_given = geometry_done = 1;
    if (extra[8] >= 1.0)
      restore_contact_points(restart_contact.data(), restart_contact.size());
    else if (law_name != "penalty")
      error->all(FLERR,
                 "Fix shpb/bar {}: the restart file predates contact laws on the true "
                 "surface; only contact penalty can continue from it",
                 id);
    restart_contact.clear();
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
    // on the true surface's pole for a law on the surface, else on the outermost atom
    if (!face_given)
      face0 = (surface && law_name != "penalty") ? surface->pole(axis, side)
                                                 : ((side > 0) ? glo : ghi);
    if (!center_given) {
      center[0] = all[0] / all[2];
      center[1] = all[1] / all[2];
    }
    geometry_done = 1;
  }

  // some specimen atom must lie in front of the face, within the bar's cross-section
  {
    const double face = face_position(bar->end_displacement());
    const double slack = (surface && law_name != "penalty") ? 0.5 * surface->radius() : 0.0;
    double infront = 0.0, all_infront;
    for (int i = 0; i < nlocal; i++)
      if ((mask[i] & groupbit) && in_cross_section(x[i]) &&
          side * (x[i][axis] - face) >= -1e-12 * MAX(1.0, fabs(face)) - slack)
        infront += 1.0;
    MPI_Allreduce(&infront, &all_infront, 1, MPI_DOUBLE, MPI_SUM, world);
    if (all_infront == 0.0)
      error->all(FLERR,
                 "Fix shpb/bar {}: no specimen atoms in front of the bar face at {} along {} "
                 "within the bar radius {} of ({}, {})",
                 id, face, "xyz"[axis], 0.5 * props.diameter, center[0], center[1]);
  }

  // the particle spacing, from the mean particle volume, for the law and the surface points
  double local[2] = {0.0, 0.0}, global[2];
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) {
      local[0] += atom->peri_flag ? atom->vfrac[i] : 0.0;
      local[1] += 1.0;
    }
  MPI_Allreduce(local, global, 2, MPI_DOUBLE, MPI_SUM, world);
  const double spacing = global[0] > 0.0 ? std::cbrt(global[0] / global[1]) : 0.0;
  // an owner that has moved a spacing across the axis no longer carries its points
  departed = spacing > 0.0 ? spacing : INFINITY;

  if (!law) {
    try {
      law = PeriShpb::create_contact_law(law_name, law_args, contact_setting(spacing));
    } catch (std::invalid_argument &e) {
      error->all(FLERR, "Fix shpb/bar {}: {}", id, e.what());
    }
    if (law->support() == PeriShpb::ContactSupport::TrueSurface && !atom->peri_flag)
      error->all(FLERR, "Fix shpb/bar contact {} needs atom_style peri (particle volumes)",
                 law_name);
    if (!restart_law.empty()) {
      // a continued run must go on with the law it started with
      std::vector<double> coeff = law->coefficients();
      bool same = restart_law == law_name && restart_coeff.size() == coeff.size();
      for (size_t k = 0; same && k < coeff.size(); k++)
        same = fabs(coeff[k] - restart_coeff[k]) <= 1e-12 * fabs(coeff[k]);
      if (!same)
        error->all(FLERR,
                   "Fix shpb/bar {}: the restart file holds contact {} with other "
                   "coefficients than the input's contact {}; give the same contact",
                   id, restart_law, law_name);
    }
    if (comm->me == 0) utils::logmesg(lmp, "fix shpb/bar {}: contact {}\n", id, law->summary());
  }
  if (point_ref.empty()) {
    if (atom->map_style == Atom::MAP_NONE)
      error->all(FLERR, "Fix shpb/bar needs an atom map (atom_modify map array or hash)");
    build_contact_points(spacing);
    // the bar starts at rest against the specimen, not inside it
    locate_points(side * face0);
    const double deepest = *std::max_element(point_gap.begin(), point_gap.end());
    const double tolerance = 1e-3 * MAX(spacing, 1e-12 * MAX(1.0, fabs(face0)));
    if (deepest > tolerance)
      error->all(FLERR,
                 "Fix shpb/bar {}: the face at {} along {} lies inside the specimen (its "
                 "contact points reach {} past it); put the face at or beyond the {}",
                 id, face0, "xyz"[axis], deepest,
                 law -> support() == PeriShpb::ContactSupport::TrueSurface
                     ? "pole of the surface"
                     : "outermost specimen particle");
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

  // contact forces of the current configuration at the current face (the bar is not
  // advanced in set-up)
  const double s_face = side * face_position(bar->end_displacement());
  locate_points(s_face);
  apply_contact(-1.0);
}

/* ----------------------------------------------------------------------
   what a contact law may take from the test
------------------------------------------------------------------------- */

PeriShpb::ContactSetting FixShpbBar::contact_setting(double spacing) const
{
  PeriShpb::ContactSetting setting;
  setting.bar_youngs = props.youngs;
  setting.bar_poisson = props.poisson;
  setting.specimen_youngs = specimen_youngs;
  setting.specimen_poisson = specimen_poisson;
  setting.surface_radius = surface ? surface->radius() : 0.0;
  setting.spacing = spacing;
  setting.time_step = update->dt;
  setting.ramp = ramp;
  // PERI stores mass density as the per-atom mass
  double mass = 0.0, count = 0.0;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & groupbit) {
      mass += atom->rmass ? atom->rmass[i] : atom->mass[atom->type[i]];
      count += 1.0;
    }
  double local[2] = {mass, count}, global[2];
  MPI_Allreduce(local, global, 2, MPI_DOUBLE, MPI_SUM, world);
  setting.density = global[1] > 0.0 ? global[0] / global[1] : 0.0;
  return setting;
}

int FixShpbBar::transverse_axis() const
{
  // across the bar in the disc's plane; without a surface, the second transverse axis (x
  // for bars along y, as in the decks)
  if (surface) return 3 - surface->axis() - axis;
  int t1, t2;
  transverse_axes(t1, t2);
  return t2;
}

/* ----------------------------------------------------------------------
   The contact points, once, from the configuration at the first set-up (the reference):
   - particle centres (penalty): every group atom in the bar's cross-section within half the
     specimen's extent of the face, carried by itself, measure its volume;
   - true surface: points of the surface facing the bar, each carried by the atoms within
     `spread` spacings of it with Wendland weights normalised to 1, measure its projected
     area. The list is gathered so that every rank holds all of it in the same order (by
     point, then tag): the contact force is then independent of the decomposition.
------------------------------------------------------------------------- */

void FixShpbBar::build_contact_points(double spacing)
{
  double **x = atom->x;
  int *mask = atom->mask;
  tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const int t_axis = transverse_axis();
  // entries (point, tag, weight, reference coordinate, volume, transverse coordinate)
  std::vector<double> mine;
  std::vector<PeriShpb::SurfaceSample> samples;

  if (law->support() == PeriShpb::ContactSupport::ParticleCentres) {
    double lo = 1e300, hi = -1e300;
    for (int i = 0; i < nlocal; i++)
      if (mask[i] & groupbit) {
        lo = MIN(lo, x[i][axis]);
        hi = MAX(hi, x[i][axis]);
      }
    double glo, ghi;
    MPI_Allreduce(&lo, &glo, 1, MPI_DOUBLE, MPI_MIN, world);
    MPI_Allreduce(&hi, &ghi, 1, MPI_DOUBLE, MPI_MAX, world);
    const double window = 0.5 * (ghi - glo);
    for (int i = 0; i < nlocal; i++)
      if ((mask[i] & groupbit) && in_cross_section(x[i]) && side * (x[i][axis] - face0) <= window) {
        const double vol = atom->peri_flag ? atom->vfrac[i] : 1.0;
        mine.insert(mine.end(),
                    {(double) tag[i], (double) tag[i], 1.0, x[i][axis], vol,
                     x[i][t_axis] - center[t_axis == (axis + 1) % 3 ? 0 : 1]});
      }
  } else {
    if (!(spacing > 0.0)) error->all(FLERR, "Fix shpb/bar {}: the specimen has no volume", id);
    samples = surface->facing(axis, side, sector * MY_PI / 180.0, spacing / points_per_spacing);
    const double support = spread_length > 0.0 ? spread_length : spread * spacing;
    // only atoms near the sampled part of the surface can carry a point
    double blo[3] = {1e300, 1e300, 1e300}, bhi[3] = {-1e300, -1e300, -1e300};
    for (const auto &p : samples)
      for (int d = 0; d < 3; d++) {
        blo[d] = MIN(blo[d], p.position[d] - support);
        bhi[d] = MAX(bhi[d], p.position[d] + support);
      }
    std::vector<int> near;
    for (int i = 0; i < nlocal; i++)
      if ((mask[i] & groupbit) && x[i][0] >= blo[0] && x[i][0] <= bhi[0] && x[i][1] >= blo[1] &&
          x[i][1] <= bhi[1] && x[i][2] >= blo[2] && x[i][2] <= bhi[2])
        near.push_back(i);
    for (size_t p = 0; p < samples.size(); p++)
      for (int i : near) {
        const double dx = x[i][0] - samples[p].position[0], dy = x[i][1] - samples[p].position[1],
                     dz = x[i][2] - samples[p].position[2];
        const double w = PeriShpb::spread_weight(sqrt(dx * dx + dy * dy + dz * dz), support);
        if (w > 0.0)
          mine.insert(
              mine.end(),
              {(double) p, (double) tag[i], w, x[i][axis], atom->vfrac[i], samples[p].transverse});
      }
  }

  // gather every rank's entries on every rank
  constexpr int W = 6;
  int nmine = (int) mine.size();
  std::vector<int> counts(comm->nprocs), displs(comm->nprocs, 0);
  MPI_Allgather(&nmine, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  for (int r = 1; r < comm->nprocs; r++) displs[r] = displs[r - 1] + counts[r - 1];
  std::vector<double> all(displs.back() + counts.back());
  MPI_Allgatherv(mine.data(), nmine, MPI_DOUBLE, all.data(), counts.data(), displs.data(),
                 MPI_DOUBLE, world);
  const size_t nentries = all.size() / W;
  std::vector<size_t> order(nentries);
  for (size_t e = 0; e < nentries; e++) order[e] = e;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return all[W * a] < all[W * b] || (all[W * a] == all[W * b] && all[W * a + 1] < all[W * b + 1]);
  });

  point_ref.clear();
  point_measure.clear();
  point_transverse.clear();
  owner_start.assign(1, 0);
  owner_tag.clear();
  owner_weight.clear();
  owner_ref.clear();
  owner_volume.clear();
  long dropped = 0;
  for (size_t k = 0; k < nentries;) {
    const double key = all[W * order[k]];
    size_t end = k;
    double wsum = 0.0;
    while (end < nentries && all[W * order[end]] == key) wsum += all[W * order[end++] + 2];
    if (wsum > 0.0) {
      for (size_t m = k; m < end; m++) {
        const double *e = &all[W * order[m]];
        owner_tag.push_back((tagint) e[1]);
        owner_weight.push_back(e[2] / wsum);
        owner_ref.push_back(e[3]);
        owner_volume.push_back(e[4]);
      }
      owner_start.push_back((long) owner_tag.size());
      if (samples.empty()) {
        const double *e = &all[W * order[k]];
        point_ref.push_back(e[3]);
        point_measure.push_back(e[4]);
        point_transverse.push_back(e[5]);
      } else {
        const auto &p = samples[(size_t) key];
        point_ref.push_back(p.position[axis]);
        point_measure.push_back(p.area);
        point_transverse.push_back(p.transverse);
      }
    }
    k = end;
  }
  if (!samples.empty()) dropped = (long) samples.size() - (long) point_ref.size();
  if (point_ref.empty())
    error->all(FLERR,
               "Fix shpb/bar {}: no specimen atoms can take the contact (check the "
               "surface, the face and the bar's cross-section)",
               id);
  if (comm->me == 0)
    utils::logmesg(lmp, "fix shpb/bar {}: {} contact points carried by {} atom entries{}\n", id,
                   point_ref.size(), owner_tag.size(),
                   dropped ? fmt::format(" ({} surface points with no atom within {} m "
                                         "dropped)",
                                         dropped,
                                         spread_length > 0.0 ? spread_length : spread * spacing)
                           : std::string());
  point_gap.assign(point_ref.size(), 0.0);
  point_weight.assign(point_ref.size(), 1.0);
}

double FixShpbBar::carried_share(int i) const
{
  // the penalty contact acts on particle centres, each its own point, as it always did
  if (law->support() != PeriShpb::ContactSupport::TrueSurface) return 1.0;
  double transverse_sq = 0.0;
  if (atom->x0) {
    int t1, t2;
    transverse_axes(t1, t2);
    double d[3] = {atom->x[i][0] - atom->x0[i][0], atom->x[i][1] - atom->x0[i][1],
                   atom->x[i][2] - atom->x0[i][2]};
    domain->minimum_image(d);
    transverse_sq = d[t1] * d[t1] + d[t2] * d[t2];
  }
  const double intact = family && family->family_built() ? family->intact_fraction(i) : 1.0;
  return PeriShpb::carried_share(intact, transverse_sq, departed);
}

/* ----------------------------------------------------------------------
   every point's gap at the face position s_free (along side), from the displacement of its
   owners; the one global reduction of a step
------------------------------------------------------------------------- */

void FixShpbBar::locate_points(double s_free)
{
  double **x = atom->x;
  const size_t npoints = point_ref.size();
  // one reduction of the weighted displacements and the weights of the owners: each carries
  // in proportion to its intact share, so a crushed particle that breaks away from the body
  // (and is squeezed out of the contact) fades out of its points instead of dragging them
  // with it, and a lost one is gone
  point_sums.assign(2 * npoints, 0.0);
  owner_carry.assign(owner_tag.size(), 0.0);
  owner_local.resize(owner_tag.size());
  for (size_t p = 0; p < npoints; p++)
    for (long e = owner_start[p]; e < owner_start[p + 1]; e++) {
      const int i = owner_local[e] = checked_local_index(atom, owner_tag[e], atom->nlocal);
      if (i < 0) continue;
      owner_carry[e] = owner_weight[e] * carried_share(i);
      point_sums[p] += owner_carry[e] * (x[i][axis] - owner_ref[e]);
      point_sums[npoints + p] += owner_carry[e];
    }
  MPI_Allreduce(MPI_IN_PLACE, point_sums.data(), (int) (2 * npoints), MPI_DOUBLE, MPI_SUM, world);
  for (size_t p = 0; p < npoints; p++) {
    point_weight[p] = point_sums[npoints + p];
    // all owners gone: the point has left with them and touches nothing
    point_gap[p] = point_weight[p] > 0.0
        ? s_free - side * (point_ref[p] + point_sums[p] / point_weight[p])
        : -INFINITY;
  }
}

/* ----------------------------------------------------------------------
   contact and bar step solved together (implicit in the bar): the end moves as
   u = u* - c F with c = dt/(2Z), so every point's penetration is g_free - c F and F is the
   root of F = sum measure q(g_free - c F), the same on every rank; stable for any law
------------------------------------------------------------------------- */

void FixShpbBar::post_force(int /*vflag*/)
{
  const double dt = update->dt;
  const double v_free = bar->predicted_end_velocity(0.0);
  const double u_star = bar->end_displacement() + 0.5 * dt * (bar->end_velocity() + v_free);
  const double compliance = 0.5 * dt / bar->impedance();
  const double s_free = side * face0 + u_star;
  locate_points(s_free);

  std::vector<double> measure, gap;
  for (size_t p = 0; p < point_gap.size(); p++)
    if (point_gap[p] > 0.0) {
      measure.push_back(point_measure[p] * point_weight[p]);
      gap.push_back(point_gap[p]);
    }
  double force = 0.0;
  try {
    force = PeriShpb::solve_contact_force(*law, measure, gap, compliance, force_last);
  } catch (std::invalid_argument &e) {
    error->one(FLERR, "Fix shpb/bar {}: {}", id, e.what());
  }
  // rank 0's force drives every rank's copy of the bar, bit for bit
  MPI_Bcast(&force, 1, MPI_DOUBLE, 0, world);
  apply_contact(force);
  force_last = force;
  bar->step(force_last);
}

/* ----------------------------------------------------------------------
   the traction of every point in contact onto its owners (a PERI force is a force density:
   the share w measure q / V); with force < 0 (set-up) the face is where it is (compliance
   0). Energy (as energy density, the LAMMPS PERI convention), points in contact, the loaded
   half-widths and, on rank 0, the points at the largest force follow from the global point
   list alone, with no further communication.
------------------------------------------------------------------------- */

void FixShpbBar::apply_contact(double force)
{
  double **f = atom->f;
  const double shift = force > 0.0 ? 0.5 * update->dt / bar->impedance() * force : 0.0;
  double energy = 0.0, count = 0.0, load = 0.0, mean = 0.0, second = 0.0;
  double tmin = 1e300, tmax = -1e300;
  for (size_t p = 0; p < point_gap.size(); p++) {
    const double g = point_gap[p] - shift;
    if (g <= 0.0) continue;
    // the point's area bears load in the share its owners still carry
    const double traction = law->traction(g);
    const double share = point_measure[p] * point_weight[p] * traction;
    const double w = point_measure[p] * point_weight[p] * law->energy(g);
    for (long e = owner_start[p]; e < owner_start[p + 1]; e++) {
      energy += owner_weight[e] * w / owner_volume[e];
      const int i = owner_local[e];    // found by locate_points this step
      if (i < 0 || owner_carry[e] == 0.0) continue;
      f[i][axis] += side * owner_carry[e] * point_measure[p] * traction / owner_volume[e];
    }
    count += 1.0;
    const double t = point_transverse[p];
    load += share;
    mean += share * t;
    second += share * t * t;
    tmin = MIN(tmin, t);
    tmax = MAX(tmax, t);
  }
  contact_energy = energy;
  ncontact = count;
  if (load > 0.0) {
    mean /= load;
    // an elliptical (Hertz) pressure has <(t - mean)^2> = a^2 / 4
    width_moment = 2.0 * sqrt(MAX(second / load - mean * mean, 0.0));
    width_extent = 0.5 * (tmax - tmin);
  } else {
    width_moment = width_extent = 0.0;
  }
  if (force > force_peak) {
    force_peak = force;
    if (comm->me == 0) {
      peak_penetration.assign(point_gap.size(), 0.0);
      for (size_t p = 0; p < point_gap.size(); p++)
        peak_penetration[p] = MAX(point_gap[p] - shift, 0.0);
    }
  }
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
   6 bar clock (s), 7 face position, 8 contact points in contact (particles for penalty),
   9 loaded half-width from the second moment of the load (2 sqrt(<t^2>), Hertz's a for an
   elliptical pressure), 10 loaded half-width from the extent of the points in contact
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
    case 7:
      return ncontact;
    case 8:
      return width_moment;
    default:
      return width_extent;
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
  if (narg >= 1 && strcmp(arg[0], "write_contact") == 0) {
    if (narg < 2) error->all(FLERR, "Fix_modify {} write_contact FILE: give the file", id);
    if (point_ref.empty())
      error->all(FLERR, "Fix_modify {} write_contact: no run yet, no contact points", id);
    write_contact(arg[1]);
    return 2;
  }
  if (narg < 1 || strcmp(arg[0], "write_output") != 0) return 0;
  if (output_file.empty())
    error->all(FLERR,
               "Fix_modify {} write_output: fix shpb/bar has no output file (keyword "
               "output FILE)",
               id);
  if (!bar) error->all(FLERR, "Fix_modify {} write_output: no run yet, the bar has no record", id);
  write_gauges();
  return 1;
}

/* ----------------------------------------------------------------------
   fix_modify ID write_contact FILE: every contact point with its traction at the largest
   contact force so far (the contact pressure distribution at the peak) and now
------------------------------------------------------------------------- */

void FixShpbBar::write_contact(const std::string &file) const
{
  if (comm->me != 0) return;
  FILE *fp = fopen(file.c_str(), "w");
  if (!fp)
    error->one(FLERR, "Fix shpb/bar cannot write contact file {}: {}", file, utils::getsyserror());
  const double shift = force_last > 0.0 ? 0.5 * update->dt / bar->impedance() * force_last : 0.0;
  fmt::print(fp,
             "# fix shpb/bar {}: contact {}\n# largest contact force {:.12g} N; force now "
             "{:.12g} N\n# transverse: across the bar in the disc plane, from the bar axis "
             "(m); measure: projected area (m^2; volume for particle centres)\n"
             "transverse_m,reference_m,measure,penetration_at_peak_m,traction_at_peak,"
             "penetration_now_m,traction_now\n",
             id, law->summary(), force_peak, force_last);
  for (size_t p = 0; p < point_ref.size(); p++) {
    const double gp = p < peak_penetration.size() ? peak_penetration[p] : 0.0;
    const double gn = MAX(point_gap[p] - shift, 0.0);
    fmt::print(fp, "{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g}\n", point_transverse[p],
               point_ref[p], point_measure[p], gp, law->traction(gp), gn, law->traction(gn));
  }
  fclose(fp);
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
  if (!fp)
    error->one(FLERR, "Fix shpb/bar cannot write gauge file {}: {}", output_file,
               utils::getsyserror());
  fmt::print(fp, "# fix shpb/bar {}: {} bar '{}' L={} m d={} m rho={} E={} nu={}\n", id,
             role == INCIDENT ? "incident" : "transmitted", props.name, props.length,
             props.diameter, props.density, props.youngs, props.poisson);
  fmt::print(fp,
             "# time is the bar clock = LAMMPS time + {:.17g} s; dispersion {}; bar grid "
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
  fmt::print(fp,
             "\n# strains tension-positive; toward/away = waves travelling toward or away "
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
  // the last entry is the version of the contact section that follows (1: named law and
  // its contact points)
  const double extra[NSTATE] = {
      face0,      center[0],  center[1], (double) ff_steps, (double) ff_done, offset,
      force_last, force_peak, 1.0};
  record.insert(record.end(), extra, extra + NSTATE);
  const std::vector<double> contact = pack_contact();
  record.push_back((double) contact.size());
  record.insert(record.end(), contact.begin(), contact.end());
  int size = (int) (record.size() * sizeof(double));
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(record.data(), sizeof(double), record.size(), fp);
}

void FixShpbBar::restart(char *buf)
{
  auto list = (double *) buf;
  const size_t nbar = (size_t) list[0];
  restart_state.assign(list + 1, list + 1 + nbar + NSTATE);
  restart_contact.clear();
  if (list[nbar + NSTATE] >= 1.0) {
    const double *contact = list + 1 + nbar + NSTATE;
    restart_contact.assign(contact + 1, contact + 1 + (size_t) contact[0]);
  }
  bar.reset();
}

/* ----------------------------------------------------------------------
   the contact section of a restart record: the law by name, its coefficients, and the
   contact points with their owners
------------------------------------------------------------------------- */

std::vector<double> FixShpbBar::pack_contact() const
{
  std::vector<double> out;
  const std::string name = law ? law->name() : law_name;
  out.push_back((double) name.size());
  for (char c : name) out.push_back((double) (unsigned char) c);
  const std::vector<double> coeff = law ? law->coefficients() : std::vector<double>();
  out.push_back((double) coeff.size());
  out.insert(out.end(), coeff.begin(), coeff.end());
  const size_t np = point_ref.size();
  out.push_back((double) np);
  for (const auto *v : {&point_ref, &point_measure, &point_transverse})
    out.insert(out.end(), v->begin(), v->end());
  for (size_t p = 0; p <= np; p++) out.push_back((double) owner_start[p]);
  for (tagint t : owner_tag) out.push_back((double) t);
  for (const auto *v : {&owner_weight, &owner_ref, &owner_volume})
    out.insert(out.end(), v->begin(), v->end());
  return out;
}

void FixShpbBar::restore_contact_points(const double *r, size_t n)
{
  size_t k = 0;
  auto next = [&]() {
    if (k >= n)
      error->all(FLERR,
                 "Fix shpb/bar {}: the restart file's contact record is "
                 "truncated",
                 id);
    return r[k++];
  };
  const size_t nname = (size_t) next();
  restart_law.clear();
  for (size_t c = 0; c < nname; c++) restart_law.push_back((char) next());
  const size_t ncoeff = (size_t) next();
  restart_coeff.resize(ncoeff);
  for (auto &c : restart_coeff) c = next();
  if (restart_law != law_name)
    error->all(FLERR,
               "Fix shpb/bar {}: the restart file holds contact {}, the input asks for "
               "contact {}; give the same contact",
               id, restart_law, law_name);
  const size_t np = (size_t) next();
  point_ref.resize(np);
  point_measure.resize(np);
  point_transverse.resize(np);
  for (auto *v : {&point_ref, &point_measure, &point_transverse})
    for (auto &value : *v) value = next();
  owner_start.resize(np + 1);
  for (auto &value : owner_start) value = (long) next();
  const size_t nowner = (size_t) owner_start[np];
  owner_tag.resize(nowner);
  for (auto &t : owner_tag) t = (tagint) next();
  owner_weight.resize(nowner);
  owner_ref.resize(nowner);
  owner_volume.resize(nowner);
  for (auto *v : {&owner_weight, &owner_ref, &owner_volume})
    for (auto &value : *v) value = next();
  point_weight.assign(np, 1.0);
  point_gap.assign(np, 0.0);
}
