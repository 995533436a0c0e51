/* Unit tests of src_meltable/meltable_heat_kernel.h against closed forms.
 * Equations: docs/model.md section 1 (V_m), 4 (conduction, wall
 * loss), 5 (phase change, paper Eq. 2), 6 (bonding, paper Eq. 5);
 * Gan, Rognon & Einav 2012.  Every expected value is written out here. */
#include <gtest/gtest.h>

#include "test_helpers.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "meltable_heat_kernel.h"

namespace mh = meltable::heat;

using meltable_test::kPiT;
using meltable_test::eq3_force;

namespace {

/* |actual - expected| <= rtol |expected| */
double sphere_vol(double R) { return 4. / 3. * kPiT * std::pow(R, 3.); }

/* V_m = 4/3 pi (R^3 - (R-D)^3), expanded (no cancellation for small D). */
double vm_ref(double R, double D) { return 4. / 3. * kPiT * D * (3. * R * R - 3. * R * D + D * D); }

/* Section 5 as an enthalpy inverse: the state holding heat content
 * H = C theta + rhoL Vm (solid / melting at theta_m / superheated). */
mh::PhaseState state_of_enthalpy(double H, double C, double rhoL, double V, double tm)
{
  const double Hs = C * tm, Hl = C * tm + rhoL * V;
  if (H <= Hs) return {H / C, 0.};
  if (H < Hl) return {tm, (H - Hs) / rhoL};
  return {tm + (H - Hl) / C, V};
}

/* Section 5 invariants as a predicate. */
bool phase_ok(const mh::PhaseState &s, double V, double tm)
{
  if (!(s.Vm >= 0. && s.Vm <= V)) return false;
  if (s.Vm > 0. && s.Vm < V && s.theta != tm) return false;
  if (s.Vm <= 0. && s.theta > tm) return false;
  if (s.Vm >= V && s.theta < tm) return false;
  return true;
}

/* Section 5 invariants for a state. */
void expect_phase_invariants(const mh::PhaseState &s, double V, double tm)
{
  EXPECT_GE(s.Vm, 0.);
  EXPECT_LE(s.Vm, V);
  if (s.Vm > 0. && s.Vm < V) {
    EXPECT_EQ(s.theta, tm) << "partly molten off theta_m by " << s.theta - tm << ", Vm=" << s.Vm;
  }
  if (s.Vm <= 0.) {
    EXPECT_LE(s.theta, tm) << "solid above theta_m by " << s.theta - tm;
  }
  if (s.Vm >= V) {
    EXPECT_GE(s.theta, tm) << "melt below theta_m by " << tm - s.theta;
  }
}

}  // namespace

/* ---------------- section 4: conduction ---------------- */

TEST(HeatConductance, HarmonicMeanClosedForm)
{
  /* k* = 2 k_i k_j / (k_i + k_j); 2, 6 -> 3; G = 2 a k* */
  EXPECT_DOUBLE_EQ(mh::contact_conductance(0.3, 2., 6.), 2. * 0.3 * 3.);
  EXPECT_DOUBLE_EQ(mh::contact_conductance(0.3, 6., 2.), 1.8);
  std::mt19937_64 g(11);
  std::uniform_real_distribution<double> lk(-3., 3.), la(-6., -1.);
  for (int i = 0; i < 1000; ++i) {
    const double a = std::pow(10., la(g)), ki = std::pow(10., lk(g)), kj = std::pow(10., lk(g));
    const double kstar = 1. / (0.5 * (1. / ki + 1. / kj));
    const double G = mh::contact_conductance(a, ki, kj);
    EXPECT_REL(G, 2. * a * kstar, 1e-13);
    EXPECT_EQ(G, mh::contact_conductance(a, kj, ki));
    /* harmonic mean lies between min and max, below the arithmetic mean */
    EXPECT_LE(G, 2. * a * 0.5 * (ki + kj) * (1. + 1e-15));
    EXPECT_GE(G, 2. * a * std::min(ki, kj) * (1. - 1e-15));
  }
}

TEST(HeatConductance, EqualConductivitiesGiveTwoAK)
{
  for (double a : {1e-6, 0.01, 0.37, 2.5})
    for (double k : {1e-3, 0.8, 2.9, 400.}) EXPECT_REL(mh::contact_conductance(a, k, k), 2. * a * k, 1e-15);
  /* Q_ij = G (theta_j - theta_i) into i; 2 a k = 2*0.1*3 = 0.6 -> 0.6*50 = 30 */
  EXPECT_REL(mh::contact_conductance(0.1, 3., 3.) * (350. - 300.), 30., 1e-14);
}

TEST(HeatConductance, ZeroCases)
{
  EXPECT_EQ(mh::contact_conductance(0., 2., 3.), 0.);
  EXPECT_EQ(mh::contact_conductance(0.2, 0., 3.), 0.);
  EXPECT_EQ(mh::contact_conductance(0.2, 3., 0.), 0.);
  EXPECT_EQ(mh::contact_conductance(0.2, 0., 0.), 0.); /* no 0/0 */
  EXPECT_FALSE(std::isnan(mh::contact_conductance(0.2, 0., 0.)));
}

/* ---------------- section 1: melt layer geometry ---------------- */

TEST(HeatMeltGeometry, MeltVolumeClosedForm)
{
  /* V_m = 4/3 pi D (3R^2 - 3RD + D^2); R=1, D=1/2 -> 7/6 pi */
  EXPECT_REL(mh::melt_volume(1., 0.5), 7. / 6. * kPiT, 1e-14);
  EXPECT_REL(mh::melt_volume(2., 1.), 4. / 3. * kPiT * 7., 1e-14);
  std::mt19937_64 g(12);
  std::uniform_real_distribution<double> lr(-4., 2.), f(1e-3, 1.);
  for (int i = 0; i < 2000; ++i) {
    const double R = std::pow(10., lr(g)), D = f(g) * R;
    EXPECT_REL(mh::melt_volume(R, D), vm_ref(R, D), 1e-12);
  }
}

TEST(HeatMeltGeometry, MeltThicknessClosedForm)
{
  /* V_m = f V  ->  D = R (1 - (1 - f)^(1/3)); f = 7/8 -> D = R/2 */
  EXPECT_REL(mh::melt_thickness(2., 7. / 8. * sphere_vol(2.)), 1., 1e-14);
  EXPECT_REL(mh::melt_thickness(1., 19. / 27. * sphere_vol(1.)), 1. / 3. * 1., 1e-13); /* (1-f)=8/27 */
  std::mt19937_64 g(13);
  std::uniform_real_distribution<double> lr(-4., 2.), ff(1e-3, 0.97);
  for (int i = 0; i < 2000; ++i) {
    const double R = std::pow(10., lr(g)), fr = ff(g);
    EXPECT_REL(mh::melt_thickness(R, fr * sphere_vol(R)), R * (1. - std::pow(1. - fr, 1. / 3.)), 1e-12);
  }
}

TEST(HeatMeltGeometry, RoundTrip)
{
  /* D -> V_m -> D and V_m -> D -> V_m; D/R <= 0.95 since dD/dV_m = 1/(4 pi R_s^2)
   * makes D(V_m) ill-conditioned as R_s -> 0 (section 1) */
  std::mt19937_64 g(14);
  std::uniform_real_distribution<double> lr(-4., 2.), fd(1e-3, 0.95), fv(1e-3, 0.97);
  for (int i = 0; i < 5000; ++i) {
    const double R = std::pow(10., lr(g));
    const double D = fd(g) * R;
    EXPECT_REL(mh::melt_thickness(R, mh::melt_volume(R, D)), D, 1e-12);
    const double Vm = fv(g) * sphere_vol(R);
    EXPECT_REL(mh::melt_volume(R, mh::melt_thickness(R, Vm)), Vm, 1e-12);
  }
}

TEST(HeatMeltGeometry, DerivativeIsCoreArea)
{
  /* section 1: dV_m/dD = 4 pi R_s^2 (central differences) */
  for (double R : {0.01, 1., 3.})
    for (double fr : {0.1, 0.4, 0.8}) {
      const double D = fr * R, h = 1e-5 * R, Rs = R - D;
      const double dV = (mh::melt_volume(R, D + h) - mh::melt_volume(R, D - h)) / (2. * h);
      EXPECT_REL(dV, 4. * kPiT * Rs * Rs, 1e-8);
    }
}

TEST(HeatMeltGeometry, LimitsAndClipping)
{
  std::mt19937_64 g(15);
  std::uniform_real_distribution<double> lr(-4., 2.);
  for (int i = 0; i < 2000; ++i) {
    const double R = std::pow(10., lr(g)), V = sphere_vol(R);
    EXPECT_EQ(mh::melt_volume(R, 0.), 0.);
    EXPECT_REL(mh::melt_volume(R, R), V, 1e-14);
    EXPECT_REL(mh::sphere_volume(R), V, 1e-15);
    EXPECT_EQ(mh::melt_thickness(R, 1.5 * V), R);
    EXPECT_EQ(mh::melt_thickness(R, 1e300), R);
    EXPECT_EQ(mh::melt_thickness(R, -0.1 * V), 0.);
    const double Dn = mh::melt_thickness(R, -1e-20 * V);
    EXPECT_GE(Dn, 0.);
    EXPECT_LE(Dn, R);
  }
}

/* A solid grain (V_m = 0, as add_heat leaves it) has no melt layer:
 * D = 0 exactly, else D_i + D_j > 0 makes the contact melt-involved
 * (section 2) and removes its friction. */
TEST(HeatMeltGeometry, SolidGrainHasZeroThickness)
{
  std::mt19937_64 g(16);
  std::uniform_real_distribution<double> lr(-4., 2.);
  EXPECT_EQ(mh::melt_thickness(26.64295761161566, 0.), 0.);
  for (int i = 0; i < 2000; ++i) {
    const double R = std::pow(10., lr(g));
    EXPECT_EQ(mh::melt_thickness(R, 0.), 0.) << "R=" << R;
  }
}

/* A fully molten grain (V_m = V = sphere_volume(R), as add_heat sets it)
 * has no solid core: D = R exactly, so delta_s <= 0 (section 2). */
TEST(HeatMeltGeometry, FullyMoltenGrainHasNoCore)
{
  std::mt19937_64 g(17);
  std::uniform_real_distribution<double> lr(-4., 2.);
  const double R0 = 1.0129962898902958;
  EXPECT_EQ(mh::melt_thickness(R0, mh::sphere_volume(R0)), R0) << "core R_s/R = "
      << (R0 - mh::melt_thickness(R0, mh::sphere_volume(R0))) / R0;
  int bad = 0;
  double worst = 0.;
  for (int i = 0; i < 2000; ++i) {
    const double R = std::pow(10., lr(g)), D = mh::melt_thickness(R, mh::sphere_volume(R));
    if (D != R) ++bad;
    worst = std::max(worst, (R - D) / R);
  }
  EXPECT_EQ(bad, 0) << "of 2000 radii; largest core left R_s/R = " << worst;
}

/* Thin first melt layers (D << R): both directions to 1e-12 relative,
 * and V_m > 0 <=> D > 0. */
TEST(HeatMeltGeometry, ThinLayerRelativeAccuracy)
{
  double errV = 0., errD = 0., fV = 0., fD = 0.;
  int zeroD = 0, zeroV = 0;
  for (double R : {1e-3, 0.7, 1.3, 26.6})
    for (double fr : {1e-4, 1e-6, 1e-8, 1e-10, 1e-12, 1e-15, 1e-17}) {
      const double D = fr * R, Vm = vm_ref(R, D);
      const double eV = std::fabs(mh::melt_volume(R, D) - Vm) / Vm;
      const double eD = std::fabs(mh::melt_thickness(R, Vm) - D) / D;
      if (eV > errV) { errV = eV; fV = fr; }
      if (eD > errD) { errD = eD; fD = fr; }
      zeroD += mh::melt_thickness(R, Vm) <= 0.;
      zeroV += mh::melt_volume(R, D) <= 0.;
    }
  EXPECT_LE(errV, 1e-12) << "melt_volume worst relative error at D/R = " << fV;
  EXPECT_LE(errD, 1e-12) << "melt_thickness worst relative error at D/R = " << fD;
  EXPECT_EQ(zeroD, 0) << "cases with melt present but D = 0";
  EXPECT_EQ(zeroV, 0) << "cases with a layer but V_m = 0";
}

/* ---------------- section 5: phase change ---------------- */

/* C = 2, rhoL = 3, V = 5, theta_m = 10: sensible 2/K, latent 15 in all. */
TEST(HeatAddHeat, HandComputedSplits)
{
  const double C = 2., rL = 3., V = 5., tm = 10.;
  struct Case { double th0, vm0, E, th, vm; };
  const Case cases[] = {
    /* solid at 4 (12 to reach theta_m) */
    {4., 0., 6., 7., 0.},        {4., 0., 12., 10., 0.},
    {4., 0., 20., 10., 8. / 3.}, {4., 0., 27., 10., 5.},
    {4., 0., 33., 13., 5.},      {4., 0., -4., 2., 0.},
    /* partly molten, Vm = 2 (latent 6 stored, 9 of room) */
    {10., 2., 3., 10., 3.},      {10., 2., 9., 10., 5.},
    {10., 2., 13., 12., 5.},     {10., 2., -3., 10., 1.},
    {10., 2., -6., 10., 0.},     {10., 2., -10., 8., 0.},
    /* superheated at 13 (6 above theta_m, 15 latent) */
    {13., 5., 4., 15., 5.},      {13., 5., -4., 11., 5.},
    {13., 5., -6., 10., 5.},     {13., 5., -12., 10., 3.},
    {13., 5., -21., 10., 0.},    {13., 5., -25., 8., 0.},
    /* boundary states: solid at theta_m, molten at theta_m */
    {10., 0., 4.5, 10., 1.5},    {10., 0., -4., 8., 0.},
    {10., 5., 2., 11., 5.},      {10., 5., -4.5, 10., 3.5},
  };
  for (const Case &c : cases) {
    const mh::PhaseState s = mh::add_heat({c.th0, c.vm0}, c.E, C, rL, V, tm);
    EXPECT_NEAR(s.theta, c.th, 1e-13) << c.th0 << " " << c.vm0 << " E=" << c.E;
    EXPECT_NEAR(s.Vm, c.vm, 1e-13) << c.th0 << " " << c.vm0 << " E=" << c.E;
    EXPECT_NEAR(mh::heat_content(s, C, rL) - mh::heat_content({c.th0, c.vm0}, C, rL), c.E, 1e-12);
  }
  /* H = C theta + rhoL Vm */
  EXPECT_DOUBLE_EQ(mh::heat_content({10., 2.}, C, rL), 26.);
}

/* Random states in every regime, energies aimed into every phase:
 * heat content changes by E and the state is the enthalpy inverse. */
TEST(HeatAddHeat, EnergySplitRandomAllTransitions)
{
  std::mt19937_64 g(20240601);
  std::uniform_real_distribution<double> u(0., 1.), lg(-2., 2.);
  int count[5][3] = {};
  for (int it = 0; it < 45000; ++it) {
    const double C = std::pow(10., lg(g)), rL = std::pow(10., lg(g)), V = std::pow(10., lg(g));
    const double tm = -50. + 2000. * u(g), dT = std::pow(10., lg(g));
    const int from = it % 5, to = (it / 5) % 3;
    mh::PhaseState s0;
    switch (from) {
      case 0: s0 = {tm - (0.01 + u(g)) * dT, 0.}; break;         /* solid below */
      case 1: s0 = {tm, 0.}; break;                              /* solid at theta_m */
      case 2: s0 = {tm, (0.01 + 0.98 * u(g)) * V}; break;        /* partly molten */
      case 3: s0 = {tm, V}; break;                               /* molten at theta_m */
      default: s0 = {tm + (0.01 + u(g)) * dT, V}; break;         /* superheated */
    }
    const double Hs = C * tm, Hl = Hs + rL * V, H0 = mh::heat_content(s0, C, rL);
    double Ht;
    if (to == 0) Ht = Hs - C * (0.01 + u(g)) * dT;
    else if (to == 1) Ht = Hs + (0.01 + 0.98 * u(g)) * rL * V;
    else Ht = Hl + C * (0.01 + u(g)) * dT;
    const double E = Ht - H0;
    const mh::PhaseState s = mh::add_heat(s0, E, C, rL, V, tm);
    const mh::PhaseState r = state_of_enthalpy(H0 + E, C, rL, V, tm);
    const double scale = std::fabs(H0) + std::fabs(E) + std::fabs(C * tm) + rL * V;
    EXPECT_NEAR(mh::heat_content(s, C, rL) - H0, E, 1e-12 * scale) << from << "->" << to;
    EXPECT_NEAR(s.theta, r.theta, 1e-12 * scale / C) << from << "->" << to;
    EXPECT_NEAR(s.Vm, r.Vm, 1e-12 * scale / rL) << from << "->" << to;
    expect_phase_invariants(s, V, tm);
    ++count[from][to];
  }
  for (auto &row : count)
    for (int c : row) EXPECT_EQ(c, 3000);
}

/* Small energies that stay within one regime (log-uniform, both signs). */
TEST(HeatAddHeat, EnergySplitSmallSteps)
{
  std::mt19937_64 g(77);
  std::uniform_real_distribution<double> u(0., 1.), le(-12., -3.);
  const double C = 3.1, rL = 0.45, V = 2.2, tm = 640.;
  for (int it = 0; it < 20000; ++it) {
    const int from = it % 3;
    const mh::PhaseState s0 = from == 0 ? mh::PhaseState{tm - 1. - 100. * u(g), 0.}
                            : from == 1 ? mh::PhaseState{tm, (0.1 + 0.8 * u(g)) * V}
                                        : mh::PhaseState{tm + 1. + 100. * u(g), V};
    const double E = (u(g) < 0.5 ? -1. : 1.) * std::pow(10., le(g));
    const mh::PhaseState s = mh::add_heat(s0, E, C, rL, V, tm);
    /* round-off: 1e-12 of E plus a few ulps of the stored values */
    const double H0 = mh::heat_content(s0, C, rL), ulp = 4.5e-16;
    EXPECT_NEAR(mh::heat_content(s, C, rL) - H0, E, 1e-12 * std::fabs(E) + 2. * ulp * std::fabs(H0));
    if (from == 1) {
      EXPECT_EQ(s.theta, tm);
      EXPECT_NEAR(s.Vm - s0.Vm, E / rL, 1e-12 * std::fabs(E / rL) + ulp * V);
    } else {
      EXPECT_EQ(s.Vm, s0.Vm);
      EXPECT_NEAR(s.theta - s0.theta, E / C, 1e-12 * std::fabs(E / C) + ulp * std::fabs(s0.theta));
    }
  }
}

TEST(HeatAddHeat, OneStepSolidToSuperheatAndBack)
{
  const double C = 0.8, rL = 2.4, V = 0.6, tm = 1200., th0 = 300.;
  /* E = C (tm - th0) + rhoL V + C * 50 */
  const double E = C * (tm - th0) + rL * V + C * 50.;
  const mh::PhaseState s = mh::add_heat({th0, 0.}, E, C, rL, V, tm);
  EXPECT_EQ(s.Vm, V);
  EXPECT_REL(s.theta, tm + 50., 1e-13);
  const mh::PhaseState b = mh::add_heat(s, -E, C, rL, V, tm);
  EXPECT_EQ(b.Vm, 0.);
  EXPECT_REL(b.theta, th0, 1e-12);
  /* cooling from 50 above theta_m through all the melt to 25 below */
  const mh::PhaseState c = mh::add_heat({tm + 50., V}, -(C * 75. + rL * V), C, rL, V, tm);
  EXPECT_EQ(c.Vm, 0.);
  EXPECT_REL(c.theta, tm - 25., 1e-13);
}

/* Constant power P per step dt from theta0 < theta_m:
 *   t < t1 = C (tm - theta0)/P : theta = theta0 + P t / C,  Vm = 0
 *   t1 <= t <= t2 = t1 + rhoL V / P : theta = tm, Vm = P (t - t1)/rhoL
 *   t > t2 : Vm = V, theta = tm + P (t - t2) / C */
TEST(HeatAddHeat, ConstantPowerHeating)
{
  const double C = 2.5, rL = 1500., V = 1.3, tm = 1000., th0 = 300., P = 7.3, dt = 0.9;
  const double t1 = C * (tm - th0) / P, t2 = t1 + rL * V / P;
  /* the steps straddle both transitions well inside a step */
  ASSERT_GT(std::fmod(t1, dt), 0.1 * dt);
  ASSERT_LT(std::fmod(t1, dt), 0.9 * dt);
  ASSERT_GT(std::fmod(t2, dt), 0.1 * dt);
  ASSERT_LT(std::fmod(t2, dt), 0.9 * dt);
  mh::PhaseState s{th0, 0.};
  const double H0 = mh::heat_content(s, C, rL);
  int n_solid = 0, n_melt = 0, n_super = 0;
  for (int n = 1; n <= 800; ++n) {
    s = mh::add_heat(s, P * dt, C, rL, V, tm);
    const double t = n * dt;
    if (t < t1) {
      ++n_solid;
      EXPECT_EQ(s.Vm, 0.) << n;
      EXPECT_REL(s.theta, th0 + P * t / C, 1e-9) << n;
      EXPECT_LT(s.theta, tm);
    } else if (t <= t2) {
      ++n_melt;
      EXPECT_EQ(s.theta, tm) << n;
      EXPECT_REL(s.Vm, P * (t - t1) / rL, 1e-9) << n;
      EXPECT_LT(s.Vm, V);
    } else {
      ++n_super;
      EXPECT_EQ(s.Vm, V) << n;
      EXPECT_REL(s.theta, tm + P * (t - t2) / C, 1e-9) << n;
    }
    EXPECT_REL(mh::heat_content(s, C, rL), H0 + n * P * dt, 1e-12) << n;
    expect_phase_invariants(s, V, tm);
  }
  EXPECT_EQ(n_solid, static_cast<int>(t1 / dt));
  EXPECT_EQ(n_solid + n_melt, static_cast<int>(t2 / dt));
  EXPECT_GT(n_super, 100);
}

/* Constant sink P from superheated theta_s: theta falls to tm at
 * t1 = C (theta_s - tm)/P, then Vm = V - P (t - t1)/rhoL until
 * t2 = t1 + rhoL V / P, then theta = tm - P (t - t2)/C. */
TEST(HeatAddHeat, ConstantSinkCooling)
{
  const double C = 2.5, rL = 1500., V = 1.3, tm = 1000., ths = 1400., P = 7.3, dt = 0.7;
  const double t1 = C * (ths - tm) / P, t2 = t1 + rL * V / P;
  ASSERT_GT(std::fmod(t1, dt), 0.1 * dt);
  ASSERT_LT(std::fmod(t1, dt), 0.9 * dt);
  ASSERT_GT(std::fmod(t2, dt), 0.1 * dt);
  ASSERT_LT(std::fmod(t2, dt), 0.9 * dt);
  mh::PhaseState s{ths, V};
  const double H0 = mh::heat_content(s, C, rL);
  int n_super = 0, n_melt = 0, n_solid = 0;
  for (int n = 1; n <= 800; ++n) {
    s = mh::add_heat(s, -P * dt, C, rL, V, tm);
    const double t = n * dt;
    if (t < t1) {
      ++n_super;
      EXPECT_EQ(s.Vm, V) << n;
      EXPECT_REL(s.theta, ths - P * t / C, 1e-9) << n;
      EXPECT_GT(s.theta, tm);
    } else if (t <= t2) {
      ++n_melt;
      EXPECT_EQ(s.theta, tm) << n;
      EXPECT_REL(s.Vm, V - P * (t - t1) / rL, 1e-9) << n;
      EXPECT_GT(s.Vm, 0.);
    } else {
      ++n_solid;
      EXPECT_EQ(s.Vm, 0.) << n;
      EXPECT_REL(s.theta, tm - P * (t - t2) / C, 1e-9) << n;
    }
    EXPECT_REL(mh::heat_content(s, C, rL), H0 - n * P * dt, 1e-12) << n;
    expect_phase_invariants(s, V, tm);
  }
  EXPECT_EQ(n_super, static_cast<int>(t1 / dt));
  EXPECT_EQ(n_super + n_melt, static_cast<int>(t2 / dt));
  EXPECT_GT(n_solid, 100);
  EXPECT_GT(s.theta, 0.);
}

/* Random walk of energies of both signs across all regimes. */
TEST(HeatAddHeat, InvariantsAndLedgerRandomWalk)
{
  std::mt19937_64 g(4242);
  std::normal_distribution<double> nd(0., 1.);
  const double C = 1.7, rL = 5.3, V = 0.9, tm = 820., th0 = 780.;
  mh::PhaseState s{th0, 0.};
  double H = mh::heat_content(s, C, rL);
  int seen_mixed = 0, seen_super = 0, seen_solid = 0;
  for (int n = 0; n < 200000; ++n) {
    /* drift keeps the walk around the melting range */
    const double Hmid = C * tm + 0.5 * rL * V;
    const double E = 0.4 * rL * V * nd(g) + 0.001 * (Hmid - H);
    s = mh::add_heat(s, E, C, rL, V, tm);
    H += E;
    EXPECT_NEAR(mh::heat_content(s, C, rL), H, 1e-12 * std::fabs(H));
    expect_phase_invariants(s, V, tm);
    if (s.Vm > 0. && s.Vm < V) ++seen_mixed;
    else if (s.Vm >= V) ++seen_super;
    else ++seen_solid;
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_GT(seen_mixed, 1000);
  EXPECT_GT(seen_super, 1000);
  EXPECT_GT(seen_solid, 1000);
}

TEST(HeatAddHeat, ZeroEnergyLeavesStateUnchanged)
{
  const double C = 2., rL = 3., V = 5., tm = 10.;
  const mh::PhaseState states[] = {{4., 0.}, {10., 0.}, {10., 2.}, {10., 5.}, {13., 5.}, {-7., 0.}};
  for (const mh::PhaseState &s0 : states)
    for (double E : {0., -0.}) {
      const mh::PhaseState s = mh::add_heat(s0, E, C, rL, V, tm);
      EXPECT_EQ(s.theta, s0.theta);
      EXPECT_EQ(s.Vm, s0.Vm);
    }
}

/* Energies within a few ulps of a phase boundary: the invariants must
 * hold exactly (no Vm < 0 or > V, no solid above or melt below theta_m,
 * no partly molten grain off theta_m on the next step). */
TEST(HeatAddHeat, InvariantsAtPhaseBoundaries)
{
  /* Case found by search: E = C (tm - theta) exactly. */
  {
    const double C = 0.1, rL = 0.7, V = 5.9, tm = 1.;
    const mh::PhaseState s = mh::add_heat({0.18, 0.}, C * (tm - 0.18), C, rL, V, tm);
    expect_phase_invariants(s, V, tm);
    expect_phase_invariants(mh::add_heat(s, 0.01, C, rL, V, tm), V, tm);
  }
  std::mt19937_64 g(99);
  std::uniform_real_distribution<double> u(0., 1.);
  const char *name[4] = {"reach theta_m", "melt all", "freeze all", "lose superheat"};
  int bad[4] = {}, bad_next[4] = {};
  for (int it = 0; it < 20000; ++it) {
    const double C = 0.1 + 10. * u(g), rL = 0.1 + 10. * u(g), V = 0.1 + 10. * u(g), tm = -5. + 10. * u(g);
    const int kind = it % 4;
    mh::PhaseState s0;
    double Eb;
    switch (kind) {
      case 0: s0 = {tm - 5. * u(g), 0.}; Eb = C * (tm - s0.theta); break;
      case 1: s0 = {tm, V * u(g)}; Eb = rL * (V - s0.Vm); break;
      case 2: s0 = {tm, V * u(g)}; Eb = -rL * s0.Vm; break;
      default: s0 = {tm + 5. * u(g), V}; Eb = -C * (s0.theta - tm); break;
    }
    const double sgn = Eb > 0. ? 1. : -1., H0 = mh::heat_content(s0, C, rL);
    double E = Eb;
    for (int k = 0; k < 3; ++k) E = std::nextafter(E, 0.);
    for (int k = 0; k < 7; ++k, E = std::nextafter(E, 2. * Eb)) {
      const mh::PhaseState s = mh::add_heat(s0, E, C, rL, V, tm);
      bad[kind] += !phase_ok(s, V, tm);
      bad_next[kind] += !phase_ok(mh::add_heat(s, sgn * 0.01 * rL * V, C, rL, V, tm), V, tm) ||
                        !phase_ok(mh::add_heat(s, -sgn * 0.01 * rL * V, C, rL, V, tm), V, tm);
      EXPECT_NEAR(mh::heat_content(s, C, rL) - H0, E, 1e-12 * (std::fabs(H0) + std::fabs(E) + C * std::fabs(tm)));
    }
  }
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(bad[k], 0) << name[k] << ": of 35000 steps, states off the invariants";
    EXPECT_EQ(bad_next[k], 0) << name[k] << ": of 35000, next step off the invariants";
  }
}

/* ---------------- section 6: bonding, paper Eq. 5 ---------------- */

TEST(HeatBond, GrowsByFreezing)
{
  /* d delta_b = -(dD_i + dD_j): 0 - (-1e-4 - 2e-4) = 3e-4 */
  EXPECT_REL(mh::bond_overlap_update(0., -1e-4, -2e-4, 1e-3), 3e-4, 1e-14);
  EXPECT_REL(mh::bond_overlap_update(2e-4, -1e-4, 0., 1e-3), 3e-4, 1e-14);
  EXPECT_REL(mh::bond_overlap_update(2e-4, 0., 0., 1e-3), 2e-4, 1e-15);
}

TEST(HeatBond, ShrinksByMelting)
{
  EXPECT_REL(mh::bond_overlap_update(5e-4, 1e-4, 0.5e-4, 1e-3), 3.5e-4, 1e-14);
  /* one layer freezes, the other melts more */
  EXPECT_REL(mh::bond_overlap_update(5e-4, -1e-4, 3e-4, 1e-3), 3e-4, 1e-14);
}

TEST(HeatBond, ClipsAtZeroAndAtSolidOverlap)
{
  EXPECT_EQ(mh::bond_overlap_update(1e-4, 2e-4, 1e-4, 1e-3), 0.);
  EXPECT_EQ(mh::bond_overlap_update(0., 1e-4, 1e-4, 1e-3), 0.);
  EXPECT_EQ(mh::bond_overlap_update(9e-4, -2e-4, -1e-4, 1e-3), 1e-3);
  EXPECT_EQ(mh::bond_overlap_update(0., -2e-3, -1e-3, 1e-3), 1e-3);
  /* random: min(delta_s, delta_b - dD_i - dD_j) for freezing from delta_b <= delta_s */
  std::mt19937_64 g(31);
  std::uniform_real_distribution<double> u(0., 1.);
  for (int i = 0; i < 1000; ++i) {
    const double ds = 1e-3 * u(g), db = ds * u(g), dDi = -1e-3 * u(g), dDj = -1e-3 * u(g);
    EXPECT_NEAR(mh::bond_overlap_update(db, dDi, dDj, ds), std::min(ds, db - dDi - dDj), 1e-18);
    const double mi = 1e-3 * u(g), mj = 1e-3 * u(g); /* re-melting */
    EXPECT_NEAR(mh::bond_overlap_update(db, mi, mj, ds), std::max(0., db - mi - mj), 1e-18);
  }
}

/* No solid contact (delta_s <= 0): freezing forms no bond (section 6). */
TEST(HeatBond, NoBondFormsWithoutSolidContact)
{
  for (double ds : {0., -0., -1e-5, -1.}) {
    EXPECT_EQ(mh::bond_overlap_update(0., -1e-4, -1e-4, ds), 0.);
    EXPECT_EQ(mh::bond_overlap_update(0., -1e-4, 0., ds), 0.);
    EXPECT_EQ(mh::bond_overlap_update(0., 1e-4, 1e-4, ds), 0.);
  }
}

/* A formed bond is removed only by breakage (section 3): geometry alone
 * (delta_s < delta_b: tension branch of Eq. 3, even delta_s <= 0) keeps it
 * when the melt does not change; freezing never shrinks it; re-melting does. */
TEST(HeatBond, BondInTensionKeptUntilBrokenOrRemelted)
{
  EXPECT_EQ(mh::bond_overlap_update(2e-3, 0., 0., 1e-3), 2e-3);
  EXPECT_EQ(mh::bond_overlap_update(5e-4, 0., 0., -1e-5), 5e-4);
  EXPECT_GE(mh::bond_overlap_update(5e-4, -1e-4, -1e-4, -1e-5), 5e-4);
  EXPECT_GE(mh::bond_overlap_update(2e-3, -1e-4, 0., 1e-3), 2e-3);
  EXPECT_LE(mh::bond_overlap_update(2e-3, -1e-4, 0., 1e-3), 2e-3 + 1e-4);
  EXPECT_REL(mh::bond_overlap_update(5e-4, 1e-4, 2e-4, -1e-5), 2e-4, 1e-12);
  EXPECT_EQ(mh::bond_overlap_update(5e-4, 3e-4, 3e-4, -1e-5), 0.);
}

/* Two grains at fixed centre distance freeze under a constant sink;
 * delta_s = delta - D_i - D_j, so Eq. 5 gives delta_b = delta_s - delta_s0
 * throughout (the bond grows within the solid overlap) and delta_b -> D_i0 + D_j0. */
TEST(HeatBond, FreezingTracksSolidOverlap)
{
  const double Ri = 1.0, Rj = 0.8, tm = 900., C = 1.2, rL = 40.;
  const double Vi = sphere_vol(Ri), Vj = sphere_vol(Rj);
  mh::PhaseState si{tm, 0.3 * Vi}, sj{tm, 0.5 * Vj};
  double Di = mh::melt_thickness(Ri, si.Vm), Dj = mh::melt_thickness(Rj, sj.Vm);
  const double Di0 = Di, Dj0 = Dj, delta = Di + Dj + 0.01, ds0 = 0.01;
  double db = 0.;
  for (int n = 0; n < 2000; ++n) {
    si = mh::add_heat(si, -0.07, C, rL, Vi, tm);
    sj = mh::add_heat(sj, -0.05, C, rL, Vj, tm);
    const double Dni = mh::melt_thickness(Ri, si.Vm), Dnj = mh::melt_thickness(Rj, sj.Vm);
    const double ds = delta - Dni - Dnj;
    db = mh::bond_overlap_update(db, Dni - Di, Dnj - Dj, ds);
    Di = Dni;
    Dj = Dnj;
    EXPECT_NEAR(ds - db, ds0, 1e-12) << n;
  }
  EXPECT_EQ(si.Vm, 0.);
  EXPECT_EQ(sj.Vm, 0.);
  EXPECT_NEAR(db, Di0 + Dj0, 1e-12);
}

/* ---------------- section 4: boundary loss ---------------- */

TEST(HeatWall, FluxAboveAmbient)
{
  /* q_b = k (theta - theta0)/h: 2.5 * 50 / 0.02 = 6250 */
  EXPECT_REL(mh::wall_heat_flux(2.5, 350., 300., 0.02), 6250., 1e-14);
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> lu(-3., 3.);
  for (int i = 0; i < 1000; ++i) {
    const double k = std::pow(10., lu(g)), h = std::pow(10., lu(g)), dT = std::pow(10., lu(g)), t0 = 100. * lu(g);
    EXPECT_REL(mh::wall_heat_flux(k, t0 + dT, t0, h), k * ((t0 + dT) - t0) / h, 1e-13);
    EXPECT_GT(mh::wall_heat_flux(k, t0 + dT, t0, h), 0.);
  }
}

TEST(HeatWall, ZeroAtOrBelowAmbient)
{
  EXPECT_EQ(mh::wall_heat_flux(2.5, 300., 300., 0.02), 0.);
  EXPECT_EQ(mh::wall_heat_flux(2.5, 299.9, 300., 0.02), 0.);
  EXPECT_EQ(mh::wall_heat_flux(2.5, -1e9, 300., 0.02), 0.);
  EXPECT_EQ(mh::wall_heat_flux(2.5, std::nextafter(300., 0.), 300., 0.02), 0.);
  EXPECT_GT(mh::wall_heat_flux(2.5, std::nextafter(300., 1e9), 300., 0.02), 0.);
}

TEST(BondOverlap, BrokenBondWithFrozenReference)
{
  /* delta_b = -r: a broken bond whose frozen overlap r is the reference.
   * Freezing bonds it again from r on (within delta_s); melting shrinks r;
   * no change without a melt change; no bond while the cores are open */
  EXPECT_REL(mh::bond_overlap_update(-2e-4, -1e-4, 0., 1e-3), 3e-4, 1e-14);
  EXPECT_EQ(mh::bond_overlap_update(-2e-4, -1e-3, 0., 5e-4), 5e-4);
  EXPECT_REL(mh::bond_overlap_update(-2e-4, 0.5e-4, 0., 1e-3), -1.5e-4, 1e-14);
  EXPECT_EQ(mh::bond_overlap_update(-2e-4, 3e-4, 0., 1e-3), 0.);
  EXPECT_EQ(mh::bond_overlap_update(-2e-4, 0., 0., 1e-3), -2e-4);
  EXPECT_EQ(mh::bond_overlap_update(-2e-4, -1e-4, 0., 1e-4), -2e-4);
}

TEST(ContactHeatTally, SplitAndWhatLandsOnThisRank)
{
  /* grains 0 and 1 local, grain 2 a ghost (nlocal = 2): a local pair books
   * share_i and 1 - share_i of the power, a pair with a ghost only grain
   * i's share; share_on_this_rank is the booked sum over the power */
  for (const double share : {0., 0.5, 1.}) {
    for (const int j : {1, 2}) {
      double power[3] = {0., 0., 0.};
      mh::tally_contact_heat(power, 0, j, 2, share, 8.);
      EXPECT_EQ(power[0], share * 8.);
      EXPECT_EQ(power[j], j == 1 ? (1. - share) * 8. : 0.);
      EXPECT_EQ(power[0] + power[1], 8. * mh::share_on_this_rank(j, 2, share));
    }
  }
}
