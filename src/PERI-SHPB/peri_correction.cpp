/* ----------------------------------------------------------------------
   PERI-SHPB: the registry of fix peri/dg's surface corrections (see peri_correction.h), and
   correction `none`
------------------------------------------------------------------------- */

#include "peri_correction.h"

#include <vector>

namespace LAMMPS_NS {

#define SURFACE_CORRECTION(name, factory) std::unique_ptr<PeriSurfaceCorrection> factory(LAMMPS *);
#include "peri_corrections.def"
#undef SURFACE_CORRECTION

namespace {
  struct Entry {
    const char *name;
    std::unique_ptr<PeriSurfaceCorrection> (*factory)(LAMMPS *);
  };
  const std::vector<Entry> &registry()
  {
    static const std::vector<Entry> entries = {
#define SURFACE_CORRECTION(name, factory) {name, &factory},
#include "peri_corrections.def"
#undef SURFACE_CORRECTION
    };
    return entries;
  }

  // every bond keeps the bulk micro-modulus
  class NoCorrection : public PeriSurfaceCorrection {
   public:
    using PeriSurfaceCorrection::PeriSurfaceCorrection;
    std::string name() const override { return "none"; }
    void apply(FixPeriDG &, const int *, int) override {}
  };
}    // namespace

std::unique_ptr<PeriSurfaceCorrection> make_correction_none(LAMMPS *lmp)
{
  return std::make_unique<NoCorrection>(lmp);
}

std::unique_ptr<PeriSurfaceCorrection> PeriSurfaceCorrection::create(LAMMPS *lmp,
                                                                     const std::string &name)
{
  for (const auto &e : registry())
    if (name == e.name) return e.factory(lmp);
  return nullptr;
}

std::string PeriSurfaceCorrection::known_names()
{
  std::string out;
  for (const auto &e : registry()) out += std::string(out.empty() ? "" : ", ") + e.name;
  return out;
}

}    // namespace LAMMPS_NS
