/* meltable: fix shear/periodic/spring -- the fully periodic shear cell of the
 * paper (Fig. 1b): Lees-Edwards shear through a triclinic box whose top (the
 * upper y face and the images beyond it) is a rigid body of mass M, pulled
 * in x by the spring K_D from a driver at v_D (with the dashpot eta_D), over
 * a cell whose height holds the normal stress sigma by a servo of response
 * time t_r for a compression modulus B (docs/model.md section 7).
 * docs/fix_shear_periodic_spring.md.
 *
 *   fix ID all shear/periodic/spring sigma s kd K vd v mass M response t_r modulus B
 *       [etad eta] [heat_loss yes|no] [heat_loss_from faces|layer] [ks k]
 *
 * The box tilt xy is the top's x displacement; the fix moves them itself each step (no fix deform), flips
 * the box when the tilt passes half its length, and remaps the velocity of
 * a grain crossing the y face by the top's velocity.  The grains' stresses
 * on the top are the virial's (compute pressure ... virial, made by the
 * fix): tau = -P_xy, sigma_yy = P_yy.
 *
 * heat_loss yes: conduction is cut across the plane y = ylo of the cell
 * (pair_style gran model meltable's face cut), and each side of the cut
 * loses the paper's q_b A, q_b = k_s (theta_bar - theta_0)/L_y, theta_bar
 * the mean of fix melt/layer's grains, shared equally by the grains that
 * touch a grain across it (heat_loss_from faces, default), or by every
 * grain in proportion to its own excess temperature (layer), through fix
 * melt/layer's heatSink. */
#ifdef FIX_CLASS
FixStyle(shear/periodic/spring,FixShearPeriodicSpring)
#else

#ifndef LMP_FIX_SHEAR_PERIODIC_SPRING_H
#define LMP_FIX_SHEAR_PERIODIC_SPRING_H

#include <string>

#include "fix.h"
#include "meltable_drive.h"

namespace LIGGGHTS { namespace PairStyles { class GranularMeltable; } }

namespace LAMMPS_NS {

class FixShearPeriodicSpring : public Fix {
 public:
  FixShearPeriodicSpring(class LAMMPS *, int, char **);
  ~FixShearPeriodicSpring();
  int setmask() override;
  void init() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void pre_exchange() override;
  void final_integrate() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 private:
  void measure_stress();
  void move_box(double dt);
  void post_force(int) override;
  void face_heat_loss();

  meltable::drive::Top top_;
  std::string id_press_;
  class Compute *pressure_;
  class Irregular *irregular_;
  /* heat_loss yes: looked up at init */
  bool heat_loss_, loss_from_layer_, ks_given_;
  double ks_;
  class FixMeltLayer *melt_;
  class FixPropertyAtom *temp_, *sink_;
  LIGGGHTS::PairStyles::GranularMeltable *pair_;

  /* state (restart) */
  double x_, y_, xd_;         /* top and driver displacements since the fix was defined */
  double v_[2];               /* the top's velocity (x) and the height's rate (y) */
  double driver_work_, dashpot_heat_, flips_, heat_lost_;

  /* this step */
  double response_, modulus_;
  double tau_, sigma_yy_, f_prev_, drive_force_, u_prev_;
  int flip_;                  /* pending flip of the tilt (meltable::drive::flip_of) */
};

}  // namespace LAMMPS_NS

#endif
#endif
