/* -*- c++ -*- ----------------------------------------------------------
   PERI-SHPB: the local index of an atom by ID, checked (shared by fix peri/dg and fix
   shpb/bar)
------------------------------------------------------------------------- */

#ifndef LMP_PERI_ATOM_LOOKUP_H
#define LMP_PERI_ATOM_LOOKUP_H

#include "atom.h"

namespace LAMMPS_NS {

// The local index below `limit` (nlocal: owned atoms only; nlocal + nghost: ghosts too) of
// the atom with ID `id`, or -1 when no such atom is here. atom->map alone is not enough:
// after delete_atoms, or atoms lost through a fixed boundary, its array keeps stale entries
// above map_tag_max and for the IDs that are gone, so the ID found is checked.
inline int checked_local_index(Atom *atom, tagint id, int limit)
{
  if (id <= 0 || id > atom->map_tag_max) return -1;
  const int i = atom->map(id);
  if (i < 0 || i >= limit || atom->tag[i] != id) return -1;
  return i;
}

}    // namespace LAMMPS_NS

#endif
