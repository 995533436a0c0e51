/* meltable: fix wall/shear/spring (see fix_wall_shear_spring.h,
 * docs/fix_wall_shear_spring.md). */
#include "fix_wall_shear_spring.h"

#include <algorithm>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_melt_layer.h"
#include "fix_property_atom.h"
#include "force.h"
#include "group.h"
#include "meltable_args.h"
#include "meltable_contact_kernel.h"
#include "meltable_heat_kernel.h"
#include "meltable_restart.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair_gran.h"
#include "pair_gran_meltable.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;
using namespace meltable::drive;   /* the outputs, OUT_... */
namespace md = meltable::drive;

static const char *const kStyle = "fix wall/shear/spring";

static void fail(Error *error, const std::string &what)
{
  const std::string msg = std::string(kStyle) + ": " + what;
  error->all(FLERR, msg.c_str());
}

FixWallShearSpring::FixWallShearSpring(LAMMPS *lmp, int narg, char **arg)
  : Fix(lmp, narg, arg), top_{0., 0., 0., 0., -1., 0.}, mass_given_(false),
    bottom_bit_(0), gouge_bit_(0), heat_loss_(false), heat_loss_temperature_(LOSS_FROM_MEAN), ks_(0.), ks_given_(false),
    contain_(false), melt_thickness_(NULL), contain_reaction_y_(0.), contained_(0.), contain_energy_(0.),
    xw_(0.), yw_(0.), xd_(0.), driver_work_(0.), dashpot_heat_(0.), heat_lost_(0.), have_state_(false),
    drive_force_(0.), u_prev_(0.), min_gap_(0.), gap_(0.), y_bottom_(0.), melt_(NULL)
{
  v_[0] = v_[1] = f_prev_[0] = f_prev_[1] = fg_[0] = fg_[1] = 0.;
  local_grains_build_ = -1;
  local_grains_list_ = NULL;
  bool have_kd = false, have_vd = false, have_sigma = false;
  meltable::KeywordArgs kw(error, kStyle, narg, arg, 3,
                           "sigma, kd, vd, etad, mass, bottom, gouge, heat_loss, heat_loss_temperature, ks, "
                           "contain");
  auto group_bit = [&]() {
    const std::string name = kw.value("a group ID");
    const int g = group->find(name.c_str());
    if (g < 0) kw.fail(kw.key() + " group '" + name + "' does not exist");
    return group->bitmask[g];
  };
  for (; kw.more(); kw.next()) {
    const std::string key = kw.key();
    if (key == "sigma") { top_.sigma = kw.number(); have_sigma = true; }
    else if (key == "kd") { top_.kd = kw.number(); have_kd = true; }
    else if (key == "vd") { top_.vd = kw.number(); have_vd = true; }
    else if (key == "etad") top_.etad = kw.number();
    else if (key == "mass") { top_.mass = kw.number(); mass_given_ = true; }
    else if (key == "ks") { ks_ = kw.number(); ks_given_ = true; }
    else if (key == "bottom") bottom_bit_ = group_bit();
    else if (key == "gouge") gouge_bit_ = group_bit();
    else if (key == "heat_loss") heat_loss_ = kw.flag("yes", "no");
    else if (key == "contain") contain_ = kw.flag("yes", "no");
    else if (key == "heat_loss_temperature")
      heat_loss_temperature_ = kw.choice({"mean", "face", "layer"});
    else kw.unknown();
  }
  if (!have_sigma || !have_kd || !have_vd || !bottom_bit_ || !gouge_bit_)
    fail(error, "needs sigma, kd, vd, bottom and gouge "
                "(fix ID top wall/shear/spring sigma s kd K vd v bottom BGROUP gouge GGROUP)");
  if (!(top_.kd > 0.)) fail(error, "kd " + std::to_string(top_.kd) + " (allowed: > 0)");
  if (top_.sigma < 0.) fail(error, "sigma " + std::to_string(top_.sigma) + " (allowed: >= 0)");
  if (top_.etad < 0.) fail(error, "etad " + std::to_string(top_.etad) + " (allowed: >= 0)");
  if (mass_given_ && !(top_.mass > 0.)) fail(error, "mass " + std::to_string(top_.mass) + " (allowed: > 0)");
  if (ks_given_ && ks_ < 0.) fail(error, "ks " + std::to_string(ks_) + " (allowed: >= 0)");
  if (domain->yperiodic || !domain->xperiodic || !domain->zperiodic)
    fail(error, "the shear cell must be periodic in x (shear) and z and bounded in y, the normal "
                "(allowed: boundary p f p, or p m p / p s p)");

  vector_flag = 1;
  size_vector = OUT_COUNT;
  global_freq = 1;
  extvector = 0;
  restart_global = 1;
  time_integrate = 1;
}

int FixWallShearSpring::setmask()
{
  return INITIAL_INTEGRATE | POST_FORCE | FINAL_INTEGRATE;
}

double FixWallShearSpring::group_count(int bit) const
{
  double n = 0., all = 0.;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & bit) n += 1.;
  MPI_Allreduce(&n, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all;
}

double FixWallShearSpring::mean_y(int bit) const
{
  double s[2] = {0., 0.}, all[2];
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & bit) { s[0] += atom->x[i][1]; s[1] += 1.; }
  MPI_Allreduce(s, all, 2, MPI_DOUBLE, MPI_SUM, world);
  return all[1] > 0. ? all[0] / all[1] : 0.;
}

void FixWallShearSpring::init()
{
  /* the groups may have changed since the last run: the grain lists and the
   * gouge-wall pairs are made again */
  local_grains_build_ = -1;
  if (group_count(groupbit) == 0.) fail(error, std::string("wall group '") + group->names[igroup] + "' is empty");
  if (group_count(bottom_bit_) == 0.) fail(error, "bottom group is empty");
  if (group_count(gouge_bit_) == 0.) fail(error, "gouge group is empty");
  int bad = 0, bad_all = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    const int m = atom->mask[i];
    if ((m & groupbit) && ((m & gouge_bit_) || (m & bottom_bit_))) bad = 1;
  }
  MPI_Allreduce(&bad, &bad_all, 1, MPI_INT, MPI_MAX, world);
  if (bad_all) fail(error, "the wall group overlaps the gouge or bottom group (allowed: disjoint groups)");
  if (!mass_given_) {
    double m = 0.;
    for (int i = 0; i < atom->nlocal; i++)
      if (atom->mask[i] & groupbit) m += atom->rmass[i];
    MPI_Allreduce(&m, &top_.mass, 1, MPI_DOUBLE, MPI_SUM, world);
  }
  {
    double s[2] = {0., 0.}, all[2];
    for (int i = 0; i < atom->nlocal; i++)
      if (atom->mask[i] & groupbit) { s[0] += 2. * atom->radius[i]; s[1] += 1.; }
    MPI_Allreduce(s, all, 2, MPI_DOUBLE, MPI_SUM, world);
    min_gap_ = all[0] / all[1];
  }
  melt_thickness_ = NULL;
  if (contain_) {
    if (!LIGGGHTS::PairStyles::GranularMeltable::instance(lmp))
      fail(error, "contain yes needs pair_style gran model meltable (the grains' solid cores and moduli)");
    melt_thickness_ = static_cast<FixPropertyAtom *>(
        modify->find_fix_property("meltThickness", "property/atom", "scalar", 0, 0, kStyle, false));
  }
  melt_ = NULL;
  temp_ = sink_ = NULL;
  pair_ = NULL;
  if (heat_loss_) {
    melt_ = static_cast<FixMeltLayer *>(modify->find_fix_style("melt/layer", 0));
    if (!melt_) fail(error, "heat_loss yes needs fix melt/layer");
    temp_ = static_cast<FixPropertyAtom *>(
        modify->find_fix_property("Temp", "property/atom", "scalar", 0, 0, kStyle));
    sink_ = static_cast<FixPropertyAtom *>(
        modify->find_fix_property("heatSink", "property/atom", "scalar", 0, 0, kStyle));
    pair_ = static_cast<PairGran *>(force->pair_match("gran", 1));
  }
}

/* The local grains of the wall group, of the gouge group and of the gouge
 * in fix melt/layer's group, in index order (the order of a loop over the
 * local grains), and (heat_loss yes) the gouge-wall neighbour pairs
 * (face_pairs), made again after each neighbour rebuild: between two
 * rebuilds LIGGGHTS neither moves grains between ranks nor reorders them,
 * and the neighbour list is fixed (groups are taken as they are at the
 * rebuild). */
const FixWallShearSpring::LocalGrains &FixWallShearSpring::local_grains()
{
  NeighList *list = pair_ ? pair_->list : NULL;
  if (neighbor->ncalls == local_grains_build_ && atom->nlocal == local_grains_.nlocal && list == local_grains_list_)
    return local_grains_;
  local_grains_build_ = neighbor->ncalls;
  local_grains_list_ = list;
  LocalGrains &g = local_grains_;
  g.nlocal = atom->nlocal;
  g.wall.clear();
  g.gouge.clear();
  g.gouge_heat.clear();
  const int heat_bits = gouge_bit_ | (melt_ ? melt_->groupbit : 0);
  for (int i = 0; i < atom->nlocal; i++) {
    const int m = atom->mask[i];
    if (m & groupbit) g.wall.push_back(i);
    if (m & gouge_bit_) g.gouge.push_back(i);
    if (melt_ && (m & heat_bits) == heat_bits) g.gouge_heat.push_back(i);
  }
  g.face_pairs.clear();
  if (list && melt_) add_face_pairs(list, g.face_pairs);
  return g;
}

/* sum of the forces on the wall's grains (pair forces and any other); with
 * escaped, in the same reduction, the number of gouge grains that passed
 * through a wall (escaped_grains_here; one collective per step less) */
void FixWallShearSpring::grain_force(double *fg, double *escaped)
{
  double s[3] = {0., 0., 0.}, all[3];
  double **f = atom->f;
  for (const int i : local_grains().wall) { s[0] += f[i][0]; s[1] += f[i][1]; }
  if (escaped) s[2] = escaped_grains_here() ? 1. : 0.;
  MPI_Allreduce(s, all, escaped ? 3 : 2, MPI_DOUBLE, MPI_SUM, world);
  fg[0] = all[0];
  fg[1] = all[1];
  if (escaped) *escaped = all[2];
  if (contain_) fg[1] += contain_reaction_y_;   /* the top plane's push on the wall (contain_grains) */
}

void FixWallShearSpring::setup(int)
{
  top_.area = domain->xprd * domain->zprd;
  y_bottom_ = mean_y(bottom_bit_);
  /* the wall's velocity: that of its grains (mean; they all share it) */
  double s[3] = {0., 0., 0.}, all[3];
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & groupbit) { s[0] += atom->v[i][0]; s[1] += atom->v[i][1]; s[2] += 1.; }
  MPI_Allreduce(s, all, 3, MPI_DOUBLE, MPI_SUM, world);
  v_[0] = all[0] / all[2];
  v_[1] = all[1] / all[2];
  gap_ = mean_y(groupbit) - y_bottom_;
  if (contain_) contain_grains();
  grain_force(fg_);
  const double fs = md::spring_force(top_, xd_, xw_), fd = md::dashpot_force(top_, v_[0]);
  drive_force_ = fs + fd;
  f_prev_[0] = fg_[0] + fs + fd;
  f_prev_[1] = fg_[1] - top_.sigma * top_.area;
  u_prev_ = v_[0] - top_.vd;
  have_state_ = true;
}

void FixWallShearSpring::initial_integrate(int)
{
  const double dt = update->dt, dtf = 0.5 * dt;
  v_[0] += dtf * f_prev_[0] / top_.mass;
  v_[1] += dtf * f_prev_[1] / top_.mass;
  const double dx = dt * v_[0], dy = dt * v_[1];
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  for (const int i : local_grains().wall) {
    x[i][0] += dx;
    x[i][1] += dy;
    v[i][0] = v_[0];
    v[i][1] = v_[1];
    v[i][2] = 0.;
    omega[i][0] = omega[i][1] = omega[i][2] = 0.;
  }
  xw_ += dx;
  yw_ += dy;
  gap_ += dy;
  xd_ += top_.vd * dt;
}

/* A gouge grain beyond the centre plane of a wall's grains has passed
 * through the wall (a molten grain with a small solid core slips between
 * the wall grains): stop with an error that names it, before LIGGGHTS loses
 * it at the box boundary. */
int FixWallShearSpring::escaped_grains_here()
{
  const double y_top = y_bottom_ + gap_;
  double **x = atom->x;
  for (const int i : local_grains().gouge)
    if (x[i][1] > y_top || x[i][1] < y_bottom_) return atom->tag[i];
  return 0;
}

/* n_escaped: the ranks' count of escaped_grains_here (grain_force) */
void FixWallShearSpring::check_escaped_grains(double n_escaped)
{
  if (n_escaped == 0.) return;
  int mine = escaped_grains_here(), escaped = 0;
  MPI_Allreduce(&mine, &escaped, 1, MPI_INT, MPI_MAX, world);
  char buf[400];
  snprintf(buf, sizeof(buf), "%s: gouge grain %d passed through a wall at step " BIGINT_FORMAT " (gap %g): a molten "
           "grain's solid core is smaller than the openings between the wall grains (fix melt/layer "
           "max_melt_depth: keep a larger core, or lower M)", kStyle, escaped, update->ntimestep, gap_);
  error->all(FLERR, buf);
}

void FixWallShearSpring::post_force(int)
{
  if (contain_) contain_grains();
  if (heat_loss_) wall_heat_loss();
}

/* contain yes (docs/fix_wall_shear_spring.md, docs/model.md section 10.21):
 * the centre plane of each wall's grains pushes on the solid core (radius
 * R - D) of a gouge grain that reaches it, F = E* sqrt(R - D) delta^(3/2)
 * (Hertz, sphere on plane, E* of the grain's own type pair), frictionless and
 * without damping; the top plane's reaction acts on the wall.  A dry grain
 * never reaches the plane: it rests on the wall grains first. */
void FixWallShearSpring::contain_grains()
{
  namespace mc = meltable::contact;
  LIGGGHTS::PairStyles::GranularMeltable *pair = LIGGGHTS::PairStyles::GranularMeltable::instance(lmp);
  const double y_top = y_bottom_ + gap_;
  const double *D = melt_thickness_ ? melt_thickness_->vector_atom : NULL;
  double **x = atom->x, **f = atom->f;
  double mine[3] = {0., 0., 0.}, all[3];   /* reaction on the top wall, grains touching, elastic energy */
  for (const int i : local_grains().gouge) {
    const double core = atom->radius[i] - (D ? D[i] : 0.);
    const double over_top = x[i][1] + core - y_top, over_bottom = y_bottom_ - (x[i][1] - core);
    if (!(over_top > 0. || over_bottom > 0.)) continue;
    const int t = atom->type[i];
    const double e_star = pair->effective_modulus(t, t);
    const double delta = over_top > 0. ? over_top : over_bottom;
    const double fn = mc::normal_elastic_force(e_star, core, delta, 0.);
    if (over_top > 0.) {
      f[i][1] -= fn;
      mine[0] += fn;
    } else {
      f[i][1] += fn;
    }
    mine[1] += 1.;
    mine[2] += mc::normal_elastic_energy(e_star, core, delta, 0.);
  }
  MPI_Allreduce(mine, all, 3, MPI_DOUBLE, MPI_SUM, world);
  contain_reaction_y_ = all[0];
  contained_ = all[1];
  contain_energy_ = all[2];
}

void FixWallShearSpring::final_integrate()
{
  const double dt = update->dt, dtf = 0.5 * dt;
  double n_escaped = 0.;
  grain_force(fg_, &n_escaped);
  const double fn = -top_.sigma * top_.area;
  /* x: dashpot eta_D A (v - v_D) taken implicitly in the second half kick */
  v_[0] = md::half_kick_x_implicit(top_, dtf, v_[0], xd_, xw_, fg_[0]);
  v_[1] += dtf / top_.mass * (fg_[1] + fn);
  const double fs = md::spring_force(top_, xd_, xw_), fd = md::dashpot_force(top_, v_[0]);
  drive_force_ = fs + fd;
  f_prev_[0] = fg_[0] + fs + fd;
  f_prev_[1] = fg_[1] + fn;
  if (gap_ < min_gap_) {
    char buf[320];
    snprintf(buf, sizeof(buf), "%s: the gap h = %g between the walls fell below a wall-grain diameter "
             "(%g): the gouge no longer carries the normal load (fully molten grains have no solid core)",
             kStyle, gap_, min_gap_);
    error->all(FLERR, buf);
  }
  check_escaped_grains(n_escaped);
  driver_work_ += drive_force_ * top_.vd * dt;
  const double u = v_[0] - top_.vd;
  dashpot_heat_ += md::dashpot_heat(top_, u_prev_, u, dt);
  u_prev_ = u;
  double **v = atom->v;
  for (const int i : local_grains().wall) {
    v[i][0] = v_[0];
    v[i][1] = v_[1];
    v[i][2] = 0.;
  }
}

/* Wall heat loss (docs/model.md section 4): each of the two walls removes
 * q_b A = k_s (theta - theta_0)/h A, h = the gap, never cooling a grain
 * below theta_0, through fix melt/layer's heatSink.
 *   heat_loss_temperature mean (default, the paper's rule): theta is the
 *     fault average theta_bar (the mean over the gouge grains), and each
 *     wall takes its q_b A from the gouge grains touching it, A/n_face each;
 *   face: the same grains, each with its own temperature (the loss follows
 *     the mean of the face layer);
 *   layer: theta_bar, from the whole layer (the paper's cell has no walls):
 *     grain i of N gives 2 k_s (theta_i - theta_0)/h A/N, summing to
 *     2 q_b(theta_bar) A. */
void FixWallShearSpring::wall_heat_loss()
{
  const double *T = temp_->vector_atom;
  double *sink = sink_->vector_atom;
  double lost = 0., lost_all = 0.;
  if (heat_loss_temperature_ == LOSS_FROM_LAYER) loss_from_layer(T, sink, lost);
  else loss_from_face_grains(T, sink, lost);
  MPI_Allreduce(&lost, &lost_all, 1, MPI_DOUBLE, MPI_SUM, world);
  heat_lost_ += lost_all * update->dt;   /* fix melt/layer takes it at this step's end */
}

/* This rank's sum of the temperatures of the gouge grains fix melt/layer
 * integrates, and their count: over all ranks, the paper's fault-average
 * theta_bar (the same set as fix melt/layer's output 1). */
void FixWallShearSpring::gouge_temperature_sums(const double *T, double *sums)
{
  sums[0] = sums[1] = 0.;
  for (const int i : local_grains().gouge_heat) {
    sums[0] += T[i];
    sums[1] += 1.;
  }
}

void FixWallShearSpring::loss_from_layer(const double *T, double *sink, double &lost)
{
  const std::vector<int> &grains = local_grains().gouge_heat;
  double n = grains.size(), n_all = 0.;
  MPI_Allreduce(&n, &n_all, 1, MPI_DOUBLE, MPI_SUM, world);
  if (n_all == 0.) return;
  const double theta0 = melt_->theta0();
  for (const int i : grains) {
    const double k = ks_given_ ? ks_ : melt_->conductivity(atom->type[i]);
    const double p = 2. * meltable::heat::wall_heat_flux(k, T[i], theta0, gap_) * top_.area / n_all;
    sink[i] += p;
    lost += p;
  }
}

/* The neighbour-list entries of a gouge grain g of fix melt/layer's group
 * (local) and a wall grain w, as triples (g, w, face bit: 1 the top wall, 2
 * the bottom wall): the only pairs that can make a face grain, so that the
 * face search of each step visits these pairs only (local_grains). */
void FixWallShearSpring::add_face_pairs(const NeighList *list, std::vector<int> &pairs) const
{
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int wall_bits = groupbit | bottom_bit_;
  const int face_grain_bits = gouge_bit_ | melt_->groupbit;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const bool i_wall = mask[i] & wall_bits;
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = list->firstneigh[i][jj] & NEIGHMASK;
      if (i_wall == bool(mask[j] & wall_bits)) continue;
      for (int side = 0; side < 2; side++) {
        const int g = side ? j : i, w = side ? i : j;
        if (g >= nlocal || (mask[g] & face_grain_bits) != face_grain_bits) continue;
        const int bit = (mask[w] & groupbit) ? 1 : (mask[w] & bottom_bit_) ? 2 : 0;
        if (!bit) continue;
        pairs.push_back(g);
        pairs.push_back(w);
        pairs.push_back(bit);
      }
    }
  }
}

/* The face grains of this step (gouge grains touching a wall grain) in
 * ascending order, with their bits in face_ (which the caller clears). */
void FixWallShearSpring::find_face_grains(std::vector<int> &grains, double *count)
{
  double **x = atom->x;
  const double *radius = atom->radius;
  std::vector<int> &face = face_;
  if (face.size() < size_t(atom->nlocal)) face.resize(atom->nlocal, 0);
  const std::vector<int> &pairs = local_grains().face_pairs;
  /* without branches on the (unpredictable) touching test: every pair
   * writes its grain into the list, which advances only for a grain
   * touching for the first time */
  grains.resize(pairs.size() / 3 + 1);
  int n_grains = 0, n_face[2] = {0, 0};
  for (size_t k = 0; k < pairs.size(); k += 3) {
    const int g = pairs[k], w = pairs[k + 1], bit = pairs[k + 2];
    const double dx = x[g][0] - x[w][0], dy = x[g][1] - x[w][1], dz = x[g][2] - x[w][2];
    const double rs = radius[g] + radius[w];
    const int touches = dx * dx + dy * dy + dz * dz < rs * rs;
    const int was = face[g], added = bit & -touches;
    grains[n_grains] = g;
    n_grains += (was == 0) & (added != 0);
    n_face[0] += added & ~was & 1;
    n_face[1] += (added & ~was) >> 1;
    face[g] = was | added;
  }
  grains.resize(n_grains);
  count[0] = n_face[0];
  count[1] = n_face[1];
  std::sort(grains.begin(), grains.end());
}

void FixWallShearSpring::loss_from_face_grains(const double *T, double *sink, double &lost)
{
  if (!pair_ || !pair_->list) return;
  std::vector<int> &grains = face_grains_;
  const bool from_mean = heat_loss_temperature_ == LOSS_FROM_MEAN;
  /* the face counts and (mean rule) the gouge's temperature sums in one reduction */
  double n[4], nall[4];
  find_face_grains(grains, n);
  if (from_mean) gouge_temperature_sums(T, n + 2);
  MPI_Allreduce(n, nall, from_mean ? 4 : 2, MPI_DOUBLE, MPI_SUM, world);
  const double theta0 = melt_->theta0();
  const double theta_bar = !from_mean ? 0. : nall[3] > 0. ? nall[2] / nall[3] : theta0;
  for (const int i : grains) {
    const double k = ks_given_ ? ks_ : melt_->conductivity(atom->type[i]);
    const double q = meltable::heat::wall_heat_flux(k, from_mean ? theta_bar : T[i], theta0, gap_);
    double p = 0.;
    if (face_[i] & 1) p += q * top_.area / nall[0];
    if (face_[i] & 2) p += q * top_.area / nall[1];
    sink[i] += p;
    lost += p;
    face_[i] = 0;
  }
}

double FixWallShearSpring::compute_vector(int k)
{
  switch (k) {
    case OUT_DRIVER_X: return xd_;
    case OUT_WALL_X: return xw_;
    case OUT_WALL_VX: return v_[0];
    case OUT_DRIVE_FORCE: return drive_force_;
    case OUT_TAU: return -fg_[0] / top_.area;
    case OUT_TAU_OVER_SIGMA: return top_.sigma > 0. ? -fg_[0] / top_.area / top_.sigma : 0.;
    case OUT_SIGMA_YY: return fg_[1] / top_.area;
    case OUT_GAP: return gap_;
    case OUT_DRIVER_WORK: return driver_work_;
    case OUT_WALL_VY: return v_[1];
    case OUT_WALL_Y: return yw_;
    case OUT_LOAD_WORK: return -top_.sigma * top_.area * yw_;
    case OUT_HEAT_LOST: return heat_lost_;
    case OUT_DASHPOT_HEAT: return dashpot_heat_;
    case OUT_CONTAINED: return contained_;
    case OUT_CONTAIN_ENERGY: return contain_energy_;
    default: return 0.;
  }
}

/* restart: the wall and driver state and the cumulative work and heat,
 * after a version and a count (checked on reading) */
static const double kRestartVersion = 2.;   /* 1: unversioned (session 1-2), refused */
static const int kRestartValues = 8;

void FixWallShearSpring::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  const double s[kRestartValues] = {xw_, yw_, xd_, v_[0], v_[1], driver_work_, dashpot_heat_, heat_lost_};
  meltable::restart::write_record(fp, kRestartVersion, s, kRestartValues);
}

void FixWallShearSpring::restart(char *buf)
{
  const double *s = meltable::restart::read_record(buf, kRestartVersion, kRestartValues);
  if (!s)
    fail(error, "the restart file holds another version of this fix's state (written by another meltable "
                "version; rerun from the data file)");
  xw_ = s[0]; yw_ = s[1]; xd_ = s[2]; v_[0] = s[3]; v_[1] = s[4];
  driver_work_ = s[5]; dashpot_heat_ = s[6]; heat_lost_ = s[7];
}
