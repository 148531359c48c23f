/* -*- c++ -*- ----------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)

   Pure numerical kernels of the strain-rate-dependent prototype microelastic
   brittle (PMB) model. Nothing here depends on LAMMPS, so every formula can be
   unit-tested on its own (tests/unit/test_peri_pmb_kernels.cpp).

   Equation numbers refer to He et al., "Experimental and numerical
   investigations on dynamic tensile behavior of a ZrB2-SiC ceramic".
------------------------------------------------------------------------- */

#ifndef PERI_SHPB_PERI_PMB_KERNELS_H
#define PERI_SHPB_PERI_PMB_KERNELS_H

#include <cmath>

namespace PeriShpb {

constexpr double PI = 3.14159265358979323846;

/* ----------------------------------------------------------------------
   Micro-modulus and critical stretch
------------------------------------------------------------------------- */

// 3D bond-based PD fixes Poisson's ratio at 1/4; with k = E/(3(1-2nu)) = 2E/3 the
// energy-equivalent micro-modulus is c = 18k/(pi delta^4) = 12E/(pi delta^4).
double micro_modulus_3d(double youngs, double horizon);

// 2D plane stress (Poisson's ratio 1/3): c = 9E/(pi h delta^3) for a sheet of thickness h,
// so that c*V with V = area*h reproduces the plane-stress strain energy density.
double micro_modulus_2d(double youngs, double horizon, double thickness);

// The inverse of micro_modulus_3d (dimension 3) or micro_modulus_2d (dimension 2): the
// Young's modulus a micro-modulus stands for.
double youngs_modulus_of_micro_modulus(double micro_modulus, double horizon, int dimension,
                                       double thickness);

// Eq 3.5 inverted: G_c = pi c s0^2 delta^5 / 10  ->  s0 = sqrt(10 G_c / (pi c delta^5)).
double critical_stretch_3d(double gc, double micro_modulus, double horizon);

// 2D analogue (work to break all bonds across a unit crack length in a sheet of thickness h):
// G_c = c h s0^2 delta^4 / 4  ->  s0 = sqrt(4 G_c / (c h delta^4)).
double critical_stretch_2d(double gc, double micro_modulus, double horizon, double thickness);

// Factor K such that s0^2 = K * G_c; lets the hot loop compare squares instead of taking roots.
double critical_stretch_sq_per_gc(int dimension, double micro_modulus, double horizon,
                                  double thickness);

// Eq 3.12. With plane_strain false the (1 - nu^2) factor is dropped (G_c = K_IC^2 / E),
// which is what the paper's 43.80 J/m^2 actually is for K_IC = 4.68 MPa m^0.5, E = 500 GPa.
double gc_from_fracture_toughness(double kic, double youngs, double poisson, bool plane_strain);

/* ----------------------------------------------------------------------
   Bond kinematics, as the bond loop (peri_bond_kernel.h) evaluates it. Templates: T is
   double or a SIMD vector (peri_simd.h), which supplies its own mul_add (a fused
   multiply-add); the unit tests call them with both.
------------------------------------------------------------------------- */

template <class T> inline T mul_add(T a, T b, T c)
{
  return a * b + c;
}

template <class T> inline T squared_length(T dx, T dy, T dz)
{
  return mul_add(dz, dz, mul_add(dy, dy, dx * dx));
}

// Eq 3.4 without a division: s = r/r0 - 1 = r (1/r0 - 1/r), from s/r = 1/r0 - 1/r, r^2 and
// 1/r (r = r^2 (1/r))
template <class T> inline T stretch_from(T s_over_r, T rsq, T inv_r)
{
  return s_over_r * (rsq * inv_r);
}

// Rate of stretch of a bond from the relative position xi = x_i - x_j and velocity
// dv = v_i - v_j: ds/dt = (xi . dv) / (r r0).
template <class T> inline T stretch_rate(T dx, T dy, T dz, T dvx, T dvy, T dvz, T inv_r, T inv_r0)
{
  return mul_add(dz, dvz, mul_add(dy, dvy, dx * dvx)) * (inv_r * inv_r0);
}

// First-order low-pass filter, exact for a piecewise-constant input over dt: the local strain
// rate a point reports forgets its past with time constant tau.
inline double smooth_rate(double previous, double instantaneous, double dt, double tau)
{
  if (tau <= 0.0) return instantaneous;
  return previous + (1.0 - std::exp(-dt / tau)) * (instantaneous - previous);
}

// Stable time step of the explicit (velocity-Verlet) integration at one point, Silling &
// Askari (2005): dt < sqrt(2 rho_i / sum_j V_j C_ij), with C_ij = c_ij / |xi_ij| the bond's
// spring constant per unit volume squared (stiffness_sum = sum_j V_j c_ij / |xi_ij|).
// Infinite for a point without bonds.
inline double pmb_stable_time_step(double density, double stiffness_sum)
{
  return stiffness_sum > 0.0 ? std::sqrt(2.0 * density / stiffness_sum) : HUGE_VAL;
}

// Bond micro-potential of Eq 3.3: w = c s^2 |xi| / 2 (energy per unit volume squared).
inline double pmb_bond_energy(double micro_modulus, double stretch, double r0)
{
  return 0.5 * micro_modulus * stretch * stretch * r0;
}

/* ----------------------------------------------------------------------
   Short-range contact (EMU form, Silling 2005): repulsion between particles closer
   than d = min(0.9 |x0_i - x0_j|, contact_factor * spacing); stiffness 15 c / delta.
------------------------------------------------------------------------- */

inline double contact_distance(double r0, double contact_factor, double spacing)
{
  const double d_ref = 0.9 * r0;
  const double d_max = contact_factor * spacing;
  return d_ref < d_max ? d_ref : d_max;
}

// Force density magnitude (negative = repulsive) per unit partner volume.
inline double contact_force(double micro_modulus, double horizon, double r, double d)
{
  return 15.0 * micro_modulus * (r - d) / horizon;
}

/* ----------------------------------------------------------------------
   The volume correction LAMMPS's PERI package applies to a partner whose distance
   lies within half a lattice spacing of the horizon: a linear ramp from 1 to 0.
------------------------------------------------------------------------- */

inline double lammps_horizon_volume_scale(double r0, double horizon, double lattice)
{
  const double half_lc = 0.5 * lattice;
  if (std::fabs(r0 - horizon) <= half_lc)
    return (-1.0 / (2 * half_lc)) * r0 + (1.0 + ((horizon - half_lc) / (2 * half_lc)));
  return 1.0;
}

}    // namespace PeriShpb

#endif
