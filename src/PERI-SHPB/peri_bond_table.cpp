/* ----------------------------------------------------------------------
   PERI-SHPB: the vectorised bond table of one rank (see peri_bond_table.h)
------------------------------------------------------------------------- */

#include "peri_bond_table.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace PeriShpb {

namespace {

  constexpr int OFFSET_BIAS = 512;    // rounded offsets in [-511, 511] spacings

  // rounded position in spacings, relative to a corner below every particle
  struct SpatialKey {
    std::int64_t row;    // (qz, qy)
    double x;
    int index;
    bool operator<(const SpatialKey &o) const
    {
      if (row != o.row) return row < o.row;
      if (x != o.x) return x < o.x;
      return index < o.index;
    }
  };

  int rounded(double d, double inv_h)
  {
    const double q = std::floor(d * inv_h + 0.5);
    return (int) std::max(-(double) OFFSET_BIAS + 1, std::min((double) OFFSET_BIAS - 1, q));
  }

  // weight-class key: the pair type and the weight with its 4 lowest mantissa bits dropped
  // (weights within a few units in the last place share a class)
  std::uint64_t class_key(int pairtype, double weight)
  {
    std::uint64_t bits;
    std::memcpy(&bits, &weight, sizeof(bits));
    return (bits >> 4) ^ ((std::uint64_t) pairtype << 60) ^
        ((std::uint64_t) pairtype * 0x9E3779B97F4A7C15ull);
  }

}    // namespace

void BondTable::build(const BondTableInput &in)
{
  if (in.nown < 0 || in.nall < in.nown)
    throw std::invalid_argument("bond table: bad particle counts");
  if (!(in.spacing > 0.0)) throw std::invalid_argument("bond table: spacing must be > 0");
  const int nown = in.nown, nall = in.nall;
  const double inv_h = 1.0 / in.spacing;
  nown_ = nown;

  // spatial order: rows of equal rounded (z, y), along x; owned particles, then the ghosts
  // that some bond reaches
  double lo[3] = {0.0, 0.0, 0.0};
  if (nall > 0)
    for (int d = 0; d < 3; d++) {
      lo[d] = in.x[d];
      for (int i = 0; i < nall; i++) lo[d] = std::min(lo[d], in.x[3 * i + d]);
    }
  auto spatial_key = [&](int i) {
    const std::int64_t qy = (std::int64_t) std::floor((in.x[3 * i + 1] - lo[1]) * inv_h + 0.5);
    const std::int64_t qz = (std::int64_t) std::floor((in.x[3 * i + 2] - lo[2]) * inv_h + 0.5);
    return SpatialKey{(qz << 31) | qy, in.x[3 * i], i};
  };
  std::vector<SpatialKey> keys(nown);
  for (int i = 0; i < nown; i++) keys[i] = spatial_key(i);
  std::sort(keys.begin(), keys.end());
  std::vector<char> reached(nall - nown, 0);
  for (int b = 0; b < in.start[nown]; b++)
    if (in.partner[b] >= nown) reached[in.partner[b] - nown] = 1;
  std::vector<SpatialKey> ghost_keys;
  for (int g = 0; g < nall - nown; g++)
    if (reached[g]) ghost_keys.push_back(spatial_key(nown + g));
  std::sort(ghost_keys.begin(), ghost_keys.end());

  slot_atom_.resize(nown + ghost_keys.size());
  atom_slot_.assign(nall, -1);
  for (int p = 0; p < nown; p++) slot_atom_[p] = keys[p].index;
  for (size_t g = 0; g < ghost_keys.size(); g++) slot_atom_[nown + g] = ghost_keys[g].index;
  for (size_t p = 0; p < slot_atom_.size(); p++) atom_slot_[slot_atom_[p]] = (int) p;

  chunks_.clear();
  columns_.clear();
  classes_.clear();
  jindex_.clear();
  r0_offset_.clear();
  wide_r0_.clear();
  factor_.clear();
  crit_.clear();
  bool corrected = false;
  if (in.factor)
    for (int i = 0; i < nown && !corrected; i++)
      for (int b = in.start[i]; b < in.start[i + 1]; b++)
        if (in.factor[i][in.slot[b]] != 1.0) corrected = true;

  std::unordered_map<std::uint64_t, int> class_of;
  int last_type = -1, last_class = -1;
  double last_weight = 0.0;
  auto intern = [&](int pairtype, double weight) {
    if (pairtype == last_type && weight == last_weight) return last_class;
    const std::uint64_t k = class_key(pairtype, weight);
    auto it = class_of.find(k);
    int c;
    if (it != class_of.end() && classes_[it->second].pairtype == pairtype) {
      c = it->second;
    } else {
      c = (int) classes_.size();
      classes_.push_back({pairtype, weight});
      class_of[k] = c;
    }
    last_type = pairtype, last_weight = weight, last_class = c;
    return c;
  };

  // bonds of a chunk are placed in columns by their rounded offset: a dense table of the
  // offsets within `reach` spacings (every offset of a lattice family) finds the open
  // columns of an offset; a column takes a bond if the bond's lane is free, its weight class
  // matches and its partner is not in the column yet, else the next column of that offset
  int reach = 1;
  for (int i = 0; i < nown; i++)
    for (int b = in.start[i]; b < in.start[i + 1]; b++)
      for (int d = 0; d < 3; d++)
        reach = std::max(reach,
                         std::abs(rounded(in.x[3 * in.partner[b] + d] - in.x[3 * i + d], inv_h)));
  const int side = 2 * reach + 1;
  cell_head_.assign((size_t) side * side * side, -1);
  struct Open {
    int next;    // next open column of the same offset, -1: none
    int cls;
    unsigned mask;
    int jl[WIDTH];
    double r0[WIDTH], factor[WIDTH];
  };
  std::vector<Open> open;
  std::vector<int> touched;
  for (int p0 = 0; p0 < nown;) {
    // a chunk: up to WIDTH consecutive slots of one row
    int n = 1;
    while (n < WIDTH && p0 + n < nown && keys[p0 + n].row == keys[p0].row) n++;
    Chunk ch{p0, n, (int) columns_.size(), 0};
    open.clear();
    touched.clear();
    for (int l = 0; l < n; l++) {
      const int i = slot_atom_[p0 + l];
      const int pi = p0 + l;
      for (int b = in.start[i]; b < in.start[i + 1]; b++) {
        const int j = in.partner[b];
        const int pj = atom_slot_[j];
        if (j < nown && pj < pi) continue;    // stored at j's end
        if (j < nown && pj == pi)
          throw std::invalid_argument("bond table: a particle bonded to itself");
        const int ox = rounded(in.x[3 * j] - in.x[3 * i], inv_h);
        const int oy = rounded(in.x[3 * j + 1] - in.x[3 * i + 1], inv_h);
        const int oz = rounded(in.x[3 * j + 2] - in.x[3 * i + 2], inv_h);
        // columns in the order of (ox, oz, oy): consecutive columns update different rows of
        // partners, so that a column's partner forces are not loaded while the previous
        // column's overlapping stores are still in flight
        const int cell = ((ox + reach) * side + (oz + reach)) * side + (oy + reach);
        const int k = in.slot[b];
        const int cls = intern((in.type[i] - 1) * in.ntypes + (in.type[j] - 1), in.weight[i][k]);
        // walk the cell's open columns by index: a new column may reallocate `open`, so no
        // pointer into it may be held across the emplace_back
        if (cell_head_[cell] < 0) touched.push_back(cell);
        int at = cell_head_[cell], prev = -1;
        while (at >= 0) {
          const Open &o = open[at];
          bool fits = o.cls == cls && !(o.mask & (1u << l));
          for (int k = 0; k < WIDTH && fits; k++)
            if ((o.mask & (1u << k)) && o.jl[k] == pj) fits = false;
          if (fits) break;
          prev = at;
          at = o.next;
        }
        if (at < 0) {
          at = (int) open.size();
          open.emplace_back();
          open[at].next = -1;
          open[at].cls = cls;
          open[at].mask = 0;
          if (prev < 0)
            cell_head_[cell] = at;
          else
            open[prev].next = at;
        }
        Open &o = open[at];
        o.mask |= 1u << l;
        o.jl[l] = pj;
        o.r0[l] = in.r0[i][k];
        o.factor[l] = in.factor ? in.factor[i][k] : 1.0;
      }
    }
    std::sort(touched.begin(), touched.end());
    for (const int cell : touched) {
      for (int k = cell_head_[cell]; k >= 0; k = open[k].next) {
        const Open &o = open[k];
        int first = 0;
        while (!(o.mask & (1u << first))) first++;
        Column col{o.r0[first], 0, o.cls, -1, (std::uint16_t) o.mask, CONTIGUOUS, 0};
        const size_t lane0 = r0_offset_.size();
        r0_offset_.resize(lane0 + WIDTH, 0.0f);
        if (corrected) {
          factor_.resize(lane0 + WIDTH, 1.0);
          crit_.resize(lane0 + WIDTH, 1.0f);
        }
        bool narrow = true;
        for (int l = 0; l < WIDTH; l++) {
          if (!(o.mask & (1u << l))) continue;
          const float offset = (float) (o.r0[l] - col.r0);
          r0_offset_[lane0 + l] = offset;
          if (col.r0 + (double) offset != o.r0[l]) narrow = false;
          if (corrected) {
            factor_[lane0 + l] = o.factor[l];
            crit_[lane0 + l] = (float) (1.0 / std::sqrt(o.factor[l]));
          }
        }
        if (!narrow) {
          col.kind |= WIDE;
          col.wide = (std::int32_t) wide_r0_.size();
          for (int l = 0; l < WIDTH; l++) wide_r0_.push_back((o.mask & (1u << l)) ? o.r0[l] : 1.0);
        }
        // contiguous: lane l's partner is slot j + l for every lane that holds a bond
        const int base = o.jl[first] - first;
        bool contiguous = base >= 0;
        for (int l = 0; l < WIDTH && contiguous; l++)
          if ((o.mask & (1u << l)) && o.jl[l] != base + l) contiguous = false;
        if (contiguous) {
          col.j = base;
        } else {
          col.kind |= GATHER;
          col.j = (std::int32_t) jindex_.size();
          for (int l = 0; l < WIDTH; l++)
            jindex_.push_back((o.mask & (1u << l)) ? o.jl[l] : o.jl[first]);
        }
        columns_.push_back(col);
      }
      cell_head_[cell] = -1;
    }
    ch.col_end = (int) columns_.size();
    chunks_.push_back(ch);
    p0 += n;
  }
  // give back what the growth of the arrays left over (kept for the next build otherwise)
  auto trim = [](auto &v) {
    if (v.capacity() > v.size() + v.size() / 4) v.shrink_to_fit();
  };
  trim(columns_);
  trim(chunks_);
  trim(jindex_);
  trim(r0_offset_);
  trim(wide_r0_);
  trim(factor_);
  trim(crit_);
}

std::size_t BondTable::nbonds() const
{
  std::size_t n = 0;
  for (const Column &c : columns_) n += (std::size_t) __builtin_popcount(c.mask);
  return n;
}

double BondTable::bytes() const
{
  return (double) columns_.capacity() * sizeof(Column) + chunks_.capacity() * sizeof(Chunk) +
      classes_.capacity() * sizeof(WeightClass) + jindex_.capacity() * sizeof(int) +
      r0_offset_.capacity() * sizeof(float) + wide_r0_.capacity() * sizeof(double) +
      factor_.capacity() * sizeof(double) + crit_.capacity() * sizeof(float);
}

double BondTable::contiguous_share() const
{
  if (columns_.empty()) return 1.0;
  std::size_t n = 0;
  for (const Column &c : columns_) n += !(c.kind & GATHER);
  return (double) n / columns_.size();
}

double BondTable::lane_fill() const
{
  if (columns_.empty()) return 1.0;
  return (double) nbonds() / ((double) columns_.size() * WIDTH);
}

}    // namespace PeriShpb
