/* ----------------------------------------------------------------------
   PERI-SHPB: registration of the package's styles with LAMMPS's plugin loader
------------------------------------------------------------------------- */

#include "lammpsplugin.h"
#include "version.h"

#include "compute_peri_fragments.h"
#include "compute_shpb_gauge.h"
#include "fix_peri_dg.h"
#include "fix_peri_neigh_dg.h"
#include "fix_shpb_bar.h"
#include "pair_peri_pmb_rate.h"
#include "pair_peri_pmb_rate_compat.h"

using namespace LAMMPS_NS;

static Pair *pair_peri_pmb_rate_creator(LAMMPS *lmp)
{
  return new PairPeriPMBRate(lmp);
}

static Pair *pair_peri_pmb_rate_compat_creator(LAMMPS *lmp)
{
  return new PairPeriPMBRateCompat(lmp);
}

static Compute *compute_shpb_gauge_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new ComputeShpbGauge(lmp, argc, argv);
}

static Compute *compute_peri_fragments_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new ComputePeriFragments(lmp, argc, argv);
}

static Fix *fix_shpb_bar_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixShpbBar(lmp, argc, argv);
}

static Fix *fix_peri_dg_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixPeriDG(lmp, argc, argv);
}

static Fix *fix_peri_neigh_dg_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixPeriNeighDG(lmp, argc, argv);
}

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto register_plugin = (lammpsplugin_regfunc) regfunc;
  lammpsplugin_t plugin;
  plugin.version = LAMMPS_VERSION;
  plugin.author = "PERI-SHPB developers";
  plugin.handle = handle;

  plugin.style = "pair";
  plugin.name = "peri/pmb/rate";
  plugin.info = "PERI-SHPB: strain-rate-dependent PMB peridynamics";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &pair_peri_pmb_rate_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "peri/pmb/rate/compat";
  plugin.info = "PERI-SHPB: LAMMPS's peri/pmb on the vectorised bond table of peri/pmb/rate";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &pair_peri_pmb_rate_compat_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "peri/dg";
  plugin.info = "PERI-SHPB: peridynamic bond family and DG-style quadrature";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &fix_peri_dg_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "PERI_NEIGH/DG";
  plugin.info = "PERI-SHPB: fix peri/dg's bond family as a PERI_NEIGH fix, for compute damage/atom";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &fix_peri_neigh_dg_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "shpb/bar";
  plugin.info = "PERI-SHPB: Hopkinson bar as an exact 1D wave field in contact with a specimen";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &fix_shpb_bar_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.style = "compute";
  plugin.name = "shpb/gauge";
  plugin.info = "PERI-SHPB: virtual strain gauge on the specimen";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &compute_shpb_gauge_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "peri/fragments";
  plugin.info = "PERI-SHPB: fragments of a peridynamic body (connected intact bonds)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &compute_peri_fragments_creator;
  (*register_plugin)(&plugin, lmp);
}
