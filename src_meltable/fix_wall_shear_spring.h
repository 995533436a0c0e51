/* meltable: fix wall/shear/spring -- the spring-driven top wall of the fault
 * shear cell (docs/model.md section 7) and the wall heat loss (section 4).
 * docs/fix_wall_shear_spring.md.
 *
 *   fix ID topwall wall/shear/spring sigma s kd K vd v bottom BGROUP gouge GGROUP
 *       [etad eta] [mass M] [heat_loss yes|no] [heat_loss_temperature mean|face|layer] [ks k]
 *       [contain yes|no]
 *
 * The group (glued grains) moves as one rigid body, free in x (shear) and y
 * (normal), never rotating; z is held.  Forces on it: the grains' contact
 * forces, the normal load -sigma A along -y, and the drive
 *   A [ K_D (x_D - x_w) - eta_D (v_x - v_D) ],  x_D = v_D t,
 * integrated by velocity Verlet (dashpot implicit in the second half kick).
 * A = box area normal to y. */
#ifdef FIX_CLASS
FixStyle(wall/shear/spring,FixWallShearSpring)
#else

#ifndef LMP_FIX_WALL_SHEAR_SPRING_H
#define LMP_FIX_WALL_SHEAR_SPRING_H

#include <vector>

#include "fix.h"
#include "meltable_drive.h"

namespace LAMMPS_NS {

class FixWallShearSpring : public Fix {
 public:
  FixWallShearSpring(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void post_force(int) override;
  void final_integrate() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 private:
  void grain_force(double *fg, double *escaped = NULL);
  double mean_y(int groupbit_of) const;
  double group_count(int groupbit_of) const;
  void wall_heat_loss();
  int escaped_grains_here();
  void check_escaped_grains(double n_escaped);
  void contain_grains();
  void loss_from_layer(const double *T, double *sink, double &lost);
  void loss_from_face_grains(const double *T, double *sink, double &lost);
  struct LocalGrains {
    int nlocal = -1;
    std::vector<int> wall, gouge, gouge_heat;
    std::vector<int> face_pairs;   /* (gouge grain, wall grain, face bit) flattened: add_face_pairs */
  };
  const LocalGrains &local_grains();
  void add_face_pairs(const class NeighList *list, std::vector<int> &pairs) const;
  void find_face_grains(std::vector<int> &grains, double *count);
  void gouge_temperature_sums(const double *T, double *sums);

  /* parameters */
  meltable::drive::Top top_;   /* kd, vd, etad, mass, sigma; area at setup */
  bool mass_given_;
  int bottom_bit_, gouge_bit_;
  bool heat_loss_;
  /* the temperature in q_b = k_s (theta - theta_0)/h: the mean of the gouge
   * (the paper's fault-average theta_bar, default; a sink of the whole
   * layer) or that of the grains touching each face */
  enum HeatLossTemperature { LOSS_FROM_MEAN = 0, LOSS_FROM_FACE = 1, LOSS_FROM_LAYER = 2 };
  int heat_loss_temperature_;
  double ks_;
  bool ks_given_;
  /* contain yes: the centre planes of the two walls' grains repel the solid
   * core of a gouge grain (Hertz, sphere on plane): a molten grain cannot
   * pass between the wall grains */
  bool contain_;
  class FixPropertyAtom *melt_thickness_;
  double contain_reaction_y_, contained_, contain_energy_;  /* this step */

  /* state (restart) */
  double xw_, yw_, xd_;       /* wall and driver displacements since the fix was defined */
  double v_[2];               /* wall velocity (x, y) */
  double f_prev_[2];          /* total force at the end of the last step */
  double driver_work_, dashpot_heat_, heat_lost_;
  bool have_state_;

  /* this step */
  double fg_[2], drive_force_, u_prev_, min_gap_, gap_, y_bottom_;
  class FixMeltLayer *melt_;
  /* heat_loss yes: looked up at init */
  class FixPropertyAtom *temp_, *sink_;
  class PairGran *pair_;
  /* per local grain: 1 touches the top wall, 2 the bottom wall (0 between
   * the face searches), and this step's face grains */
  std::vector<int> face_, face_grains_;
  /* local_grains: the lists as of neighbour build number local_grains_build_
   * of the pair's list local_grains_list_ */
  LocalGrains local_grains_;
  bigint local_grains_build_;
  class NeighList *local_grains_list_;
};

}  // namespace LAMMPS_NS

#endif
#endif
