/* meltable: the spring-driven top of the shear cell as pure functions (no
 * LIGGGHTS types), docs/model.md section 7 and the paper's Fig. 1b.
 *
 * The top is a rigid body of mass M moving in x (shear).  Per unit area A of
 * the fault plane it feels the driver
 *   K_D (x_D - X) - eta_D (V_x - v_D),   x_D = v_D t,
 * and the grains' shear stress -tau.  Velocity Verlet, with the dashpot
 * taken implicitly in the second half kick (so that any eta_D is stable).
 * Along y the height follows the normal stress by a servo (height_rate). */
#ifndef MELTABLE_DRIVE_H
#define MELTABLE_DRIVE_H

namespace meltable {
namespace drive {

struct Top {
  double kd;     /* K_D, spring stiffness per unit area */
  double vd;     /* v_D, driver velocity */
  double etad;   /* eta_D, dashpot per unit area */
  double mass;   /* M */
  double sigma;  /* the normal stress to hold */
  double area;   /* A */
};

/* the driver's force on the top, A [K_D (x_D - X) - eta_D (V_x - v_D)] */
inline double drive_force(const Top &p, double xd, double x, double vx)
{
  return p.area * (p.kd * (xd - x) - p.etad * (vx - p.vd));
}

/* the total x force with the dashpot at velocity vx: drive plus grains */
inline double force_x(const Top &p, double xd, double x, double vx, double tau)
{
  return drive_force(p, xd, x, vx) - tau * p.area;
}

/* the height's rate under stress control, a first-order servo: a stress
 * error sigma_yy - sigma strains the cell at (sigma_yy - sigma)/(B t_r), so
 * that a cell of compression modulus B relaxes its error in t_r (and one of
 * modulus B_cell in t_r B/B_cell) */
inline double height_rate(double height, double sigma_yy, double sigma, double modulus, double response)
{
  return height * (sigma_yy - sigma) / (modulus * response);
}

/* second half kick of V_x over h = dt/2 with the dashpot at the new velocity:
 * M (v' - v) = h [A K_D (x_D - X) - tau A - eta_D A (v' - v_D)] */
inline double half_kick_x_implicit(const Top &p, double h, double v, double xd, double x, double tau)
{
  const double c = h * p.etad * p.area / p.mass;
  return (v + h / p.mass * (p.area * (p.kd * (xd - x) + p.etad * p.vd) - tau * p.area)) / (1. + c);
}

/* The flip of a tilt that left [-L/2, L/2] (L the box length along x), as
 * fix deform makes it: -1 when it is beyond +L/2 (the tilt loses one L), +1
 * beyond -L/2, 0 inside. */
inline int flip_of(double tilt, double length)
{
  if (tilt > 0.5 * length) return -1;
  if (tilt < -0.5 * length) return 1;
  return 0;
}

}  // namespace drive
}  // namespace meltable

#endif
