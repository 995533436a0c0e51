/* meltable: pair loop of `pair_style gran model meltable tangential history`.
 * Physics: the sub-models of meltable_contact_models.h over the kernels of
 * meltable_contact_kernel.h and meltable_bond_kernel.h (docs/model.md
 * sections 2-4); bonds: meltable_bonds.h; docs: docs/pair_gran_meltable.md,
 * docs/architecture.md. */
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
#include "domain.h"
#include "error.h"
#include "fix_contact_history.h"
#include "fix_meltable_bond_store.h"
#include "fix_property_atom.h"
#include "fix_property_global.h"
#include "force.h"
#include "global_properties.h"
#include "meltable_args.h"
#include "meltable_bond_kernel.h"
#include "meltable_contact_kernel.h"
#include "meltable_contact_models.h"
#include "meltable_error.h"
#include "meltable_heat_kernel.h"
#include "meltable_history.h"
#include "meltable_timestep_check.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "output.h"
#include "pair_gran.h"
#include "property_registry.h"
#include "update.h"
#include "utils.h"

using namespace LAMMPS_NS;
namespace mc = meltable::contact;
namespace mb = meltable::bond;
namespace mm = meltable::model;
namespace hs = meltable::history;
namespace mh = meltable::heat;

namespace LIGGGHTS {
namespace PairStyles {

static const char *const kCaller = "pair_style gran model meltable";
static const char *const kMeltThickness = "meltThickness";
static const char *const kDissipatedPower = "dissipatedPower";
static const char *const kStiffnessPower = "stiffnessPower";
/* restart settings: version and number of ints (write_restart_settings) */
static const int kRestartVersion = 4;
static const int kRestartFlags = 7;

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

int64_t GranularMeltable::model_hashcode()
{
  return Utils::generate_gran_hashcode(ContactModels::MELTABLE, ContactModels::TANGENTIAL_HISTORY,
                                       ContactModels::COHESION_OFF, ContactModels::ROLLING_OFF,
                                       ContactModels::SURFACE_DEFAULT);
}

GranularMeltable::GranularMeltable(LAMMPS *lmp, PairGran *parent, int64_t hash)
  : Pointers(lmp), parent_(parent), hash_(hash), history_offset_(-1), history_slots_(0),
    tangential_damping_(true), bond_damping_(true), bond_springs_(true), broken_bond_frozen_(false),
    viscosity_law_(VISCOSITY_CONSTANT),
    bonds_(lmp), pair_params_stride_(0), heat_group_bit_(0), edge_heat_inside_(false),
    yeff_(NULL), geff_(NULL), betaeff_(NULL), coeff_frict_(NULL),
    melt_viscosity_(NULL), melt_modulus_(NULL), activation_temp_(NULL), reference_temp_(NULL),
    viscous_factor_(1.0), stiffness_ledger_(true), fix_melt_(NULL), fix_power_(NULL), fix_stiffness_(NULL), fix_temp_(NULL),
    fix_heat_temp_(NULL), fix_conduction_(NULL), keep_contacts_step_(-1),
    kept_contacts_step_(-1), kept_contacts_build_(-1)
{
  /* the history slots are registered by settings() or, for a pair style
   * read from a restart file, read_restart_settings() */
  instances()[lmp] = this;
}

GranularMeltable::~GranularMeltable()
{
  std::map<const LAMMPS *, GranularMeltable *>::iterator it = instances().find(lmp);
  if (it != instances().end() && it->second == this) instances().erase(it);
  /* the bond records go with the pair style, as LIGGGHTS's contact history does */
  if (modify && modify->find_fix(FixMeltableBondStore::id_name()) >= 0)
    modify->delete_fix(FixMeltableBondStore::id_name());
}

/* The per-contact history, once: the slots kContactStored (the bond slots
 * live in bond records, fix meltable/bond/store), or with contact_output
 * every slot of the table in its order (meltable_history.h). */
void GranularMeltable::register_history_slots(bool contact_output)
{
  if (history_slots_ > 0) return;
  const int n = contact_output ? hs::COUNT : hs::CONTACT_STORED;
  for (int k = 0; k < n; k++) {
    const hs::SlotInfo &slot = hs::slot_info(contact_output ? k : hs::kContactStored[k]);
    const int offset = parent_->add_history_value(slot.name, slot.sign_rule);
    if (k == 0) history_offset_ = offset;
  }
  history_slots_ = n;
}

void GranularMeltable::settings(int nargs, char **args, IContactHistorySetup *)
{
  meltable::KeywordArgs kw(error, kCaller, nargs, args, 0,
                           "tangential_damping on|off, bond_damping on|off, bond_springs on|off, "
                           "broken_bond hertz|frozen_reference, viscosity constant|arrhenius, "
                           "contact_output yes|no");
  bool contact_output = false;
  for (; kw.more(); kw.next()) {
    const std::string key = kw.key();
    if (key == "tangential_damping") tangential_damping_ = kw.flag();
    else if (key == "bond_damping") bond_damping_ = kw.flag();
    else if (key == "bond_springs") bond_springs_ = kw.flag();
    else if (key == "broken_bond") broken_bond_frozen_ = kw.choice({"hertz", "frozen_reference"}) == 1;
    else if (key == "viscosity")
      viscosity_law_ = kw.choice({"constant", "arrhenius"}) == 0 ? VISCOSITY_CONSTANT : VISCOSITY_ARRHENIUS;
    else if (key == "contact_output") contact_output = kw.flag("yes", "no");
    else kw.unknown();
  }
  register_history_slots(contact_output);

  /* per-atom storage: melt thickness (read; created at 0 if the deck has none),
   * dissipated power and the springs' stiffness-change power (written) */
  if (!modify->find_fix_property(kMeltThickness, "property/atom", "scalar", 0, 0, kCaller, false)) {
    const char *fixarg[] = {kMeltThickness, "all", "property/atom", kMeltThickness, "scalar",
                            "yes", "yes", "no", "0.0"};
    modify->add_fix_property_atom(9, const_cast<char **>(fixarg), kCaller);
  }
  for (const char *name : {kDissipatedPower, kStiffnessPower})
    if (!modify->find_fix_property(name, "property/atom", "scalar", 0, 0, kCaller, false)) {
      const char *fixarg[] = {name, "all", "property/atom", name, "scalar", "no", "no", "no", "0.0"};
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
  face_cut_ = false;   /* fix shear/periodic/spring sets it again in its init, after this */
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

  check_type_pair_tables();
  read_viscosity_parameters();
  read_bond_parameters();
  check_time_step();
  tabulate_pair_params();

  fix_melt_ = static_cast<FixPropertyAtom *>(
      modify->find_fix_property(kMeltThickness, "property/atom", "scalar", 0, 0, kCaller, false));
  fix_power_ = static_cast<FixPropertyAtom *>(
      modify->find_fix_property(kDissipatedPower, "property/atom", "scalar", 0, 0, kCaller, false));
  fix_stiffness_ = static_cast<FixPropertyAtom *>(
      modify->find_fix_property(kStiffnessPower, "property/atom", "scalar", 0, 0, kCaller, false));
  if (!fix_melt_ || !fix_power_ || !fix_stiffness_)
    error->all(FLERR, "pair_style gran model meltable: per-atom meltThickness / dissipatedPower / "
                      "stiffnessPower was removed (unfix?); they are created by the pair style");

  /* the bond records (created here, as LIGGGHTS creates its contact-history
   * fix at init: a restart file's records are read in then) */
  const char *store_id = FixMeltableBondStore::id_name();
  if (modify->find_fix(store_id) < 0) {
    const char *fixarg[] = {store_id, "all", "meltable/bond/store"};
    modify->add_fix(3, const_cast<char **>(fixarg));
  }
  FixMeltableBondStore *store = dynamic_cast<FixMeltableBondStore *>(modify->fix[modify->find_fix(store_id)]);
  if (!store)
    error->all(FLERR, "pair_style gran model meltable: fix ID meltable_bond_store is taken by another fix");
  bonds_.set_store(store);
  store->set_sync([this]() { bonds_.sync_copies(parent_); });
}

/* Elastic, damping and friction tables of the types in use: the bad values
 * a deck can give, named. */
void GranularMeltable::check_type_pair_tables()
{
  PropertyRegistry &registry = force->registry;
  /* the types in use (LIGGGHTS fills per-type tables up to this) */
  const int ntypes = force->registry.max_type();
  require_positive_per_type("youngsModulus", registry.getVectorProperty("youngsModulus", kCaller)->data, false);
  {
    const double *nu = registry.getVectorProperty("poissonsRatio", kCaller)->data;
    for (int t = 1; t <= ntypes; t++)
      /* LIGGGHTS refuses nu < 0 before (createYeff); 0.5 gives no finite shear modulus here */
      if (!(nu[t] >= 0. && nu[t] < 0.5)) {
        char buf[256];
        snprintf(buf, sizeof(buf), "%s: poissonsRatio of atom type %d is %g (allowed: 0 <= nu < 0.5)",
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
}

/* An optional fix property/global (NULL where the deck defines none); one
 * defined with another style or too few values stops with LIGGGHTS's error
 * naming the style it needs, instead of being passed over. */
Fix *GranularMeltable::optional_global_property(const char *name, const char *svmstyle, int len)
{
  for (const char *any : {"scalar", "vector", "matrix"})
    if (modify->find_fix_property(name, "property/global", any, 0, 0, kCaller, false))
      return modify->find_fix_property(name, "property/global", svmstyle, len, 0, kCaller, true);
  return NULL;
}

/* meltViscosity (per type), meltViscousFactor and, for viscosity arrhenius,
 * the activation and reference temperatures and the per-atom Temp. */
void GranularMeltable::read_viscosity_parameters()
{
  PropertyRegistry &registry = force->registry;
  /* the types in use (LIGGGHTS fills per-type tables up to this) */
  const int ntypes = force->registry.max_type();
  /* melt viscosity per type (fix property/global meltViscosity peratomtype ...) */
  FixPropertyGlobal *fvisc = registry.getGlobalProperty("meltViscosity", "property/global", "vector",
                                                        ntypes, 0, kCaller);
  melt_viscosity_ = fvisc->get_values() - 1;  /* 1-based */
  require_positive_per_type("meltViscosity", melt_viscosity_, false);

  /* the melt shells' modulus per type (optional: fix property/global
   * meltModulus peratomtype ...; without it melt has no volume of its own) */
  melt_modulus_ = NULL;
  if (Fix *f = optional_global_property("meltModulus", "peratomtype", ntypes)) {
    melt_modulus_ = static_cast<FixPropertyGlobal *>(f)->get_values() - 1;  /* 1-based */
    require_positive_per_type("meltModulus", melt_modulus_, true);
  }

  viscous_factor_ = 1.0;
  if (Fix *f = optional_global_property("meltViscousFactor", "scalar", 0)) {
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
}

/* The time step against the Rayleigh time of the smallest grain
 * (docs/model.md section 10.28): it bounds the Hertz contact time. */
void GranularMeltable::check_time_step()
{
  PropertyRegistry &registry = force->registry;
  const double *E = registry.getVectorProperty("youngsModulus", kCaller)->data;
  const double *nu = registry.getVectorProperty("poissonsRatio", kCaller)->data;
  meltable::timestep::Smallest smallest;
  for (int i = 0; i < atom->nlocal; i++) {
    const double R = atom->radius[i];
    const int t = atom->type[i];
    const double m = atom->rmass ? atom->rmass[i] : atom->mass[t];
    const double rho = meltable::timestep::sphere_density(m, R);
    smallest.offer(meltable::timestep::rayleigh_time(R, rho, E[t], nu[t]), atom->tag[i]);
  }
  smallest.reduce(world);
  meltable::timestep::check(error, comm->me, kCaller, update->dt, smallest, meltable::timestep::kHertzGuard);
}

/* Bond parameters (docs/model.md section 3; docs/pair_gran_meltable.md "Bonds"):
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
  /* flags[0]: the layout version of these settings and of the history
   * (4: bond slots in bond records, contact_output added; 3: broken_bond
   * added, all slots in the history; 2: without broken_bond; older ones are
   * refused) */
  int flags[kRestartFlags] = {kRestartVersion, tangential_damping_ ? 1 : 0, viscosity_law_,
                              bond_damping_ ? 1 : 0, bond_springs_ ? 1 : 0, broken_bond_frozen_ ? 1 : 0,
                              history_slots_ == hs::COUNT ? 1 : 0};
  fwrite(flags, sizeof(int), kRestartFlags, fp);
}

void GranularMeltable::read_restart_settings(FILE *fp, int64_t hashcode)
{
  int flags[kRestartFlags] = {kRestartVersion, 1, VISCOSITY_CONSTANT, 1, 1, 0, 0};
  if (comm->me == 0) {
    int64_t selected = -1;
    size_t n = fread(&selected, sizeof(int64_t), 1, fp);
    if (n != 1 || selected != hash_ || (hashcode != -1 && hashcode != hash_))
      error->one(FLERR, "pair_style gran model meltable: restart file holds another pair style");
    n = fread(flags, sizeof(int), 1, fp);
    if (n == 1 && flags[0] != kRestartVersion)
      error->one(FLERR, "pair_style gran model meltable: restart file written by another meltable version "
                        "(its pair settings have another layout)");
    if (n == 1) n += fread(flags + 1, sizeof(int), kRestartFlags - 1, fp);
    if (n != static_cast<size_t>(kRestartFlags))
      error->one(FLERR, "pair_style gran model meltable: truncated restart settings");
  }
  MPI_Bcast(flags, kRestartFlags, MPI_INT, 0, world);
  tangential_damping_ = flags[1] != 0;
  viscosity_law_ = flags[2];
  bond_damping_ = flags[3] != 0;
  bond_springs_ = flags[4] != 0;
  broken_bond_frozen_ = flags[5] != 0;
  register_history_slots(flags[6] != 0);
}

int GranularMeltable::get_history_offset(const std::string hname)
{
  const int slot = hs::slot_of(hname.c_str());
  if (slot < 0) return -1;
  if (history_slots_ == hs::COUNT) return history_offset_ + slot;
  for (int k = 0; k < history_slots_; k++)
    if (hs::kContactStored[k] == slot) return history_offset_ + k;
  const std::string msg = std::string(kCaller) + ": the history value '" + hname +
                          "' is kept per contact only with the keyword 'contact_output yes'";
  error->all(FLERR, msg.c_str());
  return -1;
}

bool GranularMeltable::contact_match(const std::string mtype, const std::string model)
{
  if (mtype == "normal") return model == "meltable";
  if (mtype == "tangential") return model == "history";
  if (mtype == "surface") return model == "default";
  return false;
}

double GranularMeltable::melt_viscosity_at(int type, double theta) const
{
  if (viscosity_law_ == VISCOSITY_CONSTANT) return melt_viscosity_[type];
  return mc::arrhenius_viscosity(melt_viscosity_[type], activation_temp_[type], theta, reference_temp_[type]);
}

/* Arrhenius: the mean over the molten grains of the contact, each at its
 * own temperature (none molten: the type pair's constant-law value). */
double GranularMeltable::arrhenius_contact_viscosity(int i, int j, int itype, int jtype,
                                                     const mm::PairParams &p) const
{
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
    sum += melt_viscosity_at(types[k], theta);
    n += 1.;
  }
  return n > 0. ? sum / n : p.melt_viscosity;
}

/* What every pair of one step reads: LIGGGHTS's arrays and the step's switches. */
struct GranularMeltable::StepData {
  /* LAMMPS's per-atom 3-vectors are one block each (Memory::grow), so row i
   * is base + 3 i: one load less than through the row pointers */
  const double *x, *v, *omega;
  double *f, *torque;
  const double *radius, *rmass, *mass;
  const int *type, *mask;
  int nlocal, dnum, freeze_group_bit;
  double dt;
  bool update_history;   /* a real step (not compute pair/gran/local re-evaluating forces) */
  double cdf_sq;         /* contact_distance_factor^2 (compute pair/gran/local's reach) */
  double close_sq;       /* contact_distance_factor^2 as stock's pair loop takes it (> 1: pairs apart
                          * within the factor are "close", release_close_pairs) */
  double stretch_limit;  /* a bond stretched beyond this gap breaks in tension: half the skin */
  const double *melt;    /* meltThickness, ghosts included */
  double *power_atom;    /* dissipatedPower (local grains) */
  double *stiffness_atom;  /* stiffnessPower (local grains) */
  const double *temp;      /* Temp, ghosts included (conduction; NULL without fix melt/layer) */
  double *conduction_atom; /* conductionPower (local grains; NULL without fix melt/layer) */
  int *face_sides;         /* set_face_cut: the grains' sides of the cut (local; NULL: no cut) */
  double face_ylo, face_inv_ly;
  const double *mass_rigid;  /* masses of rigid-body grains (fix rigid; NULL without) */
  bool apply_forces;         /* forces are really computed (PairGran::computeflag) */
  bool report;               /* compute pair/gran/local wants the pair (report_pair) */
  bool virial;               /* the virial wants every pair's force (PairGran evflag; any path tallies it) */
  bool plain_step;           /* compute_pair<PATH_RECORD / PATH_WET / PATH_DRY> may take pairs: a real step
                              * with per-atom masses, no rigid bodies, no report, the history without
                              * contact_output */
  bool heat_group_read;      /* the heat share (edge rule) or the conduction read the heat group's bits */
};

meltable::model::PairParams GranularMeltable::pair_params(int itype, int jtype) const
{
  mm::PairParams p;
  p.yeff = yeff_[itype][jtype];
  p.geff = geff_[itype][jtype];
  p.beta = betaeff_[itype][jtype];
  p.mu = coeff_frict_[itype][jtype];
  p.e_star = mc::effective_modulus_from_yeff(p.yeff);
  p.bond_strength = bond_strength_[itype][jtype];
  p.bond_shear_ratio = bond_shear_ratio_[itype][jtype];
  p.tangential_damping = tangential_damping_;
  p.bond_springs = bond_springs_;
  p.bond_damping = bond_damping_;
  p.broken_bond_frozen = broken_bond_frozen_;
  p.melt_viscosity = 0.5 * (melt_viscosity_[itype] + melt_viscosity_[jtype]);   /* docs: "mixing" */
  p.melt_modulus = melt_modulus_ ? 0.5 * (melt_modulus_[itype] + melt_modulus_[jtype]) : 0.;
  set_heat_fields(itype, jtype, p);
  return p;
}

/* What fix melt/layer sets of a type pair's parameters (set_heat_model):
 * the conduction's mean conductivity (0 without the fix) and the ledger
 * switch; the one owner of those fields for pair_params and
 * clear_heat_model. */
void GranularMeltable::set_heat_fields(int itype, int jtype, mm::PairParams &p) const
{
  p.stiffness_ledger = stiffness_ledger_;
  const int n_k = int(heat_conductivity_.size());
  p.mean_conductivity =
      itype < n_k && jtype < n_k ? meltable::harmonic_mean(heat_conductivity_[itype], heat_conductivity_[jtype]) : 0.;
}

void GranularMeltable::clear_heat_model()
{
  stiffness_ledger_ = true;
  heat_group_bit_ = 0;
  edge_heat_inside_ = false;
  heat_conductivity_.clear();
  for (int i = 0; i < pair_params_stride_; i++)
    for (int j = 0; j < pair_params_stride_; j++) set_heat_fields(i, j, pair_params_[i * pair_params_stride_ + j]);
  fix_heat_temp_ = fix_conduction_ = NULL;
  keep_contacts_step_ = -1;
}

/* The sub-models' parameters of every type pair, once per init (the
 * per-type tables do not change during a run). */
void GranularMeltable::tabulate_pair_params()
{
  const int ntypes = force->registry.max_type();   /* the types the registry's tables hold */
  pair_params_stride_ = ntypes + 1;
  pair_params_.assign(pair_params_stride_ * pair_params_stride_, mm::PairParams());
  for (int i = 1; i <= ntypes; i++)
    for (int j = 1; j <= ntypes; j++) pair_params_[i * pair_params_stride_ + j] = pair_params(i, j);
}

/* Masses as stock LIGGGHTS takes them (rigid bodies, a frozen partner).
 * kPlainStep: StepData::plain_step holds, so per-atom masses and no rigid
 * bodies.  damped: ContactGeometry::cores_matter, the only contacts whose
 * dashpots read m_eff; else m_eff is left 0 (one division less per contact
 * where only melt layers touch). */
template <bool kPlainStep>
static inline mm::PairInertia pair_inertia(const GranularMeltable::StepData &s, int i, int j, bool damped)
{
  mm::PairInertia m;
  m.m_i = (kPlainStep || s.rmass) ? s.rmass[i] : s.mass[s.type[i]];
  m.m_j = (kPlainStep || s.rmass) ? s.rmass[j] : s.mass[s.type[j]];
  if (!kPlainStep && s.mass_rigid) {
    if (s.mass_rigid[i] > 0.0) m.m_i = s.mass_rigid[i];
    if (s.mass_rigid[j] > 0.0) m.m_j = s.mass_rigid[j];
  }
  m.R_i = s.radius[i];
  m.R_j = s.radius[j];
  m.frozen_i = (s.mask[i] & s.freeze_group_bit) != 0;
  m.frozen_j = (s.mask[j] & s.freeze_group_bit) != 0;
  m.meff = damped ? mc::effective_mass(m.m_i, m.m_j, m.frozen_i, m.frozen_j) : 0.;
  return m;
}

/* Once per step, before the pair loop: switches, ghost melt data and the
 * bonds apart after a rebuild, the heat tally cleared. */
void GranularMeltable::prepare_step(PairGran *pg, StepData &s, int addflag)
{
  s.x = atom->x ? atom->x[0] : NULL;
  s.v = atom->v ? atom->v[0] : NULL;
  s.omega = atom->omega ? atom->omega[0] : NULL;
  s.f = atom->f ? atom->f[0] : NULL;
  s.torque = atom->torque ? atom->torque[0] : NULL;
  s.radius = atom->radius;
  s.rmass = atom->rmass;
  s.mass = atom->mass;
  s.type = atom->type;
  s.mask = atom->mask;
  s.nlocal = atom->nlocal;
  s.dnum = pg->dnum();
  s.freeze_group_bit = pg->freeze_group_bit();
  s.dt = update->dt;
  s.update_history = pg->computeflag() && pg->shearupdate();
  s.cdf_sq = (neighbor->contactDistanceFactor + 1e-16) * (neighbor->contactDistanceFactor + 1e-16);
  s.close_sq = neighbor->contactDistanceFactor * neighbor->contactDistanceFactor;
  s.stretch_limit = 0.5 * neighbor->skin;
  s.mass_rigid = pg->fr_pair() ? pg->mr_pair() : NULL;
  s.apply_forces = pg->computeflag();
  s.report = pg->cpl() && addflag;
  s.virial = pg->evflag;
  s.plain_step = history_slots_ == hs::CONTACT_STORED && s.update_history && s.apply_forces && !s.report &&
               s.rmass && !s.mass_rigid;

  /* melt thickness of ghosts: valid after every neighbour rebuild (static
   * melt); fix melt/layer sends it after each of its own updates.  A
   * rebuild carries the history only of touching pairs: put back that of
   * bonded pairs that are apart. */
  if (neighbor->ago == 0 || update->setupflag) {
    const double *D = fix_melt_->vector_atom;
    for (int i = 0; i < s.nlocal; i++)
      if (!(D[i] >= 0. && D[i] <= s.radius[i])) {
        char buf[256];
        snprintf(buf, sizeof(buf), "pair_style gran model meltable: meltThickness %g of atom %d outside "
                 "[0, radius %g]", D[i], atom->tag[i], s.radius[i]);
        meltable::stop_one(lmp, FLERR, buf);
      }
    fix_melt_->do_forward_comm();
    if (fix_temp_) fix_temp_->do_forward_comm();
    else if (fix_heat_temp_) fix_heat_temp_->do_forward_comm();
    bonds_.refresh_after_rebuild(pg);
  }
  s.melt = fix_melt_->vector_atom;
  s.power_atom = fix_power_->vector_atom;
  s.stiffness_atom = fix_stiffness_->vector_atom;
  const bool conduction = s.update_history && heat_group_bit_ && fix_conduction_ && fix_heat_temp_;
  s.temp = conduction ? fix_heat_temp_->vector_atom : NULL;
  s.conduction_atom = conduction ? fix_conduction_->vector_atom : NULL;
  if (s.conduction_atom)
    for (int i = 0; i < s.nlocal; i++) s.conduction_atom[i] = 0.;
  s.face_sides = NULL;
  if (face_cut_ && s.conduction_atom) {
    face_sides_.assign(s.nlocal, 0);
    s.face_sides = face_sides_.data();
    s.face_ylo = domain->boxlo[1];
    s.face_inv_ly = 1. / domain->yprd;
  }
  s.heat_group_read = edge_heat_inside_ || s.conduction_atom;
  if (s.update_history) {
    for (int i = 0; i < s.nlocal; i++) s.power_atom[i] = s.stiffness_atom[i] = 0.;
    viscous_power_step_ = 0.;
    bonds_.begin_step();
    /* the other grain's copy of each record: brought in line and kept so
     * by this step's updates only when a restart file is written at its end
     * (else before the next exchange of atoms or the end of the run) */
    const bool restart_now = output->restart_requested(update->ntimestep);
    if (restart_now) bonds_.sync_copies(pg);
    bonds_.set_copies_this_step(restart_now);
  }
}

void GranularMeltable::compute_force(PairGran *pg, int eflag, int vflag, int addflag)
{
  if (eflag || vflag) pg->ev_setup(eflag, vflag);
  else pg->evflag = pg->vflag_fdotr = 0;
  StepData s;
  prepare_step(pg, s, addflag);

  NeighList *const list = pg->list;
  int **first_contact_flag = pg->listgranhistory ? pg->listgranhistory->firstneigh : NULL;
  double **first_contact_hist = pg->listgranhistory ? pg->listgranhistory->firstdouble : NULL;
  const bool keep_contacts = s.update_history && first_contact_flag && update->ntimestep == keep_contacts_step_;
  if (keep_contacts) {
    kept_contacts_.clear();
    kept_contacts_step_ = -1;
  }
  /* Which neighbour pairs the loop evaluates: touching ones and, as their
   * bond is carried also when apart, pairs holding bond state (the flag bit
   * kBondFlag caches MeltableBonds::record_holds_bond_state; kRecordFlag:
   * the pair has a bond record).  As stock, the history of an opened
   * contact is kept until the next rebuild drops it. */
  if (s.close_sq > 1.) release_close_pairs(pg, s);
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    int *const flags = first_contact_flag ? first_contact_flag[i] : NULL;
    double *const all_hist = first_contact_hist ? first_contact_hist[i] : NULL;
    if (!all_hist && list->numneigh[i] > 0)
      error->one(FLERR, "pair_style gran model meltable: contact history missing");
    const int *jlist = list->firstneigh[i];
    /* i's data in locals: the stores of the loop body could alias them */
    const double x_i[3] = {s.x[3 * i], s.x[3 * i + 1], s.x[3 * i + 2]};
    const double radius_i = s.radius[i];
    const bool plain_i = s.plain_step && flags;
    const bool dry_i = plain_i && s.melt[i] == 0.;
    const int jnum = list->numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double *const x_j = s.x + 3 * j;
      const double del[3] = {x_i[0] - x_j[0], x_i[1] - x_j[1], x_i[2] - x_j[2]};
      const double rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
      const double radsum_ij = radius_i + s.radius[j];
      const bool touching = rsq < radsum_ij * radsum_ij;
      int *const flag = flags ? &flags[jj] : NULL;
      /* most neighbour pairs neither touch nor hold a bond */
      if (!touching && !(flag && (*flag & MeltableBonds::kBondFlag))) continue;
      double *const rec = bonds_.record(i, j, flag);
      if (!touching && !(rec && MeltableBonds::record_holds_bond_state(rec))) {
        *flag &= ~MeltableBonds::kBondFlag;
        continue;
      }
      if (keep_contacts) {
        /* member by member in place: an entry built on the stack and copied
         * had its 16-byte load wait on the narrower stores (store forwarding) */
        EvaluatedContact &kept = kept_contacts_.emplace_back();
        kept.i = i;
        kept.j = j;
        kept.flag = flag;
      }
      /* on a plain step, the sub-models specialised at compile time for a
       * pair with a record, a melt-involved or a dry pair without one (the
       * same arithmetic as the general path takes for it) */
      double *const hist = &all_hist[s.dnum * jj];
      if (!plain_i)
        compute_pair<PATH_GENERAL>(pg, s, i, j, flag, hist, rec, del, rsq, touching, addflag);
      else if (rec)
        compute_pair<PATH_RECORD>(pg, s, i, j, flag, hist, rec, del, rsq, touching, addflag);
      else if (dry_i && s.melt[j] == 0.)   /* touching: a pair apart without record was passed over */
        compute_pair<PATH_DRY>(pg, s, i, j, flag, hist, NULL, del, rsq, true, addflag);
      else if (s.melt[i] + s.melt[j] > 0.)   /* melt-involved, as contact_geometry decides it */
        compute_pair<PATH_WET>(pg, s, i, j, flag, hist, NULL, del, rsq, true, addflag);
      else
        compute_pair<PATH_GENERAL>(pg, s, i, j, flag, hist, NULL, del, rsq, true, addflag);
    }
  }
  if (pg->cpl() && addflag) pg->cpl_pair_finalize();
  if (s.update_history) bonds_.synchronise_breaks(pg, *this, s.power_atom);
  if (keep_contacts) {
    kept_contacts_step_ = update->ntimestep;
    kept_contacts_build_ = neighbor->ncalls;
  }
}

const std::vector<GranularMeltable::EvaluatedContact> *GranularMeltable::contacts_of(bigint step) const
{
  return step == kept_contacts_step_ && neighbor->ncalls == kept_contacts_build_ ? &kept_contacts_ : NULL;
}

/* Forces and torques on i and (if local) j (the caller checks that forces
 * are really computed).  Stock LIGGGHTS scales them by PairGran::relax(i),
 * which is 1 in 3.8.0 (fix_relax_contacts.h is a stub whose factor is 1 and
 * that no style installs): x * 1 = x, so the unscaled sums are stock's to
 * the bit. */
inline void GranularMeltable::apply_load(const StepData &s, int i, int j, const double *force,
                                         const double *torque_i, const double *torque_j)
{
  double *const f_i = s.f + 3 * i, *const t_i = s.torque + 3 * i;
  f_i[0] += force[0];
  f_i[1] += force[1];
  f_i[2] += force[2];
  t_i[0] += torque_i[0];
  t_i[1] += torque_i[1];
  t_i[2] += torque_i[2];
  if (j >= s.nlocal) return;
  double *const f_j = s.f + 3 * j, *const t_j = s.torque + 3 * j;
  f_j[0] -= force[0];
  f_j[1] -= force[1];
  f_j[2] -= force[2];
  t_j[0] += torque_j[0];
  t_j[1] += torque_j[1];
  t_j[2] += torque_j[2];
}

/* With neigh_modify contact_distance_factor > 1, before the pair loop: the
 * neighbour pairs the loop passes over (apart, without bond state: its two
 * tests) that are "close", r^2 < factor^2 (R_i + R_j)^2 in stock's order of
 * the products, have their tangential spring cleared (release_close_pair).
 * A pass of its own, so that the default factor 1 costs the loop nothing. */
void GranularMeltable::release_close_pairs(PairGran *pg, const StepData &s)
{
  NeighList *const list = pg->list;
  if (!pg->listgranhistory) return;
  int **first_contact_flag = pg->listgranhistory->firstneigh;
  double **first_contact_hist = pg->listgranhistory->firstdouble;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    int *const flags = first_contact_flag[i];
    const int *jlist = list->firstneigh[i];
    const double *const x_i = s.x + 3 * i;
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double *const x_j = s.x + 3 * j;
      const double del[3] = {x_i[0] - x_j[0], x_i[1] - x_j[1], x_i[2] - x_j[2]};
      const double rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
      const double radsum = s.radius[i] + s.radius[j];
      if (rsq < radsum * radsum || !(rsq < s.close_sq * radsum * radsum)) continue;
      int *const flag = &flags[jj];
      if (*flag & MeltableBonds::kBondFlag) {
        const double *const rec = bonds_.record(i, j, flag);
        if (rec && MeltableBonds::record_holds_bond_state(rec)) continue;   /* the loop evaluates it */
      }
      release_close_pair(s, i, j, flag, &first_contact_hist[i][s.dnum * jj]);
    }
  }
}

/* A close pair (release_close_pairs): its tangential spring cleared as
 * stock's surfacesClose clears it (and, as stock's Hertz and history
 * models, the flag keeps the normal model's bit and loses the tangential
 * one: the zeroed history is carried over rebuilds while the pair stays
 * close).  The spring's energy is heat of this step, split as a contact's
 * (heat_share_of_i).  Stock clears also on the setup of a run, where
 * nothing is tallied (the last step of the run before left no spring on a
 * close pair: it cleared it already). */
void GranularMeltable::release_close_pair(const StepData &s, int i, int j, int *flag, double *hist) const
{
  *flag = (*flag | ContactModels::CONTACT_NORMAL_MODEL) & ~ContactModels::CONTACT_TANGENTIAL_MODEL;
  /* SHEAR_* are the first slots in both layouts; k_t is the last stored one
   * or, with contact_output, at its place in the table */
  static_assert(hs::SHEAR_X == 0 && hs::kContactStored[0] == hs::SHEAR_X &&
                    hs::kContactStored[hs::CONTACT_STORED - 1] == hs::TANGENTIAL_STIFFNESS,
                "the stored history starts with the spring and ends with k_t");
  double *const stored = hist + history_offset_;
  double &kt = stored[history_slots_ == hs::COUNT ? int(hs::TANGENTIAL_STIFFNESS) : hs::CONTACT_STORED - 1];
  const double energy = mm::clear_close_pair_spring(stored + hs::SHEAR_X, kt);
  if (!(s.update_history && energy != 0.)) return;
  mh::tally_contact_heat(s.power_atom, i, j, s.nlocal, heat_share_of_i(i, j), energy / s.dt);
}

/* Conduction Q_ij = 2 a k_s (theta_j - theta_i) (docs/model.md 4.1) over a
 * touching contact of two grains of fix melt/layer's group (the caller
 * checks the group), through the total contact radius a, k_s the type
 * pair's (PairParams::mean_conductivity); into conductionPower, which the
 * fix integrates. */
inline void GranularMeltable::conduct(const StepData &s, int i, int j, double a, double k_s) const
{
  const double q = mh::contact_conductance_of_mean(a, k_s) * (s.temp[j] - s.temp[i]);
  s.conduction_atom[i] += q;
  if (j < s.nlocal) s.conduction_atom[j] -= q;
}

/* With the periodic cell's face cut (set_face_cut): whether the pair
 * straddles the cut plane, its grains' sides marked (local grains only; a
 * ghost's rank marks its own copy) */
inline bool GranularMeltable::across_face(const StepData &s, int i, int j) const
{
  if (!s.face_sides) return false;
  int side_i, side_j;
  if (!mh::face_sides(mh::cell_of(s.x[3 * i + 1], s.face_ylo, s.face_inv_ly),
                      mh::cell_of(s.x[3 * j + 1], s.face_ylo, s.face_inv_ly), side_i, side_j))
    return false;
  s.face_sides[i] |= side_i;
  if (j < s.nlocal) s.face_sides[j] |= side_j;
  return true;
}

/* One pair of one step: the sub-models of meltable_contact_models.h in their
 * order over one geometry, then forces, heat and diagnostics.  kPath (the
 * caller checks it): PATH_RECORD, a pair with a bond record, with contact
 * flags, on a step where StepData::plain_step holds (a real step: history
 * updated, forces applied, no report; per-atom masses, no rigid bodies; the
 * history without contact_output); PATH_WET, such a pair touching, without
 * bond record and melt-involved; PATH_DRY, the same of two grains without
 * melt.
 * The compiler then drops those switches, the bond branches off the
 * record path, and for PATH_DRY the melt branches (the arithmetic left is
 * the general path's for such a pair, so trajectories do not depend on
 * which one ran). */
template <int kPath>
void GranularMeltable::compute_pair(PairGran *pg, const StepData &s, int i, int j, int *flag, double *hist,
                                    double *rec, const double *del, double rsq, bool touching, int addflag)
{
  constexpr bool kPlain = kPath != PATH_GENERAL;  /* StepData::plain_step holds, contact flags */
  constexpr bool kUnbonded = kPath == PATH_WET || kPath == PATH_DRY;
  constexpr bool kDry = kPath == PATH_DRY, kWet = kPath == PATH_WET;
  if (kUnbonded) {
    rec = NULL;
    touching = true;
  }
  const int itype = s.type[i], jtype = s.type[j];
  if (kPlain || flag) *flag |= ContactModels::CONTACT_NORMAL_MODEL | ContactModels::CONTACT_TANGENTIAL_MODEL;
  /* the pair's slots in the table's layout: its history (n_hist slots
   * stored) and its bond record */
  const int n_hist = kPlain ? int(hs::CONTACT_STORED) : history_slots_;
  double slots[hs::COUNT];
  MeltableBonds::load_slots(slots, hist + history_offset_, n_hist, rec);
  const bool update = kPlain || s.update_history;
  const double r = std::sqrt(rsq);
  const double rinv = 1.0 / r;
  const mm::PairParams &p = pair_params_[itype * pair_params_stride_ + jtype];
  const double D_i = kDry ? 0. : s.melt[i], D_j = kDry ? 0. : s.melt[j];
  mc::ContactGeometry g = mc::contact_geometry(s.radius[i], s.radius[j], D_i, D_j, r, slots[hs::DELTA_B]);
  if (kWet) g.melt_involved = true;   /* what contact_geometry found: the caller checked D_i + D_j > 0 */
  /* the dashpots read m_eff: the cores' where they matter, the melt shells' where they carry */
  const mm::PairInertia m = pair_inertia<kPlain>(s, i, j, g.cores_matter || p.melt_modulus > 0.);
  const mm::ContactKinematics k = mm::contact_kinematics(del, rinv, s.v + 3 * i, s.v + 3 * j, s.omega + 3 * i,
                                                         s.omega + 3 * j, g.arm_i, g.arm_j);
  mm::ContactLoad load = {};

  const bool bond_bit = (!kPlain && !flag) || (*flag & MeltableBonds::kBondFlag);
  /* bond state lives in bond records only: a pair without one has none */
  const mm::BondSpringStep bond = (!kUnbonded && rec)
                                      ? mm::bond_springs(slots, g, p, k, s.omega + 3 * i, s.omega + 3 * j, s.dt,
                                                         update, s.stretch_limit, bond_bit, load.power)
                                      : mm::no_bond_step();
  load.stiffness_power += bond.stiffness_power;
  if (bond.mode != mb::INTACT)
    bonds_.record_break(i, j, bond.mode == mb::BROKEN_TENSION ? MeltableBonds::BROKEN_TENSION
                                                              : MeltableBonds::BROKEN_SHEAR,
                        bond.normal_energy, bond.stretched ? 1 : 0);
  if ((kPlain || flag) && update) {
    if (bond.bonded) *flag |= MeltableBonds::kBondFlag;
    else *flag &= ~MeltableBonds::kBondFlag;
  }
  mm::normal_force(g, slots[hs::DELTA_B], bond.bonded, p, m.meff, k.vn, load);
  mm::tangential_force(slots, g, p, m.meff, k, s.dt, update, load);
  if (bond.bonded) mm::bond_loads(slots, bond, p, m, k, load);
  if (!kDry && g.melt_involved && g.delta > 0.) {
    mm::melt_viscous_force(mc::melt_viscous_coefficient(contact_viscosity(i, j, itype, jtype, p), g.reff,
                                                        viscous_factor_), k, load);
    if (p.melt_modulus > 0.) mm::melt_shell_force(g, p, m.meff, k.vn, load);
  }

  ContactModels::ForceData i_forces;
  double torque_j[3];
  mm::contact_force_and_torques(load, k, g, bond.bonded, i_forces.delta_F, i_forces.delta_torque, torque_j);
  if (kPlain || s.apply_forces) apply_load(s, i, j, i_forces.delta_F, i_forces.delta_torque, torque_j);

  /* diagnostics, then on a real step the heat tally, the stiffness-change
   * ledger item (half to each grain; heat: see heat_share_of_i) and
   * fix melt/layer's conduction through the total contact radius */
  slots[hs::CONTACT_RADIUS] = g.a;
  slots[hs::DELTA_S] = g.delta_s;
  slots[hs::MELT_INVOLVED] = g.melt_involved ? 1. : 0.;
  if (update) {
    slots[hs::DISSIPATED_POWER] = load.power;
    /* the heat group's bits of the two grains: looked up once for the heat
     * share and the conduction, when either reads them (without the edge
     * rule the share is a half whatever the bits) */
    const bool i_in = s.heat_group_read && (s.mask[i] & heat_group_bit_);
    const bool j_in = s.heat_group_read && (s.mask[j] & heat_group_bit_);
    const double share_i = mm::heat_share_of_i(i_in, j_in, edge_heat_inside_);
    mh::tally_contact_heat(s.power_atom, i, j, s.nlocal, share_i, load.power);
    /* the melt drag's heat that lands on this rank's grains (fix melt/layer output 20) */
    if (!kDry && load.viscous_power != 0.) viscous_power_step_ += load.viscous_power * mh::share_on_this_rank(j, s.nlocal, share_i);
    /* a wet pair without bond has no spring whose stiffness changes, and
     * without the ledger nothing is computed: their +0 left out (the
     * tallies start at +0, so adding +0 changes no bit) */
    if (!kWet && p.stiffness_ledger) {
      s.stiffness_atom[i] += 0.5 * load.stiffness_power;
      if (j < s.nlocal) s.stiffness_atom[j] += 0.5 * load.stiffness_power;
    }
    if (s.conduction_atom && touching && i_in && j_in && !across_face(s, i, j))
      conduct(s, i, j, g.a, p.mean_conductivity);
    /* pairs without a record gain none here (only Eq. 5 forms bonds) */
    if (!kUnbonded && rec) bonds_.store_record(i, j, flag, rec, slots, bonds_.copies_this_step());
  }
  double *const stored = hist + history_offset_;
  if (n_hist == hs::COUNT)
    for (int k = 0; k < hs::COUNT; k++) stored[k] = slots[k];
  else
    hs::store_contact_stored(stored, slots);

  if (!kPlain && (s.report || s.virial)) report_pair(pg, s, i, j, hist, i_forces, del, rsq, touching, addflag);
  else if (kPlain && s.virial) tally_virial(pg, s, i, j, i_forces.delta_F, del);
}

/* The pair for compute pair/gran/local (which sized its arrays for pairs
 * within contact_distance_factor: a bond stretched beyond touching shows
 * there only with neigh_modify contact_distance_factor > 1) and the virial. */
void GranularMeltable::report_pair(PairGran *pg, const StepData &s, int i, int j, double *hist,
                                   ContactModels::ForceData &i_forces, const double *del, double rsq, bool touching,
                                   int addflag)
{
  const double radsum = s.radius[i] + s.radius[j];
  if (pg->cpl() && addflag && (touching || rsq <= radsum * radsum * s.cdf_sq)) {
    ContactModels::SurfacesIntersectData sidata;
    sidata.is_wall = false;
    sidata.computeflag = pg->computeflag();
    sidata.shearupdate = pg->shearupdate();
    sidata.i = i;
    sidata.j = j;
    sidata.contact_history = hist;
    pg->cpl_add_pair(sidata, i_forces);
  }
  if (s.virial) tally_virial(pg, s, i, j, i_forces.delta_F, del);
}

/* the pair's force on i into the virial (compute pressure; fix
 * shear/periodic/spring reads it every step) */
inline void GranularMeltable::tally_virial(PairGran *pg, const StepData &s, int i, int j, const double *f,
                                           const double *del) const
{
  pg->ev_tally_xyz(i, j, s.nlocal, 0, 0.0, 0.0, f[0], f[1], f[2], del[0], del[1], del[2]);
}

double GranularMeltable::break_copy(int i, int j, double *slots) const
{
  double heat = slots[hs::BOND_ENERGY];
  if (broken_bond_frozen_) {
    const double *radius = atom->radius, *melt = fix_melt_->vector_atom;
    double **x = atom->x;
    /* this step's geometry, as the pair loop computed it */
    const double del[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
    const double r = std::sqrt(del[0] * del[0] + del[1] * del[1] + del[2] * del[2]);
    const mc::ContactGeometry g = mc::contact_geometry(radius[i], radius[j], melt[i], melt[j], r, slots[hs::DELTA_B]);
    heat += mm::break_keeping_frozen_reference(slots[hs::DELTA_B], effective_modulus(atom->type[i], atom->type[j]),
                                               g.reff_s, g.delta_s);
  } else {
    slots[hs::DELTA_B] = 0.;
  }
  mm::clear_bond_springs(slots);
  return heat;
}

double GranularMeltable::heat_share_of_i(int i, int j) const
{
  const int *mask = atom->mask;
  return mm::heat_share_of_i(mask[i] & heat_group_bit_, mask[j] & heat_group_bit_, edge_heat_inside_);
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
