/* meltable: the sub-models of one contact of `pair_style gran model
 * meltable`, as pure functions over plain numbers and the contact's history
 * slots (no LIGGGHTS types; tests/unit/test_contact_models.cpp calls them).
 *
 * The pair loop (pair_gran_meltable.cpp) fills one ContactGeometry and one
 * ContactKinematics per pair and step, then calls, in this order:
 *   1. bond_springs      bond springs, Mohr-Coulomb failure index, breakage
 *   2. normal_force      Eq. 3 + solid damping
 *   3. tangential_force  Mindlin spring with the Coulomb cut (dry contacts)
 *   4. bond_loads        bond shear force and bending / twisting moments
 *   5. melt_viscous_force  F = -zeta v_c on melt-involved contacts
 *   6. melt_shell_force    the melt shells' normal load (melt keeps its volume)
 * and contact_force_and_torques assembles the load.  Each sub-model owns the
 * history slots it writes (column "owner" of meltable_history.h), and adds
 * the power it dissipates to ContactLoad::power (the heat tally) in this
 * order.  Equations: docs/model.md sections 2-4.
 *
 * Sign conventions: n is the unit normal from j to i; a positive normal
 * force pushes i away from j; vn = (v_i - v_j) . n (< 0 while approaching).
 * Sums are written in the order of stock LIGGGHTS's Hertz/history model, so
 * that with no melt and no bond the contact is bit-for-bit stock. */
#ifndef MELTABLE_CONTACT_MODELS_H
#define MELTABLE_CONTACT_MODELS_H

#include <cmath>

#include "meltable_bond_kernel.h"
#include "meltable_contact_kernel.h"
#include "meltable_history.h"
#include "meltable_math.h"

namespace meltable {
namespace model {

/* Per type pair and settings: what the sub-models read of the material. */
struct PairParams {
  double yeff, geff, beta, mu;   /* LIGGGHTS Y_eff, G_eff, restitution beta, friction */
  double e_star;                 /* E* = 4/3 Y_eff (Eq. 4) */
  double bond_strength;          /* sigma_U (+inf: never breaks) */
  double bond_shear_ratio;       /* lambda = k_s / k_n */
  bool tangential_damping, bond_springs, bond_damping;
  /* a broken bond keeps its frozen overlap as the contact's unloaded
   * reference (broken_bond frozen_reference) instead of returning to the
   * Hertz law of the whole solid overlap (hertz, the paper's literal rule) */
  bool broken_bond_frozen;
  /* melt viscosity eta of the type pair under the constant law: the mean
   * of the two types' (under the Arrhenius law the pair style takes the
   * grains' temperatures instead) */
  double melt_viscosity;
  /* E_m of the melt shells' normal load (docs/model.md 3.7): the mean of
   * the two types' meltModulus; 0: melt without volume of its own */
  double melt_modulus;
  /* k_s of the conduction (docs/model.md 4.1): the harmonic mean of the two
   * types' thermal conductivities, fix melt/layer's (0 without it) */
  double mean_conductivity;
  /* the springs' stiffness-change power (the energy ledger's item of
   * docs/model.md 10.7, not heat) is computed; false: left at 0 (fix
   * melt/layer ledger no), every other result the same to the bit */
  bool stiffness_ledger;
};

/* Masses and radii of the pair (frozen: in the fix freeze group). */
struct PairInertia {
  double m_i, m_j, R_i, R_j;
  bool frozen_i, frozen_j;
  double meff;                   /* contact::effective_mass (0 without ContactGeometry::cores_matter: no dashpot reads it) */
};

/* Relative motion at the contact point (stock surface model "default"). */
struct ContactKinematics {
  double en[3];  /* unit normal from j to i */
  double vn;     /* (v_i - v_j) . n */
  double vt[3];  /* tangential relative velocity at the contact point, spins included */
};

/* Relative rotation rate, split along n (twist) and across it (bending). */
struct RelativeRotation {
  double wn;     /* (w_i - w_j) . n */
  double wb[3];  /* (w_i - w_j) - wn n */
};

/* What one contact puts on grain i (j gets the opposite force). */
struct ContactLoad {
  double Fn;     /* normal force along n */
  double Ft[3];  /* tangential force */
  double Mb[3];  /* bond moment on i (on j: -Mb) */
  double power;  /* dissipated power: becomes heat (docs/model.md section 4) */
  /* energy per dt that the springs' stiffness changes free at fixed spring
   * extension (Mindlin k_t and bond springs following the overlap; either
   * sign): not heat, a ledger item (docs/model.md 10.7, 10.8) */
  double stiffness_power;
  double viscous_power;  /* the melt drag's part of power (fix melt/layer output 20) */
};

/* What the bond sub-model decided this step. */
struct BondSpringStep {
  bool bonded;            /* bonded after this step's breakage test */
  int mode;               /* bond::INTACT, BROKEN_TENSION or BROKEN_SHEAR */
  bool stretched;         /* broken in tension by the stretch limit */
  double normal_energy;   /* at a break: Eq. 3's energy it removes (a ledger item, not heat) */
  double released_heat;   /* at a break with broken_bond frozen_reference: Eq. 3's tension energy, heat */
  double stiffness_power; /* energy per dt freed by the change of the springs' stiffness (ledger, not heat) */
  bond::Stiffness k;      /* spring stiffnesses (0 without bond springs) */
  RelativeRotation w;     /* valid while bonded */
};

/* What the bond sub-model decides for a pair without bond state (no bond
 * record: delta_b = 0, no spring energy): nothing. */
inline BondSpringStep no_bond_step()
{
  BondSpringStep out;
  out.k = bond::Stiffness{0., 0., 0., 0.};
  out.bonded = false;
  out.mode = bond::INTACT;
  out.stretched = false;
  out.normal_energy = 0.;
  out.released_heat = 0.;
  out.stiffness_power = 0.;
  return out;
}

MELTABLE_CONTACT_INLINE ContactKinematics contact_kinematics(const double *del, double rinv, const double *v_i,
                                                             const double *v_j, const double *w_i, const double *w_j,
                                                             double arm_i, double arm_j)
{
  ContactKinematics k;
  k.en[0] = del[0] * rinv;
  k.en[1] = del[1] * rinv;
  k.en[2] = del[2] * rinv;
  const double vr1 = v_i[0] - v_j[0], vr2 = v_i[1] - v_j[1], vr3 = v_i[2] - v_j[2];
  k.vn = vr1 * k.en[0] + vr2 * k.en[1] + vr3 * k.en[2];
  const double vt1 = vr1 - k.vn * k.en[0], vt2 = vr2 - k.vn * k.en[1], vt3 = vr3 - k.vn * k.en[2];
  const double wr1 = (arm_i * w_i[0] + arm_j * w_j[0]) * rinv;
  const double wr2 = (arm_i * w_i[1] + arm_j * w_j[1]) * rinv;
  const double wr3 = (arm_i * w_i[2] + arm_j * w_j[2]) * rinv;
  k.vt[0] = vt1 - (del[2] * wr2 - del[1] * wr3);
  k.vt[1] = vt2 - (del[0] * wr3 - del[2] * wr1);
  k.vt[2] = vt3 - (del[1] * wr1 - del[0] * wr2);
  return k;
}

inline RelativeRotation relative_rotation(const double *w_i, const double *w_j, const double *en)
{
  RelativeRotation w;
  const double dw[3] = {w_i[0] - w_j[0], w_i[1] - w_j[1], w_i[2] - w_j[2]};
  w.wn = dot3(dw, en);
  for (int d = 0; d < 3; d++) w.wb[d] = dw[d] - w.wn * en[d];
  return w;
}

/* s += rate dt, then the part along n removed (the stock shear spring's
 * update; also the bond's shear and bending springs). */
inline void advance_in_plane(double *s, const double *rate, double dt, const double *en)
{
  s[0] += rate[0] * dt;
  s[1] += rate[1] * dt;
  s[2] += rate[2] * dt;
  const double sn = s[0] * en[0] + s[1] * en[1] + s[2] * en[2];
  s[0] -= sn * en[0];
  s[1] -= sn * en[1];
  s[2] -= sn * en[2];
}

/* A removed bond (broken or melted away): springs, failure index and spring
 * energy back to 0. */
inline void clear_bond_springs(double *slots)
{
  for (int k = history::BOND_SHEAR_X; k <= history::BOND_ENERGY; k++) slots[k] = 0.;
}

/* A bond broken with the frozen-reference rule: delta_b becomes -r, the
 * reference r = min(delta_b, delta_s) (0 if the cores are apart), so that
 * in compression the force of Eq. 3 does not change; returns the elastic
 * energy the break frees (>= 0: the bond's tension, 3/4 E* a_b (delta_s -
 * delta_b)^2, when delta_s < delta_b; 0 in compression). */
inline double break_keeping_frozen_reference(double &delta_b, double e_star, double reff_s, double delta_s)
{
  const double r = delta_s > 0. ? (delta_s < delta_b ? delta_s : delta_b) : 0.;
  const double freed = contact::normal_elastic_energy(e_star, reff_s, delta_s, delta_b) -
                       contact::contact_elastic_energy(e_star, reff_s, delta_s, r > 0. ? -r : 0.);
  delta_b = r > 0. ? -r : 0.;
  return freed;
}

/* 1. Bond springs and breakage (docs/model.md sections 3 and 6).  The
 * springs follow the relative motion; their stiffnesses follow a_b (which
 * freezing and melting change), and the energy that change frees without
 * work is a ledger item (out.stiffness_power), as for the Mindlin spring.  Mohr-Coulomb on the elastic
 * loads (all magnitudes: both copies of a pair decide alike); a bond
 * stretched beyond stretch_limit (half the neighbour skin) breaks in
 * tension.  A break releases the springs' energy as heat and removes the
 * bond (g.a_b = 0).  A bond that melted away (delta_b = 0 with spring
 * energy left, bond_bit_set) releases its springs.  With broken_bond
 * frozen_reference a break keeps the frozen overlap as the reference r of
 * the contact (DELTA_B = -r), which follows the solid overlap down while the
 * contact is open (delta_s < r: no force, so no energy changes).  Owns
 * DELTA_B (breaks and the reference) and the BOND_* slots. */
inline BondSpringStep bond_springs(double *s, contact::ContactGeometry &g, const PairParams &p,
                                   const ContactKinematics &k, const double *w_i, const double *w_j, double dt,
                                   bool update, double stretch_limit, bool bond_bit_set, double &power)
{
  BondSpringStep out = no_bond_step();
  double &delta_b = s[history::DELTA_B];
  double *const bshear = &s[history::BOND_SHEAR];
  double *const broll = &s[history::BOND_ROLL];
  double &btwist = s[history::BOND_TWIST];
  out.bonded = delta_b > 0.;
  if (!out.bonded) {
    if (update && delta_b < 0. && g.delta_s < -delta_b) delta_b = g.delta_s > 0. ? -g.delta_s : 0.;
    if (update && bond_bit_set && s[history::BOND_ENERGY] != 0.) {
      power += s[history::BOND_ENERGY] / dt;
      clear_bond_springs(s);
    }
    return out;
  }
  /* the rotation in scalars, stored into out member by member: a struct
   * built on the stack and copied had its vector loads wait on the
   * narrower stores just made (store forwarding) */
  const RelativeRotation w = relative_rotation(w_i, w_j, k.en);
  out.w.wn = w.wn;
  for (int d = 0; d < 3; d++) out.w.wb[d] = w.wb[d];
  if (p.bond_springs) out.k = bond::stiffness(p.e_star, g.a_b, p.bond_shear_ratio);
  if (update) {
    if (p.stiffness_ledger) {
      const double sq_prev = dot3(bshear, bshear), rq_prev = dot3(broll, broll);
      out.stiffness_power =
          (s[history::BOND_ENERGY] - bond::spring_energy(out.k, sq_prev, rq_prev, btwist * btwist)) / dt;
    }
    advance_in_plane(bshear, k.vt, dt, k.en);
    advance_in_plane(broll, w.wb, dt, k.en);
    btwist += w.wn * dt;
  }
  if (!(update && g.a_b > 0.)) return out;
  const double sq = dot3(bshear, bshear), rq = dot3(broll, broll);
  /* Eq. 3 through the geometry's radii g.a_s, g.a_b (delta_b has not
   * changed since contact_geometry took a_b from it) */
  const double fn_el = contact::normal_elastic_force_radii(p.e_star, g.a_s, g.a_b, g.delta_s, delta_b);
  const bond::Stress st = bond::stresses(fn_el, out.k.shear * std::sqrt(sq), out.k.bending * std::sqrt(rq),
                                         out.k.twisting * std::fabs(btwist), g.a_b);
  out.mode = bond::break_mode(st, p.bond_strength, p.mu);
  if (out.mode == bond::INTACT && -g.delta > stretch_limit) {
    out.mode = bond::BROKEN_TENSION;
    out.stretched = true;
  }
  if (out.mode == bond::INTACT) {
    s[history::BOND_FAILURE_INDEX] = bond::failure_index(st, p.bond_strength, p.mu);
    s[history::BOND_ENERGY] = bond::spring_energy(out.k, sq, rq, btwist * btwist);
    return out;
  }
  /* broken: the springs' energy becomes heat.  Return to Hertz: the jump of
   * Eq. 3's energy is reported, not heat (it is negative under compression).
   * Frozen reference: the force is continuous in compression, and the
   * tension energy the break frees (>= 0) becomes heat. */
  power += bond::spring_energy(out.k, sq, rq, btwist * btwist) / dt;
  if (p.broken_bond_frozen) {
    out.released_heat = break_keeping_frozen_reference(delta_b, p.e_star, g.reff_s, g.delta_s);
    power += out.released_heat / dt;
  } else {
    out.normal_energy = bond::normal_energy_released(p.e_star, g.reff_s, g.delta_s, delta_b);
    delta_b = 0.;
  }
  clear_bond_springs(s);
  out.bonded = false;
  g.a_b = 0.;
  return out;
}

/* 2. Normal force: Eq. 3 + the stock Hertz dashpot on the solid (or bonded)
 * contact, over the radius of the branch that carries the load. */
MELTABLE_CONTACT_INLINE void normal_force(const contact::ContactGeometry &g, double delta_b, bool bonded,
                                          const PairParams &p, double meff, double vn, ContactLoad &load)
{
  if (delta_b < 0.) {
    /* a broken bond's frozen reference r: no tension, unloaded at r */
    const double r = -delta_b;
    const double a_r = std::sqrt(g.reff_s * r);
    const double gamma = g.delta_s > r ? contact::hertz_normal_damping(p.yeff, p.beta, g.a_s, meff) : 0.;
    load.Fn = -gamma * vn + contact::broken_contact_force(p.e_star, g.a_s, a_r, g.delta_s, r);
    load.power += contact::dashpot_power(gamma, vn * vn);
    return;
  }
  const double Fn_contact = contact::normal_elastic_force_radii(p.e_star, g.a_s, g.a_b, g.delta_s, delta_b);
  const bool solid = g.delta_s > 0. || bonded;
  const double a_solid = (bonded && g.delta_s <= delta_b) ? g.a_b : g.a_s;
  const double gamman = solid ? contact::hertz_normal_damping(p.yeff, p.beta, a_solid, meff) : 0.;
  const double Fn_damping = -gamman * vn;
  load.Fn = Fn_damping + Fn_contact;
  load.power += contact::dashpot_power(gamman, vn * vn);
}

/* 3. Tangential force: the Mindlin spring with the Coulomb cut on dry solid
 * contacts (stock history model), with the stock tangential dashpot while
 * sticking.  The slip work and the dashpot power are heat; the energy a
 * change of k_t frees without work is a ledger item (load.stiffness_power,
 * docs/model.md 10.7).  Melt-involved (or no solid overlap): no friction,
 * the spring is cleared and its energy becomes heat.  Owns SHEAR_*
 * and TANGENTIAL_STIFFNESS. */
MELTABLE_CONTACT_INLINE void tangential_force(double *s, const contact::ContactGeometry &g, const PairParams &p,
                                              double meff, const ContactKinematics &k, double dt, bool update,
                                              ContactLoad &load)
{
  double *const shear = &s[history::SHEAR];
  double spring_energy_prev = 0., xi_sq_prev = 0.;
  if (update) {
    xi_sq_prev = dot3(shear, shear);
    spring_energy_prev = 0.5 * s[history::TANGENTIAL_STIFFNESS] * xi_sq_prev;
  }
  load.Ft[0] = load.Ft[1] = load.Ft[2] = 0.;
  if (!contact::has_friction(g.melt_involved, g.delta_s)) {
    if (update) {
      shear[0] = shear[1] = shear[2] = 0.;
      s[history::TANGENTIAL_STIFFNESS] = 0.;
      /* (a spring cleared before holds +0: power + 0 / dt = power) */
      if (spring_energy_prev != 0.) load.power += spring_energy_prev / dt;
    }
    return;
  }
  /* the force in a local array (the compiler cannot keep load.Ft in
   * registers next to k.vt and the slots), stored once at the end */
  double Ft[3];
  if (update) advance_in_plane(shear, k.vt, dt, k.en);
  const double shrmag = std::sqrt(dot3(shear, shear));
  const double kt = contact::hertz_tangential_stiffness(p.geff, g.a_s);
  if (update) {
    if (p.stiffness_ledger)
      load.stiffness_power += contact::spring_stiffening_power(spring_energy_prev, kt, xi_sq_prev, dt);
    s[history::TANGENTIAL_STIFFNESS] = kt;
  }
  for (int d = 0; d < 3; d++) Ft[d] = -(kt * shear[d]);
  const double Ft_shear = kt * shrmag;
  const contact::CoulombCut cut = contact::coulomb_cut(Ft_shear, p.mu, load.Fn);
  if (cut.slipping) {
    load.power += contact::slip_power(Ft_shear, cut.limit, kt, dt);
    for (int d = 0; d < 3; d++) Ft[d] *= cut.scale;
    if (update)
      for (int d = 0; d < 3; d++) shear[d] = -Ft[d] / kt;
  } else {
    const double gammat =
        p.tangential_damping ? contact::hertz_tangential_damping(p.geff, p.beta, g.a_s, meff) : 0.;
    const double vt[3] = {k.vt[0], k.vt[1], k.vt[2]};
    for (int d = 0; d < 3; d++) Ft[d] -= gammat * vt[d];
    load.power += contact::dashpot_power(gammat, dot3(vt, vt));
  }
  for (int d = 0; d < 3; d++) load.Ft[d] = Ft[d];
}

/* A pair that does not touch but is "close" (within contact_distance_factor
 * (R_i + R_j), neigh_modify, when that factor is > 1): stock's history model
 * clears its tangential spring each step (surfacesClose), so that a contact
 * closing again starts from zero; the same here.  shear: the spring xi
 * (SHEAR_*), kt: its stiffness k_t of the last step (TANGENTIAL_STIFFNESS).
 * Returns the energy the spring held, 1/2 k_t |xi|^2 (as tangential_force
 * takes it; heat, as that of a spring melt clears). */
inline double clear_close_pair_spring(double *shear, double &kt)
{
  const double energy = 0.5 * kt * dot3(shear, shear);
  shear[0] = shear[1] = shear[2] = 0.;
  kt = 0.;
  return energy;
}

/* 4. Bond loads: the shear spring's force and the bending / twisting
 * springs' moments, parallel to the contact forces, with their dashpots
 * (bond::damping with the effective mass and moment of inertia). */
inline void bond_loads(const double *s, const BondSpringStep &b, const PairParams &p, const PairInertia &m,
                       const ContactKinematics &k, ContactLoad &load)
{
  const double gamma_s = p.bond_damping ? bond::damping(b.k.shear, p.beta, m.meff) : 0.;
  for (int d = 0; d < 3; d++) load.Ft[d] -= b.k.shear * s[history::BOND_SHEAR + d] + gamma_s * k.vt[d];
  load.power += contact::dashpot_power(gamma_s, dot3(k.vt, k.vt));
  double gamma_r = 0., gamma_w = 0.;
  if (p.bond_damping) {
    const double ieff = bond::effective_rotational_inertia(m.m_i, m.R_i, m.m_j, m.R_j, m.frozen_i, m.frozen_j);
    gamma_r = bond::damping(b.k.bending, p.beta, ieff);
    gamma_w = bond::damping(b.k.twisting, p.beta, ieff);
  }
  const double mw = -(b.k.twisting * s[history::BOND_TWIST] + gamma_w * b.w.wn);
  for (int d = 0; d < 3; d++)
    load.Mb[d] = -(b.k.bending * s[history::BOND_ROLL + d] + gamma_r * b.w.wb[d]) + mw * k.en[d];
  load.power += contact::dashpot_power(gamma_r, dot3(b.w.wb, b.w.wb)) + contact::dashpot_power(gamma_w, b.w.wn * b.w.wn);
}

/* 5. Melt viscous force F = -zeta v_c on the full relative velocity at the
 * contact point (zeta: contact::melt_viscous_coefficient). */
inline void melt_viscous_force(double zeta, const ContactKinematics &k, ContactLoad &load)
{
  load.Fn -= zeta * k.vn;
  for (int d = 0; d < 3; d++) load.Ft[d] -= zeta * k.vt[d];
  const double pv =
      contact::dashpot_power(zeta, k.vn * k.vn + k.vt[0] * k.vt[0] + k.vt[1] * k.vt[1] + k.vt[2] * k.vt[2]);
  load.power += pv;
  load.viscous_power = pv;
}

/* 6. The melt shells' normal load (docs/model.md 3.7): elastic, with the
 * shells' dashpot (restitution e, its power heat), while the shells hold
 * the cores apart (delta > 0 >= delta_s), from the geometry's total contact
 * radius.  Only melt-involved contacts reach it, which carry no friction,
 * so it does not enter the Coulomb cut. */
inline void melt_shell_force(const contact::ContactGeometry &g, const PairParams &p, double meff, double vn,
                             ContactLoad &load)
{
  if (!(g.delta > 0. && g.delta_s <= 0.)) return;
  const double gamma = contact::melt_shell_damping(p.melt_modulus, p.beta, g.a, meff);
  load.Fn += contact::melt_shell_force_of_radius(p.melt_modulus, g.a, g.delta) - gamma * vn;
  load.power += contact::dashpot_power(gamma, vn * vn);
}

/* The heat tally's split of a contact's dissipated power: the share of
 * grain i (j gets the rest).  Half each (docs/model.md section 4), except
 * at the edge of the heat group with the "inside" rule: a contact between a
 * grain whose heat is integrated and one whose heat is not (a wall grain)
 * gives all its heat to the first (the paper's cell has no walls). */
inline double heat_share_of_i(bool i_in_heat_group, bool j_in_heat_group, bool edge_heat_inside)
{
  if (edge_heat_inside && i_in_heat_group != j_in_heat_group) return i_in_heat_group ? 1. : 0.;
  return 0.5;
}

/* The load as force on i and torques on i and j (lever arms from the
 * geometry; the force on j is -force).  bond_moment: add the bond moment
 * load.Mb (false: a pair without bond, whose Mb is 0; the torques then
 * differ at most in the sign of a zero, which the sums of the torques on
 * the grains do not keep, as they start at +0). */
MELTABLE_CONTACT_INLINE void contact_force_and_torques(const ContactLoad &load, const ContactKinematics &k,
                                                       const contact::ContactGeometry &g, bool bond_moment,
                                                       double *force, double *torque_i, double *torque_j)
{
  /* local copies: the outputs may alias nothing, but the compiler cannot know */
  const double en[3] = {k.en[0], k.en[1], k.en[2]};
  const double Ft[3] = {load.Ft[0], load.Ft[1], load.Ft[2]};
  const double Fn = load.Fn, arm_i = g.arm_i, arm_j = g.arm_j;
  const double tor[3] = {en[1] * Ft[2] - en[2] * Ft[1], en[2] * Ft[0] - en[0] * Ft[2], en[0] * Ft[1] - en[1] * Ft[0]};
  for (int d = 0; d < 3; d++) {
    force[d] = Fn * en[d] + Ft[d];
    torque_i[d] = -arm_i * tor[d];
    torque_j[d] = -arm_j * tor[d];
  }
  if (bond_moment)
    for (int d = 0; d < 3; d++) {
      torque_i[d] += load.Mb[d];
      torque_j[d] -= load.Mb[d];
    }
}

}  // namespace model
}  // namespace meltable

#endif
