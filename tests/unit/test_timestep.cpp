/* Unit tests of the time-step guards (src_meltable/meltable_timestep.h,
 * docs/model.md section 10.28): the three times against hand values, and the
 * stability claims the thresholds rest on, checked by iterating the explicit
 * updates the package integrates (drag on a pair, heat exchange of two grains). */
#include <gtest/gtest.h>

#include "test_helpers.h"

#include <cmath>
#include <limits>

#include "meltable_contact_kernel.h"
#include "meltable_heat_kernel.h"
#include "meltable_timestep.h"

namespace mt = meltable::timestep;
using meltable_test::kPiT;

TEST(TimestepGuards, RayleighTimeOfAUnitGrainByHand)
{
  /* E = 1e4, nu = 0.3: G = 1e4 / 2.6 = 3846.15; rho = 1, R = 0.5:
   * pi 0.5 sqrt(1/3846.15) / (0.1631 0.3 + 0.8766) = 0.0253298 / 0.92553 = 0.0273663 */
  EXPECT_NEAR(mt::rayleigh_time(0.5, 1.0, 1.0e4, 0.3), 0.0273663, 1e-6);
  /* t_R scales as R sqrt(rho / E) */
  EXPECT_REL(mt::rayleigh_time(1.0, 4.0, 1.0e4, 0.3), 4. * mt::rayleigh_time(0.5, 1.0, 1.0e4, 0.3), 1e-12);
}

TEST(TimestepGuards, RayleighTimeBoundsTheHertzTimeAtShearCellSpeeds)
{
  /* Hertz collision time of two unit grains (d = 1, rho = 1, E = 1e4, nu = 0.3)
   * at impact speed v: 2.87 (m*^2 / (R* E*^2 v))^(1/5), E* = E / (2 (1 - nu^2)),
   * m* = pi/12, R* = 1/4; longer than t_R up to v = 50 (the cell slips at ~1) */
  const double e_star = 1.0e4 / (2. * (1. - 0.09));
  const double m_eff = kPiT / 12.;
  const double t_r = mt::rayleigh_time(0.5, 1.0, 1.0e4, 0.3);
  for (double v : {0.01, 0.1, 1.0, 10.0, 50.0}) {
    const double t_h = 2.87 * std::pow(m_eff * m_eff / (0.25 * e_star * e_star * v), 0.2);
    EXPECT_GT(t_h, t_r) << "v = " << v;
  }
}

TEST(TimestepGuards, ViscousAndConductionTimesByHand)
{
  EXPECT_DOUBLE_EQ(mt::viscous_time(0.25, 0.5), 0.5);
  EXPECT_EQ(mt::viscous_time(0.25, 0.), std::numeric_limits<double>::infinity());
  /* m = 2, c_p = 3, k_s = 4, R = 0.5: 2 * 3 / (2 * 4 * 0.5) = 1.5 */
  EXPECT_DOUBLE_EQ(mt::conduction_time(2., 3., 4., 0.5), 1.5);
  EXPECT_EQ(mt::conduction_time(2., 3., 0., 0.5), std::numeric_limits<double>::infinity());
  EXPECT_REL(mt::sphere_density(4. / 3. * kPiT * 8., 2.), 1., 1e-14);
}

TEST(TimestepGuards, JudgeUsesTheStatedFractions)
{
  const mt::Guard g = {"t", 0.2, 0.5};
  EXPECT_EQ(mt::judge(0.19, 1., g), mt::Verdict::OK);
  EXPECT_EQ(mt::judge(0.2, 1., g), mt::Verdict::OK);
  EXPECT_EQ(mt::judge(0.21, 1., g), mt::Verdict::WARN);
  EXPECT_EQ(mt::judge(0.5, 1., g), mt::Verdict::WARN);
  EXPECT_EQ(mt::judge(0.51, 1., g), mt::Verdict::ERROR);
  EXPECT_EQ(mt::judge(1e9, std::numeric_limits<double>::infinity(), g), mt::Verdict::OK);
  EXPECT_EQ(mt::judge(std::nan(""), 1., g), mt::Verdict::ERROR);
  EXPECT_LT(mt::kHertzGuard.warn_fraction, mt::kHertzGuard.error_fraction);
  EXPECT_LT(mt::kViscousGuard.warn_fraction, mt::kViscousGuard.error_fraction);
  EXPECT_LT(mt::kConductionGuard.warn_fraction, mt::kConductionGuard.error_fraction);
}

namespace {

/* relative velocity of two equal grains (mass m each) under the drag -zeta v,
 * advanced by explicit Euler on each grain: the sign of v after n steps */
int drag_sign_changes(double m, double zeta, double dt, int n)
{
  double vi = 1., vj = 0.;
  int changes = 0;
  double last = vi - vj;
  for (int s = 0; s < n; s++) {
    const double f = -zeta * (vi - vj);  /* on i; -f on j */
    vi += f / m * dt;
    vj -= f / m * dt;
    if ((vi - vj) * last < 0.) changes++;
    last = vi - vj;
  }
  return changes;
}

/* two equal grains (m, c_p) through one contact of radius R (Q = 2 a k_s dtheta),
 * explicit Euler: sign changes of the temperature difference */
int exchange_sign_changes(double m, double cp, double k, double R, double dt, int n)
{
  double ti = 1., tj = 0.;
  int changes = 0;
  double last = ti - tj;
  for (int s = 0; s < n; s++) {
    const double q = meltable::heat::contact_conductance(R, k, k) * (tj - ti);
    ti += q * dt / (m * cp);
    tj -= q * dt / (m * cp);
    if ((ti - tj) * last < 0.) changes++;
    last = ti - tj;
  }
  return changes;
}

}  // namespace

TEST(TimestepGuards, ViscousErrorIsWhereExplicitDragReversesTheVelocity)
{
  const double R = 0.4, m = 4. / 3. * kPiT * R * R * R, eta = 0.3;
  const double zeta = meltable::contact::melt_viscous_coefficient(eta, 0.5 * R, 1.0);
  const double t_v = mt::viscous_time(0.5 * m, zeta);
  EXPECT_EQ(drag_sign_changes(m, zeta, 0.99 * mt::kViscousGuard.error_fraction * t_v, 50), 0);
  EXPECT_GT(drag_sign_changes(m, zeta, 1.01 * mt::kViscousGuard.error_fraction * t_v, 50), 10);
}

TEST(TimestepGuards, ConductionErrorIsWhereExplicitExchangeOscillates)
{
  const double R = 0.4, m = 4. / 3. * kPiT * R * R * R, cp = 2.5, k = 30.;
  const double t_k = mt::conduction_time(m, cp, k, R);
  EXPECT_EQ(exchange_sign_changes(m, cp, k, R, 0.99 * mt::kConductionGuard.error_fraction * t_k, 50), 0);
  EXPECT_GT(exchange_sign_changes(m, cp, k, R, 1.01 * mt::kConductionGuard.error_fraction * t_k, 50), 10);
  /* at the warning, five such contacts on each of two grains still relax monotonically */
  const double dt = mt::kConductionGuard.warn_fraction * t_k;
  EXPECT_GE(1. - 2. * 5. * dt / t_k, 0.);
}

/* grain_fault: a finite velocity and temperature, and |v| dt <= 0.2 R; NaN and
 * infinity caught in either, the velocity first. */
TEST(GrainFault, FiniteAndWithinTravel)
{
  namespace mt = meltable::timestep;
  const double R = 0.5, dt = 1e-3;
  const double slow[3] = {3., 4., 0.};          /* |v| dt = 5e-3 = 0.01 R */
  EXPECT_EQ(mt::grain_fault(slow, 1.2, R, dt), mt::GrainFault::NONE);
  const double edge[3] = {0., 0., 0.2 * R / dt};
  EXPECT_EQ(mt::grain_fault(edge, 1.2, R, dt), mt::GrainFault::NONE);
  const double fast[3] = {0., 0., 1.001 * 0.2 * R / dt};
  EXPECT_EQ(mt::grain_fault(fast, 1.2, R, dt), mt::GrainFault::TOO_FAST);
  const double nan_v[3] = {std::nan(""), 0., 0.}, inf_v[3] = {0., INFINITY, 0.};
  EXPECT_EQ(mt::grain_fault(nan_v, 1.2, R, dt), mt::GrainFault::VELOCITY_NOT_FINITE);
  EXPECT_EQ(mt::grain_fault(inf_v, std::nan(""), R, dt), mt::GrainFault::VELOCITY_NOT_FINITE);
  EXPECT_EQ(mt::grain_fault(slow, std::nan(""), R, dt), mt::GrainFault::TEMPERATURE_NOT_FINITE);
  EXPECT_EQ(mt::grain_fault(slow, -INFINITY, R, dt), mt::GrainFault::TEMPERATURE_NOT_FINITE);
}
