/* Shared by the unit tests: a relative-tolerance assertion, pi written out
 * independently of the code under test, and Eq. 3 written out by hand (the
 * oracle several test files compare the kernels with). */
#ifndef MELTABLE_TEST_HELPERS_H
#define MELTABLE_TEST_HELPERS_H

#include <gtest/gtest.h>

#include <cmath>

/* |actual - expected| <= rtol |expected| */
#define EXPECT_REL(actual, expected, rtol) EXPECT_NEAR((actual), (expected), (rtol) * std::fabs(expected))

namespace meltable_test {

constexpr double kPiT = 3.14159265358979323846;

/* Eq. 3 written out independently (branches by hand): bonded branch below
 * delta_b, Hertz minus bond above. */
inline double eq3_force(double es, double rs, double ds, double db)
{
  if (db > 0. && ds <= db) return 1.5 * es * std::sqrt(rs * db) * (ds - db);
  if (ds <= 0.) return 0.;
  return es * std::sqrt(rs) * (std::pow(ds, 1.5) - std::pow(db > 0. ? db : 0., 1.5));
}

/* LIGGGHTS's material combinations written out (the styles read LIGGGHTS's
 * own tables, global_properties.cpp): G_eff and the restitution factor of
 * its Hertz damping. */
inline double hertz_geff(double E_i, double nu_i, double E_j, double nu_j)
{
  return 1. / (2. * (2. - nu_i) * (1. + nu_i) / E_i + 2. * (2. - nu_j) * (1. + nu_j) / E_j);
}

inline double restitution_beta(double e)
{
  const double l = std::log(e);
  return l / std::sqrt(l * l + kPiT * kPiT);
}

/* the Coulomb scale of a spring force against mu |F_n| (contact::coulomb_cut) */
#define COULOMB_SCALE(ft, mu, fn) (meltable::contact::coulomb_cut((ft), (mu), (fn)).scale)

}  // namespace meltable_test

#endif
