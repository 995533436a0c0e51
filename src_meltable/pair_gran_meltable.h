/* meltable: `pair_style gran model meltable tangential history [keywords]`.
 *
 * One complete granular pair style with its own pair loop, registered in
 * LIGGGHTS's granular factory under the hash of (meltable, history) by a
 * static registrar in pair_gran_meltable.cpp.  The loop fills one
 * ContactGeometry per pair and calls the sub-models of
 * meltable_contact_models.h (bond springs, normal, tangential, bond loads,
 * melt viscous, heat tally); this class gathers per-atom and per-type data
 * and applies forces, torques and heat (docs/architecture.md).
 *
 * Per-contact state: the table in meltable_history.h (names for compute
 * pair/gran/local, sign rules, owners); the history of every neighbour pair
 * holds its tangential slots, bond records (fix meltable/bond/store) the
 * bond slots of the pairs that have them.  Bonds: MeltableBonds
 * (meltable_bonds.h), the one owner of formation, breakage, records across
 * rebuilds and rank synchronisation.
 *
 * Per-atom: reads meltThickness (fix property/atom), writes dissipatedPower
 * (fix property/atom: half of every contact's dissipated power to each grain)
 * and stiffnessPower (half of the energy per dt the contact's springs free
 * by stiffness changes: a ledger item, not heat, docs/model.md 10.7).
 * See docs/pair_gran_meltable.md and docs/model.md sections 2-4. */
#ifndef PAIR_GRAN_MELTABLE_H
#define PAIR_GRAN_MELTABLE_H

#include <cstdint>
#include <string>
#include <vector>

#include "granular_pair_style.h"
#include "meltable_bonds.h"
#include "meltable_contact_models.h"
#include "pointers.h"

namespace LAMMPS_NS {
class FixPropertyAtom;
class FixPropertyGlobal;
}

namespace LIGGGHTS {
namespace PairStyles {

class GranularMeltable : private LAMMPS_NS::Pointers, public IGranularPairStyle, public BondOwner {
 public:
  enum ViscosityLaw { VISCOSITY_CONSTANT = 0, VISCOSITY_ARRHENIUS = 1 };

  GranularMeltable(LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::PairGran *parent, int64_t hash);
  ~GranularMeltable() override;

  void settings(int nargs, char **args, IContactHistorySetup *hsetup) override;
  void init_granular() override;
  void write_restart_settings(FILE *fp) override;
  void read_restart_settings(FILE *fp, int64_t hashcode) override;
  void compute_force(LAMMPS_NS::PairGran *pg, int eflag, int vflag, int addflag) override;

  int get_history_offset(const std::string hname) override;
  double stressStrainExponent() override { return 1.5; }
  int64_t hashcode() override { return hash_; }
  bool contact_match(const std::string mtype, const std::string model) override;

  /* hash of `model meltable tangential history` in LIGGGHTS's encoding */
  static int64_t model_hashcode();

  /* the instance serving this LAMMPS (NULL if none): fix melt/layer and
   * compute cluster/bond reach the bonds through it */
  static GranularMeltable *instance(LAMMPS_NS::LAMMPS *lmp);
  MeltableBonds &bonds() { return bonds_; }
  /* first slot of this style's history in a contact's history array, and
   * how many slots of the table it holds (CONTACT_STORED, or COUNT with
   * contact_output yes) */
  int history_offset() const override { return history_offset_; }
  int history_slots() const override { return history_slots_; }
  /* E* = 4/3 Y_eff of a type pair (Eq. 4), valid after init */
  double effective_modulus(int itype, int jtype) const
  {
    return meltable::contact::effective_modulus_from_yeff(yeff_[itype][jtype]);
  }
  /* the melt drag's power of the last real step that lands on this rank's
   * grains (model::melt_viscous_force; fix melt/layer's output 20) */
  double viscous_power_step() const { return viscous_power_step_; }
  /* E_m of the melt shells of a type pair (docs/model.md 3.7; 0: none), valid after init */
  double melt_modulus(int itype, int jtype) const
  {
    return pair_params_[itype * pair_params_stride_ + jtype].melt_modulus;
  }
  /* fix melt/layer: the group whose heat it integrates, whether a contact
   * at that group's edge gives all its heat to the grain inside
   * (model::heat_share_of_i; group bit 0: half to each grain), and the
   * conduction between two group grains the pair loop evaluates for it
   * (docs/model.md 4.1: per-type conductivity, temperatures, the per-atom
   * conductionPower it fills each step; one pass over the neighbours), and
   * its keyword ledger: whether the pair loop computes the springs'
   * stiffness-change power (stiffnessPower, its output 18; nothing else the
   * loop computes depends on it) */
  void set_heat_model(int heat_group_bit, bool edge_heat_inside, const std::vector<double> &conductivity,
                      LAMMPS_NS::FixPropertyAtom *temp, LAMMPS_NS::FixPropertyAtom *conduction,
                      bool stiffness_ledger)
  {
    heat_group_bit_ = heat_group_bit;
    edge_heat_inside_ = edge_heat_inside;
    heat_conductivity_ = conductivity;
    stiffness_ledger_ = stiffness_ledger;
    tabulate_pair_params();
    fix_heat_temp_ = temp;
    fix_conduction_ = conduction;
  }
  /* fix shear/periodic/spring's heat faces (its init, each run; the pair's
   * own init clears it): conduction is cut across the plane y = ylo of the
   * periodic cell, and face_sides() holds, after each step's forces, the
   * side (bit 1 below the plane, bit 2 above) of each local grain of the
   * heat group that touches a grain across it */
  void set_face_cut(bool on) { face_cut_ = on; }
  const std::vector<int> &face_sides() const { return face_sides_; }
  /* fix melt/layer gone (its destructor): no heat group, no conduction,
   * the ledger computed; the table's heat fields follow (set_heat_fields:
   * the registry that tabulate_pair_params reads may be gone at teardown) */
  void clear_heat_model();
  double heat_share_of_i(int i, int j) const override;
  /* melt viscosity of a grain of this type at temperature theta (the
   * type's meltViscosity, or its Arrhenius value under viscosity
   * arrhenius), and the factor c_vis of zeta = c_vis 6 pi eta R* */
  double melt_viscosity_at(int type, double theta) const;
  double viscous_factor() const { return viscous_factor_; }
  /* a copy of a pair that another rank found broken (MeltableBonds::
   * synchronise_breaks): removes the bond by this style's rule and returns
   * the energy that becomes heat (springs, and the tension a frozen
   * reference frees) */
  double break_copy(int i, int j, double *slots) const override;

  /* The neighbour-list entries the pair loop of one step evaluated
   * (touching, or holding bond state), in the list's order: kept on the
   * real step that keep_contacts_at names (fix melt/layer: its next heat
   * step), so that its passes over the contacts need not walk the whole
   * neighbour list again (the positions do not change between the pair
   * loop and end_of_step).  contacts_of(step): the entries of that step,
   * NULL if the loop did not keep them then. */
  struct EvaluatedContact {
    int i, j;
    int *flag;   /* the entry's contact flag */
  };
  void keep_contacts_at(LAMMPS_NS::bigint step) { keep_contacts_step_ = step; }
  const std::vector<EvaluatedContact> *contacts_of(LAMMPS_NS::bigint step) const;

  /* per-step data of the pair loop (pair_gran_meltable.cpp) */
  struct StepData;

 private:
  void require_positive_per_type(const char *name, const double *values, bool allow_zero);
  void check_type_pair_tables();
  void read_viscosity_parameters();
  LAMMPS_NS::Fix *optional_global_property(const char *name, const char *svmstyle, int len);
  void read_bond_parameters();
  void check_time_step();
  /* eta of a melt-involved contact: the type pair's (PairParams::melt_viscosity)
   * under the constant law, from the grains' temperatures under Arrhenius */
  double contact_viscosity(int i, int j, int itype, int jtype, const meltable::model::PairParams &p) const
  {
    return viscosity_law_ == VISCOSITY_CONSTANT ? p.melt_viscosity
                                                : arrhenius_contact_viscosity(i, j, itype, jtype, p);
  }
  double arrhenius_contact_viscosity(int i, int j, int itype, int jtype, const meltable::model::PairParams &p) const;
  meltable::model::PairParams pair_params(int itype, int jtype) const;
  void set_heat_fields(int itype, int jtype, meltable::model::PairParams &p) const;
  void tabulate_pair_params();
  void prepare_step(LAMMPS_NS::PairGran *pg, StepData &s, int addflag);
  /* which pairs compute_pair was instantiated for (the caller checks) */
  enum PairPath {
    PATH_GENERAL,   /* any pair on any step */
    PATH_RECORD,    /* a pair with a bond record (touching or not), contact flags, StepData::plain_step */
    PATH_WET,       /* touching, no bond record, D_i + D_j > 0, contact flags, StepData::plain_step */
    PATH_DRY        /* touching, no bond record, D_i = D_j = 0, contact flags, StepData::plain_step */
  };
  template <int kPath>
  void compute_pair(LAMMPS_NS::PairGran *pg, const StepData &s, int i, int j, int *flag, double *hist,
                    double *rec, const double *del, double rsq, bool touching, int addflag);
  void register_history_slots(bool contact_output);
  void report_pair(LAMMPS_NS::PairGran *pg, const StepData &s, int i, int j, double *hist,
                   LIGGGHTS::ContactModels::ForceData &i_forces, const double *del, double rsq, bool touching,
                   int addflag);
  void conduct(const StepData &s, int i, int j, double a, double k_s) const;
  bool across_face(const StepData &s, int i, int j) const;
  void tally_virial(LAMMPS_NS::PairGran *pg, const StepData &s, int i, int j, const double *f,
                    const double *del) const;
  void release_close_pairs(LAMMPS_NS::PairGran *pg, const StepData &s);
  void release_close_pair(const StepData &s, int i, int j, int *flag, double *hist) const;
  void apply_load(const StepData &s, int i, int j, const double *force,
                  const double *torque_i, const double *torque_j);

  LAMMPS_NS::PairGran *parent_;
  int64_t hash_;
  int history_offset_;            /* first slot of this style's history */
  int history_slots_;             /* slots of the table in the history (register_history_slots) */

  /* settings */
  bool tangential_damping_;
  bool bond_damping_;
  bool bond_springs_;             /* shear, bending, twisting springs of bonds */
  bool broken_bond_frozen_;       /* broken_bond frozen_reference (else hertz) */
  int viscosity_law_;

  /* bonds: strength sigma_U and shear-to-normal stiffness ratio per type
   * pair (1-based, [i][j]); +inf strength = never breaks */
  std::vector<std::vector<double> > bond_strength_, bond_shear_ratio_;
  MeltableBonds bonds_;
  /* pair_params of every type pair, made at init: [itype * (ntypes + 1) + jtype] */
  std::vector<meltable::model::PairParams> pair_params_;
  int pair_params_stride_;
  int heat_group_bit_;            /* set by fix melt/layer; 0: none */
  bool edge_heat_inside_;

  /* per-type data (LIGGGHTS registry; 1-based type index) */
  double **yeff_, **geff_, **betaeff_, **coeff_frict_;
  const double *melt_viscosity_;        /* meltViscosity peratomtype */
  const double *melt_modulus_;          /* meltModulus peratomtype (optional; NULL: 0) */
  double viscous_power_step_ = 0.;      /* viscous_power_step() */
  const double *activation_temp_;       /* meltViscosityActivationTemperature (arrhenius) */
  const double *reference_temp_;        /* meltViscosityReferenceTemperature (arrhenius) */
  double viscous_factor_;         /* meltViscousFactor scalar, default 1 */
  /* stiffnessPower computed (set_heat_model: fix melt/layer's ledger
   * keyword; true without the fix) */
  bool stiffness_ledger_;

  /* per-atom fixes */
  LAMMPS_NS::FixPropertyAtom *fix_melt_;
  LAMMPS_NS::FixPropertyAtom *fix_power_;
  LAMMPS_NS::FixPropertyAtom *fix_stiffness_;   /* stiffnessPower: the ledger item of docs/model.md 10.7 */
  LAMMPS_NS::FixPropertyAtom *fix_temp_;
  /* conduction for fix melt/layer (set_heat_model): its per-type thermal
   * conductivities (1-based; empty without it), into pair_params_ */
  std::vector<double> heat_conductivity_;
  LAMMPS_NS::FixPropertyAtom *fix_heat_temp_;     /* Temp */
  LAMMPS_NS::FixPropertyAtom *fix_conduction_;    /* conductionPower (written) */
  /* set_face_cut, face_sides */
  bool face_cut_ = false;
  std::vector<int> face_sides_;
  /* keep_contacts_at / contacts_of */
  LAMMPS_NS::bigint keep_contacts_step_, kept_contacts_step_;
  LAMMPS_NS::bigint kept_contacts_build_;   /* neighbor->ncalls when kept: a rebuild drops them */
  std::vector<EvaluatedContact> kept_contacts_;
};

}  // namespace PairStyles
}  // namespace LIGGGHTS

#endif
