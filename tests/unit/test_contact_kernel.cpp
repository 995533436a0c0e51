/* Unit tests of src_meltable/meltable_contact_kernel.h against closed forms.
 * Equations: docs/model.md sections 2-3 (Gan, Rognon & Einav 2012)
 * and the stock LIGGGHTS Hertz model (normal_model_hertz.h,
 * tangential_model_history.h, global_properties.cpp), written out here. */
#include <gtest/gtest.h>

#include "test_helpers.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "meltable_bond_kernel.h"
#include "meltable_contact_kernel.h"
#include "meltable_heat_kernel.h"

namespace mc = meltable::contact;
namespace mb = meltable::bond;
namespace mh = meltable::heat;

using meltable_test::kPiT;
using meltable_test::eq3_force;

namespace {

/* |actual - expected| <= rtol |expected| */
/* LIGGGHTS global_properties.cpp, written out. */
double liggghts_yeff(double Ei, double ni, double Ej, double nj)
{
  return 1. / ((1. - std::pow(ni, 2.)) / Ei + (1. - std::pow(nj, 2.)) / Ej);
}


/* Two grains colliding head-on (1D), RK4; contact force F = k(d) d + g(d) d',
 * overlap d = (x1 - x2) grows while they approach.  Returns the restitution
 * -(v1-v2)_out/(v1-v2)_in at d = 0 (last sub-step found by bisection)
 * and the relative momentum drift. */
struct Collision { double e; double momentum_drift; };

template <class Force>
Collision collide(double m1, double m2, double vrel0, double tc, Force force)
{
  double x[4] = {0., vrel0 * m2 / (m1 + m2), 0., -vrel0 * m1 / (m1 + m2)}; /* x1 v1 x2 v2 */
  const double p0 = m1 * x[1] + m2 * x[3];
  auto rhs = [&](const double *s, double *ds) {
    const double d = s[0] - s[2], dd = s[1] - s[3];
    const double F = force(d, dd); /* in contact for the whole run */
    ds[0] = s[1]; ds[1] = -F / m1; ds[2] = s[3]; ds[3] = F / m2;
  };
  auto rk4 = [&](const double *s, double h, double *out) {
    double k1[4], k2[4], k3[4], k4[4], t[4];
    rhs(s, k1);
    for (int i = 0; i < 4; ++i) t[i] = s[i] + 0.5 * h * k1[i];
    rhs(t, k2);
    for (int i = 0; i < 4; ++i) t[i] = s[i] + 0.5 * h * k2[i];
    rhs(t, k3);
    for (int i = 0; i < 4; ++i) t[i] = s[i] + h * k3[i];
    rhs(t, k4);
    for (int i = 0; i < 4; ++i) out[i] = s[i] + h / 6. * (k1[i] + 2. * k2[i] + 2. * k3[i] + k4[i]);
  };
  const double dt = tc / 100000.;
  for (int step = 0; step < 10000000; ++step) {
    double n[4];
    rk4(x, dt, n);
    if (step > 0 && n[0] - n[2] <= 0.) {
      /* bisect the sub-step that brings the overlap back to 0 */
      double lo = 0., hi = dt;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        rk4(x, mid, n);
        (n[0] - n[2] > 0. ? lo : hi) = mid;
      }
      rk4(x, hi, n);
      return {-(n[1] - n[3]) / vrel0, std::fabs(m1 * n[1] + m2 * n[3] - p0) / std::fabs(m1 * vrel0)};
    }
    for (int i = 0; i < 4; ++i) x[i] = n[i];
  }
  return {NAN, NAN};
}

}  // namespace

/* ---- Eq. 4 and LIGGGHTS material mixing ----------------------------------- */

TEST(Materials, YeffEqualMaterials)
{
  /* same material: Y_eff = E / (2 (1 - nu^2)) */
  EXPECT_REL(mc::hertz_yeff(7e7, 0.3, 7e7, 0.3), 7e7 / (2. * 0.91), 1e-14);
  EXPECT_REL(mc::hertz_yeff(1., 0., 1., 0.), 0.5, 1e-15);
}

TEST(Materials, YeffDifferentMaterials)
{
  /* 1/((1-0.09)/7e7 + (1-0.0625)/2e8) = 1/(1.3e-8 + 4.6875e-9) = 1/1.76875e-8 */
  EXPECT_REL(mc::hertz_yeff(7e7, 0.3, 2e8, 0.25), 1. / 1.76875e-8, 1e-14);
  EXPECT_REL(mc::hertz_yeff(2e8, 0.25, 7e7, 0.3), 1. / 1.76875e-8, 1e-14);
  /* bitwise the LIGGGHTS expression (pow(nu,2.)) */
  EXPECT_EQ(mc::hertz_yeff(7e7, 0.3, 2e8, 0.25), liggghts_yeff(7e7, 0.3, 2e8, 0.25));
  EXPECT_EQ(mc::hertz_yeff(5e6, 0.45, 1e9, 0.2), liggghts_yeff(5e6, 0.45, 1e9, 0.2));
}

TEST(Materials, EffectiveModulusEq4)
{
  /* Eq. 4: E* = 4/3 [ (1-nu_i^2)/E_i + (1-nu_j^2)/E_j ]^-1 */
  EXPECT_REL(mc::effective_modulus(7e7, 0.3, 7e7, 0.3), 4. / 3. * 7e7 / 1.82, 1e-14);
  EXPECT_REL(mc::effective_modulus(7e7, 0.3, 2e8, 0.25), 4. / 3. / 1.76875e-8, 1e-14);
  EXPECT_REL(mc::effective_modulus(1., 0., 1., 0.), 2. / 3., 1e-15);
  EXPECT_REL(mc::effective_modulus_from_yeff(3.), 4., 1e-15);
  /* same bits as LIGGGHTS's kn prefactor 4./3.*Yeff */
  const double y = liggghts_yeff(7e7, 0.3, 2e8, 0.25);
  EXPECT_EQ(mc::effective_modulus(7e7, 0.3, 2e8, 0.25), 4. / 3. * y);
}

TEST(Materials, Geff)
{
  /* G_eff = [2(2-nu_i)(1+nu_i)/E_i + 2(2-nu_j)(1+nu_j)/E_j]^-1;
   * same material nu = 0.3: E / (4 * 1.7 * 1.3) = E / 8.84 */
  EXPECT_REL(meltable_test::hertz_geff(7e7, 0.3, 7e7, 0.3), 7e7 / 8.84, 1e-14);
  EXPECT_REL(meltable_test::hertz_geff(1., 0., 1., 0.), 0.125, 1e-15);
  /* 2*1.7*1.3/7e7 + 2*1.75*1.25/2e8 = 4.42/7e7 + 4.375/2e8 */
  EXPECT_REL(meltable_test::hertz_geff(7e7, 0.3, 2e8, 0.25), 1. / (4.42 / 7e7 + 4.375 / 2e8), 1e-14);
}

TEST(Materials, RestitutionBeta)
{
  /* beta = ln e / sqrt(ln^2 e + pi^2) */
  EXPECT_EQ(meltable_test::restitution_beta(1.), 0.);
  /* e = exp(-pi): beta = -1/sqrt(2) */
  EXPECT_REL(meltable_test::restitution_beta(std::exp(-kPiT)), -0.70710678118654752, 1e-14);
  /* e = 0.5: ln 0.5 = -0.6931471805599453, sqrt(0.480453 + 9.869604) */
  EXPECT_REL(meltable_test::restitution_beta(0.5), -0.6931471805599453 / 3.2171505117118095, 1e-14);
  EXPECT_NEAR(meltable_test::restitution_beta(0.5), -0.215454, 1e-6);
  /* e -> 0: beta -> -1 from above (1 + beta ~ pi^2 / (2 ln^2 e)) */
  const double b = meltable_test::restitution_beta(1e-300);
  EXPECT_GT(b, -1.);
  EXPECT_NEAR(b, -1., 2e-5);
  EXPECT_LT(meltable_test::restitution_beta(0.1), meltable_test::restitution_beta(0.9));
  EXPECT_LT(meltable_test::restitution_beta(0.9), 0.);
}

TEST(Materials, HarmonicMean)
{
  EXPECT_REL(mc::harmonic_mean(2., 2.), 2., 1e-15);
  EXPECT_REL(mc::harmonic_mean(1., 3.), 1.5, 1e-15);
  EXPECT_REL(mc::harmonic_mean(3., 1.), 1.5, 1e-15);
  EXPECT_EQ(mc::harmonic_mean(0., 5.), 0.);
  EXPECT_EQ(mc::harmonic_mean(0., 0.), 0.);
}

TEST(Materials, EffectiveRadius)
{
  EXPECT_REL(mc::effective_radius(1., 1.), 0.5, 1e-15);
  EXPECT_REL(mc::effective_radius(1., 3.), 0.75, 1e-15);
  EXPECT_REL(mc::effective_radius(3., 1.), 0.75, 1e-15);
  EXPECT_REL(mc::effective_radius(1e-3, 2e-3), 2e-3 / 3., 1e-14);
  /* a fully molten grain has no solid core */
  EXPECT_EQ(mc::effective_radius(0., 2.), 0.);
  EXPECT_EQ(mc::effective_radius(2., 0.), 0.);
  EXPECT_EQ(mc::effective_radius(0., 0.), 0.);
}

/* ---- section 2 geometry -------------------------------------------------- */

TEST(Geometry, DryContact)
{
  /* R = 1, 3; r = 3.9375: delta = 1/16, R* = 3/4, a = sqrt(3/64) */
  const mc::Geometry g = mc::contact_geometry(1., 3., 0., 0., 3.9375, 0.);
  EXPECT_EQ(g.delta, 0.0625);
  EXPECT_EQ(g.delta_s, 0.0625);
  EXPECT_REL(g.reff, 0.75, 1e-15);
  EXPECT_REL(g.reff_s, 0.75, 1e-15);
  EXPECT_REL(g.a, 0.21650635094610965, 1e-14);
  EXPECT_REL(g.a_s, 0.21650635094610965, 1e-14);
  EXPECT_EQ(g.a_b, 0.);
  EXPECT_FALSE(g.melt_involved);
}

TEST(Geometry, MeltOnOneGrain)
{
  /* D_i = 1/64: delta_s = 3/64, R_s,i = 63/64, R*_s = (63/64*3)/(255/64) = 63/85 */
  const mc::Geometry g = mc::contact_geometry(1., 3., 0.015625, 0., 3.9375, 0.);
  EXPECT_EQ(g.delta, 0.0625);
  EXPECT_REL(g.delta_s, 0.046875, 1e-15);
  EXPECT_REL(g.reff, 0.75, 1e-15);
  EXPECT_REL(g.reff_s, 63. / 85., 1e-15);
  EXPECT_REL(g.a, std::sqrt(0.75 * 0.0625), 1e-15);
  EXPECT_REL(g.a_s, std::sqrt(63. / 85. * 0.046875), 1e-15);
  EXPECT_EQ(g.a_b, 0.);
  EXPECT_TRUE(g.melt_involved);
  /* same with the melt on j instead: R_s,j = 3 - 1/64 = 191/64, R*_s = 191/255 */
  const mc::Geometry h = mc::contact_geometry(1., 3., 0., 0.015625, 3.9375, 0.);
  EXPECT_REL(h.delta_s, 0.046875, 1e-15);
  EXPECT_REL(h.reff_s, 191. / 255., 1e-15);
  EXPECT_TRUE(h.melt_involved);
}

TEST(Geometry, NegativeSolidOverlap)
{
  /* melt layers thicker than the overlap: delta_s = 1/16 - 2/32 - 1/32 < 0 */
  const mc::Geometry g = mc::contact_geometry(1., 3., 0.0625, 0.03125, 3.9375, 0.);
  EXPECT_EQ(g.delta, 0.0625);
  EXPECT_REL(g.delta_s, -0.03125, 1e-15);
  EXPECT_EQ(g.a_s, 0.);
  EXPECT_REL(g.a, std::sqrt(0.75 * 0.0625), 1e-15);
  EXPECT_EQ(g.a_b, 0.);
  EXPECT_TRUE(g.melt_involved);
  /* separated: delta < 0, no contact radius */
  const mc::Geometry s = mc::contact_geometry(1., 3., 0., 0., 4.5, 0.);
  EXPECT_EQ(s.delta, -0.5);
  EXPECT_EQ(s.a, 0.);
  EXPECT_EQ(s.a_s, 0.);
}

TEST(Geometry, Bonded)
{
  /* R = 2, 2 (R* = 1), D = 1/64 each, r = 3.875: delta = 1/8, delta_s = 3/32,
   * R_s = 127/64 each, R*_s = 127/128, delta_b = 1/32, a_b = sqrt(127/4096) */
  const mc::Geometry g = mc::contact_geometry(2., 2., 0.015625, 0.015625, 3.875, 0.03125);
  EXPECT_EQ(g.delta, 0.125);
  EXPECT_REL(g.delta_s, 0.09375, 1e-15);
  EXPECT_REL(g.reff, 1., 1e-15);
  EXPECT_REL(g.reff_s, 127. / 128., 1e-15);
  EXPECT_REL(g.a, std::sqrt(0.125), 1e-15);
  EXPECT_REL(g.a_s, std::sqrt(127. / 128. * 0.09375), 1e-15);
  EXPECT_REL(g.a_b, std::sqrt(127. / 4096.), 1e-15);
  EXPECT_TRUE(g.melt_involved);
  /* a bond that survives with the cores pulled apart (delta_s < 0) */
  const mc::Geometry t = mc::contact_geometry(1., 1., 0., 0., 2.25, 0.01);
  EXPECT_EQ(t.delta_s, -0.25);
  EXPECT_EQ(t.a_s, 0.);
  EXPECT_REL(t.a_b, std::sqrt(0.5 * 0.01), 1e-15);
  EXPECT_FALSE(t.melt_involved);
}

TEST(Geometry, CoreRadiusWhereItMatters)
{
  /* R = 1, 1, D = 1/8 each (cores 7/8: R*_s = 7/16), r = 1.875: delta =
   * 1/8, delta_s = -1/8 (only the melt layers touch) */
  const double core_reff = 7. / 16.;
  /* bond state with the cores apart: a bond (delta_b > 0) and a broken
   * bond's reference (delta_b < 0) both read R*_s */
  const mc::Geometry b = mc::contact_geometry(1., 1., 0.125, 0.125, 1.875, 0.03125);
  EXPECT_EQ(b.reff_s, mc::effective_radius(0.875, 0.875));
  EXPECT_REL(b.reff_s, core_reff, 1e-15);
  EXPECT_REL(b.a_b, std::sqrt(core_reff * 0.03125), 1e-15);
  EXPECT_TRUE(b.cores_matter);
  const mc::Geometry f = mc::contact_geometry(1., 1., 0.125, 0.125, 1.875, -0.03125);
  EXPECT_EQ(f.reff_s, mc::effective_radius(0.875, 0.875));
  EXPECT_TRUE(f.cores_matter);
  /* no bond state, cores apart: R*_s left 0, and nothing that depends on it
   * changes (force, energy and radii as with the true R*_s) */
  const mc::Geometry m = mc::contact_geometry(1., 1., 0.125, 0.125, 1.875, 0.);
  EXPECT_EQ(m.reff_s, 0.);
  EXPECT_FALSE(m.cores_matter);
  EXPECT_EQ(m.a_s, 0.);
  EXPECT_EQ(m.a_b, 0.);
  EXPECT_REL(m.a, std::sqrt(0.5 * 0.125), 1e-15);
  EXPECT_EQ(mc::normal_elastic_force_radii(1., m.a_s, m.a_b, m.delta_s, 0.),
            mc::normal_elastic_force(1., core_reff, m.delta_s, 0.));
  EXPECT_EQ(mc::contact_elastic_energy(1., m.reff_s, m.delta_s, 0.),
            mc::contact_elastic_energy(1., core_reff, m.delta_s, 0.));
  /* the cores overlap (r = 1.7: delta_s = 0.05): R*_s taken */
  const mc::Geometry o = mc::contact_geometry(1., 1., 0.125, 0.125, 1.7, 0.);
  EXPECT_EQ(o.reff_s, mc::effective_radius(0.875, 0.875));
  EXPECT_TRUE(o.cores_matter);
  EXPECT_REL(o.a_s, std::sqrt(core_reff * 0.05), 1e-14);
}

/* ---- Eq. 3 normal elastic force ------------------------------------------ */

TEST(NormalForce, HertzBitwiseWithoutMeltOrBond)
{
  /* LIGGGHTS: sqrtval = sqrt(reff*deltan); kn = 4./3.*Yeff*sqrtval; F = kn*deltan */
  const double E[] = {5e6, 7e7, 1e9};
  const double nu[] = {0.2, 0.3, 0.45};
  const double R[] = {1e-3, 2.5e-3, 0.7};
  for (double Ei : E)
    for (double ni : nu)
      for (double Ri : R)
        for (double Rj : R)
          for (double frac : {1e-6, 3.3e-4, 0.01, 0.07}) {
            const double Ej = 2e8, nj = 0.25;
            const double yeff = liggghts_yeff(Ei, ni, Ej, nj);
            const double radsum = Ri + Rj;
            const double r = radsum * (1. - frac);
            const double deltan = radsum - r;
            const double reff = Ri * Rj / (Ri + Rj);
            const double sqrtval = std::sqrt(reff * deltan);
            const double kn = 4. / 3. * yeff * sqrtval;
            const double F_liggghts = kn * deltan;
            /* through the geometry, as the pair style would do it */
            const mc::Geometry g = mc::contact_geometry(Ri, Rj, 0., 0., r, 0.);
            const double es = mc::effective_modulus(Ei, ni, Ej, nj);
            EXPECT_EQ(mc::normal_elastic_force(es, g.reff_s, g.delta_s, 0.), F_liggghts);
            EXPECT_EQ(mc::normal_elastic_force(4. / 3. * yeff, reff, deltan, 0.),
                      (4. / 3. * yeff * std::sqrt(reff * deltan)) * deltan);
            /* and the Hertz law 4/3 Y sqrt(R) delta^3/2 */
            EXPECT_REL(F_liggghts, 4. / 3. * yeff * std::sqrt(reff) * std::pow(deltan, 1.5), 1e-13);
          }
}

TEST(NormalForce, BondedClosedForms)
{
  /* E* = 2, R*_s = 1/2, delta_b = 0.02: a_b = 0.1 */
  /* upper: 2 (sqrt(0.025) 0.05 - 0.1 * 0.02) */
  EXPECT_REL(mc::normal_elastic_force(2., 0.5, 0.05, 0.02), 0.011811388300841898, 1e-14);
  /* lower: 3/2 * 2 * 0.1 * (0.01 - 0.02) */
  EXPECT_REL(mc::normal_elastic_force(2., 0.5, 0.01, 0.02), -0.003, 1e-14);
  /* unbonded Hertz: 2 * sqrt(0.5 * 0.05) * 0.05 */
  EXPECT_REL(mc::normal_elastic_force(2., 0.5, 0.05, 0.), 0.015811388300841898, 1e-14);
  /* sweep against Eq. 3 written out */
  for (double db : {1e-4, 0.02, 0.3})
    for (double ds : {-0.5, -0.01, 0., 0.5e-4, 0.015, 0.025, 0.2, 0.31, 0.9})
      EXPECT_REL(mc::normal_elastic_force(3.7, 0.8, ds, db), eq3_force(3.7, 0.8, ds, db), 1e-12)
          << "ds=" << ds << " db=" << db;
}

TEST(NormalForce, ContinuousAtBond)
{
  const double es = 2., rs = 0.5, db = 0.02, ab = 0.1;
  EXPECT_EQ(mc::normal_elastic_force(es, rs, db, db), 0.);
  for (double eps : {1e-9, 1e-7}) {
    const double up = mc::normal_elastic_force(es, rs, db * (1. + eps), db);
    const double dn = mc::normal_elastic_force(es, rs, db * (1. - eps), db);
    /* both limits -> 0, slope 3/2 E* a_b on either side */
    EXPECT_GT(up, 0.);
    EXPECT_LT(dn, 0.);
    EXPECT_REL(up, 1.5 * es * ab * db * eps, 1e-4);
    EXPECT_REL(dn, -1.5 * es * ab * db * eps, 1e-4);
  }
}

TEST(NormalForce, DerivativeContinuousAtBond)
{
  /* one-sided differences at delta_s = delta_b -> 3/2 E* a_b from both sides */
  const double es = 2., rs = 0.5, db = 0.02, ab = 0.1;
  const double k = 1.5 * es * ab;
  const double h = db * 1e-6;
  const double F0 = mc::normal_elastic_force(es, rs, db, db);
  const double right = (mc::normal_elastic_force(es, rs, db + h, db) - F0) / h;
  const double left = (F0 - mc::normal_elastic_force(es, rs, db - h, db)) / h;
  EXPECT_REL(right, k, 1e-5);
  EXPECT_REL(left, k, 1e-5);
  EXPECT_REL(mb::stiffness(es, ab, 1.).normal, k, 1e-14);
}

TEST(NormalForce, TensionOnBondedBranch)
{
  /* delta_s < delta_b pulls the grains together (F < 0), also at delta_s < 0 */
  const double es = 2., rs = 0.5, db = 0.02;
  EXPECT_LT(mc::normal_elastic_force(es, rs, 0.019, db), 0.);
  EXPECT_LT(mc::normal_elastic_force(es, rs, 0., db), 0.);
  /* 3/2 * 2 * 0.1 * (0 - 0.02) and (-0.01 - 0.02) */
  EXPECT_REL(mc::normal_elastic_force(es, rs, 0., db), -0.006, 1e-14);
  EXPECT_REL(mc::normal_elastic_force(es, rs, -0.01, db), -0.009, 1e-14);
  /* linear in delta_s below the bond */
  EXPECT_REL(mc::normal_elastic_force(es, rs, -0.04, db), 3. * mc::normal_elastic_force(es, rs, 0., db),
             1e-14);
}

TEST(NormalForce, NoForceWithoutSolidOverlapOrBond)
{
  EXPECT_EQ(mc::normal_elastic_force(2., 0.5, 0., 0.), 0.);
  EXPECT_EQ(mc::normal_elastic_force(2., 0.5, -1e-3, 0.), 0.);
  EXPECT_EQ(mc::normal_elastic_force(2., 0.5, -10., 0.), 0.);
  EXPECT_GT(mc::normal_elastic_force(2., 0.5, 1e-12, 0.), 0.);
}

/* ---- stiffness dF/d delta_s ---------------------------------------------- */

/* The slope of Eq. 3 the styles use is the bonded branch's 3/2 E* a_b (the
 * bond's normal stiffness, meltable_bond_kernel.h); above the bond the
 * slope is Hertz's 3/2 E* a_s (written out here).  Both against central
 * finite differences of the force. */
TEST(NormalStiffness, MatchesFiniteDifferences)
{
  const double es = 3.7, rs = 0.8;
  struct C { double ds, db; };
  const C cases[] = {{0.05, 0.}, {0.3, 0.}, {0.05, 0.02}, {0.9, 0.3},
                     {0.01, 0.02}, {-0.01, 0.02}, {-0.5, 0.3}, {0.1, 0.3}};
  for (const C &c : cases) {
    const double h = 1e-6 * std::max(std::fabs(c.ds), 1e-2);
    const double fd = (mc::normal_elastic_force(es, rs, c.ds + h, c.db) -
                       mc::normal_elastic_force(es, rs, c.ds - h, c.db)) / (2. * h);
    const double k = (c.db > 0. && c.ds <= c.db) ? mb::stiffness(es, std::sqrt(rs * c.db), 1.).normal
                                                 : 1.5 * es * std::sqrt(rs * c.ds);
    EXPECT_REL(k, fd, 1e-7) << "ds=" << c.ds << " db=" << c.db;
  }
  /* closed form below the bond: 3/2 E* a_b */
  EXPECT_REL(mb::stiffness(2., std::sqrt(0.5 * 0.02), 1.).normal, 0.3, 1e-14);
}

/* ---- elastic energy -------------------------------------------------------- */

TEST(NormalEnergy, DerivativeIsForce)
{
  const double es = 3.7, rs = 0.8;
  struct C { double ds, db; };
  const C cases[] = {{0.05, 0.}, {0.3, 0.}, {0.05, 0.02}, {0.9, 0.3},
                     {0.01, 0.02}, {-0.01, 0.02}, {-0.5, 0.3}, {0.1, 0.3}};
  for (const C &c : cases) {
    const double h = 1e-6 * std::max(std::fabs(c.ds), 1e-2);
    const double fd = (mc::normal_elastic_energy(es, rs, c.ds + h, c.db) -
                       mc::normal_elastic_energy(es, rs, c.ds - h, c.db)) / (2. * h);
    EXPECT_REL(fd, eq3_force(es, rs, c.ds, c.db), 1e-6) << "ds=" << c.ds << " db=" << c.db;
  }
}

TEST(NormalEnergy, IntegralOfForce)
{
  /* U(ds) = int_{db}^{ds} F dx, Simpson on Eq. 3 written out */
  const double es = 3.7, rs = 0.8;
  for (double db : {0., 0.02, 0.3})
    for (double ds : {-0.2, 0.01, 0.15, 0.6}) {
      const double lo = db, hi = ds;
      if (db == 0. && ds <= 0.) continue;
      const int n = 20000;
      const double h = (hi - lo) / n;
      double s = eq3_force(es, rs, lo, db) + eq3_force(es, rs, hi, db);
      for (int i = 1; i < n; ++i) s += (i % 2 ? 4. : 2.) * eq3_force(es, rs, lo + i * h, db);
      EXPECT_REL(mc::normal_elastic_energy(es, rs, ds, db), s * h / 3., 1e-9)
          << "ds=" << ds << " db=" << db;
      EXPECT_GT(mc::normal_elastic_energy(es, rs, ds, db), 0.);
    }
}

/* From the cores' radii: the energy of contact_elastic_energy at R*_s =
 * R_i R_j / (R_i + R_j), to the bit, on every branch (bonded, no bond, a
 * broken bond's frozen reference; apart and overlapping); Hertz's closed
 * form without bond. */
TEST(NormalEnergy, FromCoreRadii)
{
  const double es = 3.7, ci = 0.9, cj = 0.6, rs = ci * cj / (ci + cj);
  for (double db : {-0.2, -0.02, 0., 0.02, 0.3})
    for (double ds : {-0.5, -0.2, -0.02, -0.01, 0., 0.01, 0.02, 0.15, 0.3, 0.6}) {
      EXPECT_EQ(mc::contact_elastic_energy_of_cores(es, ci, cj, ds, db), mc::contact_elastic_energy(es, rs, ds, db))
          << "ds=" << ds << " db=" << db;
    }
  EXPECT_REL(mc::contact_elastic_energy_of_cores(es, ci, cj, 0.05, 0.), 0.4 * es * std::sqrt(rs) * std::pow(0.05, 2.5),
             1e-14);
  EXPECT_EQ(mc::contact_elastic_energy_of_cores(es, ci, cj, -0.05, 0.), 0.);
  EXPECT_GT(mc::contact_elastic_energy_of_cores(es, ci, cj, -0.05, 0.02), 0.);   /* a bond in tension */
}

TEST(NormalEnergy, ZeroAtBondAndHertzClosedForm)
{
  EXPECT_NEAR(mc::normal_elastic_energy(2., 0.5, 0.02, 0.02), 0., 1e-18);
  EXPECT_NEAR(mc::normal_elastic_energy(3.7, 0.8, 0.3, 0.3), 0., 1e-16);
  /* no bond: 2/5 E* sqrt(R) delta^5/2; 0.4 * 2 * sqrt(0.5) * 0.05^2.5 */
  EXPECT_REL(mc::normal_elastic_energy(2., 0.5, 0.05, 0.), 0.4 * 2. * std::sqrt(0.5) * std::pow(0.05, 2.5),
             1e-14);
  EXPECT_REL(mc::normal_elastic_energy(2., 0.5, 0.05, 0.), 3.1622776601683795e-4, 1e-14);
  EXPECT_EQ(mc::normal_elastic_energy(2., 0.5, 0., 0.), 0.);
  EXPECT_EQ(mc::normal_elastic_energy(2., 0.5, -0.1, 0.), 0.);
  /* bonded branch: 3/4 E* a_b (ds - db)^2 = 0.75 * 2 * 0.1 * 0.03^2 */
  EXPECT_REL(mc::normal_elastic_energy(2., 0.5, -0.01, 0.02), 1.35e-4, 1e-13);
}

/* Without bond (delta_b <= 0) the energy is the general expression at
 * db = 0, to the bit (the branch that leaves out the terms in db). */
TEST(NormalEnergy, UnbondedBranchIsTheGeneralExpressionAtZero)
{
  const double es = 3.7, rs = 0.8;
  for (double db : {0., -0., -0.02})
    for (double ds : {1e-9, 0.01, 0.15, 0.6}) {
      const double z = 0., rz = std::sqrt(z), rds = std::sqrt(ds);
      const double general = es * std::sqrt(rs) * (0.4 * (ds * ds * rds - z * z * rz) - z * rz * (ds - z));
      EXPECT_EQ(mc::normal_elastic_energy(es, rs, ds, db), general) << "ds=" << ds << " db=" << db;
    }
}

/* ---- a melt change at a contact (fix melt/layer's pass of Eq. 5) ---------- */

/* melt_change_is_inert_without_bond: where it holds, Eq. 5 forms no bond
 * from delta_b = 0 (melting or freezing) and the cores' energy is 0 before
 * and after; where it does not, the energy before or after is not 0. */
TEST(MeltChange, InertWithoutBondExactlyWhereNothingChanges)
{
  const double es = 3.7, ci = 0.9, cj = 0.6;
  for (double before : {-0.3, -1e-9, -0., 0., 1e-9, 0.2})
    for (double after : {-0.3, -1e-9, -0., 0., 1e-9, 0.2}) {
      const double u_before = mc::contact_elastic_energy_of_cores(es, ci, cj, before, 0.);
      const double u_after = mc::contact_elastic_energy_of_cores(es, ci, cj, after, 0.);
      if (mh::melt_change_is_inert_without_bond(before, after)) {
        for (double dD : {-1e-3, 1e-3}) EXPECT_EQ(mh::bond_overlap_update(0., dD, dD, after), 0.);
        EXPECT_EQ(u_before, 0.);
        EXPECT_EQ(u_after, 0.);
      } else {
        EXPECT_TRUE(u_before > 0. || u_after > 0.) << "before=" << before << " after=" << after;
      }
    }
  /* freezing into solid overlap forms a bond: not inert */
  EXPECT_GT(mh::bond_overlap_update(0., -1e-3, -1e-3, 1e-9), 0.);
  EXPECT_FALSE(mh::melt_change_is_inert_without_bond(-1e-3, 1e-9));
}

/* The energy a melt change frees: Hertz's 2/5 E* sqrt(R*_s) delta_s^5/2 of
 * the cores before (D - dD) minus after (D), written out with pow; with a
 * bond, Eq. 3's energy of each state (normal_elastic_energy's closed form,
 * E* sqrt(R*_s) [2/5 (ds^5/2 - db^5/2) - db^3/2 (ds - db)]). */
TEST(MeltChange, ElasticReleaseClosedForm)
{
  const double es = 3.7, Ri = 1., Rj = 0.8, Di = 0.05, Dj = 0.02, dDi = 0.01, dDj = 0.005, delta = 0.1;
  const double ci0 = Ri - (Di - dDi), cj0 = Rj - (Dj - dDj), ci1 = Ri - Di, cj1 = Rj - Dj;
  const double rs0 = ci0 * cj0 / (ci0 + cj0), rs1 = ci1 * cj1 / (ci1 + cj1);
  const double ds0 = delta - (Di - dDi) - (Dj - dDj), ds1 = delta - Di - Dj;   /* 0.045, 0.03 */
  const mc::MeltChange c = mc::melt_change_at_contact(Ri, Rj, Di, Dj, dDi, dDj, delta);
  EXPECT_REL(c.delta_s_before, 0.045, 1e-14);
  EXPECT_REL(c.delta_s_after, 0.03, 1e-14);
  EXPECT_REL(c.core_i_before, 0.96, 1e-15);
  EXPECT_REL(c.core_j_after, 0.78, 1e-15);
  const double hertz = 0.4 * es * (std::sqrt(rs0) * std::pow(ds0, 2.5) - std::sqrt(rs1) * std::pow(ds1, 2.5));
  EXPECT_GT(hertz, 0.);
  EXPECT_REL(mc::melt_change_elastic_release(es, c, 0., 0.), hertz, 1e-13);
  auto eq3_energy = [&](double rs, double ds, double db) {
    return es * std::sqrt(rs) * (0.4 * (std::pow(ds, 2.5) - std::pow(db, 2.5)) - std::pow(db, 1.5) * (ds - db));
  };
  const double b0 = 0.01, b1 = 0.005;   /* the bond shrinks as the layers melt (Eq. 5) */
  EXPECT_REL(mc::melt_change_elastic_release(es, c, b0, b1), eq3_energy(rs0, ds0, b0) - eq3_energy(rs1, ds1, b1),
             1e-13);
  /* no change, no release */
  EXPECT_EQ(mc::melt_change_elastic_release(es, mc::melt_change_at_contact(Ri, Rj, Di, Dj, 0., 0., delta), b0, b0), 0.);
}

/* ---- melt that keeps its volume (docs/model.md 3.7) ------------------------ */

/* F_m = E_m sqrt(R* delta) delta while 0 < delta <= S (the cores apart),
 * written out with pow; nothing once the cores touch, nor without melt,
 * overlap or modulus. */
TEST(MeltShell, ForceClosedForm)
{
  const double em = 55., reff = 0.25, S = 0.3;
  for (double delta : {1e-4, 0.01, 0.1, 0.29, 0.3})
    EXPECT_REL(mc::melt_shell_force(em, reff, delta, S), em * std::sqrt(reff) * std::pow(delta, 1.5), 1e-14);
  for (double delta : {0.3 + 1e-9, 0.35, 0.5}) EXPECT_EQ(mc::melt_shell_force(em, reff, delta, S), 0.);
  EXPECT_EQ(mc::melt_shell_force(em, reff, -0.01, S), 0.);
  EXPECT_EQ(mc::melt_shell_force(em, reff, 0.1, 0.), 0.);
  EXPECT_EQ(mc::melt_shell_force(0., reff, 0.1, S), 0.);
}

/* The energy is the integral of the force over delta at fixed S (Simpson
 * up to the cores' contact, constant beyond it), dU/d delta = F, and it is
 * continuous in S where the cores meet (delta = S). */
TEST(MeltShell, EnergyIsIntegralOfForce)
{
  const double em = 55., reff = 0.3, S = 0.12;
  for (double delta : {0.05, 0.12}) {
    const int n = 2000;
    const double h = delta / n;
    double sum = 0.;
    for (int k = 0; k <= n; k++) {
      const double w = (k == 0 || k == n) ? 1. : (k % 2 ? 4. : 2.);
      sum += w * mc::melt_shell_force(em, reff, k * h, S);
    }
    EXPECT_REL(mc::melt_shell_energy(em, reff, delta, S), sum * h / 3., 1e-9) << "delta=" << delta;
  }
  EXPECT_EQ(mc::melt_shell_energy(em, reff, 0.2, S), mc::melt_shell_energy(em, reff, S, S));
  const double e = 1e-6, delta = 0.05;
  const double dU = (mc::melt_shell_energy(em, reff, delta + e, S) - mc::melt_shell_energy(em, reff, delta - e, S)) /
                    (2. * e);
  EXPECT_REL(dU, mc::melt_shell_force(em, reff, delta, S), 1e-8);
  EXPECT_REL(mc::melt_shell_energy(em, reff, 0.1, 0.1 - 1e-12), mc::melt_shell_energy(em, reff, 0.1, 0.1), 1e-10);
}

/* A melt change frees the shells' energy only where the cores touch:
 * U_m(S_before) - U_m(S_after) by hand; 0 while delta <= S before and after. */
TEST(MeltShell, ReleaseOnlyWhereCoresTouch)
{
  const double em = 40., Ri = 0.5, Rj = 0.5, delta = 0.05;
  const double reff = 0.25;
  /* shells apart from the cores' contact: melting 0.01 each, S 0.1 -> 0.12 */
  const mc::MeltChange apart = mc::melt_change_at_contact(Ri, Rj, 0.06, 0.06, 0.01, 0.01, delta);
  EXPECT_EQ(mc::melt_change_shell_release(em, apart), 0.);
  /* cores touching: freezing S 0.03 -> 0.02 at delta 0.05 */
  const mc::MeltChange touch = mc::melt_change_at_contact(Ri, Rj, 0.01, 0.01, -0.005, -0.005, delta);
  EXPECT_REL(touch.melt_before, 0.03, 1e-14);
  EXPECT_REL(touch.reff, reff, 1e-15);
  auto u = [&](double S) { return em * std::sqrt(reff) * 0.4 * std::pow(S, 2.5); };
  EXPECT_REL(mc::melt_change_shell_release(em, touch), u(0.03) - u(0.02), 1e-12);
  EXPECT_GT(mc::melt_change_shell_release(em, touch), 0.);   /* freezing a loaded shell frees energy */
  EXPECT_EQ(mc::melt_change_shell_release(0., touch), 0.);
}

/* ---- solid damping (stock LIGGGHTS Hertz) --------------------------------- */

TEST(Damping, LiggghtsExpressions)
{
  const double yeff = mc::hertz_yeff(7e7, 0.3, 2e8, 0.25);
  const double geff = meltable_test::hertz_geff(7e7, 0.3, 2e8, 0.25);
  const double beta = std::log(0.6) / std::sqrt(std::log(0.6) * std::log(0.6) + kPiT * kPiT);
  const double a = 3e-5, meff = 2.1e-6;
  const double s56 = std::sqrt(5. / 6.);
  EXPECT_REL(mc::hertz_normal_damping(yeff, beta, a, meff), -2. * s56 * beta * std::sqrt(2. * yeff * a * meff),
             1e-14);
  EXPECT_REL(mc::hertz_tangential_damping(geff, beta, a, meff), -2. * s56 * beta * std::sqrt(8. * geff * a * meff),
             1e-14);
  EXPECT_REL(mc::hertz_tangential_stiffness(geff, a), 8. * geff * a, 1e-15);
  EXPECT_GT(mc::hertz_normal_damping(yeff, beta, a, meff), 0.);
  /* hand value: Y = 1, beta = -1/sqrt2, a = 2, m = 1: 2 sqrt(5/6) / sqrt2 * 2 */
  EXPECT_REL(mc::hertz_normal_damping(1., -0.70710678118654752, 2., 1.), 2.5819888974716112, 1e-14);
  EXPECT_REL(mc::hertz_tangential_stiffness(0.25, 2.), 4., 1e-15);
}

TEST(Damping, ElasticWhenRestitutionIsOne)
{
  const double beta = meltable_test::restitution_beta(1.);
  EXPECT_EQ(mc::hertz_normal_damping(1e8, beta, 1e-4, 1e-6), 0.);
  EXPECT_EQ(mc::hertz_tangential_damping(4e7, beta, 1e-4, 1e-6), 0.);
}

TEST(Damping, LinearisedTwoBodyOscillator)
{
  /* grains m1, m2 with a frozen linear spring k = S_n = 2 Y a and dashpot
   * gamma_n: damping ratio zeta = gamma_n / (2 sqrt(k m_eff)) = -sqrt(5/6) beta,
   * restitution exp(-pi zeta / sqrt(1 - zeta^2)); e = 1 gives no loss */
  const double m1 = 1.3, m2 = 0.4, meff = m1 * m2 / (m1 + m2), yeff = 2.5, a = 0.3;
  const double k = 2. * yeff * a;
  for (double e : {1., 0.9, 0.5, 0.2}) {
    const double lg = std::log(e);
    const double beta = lg / std::sqrt(lg * lg + kPiT * kPiT);
    const double gn = mc::hertz_normal_damping(yeff, beta, a, meff);
    const double zeta = -std::sqrt(5. / 6.) * beta;
    EXPECT_NEAR(gn / (2. * std::sqrt(k * meff)), zeta, 1e-14);
    const double tc = kPiT / std::sqrt(k / meff);
    const Collision c = collide(m1, m2, 1.0, tc, [&](double d, double dd) { return k * d + gn * dd; });
    EXPECT_NEAR(c.e, std::exp(-kPiT * zeta / std::sqrt(1. - zeta * zeta)), 1e-11) << "e=" << e;
    EXPECT_LT(c.momentum_drift, 1e-12);
    if (e == 1.) {
      EXPECT_NEAR(c.e, 1., 1e-9);
    }
  }
}

TEST(Damping, HertzCollisionRestitution)
{
  /* full Hertz collision F = 4/3 Y sqrt(R d) d + gamma_n(d) d' (LIGGGHTS):
   * restitution independent of impact speed, and equal to e (to 1e-5) */
  const double m1 = 1.3, m2 = 0.4, meff = m1 * m2 / (m1 + m2), yeff = 2.5, R = 0.7;
  for (double e : {1., 0.9, 0.5, 0.3}) {
    const double lg = std::log(e);
    const double beta = lg / std::sqrt(lg * lg + kPiT * kPiT);
    std::vector<double> es;
    for (double v0 : {1.0, 0.01}) {
      const double tc = 3.3 * std::pow(meff * meff / (R * yeff * yeff * v0), 0.2);
      const Collision c = collide(m1, m2, v0, tc, [&](double d, double dd) {
        const double dp = d > 0. ? d : 0., sq = std::sqrt(R * dp);
        return 4. / 3. * yeff * sq * dp + mc::hertz_normal_damping(yeff, beta, sq, meff) * dd;
      });
      EXPECT_NEAR(c.e, e, 1e-5) << "e=" << e << " v0=" << v0;
      es.push_back(c.e);
    }
    EXPECT_NEAR(es[0], es[1], 1e-10) << "e=" << e;
  }
}

/* Two molten grains whose shells collide (cores apart all through: a thick
 * shell S): F_m with the shells' dashpot rebounds with the restitution e,
 * as the solid's Hertz law does (to 1e-5). */
TEST(MeltShell, CollisionRestitution)
{
  const double m1 = 1.3, m2 = 0.4, meff = m1 * m2 / (m1 + m2), em = 40., R = 0.7, S = 10.;
  for (double e : {0.9, 0.5}) {
    const double lg = std::log(e);
    const double beta = lg / std::sqrt(lg * lg + kPiT * kPiT);
    const double v0 = 0.5;
    const double tc = 3.3 * std::pow(meff * meff / (R * em * em * v0), 0.2);
    const Collision c = collide(m1, m2, v0, tc, [&](double d, double dd) {
      const double dp = d > 0. ? d : 0.;
      return mc::melt_shell_force(em, R, dp, S) + mc::melt_shell_damping(em, beta, std::sqrt(R * dp), meff) * dd;
    });
    EXPECT_LT(v0 * tc, S);                              /* the cores never met */
    EXPECT_NEAR(c.e, e, 1e-5) << "e=" << e;
  }
}

/* ---- melt viscous force ---------------------------------------------------- */

TEST(Viscous, StokesCoefficient)
{
  /* zeta = c_vis 6 pi eta R*: 6 pi * 1 * 0.5 = 3 pi */
  EXPECT_REL(mc::melt_viscous_coefficient(1., 0.5, 1.), 9.42477796076938, 1e-14);
  EXPECT_REL(mc::melt_viscous_coefficient(1., 0.5, 2.), 18.84955592153876, 1e-14);
  EXPECT_REL(mc::melt_viscous_coefficient(2.5e-3, 1e-3, 0.7), 0.7 * 6. * kPiT * 2.5e-3 * 1e-3, 1e-14);
  EXPECT_EQ(mc::melt_viscous_coefficient(0., 0.5, 1.), 0.);
}

TEST(Viscous, Arrhenius)
{
  /* T_a = 0: constant */
  EXPECT_EQ(mc::arrhenius_viscosity(1.7, 0., 300., 1000.), 1.7);
  EXPECT_EQ(mc::arrhenius_viscosity(1.7, 0., 3000., 1000.), 1.7);
  /* eta_ref at theta_ref */
  EXPECT_EQ(mc::arrhenius_viscosity(1.7, 5000., 1000., 1000.), 1.7);
  /* T_a = 1000, theta = 500, theta_ref = 1000: exp(1000 (1/500 - 1/1000)) = e */
  EXPECT_REL(mc::arrhenius_viscosity(1., 1000., 500., 1000.), 2.718281828459045, 1e-14);
  /* ratio exp(T_a (1/theta1 - 1/theta2)) */
  const double r = mc::arrhenius_viscosity(2., 8000., 1200., 1500.) / mc::arrhenius_viscosity(2., 8000., 1800., 1500.);
  EXPECT_REL(r, std::exp(8000. * (1. / 1200. - 1. / 1800.)), 1e-13);
  /* hotter melt is runnier */
  EXPECT_LT(mc::arrhenius_viscosity(2., 8000., 1800., 1500.), 2.);
  EXPECT_GT(mc::arrhenius_viscosity(2., 8000., 1200., 1500.), 2.);
}

/* ---- friction and dissipated power ---------------------------------------- */

TEST(Friction, CoulombScale)
{
  /* limit mu |F_n| = 0.5 * 4 = 2 */
  EXPECT_REL(COULOMB_SCALE(3., 0.5, 4.), 2. / 3., 1e-15);
  EXPECT_REL(COULOMB_SCALE(3., 0.5, -4.), 2. / 3., 1e-15);
  EXPECT_EQ(COULOMB_SCALE(1., 0.5, 4.), 1.);
  EXPECT_EQ(COULOMB_SCALE(2., 0.5, 4.), 1.);
  EXPECT_EQ(COULOMB_SCALE(0., 0.5, 0.), 1.);
  EXPECT_EQ(COULOMB_SCALE(3., 0., 4.), 0.);
  /* scaled spring lies on the cone */
  EXPECT_REL(7.3 * COULOMB_SCALE(7.3, 0.4, 11.), 0.4 * 11., 1e-15);
}

TEST(Friction, HasFriction)
{
  EXPECT_TRUE(mc::has_friction(false, 1e-3));
  EXPECT_FALSE(mc::has_friction(true, 1e-3));
  EXPECT_FALSE(mc::has_friction(false, 0.));
  EXPECT_FALSE(mc::has_friction(false, -1e-3));
  EXPECT_FALSE(mc::has_friction(true, -1e-3));
}

TEST(Power, Dashpot)
{
  EXPECT_EQ(mc::dashpot_power(2., 9.), 18.);
  EXPECT_EQ(mc::dashpot_power(0., 9.), 0.);
  EXPECT_EQ(mc::dashpot_power(2., 0.), 0.);
}

TEST(Power, SlipEnergyRelease)
{
  /* (F_s^2 - F_l^2) / (2 k_t dt): (9 - 4) / (2 * 10 * 0.5) = 0.5 */
  EXPECT_REL(mc::slip_power(3., 2., 10., 0.5), 0.5, 1e-15);
  EXPECT_EQ(mc::slip_power(2., 2., 10., 0.5), 0.);
  EXPECT_EQ(mc::slip_power(1., 2., 10., 0.5), 0.);
  EXPECT_EQ(mc::slip_power(3., 2., 0., 0.5), 0.);
  EXPECT_EQ(mc::slip_power(3., 2., 10., 0.), 0.);
}

TEST(Power, SlipMatchesCoulombPower)
{
  /* spring at the limit F_l advanced by v dt: F_s = F_l + k_t v dt;
   * P = F_l v (1 + k_t v dt / (2 F_l)), error linear in dt */
  const double Fl = 2., kt = 100., v = 0.3;
  double prev = 0.;
  for (double dt : {1e-3, 1e-4, 1e-5, 1e-6}) {
    const double P = mc::slip_power(Fl + kt * v * dt, Fl, kt, dt);
    const double rel = std::fabs(P - Fl * v) / (Fl * v);
    EXPECT_REL(rel, kt * v * dt / (2. * Fl), 1e-6) << "dt=" << dt;
    if (prev > 0.) {
      EXPECT_NEAR(prev / rel, 10., 1e-4) << "dt=" << dt;
    }
    prev = rel;
  }
}

// Heat booked when the Mindlin stiffness changes under a fixed spring:
// -(1/2)(k_t - k_t,prev)|xi|^2 / dt, with energy_prev = (1/2) k_t,prev |xi|^2.
TEST(Power, SpringStiffening)
{
  using namespace meltable::contact;
  const double kprev = 40., k = 50., xi2 = 1e-4, dt = 1e-3;
  const double e_prev = 0.5 * kprev * xi2;
  EXPECT_DOUBLE_EQ(spring_stiffening_power(e_prev, k, xi2, dt), -0.5 * 10. * 1e-4 / 1e-3);  // loading
  EXPECT_DOUBLE_EQ(spring_stiffening_power(0.5 * k * xi2, kprev, xi2, dt), 0.5);           // unloading
  EXPECT_EQ(spring_stiffening_power(e_prev, kprev, xi2, dt), 0.0);                         // no change
}
