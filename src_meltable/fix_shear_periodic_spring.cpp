/* meltable: fix shear/periodic/spring (see fix_shear_periodic_spring.h,
 * docs/fix_shear_periodic_spring.md). */
#include "fix_shear_periodic_spring.h"

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "atom.h"
#include "atom_vec.h"
#include "comm.h"
#include "compute.h"
#include "domain.h"
#include "error.h"
#include "fix_melt_layer.h"
#include "fix_property_atom.h"
#include "group.h"
#include "irregular.h"
#include "meltable_args.h"
#include "meltable_heat_kernel.h"
#include "meltable_restart.h"
#include "modify.h"
#include "pair_gran_meltable.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;
using LIGGGHTS::PairStyles::GranularMeltable;
namespace md = meltable::drive;
using namespace meltable::drive;   /* the outputs, OUT_... */

static const char *const kStyle = "fix shear/periodic/spring";

static void fail(Error *error, const std::string &what)
{
  const std::string msg = std::string(kStyle) + ": " + what;
  error->all(FLERR, msg.c_str());
}

FixShearPeriodicSpring::FixShearPeriodicSpring(LAMMPS *lmp, int narg, char **arg)
  : Fix(lmp, narg, arg), pressure_(NULL), irregular_(NULL), heat_loss_(false), loss_from_layer_(false), ks_given_(false), ks_(0.),
    melt_(NULL), temp_(NULL), sink_(NULL), pair_(NULL), x_(0.), y_(0.), xd_(0.), driver_work_(0.),
    dashpot_heat_(0.), flips_(0.), heat_lost_(0.), response_(0.), modulus_(0.), tau_(0.), sigma_yy_(0.), drive_force_(0.), u_prev_(0.), flip_(0)
{
  v_[0] = v_[1] = f_prev_ = 0.;
  top_ = md::Top{0., 0., 0., 0., -1., 0.};
  bool have_kd = false, have_vd = false, have_sigma = false, have_mass = false, have_response = false,
       have_modulus = false;
  meltable::KeywordArgs kw(error, kStyle, narg, arg, 3, "sigma, kd, vd, mass, response, modulus, etad, heat_loss, heat_loss_from, ks");
  for (; kw.more(); kw.next()) {
    const std::string key = kw.key();
    if (key == "sigma") { top_.sigma = kw.number(); have_sigma = true; }
    else if (key == "kd") { top_.kd = kw.number(); have_kd = true; }
    else if (key == "vd") { top_.vd = kw.number(); have_vd = true; }
    else if (key == "mass") { top_.mass = kw.number(); have_mass = true; }
    else if (key == "response") { response_ = kw.number(); have_response = true; }
    else if (key == "modulus") { modulus_ = kw.number(); have_modulus = true; }
    else if (key == "etad") top_.etad = kw.number();
    else if (key == "heat_loss") heat_loss_ = kw.flag("yes", "no");
    else if (key == "heat_loss_from") loss_from_layer_ = kw.choice({"faces", "layer"}) == 1;
    else if (key == "ks") { ks_ = kw.number(); ks_given_ = true; }
    else kw.unknown();
  }
  if (!have_sigma || !have_kd || !have_vd || !have_mass || !have_response || !have_modulus)
    fail(error, "needs sigma, kd, vd, mass, response and modulus "
                "(fix ID all shear/periodic/spring sigma s kd K vd v mass M response t_r modulus B)");
  if (!(top_.kd > 0.)) fail(error, "kd " + std::to_string(top_.kd) + " (allowed: > 0)");
  if (top_.sigma < 0.) fail(error, "sigma " + std::to_string(top_.sigma) + " (allowed: >= 0)");
  if (top_.etad < 0.) fail(error, "etad " + std::to_string(top_.etad) + " (allowed: >= 0)");
  if (!(top_.mass > 0.)) fail(error, "mass " + std::to_string(top_.mass) + " (allowed: > 0)");
  if (ks_given_ && ks_ < 0.) fail(error, "ks " + std::to_string(ks_) + " (allowed: >= 0)");
  if (!(response_ > 0.)) fail(error, "response " + std::to_string(response_) + " (allowed: > 0)");
  if (!(modulus_ > 0.)) fail(error, "modulus " + std::to_string(modulus_) + " (allowed: > 0)");
  if (!domain->triclinic || !domain->xperiodic || !domain->yperiodic || !domain->zperiodic)
    fail(error, "needs a triclinic box periodic in x, y and z (allowed: boundary p p p, a region prism box)");
  if (domain->xz != 0. || domain->yz != 0.)
    fail(error, "the box tilts xz and yz must be 0 (allowed: a tilt in xy only, the shear)");
  if (strcmp(group->names[igroup], "all") != 0)
    fail(error, std::string("group '") + group->names[igroup] + "' (allowed: all: every grain crosses the "
                "sheared face with the top's velocity)");

  /* the grains' stresses: the virial, without the kinetic part */
  id_press_ = std::string(id) + "_virial";
  {
    const char *newarg[5] = {id_press_.c_str(), "all", "pressure", "thermo_temp", "virial"};
    modify->add_compute(5, const_cast<char **>(newarg));
  }

  vector_flag = 1;
  size_vector = OUT_COUNT;
  global_freq = 1;
  extvector = 0;
  restart_global = 1;
  box_change_size = 1;
  box_change_shape = 1;
  force_reneighbor = 1;
  next_reneighbor = -1;
  irregular_ = new Irregular(lmp);
}

FixShearPeriodicSpring::~FixShearPeriodicSpring()
{
  if (modify && modify->find_compute(id_press_.c_str()) >= 0) modify->delete_compute(id_press_.c_str());
  delete irregular_;
  /* the box is still after this fix: no velocity remap across its faces */
  for (int k = 0; k < 6; k++) domain->h_rate[k] = 0.;
  for (int k = 0; k < 3; k++) domain->h_ratelo[k] = 0.;
}

int FixShearPeriodicSpring::setmask()
{
  return INITIAL_INTEGRATE | PRE_EXCHANGE | POST_FORCE | FINAL_INTEGRATE;
}

void FixShearPeriodicSpring::init()
{
  for (int i = 0; i < modify->nfix; i++)
    if (strcmp(modify->fix[i]->style, "deform") == 0)
      fail(error, std::string("fix deform '") + modify->fix[i]->id + "' changes the box too (allowed: one of them)");
  const int ic = modify->find_compute(id_press_.c_str());
  if (ic < 0) fail(error, "its compute '" + id_press_ + "' was deleted");
  pressure_ = modify->compute[ic];
  top_.area = domain->xprd * domain->zprd;
  /* Lees-Edwards: a grain crossing the top face, and each ghost image across
   * it, takes the top's x velocity (Domain::pbc, AtomVec::pack_border_vel);
   * Domain::init switched this on only for fix deform, and atom->init has
   * copied the switch into the atom style already */
  domain->deform_flag = 1;
  domain->deform_vremap = 1;
  domain->deform_groupbit = groupbit;
  atom->avec->init();
  /* the height's rate moves no velocity: the grains' heights follow it affinely (move_box) */
  domain->h_rate[5] = v_[0];
  domain->h_rate[1] = domain->h_ratelo[1] = 0.;
  melt_ = NULL;
  temp_ = sink_ = NULL;
  if (heat_loss_) {
    melt_ = static_cast<FixMeltLayer *>(modify->find_fix_style("melt/layer", 0));
    if (!melt_) fail(error, "heat_loss yes needs fix melt/layer");
    pair_ = GranularMeltable::instance(lmp);
    if (!pair_) fail(error, "heat_loss yes needs pair_style gran model meltable (its face cut)");
    pair_->set_face_cut(true);
    temp_ = static_cast<FixPropertyAtom *>(modify->find_fix_property("Temp", "property/atom", "scalar", 0, 0, kStyle));
    sink_ = static_cast<FixPropertyAtom *>(
        modify->find_fix_property("heatSink", "property/atom", "scalar", 0, 0, kStyle));
  }
}

/* the grains' stresses on the top, from the virial of this step's forces */
void FixShearPeriodicSpring::measure_stress()
{
  pressure_->compute_vector();
  tau_ = -pressure_->vector[3];
  sigma_yy_ = pressure_->vector[1];
  pressure_->addstep(update->ntimestep + 1);
}

void FixShearPeriodicSpring::setup(int)
{
  measure_stress();
  drive_force_ = md::drive_force(top_, xd_, x_, v_[0]);
  f_prev_ = drive_force_ - tau_ * top_.area;
  u_prev_ = v_[0] - top_.vd;
}

/* the top moves: the box tilt by dt V_x (Lees-Edwards: no grain moves with
 * it, a grain crossing the face takes V_x), its height by dt times the
 * servo's rate with every grain's height scaled with it (an affine
 * dilation, the lower face fixed, velocities unchanged), and the driver by
 * dt v_D; a tilt beyond half the box length flips at this step's neighbour
 * rebuild (pre_exchange) */
void FixShearPeriodicSpring::move_box(double dt)
{
  x_ += dt * v_[0];
  y_ += dt * v_[1];
  xd_ += dt * top_.vd;
  const double ylo = domain->boxlo[1], scale = md::height_scale(domain->yprd, dt * v_[1]);
  double **x = atom->x;
  for (int i = 0; i < atom->nlocal; i++) x[i][1] = ylo + (x[i][1] - ylo) * scale;
  domain->xy += dt * v_[0];
  domain->boxhi[1] += dt * v_[1];
  domain->h_rate[5] = v_[0];
  domain->set_global_box();
  domain->set_local_box();
  flip_ = md::flip_of(domain->xy, domain->xprd);
  if (flip_) next_reneighbor = update->ntimestep;
}

void FixShearPeriodicSpring::initial_integrate(int)
{
  const double dtf = 0.5 * update->dt;
  v_[0] += dtf * f_prev_ / top_.mass;
  v_[1] = md::height_rate(domain->yprd, sigma_yy_, top_.sigma, modulus_, response_);
  move_box(update->dt);
}

/* the flip, as fix deform makes it: the tilt by one box length, the image
 * flags after it, then every grain back into the box and to its rank */
void FixShearPeriodicSpring::pre_exchange()
{
  if (!flip_) return;
  domain->xy += flip_ * domain->xprd;
  domain->set_global_box();
  domain->set_local_box();
  domain->image_flip(flip_, 0, 0);
  double **x = atom->x;
  tagint *image = atom->image;
  for (int i = 0; i < atom->nlocal; i++) domain->remap(x[i], image[i]);
  domain->x2lamda(atom->nlocal);
  irregular_->migrate_atoms();
  domain->lamda2x(atom->nlocal);
  flips_ += 1.;
  flip_ = 0;
}

void FixShearPeriodicSpring::post_force(int)
{
  if (heat_loss_) face_heat_loss();
}

/* heat_loss yes: each side of the cut loses q_b A (see the header),
 * q_b = k_s (theta_bar - theta_0)/L_y (never below theta_0): from its face
 * grains (the pair's face_sides of this step), A/n_side each, or (heat_loss_from
 * layer) from every grain i of the N, 2 k_s (theta_i - theta_0)/L_y A/N,
 * in sum 2 q_b A */
void FixShearPeriodicSpring::face_heat_loss()
{
  const std::vector<int> &sides = pair_->face_sides();
  if (int(sides.size()) != atom->nlocal)
    fail(error, "heat_loss yes: the pair style evaluated no conduction at this step (fix melt/layer's "
                "group and conductivities give it)");
  const double *T = temp_->vector_atom;
  double *sink = sink_->vector_atom;
  const int *mask = atom->mask;
  double n[4] = {0., 0., 0., 0.}, all[4];   /* face grains below and above the cut, temperature sum, grains */
  for (int i = 0; i < atom->nlocal; i++) {
    n[0] += sides[i] & 1;
    n[1] += (sides[i] >> 1) & 1;
    if (mask[i] & melt_->groupbit) { n[2] += T[i]; n[3] += 1.; }
  }
  MPI_Allreduce(n, all, 4, MPI_DOUBLE, MPI_SUM, world);
  const double theta0 = melt_->theta0(), h = domain->yprd, area = top_.area;
  const double theta_bar = all[3] > 0. ? all[2] / all[3] : theta0;
  double lost = 0., lost_all = 0.;
  for (int i = 0; i < atom->nlocal; i++) {
    const double k = ks_given_ ? ks_ : melt_->conductivity(atom->type[i]);
    double p = 0.;
    if (loss_from_layer_) {
      if (mask[i] & melt_->groupbit) p = 2. * meltable::heat::wall_heat_flux(k, T[i], theta0, h) * area / all[3];
    } else if (sides[i]) {
      const double qa = meltable::heat::wall_heat_flux(k, theta_bar, theta0, h) * area;
      p = ((sides[i] & 1) ? qa / all[0] : 0.) + ((sides[i] & 2) ? qa / all[1] : 0.);
    }
    sink[i] += p;
    lost += p;
  }
  MPI_Allreduce(&lost, &lost_all, 1, MPI_DOUBLE, MPI_SUM, world);
  heat_lost_ += lost_all * update->dt;   /* fix melt/layer takes it at this step's end */
}

void FixShearPeriodicSpring::final_integrate()
{
  const double dt = update->dt, dtf = 0.5 * dt;
  measure_stress();
  v_[0] = md::half_kick_x_implicit(top_, dtf, v_[0], xd_, x_, -tau_ * top_.area);
  drive_force_ = md::drive_force(top_, xd_, x_, v_[0]);
  f_prev_ = drive_force_ - tau_ * top_.area;
  driver_work_ += drive_force_ * top_.vd * dt;
  const double u = v_[0] - top_.vd;
  dashpot_heat_ += md::dashpot_heat(top_, u_prev_, u, dt);
  u_prev_ = u;
}

double FixShearPeriodicSpring::compute_vector(int k)
{
  switch (k) {
    case OUT_DRIVER_X: return xd_;
    case OUT_WALL_X: return x_;
    case OUT_WALL_VX: return v_[0];
    case OUT_DRIVE_FORCE: return drive_force_;
    case OUT_TAU: return tau_;
    case OUT_TAU_OVER_SIGMA: return top_.sigma > 0. ? tau_ / top_.sigma : 0.;
    case OUT_SIGMA_YY: return sigma_yy_;
    case OUT_GAP: return domain->yprd;
    case OUT_DRIVER_WORK: return driver_work_;
    case OUT_WALL_VY: return v_[1];
    case OUT_WALL_Y: return y_;
    case OUT_LOAD_WORK: return -top_.sigma * top_.area * y_;
    case OUT_HEAT_LOST: return heat_lost_;
    case OUT_DASHPOT_HEAT: return dashpot_heat_;
    case OUT_CONTAINED: return 0.;
    case OUT_CONTAIN_ENERGY: return 0.;
    case OUT_TILT: return domain->xy;
    case OUT_FLIPS: return flips_;
    default: return 0.;
  }
}

/* restart: the top and driver state and the cumulative work, after a
 * version and a count (checked on reading) */
static const double kRestartVersion = 2.;   /* 1: without the heat lost (d286f26), refused */
static const int kRestartValues = 9;

void FixShearPeriodicSpring::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  const double s[kRestartValues] = {x_, y_, xd_, v_[0], v_[1], driver_work_, dashpot_heat_, flips_, heat_lost_};
  meltable::restart::write_record(fp, kRestartVersion, s, kRestartValues);
}

void FixShearPeriodicSpring::restart(char *buf)
{
  const double *s = meltable::restart::read_record(buf, kRestartVersion, kRestartValues);
  if (!s)
    fail(error, "the restart file holds another version of this fix's state (written by another meltable "
                "version; rerun from the data file)");
  x_ = s[0]; y_ = s[1]; xd_ = s[2]; v_[0] = s[3]; v_[1] = s[4];
  driver_work_ = s[5]; dashpot_heat_ = s[6]; flips_ = s[7]; heat_lost_ = s[8];
}
