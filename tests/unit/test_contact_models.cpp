/* Unit tests of the contact sub-models (src_meltable/meltable_contact_models.h)
 * and the small kernels they call, against values computed independently
 * here: rigid-body kinematics written from scratch, closed forms of Eq. 3 and
 * of the Hertz/Mindlin contact, angular-momentum balance, energy balance of
 * the springs.  docs/model.md sections 2-4. */
#include <gtest/gtest.h>

#include "test_helpers.h"

#include <cmath>
#include <random>

#include "meltable_contact_models.h"

namespace mc = meltable::contact;
namespace mb = meltable::bond;
namespace mm = meltable::model;
namespace hs = meltable::history;

using meltable_test::kPiT;
using meltable_test::eq3_force;

namespace {

void cross(const double *a, const double *b, double *c)
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

mm::PairParams params()
{
  mm::PairParams p;
  p.yeff = 1.2e4;
  p.geff = 3.5e3;
  p.beta = meltable_test::restitution_beta(0.5);
  p.mu = 0.5;
  p.e_star = mc::effective_modulus_from_yeff(p.yeff);
  p.bond_strength = 10.;
  p.bond_shear_ratio = mb::mindlin_shear_ratio(p.geff, p.yeff);
  p.tangential_damping = true;
  p.bond_springs = true;
  p.bond_damping = true;
  p.broken_bond_frozen = false;
  p.stiffness_ledger = true;
  return p;
}

}  // namespace

TEST(ContactPoint, OnTheLineAtTheLeverArm)
{
  /* R_lo = 1 at the origin, R_hi = 3 at (3.5, 0, 0): delta = 0.5, the
   * point lies R_lo - delta/2 = 0.75 from the low grain */
  const double lo[3] = {0., 0., 0.}, hi[3] = {3.5, 0., 0.};
  double p[3];
  mc::contact_point(lo, hi, 1., 3., p);
  EXPECT_NEAR(p[0], 0.75, 1e-15);
  EXPECT_EQ(p[1], 0.);
  EXPECT_EQ(p[2], 0.);
  /* a diagonal pair apart (delta < 0): still R_lo - delta/2 along the line */
  const double hi2[3] = {3., 4., 0.};   /* r = 5, delta = -1, arm = 1.5 */
  mc::contact_point(lo, hi2, 1., 3., p);
  EXPECT_NEAR(p[0], 0.9, 1e-15);
  EXPECT_NEAR(p[1], 1.2, 1e-15);
}

TEST(ContactGeometry, SymmetricUnderSwap)
{
  /* the same numbers whichever grain is i (a pair across two ranks) */
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(0., 1.);
  for (int n = 0; n < 1000; n++) {
    const double Ri = 0.5 + u(gen), Rj = 0.5 + u(gen);
    const double Di = 0.1 * u(gen) * Ri, Dj = 0.1 * u(gen) * Rj;
    const double r = (Ri + Rj) * (0.9 + 0.1 * u(gen)), db = 0.01 * u(gen);
    const mc::ContactGeometry a = mc::contact_geometry(Ri, Rj, Di, Dj, r, db);
    const mc::ContactGeometry b = mc::contact_geometry(Rj, Ri, Dj, Di, r, db);
    EXPECT_EQ(a.delta_s, b.delta_s);
    EXPECT_EQ(a.reff, b.reff);
    EXPECT_EQ(a.a_s, b.a_s);
    EXPECT_EQ(a.a_b, b.a_b);
    EXPECT_EQ(a.arm_i, b.arm_j);
    EXPECT_REL(a.arm_i + a.arm_j, r, 1e-14);   /* the arms meet at the contact point */
  }
}

TEST(EffectiveMass, PairAndFrozenPartner)
{
  EXPECT_REL(mc::effective_mass(2., 3., false, false), 1.2, 1e-15);
  EXPECT_EQ(mc::effective_mass(2., 3., true, false), 3.);
  EXPECT_EQ(mc::effective_mass(2., 3., false, true), 2.);
  /* spheres: I = 2/5 m R^2, combined as I_i I_j / (I_i + I_j) */
  const double Ii = 0.4 * 2. * 1., Ij = 0.4 * 3. * 4.;
  EXPECT_REL(mb::effective_rotational_inertia(2., 1., 3., 2., false, false), Ii * Ij / (Ii + Ij), 1e-15);
  EXPECT_REL(mb::effective_rotational_inertia(2., 1., 3., 2., false, true), Ii, 1e-15);
  EXPECT_REL(mb::effective_rotational_inertia(2., 1., 3., 2., true, false), Ij, 1e-15);
}

TEST(Kinematics, RigidBodyContactVelocity)
{
  /* velocity of the contact point on each grain, v + w x (c - x), then the
   * relative one and its part across n, written from scratch */
  std::mt19937 gen(11);
  std::normal_distribution<double> g(0., 1.);
  for (int n = 0; n < 200; n++) {
    double del[3] = {g(gen), g(gen), g(gen)};
    const double r = std::sqrt(del[0] * del[0] + del[1] * del[1] + del[2] * del[2]);
    const double arm_i = 0.4 * r, arm_j = r - arm_i;
    const double vi[3] = {g(gen), g(gen), g(gen)}, vj[3] = {g(gen), g(gen), g(gen)};
    const double wi[3] = {g(gen), g(gen), g(gen)}, wj[3] = {g(gen), g(gen), g(gen)};
    const mm::ContactKinematics k = mm::contact_kinematics(del, 1. / r, vi, vj, wi, wj, arm_i, arm_j);
    const double en[3] = {del[0] / r, del[1] / r, del[2] / r};
    /* contact point c = x_i - arm_i n = x_j + arm_j n */
    const double ci[3] = {-arm_i * en[0], -arm_i * en[1], -arm_i * en[2]};
    const double cj[3] = {arm_j * en[0], arm_j * en[1], arm_j * en[2]};
    double wxi[3], wxj[3];
    cross(wi, ci, wxi);
    cross(wj, cj, wxj);
    double vc[3];
    for (int d = 0; d < 3; d++) vc[d] = (vi[d] + wxi[d]) - (vj[d] + wxj[d]);
    const double vcn = vc[0] * en[0] + vc[1] * en[1] + vc[2] * en[2];
    EXPECT_NEAR(k.vn, vcn, 1e-12);
    for (int d = 0; d < 3; d++) {
      EXPECT_NEAR(k.en[d], en[d], 1e-15);
      EXPECT_NEAR(k.vt[d], vc[d] - vcn * en[d], 1e-12);
    }
    /* relative rotation: twist along n plus bending across it */
    const mm::RelativeRotation w = mm::relative_rotation(wi, wj, k.en);
    for (int d = 0; d < 3; d++) EXPECT_NEAR(w.wb[d] + w.wn * en[d], wi[d] - wj[d], 1e-13);
    EXPECT_NEAR(meltable::dot3(w.wb, en), 0., 1e-13);
  }
}

TEST(AdvanceInPlane, IncrementThenProjection)
{
  double s[3] = {1., 2., 3.};
  const double rate[3] = {10., 0., 0.}, en[3] = {0., 0., 1.};
  mm::advance_in_plane(s, rate, 0.1, en);
  EXPECT_DOUBLE_EQ(s[0], 2.);
  EXPECT_DOUBLE_EQ(s[1], 2.);
  EXPECT_DOUBLE_EQ(s[2], 0.);
}

TEST(ContactLoad, AngularMomentumBalance)
{
  /* torque_i + torque_j + (x_i - x_j) x F = 0 when the arms meet */
  std::mt19937 gen(3);
  std::normal_distribution<double> g(0., 1.);
  for (int n = 0; n < 200; n++) {
    mc::ContactGeometry geo = mc::contact_geometry(1. + 0.2 * g(gen) * 0.1, 1.3, 0., 0., 2.2, 0.);
    const double r = geo.arm_i + geo.arm_j;
    mm::ContactKinematics k;
    double e[3] = {g(gen), g(gen), g(gen)};
    const double en = std::sqrt(meltable::dot3(e, e));
    for (int d = 0; d < 3; d++) k.en[d] = e[d] / en;
    mm::ContactLoad load = {};
    load.Fn = g(gen);
    for (int d = 0; d < 3; d++) {
      load.Ft[d] = g(gen);
      load.Mb[d] = g(gen);
    }
    double F[3], Ti[3], Tj[3], rxF[3];
    mm::contact_force_and_torques(load, k, geo, true, F, Ti, Tj);
    const double del[3] = {r * k.en[0], r * k.en[1], r * k.en[2]};
    cross(del, F, rxF);
    for (int d = 0; d < 3; d++) {
      EXPECT_NEAR(F[d], load.Fn * k.en[d] + load.Ft[d], 1e-14);
      EXPECT_NEAR(Ti[d] + Tj[d] + rxF[d], 0., 1e-12);
    }
    /* without the bond moment: the lever arms' torques only, i's of the
     * contact point's force about its centre, -(arm_i n) x F_t */
    double Fn[3], Ti0[3], Tj0[3], nxFt[3];
    mm::contact_force_and_torques(load, k, geo, false, Fn, Ti0, Tj0);
    cross(k.en, load.Ft, nxFt);
    for (int d = 0; d < 3; d++) {
      EXPECT_EQ(Fn[d], F[d]);
      EXPECT_NEAR(Ti0[d], -geo.arm_i * nxFt[d], 1e-14);
      EXPECT_NEAR(Ti0[d] + Tj0[d] + rxF[d], 0., 1e-12);
      EXPECT_NEAR(Ti[d] - Ti0[d], load.Mb[d], 1e-14);
    }
  }
}

TEST(NormalForce, HertzPlusDashpot)
{
  /* dry: F = 4/3 Y_eff sqrt(R*) delta^3/2 - gamma_n vn, gamma_n from the
   * stock Hertz form at a = sqrt(R* delta) */
  const mm::PairParams p = params();
  const mc::ContactGeometry g = mc::contact_geometry(0.5, 0.5, 0., 0., 0.99, 0.);
  mm::ContactLoad load = {};
  const double meff = 0.3, vn = -0.2;
  mm::normal_force(g, 0., false, p, meff, vn, load);
  const double a = std::sqrt(0.25 * 0.01);
  const double gamma = -2. * std::sqrt(5. / 6.) * p.beta * std::sqrt(2. * p.yeff * a * meff);
  EXPECT_REL(load.Fn, 4. / 3. * p.yeff * std::sqrt(0.25) * std::pow(0.01, 1.5) - gamma * vn, 1e-12);
  EXPECT_REL(load.power, gamma * vn * vn, 1e-12);
  /* all melt: no solid overlap, no force, no power */
  const mc::ContactGeometry m = mc::contact_geometry(0.5, 0.5, 0.01, 0.01, 0.99, 0.);
  mm::ContactLoad l2 = {};
  mm::normal_force(m, 0., false, p, meff, vn, l2);
  EXPECT_EQ(l2.Fn, 0.);
  EXPECT_EQ(l2.power, 0.);
}

TEST(TangentialForce, StickSlipAndMelt)
{
  const mm::PairParams p = params();
  const mc::ContactGeometry g = mc::contact_geometry(0.5, 0.5, 0., 0., 0.99, 0.);
  const double kt = 8. * p.geff * std::sqrt(0.25 * 0.01), dt = 1e-4, meff = 0.3;
  mm::ContactKinematics k = {{0., 0., 1.}, 0., {0., 0., 0.}};
  /* sticking, at rest: F_t = -k_t xi (no dashpot at zero speed), no power */
  double s[hs::COUNT] = {};
  s[hs::SHEAR_X] = 1e-6;
  s[hs::TANGENTIAL_STIFFNESS] = kt;
  mm::ContactLoad load = {};
  load.Fn = 100.;
  mm::tangential_force(s, g, p, meff, k, dt, true, load);
  EXPECT_REL(load.Ft[0], -kt * 1e-6, 1e-14);
  EXPECT_NEAR(load.power * dt, 0., 1e-12 * 0.5 * kt * 1e-12);   /* unchanged k_t: no stiffening heat */
  /* slipping: the force lies on the cone, |F_t| = mu F_n, and the energy the
   * cut removes from the spring is the step's slip work */
  double t[hs::COUNT] = {};
  const double xi = 2. * p.mu * 100. / kt;
  t[hs::SHEAR_Y] = xi;
  t[hs::TANGENTIAL_STIFFNESS] = kt;
  mm::ContactLoad l2 = {};
  l2.Fn = 100.;
  mm::tangential_force(t, g, p, meff, k, dt, true, l2);
  EXPECT_REL(l2.Ft[1], -p.mu * 100., 1e-14);
  const double e_before = 0.5 * kt * xi * xi, e_after = 0.5 * kt * t[hs::SHEAR_Y] * t[hs::SHEAR_Y];
  EXPECT_REL(l2.power * dt, e_before - e_after, 1e-12);
  EXPECT_REL(t[hs::SHEAR_Y], p.mu * 100. / kt, 1e-14);
  /* melt-involved: no friction, the spring cleared, its energy is heat */
  const mc::ContactGeometry m = mc::contact_geometry(0.5, 0.5, 1e-4, 0., 0.99, 0.);
  double u[hs::COUNT] = {};
  u[hs::SHEAR_X] = 1e-6;
  u[hs::TANGENTIAL_STIFFNESS] = kt;
  mm::ContactLoad l3 = {};
  l3.Fn = 100.;
  mm::tangential_force(u, m, p, meff, k, dt, true, l3);
  EXPECT_EQ(l3.Ft[0], 0.);
  EXPECT_EQ(u[hs::SHEAR_X], 0.);
  EXPECT_REL(l3.power * dt, 0.5 * kt * 1e-12, 1e-14);
}

TEST(ClosePair, SpringClearedItsEnergyReturned)
{
  /* a close pair's spring (xi = (3, -4, 12) 1e-5, |xi| = 13e-5) and k_t = 40 */
  double s[hs::COUNT] = {};
  s[hs::SHEAR_X] = 3e-5;
  s[hs::SHEAR_Y] = -4e-5;
  s[hs::SHEAR_Z] = 12e-5;
  s[hs::TANGENTIAL_STIFFNESS] = 40.;
  const double energy = mm::clear_close_pair_spring(&s[hs::SHEAR], s[hs::TANGENTIAL_STIFFNESS]);
  EXPECT_REL(energy, 0.5 * 40. * 169e-10, 1e-14);
  for (int k : {hs::SHEAR_X, hs::SHEAR_Y, hs::SHEAR_Z, hs::TANGENTIAL_STIFFNESS}) EXPECT_EQ(s[k], 0.);
  /* cleared again: nothing left */
  EXPECT_EQ(mm::clear_close_pair_spring(&s[hs::SHEAR], s[hs::TANGENTIAL_STIFFNESS]), 0.);
}

TEST(TangentialForce, StiffnessChangeIsALedgerItemNotHeat)
{
  /* a sticking contact at rest whose overlap grew since the last step: k_t
   * = 8 G_eff a_s rose from kt_prev, so the spring energy rose by 1/2 (k_t -
   * kt_prev) |xi|^2 without work.  That change is stiffness_power (negative
   * here), not heat: the heat of the step is 0 (no slip, no speed). */
  const mm::PairParams p = params();
  const mc::ContactGeometry g = mc::contact_geometry(0.5, 0.5, 0., 0., 0.99, 0.);
  const double kt = 8. * p.geff * std::sqrt(0.25 * 0.01), kt_prev = 0.9 * kt, dt = 1e-4, xi = 1e-6;
  const mm::ContactKinematics k = {{0., 0., 1.}, 0., {0., 0., 0.}};
  double s[hs::COUNT] = {};
  s[hs::SHEAR_X] = xi;
  s[hs::TANGENTIAL_STIFFNESS] = kt_prev;
  mm::ContactLoad load = {};
  load.Fn = 100.;
  mm::tangential_force(s, g, p, 0.3, k, dt, true, load);
  EXPECT_EQ(load.power, 0.);
  EXPECT_REL(load.stiffness_power * dt, -0.5 * (kt - kt_prev) * xi * xi, 1e-12);
  EXPECT_REL(s[hs::TANGENTIAL_STIFFNESS], kt, 1e-12);
}

TEST(BondSprings, StiffnessChangeIsALedgerItemNotHeat)
{
  /* a bond whose a_b grew (freezing) under a sheared spring at rest: the
   * springs' energy 1/2 K_s(a_b) |xi_b|^2 changed without work; that is
   * out.stiffness_power, and no heat */
  const mm::PairParams p = params();
  const double R = 0.5, db = 1e-3, dt = 1e-4, xi = 1e-5;
  mc::ContactGeometry g = mc::contact_geometry(R, R, 0., 0., 2. * R - db, db);
  const mm::ContactKinematics k = {{1., 0., 0.}, 0., {0., 0., 0.}};
  const double w0[3] = {0., 0., 0.};
  const double a_b = std::sqrt(0.25 * db), Ks = p.bond_shear_ratio * 1.5 * p.e_star * a_b;
  double s[hs::COUNT] = {};
  s[hs::DELTA_B] = db;
  s[hs::BOND_SHEAR_Y] = xi;
  const double e_prev = 0.5 * (0.8 * Ks) * xi * xi;   /* energy at the smaller a_b of the last step */
  s[hs::BOND_ENERGY] = e_prev;
  double power = 0.;
  const mm::BondSpringStep b = mm::bond_springs(s, g, p, k, w0, w0, dt, true, 1., true, power);
  ASSERT_TRUE(b.bonded);
  EXPECT_EQ(power, 0.);
  EXPECT_REL(b.stiffness_power * dt, e_prev - 0.5 * Ks * xi * xi, 1e-12);
}

/* Without the ledger (fix melt/layer ledger no) the stiffness-change power
 * is left at 0 and nothing else changes: springs, forces and heat the same
 * to the bit, for the Mindlin spring (sticking with a changed k_t, and
 * slipping) and a bond whose a_b changed under loaded springs. */
TEST(StiffnessLedger, OffLeavesOnlyTheLedgerItemAtZero)
{
  mm::PairParams on = params(), off = params();
  off.stiffness_ledger = false;
  const mc::ContactGeometry g = mc::contact_geometry(0.5, 0.5, 0., 0., 0.99, 0.);
  const double kt = 8. * on.geff * std::sqrt(0.25 * 0.01), dt = 1e-4;
  const mm::ContactKinematics k = {{0., 0., 1.}, -0.01, {0.02, -0.01, 0.}};
  for (double xi : {1e-6, 2. * on.mu * 100. / kt}) {   /* sticking, slipping */
    double s_on[hs::COUNT] = {}, s_off[hs::COUNT] = {};
    s_on[hs::SHEAR_X] = s_off[hs::SHEAR_X] = xi;
    s_on[hs::TANGENTIAL_STIFFNESS] = s_off[hs::TANGENTIAL_STIFFNESS] = 0.9 * kt;
    mm::ContactLoad l_on = {}, l_off = {};
    l_on.Fn = l_off.Fn = 100.;
    mm::tangential_force(s_on, g, on, 0.3, k, dt, true, l_on);
    mm::tangential_force(s_off, g, off, 0.3, k, dt, true, l_off);
    EXPECT_NE(l_on.stiffness_power, 0.);
    EXPECT_EQ(l_off.stiffness_power, 0.);
    EXPECT_EQ(l_on.power, l_off.power);
    for (int d = 0; d < 3; d++) EXPECT_EQ(l_on.Ft[d], l_off.Ft[d]);
    for (int m = 0; m < hs::COUNT; m++) EXPECT_EQ(s_on[m], s_off[m]);
  }
  const double R = 0.5, db = 1e-3, xi_b = 1e-5;
  const mm::ContactKinematics kb = {{1., 0., 0.}, 0., {0., 3e-3, -1e-3}};
  const double w_i[3] = {0.1, 0.2, -0.3}, w_j[3] = {0., -0.1, 0.05};
  double s_on[hs::COUNT] = {}, s_off[hs::COUNT] = {};
  for (double *s : {s_on, s_off}) {
    s[hs::DELTA_B] = db;
    s[hs::BOND_SHEAR_Y] = xi_b;
    s[hs::BOND_ROLL_Z] = 1e-4;
    s[hs::BOND_TWIST] = -2e-4;
    s[hs::BOND_ENERGY] = 1e-9;
  }
  mc::ContactGeometry g_on = mc::contact_geometry(R, R, 0., 0., 2. * R - db, db), g_off = g_on;
  double p_on = 0., p_off = 0.;
  const mm::BondSpringStep b_on = mm::bond_springs(s_on, g_on, on, kb, w_i, w_j, dt, true, 1., true, p_on);
  const mm::BondSpringStep b_off = mm::bond_springs(s_off, g_off, off, kb, w_i, w_j, dt, true, 1., true, p_off);
  ASSERT_TRUE(b_on.bonded);
  ASSERT_TRUE(b_off.bonded);
  EXPECT_NE(b_on.stiffness_power, 0.);
  EXPECT_EQ(b_off.stiffness_power, 0.);
  EXPECT_EQ(p_on, p_off);
  EXPECT_EQ(b_on.mode, b_off.mode);
  for (int m = 0; m < hs::COUNT; m++) EXPECT_EQ(s_on[m], s_off[m]);
}

TEST(BondSprings, TensionBreakAtTheStrength)
{
  /* a bonded pair pulled apart: no melt, delta_s = delta < delta_b, so Eq. 3
   * gives F = 3/2 E* a_b (delta_s - delta_b) < 0 and sigma = -F / A; it
   * breaks exactly when sigma >= sigma_U */
  mm::PairParams p = params();
  const double R = 0.5, db = 1e-3;
  const mm::ContactKinematics k = {{1., 0., 0.}, 0., {0., 0., 0.}};
  const double w0[3] = {0., 0., 0.};
  const double a_b = std::sqrt(0.25 * db), A = meltable::kPi * a_b * a_b;
  /* the gap where 3/2 E* a_b (db - delta) = sigma_U A */
  const double delta_break = db - p.bond_strength * A / (1.5 * p.e_star * a_b);
  for (double f : {0.999, 1.001}) {
    const double delta = db - f * (db - delta_break);
    mc::ContactGeometry g = mc::contact_geometry(R, R, 0., 0., 2. * R - delta, db);
    double s[hs::COUNT] = {};
    s[hs::DELTA_B] = db;
    double power = 0.;
    const mm::BondSpringStep b = mm::bond_springs(s, g, p, k, w0, w0, 1e-4, true, 1., true, power);
    if (f < 1.) {
      EXPECT_EQ(b.mode, mb::INTACT);
      EXPECT_TRUE(b.bonded);
      EXPECT_NEAR(s[hs::BOND_FAILURE_INDEX], f, 1e-9);
    } else {
      EXPECT_EQ(b.mode, mb::BROKEN_TENSION);
      EXPECT_FALSE(b.bonded);
      EXPECT_EQ(s[hs::DELTA_B], 0.);
      EXPECT_EQ(g.a_b, 0.);
      /* the jump of Eq. 3's energy: 3/4 E* a_b (delta_s - delta_b)^2 minus
       * the Hertz energy 2/5 E* sqrt(R*) delta_s^5/2 */
      const double ds = delta;
      const double expect = 0.75 * p.e_star * a_b * (ds - db) * (ds - db) -
                            0.4 * p.e_star * std::sqrt(0.25) * std::pow(ds, 2.5);
      EXPECT_REL(b.normal_energy, expect, 1e-9);
    }
  }
}

TEST(BondSprings, ShearSpringAndLoads)
{
  /* a bond sheared at constant speed for one step: xi_b = v dt, the shear
   * force -K_s xi_b - gamma_s v with K_s = lambda 3/2 E* a_b */
  const mm::PairParams p = params();
  const double R = 0.5, db = 1e-3, dt = 1e-4;
  mc::ContactGeometry g = mc::contact_geometry(R, R, 0., 0., 2. * R - db, db);
  const mm::ContactKinematics k = {{1., 0., 0.}, 0., {0., 0.03, 0.}};
  const double w0[3] = {0., 0., 0.};
  double s[hs::COUNT] = {};
  s[hs::DELTA_B] = db;
  double power = 0.;
  const mm::BondSpringStep b = mm::bond_springs(s, g, p, k, w0, w0, dt, true, 1., true, power);
  ASSERT_TRUE(b.bonded);
  const double a_b = std::sqrt(0.25 * db), Ks = p.bond_shear_ratio * 1.5 * p.e_star * a_b;
  EXPECT_REL(s[hs::BOND_SHEAR_Y], 0.03 * dt, 1e-14);
  EXPECT_REL(s[hs::BOND_ENERGY], 0.5 * Ks * (0.03 * dt) * (0.03 * dt), 1e-12);
  mm::PairInertia m = {1., 1., R, R, false, false, 0.5};
  mm::ContactLoad load = {};
  mm::bond_loads(s, b, p, m, k, load);
  const double gamma_s = -2. * std::sqrt(5. / 6.) * p.beta * std::sqrt(Ks * 0.5);
  EXPECT_REL(load.Ft[1], -Ks * 0.03 * dt - gamma_s * 0.03, 1e-12);
  EXPECT_REL(load.power, gamma_s * 0.0009, 1e-12);
}

TEST(MeltViscousForce, DragOnTheFullVelocity)
{
  const mm::ContactKinematics k = {{0., 1., 0.}, -0.5, {0.2, 0., -0.1}};
  mm::ContactLoad load = {};
  load.Fn = 1.;
  const double zeta = mc::melt_viscous_coefficient(0.01, 0.25, 1.);
  EXPECT_REL(zeta, 6. * meltable::kPi * 0.01 * 0.25, 1e-15);
  mm::melt_viscous_force(zeta, k, load);
  EXPECT_REL(load.Fn, 1. + zeta * 0.5, 1e-15);
  EXPECT_REL(load.Ft[0], -zeta * 0.2, 1e-15);
  EXPECT_REL(load.Ft[2], zeta * 0.1, 1e-15);
  EXPECT_REL(load.power, zeta * (0.25 + 0.04 + 0.01), 1e-14);
}

TEST(CoulombCut, LimitSlipScale)
{
  const mc::CoulombCut c = mc::coulomb_cut(3., 0.5, -4.);
  EXPECT_EQ(c.limit, 2.);
  EXPECT_TRUE(c.slipping);
  EXPECT_REL(c.scale, 2. / 3., 1e-15);
  const mc::CoulombCut d = mc::coulomb_cut(2., 0.5, 4.);
  EXPECT_FALSE(d.slipping);   /* at the limit: sticks */
  EXPECT_EQ(d.scale, 1.);
}

TEST(BrokenBond, FrozenReferenceKeepsTheForceInCompression)
{
  /* a compressed bond (delta_s > delta_b) sheared past its strength: with
   * the frozen reference the normal force is the same just before and just
   * after the break (Eq. 3 with delta_b as the reference, no jump to Hertz),
   * and no normal energy is freed; with the Hertz rule it jumps by
   * E* a_b delta_b */
  mm::PairParams p = params();
  const double R = 0.5, db = 1e-3, ds = 2e-3, dt = 1e-4;
  const mm::ContactKinematics k = {{1., 0., 0.}, 0., {0., 0., 0.}};
  const double w0[3] = {0., 0., 0.};
  for (bool frozen : {true, false}) {
    p.broken_bond_frozen = frozen;
    mc::ContactGeometry g = mc::contact_geometry(R, R, 0., 0., 2. * R - ds, db);
    const double F_bonded = mc::normal_elastic_force(p.e_star, g.reff_s, ds, db);
    double s[hs::COUNT] = {};
    s[hs::DELTA_B] = db;
    s[hs::BOND_SHEAR_Y] = 1.;   /* far beyond the strength */
    double power = 0.;
    const mm::BondSpringStep b = mm::bond_springs(s, g, p, k, w0, w0, dt, true, 1., true, power);
    ASSERT_EQ(b.mode, mb::BROKEN_SHEAR);
    mm::ContactLoad load = {};
    mm::normal_force(g, s[hs::DELTA_B], b.bonded, p, 1., 0., load);
    if (frozen) {
      EXPECT_EQ(s[hs::DELTA_B], -db);
      EXPECT_REL(load.Fn, F_bonded, 1e-12);
      EXPECT_NEAR(b.released_heat, 0., 1e-18);
      EXPECT_EQ(b.normal_energy, 0.);
    } else {
      EXPECT_EQ(s[hs::DELTA_B], 0.);
      const double hertz = mc::normal_elastic_force(p.e_star, g.reff_s, ds, 0.);
      EXPECT_REL(load.Fn, hertz, 1e-12);
      EXPECT_REL(hertz - F_bonded, p.e_star * std::sqrt(0.25 * db) * db, 1e-12);
      EXPECT_LT(b.normal_energy, 0.);   /* the jump injects energy (a ledger item) */
    }
  }
}

TEST(BrokenBond, FrozenReferenceInTensionFreesTheBondEnergyAsHeat)
{
  /* a bond pulled past its strength (delta_s < delta_b): the frozen rule
   * leaves the reference at delta_s (no force), and the tension energy
   * 3/4 E* a_b (delta_s - delta_b)^2 becomes heat */
  mm::PairParams p = params();
  p.broken_bond_frozen = true;
  p.bond_springs = false;
  const double R = 0.5, db = 1e-3, dt = 1e-4;
  const double a_b = std::sqrt(0.25 * db), A = meltable::kPi * a_b * a_b;
  const double ds = db - 1.01 * p.bond_strength * A / (1.5 * p.e_star * a_b);
  mc::ContactGeometry g = mc::contact_geometry(R, R, 0., 0., 2. * R - ds, db);
  double s[hs::COUNT] = {};
  s[hs::DELTA_B] = db;
  const mm::ContactKinematics k = {{1., 0., 0.}, 0., {0., 0., 0.}};
  const double w0[3] = {0., 0., 0.};
  double power = 0.;
  const mm::BondSpringStep b = mm::bond_springs(s, g, p, k, w0, w0, dt, true, 1., true, power);
  ASSERT_EQ(b.mode, mb::BROKEN_TENSION);
  EXPECT_EQ(s[hs::DELTA_B], -g.delta_s);
  EXPECT_REL(b.released_heat, 0.75 * p.e_star * a_b * (ds - db) * (ds - db), 1e-6);
  EXPECT_REL(power * dt, b.released_heat, 1e-12);
  mm::ContactLoad load = {};
  mm::normal_force(g, s[hs::DELTA_B], b.bonded, p, 1., 0., load);
  EXPECT_EQ(load.Fn, 0.);
  /* opened further at zero force: the reference follows the solid overlap down */
  mc::ContactGeometry h = mc::contact_geometry(R, R, 0., 0., 2. * R - 0.5 * ds, 0.);
  double p2 = 0.;
  mm::bond_springs(s, h, p, k, w0, w0, dt, true, 1., false, p2);
  EXPECT_EQ(s[hs::DELTA_B], -h.delta_s);
  EXPECT_EQ(p2, 0.);
  /* reloaded: Hertz about the reference, E* (a_s delta_s - a_r r) */
  mc::ContactGeometry c = mc::contact_geometry(R, R, 0., 0., 2. * R - 2. * ds, 0.);
  mm::ContactLoad l3 = {};
  mm::normal_force(c, s[hs::DELTA_B], false, p, 1., 0., l3);
  const double r = -s[hs::DELTA_B];
  EXPECT_REL(l3.Fn, p.e_star * std::sqrt(0.25) * (std::pow(2. * ds, 1.5) - std::pow(r, 1.5)), 1e-9);
}

/* 6. melt_shell_force: on a pair whose shells overlap and whose cores do not
 * it adds E_m sqrt(R* delta) delta and the dashpot -gamma v_n, gamma =
 * -2 sqrt(5/6) beta sqrt(3/2 E_m a m_eff) written out, with the dashpot's
 * power; once the cores touch it adds nothing. */
TEST(MeltShellForce, WhileTheShellsHoldTheCoresApart)
{
  mm::PairParams p = params();
  p.melt_modulus = 80.;
  const double R = 0.5, D = 0.03, meff = 0.2, vn = -0.4;
  const mc::ContactGeometry apart = mc::contact_geometry(R, R, D, D, 2 * R - 0.05, 0.);   /* delta 0.05 < 0.06 */
  mm::ContactLoad load = {};
  mm::melt_shell_force(apart, p, meff, vn, load);
  const double a = std::sqrt(0.25 * 0.05);
  const double gamma = -2. * std::sqrt(5. / 6.) * p.beta * std::sqrt(1.5 * 80. * a * meff);
  EXPECT_REL(load.Fn, 80. * a * 0.05 - gamma * vn, 1e-13);
  EXPECT_REL(load.power, gamma * vn * vn, 1e-13);
  EXPECT_GT(gamma, 0.);
  const mc::ContactGeometry touching = mc::contact_geometry(R, R, D, D, 2 * R - 0.07, 0.);   /* delta_s 0.01 */
  mm::ContactLoad none = {};
  mm::melt_shell_force(touching, p, meff, vn, none);
  EXPECT_EQ(none.Fn, 0.);
  EXPECT_EQ(none.power, 0.);
}
