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

/* the drive's spring and dashpot on the top, A K_D (x_D - X) and
 * -A eta_D (V_x - v_D); their sum is the drive force */
inline double spring_force(const Top &p, double xd, double x) { return p.area * p.kd * (xd - x); }
inline double dashpot_force(const Top &p, double vx) { return -p.etad * p.area * (vx - p.vd); }
inline double drive_force(const Top &p, double xd, double x, double vx)
{
  return spring_force(p, xd, x) + dashpot_force(p, vx);
}

/* second half kick of V_x over h = dt/2 with the dashpot at the new velocity,
 * f_grains the grains' force on the top along x (-tau A):
 * M (v' - v) = h [f_grains + A K_D (x_D - X) - eta_D A (v' - v_D)] */
inline double half_kick_x_implicit(const Top &p, double h, double v, double xd, double x, double f_grains)
{
  const double c = h * p.etad * p.area / p.mass;
  return (v + h / p.mass * (f_grains + spring_force(p, xd, x) + p.etad * p.area * p.vd)) / (1. + c);
}

/* the dashpot's dissipation over one step, the trapezoid of eta_D A u^2
 * between the slip velocities u = V_x - v_D at its start and end */
inline double dashpot_heat(const Top &p, double u_start, double u_end, double dt)
{
  return p.etad * p.area * 0.5 * (u_start * u_start + u_end * u_end) * dt;
}

/* the height's rate under stress control, a first-order servo: a stress
 * error sigma_yy - sigma strains the cell at (sigma_yy - sigma)/(B t_r), so
 * that a cell of compression modulus B relaxes its error in t_r (and one of
 * modulus B_cell in t_r B/B_cell) */
inline double height_rate(double height, double sigma_yy, double sigma, double modulus, double response)
{
  return height * (sigma_yy - sigma) / (modulus * response);
}

/* the factor that scales every grain's height above the lower face when the
 * cell's height grows by dh (an affine dilation in y) */
inline double height_scale(double height, double dh) { return (height + dh) / height; }

/* The flip of a tilt that left [-L/2, L/2] (L the box length along x), as
 * fix deform makes it: -1 when it is beyond +L/2 (the tilt loses one L), +1
 * beyond -L/2, 0 inside. */
inline int flip_of(double tilt, double length)
{
  if (tilt > 0.5 * length) return -1;
  if (tilt < -0.5 * length) return 1;
  return 0;
}

/* The global outputs of the shear cell's top, f_ID[1 + value], the same for
 * fix wall/shear/spring and fix shear/periodic/spring so that one table
 * (meltable_post.readers.outputs) reads both; a value that one fix has not is 0
 * there (the walls have no tilt, the periodic cell contains no grain). */
enum Output {
  OUT_DRIVER_X = 0,   /* x_D */
  OUT_WALL_X,         /* the top's x displacement (unwrapped) */
  OUT_WALL_VX,        /* V_x */
  OUT_DRIVE_FORCE,    /* drive_force */
  OUT_TAU,            /* the grains' shear stress on the top */
  OUT_TAU_OVER_SIGMA,
  OUT_SIGMA_YY,       /* the grains' normal stress on the top */
  OUT_GAP,            /* the gouge's height: between the walls, or the cell's */
  OUT_DRIVER_WORK,    /* cumulative */
  OUT_WALL_VY,        /* the top's y velocity */
  OUT_WALL_Y,         /* the top's y displacement */
  OUT_LOAD_WORK,      /* -sigma A times OUT_WALL_Y */
  OUT_HEAT_LOST,      /* through the faces (cumulative) */
  OUT_DASHPOT_HEAT,   /* cumulative */
  OUT_CONTAINED,      /* walls: gouge grains pressing the walls' centre planes */
  OUT_CONTAIN_ENERGY, /* walls: their elastic energy */
  OUT_TILT,           /* periodic cell: the box tilt xy */
  OUT_FLIPS,          /* periodic cell: box flips so far */
  OUT_COUNT
};

}  // namespace drive
}  // namespace meltable

#endif
