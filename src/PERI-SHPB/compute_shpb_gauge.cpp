/* ----------------------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)

   compute shpb/gauge: a virtual strain gauge bonded to the specimen, like the BF120-3AA
   foil gauge (3 mm grid) at the centre of the Brazilian disc of He et al. (section 2),
   which measures the strain along the tension direction; Fig. 5 takes the strain rate
   from the slope of its strain-time curve.
------------------------------------------------------------------------- */

#include "compute_shpb_gauge.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "update.h"

#include <cmath>
#include <cstring>
#include <string>

using namespace LAMMPS_NS;
using PeriShpb::GaugeFace;
using PeriShpb::GaugeSums;

namespace {
// the grid length of the paper's BF120-3AA gauge, in metres
constexpr double DEFAULT_LENGTH_SI = 3e-3;
constexpr int NVECTOR = 4;
const char *const AXIS_NAME[3] = {"x", "y", "z"};

int parse_axis(const char *word)
{
  if (strcmp(word, "x") == 0) return 0;
  if (strcmp(word, "y") == 0) return 1;
  if (strcmp(word, "z") == 0) return 2;
  return -1;
}

const char *face_side_name(GaugeFace face)
{
  if (face == GaugeFace::LO) return "lo";
  if (face == GaugeFace::HI) return "hi";
  return "none";
}
}    // namespace

/* ----------------------------------------------------------------------
   compute ID group shpb/gauge [center cx cy cz] [direction x|y|z] [length L] [width W]
                               [face x|y|z lo|hi|none] [reading centroids|ends]
------------------------------------------------------------------------- */

ComputeShpbGauge::ComputeShpbGauge(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), center_user(0), width_user(0), placed(0), read_at_ends(0)
{
  if (!atom->peri_flag)
    error->all(FLERR,
               "Compute shpb/gauge requires atom_style peri (it measures displacements from "
               "the reference positions x0 that atom style stores)");

  int length_given = 0, normal_given = 0;
  int iarg = 3;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "center") == 0) {
      if (iarg + 4 > narg) utils::missing_cmd_args(FLERR, "compute shpb/gauge center", error);
      for (int k = 0; k < 3; k++)
        geom.center[k] = utils::numeric(FLERR, arg[iarg + 1 + k], false, lmp);
      center_user = 1;
      iarg += 4;
    } else if (strcmp(arg[iarg], "direction") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "compute shpb/gauge direction", error);
      geom.direction = parse_axis(arg[iarg + 1]);
      if (geom.direction < 0)
        error->all(FLERR, "Unknown compute shpb/gauge direction '{}': use x, y or z",
                   arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(arg[iarg], "length") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "compute shpb/gauge length", error);
      geom.length = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      length_given = 1;
      iarg += 2;
    } else if (strcmp(arg[iarg], "width") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "compute shpb/gauge width", error);
      geom.width = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (geom.width <= 0.0)
        error->all(FLERR, "Compute shpb/gauge width must be > 0 (got {})", geom.width);
      width_user = 1;
      iarg += 2;
    } else if (strcmp(arg[iarg], "face") == 0) {
      if (iarg + 3 > narg)
        utils::missing_cmd_args(FLERR, "compute shpb/gauge face (axis and lo, hi or none)", error);
      geom.normal = parse_axis(arg[iarg + 1]);
      if (geom.normal < 0)
        error->all(FLERR, "Unknown compute shpb/gauge face axis '{}': use x, y or z",
                   arg[iarg + 1]);
      if (strcmp(arg[iarg + 2], "lo") == 0)
        geom.face = GaugeFace::LO;
      else if (strcmp(arg[iarg + 2], "hi") == 0)
        geom.face = GaugeFace::HI;
      else if (strcmp(arg[iarg + 2], "none") == 0)
        geom.face = GaugeFace::NONE;
      else
        error->all(FLERR, "Unknown compute shpb/gauge face side '{}': use lo, hi or none",
                   arg[iarg + 2]);
      normal_given = 1;
      iarg += 3;
    } else if (strcmp(arg[iarg], "reading") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "compute shpb/gauge reading", error);
      if (strcmp(arg[iarg + 1], "ends") == 0)
        read_at_ends = 1;
      else if (strcmp(arg[iarg + 1], "centroids") == 0)
        read_at_ends = 0;
      else
        error->all(FLERR, "Unknown compute shpb/gauge reading '{}': use centroids or ends",
                   arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR,
                 "Unknown compute shpb/gauge keyword '{}' (known: center, direction, length, "
                 "width, face, reading)",
                 arg[iarg]);
    }
  }

  if (!length_given) {
    if (strcmp(update->unit_style, "si") != 0)
      error->all(FLERR,
                 "Compute shpb/gauge needs 'length L' with units {} (the default 3e-3 is the "
                 "3 mm gauge in metres and applies to units si only)",
                 update->unit_style);
    geom.length = DEFAULT_LENGTH_SI;
  }
  if (geom.length <= 0.0)
    error->all(FLERR, "Compute shpb/gauge length must be > 0 (got {})", geom.length);

  // the gauge lies on a face plane: by default z (a disc of axis z); a gauge along z needs
  // to be told which plane it lies in
  if (!normal_given && geom.direction == 2)
    error->all(FLERR,
               "Compute shpb/gauge direction z needs 'face x|y lo|hi|none' to say which face "
               "plane the gauge lies in");
  if (geom.direction == geom.normal)
    error->all(FLERR,
               "Compute shpb/gauge direction {} lies along the face normal: the gauge must lie in "
               "the face plane (use a face axis other than {})",
               AXIS_NAME[geom.direction], AXIS_NAME[geom.direction]);
  if (domain->dimension == 2 && (geom.normal != 2 || geom.direction == 2))
    error->all(FLERR,
               "Compute shpb/gauge in 2d measures in the xy plane: direction x or y, face z");
  if (domain->dimension == 2 && !width_user)
    error->all(FLERR,
               "Compute shpb/gauge in 2d needs 'width W' (the volumes of a 2d sheet's particles "
               "do not give their spacing without the sheet thickness)");

  scalar_flag = 1;
  vector_flag = 1;
  size_vector = NVECTOR;
  extscalar = 0;
  extvector = 0;
  vector = new double[NVECTOR];
  for (int k = 0; k < NVECTOR; k++) vector[k] = 0.0;
}

/* ---------------------------------------------------------------------- */

ComputeShpbGauge::~ComputeShpbGauge()
{
  delete[] vector;
}

/* ----------------------------------------------------------------------
   the defaults derived from the reference positions (centre, width, face positions), settled
   at the first set-up
------------------------------------------------------------------------- */

void ComputeShpbGauge::place()
{
  double **x0 = atom->x0;
  double *vfrac = atom->vfrac;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int nrm = geom.normal;

  // sums of x0 (3), vfrac and the particle count; extremes of x0 along the face normal
  double mine[5] = {0.0, 0.0, 0.0, 0.0, 0.0}, all[5];
  double lo = INFINITY, hi = -INFINITY;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    for (int k = 0; k < 3; k++) mine[k] += x0[i][k];
    mine[3] += vfrac[i];
    mine[4] += 1.0;
    lo = MIN(lo, x0[i][nrm]);
    hi = MAX(hi, x0[i][nrm]);
  }
  MPI_Allreduce(mine, all, 5, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(&lo, &geom.face_lo, 1, MPI_DOUBLE, MPI_MIN, world);
  MPI_Allreduce(&hi, &geom.face_hi, 1, MPI_DOUBLE, MPI_MAX, world);
  const double count = all[4];
  if (count == 0.0)
    error->all(FLERR, "Compute shpb/gauge group {} has no particles", group->names[igroup]);

  if (!center_user)
    for (int k = 0; k < 3; k++) geom.center[k] = all[k] / count;
  if (!width_user) {
    const double mean_volume = all[3] / count;
    if (!(mean_volume > 0.0))
      error->all(FLERR,
                 "Compute shpb/gauge: the particles of group {} have no volume (set group ... "
                 "volume V), so there is no default width: set the volumes or give 'width W'",
                 group->names[igroup]);
    geom.width = cbrt(mean_volume);
  }
}

/* ---------------------------------------------------------------------- */

void ComputeShpbGauge::init()
{
  // the gauge is placed at the first run's set-up and stays there: particles lost or deleted
  // later would otherwise move its centroid and face, and the gauge with them
  if (!placed) place();
  placed = 1;
  const int nrm = geom.normal;

  GaugeSums sums;
  measure(sums);
  check_slabs(sums);

  if (comm->me == 0) {
    const int d = geom.direction;
    utils::logmesg(lmp,
                   "compute shpb/gauge {}: along {} at ({:.6g}, {:.6g}, {:.6g}), length {:.6g}, "
                   "width {:.4g}, face {} {}: {:.0f} + {:.0f} particles, measured over {:.6g}\n",
                   id, AXIS_NAME[d], geom.center[0], geom.center[1], geom.center[2], geom.length,
                   geom.width, AXIS_NAME[nrm], face_side_name(geom.face),
                   sums.v[GaugeSums::N_MINUS], sums.v[GaugeSums::N_PLUS],
                   read_at_ends ? sums.measured_length(geom.length) : sums.span());
  }
}

/* ----------------------------------------------------------------------
   per-slab sums over the whole group: displacement along the gauge u_d = (x - x0)_d, taken
   as the minimum image in periodic dimensions, and reference coordinate x0_d - c_d
------------------------------------------------------------------------- */

void ComputeShpbGauge::measure(GaugeSums &sums)
{
  double **x = atom->x;
  double **x0 = atom->x0;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int d = geom.direction;

  GaugeSums mine;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const int slabs = PeriShpb::gauge_slabs(geom, x0[i]);
    if (!slabs) continue;
    double u[3] = {x[i][0] - x0[i][0], x[i][1] - x0[i][1], x[i][2] - x0[i][2]};
    domain->minimum_image(u);
    mine.add(slabs, x0[i][d] - geom.center[d], u[d]);
  }
  MPI_Allreduce(mine.v, sums.v, GaugeSums::SIZE, MPI_DOUBLE, MPI_SUM, world);
}

/* ---------------------------------------------------------------------- */

void ComputeShpbGauge::check_slabs(const GaugeSums &sums)
{
  const int d = geom.direction;
  if (!sums.complete()) {
    const double end = sums.v[GaugeSums::N_MINUS] == 0.0 ? geom.center[d] - 0.5 * geom.length
                                                         : geom.center[d] + 0.5 * geom.length;
    const int t = PeriShpb::gauge_lateral_axis(geom.direction, geom.normal);
    std::string where = fmt::format("{} = {:.6g} +- {:.4g}, {} = {:.6g} +- {:.4g}", AXIS_NAME[d],
                                    end, geom.width, AXIS_NAME[t], geom.center[t], geom.width);
    if (geom.face == GaugeFace::LO)
      where +=
          fmt::format(", {} <= {:.6g} + {:.4g}", AXIS_NAME[geom.normal], geom.face_lo, geom.width);
    else if (geom.face == GaugeFace::HI)
      where +=
          fmt::format(", {} >= {:.6g} - {:.4g}", AXIS_NAME[geom.normal], geom.face_hi, geom.width);
    error->all(FLERR,
               "Compute shpb/gauge {}: no particle of group {} at the gauge end ({}, by "
               "reference position): the gauge lies outside the specimen; check center, "
               "direction, length, width and face",
               id, group->names[igroup], where);
  }
  if (!(sums.span() > 0.0))
    error->all(FLERR,
               "Compute shpb/gauge {}: both gauge ends average the same particles (length {:.4g} "
               "is too short for width {:.4g}); give a longer length or a smaller width{}",
               id, geom.length, geom.width,
               width_user ? ""
                          : " (the default is the cube root of the mean particle volume: "
                            "are the particle volumes set?)");
}

/* ---------------------------------------------------------------------- */

double ComputeShpbGauge::compute_scalar()
{
  invoked_scalar = update->ntimestep;
  GaugeSums sums;
  measure(sums);
  check_slabs(sums);
  scalar = read_at_ends ? sums.strain(geom.length)
                        : PeriShpb::gauge_strain(sums.displacement_difference(), sums.span());
  return scalar;
}

/* ----------------------------------------------------------------------
   1 = strain, 2 = particles in the two end slabs, 3 = displacement difference,
   4 = reference length the difference is taken over (L, or the span of the slab centroids
   where a slab holds one lattice plane)
------------------------------------------------------------------------- */

void ComputeShpbGauge::compute_vector()
{
  invoked_vector = update->ntimestep;
  GaugeSums sums;
  measure(sums);
  check_slabs(sums);
  const double length = read_at_ends ? sums.measured_length(geom.length) : sums.span();
  vector[0] = read_at_ends ? sums.strain(geom.length)
                           : PeriShpb::gauge_strain(sums.displacement_difference(), length);
  vector[1] = sums.v[GaugeSums::N_MINUS] + sums.v[GaugeSums::N_PLUS];
  vector[2] = vector[0] * length;
  vector[3] = length;
}
