/* ----------------------------------------------------------------------
   PERI-SHPB: partial-volume quadrature and surface correction of the bond family
   (no LAMMPS dependency)
------------------------------------------------------------------------- */

#include "peri_quadrature.h"

#include "peri_pmb_kernels.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace PeriShpb {

namespace {
  void require_dimension(int dimension)
  {
    if (dimension != 2 && dimension != 3)
      throw std::invalid_argument("dimension must be 2 or 3, got " + std::to_string(dimension));
  }

  void require_positive(double value, const char *what)
  {
    if (!(value > 0.0) || !std::isfinite(value))
      throw std::invalid_argument(std::string(what) + " must be a positive number");
  }

  void require_non_negative(double value, const char *what)
  {
    if (!(value >= 0.0) || !std::isfinite(value))
      throw std::invalid_argument(std::string(what) + " must be a non-negative number");
  }

  double length3(const double *v)
  {
    return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  }

  // Squared distances from the origin to the nearest and farthest points of the cell: they
  // decide the wholly-inside and wholly-outside cases exactly, whatever the rule.
  void cell_distance_bounds(const double *xi, double half_side, int dimension, double &nearest_sq,
                            double &farthest_sq)
  {
    nearest_sq = farthest_sq = 0.0;
    for (int k = 0; k < dimension; k++) {
      const double a = std::fabs(xi[k]);
      const double gap = std::max(0.0, a - half_side);
      nearest_sq += gap * gap;
      farthest_sq += (a + half_side) * (a + half_side);
    }
  }

  // Fixed 10-point Gauss-Legendre on [a, b] for the adaptive integrator.
  template <class F> double gauss10(const F &f, double a, double b)
  {
    static const GaussLegendreRule rule = gauss_legendre_rule(10);
    const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
    double sum = 0.0;
    for (int i = 0; i < 10; i++) sum += rule.weights[i] * f(mid + half * rule.nodes[i]);
    return sum * half;
  }

  // The tolerance is per unit length so the errors of all pieces add up to at most
  // tol_per_length * (total length); the relative floor stops rounding noise from forcing
  // splits down to the depth limit everywhere.
  template <class F>
  double adaptive_gauss(const F &f, double a, double b, double whole, double tol_per_length,
                        int depth)
  {
    const double mid = 0.5 * (a + b);
    const double left = gauss10(f, a, mid), right = gauss10(f, mid, b);
    const double rounding =
        64.0 * std::numeric_limits<double>::epsilon() * (std::fabs(left) + std::fabs(right));
    if (depth <= 0 || std::fabs(left + right - whole) <= tol_per_length * (b - a) + rounding)
      return left + right;
    return adaptive_gauss(f, a, mid, left, tol_per_length, depth - 1) +
        adaptive_gauss(f, mid, b, right, tol_per_length, depth - 1);
  }

  // Lattice offsets within reach of the horizon, nearest first (ties in a fixed order).
  std::vector<LatticePartner> lattice_candidates(double horizon, double spacing, int dimension)
  {
    const double reach = horizon + 0.5 * std::sqrt(static_cast<double>(dimension)) * spacing;
    const int extent = static_cast<int>(std::floor(reach / spacing)) + 1;
    const int extent_z = dimension == 3 ? extent : 0;
    std::vector<LatticePartner> out;
    for (int i = -extent; i <= extent; i++)
      for (int j = -extent; j <= extent; j++)
        for (int k = -extent_z; k <= extent_z; k++) {
          LatticePartner p;
          p.offset[0] = i;
          p.offset[1] = j;
          p.offset[2] = k;
          p.xi[0] = i * spacing;
          p.xi[1] = j * spacing;
          p.xi[2] = k * spacing;
          p.distance = length3(p.xi);
          p.weight = 0.0;
          if (p.distance <= reach) out.push_back(p);
        }
    std::sort(out.begin(), out.end(), [](const LatticePartner &a, const LatticePartner &b) {
      if (a.distance != b.distance) return a.distance < b.distance;
      return std::lexicographical_compare(a.offset, a.offset + 3, b.offset, b.offset + 3);
    });
    return out;
  }

  double lattice_weight(const PartialVolumeQuadrature *rule, const double *xi, double horizon,
                        double spacing, int dimension)
  {
    if (rule) return rule->weight(xi, horizon, spacing);
    return partial_volume_fraction_reference(xi, horizon, spacing, dimension);
  }
}    // namespace

/* ---------------------------------------------------------------------- */

GaussLegendreRule gauss_legendre_rule(int points)
{
  if (points < 1)
    throw std::invalid_argument("a Gauss-Legendre rule needs at least one point, got " +
                                std::to_string(points));
  GaussLegendreRule rule;
  rule.nodes.assign(points, 0.0);
  rule.weights.assign(points, 0.0);
  const int n = points;
  // Newton on P_n from the usual cosine guesses; the roots are symmetric, so solve half.
  for (int i = 0; i < (n + 1) / 2; i++) {
    double x = std::cos(PI * (i + 0.75) / (n + 0.5));
    double derivative = 1.0;
    for (int iter = 0; iter < 100; iter++) {
      double p_prev = 1.0, p = x;
      for (int k = 2; k <= n; k++) {
        const double p_next = ((2.0 * k - 1.0) * x * p - (k - 1.0) * p_prev) / k;
        p_prev = p;
        p = p_next;
      }
      derivative = n * (x * p - p_prev) / (x * x - 1.0);
      const double step = p / derivative;
      x -= step;
      if (std::fabs(step) < 1e-16) break;
    }
    if (2 * i + 1 == n) x = 0.0;    // middle root of an odd rule
    const double weight = 2.0 / ((1.0 - x * x) * derivative * derivative);
    rule.nodes[i] = -x;
    rule.nodes[n - 1 - i] = x;
    rule.weights[i] = rule.weights[n - 1 - i] = weight;
  }
  return rule;
}

/* ---------------------------------------------------------------------- */

PartialVolumeQuadrature::PartialVolumeQuadrature(int points_per_axis, int dimension) :
    dimension_(dimension)
{
  require_dimension(dimension);
  const GaussLegendreRule rule = gauss_legendre_rule(points_per_axis);
  nodes_ = rule.nodes;
  weights_ = rule.weights;
  for (double &w : weights_) w *= 0.5;
}

double PartialVolumeQuadrature::weight(const double *xi, double horizon, double spacing) const
{
  const double half_side = 0.5 * spacing;
  const double horizon_sq = horizon * horizon;
  double nearest_sq, farthest_sq;
  cell_distance_bounds(xi, half_side, dimension_, nearest_sq, farthest_sq);
  if (farthest_sq <= horizon_sq) return 1.0;
  if (nearest_sq > horizon_sq) return 0.0;

  const int n = points_per_axis();
  double sum = 0.0;
  for (int a = 0; a < n; a++) {
    const double ya = xi[0] + half_side * nodes_[a];
    const double ra_sq = ya * ya;
    if (ra_sq > horizon_sq) continue;
    for (int b = 0; b < n; b++) {
      const double yb = xi[1] + half_side * nodes_[b];
      const double rab_sq = ra_sq + yb * yb;
      if (rab_sq > horizon_sq) continue;
      const double wab = weights_[a] * weights_[b];
      if (dimension_ == 2) {
        sum += wab;
        continue;
      }
      for (int c = 0; c < n; c++) {
        const double yc = xi[2] + half_side * nodes_[c];
        if (rab_sq + yc * yc <= horizon_sq) sum += wab * weights_[c];
      }
    }
  }
  return std::min(sum, 1.0);    // the rule's weights sum to 1 only up to rounding
}

double partial_volume_weight(const double *xi, double horizon, double spacing, int points_per_axis,
                             int dimension)
{
  return PartialVolumeQuadrature(points_per_axis, dimension).weight(xi, horizon, spacing);
}

/* ---------------------------------------------------------------------- */

double disc_rectangle_area(double radius, double y0, double y1, double z0, double z1)
{
  if (!(radius > 0.0) || !(y1 > y0) || !(z1 > z0)) return 0.0;
  const double lo = std::max(y0, -radius), hi = std::min(y1, radius);
  if (lo >= hi) return 0.0;
  const double radius_sq = radius * radius;

  // The z-extent of the disc at y is [-s, s], s = sqrt(r^2 - y^2); clipped to [z0, z1] it
  // switches between a constant and +-s only where s = |z0| or |z1|.
  double breaks[6];
  int nbreak = 0;
  breaks[nbreak++] = lo;
  breaks[nbreak++] = hi;
  for (double zc : {z0, z1}) {
    if (std::fabs(zc) >= radius) continue;
    const double yb = std::sqrt(radius_sq - zc * zc);
    for (double y : {-yb, yb})
      if (y > lo && y < hi) breaks[nbreak++] = y;
  }
  for (int b = 1; b < nbreak; b++)    // insertion sort of at most 6 values
    for (int c = b; c > 0 && breaks[c - 1] > breaks[c]; c--) std::swap(breaks[c - 1], breaks[c]);

  // antiderivative of s(y); atan2 instead of asin(y/r), which loses half the digits near
  // |y| = r (where the circle touches an edge line of the rectangle)
  auto half_chord_integral = [&](double y) {
    const double s = std::sqrt(std::max(0.0, (radius - y) * (radius + y)));
    return 0.5 * (y * s + radius_sq * std::atan2(y, s));
  };

  double area = 0.0;
  for (int b = 0; b + 1 < nbreak; b++) {
    const double ya = breaks[b], yb = breaks[b + 1];
    if (!(yb > ya)) continue;
    const double mid = 0.5 * (ya + yb);
    const double s = std::sqrt(std::max(0.0, (radius - mid) * (radius + mid)));
    const double width = yb - ya;
    const double arc = half_chord_integral(yb) - half_chord_integral(ya);
    // length = clip(s, z0, z1) - clip(-s, z0, z1)
    const double top = s < z0 ? z0 * width : (s > z1 ? z1 * width : arc);
    const double bottom = -s < z0 ? z0 * width : (-s > z1 ? z1 * width : -arc);
    area += top - bottom;
  }
  return std::max(area, 0.0);
}

double ball_box_volume(double radius, const double *lower, const double *upper)
{
  if (!(radius > 0.0)) return 0.0;
  for (int k = 0; k < 3; k++)
    if (!(upper[k] > lower[k])) return 0.0;
  const double lo = std::max(lower[0], -radius), hi = std::min(upper[0], radius);
  if (lo >= hi) return 0.0;
  const double radius_sq = radius * radius;

  // The cross-section area A(x) is smooth except where the circle of radius sqrt(r^2 - x^2)
  // touches an edge line or passes a corner of the y-z rectangle: split there.
  std::vector<double> breaks = {lo, hi};
  const double ys[2] = {lower[1], upper[1]}, zs[2] = {lower[2], upper[2]};
  std::vector<double> kinks_sq;
  for (int a = 0; a < 2; a++) {
    kinks_sq.push_back(ys[a] * ys[a]);
    kinks_sq.push_back(zs[a] * zs[a]);
    for (int b = 0; b < 2; b++) kinks_sq.push_back(ys[a] * ys[a] + zs[b] * zs[b]);
  }
  for (double q : kinks_sq) {
    if (q >= radius_sq) continue;
    const double xb = std::sqrt(radius_sq - q);
    for (double x : {-xb, xb})
      if (x > lo && x < hi) breaks.push_back(x);
  }
  std::sort(breaks.begin(), breaks.end());

  // (r - x)(r + x) keeps the small sections near the poles accurate to rounding
  auto section_area = [&](double x) {
    const double rho = std::sqrt(std::max(0.0, (radius - x) * (radius + x)));
    return disc_rectangle_area(rho, lower[1], upper[1], lower[2], upper[2]);
  };
  const double box_volume = (upper[0] - lower[0]) * (upper[1] - lower[1]) * (upper[2] - lower[2]);
  // each section area carries rounding of order eps r^2 (differences of r^2 atan terms), so
  // asking for less than that would only chase noise
  const double tol_per_length =
      1e-13 * box_volume / (hi - lo) + 256.0 * std::numeric_limits<double>::epsilon() * radius_sq;
  double volume = 0.0;
  for (size_t b = 0; b + 1 < breaks.size(); b++) {
    const double xa = breaks[b], xb = breaks[b + 1];
    if (!(xb > xa)) continue;
    volume +=
        adaptive_gauss(section_area, xa, xb, gauss10(section_area, xa, xb), tol_per_length, 40);
  }
  return std::max(volume, 0.0);
}

double partial_volume_fraction_reference(const double *xi, double horizon, double spacing,
                                         int dimension)
{
  require_dimension(dimension);
  require_positive(spacing, "lattice spacing");
  require_non_negative(horizon, "horizon");
  const double half_side = 0.5 * spacing;
  double nearest_sq, farthest_sq;
  cell_distance_bounds(xi, half_side, dimension, nearest_sq, farthest_sq);
  if (farthest_sq <= horizon * horizon) return 1.0;
  if (nearest_sq >= horizon * horizon) return 0.0;
  if (dimension == 2) {
    const double area = disc_rectangle_area(horizon, xi[0] - half_side, xi[0] + half_side,
                                            xi[1] - half_side, xi[1] + half_side);
    return std::min(1.0, area / (spacing * spacing));
  }
  double lower[3], upper[3];
  for (int k = 0; k < 3; k++) {
    lower[k] = xi[k] - half_side;
    upper[k] = xi[k] + half_side;
  }
  return std::min(1.0, ball_box_volume(horizon, lower, upper) / (spacing * spacing * spacing));
}

/* ---------------------------------------------------------------------- */

std::vector<LatticePartner> lattice_partners(double horizon, double spacing, int points_per_axis,
                                             int dimension)
{
  require_dimension(dimension);
  require_positive(spacing, "lattice spacing");
  require_non_negative(horizon, "horizon");
  if (points_per_axis < 0)
    throw std::invalid_argument("points per axis must be positive (or 0 for the reference)");
  const bool use_reference = points_per_axis == REFERENCE_PARTIAL_VOLUME;
  const PartialVolumeQuadrature rule(use_reference ? 1 : points_per_axis, dimension);

  std::vector<LatticePartner> out;
  for (LatticePartner p : lattice_candidates(horizon, spacing, dimension)) {
    if (p.offset[0] == 0 && p.offset[1] == 0 && p.offset[2] == 0) continue;
    p.weight = lattice_weight(use_reference ? nullptr : &rule, p.xi, horizon, spacing, dimension);
    if (p.weight > 0.0) out.push_back(p);
  }
  return out;
}

double lattice_horizon_volume(double horizon, double spacing, int points_per_axis, int dimension)
{
  const double cell_volume = std::pow(spacing, dimension);
  const bool use_reference = points_per_axis == REFERENCE_PARTIAL_VOLUME;
  const double origin[3] = {0.0, 0.0, 0.0};
  const double self_weight = use_reference
      ? partial_volume_fraction_reference(origin, horizon, spacing, dimension)
      : partial_volume_weight(origin, horizon, spacing, points_per_axis, dimension);
  double volume = self_weight * cell_volume;
  for (const LatticePartner &p : lattice_partners(horizon, spacing, points_per_axis, dimension))
    volume += p.weight * cell_volume;
  return volume;
}

double continuum_horizon_volume(double horizon, int dimension)
{
  require_dimension(dimension);
  return dimension == 3 ? 4.0 / 3.0 * PI * horizon * horizon * horizon : PI * horizon * horizon;
}

/* ---------------------------------------------------------------------- */

void uniaxial_strain_tensor(const double *direction, double magnitude, double *strain)
{
  const double norm = length3(direction);
  require_positive(norm, "strain direction length");
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++)
      strain[3 * a + b] = magnitude * direction[a] * direction[b] / (norm * norm);
}

double classical_strain_energy_density(double youngs, const double *strain, int dimension)
{
  require_dimension(dimension);
  if (dimension == 3) {
    // nu = 1/4: lambda = mu = E / (2 (1 + nu)) = 0.4 E
    const double lame = 0.4 * youngs;
    const double trace = strain[0] + strain[4] + strain[8];
    double contraction = 0.0;
    for (int m = 0; m < 9; m++) contraction += strain[m] * strain[m];
    return 0.5 * lame * trace * trace + lame * contraction;
  }
  // plane stress, nu = 1/3: E/(2(1-nu^2)) = 9E/16, shear modulus E/(2(1+nu)) = 3E/8
  const double exx = strain[0], eyy = strain[4], exy = 0.5 * (strain[1] + strain[3]);
  const double nu = 1.0 / 3.0;
  return 0.5 * youngs / (1.0 - nu * nu) * (exx * exx + eyy * eyy + 2.0 * nu * exx * eyy) +
      youngs / (1.0 + nu) * exy * exy;
}

double pd_strain_energy_density(int nbond, const double *bond_vectors,
                                const double *partner_volumes, const double *weights,
                                double micro_modulus, const double *strain,
                                const double *bond_modulus_factors)
{
  double energy = 0.0;
  for (int j = 0; j < nbond; j++) {
    const double *xi = bond_vectors + 3 * j;
    const double length = length3(xi);
    if (length == 0.0) continue;
    double stretch = 0.0;    // n . strain . n
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) stretch += xi[a] * strain[3 * a + b] * xi[b];
    stretch /= length * length;
    const double factor = bond_modulus_factors ? bond_modulus_factors[j] : 1.0;
    const double weight = weights ? weights[j] : 1.0;
    energy += factor * stretch * stretch * length * partner_volumes[j] * weight;
  }
  return 0.25 * micro_modulus * energy;
}

/* ---------------------------------------------------------------------- */

void surface_correction_factors(int nbond, const double *bond_vectors,
                                const double *partner_volumes, const double *weights,
                                double micro_modulus, double youngs, int dimension, double *factors)
{
  require_dimension(dimension);
  for (int k = 0; k < 3; k++) {
    factors[k] = 1.0;
    if (k >= dimension) continue;
    double axis[3] = {0.0, 0.0, 0.0};
    axis[k] = 1.0;
    double strain[9];
    uniaxial_strain_tensor(axis, 1.0, strain);    // the magnitude cancels in the ratio
    const double pd = pd_strain_energy_density(nbond, bond_vectors, partner_volumes, weights,
                                               micro_modulus, strain);
    if (pd > 0.0) factors[k] = classical_strain_energy_density(youngs, strain, dimension) / pd;
  }
}

void combine_point_factors(const double *factors_i, const double *factors_j,
                           double *bond_axis_factors)
{
  for (int k = 0; k < 3; k++) bond_axis_factors[k] = 0.5 * (factors_i[k] + factors_j[k]);
}

double ellipsoidal_bond_factor(const double *bond_vector, const double *bond_axis_factors)
{
  const double length = length3(bond_vector);
  require_positive(length, "bond length");
  double sum = 0.0;
  for (int k = 0; k < 3; k++) {
    require_positive(bond_axis_factors[k], "surface correction factor");
    const double component = bond_vector[k] / (length * bond_axis_factors[k]);
    sum += component * component;
  }
  return 1.0 / std::sqrt(sum);
}

double bond_modulus_factor(const double *bond_vector, const double *factors_i,
                           const double *factors_j)
{
  double axis_factors[3];
  combine_point_factors(factors_i, factors_j, axis_factors);
  return ellipsoidal_bond_factor(bond_vector, axis_factors);
}

double corrected_critical_stretch(double critical_stretch, double bond_modulus_factor)
{
  require_positive(bond_modulus_factor, "bond modulus factor");
  return critical_stretch / std::sqrt(bond_modulus_factor);
}

double lattice_bulk_micro_modulus(double youngs, double horizon, double spacing,
                                  int points_per_axis, int dimension, double thickness)
{
  require_positive(youngs, "Young's modulus");
  require_positive(horizon, "horizon");
  require_dimension(dimension);
  if (dimension == 2) require_positive(thickness, "thickness");
  const double cell_volume = dimension == 3 ? std::pow(spacing, 3) : spacing * spacing * thickness;
  const std::vector<LatticePartner> family =
      lattice_partners(horizon, spacing, points_per_axis, dimension);
  // W_PD of uniaxial unit strain along x with c = 1; the lattice is cubic, so any axis will do
  double unit_energy = 0.0;
  for (const LatticePartner &p : family) {
    const double nx = p.xi[0] / p.distance;
    unit_energy += 0.25 * nx * nx * nx * nx * p.distance * cell_volume * p.weight;
  }
  const double axis[3] = {1.0, 0.0, 0.0};
  double strain[9];
  uniaxial_strain_tensor(axis, 1.0, strain);
  return classical_strain_energy_density(youngs, strain, dimension) / unit_energy;
}

/* ---------------------------------------------------------------------- */

namespace {
  // exponents (p, q, r) of the 15 quartic monomials and their multiplicities 4!/(p! q! r!)
  const int QUARTIC_EXPONENTS[QUARTIC_COMPONENTS][3] = {
      {4, 0, 0}, {3, 1, 0}, {3, 0, 1}, {2, 2, 0}, {2, 1, 1}, {2, 0, 2}, {1, 3, 0}, {1, 2, 1},
      {1, 1, 2}, {1, 0, 3}, {0, 4, 0}, {0, 3, 1}, {0, 2, 2}, {0, 1, 3}, {0, 0, 4}};
  const double QUARTIC_MULTIPLICITY[QUARTIC_COMPONENTS] = {1,  4, 4, 6, 12, 6, 4, 12,
                                                           12, 4, 1, 4, 6,  4, 1};
}    // namespace

void quartic_monomials(const double *bond_vector, double *monomials)
{
  const double length = length3(bond_vector);
  require_positive(length, "bond length");
  const double nx = bond_vector[0] / length, ny = bond_vector[1] / length,
               nz = bond_vector[2] / length;
  // spelled out in the order of QUARTIC_EXPONENTS (this runs for every bond in every sweep of
  // the isotropic fit); every factor is even in n, so -n gives the same bits
  const double xx = nx * nx, yy = ny * ny, zz = nz * nz, xy = nx * ny, xz = nx * nz, yz = ny * nz;
  monomials[0] = xx * xx;
  monomials[1] = xx * xy;
  monomials[2] = xx * xz;
  monomials[3] = xx * yy;
  monomials[4] = xx * yz;
  monomials[5] = xx * zz;
  monomials[6] = yy * xy;
  monomials[7] = yy * xz;
  monomials[8] = zz * xy;
  monomials[9] = zz * xz;
  monomials[10] = yy * yy;
  monomials[11] = yy * yz;
  monomials[12] = yy * zz;
  monomials[13] = zz * yz;
  monomials[14] = zz * zz;
}

double quartic_inner(const double *a, const double *b)
{
  double sum = 0.0;
  for (int m = 0; m < QUARTIC_COMPONENTS; m++) sum += QUARTIC_MULTIPLICITY[m] * a[m] * b[m];
  return sum;
}

void isotropic_bond_stiffness(double youngs, double *components, int dimension)
{
  require_dimension(dimension);
  // 3d: nu = 1/4, lambda = mu = 0.4 E; 2d plane stress, nu = 1/3: the in-plane stiffness
  // C_xxxx = E/(1 - nu^2) = 9E/8, C_xxyy = C_xyxy = 3E/8, i.e. the same form with 3E/8
  const double lame = dimension == 3 ? 0.4 * youngs : 0.375 * youngs;
  for (int m = 0; m < QUARTIC_COMPONENTS; m++) {
    const int *e = QUARTIC_EXPONENTS[m];
    if (dimension == 2 && e[2] > 0) {
      components[m] = 0.0;    // no bond of a 2d family has a z component
      continue;
    }
    const bool axis = e[0] == 4 || e[1] == 4 || e[2] == 4;
    const bool pairs =
        (e[0] == 2 || e[0] == 0) && (e[1] == 2 || e[1] == 0) && (e[2] == 2 || e[2] == 0);
    // xxxx: three pairings, each d_xx d_xx; xxyy: one (d_xx d_yy); anything odd: none
    components[m] = axis ? 3.0 * lame : (pairs ? lame : 0.0);
  }
}

double isotropic_fit_update(double bond_weight, const double *monomials, const double *residual_i,
                            const double *residual_j, const double *curvature_i,
                            const double *curvature_j, double factor, double alpha,
                            double min_factor)
{
  double gradient = 0.0, curvature = 0.0;
  for (int m = 0; m < QUARTIC_COMPONENTS; m++) {
    const double weight = QUARTIC_MULTIPLICITY[m] * monomials[m];
    gradient += weight * (residual_i[m] + residual_j[m]);
    curvature += weight * (curvature_i[m] + curvature_j[m]);
  }
  gradient += alpha * bond_weight * (factor - 1.0);
  curvature += alpha * bond_weight;
  if (!(curvature > 0.0)) return factor;
  return std::max(min_factor, factor - gradient / curvature);
}

double isotropic_fit_momentum(int sweep)
{
  double t = 1.0;
  for (int k = 0; k < sweep; k++) t = 0.5 * (1.0 + std::sqrt(1.0 + 4.0 * t * t));
  const double next = 0.5 * (1.0 + std::sqrt(1.0 + 4.0 * t * t));
  return (t - 1.0) / next;
}

}    // namespace PeriShpb
