/* Unit tests of the shear cell's top (src_meltable/meltable_drive.h,
 * docs/model.md section 7): the implicit half kick solves its own equation,
 * the flips fold a tilt as fix deform does, the dashpot's heat, and the
 * height servo's sign and scale. */
#include <gtest/gtest.h>

#include <cmath>

#include "meltable_drive.h"

namespace md = meltable::drive;

static const md::Top kTop{0.3, 0.7, 0.05, 2.0, 1.5, 16.0};   /* kd vd etad mass sigma area */

TEST(Drive, ImplicitHalfKickSolvesItsEquation)
{
  const double h = 0.01, v = 0.2, xd = 1.1, x = 0.4, tau = 0.9;
  const double v1 = md::half_kick_x_implicit(kTop, h, v, xd, x, -tau * kTop.area);
  /* M (v1 - v) = h [A K (xd - x) - tau A - eta A (v1 - vd)], by hand */
  const double rhs = h * (kTop.area * kTop.kd * (xd - x) - tau * kTop.area - kTop.etad * kTop.area * (v1 - kTop.vd));
  EXPECT_NEAR(kTop.mass * (v1 - v), rhs, 1e-15);
  EXPECT_NEAR(md::drive_force(kTop, xd, x, v1) - tau * kTop.area, rhs / h, 1e-13);
}

TEST(Drive, WithoutDashpotTheKickIsExplicit)
{
  md::Top p = kTop;
  p.etad = 0.;
  const double v1 = md::half_kick_x_implicit(p, 0.01, 0.2, 1.1, 0.4, -0.9 * p.area);
  EXPECT_DOUBLE_EQ(v1, 0.2 + 0.01 / p.mass * (p.area * p.kd * 0.7 - 0.9 * p.area));
}

TEST(Drive, DashpotHeatIsTheTrapezoidOfItsPower)
{
  /* eta A u^2 at u = 0.3 and 0.5 over dt = 0.1, by hand */
  EXPECT_NEAR(md::dashpot_heat(kTop, 0.3, 0.5, 0.1), 0.05 * 16.0 * 0.5 * (0.09 + 0.25) * 0.1, 1e-16);
  EXPECT_NEAR(md::dashpot_force(kTop, kTop.vd + 0.3), -0.05 * 16.0 * 0.3, 1e-15);
}

TEST(Drive, FlipsFoldTheTiltLikeFixDeform)
{
  EXPECT_EQ(md::flip_of(2.0, 4.0), 0);
  EXPECT_EQ(md::flip_of(-2.0, 4.0), 0);
  EXPECT_EQ(md::flip_of(2.0000001, 4.0), -1);
  EXPECT_EQ(md::flip_of(-2.0000001, 4.0), 1);
  const double tilt = 2.0000001;
  EXPECT_LE(std::abs(tilt + md::flip_of(tilt, 4.0) * 4.0), 2.0);
}

TEST(Drive, HeightServoGrowsUnderExcessStressAndScalesWithItsTime)
{
  EXPECT_GT(md::height_rate(4.0, 12.0, 10.0, 100.0, 0.5), 0.);
  EXPECT_LT(md::height_rate(4.0, 8.0, 10.0, 100.0, 0.5), 0.);
  EXPECT_EQ(md::height_rate(4.0, 10.0, 10.0, 100.0, 0.5), 0.);
  EXPECT_DOUBLE_EQ(md::height_rate(4.0, 12.0, 10.0, 100.0, 0.5), 4.0 * 2.0 / 50.0);
}

TEST(Drive, HeightScaleMapsTheCellOntoItsNewHeight)
{
  /* a grain at the top face stays at the top face, one at ylo stays there */
  const double h = 6.5, dh = -0.013, s = md::height_scale(h, dh);
  EXPECT_DOUBLE_EQ(h * s, h + dh);
  EXPECT_DOUBLE_EQ(0. * s, 0.);
}
