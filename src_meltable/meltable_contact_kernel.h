/* meltable: per-contact physics of Meltable-DEM as pure functions.
 *
 * No LIGGGHTS types here: every function takes plain numbers and returns
 * plain numbers, so the unit tests (tests/unit/) call them directly and
 * check them against closed forms.  The pair style
 * (pair_gran_meltable.cpp) is thin glue around these.
 *
 * Equations: docs/model.md sections 2 and 3 (Gan, Rognon & Einav,
 * Phil. Mag. 2012):
 *   Eq. 3  normal force with bonded branch
 *   Eq. 4  effective modulus E* (the 4/3 is inside E*)
 *
 * Sign conventions: n is the unit normal from j to i; a positive normal
 * force pushes i away from j; vn = (v_i - v_j) . n (< 0 while approaching).
 */
#ifndef MELTABLE_CONTACT_KERNEL_H
#define MELTABLE_CONTACT_KERNEL_H

#include <cmath>

#include "meltable_math.h"

namespace meltable {
namespace contact {

using meltable::kPi;
using meltable::harmonic_mean;
/* sqrt(5/6), the factor in LIGGGHTS's Hertz damping (normal_model_hertz.h) */
constexpr double kSqrtFiveOverSix = 0.91287092917527685576161630466800355658790782499663875;

/* ---- material combinations --------------------------------------------- */

/* LIGGGHTS's Y_eff = [ (1-nu_i^2)/E_i + (1-nu_j^2)/E_j ]^-1 (global_properties.cpp). */
inline double hertz_yeff(double E_i, double nu_i, double E_j, double nu_j)
{
  return 1. / ((1. - nu_i * nu_i) / E_i + (1. - nu_j * nu_j) / E_j);
}

/* Model Eq. 4: E* = 4/3 Y_eff. */
inline double effective_modulus_from_yeff(double yeff) { return 4. / 3. * yeff; }

inline double effective_modulus(double E_i, double nu_i, double E_j, double nu_j)
{
  return effective_modulus_from_yeff(hertz_yeff(E_i, nu_i, E_j, nu_j));
}



/* Effective radius R* = R_i R_j / (R_i + R_j) (0 if either is 0). */
inline double effective_radius(double R_i, double R_j)
{
  const double s = R_i + R_j;
  return s > 0. ? R_i * R_j / s : 0.;
}

/* Effective mass of a pair, m_i m_j / (m_i + m_j); against a frozen grain
 * (fix freeze: a wall) the moving grain's own mass (as stock LIGGGHTS). */
inline double effective_mass(double m_i, double m_j, bool frozen_i, bool frozen_j)
{
  if (frozen_j) return m_i;
  if (frozen_i) return m_j;
  return m_i * m_j / (m_i + m_j);
}

/* ---- geometry (docs/model.md section 2) ----------------------------------- */

/* Everything the sub-models of a contact need of its shape, filled once per
 * pair and step.  Symmetric under i <-> j: a pair across two ranks is
 * evaluated on both with i and j swapped, and must give the same numbers
 * (hence D_i + D_j summed first, and R_i R_j / (R_i + R_j) for R*). */
struct ContactGeometry {
  double delta;      /* total overlap R_i + R_j - r */
  double delta_s;    /* solid-core overlap delta - (D_i + D_j) (may be < 0) */
  double reff;       /* R*   */
  double reff_s;     /* R*_s (solid cores); 0 where nothing depends on it: a melt-involved
                        contact without solid overlap and without bond state (delta_b = 0) */
  double a;          /* total contact radius sqrt(R* delta), 0 if delta <= 0 */
  double a_s;        /* solid contact radius sqrt(R*_s delta_s), 0 if delta_s <= 0 */
  double a_b;        /* bond radius sqrt(R*_s delta_b), 0 if delta_b <= 0 */
  double arm_i;      /* lever arm of the contact point from i's centre, R_i - delta/2 */
  double arm_j;      /* the same from j's centre, R_j - delta/2 */
  bool melt_involved;/* D_i + D_j > 0 */
  /* the cores overlap or the pair has bond state (delta_s > 0 or delta_b
   * != 0): the only contacts whose quantities read R*_s or, through the
   * dashpots, the effective mass; a melt-involved contact without it is
   * a film of melt between cores apart */
  bool cores_matter;
};
typedef ContactGeometry Geometry;

MELTABLE_CONTACT_INLINE ContactGeometry contact_geometry(double R_i, double R_j, double D_i, double D_j, double r,
                                                         double delta_b)
{
  ContactGeometry g;
  g.delta = R_i + R_j - r;
  g.delta_s = g.delta - (D_i + D_j);
  g.reff = R_i * R_j / (R_i + R_j);
  g.melt_involved = (D_i + D_j) > 0.;
  /* without melt the cores are the grains: the same product and sum, one
   * division less per dry contact; with melt the division only where a
   * quantity depends on R*_s (the cores overlap, or bond state: a_b, a
   * broken bond's reference), not where only the melt layers touch */
  g.cores_matter = g.delta_s > 0. || delta_b != 0.;
  g.reff_s = !g.melt_involved ? g.reff : (g.cores_matter ? effective_radius(R_i - D_i, R_j - D_j) : 0.);
  g.a_s = g.delta_s > 0. ? std::sqrt(g.reff_s * g.delta_s) : 0.;
  /* without melt the cores are the grains: a = a_s to the last bit (same
   * products), one square root less per dry contact */
  g.a = !g.melt_involved ? g.a_s : (g.delta > 0. ? std::sqrt(g.reff * g.delta) : 0.);
  g.a_b = delta_b > 0. ? std::sqrt(g.reff_s * delta_b) : 0.;
  g.arm_i = R_i - 0.5 * g.delta;
  g.arm_j = R_j - 0.5 * g.delta;
  return g;
}

/* The contact point, seen from the grain with the smaller tag ("lo"): on the
 * line of centres at the lever arm R_lo - delta/2 from its centre.  One
 * formula for every bond event (formed, melted, broken), whichever rank or
 * image reports it. */
inline void contact_point(const double *x_lo, const double *x_hi, double R_lo, double R_hi, double *point)
{
  const double d[3] = {x_hi[0] - x_lo[0], x_hi[1] - x_lo[1], x_hi[2] - x_lo[2]};
  const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  const double arm = r > 0. ? (R_lo - 0.5 * (R_lo + R_hi - r)) / r : 0.;
  for (int k = 0; k < 3; k++) point[k] = x_lo[k] + arm * d[k];
}

/* ---- normal elastic force, model Eq. 3 ----------------------------------
 *   F_n = E* (a_s delta_s - a_b delta_b)       delta_s >  delta_b
 *   F_n = 3/2 E* a_b (delta_s - delta_b)       delta_s <= delta_b  (bonded)
 * with a_s = sqrt(R*_s delta_s), a_b = sqrt(R*_s delta_b).  No contact
 * force without solid overlap or bond.  Written as E* a_s delta_s - E* a_b
 * delta_b so that with delta_b = 0 it is bit-for-bit LIGGGHTS's Hertz
 * kn * delta with kn = 4/3 Y_eff sqrt(R* delta). */
/* Eq. 3 from the contact radii a_s = sqrt(R*_s delta_s) (0 if delta_s <= 0)
 * and a_b = sqrt(R*_s delta_b) (0 if delta_b <= 0), for callers that need
 * the radii anyway (the pair loop: damping, tangential stiffness). */
inline double normal_elastic_force_radii(double e_star, double a_s, double a_b, double delta_s, double delta_b)
{
  if (delta_b > 0.) {
    if (delta_s > delta_b) return e_star * a_s * delta_s - e_star * a_b * delta_b;
    return 1.5 * e_star * a_b * (delta_s - delta_b);
  }
  if (delta_s <= 0.) return 0.;
  return e_star * a_s * delta_s;
}

inline double normal_elastic_force(double e_star, double reff_s, double delta_s, double delta_b)
{
  const double a_s = delta_s > 0. ? std::sqrt(reff_s * delta_s) : 0.;
  const double a_b = delta_b > 0. ? std::sqrt(reff_s * delta_b) : 0.;
  return normal_elastic_force_radii(e_star, a_s, a_b, delta_s, delta_b);
}

/* ---- a broken bond that keeps its frozen overlap as reference ------------
 * (pair keyword broken_bond frozen_reference; docs/model.md section 10).
 * The history value delta_b < 0 marks such a contact: r = -delta_b is the
 * solid overlap at which it is unloaded.  Eq. 3 without the bond's tension:
 *   F_n = E* (a_s delta_s - a_r r)   delta_s > r,   0 otherwise
 * (a_r = sqrt(R*_s r)), continuous with the bonded branch at the break. */

inline double broken_contact_force(double e_star, double a_s, double a_r, double delta_s, double r)
{
  return delta_s > r ? e_star * a_s * delta_s - e_star * a_r * r : 0.;
}

/* Elastic energy stored in the normal spring of Eq. 3, relative to the
 * unloaded state delta_s = delta_b (integral of F_n d delta_s):
 *   delta_s > delta_b:  E* sqrt(R*_s) [ 2/5 (ds^5/2 - db^5/2) - db^1/2 db (ds - db) ] ...
 * written out below; delta_s <= delta_b: 3/4 E* a_b (delta_s - delta_b)^2. */
inline double normal_elastic_energy(double e_star, double reff_s, double delta_s, double delta_b)
{
  const double sr = std::sqrt(reff_s);
  if (delta_b > 0. && delta_s <= delta_b) {
    const double d = delta_s - delta_b;
    return 0.75 * e_star * sr * std::sqrt(delta_b) * d * d;
  }
  if (delta_s <= 0.) return 0.;
  /* x^(5/2) = x^2 sqrt(x), x^(3/2) = x sqrt(x): square roots, not pow (which
   * costs several times as much; fix melt/layer calls this per contact whose
   * melt changed) */
  const double rs = std::sqrt(delta_s);
  /* no bond: 2/5 E* sqrt(R*_s) delta_s^(5/2), the lines below with db = 0
   * to the bit (x - 0 = x), without their terms in db */
  if (!(delta_b > 0.)) return e_star * sr * (0.4 * (delta_s * delta_s * rs));
  const double db = delta_b;
  const double rb = std::sqrt(db);
  const double p5 = delta_s * delta_s * rs - db * db * rb;
  return e_star * sr * (0.4 * p5 - db * rb * (delta_s - db));
}

/* The elastic energy of a contact from its signed history value delta_b:
 * Eq. 3's (delta_b >= 0) or a broken contact's about its reference r =
 * -delta_b (the same integral with no tension: 0 for delta_s <= r). */
inline double contact_elastic_energy(double e_star, double reff_s, double delta_s, double delta_b)
{
  if (delta_b >= 0.) return normal_elastic_energy(e_star, reff_s, delta_s, delta_b);
  const double r = -delta_b;
  return delta_s > r ? normal_elastic_energy(e_star, reff_s, delta_s, r) : 0.;
}

/* contact_elastic_energy from the radii of the two solid cores: R*_s is
 * taken only where the energy depends on it (none without solid overlap
 * beyond the unloaded state: delta_b <= 0 and delta_s <= -delta_b). */
inline double contact_elastic_energy_of_cores(double e_star, double core_i, double core_j, double delta_s,
                                              double delta_b)
{
  if (delta_b <= 0. && delta_s <= -delta_b) return 0.;
  return contact_elastic_energy(e_star, effective_radius(core_i, core_j), delta_s, delta_b);
}

/* A contact of total overlap delta = R_i + R_j - r across a melt change:
 * the radii of the two solid cores and their overlap before the change
 * (melt thicknesses D - dD) and after it (D); positions unchanged. */
struct MeltChange {
  double core_i_before, core_j_before, delta_s_before;
  double core_i_after, core_j_after, delta_s_after;
  double delta, reff;                 /* total overlap, R* of the whole grains */
  double melt_before, melt_after;     /* D_i + D_j before and after (delta_s = delta - melt) */
};

inline MeltChange melt_change_at_contact(double R_i, double R_j, double D_i, double D_j, double dD_i, double dD_j,
                                         double delta)
{
  const double Di0 = D_i - dD_i, Dj0 = D_j - dD_j;
  const double melt_before = Di0 + Dj0, melt_after = D_i + D_j;
  return {R_i - Di0, R_j - Dj0, delta - melt_before, R_i - D_i, R_j - D_j, delta - melt_after,
          delta, effective_radius(R_i, R_j), melt_before, melt_after};
}

/* The elastic energy (Eq. 3) a melt change frees at a contact without work
 * (the energy ledger's item; the model does not make it heat): U before the
 * change (bond overlap delta_b_old) minus U after (delta_b_new). */
inline double melt_change_elastic_release(double e_star, const MeltChange &c, double delta_b_old, double delta_b_new)
{
  const double u_old =
      contact_elastic_energy_of_cores(e_star, c.core_i_before, c.core_j_before, c.delta_s_before, delta_b_old);
  const double u_new =
      contact_elastic_energy_of_cores(e_star, c.core_i_after, c.core_j_after, c.delta_s_after, delta_b_new);
  return u_old - u_new;
}

/* ---- melt that keeps its volume (docs/model.md 3.7, 10.17) ------------------
 * The melt shells hold two cores apart: while the shells overlap and the
 * cores do not (0 < delta <= S, S = D_i + D_j) they carry Eq. 3's Hertz
 * law with the shells' contact modulus E_m in the place of E* and R* of
 * the whole grains,
 *   F_m = E_m sqrt(R* delta) delta            0 < delta <= S
 *   F_m = 0                                   otherwise (the cores carry it, Eq. 3)
 * Conservative, from the energy U_m = 2/5 E_m sqrt(R*) min(delta, S)^5/2,
 * continuous in delta and S: the cores, once touching, take the load with
 * no work (the melt film between them is squeezed out), and a weld that
 * freezes there is not pulled apart by the shells. */

/* F_m of a pair whose shells hold the cores apart, from its total contact
 * radius a = sqrt(R* delta) (ContactGeometry::a) */
inline double melt_shell_force_of_radius(double e_melt, double a, double delta) { return e_melt * a * delta; }

/* F_m of a pair from its overlap delta and shell sum S = melt_sum: the law above */
inline double melt_shell_force(double e_melt, double reff, double delta, double melt_sum)
{
  if (!(e_melt > 0. && delta > 0. && delta <= melt_sum)) return 0.;
  return melt_shell_force_of_radius(e_melt, std::sqrt(reff * delta), delta);
}

/* U_m of the law above, the shells' share of the ledger's elastic energy */
inline double melt_shell_energy(double e_melt, double reff, double delta, double melt_sum)
{
  if (!(e_melt > 0. && delta > 0. && melt_sum > 0.)) return 0.;
  const double dm = delta < melt_sum ? delta : melt_sum;
  return e_melt * std::sqrt(reff) * (0.4 * (dm * dm * std::sqrt(dm)));
}

/* The shells' energy a melt change frees without work (with Eq. 3's, the
 * energy ledger's item of docs/model.md 10.9): U_m before minus after. */
inline double melt_change_shell_release(double e_melt, const MeltChange &c)
{
  return melt_shell_energy(e_melt, c.reff, c.delta, c.melt_before) -
         melt_shell_energy(e_melt, c.reff, c.delta, c.melt_after);
}

/* ---- damping of the solid core (stock LIGGGHTS Hertz) ---------------------
 * gamma_n = -2 sqrt(5/6) beta sqrt(S_n m_eff), S_n = 2 Y_eff a_s
 * gamma_t = -2 sqrt(5/6) beta sqrt(S_t m_eff), S_t = 8 G_eff a_s
 * (beta < 0 for e < 1, so gamma >= 0).  Same expressions as
 * normal_model_hertz.h, evaluated in the same order. */
inline double hertz_normal_damping(double yeff, double beta, double a_s, double meff)
{
  const double Sn = 2. * yeff * a_s;
  return -2. * kSqrtFiveOverSix * beta * std::sqrt(Sn * meff);
}

/* The melt shells' dashpot (docs/model.md 3.7): the solid's at the shells'
 * stiffness dF_m/d delta = 3/2 E_m a = 2 (3/4 E_m) a, a = sqrt(R* delta),
 * so shells collide with the grains' restitution e. */
inline double melt_shell_damping(double e_melt, double beta, double a, double meff)
{
  return hertz_normal_damping(0.75 * e_melt, beta, a, meff);
}

inline double hertz_tangential_stiffness(double geff, double a_s) { return 8. * geff * a_s; }

inline double hertz_tangential_damping(double geff, double beta, double a_s, double meff)
{
  const double St = 8. * geff * a_s;
  return -2. * kSqrtFiveOverSix * beta * std::sqrt(St * meff);
}

/* ---- melt viscous force -------------------------------------------------
 * F_vis = -zeta v_c on every melt-involved contact with delta > 0, v_c the
 * full relative velocity at the contact point.  The package's choice of
 * geometric factor (documented in docs/pair_gran_meltable.md):
 *   zeta = c_vis * 6 pi eta R*         (Stokes-like drag, c_vis default 1)
 * with eta the mean of the two types' melt viscosity. */
inline double melt_viscous_coefficient(double eta, double reff, double c_vis)
{
  return c_vis * 6. * kPi * eta * reff;
}

/* Optional Arrhenius viscosity eta(theta) = eta_ref exp[ (E_a/R_g)(1/theta - 1/theta_ref) ]
 * with the activation temperature T_a = E_a/R_g; T_a = 0 gives the constant eta_ref. */
inline double arrhenius_viscosity(double eta_ref, double t_activation, double theta, double theta_ref)
{
  if (t_activation == 0.) return eta_ref;
  return eta_ref * std::exp(t_activation * (1. / theta - 1. / theta_ref));
}

/* ---- friction (Mindlin spring with Coulomb limit) ------------------------
 * Given the elastic tangential force magnitude |F_t,el| = k_t |xi| of the
 * spring and the normal force F_n: the Coulomb limit mu |F_n|, whether the
 * contact slips (|F_t,el| above the limit), and the factor that scales the
 * spring back onto the Coulomb cone (1 when sticking). */
struct CoulombCut {
  double limit;   /* mu |F_n| */
  bool slipping;  /* |F_t,el| > mu |F_n| */
  double scale;   /* mu |F_n| / |F_t,el| when slipping, else 1 */
};

inline CoulombCut coulomb_cut(double ft_spring, double mu, double fn)
{
  CoulombCut c;
  c.limit = mu * std::fabs(fn);
  c.slipping = ft_spring > c.limit && ft_spring > 0.;
  c.scale = c.slipping ? c.limit / ft_spring : 1.;
  return c;
}


/* Coulomb rule of the model: dry solid contacts carry friction, melt-involved
 * ones none (mu = 0). */
inline bool has_friction(bool melt_involved, double delta_s) { return !melt_involved && delta_s > 0.; }

/* ---- dissipated power (docs/model.md section 4: becomes heat) ------------- */

/* Dashpot gamma on velocity v: P = gamma v^2 (>= 0). */
inline double dashpot_power(double gamma, double v_sq) { return gamma * v_sq; }

/* Energy released per step when the tangential spring is cut back from
 * |F| = ft_spring to the Coulomb limit ft_limit: (ft_spring^2 - ft_limit^2)/(2 k_t),
 * as power over the step dt. */
inline double slip_power(double ft_spring, double ft_limit, double kt, double dt)
{
  if (ft_spring <= ft_limit || kt <= 0. || dt <= 0.) return 0.;
  return (ft_spring - ft_limit) * (ft_spring + ft_limit) / (2. * kt * dt);
}

/* Energy per dt freed when the Mindlin stiffness changes from k_t,prev to
 * k_t under a spring xi_prev: the spring energy changes by
 * 1/2 (k_t - k_t,prev) |xi_prev|^2 without work, so the freed energy is
 * minus that over dt (energy_prev = 1/2 k_t,prev |xi_prev|^2); negative
 * while a contact loads.  Booked as a ledger item, not heat (docs/model.md
 * 10.7). */
inline double spring_stiffening_power(double energy_prev, double kt, double xi_sq_prev, double dt)
{
  return (energy_prev - 0.5 * kt * xi_sq_prev) / dt;
}

}  // namespace contact
}  // namespace meltable

#endif
