/* -*- c++ -*- ----------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)

   The bond table of one rank: every intact bond of its particles, laid out for a
   vectorised bond loop (peri_bond_kernel.h). Nothing here depends on LAMMPS
   (tests/unit/test_peri_bond_table.cpp).

   Layout (a sliced-ELLPACK form of the bond list):
     - The particles are renumbered in a spatial order ("slots"): owned particles first,
       sorted into rows along x (same rounded y and z, in units of the spacing), then the
       ghost particles some bond reaches, in the same order. The loop reads positions and
       accumulates forces in arrays of this order.
     - Owned particles are cut into chunks of up to WIDTH consecutive slots of one row: the
       lanes of a SIMD vector.
     - The bonds of a chunk form columns: one bond per lane at most, all lanes of a column
       with the same rounded bond vector (lattice offset) and the same weight class. On a
       lattice the partners of a column are consecutive slots, so the column stores only the
       first partner ("contiguous"); otherwise it stores one partner index per lane.
     - Each bond is stored once: a bond between two owned particles at the end with the
       lower slot (half list: the loop adds the partner's force too), a bond to a ghost at
       the owned end (the rank that owns the ghost evaluates it from its side as well).
     - Per column a reference length r0_c and per lane the float r0 - r0_c, exact (r0 is
       recovered to the last bit) whenever the lanes' lengths agree in their leading 29 bits,
       as on a lattice; a column whose lengths do not ("wide": irregular particle sets) keeps
       one double per lane instead. With a surface correction, per lane the bond's
       micro-modulus factor G (double) and 1/sqrt(G) (float). Per column a weight class (type
       pair, quadrature weight).
   A bond that breaks has its lane bit cleared in the column's mask: it stays in place with
   weight 0 until the next rebuild, so the loop has no branch on broken bonds.
------------------------------------------------------------------------- */

#ifndef PERI_SHPB_PERI_BOND_TABLE_H
#define PERI_SHPB_PERI_BOND_TABLE_H

#include "peri_simd.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace PeriShpb {

// the bonds of the particles one rank owns, as the caller hands them to the builder
struct BondTableInput {
  int nown = 0;                 // owned particles are local indices 0 .. nown-1
  int nall = 0;                 // owned and ghost particles
  const double *x = nullptr;    // 3 * nall positions (spatial order and bond offsets)
  double spacing = 1.0;         // particle spacing: rows and offsets are rounded with it
  // CSR over owned particles (start has nown + 1 entries): every intact bond of particle i,
  // owned-owned bonds listed at both ends (the builder keeps one): the partner's local index
  // (the right periodic image), and the bond's slot in i's rows of the arrays below
  const int *start = nullptr;
  const int *partner = nullptr;
  const std::uint16_t *slot = nullptr;
  // per particle and slot: reference length, quadrature weight, micro-modulus factor G_ij
  // (nullptr: all 1)
  const double *const *r0 = nullptr;
  const double *const *weight = nullptr;
  const double *const *factor = nullptr;
  // per particle: type (1..ntypes); the bond's type pair is (type_i - 1) ntypes + type_j - 1
  const int *type = nullptr;
  int ntypes = 1;
};

class BondTable {
 public:
  static constexpr int WIDTH = simd::WIDTH;
  // kind bits of a column
  enum ColumnKind : std::uint8_t { CONTIGUOUS = 0, GATHER = 1, WIDE = 2 };

  struct Column {
    double r0;             // reference length the lanes' float offsets add to
    std::int32_t j;        // CONTIGUOUS: slot of lane 0's partner; GATHER: offset into jindex
    std::int32_t cls;      // weight class
    std::int32_t wide;     // WIDE: offset of the lanes' lengths in wide_r0
    std::uint16_t mask;    // lanes holding an intact bond
    std::uint8_t kind;
    std::uint8_t unused;
  };
  struct Chunk {
    std::int32_t first;    // slot of lane 0
    std::int32_t lanes;    // number of particles (1 .. WIDTH)
    std::int32_t col_begin, col_end;
  };
  struct WeightClass {
    int pairtype;
    double weight;
  };

  void build(const BondTableInput &in);

  // renumbering: slot -> local index (owned slots 0..nown-1, then ghosts)
  const std::vector<int> &slot_atom() const { return slot_atom_; }
  int nown() const { return nown_; }
  int nslot() const { return (int) slot_atom_.size(); }
  // slot of a local index (-1: a ghost no bond reaches)
  const std::vector<int> &atom_slot() const { return atom_slot_; }

  const std::vector<Chunk> &chunks() const { return chunks_; }
  std::vector<Column> &columns() { return columns_; }
  const std::vector<Column> &columns() const { return columns_; }
  const std::vector<WeightClass> &classes() const { return classes_; }
  const std::vector<int> &jindex() const { return jindex_; }
  // reference length of lane l of column c
  double r0(int c, int l) const
  {
    const Column &col = columns_[c];
    return (col.kind & WIDE) ? wide_r0_[col.wide + l]
                             : col.r0 + (double) r0_offset_[(size_t) c * WIDTH + l];
  }
  // per lane, WIDTH entries per column: r - r0_c (0 in lanes without a bond)
  const std::vector<float> &r0_offset() const { return r0_offset_; }
  const std::vector<double> &wide_r0() const { return wide_r0_; }
  const std::vector<double> &factor() const { return factor_; }     // empty without correction
  const std::vector<float> &crit_scale() const { return crit_; }    // empty without correction
  bool corrected() const { return !factor_.empty(); }

  // the partner slot of lane l of column c
  int partner(int c, int l) const
  {
    const Column &col = columns_[c];
    return (col.kind & GATHER) ? jindex_[col.j + l] : col.j + l;
  }
  // slot of lane l's particle of the chunk that holds column c
  std::size_t nbonds() const;    // intact bonds in the table
  double bytes() const;          // memory of the table (excluding the per-slot arrays)
  // share of columns whose partners are consecutive slots, and of lanes that hold a bond
  double contiguous_share() const;
  double lane_fill() const;

 private:
  int nown_ = 0;
  std::vector<int> slot_atom_, atom_slot_;
  std::vector<Chunk> chunks_;
  std::vector<Column> columns_;
  std::vector<WeightClass> classes_;
  std::vector<int> jindex_;
  std::vector<double> wide_r0_, factor_;
  std::vector<float> r0_offset_;
  std::vector<float> crit_;
  std::vector<int> cell_head_;    // builder's scratch
};

}    // namespace PeriShpb

#endif
