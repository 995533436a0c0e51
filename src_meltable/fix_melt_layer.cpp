/* meltable: fix melt/layer (see fix_melt_layer.h, docs/fix_melt_layer.md). */
#include "fix_melt_layer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_property_atom.h"
#include "fix_property_global.h"
#include "force.h"
#include "meltable_args.h"
#include "meltable_bonds.h"
#include "meltable_contact_kernel.h"
#include "meltable_heat_kernel.h"
#include "meltable_history.h"
#include "meltable_error.h"
#include "meltable_restart.h"
#include "meltable_timestep_check.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair_gran.h"
#include "pair_gran_meltable.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;
namespace mh = meltable::heat;
using LIGGGHTS::PairStyles::GranularMeltable;
using LIGGGHTS::PairStyles::MeltableBonds;

static const char *const kStyle = "fix melt/layer";

FixMeltLayer::FixMeltLayer(LAMMPS *lmp, int narg, char **arg)
  : Fix(lmp, narg, arg), theta0_(0.), max_melt_depth_(1.), edge_heat_inside_(true), every_(1), ledger_(true), ledger_sums_complete_(true),
    pair_(NULL),
    meltable_(NULL),
    fix_temp_(NULL), fix_melt_(NULL), fix_vm_(NULL), fix_source_(NULL), fix_sink_(NULL), fix_power_(NULL), fix_stiffness_(NULL), fix_conduction_(NULL),
    fix_dD_(NULL), fix_pending_(NULL), fix_sink_pending_(NULL), heat_generated_(0.), heat_removed_(0.), heat_added_(0.), heat_outside_(0.),
    bonds_formed_(0.), bonds_melted_(0.), bonds_broken_tension_(0.), bonds_broken_shear_(0.), melt_elastic_release_(0.), break_elastic_release_(0.), stiffness_release_(0.), viscous_heat_(0.),
    n_bonds_(0.), n_melt_contacts_(0.),
    reduced_step_(-1), sums_valid_(false), sums_fresh_(false), counts_fresh_(false)
{
  count_and_volume_[0] = count_and_volume_[1] = 0.;
  bool have_theta0 = false;
  meltable::KeywordArgs kw(error, kStyle, narg, arg, 3, "theta0, max_melt_depth, bond_events, edge_contact_heat, every, ledger");
  for (; kw.more(); kw.next()) {
    const std::string key = kw.key();
    if (key == "theta0") {
      theta0_ = kw.number();
      have_theta0 = true;
    } else if (key == "max_melt_depth") {
      max_melt_depth_ = kw.number();
      if (!(max_melt_depth_ > 0. && max_melt_depth_ <= 1.))
        kw.fail("max_melt_depth '" + kw.value() + "' (allowed: 0 < f <= 1, a fraction of the radius)");
    } else if (key == "bond_events") {
      events_path_ = kw.value();
    } else if (key == "edge_contact_heat") {
      edge_heat_inside_ = kw.choice({"inside", "split"}) == 0;
    } else if (key == "every") {
      const double n = kw.number();
      if (!(n >= 1. && n <= 1e9 && n == std::floor(n)))
        kw.fail("every '" + kw.value() + "' (allowed: an integer, 1 <= N <= 1e9, the steps between heat updates)");
      every_ = static_cast<int>(n);
    } else if (key == "ledger") {
      ledger_ = kw.flag("yes", "no");
    } else {
      kw.unknown();
    }
  }
  if (!have_theta0)
    error->all(FLERR, "fix melt/layer: keyword 'theta0' is required (fix ID group melt/layer theta0 <value>)");
  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR, "fix melt/layer: needs per-atom radius and mass (atom_style granular)");

  vector_flag = 1;
  size_vector = OUT_COUNT;
  global_freq = 1;
  extvector = 0;
  restart_global = 1;
  comm_forward = 3;
  for (int k = 0; k < OUT_COUNT; k++) local_[k] = global_[k] = 0.;
}

FixMeltLayer::~FixMeltLayer()
{
  /* the pair style no longer splits heat for this group */
  if (GranularMeltable *pair = GranularMeltable::instance(lmp)) pair->clear_heat_model();
}

int FixMeltLayer::setmask()
{
  return END_OF_STEP;
}

/* Per-atom properties: created here unless the deck (or the pair style)
 * already has them. */
void FixMeltLayer::post_create()
{
  char theta0[64];
  snprintf(theta0, sizeof(theta0), "%.17g", theta0_);
  struct Prop { const char *name, *restart, *ghost, *value; };
  const Prop props[] = {
    {"Temp", "yes", "yes", theta0},
    {"meltThickness", "yes", "yes", "0.0"},
    {"meltVolume", "yes", "no", "0.0"},
    {"heatSource", "yes", "no", "0.0"},
    {"heatSink", "no", "no", "0.0"},
    {"meltThicknessChange", "no", "no", "0.0"},
    {"dissipatedPower", "no", "no", "0.0"},
    {"stiffnessPower", "no", "no", "0.0"},
    {"conductionPower", "no", "no", "0.0"},
    {"heatPending", "yes", "no", "0.0"},
    {"heatSinkPending", "yes", "no", "0.0"},
  };
  for (const Prop &p : props) {
    if (modify->find_fix_property(p.name, "property/atom", "scalar", 0, 0, kStyle, false)) continue;
    const char *fixarg[] = {p.name, "all", "property/atom", p.name, "scalar", p.restart, p.ghost, "no", p.value};
    modify->add_fix_property_atom(9, const_cast<char **>(fixarg), kStyle);
  }
}

void FixMeltLayer::connect_properties()
{
  auto find = [this](const char *name) {
    FixPropertyAtom *f = static_cast<FixPropertyAtom *>(
        modify->find_fix_property(name, "property/atom", "scalar", 0, 0, kStyle, false));
    if (!f) {
      const std::string msg = std::string(kStyle) + ": per-atom property '" + name + "' is missing (removed?)";
      error->all(FLERR, msg.c_str());
    }
    return f;
  };
  fix_temp_ = find("Temp");
  fix_melt_ = find("meltThickness");
  fix_vm_ = find("meltVolume");
  fix_source_ = find("heatSource");
  fix_sink_ = find("heatSink");
  fix_dD_ = find("meltThicknessChange");
  fix_power_ = find("dissipatedPower");
  fix_stiffness_ = find("stiffnessPower");
  fix_conduction_ = find("conductionPower");
  fix_pending_ = find("heatPending");
  fix_sink_pending_ = find("heatSinkPending");
}

void FixMeltLayer::init()
{
  pair_ = static_cast<PairGran *>(force->pair_match("gran", 1));
  meltable_ = GranularMeltable::instance(lmp);
  if (!pair_ || !pair_->contact_match("normal", "meltable") || !meltable_)
    error->all(FLERR, "fix melt/layer: needs pair_style gran model meltable tangential history");

  const int ntypes = atom->ntypes;
  auto per_type = [&](const char *name, std::vector<double> &out) {
    FixPropertyGlobal *f = static_cast<FixPropertyGlobal *>(
        modify->find_fix_property(name, "property/global", "vector", ntypes, 0, kStyle));
    out.assign(ntypes + 1, 0.);
    for (int t = 1; t <= ntypes; t++) out[t] = f->compute_vector(t - 1);
  };
  per_type("thermalConductivity", conductivity_);
  per_type("thermalCapacity", capacity_);
  per_type("meltingTemperature", theta_m_);
  latent_.assign(ntypes + 1, 0.);
  const bool have_latent =
      modify->find_fix_property("latentHeat", "property/global", "vector", ntypes, 0, kStyle, false) != NULL;
  if (have_latent) per_type("latentHeat", latent_);

  for (int t = 1; t <= ntypes; t++) {
    char buf[512];
    if (!(capacity_[t] > 0.) || !std::isfinite(capacity_[t])) {
      snprintf(buf, sizeof(buf), "%s: thermalCapacity of atom type %d is %g (allowed: > 0)", kStyle, t, capacity_[t]);
      error->all(FLERR, buf);
    }
    if (!(conductivity_[t] >= 0.) || !std::isfinite(conductivity_[t])) {
      snprintf(buf, sizeof(buf), "%s: thermalConductivity of atom type %d is %g (allowed: >= 0)", kStyle, t,
               conductivity_[t]);
      error->all(FLERR, buf);
    }
    if (!(theta_m_[t] > theta0_) || !std::isfinite(theta_m_[t])) {
      snprintf(buf, sizeof(buf), "%s: meltingTemperature of atom type %d is %g (allowed: > theta0 = %g)", kStyle, t,
               theta_m_[t], theta0_);
      error->all(FLERR, buf);
    }
    if (!have_latent) latent_[t] = capacity_[t] * (theta_m_[t] - theta0_);  /* default L_m = c_p dtheta_m */
    if (!(latent_[t] > 0.) || !std::isfinite(latent_[t])) {
      snprintf(buf, sizeof(buf), "%s: latentHeat of atom type %d is %g (allowed: > 0)", kStyle, t, latent_[t]);
      error->all(FLERR, buf);
    }
  }
  connect_properties();
  /* the pair loop tallies conduction between group grains for this fix */
  meltable_->set_heat_model(groupbit, edge_heat_inside_, conductivity_, fix_temp_, fix_conduction_, ledger_);
  check_time_step();

  /* collective; the bonds' owner writes the events */
  meltable_->bonds().open_event_file(events_path_, id);
}

/* The time step against the viscous time m* / zeta of the melt drag and the
 * conduction time m c_p/(2 k_s R) of the smallest group grain
 * (docs/model.md section 10.28); the viscosity at theta_m, the coldest melt. */
void FixMeltLayer::check_time_step()
{
  namespace mt = meltable::timestep;
  mt::Smallest viscous, conduction;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    const int t = atom->type[i];
    const double R = atom->radius[i];
    const double m = atom->rmass ? atom->rmass[i] : atom->mass[t];
    const double zeta = meltable::contact::melt_viscous_coefficient(meltable_->melt_viscosity_at(t, theta_m_[t]),
                                                                    0.5 * R, meltable_->viscous_factor());
    viscous.offer(mt::viscous_time(0.5 * m, zeta), atom->tag[i]);
    conduction.offer(mt::conduction_time(m, capacity_[t], conductivity_[t], R), atom->tag[i]);
  }
  viscous.reduce(world);
  conduction.reduce(world);
  mt::check(error, comm->me, kStyle, update->dt, viscous, mt::kViscousGuard);
  /* heat is integrated every `every` steps: the conduction step is every dt */
  mt::check(error, comm->me, kStyle, every_ * update->dt, conduction, mt::kConductionGuard,
            every_ > 1 ? "every x timestep" : "timestep");
}

/* The deck may have set meltThickness (set ... property/atom): the molten
 * volume follows it, and a grain holding melt sits at theta_m. */
void FixMeltLayer::sync_melt_volume_with_thickness()
{
  const int nlocal = atom->nlocal;
  const double *radius = atom->radius;
  const int *type = atom->type;
  double *D = fix_melt_->vector_atom;
  double *Vm = fix_vm_->vector_atom;
  double *T = fix_temp_->vector_atom;
  for (int i = 0; i < nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    const double R = radius[i];
    if (D[i] < 0. || D[i] > max_melt_depth_ * R * (1. + 1e-12)) {
      char buf[256];
      snprintf(buf, sizeof(buf), "%s: meltThickness %g of atom %d outside [0, max_melt_depth * radius = %g]",
               kStyle, D[i], atom->tag[i], max_melt_depth_ * R);
      meltable::stop_one(lmp, FLERR, buf);
    }
    const double Vmax = max_melt_depth_ < 1. ? mh::melt_volume(R, max_melt_depth_ * R) : mh::sphere_volume(R);
    if (D[i] > max_melt_depth_ * R) D[i] = max_melt_depth_ * R;
    const double D_of_Vm = (max_melt_depth_ < 1. && Vm[i] >= Vmax) ? max_melt_depth_ * R : mh::melt_thickness(R, Vm[i]);
    if (D_of_Vm != D[i]) Vm[i] = D[i] > 0. ? std::min(mh::melt_volume(R, D[i]), Vmax) : 0.;
    if (Vm[i] > 0. && Vm[i] < Vmax && T[i] < theta_m_[type[i]]) T[i] = theta_m_[type[i]];
  }
}

void FixMeltLayer::setup(int)
{
  connect_properties();
  sync_melt_volume_with_thickness();
  double *dD = fix_dD_->vector_atom;
  for (int i = 0; i < atom->nlocal; i++) dD[i] = 0.;
  comm->forward_comm_fix(this);
  count_contacts();
  local_sums();
  keep_contacts_of_next_heat_step();
}

/* The walk over the pair style's neighbour-list entries that both contact
 * passes share: every entry (i, j) that passes `wanted(i, j)` (tested
 * before the distance is taken) and touches or holds a bond (a bond holds
 * its grains also beyond touching; a pair that never touched, contact flag
 * 0, has none) is handed to visit(i, j, flag, touching, delta) with the
 * total overlap delta = R_i + R_j - r.  On a step whose pair loop kept the
 * entries it evaluated (GranularMeltable::contacts_of: touching, or holding
 * bond state; those of the whole list in its order) only those are
 * candidates: no entry the full walk would visit is left out, and the
 * visits are the same in the same order. */
template <class Wanted, class Visit>
void FixMeltLayer::for_each_contact(Wanted wanted, Visit visit)
{
  double **x = atom->x;
  const double *radius = atom->radius;
  MeltableBonds &bonds = meltable_->bonds();
  auto consider = [&](int i, int j, int *flag) {
    if (!wanted(i, j)) return;
    const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
    const double rsq = dx * dx + dy * dy + dz * dz;
    const double radsum = radius[i] + radius[j];
    const bool touching = rsq < radsum * radsum;
    if (!touching && (!*flag || !bonds.is_bonded(i, j, flag))) return;
    visit(i, j, flag, touching, radsum - std::sqrt(rsq));
  };
  if (const std::vector<GranularMeltable::EvaluatedContact> *kept = meltable_->contacts_of(update->ntimestep)) {
    for (const GranularMeltable::EvaluatedContact &c : *kept) consider(c.i, c.j, c.flag);
    return;
  }
  NeighList *list = pair_->list;
  int **first_flag = pair_->listgranhistory ? pair_->listgranhistory->firstneigh : NULL;
  if (!list || !first_flag) return;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) consider(i, jlist[jj] & NEIGHMASK, &first_flag[i][jj]);
  }
}

/* The pair loop keeps its contacts on the next heat step (for_each_contact). */
void FixMeltLayer::keep_contacts_of_next_heat_step()
{
  meltable_->keep_contacts_at((update->ntimestep / every_ + 1) * every_);
}

bool FixMeltLayer::reports_pair(int i, int j) const
{
  return j < atom->nlocal || atom->tag[i] < atom->tag[j];
}

/* Eq. 5 after the melt changed: the bond overlap of every contact of two
 * group grains of which a melt layer changed this step follows it
 * (MeltableBonds::follow_melt), and the elastic energy the change frees
 * without work is tallied for the contacts with a group grain (output 16,
 * an item of the energy ledger; half counted for each local grain; not
 * with ledger no).  Pairs
 * whose two layers did not change are passed over before their distance is
 * taken, those without record and without solid overlap before and after
 * the change (melt_change_is_inert_without_bond) after it.  The counts and
 * the sum run in locals, in the order of the visits. */
void FixMeltLayer::follow_melt_pass()
{
  namespace mc = meltable::contact;
  const int *mask = atom->mask, *type = atom->type;
  const double *radius = atom->radius;
  const double *D = fix_melt_->vector_atom, *dD = fix_dD_->vector_atom;
  const int bit = groupbit, nlocal = atom->nlocal;
  MeltableBonds &bonds = meltable_->bonds();
  double formed = bonds_formed_, melted = bonds_melted_, release = melt_elastic_release_;
  const bool ledger = ledger_;
  /* Eq. 5 needs both grains in the group; output 16 one of them */
  for_each_contact(
      [&](int i, int j) {
        return (dD[i] != 0. || dD[j] != 0.) &&
               (ledger ? ((mask[i] & bit) || (mask[j] & bit)) : ((mask[i] & bit) && (mask[j] & bit)));
      },
      [&](int i, int j, int *flag, bool, double delta) {
        const mc::MeltChange c = mc::melt_change_at_contact(radius[i], radius[j], D[i], D[j], dD[i], dD[j], delta);
        /* most contacts of a melting gouge: only the melt layers touch, no
         * record; nothing to do */
        if (!(*flag & MeltableBonds::kRecordFlag) &&
            mh::melt_change_is_inert_without_bond(c.delta_s_before, c.delta_s_after))
          return;
        double old, now;
        if ((mask[i] & bit) && (mask[j] & bit)) {
          const MeltableBonds::MeltStep step =
              bonds.follow_melt(i, j, flag, c.delta_s_after, dD[i], dD[j], reports_pair(i, j));
          if (step.kind == MeltableBonds::FORMED) formed += 1.;
          if (step.kind == MeltableBonds::MELTED) melted += 1.;
          old = step.delta_b_old;
          now = step.delta_b_new;
        } else {
          const double *rec = bonds.record(i, j, flag);
          old = now = rec ? rec[MeltableBonds::kRecordDeltaB] : 0.;
        }
        if (!ledger) return;
        /* Eq. 3's energy and the melt shells' (docs/model.md 3.7) */
        const double half =
            0.5 * (mc::melt_change_elastic_release(meltable_->effective_modulus(type[i], type[j]), c, old, now) +
                   mc::melt_change_shell_release(meltable_->melt_modulus(type[i], type[j]), c));
        release += j < nlocal ? 2. * half : half;
      });
  bonds_formed_ = formed;
  bonds_melted_ = melted;
  melt_elastic_release_ = release;
}

/* This step's bonds and melt-involved contacts between group grains (outputs
 * 9 and 12), each pair on one rank only. */
void FixMeltLayer::count_contacts()
{
  const int *mask = atom->mask;
  const double *D = fix_melt_->vector_atom;
  const int bit = groupbit;
  MeltableBonds &bonds = meltable_->bonds();
  n_bonds_ = n_melt_contacts_ = 0.;
  counts_fresh_ = true;
  for_each_contact(
      [&](int i, int j) { return (mask[i] & bit) && (mask[j] & bit) && reports_pair(i, j); },
      [&](int i, int j, int *flag, bool touching, double) {
        /* apart, the walk passes bonded pairs only */
        if (!touching || bonds.is_bonded(i, j, flag)) n_bonds_ += 1.;
        if (touching && D[i] + D[j] > 0.) n_melt_contacts_ += 1.;
      });
}

/* Each step: the heat of the step (conduction, dissipation, sources; sinks
 * apart) is added to the grain's pending heat (heatPending, heatSinkPending);
 * on a heat step (timestep a multiple of `every`) the pending heat goes into
 * the grain with the exact phase split, the melt layers follow, and Eq. 5
 * follows them at the contacts.  With every 1 each step is a heat step. */
void FixMeltLayer::end_of_step()
{
  const int nlocal = atom->nlocal;
  const double dt = update->dt;
  const bool heat_step = update->ntimestep % every_ == 0;
  /* conduction over the contacts: tallied by the pair loop of this step
   * (GranularMeltable::conduct, set_heat_model) */
  const double *conduction = fix_conduction_->vector_atom;
  const double *source = fix_source_->vector_atom;
  double *sink = fix_sink_->vector_atom;
  double *dD = fix_dD_->vector_atom;
  double *pending = fix_pending_->vector_atom;
  double *sink_pending = fix_sink_pending_->vector_atom;
  const double *power = fix_power_->vector_atom;
  const double *stiffness = fix_stiffness_->vector_atom;
  const int *mask = atom->mask;
  /* the running sums in locals, in the same order (the stores to the
   * per-grain arrays could alias the members, which the compiler then
   * reloads and stores for every grain); the sink heat a heat step
   * removes is added where apply_pending_heat added it (+0 without sink:
   * the sum is never -0, so no bit changes) */
  double stiffness_release = stiffness_release_, heat_outside = heat_outside_;
  double heat_generated = heat_generated_, heat_added = heat_added_, heat_removed = heat_removed_;
  const GrainHeatArrays grains = grain_heat_arrays();
  if (!ledger_) ledger_sums_complete_ = false;
  viscous_heat_ += meltable_->viscous_power_step() * dt;
  for (int i = 0; i < nlocal; i++) {
    dD[i] = 0.;
    /* the springs' stiffness-change energy: a ledger item of every grain (output 18) */
    stiffness_release += stiffness[i] * dt;
    if (!(mask[i] & groupbit)) {
      /* heat the contacts put into grains outside the group (e.g. wall
       * grains): not stored, reported as output 13 */
      heat_outside += power[i] * dt;
      continue;
    }
    /* net heat: conduction + generation + external source (section 5);
     * boundary sinks (heatSink, filled each step by other fixes) apart, as
     * they are bounded by the heat content when they are applied */
    pending[i] += (conduction[i] + power[i] + source[i]) * dt;
    if (sink[i] > 0.) sink_pending[i] += sink[i] * dt;
    sink[i] = 0.;
    if (heat_step) {
      heat_removed += apply_pending_heat(i, grains);
      check_grain(i);
    }
    heat_generated += power[i] * dt;
    if (source[i] > 0.) heat_added += source[i] * dt;
    else heat_removed -= source[i] * dt;
  }
  stiffness_release_ = stiffness_release;
  heat_outside_ = heat_outside;
  heat_generated_ = heat_generated;
  heat_added_ = heat_added;
  heat_removed_ = heat_removed;
  if (heat_step) {
    comm->forward_comm_fix(this);
    /* Eq. 5 and the elastic energy it frees where a melt layer changed */
    if (melt_changed_here()) follow_melt_pass();
  }
  keep_contacts_of_next_heat_step();
  /* the bond and melt-contact counts and the sums of the outputs are taken
   * when an output asks for them (compute_vector: the same state, as
   * nothing moves before the output) */
  counts_fresh_ = false;
  bond_events_of_step();
  sums_fresh_ = false;
  reduced_step_ = -1;
}

/* Grain i of the group, once its heat is applied: finite velocity and
 * temperature, and a travel per step within the bound of
 * meltable::timestep::grain_fault; a fault stops the run naming the grain,
 * the step and the quantity. */
void FixMeltLayer::check_grain(int i) const
{
  namespace mt = meltable::timestep;
  const double T = fix_temp_->vector_atom[i];
  const double dt = update->dt;
  const double *v = atom->v[i];
  const mt::GrainFault fault = mt::grain_fault(v, T, atom->radius[i], dt);
  if (fault == mt::GrainFault::NONE) return;
  char buf[512];
  const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (fault == mt::GrainFault::TOO_FAST)
    snprintf(buf, sizeof(buf), "fix melt/layer: atom %ld at step %ld: speed %g moves it %g of its radius per "
             "step (allowed: at most %g; the time step is too large or a force blew up)",
             static_cast<long>(atom->tag[i]), static_cast<long>(update->ntimestep), speed,
             speed * dt / atom->radius[i], mt::kMaxTravel);
  else
    snprintf(buf, sizeof(buf), "fix melt/layer: atom %ld at step %ld: %s %g (allowed: finite)",
             static_cast<long>(atom->tag[i]), static_cast<long>(update->ntimestep),
             fault == mt::GrainFault::VELOCITY_NOT_FINITE ? "velocity" : "temperature",
             fault == mt::GrainFault::VELOCITY_NOT_FINITE ? speed : T);
  meltable::stop_one(lmp, FLERR, buf);
}

FixMeltLayer::GrainHeatArrays FixMeltLayer::grain_heat_arrays() const
{
  GrainHeatArrays a;
  a.type = atom->type;
  a.radius = atom->radius;
  a.rmass = atom->rmass;
  a.T = fix_temp_->vector_atom;
  a.D = fix_melt_->vector_atom;
  a.Vm = fix_vm_->vector_atom;
  a.dD = fix_dD_->vector_atom;
  a.pending = fix_pending_->vector_atom;
  a.sink_pending = fix_sink_pending_->vector_atom;
  return a;
}

/* Grain i's pending heat into its temperature and melt volume (the exact
 * phase split of meltable_heat_kernel.h), then its pending sink, never
 * below theta0, i.e. at most the heat content above solid at theta0; the
 * melt thickness and its change follow.  Returns the sink heat removed. */
double FixMeltLayer::apply_pending_heat(int i, const GrainHeatArrays &a) const
{
  const int t = a.type[i];
  const double R = a.radius[i];
  const double V = mh::sphere_volume(R);
  const double C = a.rmass[i] * capacity_[t];
  const double rhoL = a.rmass[i] / V * latent_[t];
  /* the meltable volume: the whole grain, or its outer shell of depth f R */
  const double Vmax = max_melt_depth_ < 1. ? mh::melt_volume(R, max_melt_depth_ * R) : V;
  mh::PhaseState s = mh::add_heat({a.T[i], a.Vm[i]}, a.pending[i], C, rhoL, Vmax, theta_m_[t]);
  a.pending[i] = 0.;
  double removed = 0.;
  if (a.sink_pending[i] > 0.) {
    const double above = mh::heat_content(s, C, rhoL) - C * theta0_;
    removed = std::min(a.sink_pending[i], std::max(above, 0.));
    s = mh::add_heat(s, -removed, C, rhoL, Vmax, theta_m_[t]);
  }
  a.sink_pending[i] = 0.;
  /* a fully molten shell has D = f R exactly (the inverse may round above it) */
  const double D_new = (max_melt_depth_ < 1. && s.Vm >= Vmax) ? max_melt_depth_ * R : mh::melt_thickness(R, s.Vm);
  a.dD[i] = D_new - a.D[i];
  a.D[i] = D_new;
  a.T[i] = s.theta;
  a.Vm[i] = s.Vm;
  return removed;
}

/* Whether any local or ghost grain's melt layer changed this step (dD of
 * ghosts: sent by the forward communication just before). */
bool FixMeltLayer::melt_changed_here() const
{
  const double *dD = fix_dD_->vector_atom;
  const int n = atom->nlocal + atom->nghost;
  for (int i = 0; i < n; i++)
    if (dD[i] != 0.) return true;
  return false;
}

/* This step's bond breaks (the pair style's list, the same on every rank)
 * counted on rank 0; the bonds' owner writes the events file. */
void FixMeltLayer::bond_events_of_step()
{
  MeltableBonds &bonds = meltable_->bonds();
  if (bonds.breaks_step() == update->ntimestep && comm->me == 0)
    for (const MeltableBonds::Event &e : bonds.breaks()) {
      if (e.kind == MeltableBonds::BROKEN_TENSION) bonds_broken_tension_ += 1.;
      else bonds_broken_shear_ += 1.;
      break_elastic_release_ += e.normal_energy;
    }
  bonds.write_step_events();
}

void FixMeltLayer::local_sums()
{
  const int nlocal = atom->nlocal;
  const double *radius = atom->radius;
  const double *rmass = atom->rmass;
  const int *type = atom->type;
  const double *T = fix_temp_->vector_atom;
  const double *Vm = fix_vm_->vector_atom;
  const double *pending = fix_pending_->vector_atom;
  double n = 0., sumT = 0., maxT = -1e300, sumVm = 0., sumV = 0., latent = 0., sensible = 0., heat_pending = 0.;
  for (int i = 0; i < nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    const int t = type[i];
    const double V = mh::sphere_volume(radius[i]);
    n += 1.;
    sumT += T[i];
    maxT = std::max(maxT, T[i]);
    sumVm += Vm[i];
    sumV += V;
    latent += rmass[i] / V * latent_[t] * Vm[i];
    sensible += rmass[i] * capacity_[t] * T[i];
    heat_pending += pending[i];
  }
  /* sums (and the count in OUT_MEAN_TEMP's place until reduced) */
  local_[OUT_MEAN_TEMP] = sumT;
  local_[OUT_MAX_TEMP] = maxT;
  local_[OUT_MELT_FRACTION] = sumVm;
  local_[OUT_LATENT] = latent;
  local_[OUT_SENSIBLE] = sensible;
  local_[OUT_HEAT_GENERATED] = heat_generated_;
  local_[OUT_HEAT_REMOVED] = heat_removed_;
  local_[OUT_HEAT_ADDED] = heat_added_;
  local_[OUT_BONDS] = n_bonds_;
  local_[OUT_BONDS_FORMED] = bonds_formed_;
  local_[OUT_BONDS_MELTED] = bonds_melted_;
  local_[OUT_MELT_CONTACTS] = n_melt_contacts_;
  local_[OUT_HEAT_OUTSIDE] = heat_outside_;
  local_[OUT_BONDS_BROKEN_TENSION] = bonds_broken_tension_;
  local_[OUT_BONDS_BROKEN_SHEAR] = bonds_broken_shear_;
  local_[OUT_MELT_ELASTIC_RELEASE] = melt_elastic_release_;
  local_[OUT_BREAK_ELASTIC_RELEASE] = break_elastic_release_;
  local_[OUT_STIFFNESS_ELASTIC_RELEASE] = stiffness_release_;
  local_[OUT_HEAT_PENDING] = heat_pending;
  local_[OUT_VISCOUS_HEAT] = viscous_heat_;
  count_and_volume_[0] = n;
  count_and_volume_[1] = sumV;
  sums_valid_ = true;
  sums_fresh_ = true;
  reduced_step_ = -1;
}

/* Outputs 16 and 18 are read only where they hold every step: not with
 * ledger no, nor where the restart file this run continues was written
 * after steps with ledger no (ledger_sums_complete_, the same on every
 * rank). */
void FixMeltLayer::check_ledger_output(int k) const
{
  if (ledger_ && ledger_sums_complete_) return;
  const char *name = k == OUT_MELT_ELASTIC_RELEASE ? "melt_elastic_release" : "stiffness_elastic_release";
  char buf[320];
  if (!ledger_)
    snprintf(buf, sizeof(buf), "%s: output %d (%s) is not computed with 'ledger no' (allowed: ledger yes)", kStyle,
             k + 1, name);
  else
    snprintf(buf, sizeof(buf),
             "%s: output %d (%s) leaves out the steps run with 'ledger no' before the restart file this run "
             "continues (allowed: ledger yes in every run since the data file)",
             kStyle, k + 1, name);
  error->all(FLERR, buf);
}

double FixMeltLayer::compute_vector(int k)
{
  if (k < 0 || k >= OUT_COUNT) return 0.;
  if (k == OUT_MELT_ELASTIC_RELEASE || k == OUT_STIFFNESS_ELASTIC_RELEASE) check_ledger_output(k);
  if (reduced_step_ != update->ntimestep) {
    if (!sums_valid_) error->all(FLERR, "fix melt/layer: output requested before the first run");
    if (!sums_fresh_) {
      if (!counts_fresh_) count_contacts();
      local_sums();
    }
    double sums[OUT_COUNT + 2], out[OUT_COUNT + 2];
    for (int m = 0; m < OUT_COUNT; m++) sums[m] = local_[m];
    sums[OUT_COUNT] = count_and_volume_[0];
    sums[OUT_COUNT + 1] = count_and_volume_[1];
    MPI_Allreduce(sums, out, OUT_COUNT + 2, MPI_DOUBLE, MPI_SUM, world);
    double maxT = local_[OUT_MAX_TEMP];
    MPI_Allreduce(&local_[OUT_MAX_TEMP], &maxT, 1, MPI_DOUBLE, MPI_MAX, world);
    for (int m = 0; m < OUT_COUNT; m++) global_[m] = out[m];
    global_[OUT_MEAN_TEMP] = out[OUT_COUNT] > 0. ? out[OUT_MEAN_TEMP] / out[OUT_COUNT] : 0.;
    global_[OUT_MAX_TEMP] = maxT;
    global_[OUT_MELT_FRACTION] = out[OUT_COUNT + 1] > 0. ? out[OUT_MELT_FRACTION] / out[OUT_COUNT + 1] : 0.;
    reduced_step_ = update->ntimestep;
  }
  return global_[k];
}

/* restart: the cumulative counters (summed over ranks; rank 0 keeps them
 * after reading) and whether outputs 16 and 18 hold every step
 * (ledger_sums_complete_, 1 or 0), after a version and a count (checked on
 * reading) */
/* 1: the count alone (sessions 1-3); 2: without the stiffness release (session 4); both refused.
 * 3: without the ledger flag: read as complete (a file that 72818a3 to 12bdd41 wrote with ledger no is
 *    not; docs/fix_melt_layer.md); 4: without the viscous heat (output 20 then counts from the restart) */
static const double kRestartVersion = 5.;
static const int kRestartSums = 12;
static const int kRestartValues = kRestartSums + 1;

void FixMeltLayer::write_restart(FILE *fp)
{
  double mine[kRestartSums] = {heat_generated_, heat_removed_, heat_added_, bonds_formed_, bonds_melted_,
                               heat_outside_, bonds_broken_tension_, bonds_broken_shear_, melt_elastic_release_,
                               break_elastic_release_, stiffness_release_, viscous_heat_};
  double all[kRestartValues];
  MPI_Allreduce(mine, all, kRestartSums, MPI_DOUBLE, MPI_SUM, world);
  all[kRestartSums] = ledger_sums_complete_ ? 1. : 0.;
  if (comm->me == 0) meltable::restart::write_record(fp, kRestartVersion, all, kRestartValues);
}

void FixMeltLayer::restart(char *buf)
{
  const double *v = reinterpret_cast<const double *>(buf);
  /* versions 3 and 4 hold the first 11 sums (3: without the ledger flag) */
  const bool without_flag = v[0] == 3. && v[1] == kRestartSums - 1;
  const bool without_viscous = without_flag || (v[0] == 4. && v[1] == kRestartValues - 1);
  if (!without_viscous && (v[0] != kRestartVersion || v[1] != kRestartValues))
    error->all(FLERR, "fix melt/layer: the restart file holds another version of this fix's state "
                      "(written by another meltable version; rerun from the data file)");
  v += 2;
  const int n_sums = without_viscous ? kRestartSums - 1 : kRestartSums;
  /* every rank: compute_vector's check of outputs 16 and 18 is collective */
  ledger_sums_complete_ = without_flag || v[n_sums] != 0.;
  if (without_viscous && !without_flag && comm->me == 0)
    error->warning(FLERR, "fix melt/layer: the restart file holds this fix's state of version 4, without the "
                          "viscous heat: output 20 counts from this restart on");
  if (without_flag && comm->me == 0)
    error->warning(FLERR, "fix melt/layer: the restart file holds this fix's state of version 3, without the "
                          "record of steps run with 'ledger no': outputs 16 and 18 are read as complete "
                          "(they are not if a run of commits 72818a3 to 12bdd41 wrote it with ledger no)");
  const bool keep = comm->me == 0;
  heat_generated_ = keep ? v[0] : 0.;
  heat_removed_ = keep ? v[1] : 0.;
  heat_added_ = keep ? v[2] : 0.;
  bonds_formed_ = keep ? v[3] : 0.;
  bonds_melted_ = keep ? v[4] : 0.;
  heat_outside_ = keep ? v[5] : 0.;
  bonds_broken_tension_ = keep ? v[6] : 0.;
  bonds_broken_shear_ = keep ? v[7] : 0.;
  melt_elastic_release_ = keep ? v[8] : 0.;
  break_elastic_release_ = keep ? v[9] : 0.;
  stiffness_release_ = keep ? v[10] : 0.;
  viscous_heat_ = keep && !without_viscous ? v[11] : 0.;
}

/* ghosts: temperature, melt thickness and its change this step */
int FixMeltLayer::pack_comm(int n, int *list, double *buf, int, int *)
{
  const double *T = fix_temp_->vector_atom;
  const double *D = fix_melt_->vector_atom;
  const double *dD = fix_dD_->vector_atom;
  int m = 0;
  for (int k = 0; k < n; k++) {
    const int i = list[k];
    buf[m++] = T[i];
    buf[m++] = D[i];
    buf[m++] = dD[i];
  }
  return 3;  /* this LAMMPS version wants datums per atom */
}

void FixMeltLayer::unpack_comm(int n, int first, double *buf)
{
  double *T = fix_temp_->vector_atom;
  double *D = fix_melt_->vector_atom;
  double *dD = fix_dD_->vector_atom;
  int m = 0;
  for (int i = first; i < first + n; i++) {
    T[i] = buf[m++];
    D[i] = buf[m++];
    dD[i] = buf[m++];
  }
}
