/* meltable: fix melt/layer -- per-grain temperature, melt layer and bonding
 * by solidification (docs/model.md sections 4-6).  Physics in meltable_heat_kernel.h;
 * docs/fix_melt_layer.md.
 *
 *   fix ID group melt/layer theta0 <value> [max_melt_depth f] [bond_events file]
 *       [edge_contact_heat inside|split] [every N]
 *
 * Each step (end_of_step): conduction over the contacts (per-atom
 * conductionPower, tallied for this fix by the pair loop of pair_style gran
 * model meltable), plus the contacts' dissipated power (per-atom
 * dissipatedPower), plus a constant external power (per-atom heatSource,
 * set by the deck), minus boundary sinks (per-atom heatSink: the hook other
 * fixes fill each step; consumed and zeroed here, never cooling below
 * theta0), integrated with the exact phase split; then the
 * melt thickness goes to ghosts and every contact's bond overlap follows
 * Eq. 5.  With every N > 1 the heat of N steps is gathered per grain
 * (heatPending, heatSinkPending) and integrated on every N-th step.  Bond
 * events (formed, melted, broken in tension or shear; the breaks come from
 * the pair style) are counted and may be written to a file. */
#ifdef FIX_CLASS
FixStyle(melt/layer,FixMeltLayer)
#else

#ifndef LMP_FIX_MELT_LAYER_H
#define LMP_FIX_MELT_LAYER_H

#include <cstdio>
#include <string>
#include <vector>

#include "fix.h"

namespace LIGGGHTS {
namespace PairStyles {
class GranularMeltable;
}
}

namespace LAMMPS_NS {

class FixMeltLayer : public Fix {
 public:
  FixMeltLayer(class LAMMPS *, int, char **);
  ~FixMeltLayer() override;
  int setmask() override;
  void post_create() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  int pack_comm(int, int *, double *, int, int *) override;
  void unpack_comm(int, int, double *) override;

  /* for the boundary-loss hook of other fixes */
  double theta0() const { return theta0_; }
  double conductivity(int type) const { return conductivity_[type]; }

  /* global vector, 1-based in f_ID[n] */
  enum Output {
    OUT_MEAN_TEMP = 0, OUT_MAX_TEMP, OUT_MELT_FRACTION, OUT_LATENT, OUT_SENSIBLE,
    OUT_HEAT_GENERATED, OUT_HEAT_REMOVED, OUT_HEAT_ADDED, OUT_BONDS, OUT_BONDS_FORMED,
    OUT_BONDS_MELTED, OUT_MELT_CONTACTS, OUT_HEAT_OUTSIDE, OUT_BONDS_BROKEN_TENSION,
    OUT_BONDS_BROKEN_SHEAR, OUT_MELT_ELASTIC_RELEASE,
    OUT_BREAK_ELASTIC_RELEASE, OUT_STIFFNESS_ELASTIC_RELEASE, OUT_HEAT_PENDING, OUT_VISCOUS_HEAT, OUT_COUNT
  };

 private:
  void connect_properties();
  void check_time_step();
  void sync_melt_volume_with_thickness();
  template <class Wanted, class Visit>
  void for_each_contact(Wanted wanted, Visit visit);
  void keep_contacts_of_next_heat_step();
  void follow_melt_pass();
  void check_grain(int i) const;
  void count_contacts();
  /* a pair seen from both grains' ranks is reported by one copy only: the
   * one whose j is local, or whose i has the smaller tag */
  bool reports_pair(int i, int j) const;
  /* the per-grain arrays a heat step reads and writes, looked up once per step */
  struct GrainHeatArrays {
    const int *type;
    const double *radius, *rmass;
    double *T, *D, *Vm, *dD, *pending, *sink_pending;
  };
  GrainHeatArrays grain_heat_arrays() const;
  double apply_pending_heat(int i, const GrainHeatArrays &a) const;
  void local_sums();
  bool melt_changed_here() const;
  void check_ledger_output(int k) const;
  void bond_events_of_step();

  double theta0_;
  double max_melt_depth_;   /* meltable shell depth, fraction of the radius (1: whole grain) */
  /* edge_contact_heat: a contact between a group grain and one outside the
   * group (a wall grain) gives all its heat to the group grain (inside,
   * default) or half to each (split: the outside half is output 13) */
  bool edge_heat_inside_;
  int every_;               /* heat integrated on steps that are multiples of every (keyword every) */
  /* keyword ledger: outputs 16 and 18 (the elastic energies melt changes
   * and stiffness changes free, energy-ledger items) are computed */
  bool ledger_;
  /* outputs 16 and 18 hold every step of the run and of those its restart
   * file continues: false once a step ran with ledger no (restart state) */
  bool ledger_sums_complete_;
  /* per-type (1-based) */
  std::vector<double> conductivity_, capacity_, theta_m_, latent_;

  class PairGran *pair_;
  LIGGGHTS::PairStyles::GranularMeltable *meltable_;   /* the pair style; owns the bonds */
  class FixPropertyAtom *fix_temp_, *fix_melt_, *fix_vm_, *fix_source_, *fix_sink_, *fix_power_, *fix_stiffness_, *fix_conduction_, *fix_dD_;
  /* heat of the steps since the last heat step (every > 1), sinks apart: restart state */
  class FixPropertyAtom *fix_pending_, *fix_sink_pending_;


  /* cumulative, this rank's share (summed over ranks for output/restart) */
  double heat_generated_, heat_removed_, heat_added_, heat_outside_;
  double bonds_formed_, bonds_melted_;
  double bonds_broken_tension_, bonds_broken_shear_;   /* counted on rank 0 only */
  double melt_elastic_release_;    /* Eq. 3 energy freed by melt changes (cumulative, this rank's share) */
  double break_elastic_release_;   /* Eq. 3 energy removed by bond breaks (cumulative, rank 0) */
  double stiffness_release_;       /* spring energy freed by stiffness changes, stiffnessPower (cumulative,
                                      this rank's grains, in the group or not) */
  double viscous_heat_;            /* the melt drag's heat (cumulative, this rank's grains, in the group or not) */
  std::string events_path_;   /* bond_events keyword (the file is MeltableBonds') */
  /* this step, this rank */
  double n_bonds_, n_melt_contacts_;
  double local_[OUT_COUNT];
  double global_[OUT_COUNT];
  double count_and_volume_[2];    /* grains in the group, their volume (this rank) */
  bigint reduced_step_;
  bool sums_valid_;
  bool sums_fresh_;     /* local_ holds this step's sums */
  bool counts_fresh_;   /* n_bonds_, n_melt_contacts_ are this step's */
};

}  // namespace LAMMPS_NS

#endif
#endif
