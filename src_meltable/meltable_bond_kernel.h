/* meltable: the solid bond of Meltable-DEM as pure functions.
 *
 * A bond forms when melt freezes between two grains (docs/model.md section 6,
 * paper Eq. 5) and is a disc of radius a_b = sqrt(R*_s delta_b) between the
 * solid cores.  Besides the bonded branch of the normal law (Eq. 3, in
 * meltable_contact_kernel.h) it resists relative shear, rolling (bending)
 * and twisting elastically, as a parallel bond over that disc (docs/model.md
 * section 3):
 *
 *   A = pi a_b^2,   I = pi a_b^4 / 4,   J = pi a_b^4 / 2
 *   k_n = (dF_n/d delta_s) / A = (3/2 E* a_b) / A          normal stiffness per area (Eq. 3)
 *   k_s = lambda k_n                                       shear stiffness per area
 *   K_shear = k_s A,  K_bend = k_n I,  K_twist = k_s J     force / moment stiffnesses
 *
 * lambda is the shear-to-normal stiffness ratio (the package default is
 * Mindlin's, lambda = 4 G_eff / Y_eff, so that K_shear = 8 G_eff a_b is the
 * Mindlin stiffness at the bond radius).
 *
 * Breakage (docs/model.md section 3), a Mohr-Coulomb criterion with one strength
 * sigma_U:
 *   sigma = -F_n / A + |M_r| a_b / I      (largest tensile stress on the disc)
 *   tau   = |F_t| / A + |M_w| a_b / J     (largest shear stress)
 *   broken if sigma >= sigma_U  or  tau >= sigma_U + mu max(0, -sigma)
 *
 * No LIGGGHTS types: tests/unit/test_bond_kernel.cpp checks these against
 * closed forms.  Every function takes magnitudes or quantities that are
 * symmetric under the exchange of the two grains, so the two MPI ranks that
 * hold a pair decide alike.
 */
#ifndef MELTABLE_BOND_KERNEL_H
#define MELTABLE_BOND_KERNEL_H

#include <cmath>

#include "meltable_contact_kernel.h"

namespace meltable {
namespace bond {

using meltable::kPi;

/* ---- section of the bond disc ------------------------------------------ */

struct DiscSection {
  double area;     /* A = pi a^2 */
  double inertia;  /* I = pi a^4 / 4 (second moment about a diameter) */
  double polar;    /* J = pi a^4 / 2 (polar moment) */
};

inline DiscSection disc_section(double a_b)
{
  const double a2 = a_b * a_b;
  DiscSection s;
  s.area = kPi * a2;
  s.inertia = 0.25 * kPi * a2 * a2;
  s.polar = 0.5 * kPi * a2 * a2;
  return s;
}

/* ---- stiffnesses --------------------------------------------------------- */

struct Stiffness {
  double normal;    /* dF_n / d delta_s = 3/2 E* a_b = k_n A (Eq. 3, bonded branch) */
  double shear;     /* K_shear = k_s A = lambda 3/2 E* a_b          [force / length] */
  double bending;   /* K_bend  = k_n I = 3/8 E* a_b^3               [moment / angle] */
  double twisting;  /* K_twist = k_s J = lambda 3/4 E* a_b^3        [moment / angle] */
};

inline Stiffness stiffness(double e_star, double a_b, double shear_ratio)
{
  Stiffness k;
  k.normal = 1.5 * e_star * a_b;
  /* k_n = normal / A; I / A = a^2 / 4, J / A = a^2 / 2 */
  const double a2 = a_b * a_b;
  k.shear = shear_ratio * k.normal;
  k.bending = 0.25 * a2 * k.normal;
  k.twisting = 0.5 * a2 * k.shear;
  return k;
}

/* Default shear-to-normal ratio: Mindlin's tangential stiffness 8 G_eff a
 * over the Hertz normal tangent 2 Y_eff a (= 3/2 E* a), i.e. 4 G_eff / Y_eff
 * (2 (1 - nu) / (2 - nu) for two grains of one material). */
inline double mindlin_shear_ratio(double geff, double yeff) { return 4. * geff / yeff; }

/* Elastic energy of the shear, bending and twisting springs:
 * 1/2 (K_shear |xi|^2 + K_bend |theta_r|^2 + K_twist theta_w^2). */
inline double spring_energy(const Stiffness &k, double shear_sq, double roll_sq, double twist_sq)
{
  return 0.5 * (k.shear * shear_sq + k.bending * roll_sq + k.twisting * twist_sq);
}

/* ---- damping ---------------------------------------------------------------
 * The stock Hertz dashpot form with the bond's own stiffness:
 *   gamma = -2 sqrt(5/6) beta sqrt(K m)
 * (beta = ln e / sqrt(ln^2 e + pi^2) < 0, so gamma >= 0), with m the
 * effective mass for the shear spring and the effective moment of inertia
 * for bending and twisting.  For the normal spring (K = 3/2 E* a_b =
 * 2 Y_eff a_b) this is exactly contact::hertz_normal_damping at a_b. */
inline double damping(double stiffness, double beta, double inertia)
{
  return -2. * contact::kSqrtFiveOverSix * beta * std::sqrt(stiffness * inertia);
}

/* Effective moment of inertia of two solid spheres about their centres,
 * I_k = 2/5 m_k R_k^2, combined as I_i I_j / (I_i + I_j). */
inline double effective_moment_of_inertia(double m_i, double R_i, double m_j, double R_j)
{
  const double I_i = 0.4 * m_i * R_i * R_i, I_j = 0.4 * m_j * R_j * R_j;
  return I_i * I_j / (I_i + I_j);
}

/* The moment of inertia the bond's bending and twisting dashpots act on:
 * effective_moment_of_inertia of the pair, or against a frozen grain (a
 * wall) the moving grain's own 2/5 m R^2. */
inline double effective_rotational_inertia(double m_i, double R_i, double m_j, double R_j, bool frozen_i,
                                           bool frozen_j)
{
  if (frozen_j) return 0.4 * m_i * R_i * R_i;
  if (frozen_i) return 0.4 * m_j * R_j * R_j;
  return effective_moment_of_inertia(m_i, R_i, m_j, R_j);
}

/* ---- stresses and the Mohr-Coulomb criterion ---------------------------- */

struct Stress {
  double sigma;  /* largest tensile normal stress on the disc (> 0: tension) */
  double tau;    /* largest shear stress on the disc (>= 0) */
};

/* fn: elastic normal force of Eq. 3 (> 0 compressive); ft, mr, mw:
 * magnitudes of the bond's shear force, bending and twisting moments. */
inline Stress stresses(double fn, double ft, double mr, double mw, double a_b)
{
  const DiscSection s = disc_section(a_b);
  Stress out;
  out.sigma = -fn / s.area + mr * a_b / s.inertia;
  out.tau = ft / s.area + mw * a_b / s.polar;
  return out;
}

/* Shear strength under the normal stress sigma: sigma_U + mu max(0, -sigma). */
inline double shear_strength(double sigma, double sigma_u, double mu)
{
  return sigma_u + mu * (sigma < 0. ? -sigma : 0.);
}

enum Mode { INTACT = 0, BROKEN_TENSION = 1, BROKEN_SHEAR = 2 };

/* Which criterion breaks the bond (tension is tested first). sigma_u may be
 * +infinity (bonds that never break). */
inline int break_mode(const Stress &s, double sigma_u, double mu)
{
  if (s.sigma >= sigma_u) return BROKEN_TENSION;
  if (s.tau >= shear_strength(s.sigma, sigma_u, mu)) return BROKEN_SHEAR;
  return INTACT;
}

/* Failure index max(sigma / sigma_U, tau / (sigma_U + mu max(0, -sigma)), 0):
 * in [0, 1) while the bond holds, >= 1 exactly when break_mode says broken. */
inline double failure_index(const Stress &s, double sigma_u, double mu)
{
  const double tension = s.sigma / sigma_u;
  const double shear = s.tau / shear_strength(s.sigma, sigma_u, mu);
  double f = tension > shear ? tension : shear;
  return f > 0. ? f : 0.;
}

/* Elastic energy of the normal law released when the bond is removed at a
 * fixed solid overlap: U(delta_s, delta_b) - U(delta_s, 0), with U the
 * integral of Eq. 3 (contact::normal_elastic_energy).  Positive when the
 * solid cores no longer overlap (delta_s <= 0: 3/4 E* a_b (delta_s -
 * delta_b)^2) or under strong tension; negative from about delta_s = 0.6
 * delta_b upwards, where the Hertz law that takes over after the break
 * stores more energy than the bonded branch (under compression the force
 * rises by E* a_b delta_b at the break).  Callers need a_b > 0. */
inline double normal_energy_released(double e_star, double reff_s, double delta_s, double delta_b)
{
  return contact::normal_elastic_energy(e_star, reff_s, delta_s, delta_b) -
         contact::normal_elastic_energy(e_star, reff_s, delta_s, 0.);
}

}  // namespace bond
}  // namespace meltable

#endif
