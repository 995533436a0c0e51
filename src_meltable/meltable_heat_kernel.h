/* meltable: per-grain heat and phase change of Meltable-DEM as pure functions
 * (no LIGGGHTS types; unit-tested in tests/unit/test_heat_kernel.cpp).
 *
 * docs/model.md sections 4-6 (Gan, Rognon & Einav 2012):
 *   conduction  Q_ij = 2 a k_s (theta_j - theta_i)            (section 4)
 *   phase change, per grain, each step                        (section 5)
 *     solid below theta_m:      m c_p dtheta/dt = Qdot
 *     at theta_m, melt present: rho L_m dV_m/dt = Qdot         (paper Eq. 2)
 *     fully molten:             m c_p dtheta/dt = Qdot         (superheat)
 *   bonding by solidification  d delta_b = -(dD_i + dD_j),
 *                              growth capped at delta_s, >= 0  (paper Eq. 5)
 */
#ifndef MELTABLE_HEAT_KERNEL_H
#define MELTABLE_HEAT_KERNEL_H

#include <algorithm>
#include <cmath>

#include "meltable_math.h"

namespace meltable {
namespace heat {

using meltable::kPi;

/* Conductance of a contact, Q_ij = G (theta_j - theta_i) with G = 2 a k_s,
 * a the total contact radius and k_s the harmonic mean of the two
 * conductivities (section 4). */
inline double contact_conductance_of_mean(double a, double k_s) { return 2. * a * k_s; }

inline double contact_conductance(double a, double k_i, double k_j)
{
  return contact_conductance_of_mean(a, harmonic_mean(k_i, k_j));
}

inline double sphere_volume(double R) { return 4. / 3. * kPi * R * R * R; }

/* Molten volume of a grain of radius R with melt thickness D:
 * V_m = 4/3 pi (R^3 - (R - D)^3). */
inline double melt_volume(double R, double D)
{
  const double Rs = R - D;
  return 4. / 3. * kPi * D * (R * R + R * Rs + Rs * Rs);
}

/* Inverse: D = R - (R^3 - 3 V_m / (4 pi))^(1/3), clipped to [0, R]. */
inline double melt_thickness(double R, double Vm)
{
  if (Vm <= 0.) return 0.;   /* exactly 0: a solid grain is not melt-involved */
  if (Vm >= sphere_volume(R)) return R;
  const double x = 3. * Vm / (4. * kPi), core3 = R * R * R - x;
  if (core3 <= 0.) return R;
  const double Rs = std::cbrt(core3);
  const double D = x / (R * R + R * Rs + Rs * Rs);
  return D < 0. ? 0. : (D > R ? R : D);
}

/* State of one grain. */
struct PhaseState {
  double theta;  /* temperature */
  double Vm;     /* molten volume, 0 <= Vm <= V */
};

/* Heat content relative to solid at theta = 0: H = C theta + rho L Vm,
 * C = m c_p, rhoL = rho L_m (energy per molten volume). */
inline double heat_content(const PhaseState &s, double C, double rhoL)
{
  return C * s.theta + rhoL * s.Vm;
}

/* Add the energy E (>0 heating, <0 cooling) to a grain, splitting it exactly
 * across the melting point (section 5): sensible heat up to theta_m, latent
 * heat into melt volume, superheat only when fully molten; on cooling the
 * superheat goes first, then the melt solidifies, then the solid cools.
 * C = m c_p > 0, rhoL = rho L_m > 0, V = grain volume.
 * Afterwards heat_content has changed by E (up to round-off). */
inline PhaseState add_heat(PhaseState s, double E, double C, double rhoL, double V, double theta_m)
{
  if (E > 0.) {
    if (s.Vm < V) {
      if (s.theta < theta_m) {                       /* solid warming */
        const double to_melt = C * (theta_m - s.theta);
        if (E <= to_melt) { s.theta = std::min(s.theta + E / C, theta_m); return s; }
        E -= to_melt;
        s.theta = theta_m;
      }
      const double room = rhoL * (V - s.Vm);         /* melting at theta_m */
      if (E <= room) { s.Vm = std::min(s.Vm + E / rhoL, V); return s; }
      E -= room;
      s.Vm = V;
    }
    s.theta += E / C;                                /* superheated melt */
  } else if (E < 0.) {
    if (s.theta > theta_m) {                         /* superheat goes first */
      const double above = C * (s.theta - theta_m);
      if (-E <= above) { s.theta = std::max(s.theta + E / C, theta_m); return s; }
      E += above;
      s.theta = theta_m;
    }
    if (s.Vm > 0.) {                                 /* solidification at theta_m */
      const double latent = rhoL * s.Vm;
      if (-E <= latent) { s.Vm = std::max(s.Vm + E / rhoL, 0.); return s; }
      E += latent;
      s.Vm = 0.;
    }
    s.theta += E / C;                                /* solid cooling */
  }
  return s;
}

/* Bond overlap update of Eq. 5 for one contact, given the change of the two
 * melt thicknesses this step: delta_b -= dD_i + dD_j.  Freezing (dD < 0)
 * grows the bond, but never beyond the solid overlap (freezing adds no
 * stress), so without solid contact (delta_s <= 0) no bond forms; melting
 * shrinks it down to 0.  A contact whose melt did not change keeps its bond
 * whatever delta_s does (a bond in tension has delta_s < delta_b). */
inline double bond_overlap_update(double delta_b, double dD_i, double dD_j, double delta_s)
{
  const double change = -(dD_i + dD_j);
  if (change == 0.) return delta_b;
  if (delta_b < 0.) {
    /* a broken bond whose frozen overlap r = -delta_b stays the contact's
     * reference (pair keyword broken_bond frozen_reference; docs/model.md
     * section 10): freezing bonds it again from r on, within the solid
     * overlap; melting shrinks r; it stays broken */
    const double r = -delta_b;
    if (change > 0.) return delta_s > r ? std::min(r + change, delta_s) : delta_b;
    const double left = r + change;
    return left > 0. ? -left : 0.;
  }
  double b = delta_b + change;
  if (change > 0.) {
    const double cap = delta_s > delta_b ? delta_s : delta_b;
    if (b > cap) b = cap;
  }
  return b < 0. ? 0. : b;
}

/* A contact without bond state (delta_b = 0, no bond record) whose solid
 * cores overlap neither before nor after a melt change (delta_s <= 0 both
 * times): Eq. 5 leaves delta_b at 0 (bond_overlap_update caps the growth at
 * delta_s) and the elastic energy of the cores (Eq. 3) is 0 before and
 * after, so the change does nothing at the contact. */
inline bool melt_change_is_inert_without_bond(double delta_s_before, double delta_s_after)
{
  return delta_s_before <= 0. && delta_s_after <= 0.;
}

/* Boundary heat loss of one wall face (section 4): q_b = k_s (theta - theta_0)/h
 * per area, never below theta_0 (no heating by the wall). */
inline double wall_heat_flux(double k_s, double theta, double theta0, double h)
{
  return theta > theta0 ? k_s * (theta - theta0) / h : 0.;
}

/* The periodic cell's heat faces (docs/fix_shear_periodic_spring.md): the
 * plane y = ylo, repeated every L_y, cuts conduction.  cell_of is the
 * periodic cell that holds height y (inv_ly = 1/L_y); a pair whose grains
 * lie in different cells straddles the plane.  face_sides gives the sides
 * of the pair's two grains: 1 for the grain below the plane (it touches
 * the cell's top face), 2 for the one above it (the bottom face), 0 for
 * both when the pair does not straddle. */
inline int cell_of(double y, double ylo, double inv_ly)
{
  return static_cast<int>(std::floor((y - ylo) * inv_ly));
}

inline bool face_sides(int cell_i, int cell_j, int &side_i, int &side_j)
{
  side_i = cell_i < cell_j ? 1 : cell_i > cell_j ? 2 : 0;
  side_j = side_i ? 3 - side_i : 0;
  return side_i != 0;
}

/* A contact's power into the per-grain heat tally (dissipatedPower):
 * share_i of it to grain i, the rest to j if j is local (a ghost's share
 * is tallied by its own rank's copy of the pair). */
inline void tally_contact_heat(double *power_atom, int i, int j, int nlocal, double share_i, double power)
{
  power_atom[i] += share_i * power;
  if (j < nlocal) power_atom[j] += (1. - share_i) * power;
}

/* the part of a contact's heat that tally_contact_heat books on this
 * rank's grains: all of it, or grain i's share when j is a ghost */
inline double share_on_this_rank(int j, int nlocal, double share_i) { return j < nlocal ? 1. : share_i; }

}  // namespace heat
}  // namespace meltable

#endif
