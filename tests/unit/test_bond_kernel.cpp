/* Unit tests of src_meltable/meltable_bond_kernel.h against closed forms
 * written out here (docs/model.md section 3, parallel bond over the
 * disc of radius a_b = sqrt(R*_s delta_b)):
 *   - disc section A, I, J (also by midpoint quadrature over the disc);
 *   - stiffnesses: 3/2 E* a_b = finite-difference slope of Eq. 3 on the bonded
 *     branch, shear = lambda normal, bending = k_n I, twisting = k_s J;
 *   - Mindlin ratio 4 G_eff / Y_eff = 2(1-nu)/(2-nu), K_shear = 8 G_eff a_b;
 *   - spring energy, dashpot (Hertz form, damping ratio), effective inertia;
 *   - stresses of pure tension / bending / twisting / shear;
 *   - Mohr-Coulomb thresholds, failure index vs break mode, sigma_U = inf;
 *   - normal energy released = Simpson integral of Eq. 3 minus Hertz. */
#include <gtest/gtest.h>

#include "test_helpers.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "meltable_bond_kernel.h"

namespace mb = meltable::bond;
namespace mc = meltable::contact;

using meltable_test::kPiT;
using meltable_test::eq3_force;

namespace {


/* Composite Simpson rule on [a, b] (signed), n even. */
double simpson(const std::function<double(double)> &f, double a, double b, int n)
{
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4. : 2.) * f(a + i * h);
  return s * h / 3.;
}

}  // namespace

/* ---- section --------------------------------------------------------------- */

TEST(BondSection, ClosedForms)
{
  for (double a : {1e-6, 3.7e-4, 0.25, 2.}) {
    const mb::DiscSection s = mb::disc_section(a);
    EXPECT_REL(s.area, kPiT * a * a, 1e-14);
    EXPECT_REL(s.inertia, kPiT * std::pow(a, 4) / 4., 1e-14);
    EXPECT_REL(s.polar, kPiT * std::pow(a, 4) / 2., 1e-14);
  }
  const mb::DiscSection z = mb::disc_section(0.);
  EXPECT_TRUE(z.area == 0. && z.inertia == 0. && z.polar == 0.);
}

TEST(BondSection, MidpointQuadratureOverDisc)
{
  /* A = int dA, I = int y^2 dA, J = int r^2 dA in polar coordinates */
  for (double a : {1e-3, 0.6}) {
    const int nr = 4000, nt = 64;
    const double hr = a / nr, ht = 2. * kPiT / nt;
    double A = 0., I = 0., J = 0.;
    for (int i = 0; i < nr; ++i) {
      const double r = (i + 0.5) * hr;
      for (int k = 0; k < nt; ++k) {
        const double y = r * std::sin((k + 0.5) * ht), dA = r * hr * ht;
        A += dA, I += y * y * dA, J += r * r * dA;
      }
    }
    const mb::DiscSection s = mb::disc_section(a);
    EXPECT_REL(s.area, A, 1e-9);
    EXPECT_REL(s.inertia, I, 1e-6);
    EXPECT_REL(s.polar, J, 1e-6);
  }
}

/* ---- stiffnesses ----------------------------------------------------------- */

TEST(BondStiffness, NormalIsSlopeOfBondedEq3)
{
  const double es = 7.3e7, rs = 4.5e-4;
  for (double db : {1e-7, 3e-6, 2e-5}) {
    const double ab = std::sqrt(rs * db);
    const double k = mb::stiffness(es, ab, 0.8).normal;
    EXPECT_REL(k, 1.5 * es * ab, 1e-14);
    for (double ds : {-0.5 * db, 0., 0.3 * db, 0.9 * db}) {
      const double h = 1e-3 * db;
      const double slope = (mc::normal_elastic_force(es, rs, ds + h, db) -
                            mc::normal_elastic_force(es, rs, ds - h, db)) / (2. * h);
      EXPECT_REL(k, slope, 1e-7);
    }
  }
}

TEST(BondStiffness, ShearBendingTwisting)
{
  const double es = 2.1e9;
  for (double ab : {1e-6, 2e-4, 0.01})
    for (double lambda : {0., 0.7, 0.857, 1.3}) {
      const mb::Stiffness k = mb::stiffness(es, ab, lambda);
      const double A = kPiT * ab * ab, I = kPiT * std::pow(ab, 4) / 4., J = kPiT * std::pow(ab, 4) / 2.;
      const double kn = 1.5 * es * ab / A, ks = lambda * kn; /* per area */
      EXPECT_REL(k.shear, ks * A, 1e-14);
      EXPECT_REL(k.bending, kn * I, 1e-14);
      EXPECT_REL(k.twisting, ks * J, 1e-14);
      EXPECT_REL(k.bending, 3. / 8. * es * std::pow(ab, 3), 1e-14);
      EXPECT_REL(k.twisting, lambda * 3. / 4. * es * std::pow(ab, 3), 1e-14);
    }
}

TEST(BondStiffness, MindlinShearRatio)
{
  for (double E : {1e6, 5e9})
    for (double nu : {0., 0.25, 0.3, 0.45}) {
      const double ge = meltable_test::hertz_geff(E, nu, E, nu), ye = mc::hertz_yeff(E, nu, E, nu);
      const double lambda = mb::mindlin_shear_ratio(ge, ye);
      EXPECT_REL(lambda, 4. * ge / ye, 1e-15);
      EXPECT_REL(lambda, 2. * (1. - nu) / (2. - nu), 1e-14);
      /* K_shear with E* = 4/3 Y_eff is Mindlin's 8 G_eff a_b */
      const double ab = 3e-5;
      const double Ks = mb::stiffness(4. / 3. * ye, ab, lambda).shear;
      EXPECT_REL(Ks, 8. * ge * ab, 1e-14);
      EXPECT_REL(Ks, mc::hertz_tangential_stiffness(ge, ab), 1e-14);
    }
  /* two different materials: still 4 G_eff / Y_eff */
  const double ge = meltable_test::hertz_geff(1e8, 0.2, 3e8, 0.4), ye = mc::hertz_yeff(1e8, 0.2, 3e8, 0.4);
  EXPECT_REL(mb::mindlin_shear_ratio(ge, ye), 4. * ge / ye, 1e-15);
}

TEST(BondStiffness, SpringEnergy)
{
  const mb::Stiffness k = mb::stiffness(1e8, 2e-4, 0.9);
  const double xi = 3e-7, th = 2e-3, tw = -5e-3;
  const double expected = 0.5 * k.shear * xi * xi + 0.5 * k.bending * th * th + 0.5 * k.twisting * tw * tw;
  EXPECT_REL(mb::spring_energy(k, xi * xi, th * th, tw * tw), expected, 1e-14);
  EXPECT_EQ(mb::spring_energy(k, 0., 0., 0.), 0.);
  /* each spring alone */
  EXPECT_REL(mb::spring_energy(k, xi * xi, 0., 0.), 0.5 * 0.9 * 1.5e8 * 2e-4 * xi * xi, 1e-14);
}

/* ---- damping and inertia --------------------------------------------------- */

TEST(BondDamping, NormalSpringIsHertzDampingAtBondRadius)
{
  const double ye = 4e7, ab = 5e-5, meff = 2.3e-6;
  for (double e : {0.05, 0.3, 0.8, 0.99}) {
    const double beta = meltable_test::restitution_beta(e);
    EXPECT_REL(mb::damping(2. * ye * ab, beta, meff), mc::hertz_normal_damping(ye, beta, ab, meff), 1e-14);
    const double Kn = mb::stiffness(4. / 3. * ye, ab, 1.).normal; /* = 2 Y_eff a_b */
    EXPECT_REL(mb::damping(Kn, beta, meff), mc::hertz_normal_damping(ye, beta, ab, meff), 1e-14);
  }
}

TEST(BondDamping, DampingRatio)
{
  const double K = 3.1e3, m = 4e-6;
  for (double e : {1e-12, 1e-3, 0.1, 0.5, 0.9}) {
    const double l = std::log(e), beta = l / std::sqrt(l * l + kPiT * kPiT);
    const double g = mb::damping(K, beta, m);
    EXPECT_GT(g, 0.);
    /* damping ratio zeta = gamma / (2 sqrt(K m)) = -sqrt(5/6) beta */
    const double zeta = g / (2. * std::sqrt(K * m));
    EXPECT_REL(zeta, -std::sqrt(5. / 6.) * beta, 1e-13);
    EXPECT_LT(zeta, 1.); /* never overdamped */
    /* a linear oscillator with ratio zeta / sqrt(5/6) restitutes e */
    const double z = zeta / std::sqrt(5. / 6.);
    EXPECT_REL(std::exp(-kPiT * z / std::sqrt(1. - z * z)), e, 1e-9);
  }
  /* e -> 0: zeta -> sqrt(5/6) */
  EXPECT_NEAR(mb::damping(K, meltable_test::restitution_beta(1e-300), m) / (2. * std::sqrt(K * m)), std::sqrt(5. / 6.), 3e-3);
  /* e = 1: no damping */
  EXPECT_EQ(mb::damping(K, meltable_test::restitution_beta(1.), m), 0.);
}

TEST(BondDamping, EffectiveMomentOfInertia)
{
  const double m = 1.7e-5, R = 8e-4;
  /* equal spheres: half of 2/5 m R^2 */
  EXPECT_REL(mb::effective_moment_of_inertia(m, R, m, R), 0.2 * m * R * R, 1e-14);
  const double mi = 2e-6, Ri = 5e-4, mj = 9e-6, Rj = 1.1e-3;
  const double Ii = 2. / 5. * mi * Ri * Ri, Ij = 2. / 5. * mj * Rj * Rj;
  EXPECT_REL(1. / mb::effective_moment_of_inertia(mi, Ri, mj, Rj), 1. / Ii + 1. / Ij, 1e-14);
  EXPECT_REL(mb::effective_moment_of_inertia(mi, Ri, mj, Rj), mb::effective_moment_of_inertia(mj, Rj, mi, Ri), 1e-15);
}

/* ---- stresses ---------------------------------------------------------------- */

TEST(BondStress, PureLoads)
{
  for (double a : {2e-5, 1e-3}) {
    const double F = 0.37, M = 4.1e-5;
    mb::Stress s = mb::stresses(-F, 0., 0., 0., a); /* pure tension */
    EXPECT_REL(s.sigma, F / (kPiT * a * a), 1e-14);
    EXPECT_EQ(s.tau, 0.);
    s = mb::stresses(F, 0., 0., 0., a); /* pure compression: negative sigma */
    EXPECT_REL(s.sigma, -F / (kPiT * a * a), 1e-14);
    s = mb::stresses(0., 0., M, 0., a); /* pure bending: M a / I */
    EXPECT_REL(s.sigma, 4. * M / (kPiT * std::pow(a, 3)), 1e-14);
    EXPECT_EQ(s.tau, 0.);
    s = mb::stresses(0., 0., 0., M, a); /* pure twisting: M a / J */
    EXPECT_REL(s.tau, 2. * M / (kPiT * std::pow(a, 3)), 1e-14);
    EXPECT_EQ(s.sigma, 0.);
    s = mb::stresses(0., F, 0., 0., a); /* pure shear */
    EXPECT_REL(s.tau, F / (kPiT * a * a), 1e-14);
    EXPECT_EQ(s.sigma, 0.);
    s = mb::stresses(-F, F, M, M, a); /* superposition */
    EXPECT_REL(s.sigma, F / (kPiT * a * a) + 4. * M / (kPiT * std::pow(a, 3)), 1e-14);
    EXPECT_REL(s.tau, F / (kPiT * a * a) + 2. * M / (kPiT * std::pow(a, 3)), 1e-14);
  }
}

/* ---- Mohr-Coulomb ------------------------------------------------------------ */

TEST(BondBreak, TensionThreshold)
{
  const double su = 1e6, mu = 0.5;
  EXPECT_EQ(mb::break_mode({std::nextafter(su, 0.), 0.}, su, mu), mb::INTACT);
  EXPECT_LT(mb::failure_index({std::nextafter(su, 0.), 0.}, su, mu), 1.);
  EXPECT_EQ(mb::break_mode({su, 0.}, su, mu), mb::BROKEN_TENSION);
  EXPECT_EQ(mb::failure_index({su, 0.}, su, mu), 1.);
  EXPECT_EQ(mb::break_mode({2. * su, 0.}, su, mu), mb::BROKEN_TENSION);
  /* tension is tested first */
  EXPECT_EQ(mb::break_mode({su, 10. * su}, su, mu), mb::BROKEN_TENSION);
  /* via stresses(): a tensile force of 1.01 sigma_U A breaks, 0.99 does not */
  const double a = 1e-4, A = kPiT * a * a;
  EXPECT_EQ(mb::break_mode(mb::stresses(-1.01 * su * A, 0., 0., 0., a), su, mu), mb::BROKEN_TENSION);
  EXPECT_EQ(mb::break_mode(mb::stresses(-0.99 * su * A, 0., 0., 0., a), su, mu), mb::INTACT);
  /* bending alone: M = sigma_U pi a^3 / 4 */
  EXPECT_EQ(mb::break_mode(mb::stresses(0., 0., 1.01 * su * kPiT * a * a * a / 4., 0., a), su, mu), mb::BROKEN_TENSION);
  EXPECT_EQ(mb::break_mode(mb::stresses(0., 0., 0.99 * su * kPiT * a * a * a / 4., 0., a), su, mu), mb::INTACT);
}

TEST(BondBreak, ShearThresholdAndCompression)
{
  const double su = 1e6, mu = 0.5;
  /* no normal stress: shear strength sigma_U */
  EXPECT_EQ(mb::break_mode({0., std::nextafter(su, 0.)}, su, mu), mb::INTACT);
  EXPECT_EQ(mb::break_mode({0., su}, su, mu), mb::BROKEN_SHEAR);
  /* compression sigma = -2e5 raises it to sigma_U + mu 2e5 = 1.1e6 (exact) */
  const double sc = -2e5, strength = su + mu * 2e5;
  EXPECT_EQ(mb::shear_strength(sc, su, mu), strength);
  EXPECT_EQ(mb::break_mode({sc, su}, su, mu), mb::INTACT);
  EXPECT_EQ(mb::break_mode({sc, std::nextafter(strength, 0.)}, su, mu), mb::INTACT);
  EXPECT_EQ(mb::break_mode({sc, strength}, su, mu), mb::BROKEN_SHEAR);
  EXPECT_EQ(mb::failure_index({sc, strength}, su, mu), 1.);
  /* tension does not lower the shear strength (max(0, -sigma)) */
  EXPECT_EQ(mb::shear_strength(5e5, su, mu), su);
  EXPECT_EQ(mb::break_mode({5e5, std::nextafter(su, 0.)}, su, mu), mb::INTACT);
  EXPECT_EQ(mb::break_mode({5e5, su}, su, mu), mb::BROKEN_SHEAR);
  /* mu = 0: compression does not help */
  EXPECT_EQ(mb::break_mode({sc, su}, su, 0.), mb::BROKEN_SHEAR);
}

TEST(BondBreak, FailureIndexMatchesBreakModeRandom)
{
  std::mt19937 rng(20240611u);
  std::uniform_real_distribution<double> u(0., 1.);
  int broken = 0, intact = 0;
  for (int n = 0; n < 200000; ++n) {
    const double su = std::pow(10., 3. + 5. * u(rng)), mu = 1.5 * u(rng);
    const mb::Stress s{su * (4. * u(rng) - 2.5), su * 2. * u(rng)};
    const int mode = mb::break_mode(s, su, mu);
    const double f = mb::failure_index(s, su, mu);
    EXPECT_GE(f, 0.);
    /* independent index: max(sigma/su, tau/(su + mu max(0,-sigma)), 0) */
    const double fi = std::max({s.sigma / su, s.tau / (su + mu * std::max(0., -s.sigma)), 0.});
    EXPECT_REL(f, fi, 1e-15);
    ASSERT_EQ(f < 1., mode == mb::INTACT) << "sigma " << s.sigma << " tau " << s.tau << " su " << su;
    if (mode == mb::BROKEN_TENSION) { ASSERT_GE(s.sigma, su); }
    if (mode == mb::BROKEN_SHEAR) { ASSERT_GE(s.tau, su + mu * std::max(0., -s.sigma)); }
    (mode == mb::INTACT ? intact : broken)++;
  }
  EXPECT_GT(intact, 10000);
  EXPECT_GT(broken, 10000);
}

TEST(BondBreak, InfiniteStrengthNeverBreaks)
{
  for (double inf : {HUGE_VAL, std::numeric_limits<double>::infinity()})
    for (double sigma : {-1e300, -1., 0., 1., 1e300})
      for (double tau : {0., 1., 1e300}) {
        EXPECT_EQ(mb::break_mode({sigma, tau}, inf, 0.5), mb::INTACT);
        EXPECT_EQ(mb::failure_index({sigma, tau}, inf, 0.5), 0.);
      }
}

/* ---- energy released at a break ------------------------------------------------ */

TEST(BondEnergy, NormalEnergyReleasedIsIntegralDifference)
{
  const double es = 6e7, rs = 3e-4;
  for (double db : {1e-6, 4e-5})
    for (double x : {-1., -0.2, 0., 0.3, 0.6, 0.9, 1., 1.5, 3.}) {
      const double ds = x * db;
      const int n = 20000;
      /* U(ds, db): integral of Eq. 3 from the unloaded state ds = db */
      const double Ub = simpson([&](double s) { return eq3_force(es, rs, s, db); }, db, ds, n);
      /* U(ds, 0): Hertz from first contact */
      const double Uh = ds > 0. ? simpson([&](double s) { return eq3_force(es, rs, s, 0.); }, 0., ds, n) : 0.;
      const double scale = es * std::sqrt(rs) * std::pow(db, 2.5);
      EXPECT_NEAR(mb::normal_energy_released(es, rs, ds, db), Ub - Uh, 1e-9 * scale) << "x " << x;
    }
}

TEST(BondEnergy, NormalEnergyReleasedSignsAndClosedForm)
{
  const double es = 6e7, rs = 3e-4, db = 2e-5, ab = std::sqrt(rs * db);
  /* no solid overlap: only the bonded spring stores energy */
  for (double ds : {0., -0.5 * db, -3. * db}) {
    const double d = ds - db;
    EXPECT_REL(mb::normal_energy_released(es, rs, ds, db), 0.75 * es * ab * d * d, 1e-13);
    EXPECT_GT(mb::normal_energy_released(es, rs, ds, db), 0.);
  }
  /* 0 < ds < db: 3/4 E* a_b (ds-db)^2 - 2/5 E* sqrt(R*_s) ds^5/2 */
  for (double x : {0.2, 0.5, 0.8}) {
    const double ds = x * db, d = ds - db;
    EXPECT_REL(mb::normal_energy_released(es, rs, ds, db),
               0.75 * es * ab * d * d - 0.4 * es * std::sqrt(rs) * std::pow(ds, 2.5), 1e-12);
  }
  EXPECT_GT(mb::normal_energy_released(es, rs, 0.5 * db, db), 0.); /* clear tension */
  /* mild tension with solid overlap (F_n < 0 at ds = 0.9 db) already releases
   * less than the Hertz law stores: the sign changes near ds = 0.6 db, not at db */
  EXPECT_LT(eq3_force(es, rs, 0.9 * db, db), 0.);
  EXPECT_LT(mb::normal_energy_released(es, rs, 0.9 * db, db), 0.);
  /* at and beyond the unloaded state the Hertz law without bond is stiffer */
  EXPECT_LT(mb::normal_energy_released(es, rs, db, db), 0.);
  EXPECT_LT(mb::normal_energy_released(es, rs, 3. * db, db), 0.);
  EXPECT_LT(mb::normal_energy_released(es, rs, 3. * db, db), mb::normal_energy_released(es, rs, 1.5 * db, db));
}
