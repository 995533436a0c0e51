/* meltable: the time-step guards (docs/model.md section 10.28; docs/errors.md
 * "Time step").  Three characteristic times of the smallest grain, each
 * compared with the time step at set-up; pure functions, no LIGGGHTS types.
 *
 *   Hertz contacts   the Rayleigh time  t_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766),
 *                    G = E / (2 (1 + nu)).  The Hertz collision time of two grains
 *                    2.87 (m*^2 / (R* E*^2 v))^(1/5) exceeds t_R at every speed
 *                    well below the elastic wave speed, so t_R bounds it from below
 *                    without a speed.
 *   melt viscosity   the viscous time   t_v = m* / zeta,  zeta = c_vis 6 pi eta R*
 *                    (model section 2.4) for two equal grains (m* = m/2, R* = R/2).
 *                    Explicit integration of F = -zeta v overshoots beyond dt = t_v.
 *   conduction       the conduction time t_k = m c_p / (2 k_s R): the time a grain
 *                    needs to exchange its heat through one contact of the largest
 *                    contact radius a = R (Q = 2 a k_s dtheta, model section 4).
 *                    Explicit Euler multiplies the temperature difference of two
 *                    equal grains joined by it by 1 - 2 dt/t_k each step: it
 *                    oscillates beyond dt = t_k/2 (the error) and grows beyond
 *                    dt = t_k; n such contacts per grain stay monotone below
 *                    dt = t_k/(2n), five of them below the warning's t_k/10.
 *
 * Each guard warns when dt exceeds warn_fraction of its time and stops the
 * run when dt exceeds error_fraction of it. */
#ifndef MELTABLE_TIMESTEP_H
#define MELTABLE_TIMESTEP_H

#include <cmath>
#include <limits>

#include "meltable_math.h"

namespace meltable {
namespace timestep {

struct Guard {
  const char *time_name;  /* how messages name the time */
  double warn_fraction;   /* dt / t above this: a warning */
  double error_fraction;  /* dt / t above this: an error */
};

constexpr Guard kHertzGuard = {"Rayleigh time pi R sqrt(rho/G)/(0.1631 nu + 0.8766)", 0.2, 0.5};
constexpr Guard kViscousGuard = {"viscous time m*/zeta", 0.1, 1.0};
constexpr Guard kConductionGuard = {"conduction time m c_p/(2 k_s R)", 0.1, 0.5};

enum class Verdict { OK, WARN, ERROR };

inline double rayleigh_time(double R, double rho, double E, double nu)
{
  const double G = E / (2. * (1. + nu));
  return kPi * R * std::sqrt(rho / G) / (0.1631 * nu + 0.8766);
}

/* infinite without drag */
inline double viscous_time(double m_eff, double zeta)
{
  return zeta > 0. ? m_eff / zeta : std::numeric_limits<double>::infinity();
}

/* infinite without conduction */
inline double conduction_time(double m, double c_p, double k_s, double R)
{
  return k_s > 0. ? m * c_p / (2. * k_s * R) : std::numeric_limits<double>::infinity();
}

inline double sphere_density(double m, double R) { return m / (4. / 3. * kPi * R * R * R); }

inline Verdict judge(double dt, double t, const Guard &g)
{
  if (!(t < std::numeric_limits<double>::infinity())) return Verdict::OK;
  const double ratio = dt / t;
  if (!(ratio <= g.error_fraction)) return Verdict::ERROR;
  if (ratio > g.warn_fraction) return Verdict::WARN;
  return Verdict::OK;
}

/* A grain's state during a run (docs/model.md 10.28): its velocity and
 * temperature finite, and its travel per step |v| dt at most kMaxTravel of
 * its radius, beyond which contacts are found too late (a time step too
 * large, or a force that blew up).  The first fault found, in this order. */
enum class GrainFault { NONE, VELOCITY_NOT_FINITE, TEMPERATURE_NOT_FINITE, TOO_FAST };
constexpr double kMaxTravel = 0.2;

inline GrainFault grain_fault(const double *v, double theta, double R, double dt)
{
  const double v_sq = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  if (!std::isfinite(v_sq)) return GrainFault::VELOCITY_NOT_FINITE;
  if (!std::isfinite(theta)) return GrainFault::TEMPERATURE_NOT_FINITE;
  const double reach = kMaxTravel * R;
  if (v_sq * dt * dt > reach * reach) return GrainFault::TOO_FAST;
  return GrainFault::NONE;
}

}  // namespace timestep
}  // namespace meltable

#endif
