/* meltable: pair loop of `pair_style gran model meltable tangential history`.
 * Physics: meltable_contact_kernel.h (model sections 2-3); docs:
 * docs/pair_gran_meltable.md. */
#include "pair_gran_meltable.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <string>

#include "atom.h"
#include "comm.h"
#include "contact_interface.h"
#include "contact_model_constants.h"
#include "error.h"
#include "fix_contact_history.h"
#include "fix_property_atom.h"
#include "fix_property_global.h"
#include "force.h"
#include "global_properties.h"
#include "meltable_bond_kernel.h"
#include "meltable_contact_kernel.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair_gran.h"
#include "property_registry.h"
#include "update.h"
#include "utils.h"

using namespace LAMMPS_NS;
namespace mc = meltable::contact;
namespace mb = meltable::bond;

namespace LIGGGHTS {
namespace PairStyles {

static const char *const kCaller = "pair_style gran model meltable";
static const char *const kMeltThickness = "meltThickness";
static const char *const kDissipatedPower = "dissipatedPower";

/* one instance per LAMMPS object (fix melt/layer finds it here) */
static std::map<const LAMMPS *, GranularMeltable *> &instances()
{
  static std::map<const LAMMPS *, GranularMeltable *> map;
  return map;
}

GranularMeltable *GranularMeltable::instance(LAMMPS *lmp)
{
  std::map<const LAMMPS *, GranularMeltable *>::iterator it = instances().find(lmp);
  return it == instances().end() ? NULL : it->second;
}

/* s += v dt, then the component along n removed (the stock tangential
 * spring's update, for the bond's shear and bending springs) */
static inline void advance_in_plane(double *s, double v1, double v2, double v3, double dt,
                                    double enx, double eny, double enz)
{
  s[0] += v1 * dt;
  s[1] += v2 * dt;
  s[2] += v3 * dt;
  const double sn = s[0] * enx + s[1] * eny + s[2] * enz;
  s[0] -= sn * enx;
  s[1] -= sn * eny;
  s[2] -= sn * enz;
}

/* a bond removed (broken or melted away): its springs, failure index and
 * spring energy back to 0 */
void GranularMeltable::clear_bond_springs(double *hist) const
{
  for (int k = H_BOND_SHEAR; k <= H_BOND_ENERGY; k++) hist[history_offset_ + k] = 0.;
}

int64_t GranularMeltable::model_hashcode()
{
  return Utils::generate_gran_hashcode(ContactModels::MELTABLE, ContactModels::TANGENTIAL_HISTORY,
                                       ContactModels::COHESION_OFF, ContactModels::ROLLING_OFF,
                                       ContactModels::SURFACE_DEFAULT);
}

GranularMeltable::GranularMeltable(LAMMPS *lmp, PairGran *parent, int64_t hash)
  : Pointers(lmp), parent_(parent), hash_(hash), history_offset_(-1),
    tangential_damping_(true), bond_damping_(true), bond_springs_(true), viscosity_law_(VISCOSITY_CONSTANT),
    bond_strength_given_(false), breaks_step_(-1), warned_stretch_(false),
    yeff_(NULL), geff_(NULL), betaeff_(NULL), coeff_frict_(NULL),
    melt_viscosity_(NULL), activation_temp_(NULL), reference_temp_(NULL),
    viscous_factor_(1.0), fix_melt_(NULL), fix_power_(NULL), fix_temp_(NULL)
{
  /* history slots, in the order of HistorySlot; "1" = antisymmetric under i<->j */
  history_offset_ = parent_->add_history_value("shearx", "1");
  parent_->add_history_value("sheary", "1");
  parent_->add_history_value("shearz", "1");
  parent_->add_history_value("delta_b", "0");
  parent_->add_history_value("contact_radius", "0");
  parent_->add_history_value("delta_s", "0");
  parent_->add_history_value("melt_involved", "0");
  parent_->add_history_value("dissipated_power", "0");
  parent_->add_history_value("tangential_stiffness", "0");
  parent_->add_history_value("bond_shearx", "1");
  parent_->add_history_value("bond_sheary", "1");
  parent_->add_history_value("bond_shearz", "1");
  parent_->add_history_value("bond_rollx", "1");
  parent_->add_history_value("bond_rolly", "1");
  parent_->add_history_value("bond_rollz", "1");
  parent_->add_history_value("bond_twist", "0");
  parent_->add_history_value("bond_failure_index", "0");
  parent_->add_history_value("bond_energy", "0");
  instances()[lmp] = this;
}

GranularMeltable::~GranularMeltable()
{
  std::map<const LAMMPS *, GranularMeltable *>::iterator it = instances().find(lmp);
  if (it != instances().end() && it->second == this) instances().erase(it);
}

void GranularMeltable::settings(int nargs, char **args, IContactHistorySetup *)
{
  for (int iarg = 0; iarg < nargs; iarg += 2) {
    const std::string key = args[iarg];
    if (key != "tangential_damping" && key != "viscosity" && key != "bond_damping" && key != "bond_springs") {
      const std::string msg = std::string(kCaller) + ": unknown keyword '" + key +
                              "' (allowed: tangential_damping on|off, bond_damping on|off, bond_springs on|off, "
                              "viscosity constant|arrhenius)";
      error->all(FLERR, msg.c_str());
    }
    if (iarg + 1 >= nargs) {
      const std::string msg = std::string(kCaller) + ": keyword '" + key + "' needs a value";
      error->all(FLERR, msg.c_str());
    }
    const std::string val = args[iarg + 1];
    if (key == "tangential_damping" || key == "bond_damping" || key == "bond_springs") {
      bool &flag = key == "tangential_damping" ? tangential_damping_ : (key == "bond_damping" ? bond_damping_ : bond_springs_);
      if (val == "on") flag = true;
      else if (val == "off") flag = false;
      else {
        const std::string msg = std::string(kCaller) + ": " + key + " '" + val + "' (allowed: on, off)";
        error->all(FLERR, msg.c_str());
      }
    } else {
      if (val == "constant") viscosity_law_ = VISCOSITY_CONSTANT;
      else if (val == "arrhenius") viscosity_law_ = VISCOSITY_ARRHENIUS;
      else {
        const std::string msg = std::string(kCaller) + ": viscosity '" + val +
                                "' (allowed: constant, arrhenius)";
        error->all(FLERR, msg.c_str());
      }
    }
  }

  /* per-atom storage: melt thickness (read; created at 0 if the deck has none)
   * and dissipated power (written) */
  if (!modify->find_fix_property(kMeltThickness, "property/atom", "scalar", 0, 0, kCaller, false)) {
    const char *fixarg[] = {kMeltThickness, "all", "property/atom", kMeltThickness, "scalar",
                            "yes", "yes", "no", "0.0"};
    modify->add_fix_property_atom(9, const_cast<char **>(fixarg), kCaller);
  }
  if (!modify->find_fix_property(kDissipatedPower, "property/atom", "scalar", 0, 0, kCaller, false)) {
    const char *fixarg[] = {kDissipatedPower, "all", "property/atom", kDissipatedPower, "scalar",
                            "no", "no", "no", "0.0"};
    modify->add_fix_property_atom(9, const_cast<char **>(fixarg), kCaller);
  }
}

void GranularMeltable::require_positive_per_type(const char *name, const double *values, bool allow_zero)
{
  /* the types in use (LIGGGHTS fills per-type tables up to this) */
  const int ntypes = force->registry.max_type();
  for (int t = 1; t <= ntypes; t++) {
    const double v = values[t];
    if (!(std::isfinite(v) && (v > 0. || (allow_zero && v == 0.)))) {
      char buf[512];
      snprintf(buf, sizeof(buf), "%s: %s of atom type %d is %g (allowed: %s)", kCaller, name, t, v,
               allow_zero ? ">= 0" : "> 0");
      error->all(FLERR, buf);
    }
  }
}

void GranularMeltable::init_granular()
{
  if (force->newton_pair)
    error->all(FLERR, "pair_style gran model meltable: needs 'newton off' "
                      "(a pair across ranks is computed on both)");
  if (!comm->ghost_velocity)
    error->all(FLERR, "pair_style gran model meltable: needs ghost velocities "
                      "('communicate single vel yes' or 'comm_modify vel yes')");

  PropertyRegistry &registry = force->registry;
  registry.registerProperty("Yeff", &MODEL_PARAMS::createYeff, kCaller);
  registry.registerProperty("Geff", &MODEL_PARAMS::createGeff, kCaller);
  registry.registerProperty("betaeff", &MODEL_PARAMS::createBetaEff, kCaller);
  registry.registerProperty("coeffFrict", &MODEL_PARAMS::createCoeffFrict, kCaller);
  registry.connect("Yeff", yeff_, kCaller);
  registry.connect("Geff", geff_, kCaller);
  registry.connect("betaeff", betaeff_, kCaller);
  registry.connect("coeffFrict", coeff_frict_, kCaller);

  /* the types in use (LIGGGHTS fills per-type tables up to this) */
  const int ntypes = force->registry.max_type();
  require_positive_per_type("youngsModulus", registry.getVectorProperty("youngsModulus", kCaller)->data, false);
  {
    const double *nu = registry.getVectorProperty("poissonsRatio", kCaller)->data;
    for (int t = 1; t <= ntypes; t++)
      if (!(nu[t] > -1. && nu[t] < 0.5)) {
        char buf[256];
        snprintf(buf, sizeof(buf), "%s: poissonsRatio of atom type %d is %g (allowed: -1 < nu < 0.5)",
                 kCaller, t, nu[t]);
        error->all(FLERR, buf);
      }
  }
  for (int i = 1; i <= ntypes; i++)
    for (int j = 1; j <= ntypes; j++) {
      if (!std::isfinite(betaeff_[i][j]) || betaeff_[i][j] > 0.) {
        char buf[256];
        snprintf(buf, sizeof(buf), "%s: coefficientRestitution of types %d %d gives no finite damping "
                 "(allowed: 0 < e <= 1)", kCaller, i, j);
        error->all(FLERR, buf);
      }
      if (!(coeff_frict_[i][j] >= 0.)) {
        char buf[256];
        snprintf(buf, sizeof(buf), "%s: coefficientFriction of types %d %d is %g (allowed: >= 0)",
                 kCaller, i, j, coeff_frict_[i][j]);
        error->all(FLERR, buf);
      }
    }

  /* melt viscosity per type (fix property/global meltViscosity peratomtype ...) */
  FixPropertyGlobal *fvisc = registry.getGlobalProperty("meltViscosity", "property/global", "vector",
                                                        ntypes, 0, kCaller);
  melt_viscosity_ = fvisc->get_values() - 1;  /* 1-based */
  require_positive_per_type("meltViscosity", melt_viscosity_, false);

  viscous_factor_ = 1.0;
  if (Fix *f = modify->find_fix_property("meltViscousFactor", "property/global", "scalar", 0, 0, kCaller, false)) {
    viscous_factor_ = static_cast<FixPropertyGlobal *>(f)->compute_scalar();
    if (!(viscous_factor_ > 0. && std::isfinite(viscous_factor_))) {
      char buf[256];
      snprintf(buf, sizeof(buf), "%s: meltViscousFactor is %g (allowed: > 0)", kCaller, viscous_factor_);
      error->all(FLERR, buf);
    }
  }

  fix_temp_ = NULL;
  if (viscosity_law_ == VISCOSITY_ARRHENIUS) {
    FixPropertyGlobal *fa = registry.getGlobalProperty("meltViscosityActivationTemperature", "property/global",
                                                       "vector", ntypes, 0, kCaller);
    FixPropertyGlobal *fr = registry.getGlobalProperty("meltViscosityReferenceTemperature", "property/global",
                                                       "vector", ntypes, 0, kCaller);
    activation_temp_ = fa->get_values() - 1;
    reference_temp_ = fr->get_values() - 1;
    require_positive_per_type("meltViscosityActivationTemperature", activation_temp_, true);
    require_positive_per_type("meltViscosityReferenceTemperature", reference_temp_, false);
    fix_temp_ = static_cast<FixPropertyAtom *>(
        modify->find_fix_property("Temp", "property/atom", "scalar", 0, 0, kCaller, false));
    if (!fix_temp_)
      error->all(FLERR, "pair_style gran model meltable: viscosity arrhenius needs the per-atom "
                        "temperature 'Temp' (fix melt/layer, fix heat/gran, or fix property/atom Temp "
                        "scalar yes yes no <theta0>)");
  }

  read_bond_parameters();

  fix_melt_ = static_cast<FixPropertyAtom *>(
      modify->find_fix_property(kMeltThickness, "property/atom", "scalar", 0, 0, kCaller, false));
  fix_power_ = static_cast<FixPropertyAtom *>(
      modify->find_fix_property(kDissipatedPower, "property/atom", "scalar", 0, 0, kCaller, false));
  if (!fix_melt_ || !fix_power_)
    error->all(FLERR, "pair_style gran model meltable: per-atom meltThickness / dissipatedPower "
                      "was removed (unfix?); they are created by the pair style");
}

double GranularMeltable::effective_modulus(int itype, int jtype) const
{
  return mc::effective_modulus_from_yeff(yeff_[itype][jtype]);
}

/* Bond parameters (model section 3; docs/pair_gran_meltable.md "Bonds"):
 *   bondStrength peratomtypepair      sigma_U > 0 (optional: without it bonds never break)
 *   bondShearStiffnessRatio scalar    lambda = k_s / k_n > 0 (optional: Mindlin's 4 G_eff / Y_eff) */
void GranularMeltable::read_bond_parameters()
{
  /* the types in use (LIGGGHTS fills per-type tables up to this) */
  const int ntypes = force->registry.max_type();
  bond_strength_.assign(ntypes + 1, std::vector<double>(ntypes + 1, std::numeric_limits<double>::infinity()));
  bond_shear_ratio_.assign(ntypes + 1, std::vector<double>(ntypes + 1, 0.));
  FixPropertyGlobal *fs = static_cast<FixPropertyGlobal *>(
      modify->find_fix_property("bondStrength", "property/global", "peratomtypepair", ntypes, ntypes, kCaller, false));
  bond_strength_given_ = fs != NULL;
  double ratio = 0.;
  if (Fix *f = modify->find_fix_property("bondShearStiffnessRatio", "property/global", "scalar", 0, 0, kCaller, false)) {
    ratio = static_cast<FixPropertyGlobal *>(f)->compute_scalar();
    if (!(ratio > 0. && std::isfinite(ratio))) {
      char buf[256];
      snprintf(buf, sizeof(buf), "%s: bondShearStiffnessRatio is %g (allowed: > 0, finite)", kCaller, ratio);
      error->all(FLERR, buf);
    }
  }
  for (int i = 1; i <= ntypes; i++)
    for (int j = 1; j <= ntypes; j++) {
      if (fs) {
        const double su = fs->compute_array(i - 1, j - 1);
        if (!(su > 0. && std::isfinite(su))) {
          char buf[256];
          snprintf(buf, sizeof(buf), "%s: bondStrength of types %d %d is %g (allowed: > 0, finite)", kCaller, i, j, su);
          error->all(FLERR, buf);
        }
        bond_strength_[i][j] = su;
      }
      bond_shear_ratio_[i][j] = ratio > 0. ? ratio : mb::mindlin_shear_ratio(geff_[i][j], yeff_[i][j]);
    }
}

void GranularMeltable::write_restart_settings(FILE *fp)
{
  int64_t hash = hash_;
  fwrite(&hash, sizeof(int64_t), 1, fp);
  /* flags[0]: the layout version of these settings (2: session 2) */
  int flags[5] = {2, tangential_damping_ ? 1 : 0, viscosity_law_, bond_damping_ ? 1 : 0, bond_springs_ ? 1 : 0};
  fwrite(flags, sizeof(int), 5, fp);
}

void GranularMeltable::read_restart_settings(FILE *fp, int64_t hashcode)
{
  int flags[5] = {2, 1, VISCOSITY_CONSTANT, 1, 1};
  if (comm->me == 0) {
    int64_t selected = -1;
    size_t n = fread(&selected, sizeof(int64_t), 1, fp);
    if (n != 1 || selected != hash_ || (hashcode != -1 && hashcode != hash_))
      error->one(FLERR, "pair_style gran model meltable: restart file holds another pair style");
    n = fread(flags, sizeof(int), 5, fp);
    if (n == 5 && flags[0] != 2)
      error->one(FLERR, "pair_style gran model meltable: restart file written by another meltable version "
                        "(its contact history has another layout)");
    if (n != 5) error->one(FLERR, "pair_style gran model meltable: truncated restart settings");
  }
  MPI_Bcast(flags, 5, MPI_INT, 0, world);
  tangential_damping_ = flags[1] != 0;
  viscosity_law_ = flags[2];
  bond_damping_ = flags[3] != 0;
  bond_springs_ = flags[4] != 0;
}

int GranularMeltable::get_history_offset(const std::string hname)
{
  static const char *const names[H_COUNT] = {"shearx", "sheary", "shearz", "delta_b",
                                             "contact_radius", "delta_s", "melt_involved",
                                             "dissipated_power", "tangential_stiffness",
                                             "bond_shearx", "bond_sheary", "bond_shearz",
                                             "bond_rollx", "bond_rolly", "bond_rollz",
                                             "bond_twist", "bond_failure_index", "bond_energy"};
  for (int k = 0; k < H_COUNT; k++)
    if (hname == names[k]) return history_offset_ + k;
  return -1;
}

bool GranularMeltable::contact_match(const std::string mtype, const std::string model)
{
  if (mtype == "normal") return model == "meltable";
  if (mtype == "tangential") return model == "history";
  if (mtype == "surface") return model == "default";
  return false;
}

double GranularMeltable::contact_viscosity(int i, int j, int itype, int jtype) const
{
  /* mean of the two types' melt viscosity (docs: "mixing") */
  if (viscosity_law_ == VISCOSITY_CONSTANT)
    return 0.5 * (melt_viscosity_[itype] + melt_viscosity_[jtype]);
  /* Arrhenius: the mean over the molten grains of the contact, each at its
   * own temperature */
  const double *temp = fix_temp_->vector_atom;
  const double *melt = fix_melt_->vector_atom;
  double sum = 0., n = 0.;
  const int who[2] = {i, j}, types[2] = {itype, jtype};
  for (int k = 0; k < 2; k++) {
    if (!(melt[who[k]] > 0.)) continue;
    const double theta = temp[who[k]];
    if (!(theta > 0.))
      error->one(FLERR, "pair_style gran model meltable: viscosity arrhenius needs temperatures > 0 "
                        "(absolute temperature) on molten grains");
    sum += mc::arrhenius_viscosity(melt_viscosity_[types[k]], activation_temp_[types[k]], theta,
                                   reference_temp_[types[k]]);
    n += 1.;
  }
  return n > 0. ? sum / n : 0.5 * (melt_viscosity_[itype] + melt_viscosity_[jtype]);
}

void GranularMeltable::compute_force(PairGran *pg, int eflag, int vflag, int addflag)
{
  if (eflag || vflag) pg->ev_setup(eflag, vflag);
  else pg->evflag = pg->vflag_fdotr = 0;

  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  double **omega = atom->omega;
  double **torque = atom->torque;
  const double *radius = atom->radius;
  const double *rmass = atom->rmass;
  const double *mass = atom->mass;
  const int *type = atom->type;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double dt = update->dt;

  const int inum = pg->list->inum;
  const int *ilist = pg->list->ilist;
  const int *numneigh = pg->list->numneigh;
  int **firstneigh = pg->list->firstneigh;
  int **first_contact_flag = pg->listgranhistory ? pg->listgranhistory->firstneigh : NULL;
  double **first_contact_hist = pg->listgranhistory ? pg->listgranhistory->firstdouble : NULL;
  const int dnum = pg->dnum();
  const int freeze_group_bit = pg->freeze_group_bit();
  const bool update_history = pg->computeflag() && pg->shearupdate();
  /* neighbour lists rebuilt since the last real step: the bond bits are gone */
  const bool flags_reset = neighbor->ago == 0 || update->setupflag || !update_history;
  const double cdf_sq = (neighbor->contactDistanceFactor + 1e-16) * (neighbor->contactDistanceFactor + 1e-16);

  /* melt thickness of ghosts: valid after every neighbour rebuild (static
   * melt); fix melt/layer sends it after each of its own updates. */
  if (neighbor->ago == 0 || update->setupflag) {
    const double *D = fix_melt_->vector_atom;
    for (int i = 0; i < nlocal; i++)
      if (!(D[i] >= 0. && D[i] <= radius[i])) {
        char buf[256];
        snprintf(buf, sizeof(buf), "pair_style gran model meltable: meltThickness %g of atom %d outside "
                 "[0, radius %g]", D[i], atom->tag[i], radius[i]);
        error->one(FLERR, buf);
      }
    fix_melt_->do_forward_comm();
    if (fix_temp_) fix_temp_->do_forward_comm();
  }
  /* a neighbour rebuild carries the history only of touching pairs: put
   * back that of bonded pairs that are apart */
  if (neighbor->ago == 0 || update->setupflag) restore_separated_bonds(pg);
  const double *melt = fix_melt_->vector_atom;
  double *power_atom = fix_power_->vector_atom;
  if (update_history) {
    for (int i = 0; i < nlocal; i++) power_atom[i] = 0.;
    my_breaks_.clear();
  }

  /* what compute pair/gran/local needs of the SurfacesIntersectData */
  ContactModels::SurfacesIntersectData sidata;
  ContactModels::ForceData i_forces, j_forces;
  sidata.is_wall = false;
  sidata.computeflag = pg->computeflag();
  sidata.shearupdate = pg->shearupdate();

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const double xtmp = x[i][0], ytmp = x[i][1], ztmp = x[i][2];
    const double radi = radius[i];
    const int itype = type[i];
    int *const contact_flags = first_contact_flag ? first_contact_flag[i] : NULL;
    double *const all_hist = first_contact_hist ? first_contact_hist[i] : NULL;
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double delx = xtmp - x[j][0];
      const double dely = ytmp - x[j][1];
      const double delz = ztmp - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      const double radj = radius[j];
      const double radsum = radi + radj;
      const bool touching = rsq < radsum * radsum;
      /* not touching: as stock LIGGGHTS, the history of an opened contact
       * is kept until the next neighbour rebuild drops it.  A bonded pair
       * (it touched once, so its contact flag is set) is evaluated out to
       * separation, and a pair whose bond melted away while apart releases
       * its bond springs. */
      int *const flag = contact_flags ? &contact_flags[jj] : NULL;
      if (!touching && !(flag && (*flag & (flags_reset ? ~0 : kBondFlag)))) continue;
      double *const hist = all_hist ? &all_hist[dnum * jj] : NULL;
      if (!hist) error->one(FLERR, "pair_style gran model meltable: contact history missing");
      double &delta_b = hist[history_offset_ + H_DELTA_B];
      /* the bond bit after a rebuild, from the history */
      if (flags_reset && flag && (delta_b > 0. || hist[history_offset_ + H_BOND_ENERGY] != 0.)) *flag |= kBondFlag;
      if (!touching && !(delta_b > 0.) && hist[history_offset_ + H_BOND_ENERGY] == 0.) {
        *flag &= ~kBondFlag;
        continue;
      }

      const int jtype = type[j];
      double *const shear = &hist[history_offset_ + H_SHEAR];
      if (flag) *flag |= ContactModels::CONTACT_NORMAL_MODEL | ContactModels::CONTACT_TANGENTIAL_MODEL;

      const double r = std::sqrt(rsq);
      const double rinv = 1.0 / r;
      const double enx = delx * rinv, eny = dely * rinv, enz = delz * rinv;

      /* effective mass, as stock (rigid bodies, frozen partner) */
      double mi = rmass ? rmass[i] : mass[itype];
      double mj = rmass ? rmass[j] : mass[jtype];
      if (pg->fr_pair()) {
        const double *mass_rigid = pg->mr_pair();
        if (mass_rigid[i] > 0.0) mi = mass_rigid[i];
        if (mass_rigid[j] > 0.0) mj = mass_rigid[j];
      }
      double meff = mi * mj / (mi + mj);
      if (mask[i] & freeze_group_bit) meff = mj;
      if (mask[j] & freeze_group_bit) meff = mi;

      /* relative velocity at the contact point (stock surface model "default") */
      const double vr1 = v[i][0] - v[j][0];
      const double vr2 = v[i][1] - v[j][1];
      const double vr3 = v[i][2] - v[j][2];
      const double vn = vr1 * enx + vr2 * eny + vr3 * enz;
      const double vt1 = vr1 - vn * enx;
      const double vt2 = vr2 - vn * eny;
      const double vt3 = vr3 - vn * enz;
      const double deltan = radsum - r;
      const double cri = radi - 0.5 * deltan;
      const double crj = radj - 0.5 * deltan;
      const double wr1 = (cri * omega[i][0] + crj * omega[j][0]) * rinv;
      const double wr2 = (cri * omega[i][1] + crj * omega[j][1]) * rinv;
      const double wr3 = (cri * omega[i][2] + crj * omega[j][2]) * rinv;
      const double vtr1 = vt1 - (delz * wr2 - dely * wr3);
      const double vtr2 = vt2 - (delx * wr3 - delz * wr1);
      const double vtr3 = vt3 - (dely * wr1 - delx * wr2);

      /* geometry with melt layers (model section 2) */
      const double D_i = melt[i], D_j = melt[j];
      /* D_i + D_j first: the same number whichever grain is "i" (a pair
       * across ranks is evaluated on both with i and j swapped) */
      const double delta_s = deltan - (D_i + D_j);
      const double reff = radi * radj / (radi + radj);
      const double reff_s = mc::effective_radius(radi - D_i, radj - D_j);
      const bool melt_involved = (D_i + D_j) > 0.;
      const double yeff = yeff_[itype][jtype];
      const double e_star = mc::effective_modulus_from_yeff(yeff);
      const double a_s = delta_s > 0. ? std::sqrt(reff_s * delta_s) : 0.;
      double power = 0.;

      /* ---- bond springs and breakage (model section 3; meltable_bond_kernel.h) */
      double *const bshear = &hist[history_offset_ + H_BOND_SHEAR];
      double *const broll = &hist[history_offset_ + H_BOND_ROLL];
      double &btwist = hist[history_offset_ + H_BOND_TWIST];
      bool bonded = delta_b > 0.;
      double a_b = bonded ? std::sqrt(reff_s * delta_b) : 0.;
      /* relative rotation rate: bending part (perpendicular to n), twist rate (along n) */
      const double dw1 = omega[i][0] - omega[j][0];
      const double dw2 = omega[i][1] - omega[j][1];
      const double dw3 = omega[i][2] - omega[j][2];
      const double wn = dw1 * enx + dw2 * eny + dw3 * enz;
      const double wb1 = dw1 - wn * enx, wb2 = dw2 - wn * eny, wb3 = dw3 - wn * enz;
      mb::Stiffness kb = {0., 0., 0., 0.};
      if (bonded) {
        /* bond_springs off: the bond is Eq. 3's bonded branch only */
        if (bond_springs_) kb = mb::stiffness(e_star, a_b, bond_shear_ratio_[itype][jtype]);
        if (update_history) {
          /* the spring stiffnesses follow a_b (which freezing and melting
           * change): the energy this changes without work is heat, as for
           * the Mindlin spring */
          const double sq_prev = bshear[0] * bshear[0] + bshear[1] * bshear[1] + bshear[2] * bshear[2];
          const double rq_prev = broll[0] * broll[0] + broll[1] * broll[1] + broll[2] * broll[2];
          power += (hist[history_offset_ + H_BOND_ENERGY] -
                    mb::spring_energy(kb, sq_prev, rq_prev, btwist * btwist)) / dt;
          /* increments, kept perpendicular to n as the stock shear spring */
          advance_in_plane(bshear, vtr1, vtr2, vtr3, dt, enx, eny, enz);
          advance_in_plane(broll, wb1, wb2, wb3, dt, enx, eny, enz);
          btwist += wn * dt;
        }
        const double sq = bshear[0] * bshear[0] + bshear[1] * bshear[1] + bshear[2] * bshear[2];
        const double rq = broll[0] * broll[0] + broll[1] * broll[1] + broll[2] * broll[2];
        if (update_history && a_b > 0.) {
          /* Mohr-Coulomb on the elastic loads (Eq. 3 normal force, spring
           * shear force and moments): all magnitudes, the same on both
           * copies of a pair */
          const double fn_el = mc::normal_elastic_force_radii(e_star, a_s, a_b, delta_s, delta_b);
          const mb::Stress st = mb::stresses(fn_el, kb.shear * std::sqrt(sq), kb.bending * std::sqrt(rq),
                                             kb.twisting * std::fabs(btwist), a_b);
          const double sigma_u = bond_strength_[itype][jtype];
          const double mu = coeff_frict_[itype][jtype];
          int mode = mb::break_mode(st, sigma_u, mu);
          /* a bond stretched so far that the next neighbour rebuild could
           * drop the pair breaks in tension (rank 0 warns once, after the
           * breaks of the step are gathered) */
          bool stretched = false;
          if (mode == mb::INTACT && -deltan > 0.5 * neighbor->skin) {
            mode = mb::BROKEN_TENSION;
            stretched = true;
          }
          if (mode != mb::INTACT) {
            /* the springs' energy becomes heat; the jump of Eq. 3's energy
             * (the force jumps to the Hertz law of delta_s) is reported
             * with the event, not made heat (it is negative under
             * compression) */
            power += mb::spring_energy(kb, sq, rq, btwist * btwist) / dt;
            BondEvent ev;
            ev.normal_energy = mb::normal_energy_released(e_star, reff_s, delta_s, delta_b);
            ev.stretched = stretched ? 1 : 0;
            const bool i_low = atom->tag[i] < atom->tag[j];
            ev.tag_lo = i_low ? atom->tag[i] : atom->tag[j];
            ev.tag_hi = i_low ? atom->tag[j] : atom->tag[i];
            ev.mode = mode;
            /* contact point, seen from the grain with the smaller tag */
            for (int d = 0; d < 3; d++) {
              const double en = d == 0 ? enx : (d == 1 ? eny : enz);
              ev.x[d] = i_low ? x[i][d] - cri * en : x[j][d] + crj * en;
            }
            my_breaks_.push_back(ev);
            delta_b = 0.;
            clear_bond_springs(hist);
            bonded = false;
            a_b = 0.;
          } else {
            hist[history_offset_ + H_BOND_FAILURE] = mb::failure_index(st, sigma_u, mu);
            hist[history_offset_ + H_BOND_ENERGY] = mb::spring_energy(kb, sq, rq, btwist * btwist);
          }
        }
      } else if (update_history && (!flag || (*flag & kBondFlag)) && hist[history_offset_ + H_BOND_ENERGY] != 0.) {
        /* the bond melted away (fix melt/layer set delta_b = 0): its springs
         * are cleared and their energy becomes heat */
        power += hist[history_offset_ + H_BOND_ENERGY] / dt;
        clear_bond_springs(hist);
      }
      if (flag && update_history) {
        if (bonded) *flag |= kBondFlag;
        else *flag &= ~kBondFlag;
      }
      const bool solid = delta_s > 0. || bonded;

      /* normal force: Eq. 3 + solid damping */
      const double Fn_contact = mc::normal_elastic_force_radii(e_star, a_s, a_b, delta_s, delta_b);
      const double a_solid = (bonded && delta_s <= delta_b) ? a_b : a_s;
      const double gamman = solid ? mc::hertz_normal_damping(yeff, betaeff_[itype][jtype], a_solid, meff) : 0.;
      const double Fn_damping = -gamman * vn;
      double Fn = Fn_damping + Fn_contact;
      power += mc::dashpot_power(gamman, vn * vn);

      /* spring energy at the end of the previous step, 1/2 k_t,prev |xi|^2 */
      double spring_energy_prev = 0., xi_sq_prev = 0.;
      if (update_history) {
        xi_sq_prev = shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2];
        spring_energy_prev = 0.5 * hist[history_offset_ + H_KT] * xi_sq_prev;
      }

      double Ft1 = 0., Ft2 = 0., Ft3 = 0.;
      if (mc::has_friction(melt_involved, delta_s)) {
        /* Mindlin spring with Coulomb limit on dry solid contacts (stock history) */
        if (update_history) {
          shear[0] += vtr1 * dt;
          shear[1] += vtr2 * dt;
          shear[2] += vtr3 * dt;
          const double rsht = shear[0] * enx + shear[1] * eny + shear[2] * enz;
          shear[0] -= rsht * enx;
          shear[1] -= rsht * eny;
          shear[2] -= rsht * enz;
        }
        const double shrmag = std::sqrt(shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2]);
        const double kt = mc::hertz_tangential_stiffness(geff_[itype][jtype], a_s);
        /* the stiffness k_t ~ a_s changes with the overlap: the spring energy
         * this changes without work, 1/2 (k_t - k_t,prev) |xi_prev|^2, is
         * booked as heat (negative when the contact loads) so that heat =
         * mechanical energy removed (docs: energy bookkeeping) */
        if (update_history) {
          power += mc::spring_stiffening_power(spring_energy_prev, kt, xi_sq_prev, dt);
          hist[history_offset_ + H_KT] = kt;
        }
        Ft1 = -(kt * shear[0]);
        Ft2 = -(kt * shear[1]);
        Ft3 = -(kt * shear[2]);
        const double Ft_shear = kt * shrmag;
        const double Ft_friction = coeff_frict_[itype][jtype] * std::fabs(Fn);
        if (Ft_shear > Ft_friction) {
          if (shrmag != 0.0) {
            const double ratio = Ft_friction / Ft_shear;
            power += mc::slip_power(Ft_shear, Ft_friction, kt, dt);
            Ft1 *= ratio;
            Ft2 *= ratio;
            Ft3 *= ratio;
            if (update_history) {
              shear[0] = -Ft1 / kt;
              shear[1] = -Ft2 / kt;
              shear[2] = -Ft3 / kt;
            }
          } else Ft1 = Ft2 = Ft3 = 0.0;
        } else {
          const double gammat = tangential_damping_
              ? mc::hertz_tangential_damping(geff_[itype][jtype], betaeff_[itype][jtype], a_s, meff) : 0.;
          Ft1 -= gammat * vtr1;
          Ft2 -= gammat * vtr2;
          Ft3 -= gammat * vtr3;
          power += mc::dashpot_power(gammat, vtr1 * vtr1 + vtr2 * vtr2 + vtr3 * vtr3);
        }
      } else if (update_history) {
        /* melt-involved (or no solid overlap): no friction, spring cleared;
         * its elastic energy becomes heat */
        shear[0] = shear[1] = shear[2] = 0.;
        hist[history_offset_ + H_KT] = 0.;
        power += spring_energy_prev / dt;
      }

      /* bond: shear force and bending / twisting moments (parallel to the
       * contact forces above), with their dashpots */
      double Mb1 = 0., Mb2 = 0., Mb3 = 0.;
      if (bonded) {
        const double beta = betaeff_[itype][jtype];
        const double gamma_s = bond_damping_ ? mb::damping(kb.shear, beta, meff) : 0.;
        Ft1 -= kb.shear * bshear[0] + gamma_s * vtr1;
        Ft2 -= kb.shear * bshear[1] + gamma_s * vtr2;
        Ft3 -= kb.shear * bshear[2] + gamma_s * vtr3;
        power += mc::dashpot_power(gamma_s, vtr1 * vtr1 + vtr2 * vtr2 + vtr3 * vtr3);
        double gamma_r = 0., gamma_w = 0.;
        if (bond_damping_) {
          double ieff = mb::effective_moment_of_inertia(mi, radi, mj, radj);
          if (mask[i] & freeze_group_bit) ieff = 0.4 * mj * radj * radj;
          if (mask[j] & freeze_group_bit) ieff = 0.4 * mi * radi * radi;
          gamma_r = mb::damping(kb.bending, beta, ieff);
          gamma_w = mb::damping(kb.twisting, beta, ieff);
        }
        const double mw = -(kb.twisting * btwist + gamma_w * wn);
        Mb1 = -(kb.bending * broll[0] + gamma_r * wb1) + mw * enx;
        Mb2 = -(kb.bending * broll[1] + gamma_r * wb2) + mw * eny;
        Mb3 = -(kb.bending * broll[2] + gamma_r * wb3) + mw * enz;
        power += mc::dashpot_power(gamma_r, wb1 * wb1 + wb2 * wb2 + wb3 * wb3) +
                 mc::dashpot_power(gamma_w, wn * wn);
      }

      if (melt_involved && deltan > 0.) {
        /* melt viscous force on the full relative contact velocity */
        const double zeta = mc::melt_viscous_coefficient(contact_viscosity(i, j, itype, jtype), reff,
                                                         viscous_factor_);
        Fn -= zeta * vn;
        Ft1 -= zeta * vtr1;
        Ft2 -= zeta * vtr2;
        Ft3 -= zeta * vtr3;
        power += mc::dashpot_power(zeta, vn * vn + vtr1 * vtr1 + vtr2 * vtr2 + vtr3 * vtr3);
      }

      /* forces and torques on i and j */
      i_forces.delta_F[0] = Fn * enx + Ft1;
      i_forces.delta_F[1] = Fn * eny + Ft2;
      i_forces.delta_F[2] = Fn * enz + Ft3;
      const double tor1 = eny * Ft3 - enz * Ft2;
      const double tor2 = enz * Ft1 - enx * Ft3;
      const double tor3 = enx * Ft2 - eny * Ft1;
      i_forces.delta_torque[0] = -cri * tor1 + Mb1;
      i_forces.delta_torque[1] = -cri * tor2 + Mb2;
      i_forces.delta_torque[2] = -cri * tor3 + Mb3;

      /* diagnostics for compute pair/gran/local */
      hist[history_offset_ + H_CONTACT_RADIUS] = deltan > 0. ? std::sqrt(reff * deltan) : 0.;
      hist[history_offset_ + H_DELTA_S] = delta_s;
      hist[history_offset_ + H_MELT] = melt_involved ? 1. : 0.;
      /* the power turned into heat: only from a real step (not from the
       * re-evaluation of compute pair/gran/local or the setup pass) */
      if (update_history) hist[history_offset_ + H_POWER] = power;

      if (pg->computeflag()) {
        const double relax_i = pg->relax(i);
        f[i][0] += relax_i * i_forces.delta_F[0];
        f[i][1] += relax_i * i_forces.delta_F[1];
        f[i][2] += relax_i * i_forces.delta_F[2];
        torque[i][0] += relax_i * i_forces.delta_torque[0];
        torque[i][1] += relax_i * i_forces.delta_torque[1];
        torque[i][2] += relax_i * i_forces.delta_torque[2];
        if (j < nlocal) {
          const double relax_j = pg->relax(j);
          f[j][0] += relax_j * (-i_forces.delta_F[0]);
          f[j][1] += relax_j * (-i_forces.delta_F[1]);
          f[j][2] += relax_j * (-i_forces.delta_F[2]);
          torque[j][0] += relax_j * (-crj * tor1 - Mb1);
          torque[j][1] += relax_j * (-crj * tor2 - Mb2);
          torque[j][2] += relax_j * (-crj * tor3 - Mb3);
        }
      }
      if (update_history) {
        /* heat: half of the contact's dissipated power to each grain */
        power_atom[i] += 0.5 * power;
        if (j < nlocal) power_atom[j] += 0.5 * power;
      }

      /* compute pair/gran/local sized its arrays for pairs within
       * contact_distance_factor: a bond stretched beyond touching shows
       * there only with neigh_modify contact_distance_factor > 1 */
      if (pg->cpl() && addflag && (touching || rsq <= radsum * radsum * cdf_sq)) {
        sidata.i = i;
        sidata.j = j;
        sidata.contact_history = hist;
        pg->cpl_add_pair(sidata, i_forces);
      }
      if (pg->evflag)
        pg->ev_tally_xyz(i, j, nlocal, 0, 0.0, 0.0, i_forces.delta_F[0], i_forces.delta_F[1],
                         i_forces.delta_F[2], delx, dely, delz);
    }
  }
  if (pg->cpl() && addflag) pg->cpl_pair_finalize();
  if (update_history) synchronise_bond_breaks(pg, power_atom);
}

/* LIGGGHTS's neighbour build (neigh_gran.cpp) copies a pair's history from
 * the contact-history fix only if the pair touches (rsq < (R_i + R_j)^2
 * times contact_distance_factor); a bonded pair in tension beyond touching
 * would lose its bond at every rebuild.  The fix still holds every flagged
 * pair's history (stored at pre_exchange, or read from a restart file), so
 * on rebuild steps the bonded ones are copied back, flagged. */
void GranularMeltable::restore_separated_bonds(PairGran *pg)
{
  FixContactHistory *fh = pg->get_fix_history();
  int **first_flag = pg->listgranhistory ? pg->listgranhistory->firstneigh : NULL;
  double **first_hist = pg->listgranhistory ? pg->listgranhistory->firstdouble : NULL;
  if (!fh || !first_flag || !first_hist || !pg->list) return;
  const int dnum = pg->dnum();
  if (fh->get_dnum() != dnum) return;
  const int *tag = atom->tag;
  NeighList *list = pg->list;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int np = fh->n_partner(i);
    if (np == 0) continue;
    /* any bonded partner at all? (most atoms have none) */
    bool any = false;
    for (int m = 0; m < np && !any; m++) {
      const double *h = fh->contacthistory(i, m);
      any = h[history_offset_ + H_DELTA_B] > 0. || h[history_offset_ + H_BOND_ENERGY] != 0.;
    }
    if (!any) continue;
    const int *jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      if (first_flag[i][jj]) continue;   /* carried by the build */
      const int tj = tag[jlist[jj] & NEIGHMASK];
      for (int m = 0; m < np; m++) {
        if (fh->partner(i, m) != tj) continue;
        const double *h = fh->contacthistory(i, m);
        if (h[history_offset_ + H_DELTA_B] > 0. || h[history_offset_ + H_BOND_ENERGY] != 0.) {
          double *dst = &first_hist[i][dnum * jj];
          for (int d = 0; d < dnum; d++) dst[d] = h[d];
          first_flag[i][jj] = 1 | kBondFlag;
        }
        break;
      }
    }
  }
}

/* After the pair loop of a real step: every rank learns every bond broken
 * this step (they are few), and breaks the copies of those pairs it holds
 * that are still bonded.  The two copies of a pair across ranks (or across
 * a periodic image) see the same loads up to the last bits of the ghost
 * positions, so a bond right at its strength could otherwise break one
 * step later on one side.  The list, sorted by (tag_lo, tag_hi) with one
 * entry per pair, is kept for fix melt/layer's counts and event file. */
void GranularMeltable::synchronise_bond_breaks(PairGran *pg, double *power_atom)
{
  breaks_step_ = update->ntimestep;
  breaks_.clear();
  int mine = static_cast<int>(my_breaks_.size()), total = 0;
  MPI_Allreduce(&mine, &total, 1, MPI_INT, MPI_SUM, world);
  if (total == 0) return;

  /* gather: 8 doubles per event (tags, mode, flag are exact in a double) */
  const int nprocs = comm->nprocs;
  std::vector<int> counts(nprocs), displs(nprocs);
  int mine_d = 8 * mine;
  MPI_Allgather(&mine_d, 1, MPI_INT, &counts[0], 1, MPI_INT, world);
  int sum = 0;
  for (int p = 0; p < nprocs; p++) {
    displs[p] = sum;
    sum += counts[p];
  }
  std::vector<double> send(mine_d + 1), recv(sum + 1);
  for (int k = 0; k < mine; k++) {
    const BondEvent &e = my_breaks_[k];
    double *b = &send[8 * k];
    b[0] = e.tag_lo; b[1] = e.tag_hi; b[2] = e.mode; b[3] = e.x[0]; b[4] = e.x[1]; b[5] = e.x[2];
    b[6] = e.normal_energy;
    b[7] = e.stretched;
  }
  MPI_Allgatherv(&send[0], mine_d, MPI_DOUBLE, &recv[0], &counts[0], &displs[0], MPI_DOUBLE, world);
  for (int k = 0; k < total; k++) {
    const double *b = &recv[8 * k];
    BondEvent e;
    e.tag_lo = static_cast<int>(b[0]);
    e.tag_hi = static_cast<int>(b[1]);
    e.mode = static_cast<int>(b[2]);
    e.x[0] = b[3]; e.x[1] = b[4]; e.x[2] = b[5];
    e.normal_energy = b[6];
    e.stretched = static_cast<int>(b[7]);
    if (e.stretched && !warned_stretch_ && comm->me == 0)
      error->warning(FLERR, "pair_style gran model meltable: a bond stretched beyond half the neighbor "
                            "skin was broken in tension (set bondStrength, or raise the skin)");
    if (e.stretched) warned_stretch_ = true;
    breaks_.push_back(e);
  }
  /* one entry per pair, the same whichever rank found it first */
  std::sort(breaks_.begin(), breaks_.end(), [](const BondEvent &p, const BondEvent &q) {
    if (p.tag_lo != q.tag_lo) return p.tag_lo < q.tag_lo;
    if (p.tag_hi != q.tag_hi) return p.tag_hi < q.tag_hi;
    if (p.mode != q.mode) return p.mode < q.mode;
    for (int d = 0; d < 3; d++)
      if (p.x[d] != q.x[d]) return p.x[d] < q.x[d];
    return false;
  });
  breaks_.erase(std::unique(breaks_.begin(), breaks_.end(), [](const BondEvent &p, const BondEvent &q) {
                  return p.tag_lo == q.tag_lo && p.tag_hi == q.tag_hi;
                }), breaks_.end());

  /* break the copies still bonded (their loads this step were computed with
   * the bond; from the next step on every copy agrees) */
  const int *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const double dt = update->dt;
  const int dnum = pg->dnum();
  double **first_hist = pg->listgranhistory ? pg->listgranhistory->firstdouble : NULL;
  if (!first_hist) return;
  NeighList *list = pg->list;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      double *hist = &first_hist[i][dnum * jj];
      double &delta_b = hist[history_offset_ + H_DELTA_B];
      if (!(delta_b > 0.)) continue;
      const int j = jlist[jj] & NEIGHMASK;
      BondEvent key;
      key.tag_lo = std::min(tag[i], tag[j]);
      key.tag_hi = std::max(tag[i], tag[j]);
      const bool listed = std::binary_search(breaks_.begin(), breaks_.end(), key,
          [](const BondEvent &p, const BondEvent &q) {
            return p.tag_lo != q.tag_lo ? p.tag_lo < q.tag_lo : p.tag_hi < q.tag_hi;
          });
      if (!listed) continue;
      /* as a break in the loop: the springs' energy becomes heat */
      const double heat = hist[history_offset_ + H_BOND_ENERGY];
      hist[history_offset_ + H_POWER] += heat / dt;
      power_atom[i] += 0.5 * heat / dt;
      if (j < nlocal) power_atom[j] += 0.5 * heat / dt;
      delta_b = 0.;
      clear_bond_springs(hist);
    }
  }
}

}  // namespace PairStyles
}  // namespace LIGGGHTS

/* Registration in LIGGGHTS's granular factory (runs at program start; the
 * factory is a function-local singleton, so the order does not matter). */
namespace {
LIGGGHTS::PairStyles::IGranularPairStyle *create_meltable(LAMMPS *lmp, PairGran *parent, int64_t hash)
{
  return new LIGGGHTS::PairStyles::GranularMeltable(lmp, parent, hash);
}
struct MeltableRegistrar {
  MeltableRegistrar()
  {
    LIGGGHTS::PairStyles::Factory::instance().addStyle(
        "gran", LIGGGHTS::PairStyles::GranularMeltable::model_hashcode(), &create_meltable);
  }
} meltable_registrar;
}  // namespace
