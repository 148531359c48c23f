/* -*- c++ -*- ----------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)

   Pure kernels for the bond family of a point (no LAMMPS dependency; unit-tested in
   tests/unit/test_peri_quadrature.cpp):

   1. Partial-volume quadrature weights. The paper (He et al., Eq 3.9) integrates the
      force density of Eq 3.1 over the horizon with Gauss points of the DG elements. On a
      lattice of cells this amounts to weighting partner j by the fraction w_ij of its
      cell that lies inside the horizon sphere of point i; here that fraction comes from a
      tensor-product Gauss-Legendre rule applied to the indicator of the sphere, with an
      accurate reference fraction to measure it against.

   2. Surface correction of the micro-modulus by energy equivalence (Madenci & Oterkus,
      "Peridynamic Theory and Its Applications", 2014, ch. 4; Le & Bobaru 2018): points
      near a free surface miss part of their family and are too soft, so each bond's
      micro-modulus is raised by a factor G(ij) built from per-point, per-axis factors
      g_k = W_classical / W_PD,k.

      The paper's Eq 3.11 prints C_x = C_x^0 sqrt(1/(cos th sin ph)^2
      + 1/(sin th sin ph)^2 + 1/cos^2 ph), i.e. C_x^0 sqrt(sum_k 1/n_k^2) for the bond
      direction n. That cannot be right as printed: it diverges for every bond lying in a
      coordinate plane (in particular along every coordinate axis), and its minimum over
      directions is 3 C_x^0 (at n_k^2 = 1/3), so it never reduces to C_x^0 in the bulk.
      It reads as a garbled Madenci-Oterkus ellipsoidal combination
      c_ij = c [sum_k (n_k / G_k)^2]^(-1/2), which is what is implemented here.
------------------------------------------------------------------------- */

#ifndef PERI_SHPB_PERI_QUADRATURE_H
#define PERI_SHPB_PERI_QUADRATURE_H

#include <memory>
#include <string>
#include <vector>

namespace PeriShpb {

/* ----------------------------------------------------------------------
   The quadratures of fix peri/dg as sub-models chosen by name (fix peri/dg quadrature NAME
   ARGS): one file with its rule and factory (peri_quadrature_<name>.cpp), one line in
   peri_quadratures.def. A rule gives the weight w_ij of partner j in the family of i.
------------------------------------------------------------------------- */

class QuadratureRule {
 public:
  virtual ~QuadratureRule() = default;
  // true: partners beyond the horizon whose cells it cuts count too (the family then reaches
  // horizon + half a cell diagonal)
  virtual bool partial_cells() const = 0;
  // weight of the partner at xi = x_j - x_i, r = |xi|, for horizon delta; cell: the side of
  // the partner's cell; lattice: the lattice spacing (0 if there is no lattice). Asked only
  // for partners within the family's reach (|xi| <= delta, or delta + half a cell diagonal
  // with partial cells); 0: not a partner.
  virtual double weight(const double *xi, double r, double delta, double cell,
                        double lattice) const = 0;
};

// The squared distance up to which a point is in the family: partners at the cutoff to
// within round-off belong to it. A lattice whose spacing divides the horizon (m = delta/dx a
// whole number, as the study's resolutions are) has a shell of partners exactly at delta, and
// |x_j - x_i|^2 computed from positions lands on either side of delta^2 by round-off, pair by
// pair: without the tolerance the family holds an arbitrary part of that shell (68% of it at
// dx = 0.3 mm, delta = 1.2 mm). exact = true is LAMMPS's own test, rsq <= cutoff^2, for the
// compatibility rule.
constexpr double FAMILY_CUTOFF_TOLERANCE = 1e-9;    // relative, on the distance
inline double family_cutoff_sq(double cutoff, bool exact)
{
  const double c = exact ? cutoff : cutoff * (1.0 + FAMILY_CUTOFF_TOLERANCE);
  return c * c;
}

struct Quadrature {
  std::string name;
  std::vector<double> coefficients;    // as given (gauss: the points per axis)
  std::shared_ptr<const QuadratureRule> rule;

  // the registry; std::invalid_argument with a message for the user
  static Quadrature create(const std::string &name, const std::vector<double> &coefficients,
                           int dimension);
  static int argument_count(const std::string &name);    // -1: unknown
  static std::vector<std::string> names();
  static std::string usage(const std::string &name);
};

/* ----------------------------------------------------------------------
   Gauss-Legendre rule on [-1, 1]
------------------------------------------------------------------------- */

struct GaussLegendreRule {
  std::vector<double> nodes;
  std::vector<double> weights;    // sum to 2
};

// Exact for polynomials of degree up to 2 points - 1; throws std::invalid_argument if points < 1.
GaussLegendreRule gauss_legendre_rule(int points);

/* ----------------------------------------------------------------------
   Partial-volume weight of a partner cell
------------------------------------------------------------------------- */

// Fraction of the cell of side `spacing` centred at xi = x_j - x_i (a cube in 3D, a square in
// the x-y plane in 2D, where xi[2] is ignored) that lies inside the horizon |y| <= horizon
// around point i, estimated with points_per_axis Gauss-Legendre points per axis applied to the
// indicator of the horizon. points_per_axis = 1 is the plain all-in-or-out count
// (1 if |xi| <= horizon else 0). Cells wholly inside (outside) give exactly 1 (0) for every
// rule.
//
// Order of accuracy: the integrand is discontinuous, so the rule's polynomial exactness buys
// nothing. The error of a cut cell is at most the weight of the Gauss sub-cells the sphere
// crosses, O(1/n) (n = 1 errs by up to 1), and is erratic in n because the Gauss points are not
// evenly spaced. Measured at delta = 3h-4h: rms error per cut cell ~ n^-1.7, relative error of
// the lattice sum of w V ~ n^-1.5 (3D), both with scatter of up to 10x between neighbouring n.
class PartialVolumeQuadrature {
 public:
  explicit PartialVolumeQuadrature(int points_per_axis, int dimension = 3);

  double weight(const double *xi, double horizon, double spacing) const;

  int points_per_axis() const { return static_cast<int>(nodes_.size()); }
  int dimension() const { return dimension_; }

 private:
  int dimension_;
  std::vector<double> nodes_;
  std::vector<double> weights_;    // Gauss weights / 2, so that they sum to 1 per axis
};

// One-off form of PartialVolumeQuadrature::weight (builds the rule on every call).
double partial_volume_weight(const double *xi, double horizon, double spacing, int points_per_axis,
                             int dimension = 3);

// Reference fraction for tests and deck design: in 2D the exact disc-square intersection area;
// in 3D the cross-section area is exact and only the integral along x is numerical (adaptive
// Gauss-Legendre split at every kink of the area), accurate to about 1e-12 absolute.
double partial_volume_fraction_reference(const double *xi, double horizon, double spacing,
                                         int dimension = 3);

// Area of the disc y^2 + z^2 <= radius^2 inside the rectangle [y0, y1] x [z0, z1] (exact).
double disc_rectangle_area(double radius, double y0, double y1, double z0, double z1);

// Volume of the ball |y| <= radius inside the box [lower, upper] (3 components each).
double ball_box_volume(double radius, const double *lower, const double *upper);

/* ----------------------------------------------------------------------
   Simple-cubic (or square, in 2D) lattice of spacing h
------------------------------------------------------------------------- */

// points_per_axis value that selects partial_volume_fraction_reference in the lattice helpers.
constexpr int REFERENCE_PARTIAL_VOLUME = 0;

struct LatticePartner {
  int offset[3];      // lattice offset in units of the spacing (offset[2] = 0 in 2D)
  double xi[3];       // offset * spacing
  double distance;    // |xi|
  double weight;      // partial-volume weight, in (0, 1]
};

// Every non-zero lattice offset whose cell intersects the horizon (|xi| <= horizon +
// sqrt(dimension)/2 spacing is searched) and receives a positive weight, nearest first.
std::vector<LatticePartner> lattice_partners(double horizon, double spacing, int points_per_axis,
                                             int dimension = 3);

// sum_j w_ij V_j over all cells of the lattice, the cell of point i itself included (it is
// wholly inside the horizon once horizon >= sqrt(dimension)/2 spacing), V_j = spacing^dimension.
// Cells tile space, so with exact fractions this is the horizon volume (area in 2D); the
// bond family of i holds this minus V_i.
double lattice_horizon_volume(double horizon, double spacing, int points_per_axis,
                              int dimension = 3);

// (4/3) pi delta^3 in 3D, pi delta^2 in 2D.
double continuum_horizon_volume(double horizon, int dimension = 3);

/* ----------------------------------------------------------------------
   Strain energy densities under a uniform small strain
------------------------------------------------------------------------- */

// Symmetric 3x3 tensor (row-major, 9 values) magnitude * d d^T for the direction d
// (normalised here): uniaxial strain along d.
void uniaxial_strain_tensor(const double *direction, double magnitude, double *strain);

// Classical linear-elastic energy density for the Poisson's ratio bond-based PD imposes:
// 3D, nu = 1/4 (lambda = mu = 0.4 E): W = lambda/2 (tr e)^2 + mu e:e;
// 2D plane stress, nu = 1/3, in-plane components only.
// Uniaxial strain eps gives 0.6 E eps^2 in 3D and (9/16) E eps^2 in 2D.
double classical_strain_energy_density(double youngs, const double *strain, int dimension = 3);

// PD energy density of point i, W = (1/2) sum_j (1/2) c_ij s_ij^2 |xi_ij| V_j w_ij, with the
// first-order stretch s_ij = n.strain.n of the uniform strain and c_ij = micro_modulus *
// bond_modulus_factors[j]. bond_vectors holds 3 values per bond (xi = x_j - x_i); weights or
// bond_modulus_factors may be nullptr (all 1). Zero-length bonds are skipped.
double pd_strain_energy_density(int nbond, const double *bond_vectors,
                                const double *partner_volumes, const double *weights,
                                double micro_modulus, const double *strain,
                                const double *bond_modulus_factors = nullptr);

/* ----------------------------------------------------------------------
   Surface correction (Madenci & Oterkus ellipsoidal combination)
------------------------------------------------------------------------- */

// g_k(i) = W_cl / W_PD,k(i) for uniaxial strain along each axis k < dimension, computed with
// the bulk micro_modulus; factors[2] = 1 in 2D. An axis along which no bond of the family has
// a component gets 1: no bond needs stiffening for it.
void surface_correction_factors(int nbond, const double *bond_vectors,
                                const double *partner_volumes, const double *weights,
                                double micro_modulus, double youngs, int dimension,
                                double *factors);

// G_k(ij) = (g_k(i) + g_k(j)) / 2 for k = x, y, z.
void combine_point_factors(const double *factors_i, const double *factors_j,
                           double *bond_axis_factors);

// G(ij) = [(n_x/G_x)^2 + (n_y/G_y)^2 + (n_z/G_z)^2]^(-1/2), n = bond_vector / |bond_vector|:
// G_k for a bond along axis k, g when every axis factor equals g.
double ellipsoidal_bond_factor(const double *bond_vector, const double *bond_axis_factors);

// Both steps: the factor c_ij / c of the bond xi = x_j - x_i.
double bond_modulus_factor(const double *bond_vector, const double *factors_i,
                           const double *factors_j);

// Critical stretch of a bond whose micro-modulus is bond_modulus_factor * c:
// s0_ij = s0 / sqrt(G(ij)). The energy needed to break the bond, c_ij s0_ij^2 |xi| / 2, is
// then the bulk one, so G_c of Eq 3.5 (written with the bulk c) holds near surfaces too.
double corrected_critical_stretch(double critical_stretch, double bond_modulus_factor);

// Bulk micro-modulus that makes W_PD of an interior point of the lattice (with the given
// partial-volume rule) equal W_cl exactly. micro_modulus_3d / micro_modulus_2d return the
// continuum value (family = exact ball, no discretisation), which a finite lattice reproduces
// only to within its quadrature error. thickness enters V_j in 2D only.
double lattice_bulk_micro_modulus(double youngs, double horizon, double spacing,
                                  int points_per_axis, int dimension = 3, double thickness = 1.0);

/* ----------------------------------------------------------------------
   Isotropic surface correction: a sign-constrained fit of per-bond micro-modulus factors
   f_ij = c_ij / c >= min_factor (one per bond, shared by its two ends) so that each point's
   bond-based stiffness tensor D_i = 1/2 sum_j c f_ij |xi| V_j w_ij n n n n is, in the least-
   squares (Frobenius) sense over all points, the isotropic one of lambda = mu = 0.4 E, with a
   Tikhonov term alpha sum_b a_b^2 (f_b - 1)^2 towards the bulk (a_b = c |xi| V w / 2).

   A fully symmetric 4th-order tensor is held as its 15 components on the monomials
   n_x^p n_y^q n_z^r (p + q + r = 4, p descending, then q descending); the Frobenius product
   weights each by its multiplicity 4!/(p! q! r!), so that <n n n n, m m m m> = (n.m)^4.
------------------------------------------------------------------------- */

constexpr int QUARTIC_COMPONENTS = 15;

// the 15 monomials of n = bond_vector / |bond_vector| (even in n: the same for -bond_vector)
void quartic_monomials(const double *bond_vector, double *monomials);

// Frobenius product of two fully symmetric 4th-order tensors given by their 15 components
double quartic_inner(const double *a, const double *b);

// the isotropic stiffness lambda (d_ab d_cd + d_ac d_bd + d_ad d_bc) bond-based PD stands for:
// 3d, lambda = mu = 0.4 E (nu = 1/4); 2d plane stress (nu = 1/3), its in-plane components,
// lambda = 3E/8 (C_xxxx = 9E/8), and 0 for every component with a z index
void isotropic_bond_stiffness(double youngs, double *components, int dimension = 3);

// One projected, diagonally preconditioned gradient step for a bond's factor:
//   f' = max(min_factor, f - (<T, R_i + R_j> + alpha a (f - 1)) / (<T, K_i + K_j> + alpha a))
// T = the bond's monomials, a = its weight c |xi| V w / 2, R = D(f) - C the residual tensors of
// its two ends, K = sum_j a_j T_j their tensors with every factor 1. The denominator is the
// absolute row sum of the Hessian (all products (n.m)^4 are >= 0), so the step never
// overshoots and a sweep of it over all bonds does not raise the objective. The result is
// symmetric in the two ends bit for bit (IEEE addition commutes).
double isotropic_fit_update(double bond_weight, const double *monomials, const double *residual_i,
                            const double *residual_j, const double *curvature_i,
                            const double *curvature_j, double factor, double alpha,
                            double min_factor);

// Nesterov momentum weight of sweep k (k = 0, 1, ...): (t_k - 1) / t_{k+1} with t_0 = 1,
// t_{k+1} = (1 + sqrt(1 + 4 t_k^2)) / 2. Depends only on k: the same on every rank.
double isotropic_fit_momentum(int sweep);

}    // namespace PeriShpb

#endif
