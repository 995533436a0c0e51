/* meltable: the one owner of the solid bonds of Meltable-DEM (docs/model.md
 * sections 3 and 6; docs/architecture.md).
 *
 * A bond lives in a bond record (slots DELTA_B and BOND_* of
 * meltable_history.h) of fix meltable/bond/store, which only pairs with bond
 * state have (fix_meltable_bond_store.h); the per-contact history of every
 * other neighbour pair holds the tangential slots only.  This class holds
 * every rule about it that is not a force:
 *   - what "bonded" means (record_is_bonded) and what must be carried while
 *     the grains are apart (record_holds_bond_state, cached in the contact
 *     flag bit kBondFlag; kRecordFlag: the pair has a record);
 *   - the record of a pair, read and written (both grains' copies);
 *   - formation and melting by Eq. 5, called by fix melt/layer;
 *   - breakage events from the pair loop, synchronised across ranks after it
 *     (every copy of a pair, periodic images included, is keyed by its two
 *     atom tags, smaller first, and every copy breaks in the same step);
 *   - after a neighbour rebuild: the flag bits, the contact history of
 *     bonded pairs that are apart put back, and the records of pairs
 *     LIGGGHTS dropped (no bond state, not carried) removed, as the
 *     history of those pairs was;
 *   - one event type, one gather, one event file (fix melt/layer's
 *     bond_events keyword).
 * The springs and the breakage test themselves are the pure sub-model
 * meltable::model::bond_springs. */
#ifndef MELTABLE_BONDS_H
#define MELTABLE_BONDS_H

#include <cstdio>
#include <string>
#include <vector>

#include "atom.h"
#include "fix_meltable_bond_store.h"
#include "lmptype.h"
#include "meltable_bond_events.h"
#include "meltable_heat_kernel.h"
#include "meltable_history.h"
#include "pointers.h"

namespace LAMMPS_NS {
class PairGran;
class NeighList;
}

namespace LIGGGHTS {
namespace PairStyles {

/* What the bonds need of the pair style that holds them (GranularMeltable)
 * when another rank's break reaches a copy: where the bond records sit in
 * the pair's history, the style's rule for a broken bond, and how a pair's
 * heat is split between its grains. */
class BondOwner {
 public:
  virtual ~BondOwner() {}
  virtual int history_offset() const = 0;
  virtual int history_slots() const = 0;
  /* removes the bond of the copy (slots: its history) and returns the
   * energy that becomes heat */
  virtual double break_copy(int i, int j, double *slots) const = 0;
  virtual double heat_share_of_i(int i, int j) const = 0;
};

class MeltableBonds : protected LAMMPS_NS::Pointers {
 public:
  /* kinds of bond event (the order is the event file's tie-break) */
  enum EventKind { FORMED = 0, MELTED = 1, BROKEN_TENSION = 2, BROKEN_SHEAR = 3 };
  typedef meltable::BondEvent Event;   /* meltable_bond_events.h */
  /* a bit of the contact flag (unused by LIGGGHTS): the pair holds bond
   * state, so the pair loop evaluates it also when apart */
  static const int kBondFlag = 1 << 20;

  explicit MeltableBonds(LAMMPS_NS::LAMMPS *lmp);
  ~MeltableBonds();

  /* a bit of the contact flag: the pair has a bond record (at grain i of
   * the neighbour-list entry) */
  static const int kRecordFlag = 1 << 21;

  /* rec: a bond record, the slots meltable::history::kBondRecord (delta_b
   * first, the spring energy last) */
  static const int kRecordDeltaB = 0;
  static const int kRecordEnergy = meltable::history::BOND_RECORD_SIZE - 1;
  static_assert(meltable::history::kBondRecord[kRecordDeltaB] == meltable::history::DELTA_B &&
                    meltable::history::kBondRecord[kRecordEnergy] == meltable::history::BOND_ENERGY,
                "the bond record starts with delta_b and ends with the spring energy");
  static bool record_is_bonded(const double *rec) { return rec[kRecordDeltaB] > 0.; }
  static bool record_holds_bond_state(const double *rec)
  {
    return record_is_bonded(rec) || rec[kRecordEnergy] != 0.;
  }

  void set_store(LAMMPS_NS::FixMeltableBondStore *store) { store_ = store; }
  /* the record of the neighbour-list entry (i local, j) with contact flag
   * flag (NULL: no flags, look it up), NULL if none */
  double *record(int i, int j, const int *flag) const
  {
    if (flag && !(*flag & kRecordFlag)) return NULL;
    if (store_->empty(i)) return NULL;
    return store_->find(i, atom->tag[j]);
  }
  bool is_bonded(int i, int j, const int *flag) const
  {
    const double *rec = record(i, j, flag);
    return rec && record_is_bonded(rec);
  }
  /* pair (i, j)'s record rec (NULL: none yet) after a change: set to the
   * record slots of `slots` (the full working layout of meltable_history.h),
   * removed when they are all 0 (the copy of a local j too); with
   * copy_to_j, or when the record is new, the copy of a local j follows
   * (vectors flipped); kRecordFlag follows */
  void store_record(int i, int j, int *flag, double *rec, const double *slots, bool copy_to_j = true);
  /* the pair loop's copy_to_j this step: only when a restart file is written
   * at its end (sync_copies brings the copies in line otherwise) */
  bool copies_this_step() const { return copies_this_step_; }
  void set_copies_this_step(bool on) { copies_this_step_ = on; }
  /* for every neighbour-list entry (i, j) with both grains local: j's copy
   * of the record set from i's (the one the pair loop updates) */
  void sync_copies(LAMMPS_NS::PairGran *pg);
  /* a record's slots into the working layout (the other slots untouched) */
  static void load_record(double *slots, const double *rec)
  {
    namespace hs = meltable::history;
    for (int k = 0; k < hs::BOND_RECORD_SIZE; k++) slots[hs::kBondRecord[k]] = rec[k];
  }
  /* the pair loop's working layout: the contact history slots stored
   * (n_hist: CONTACT_STORED or COUNT) and the record (or 0 bond overlap and
   * spring energy); the slots not loaded are written before they are read */
  static void load_slots(double *slots, const double *hist, int n_hist, const double *rec)
  {
    namespace hs = meltable::history;
    if (n_hist == hs::COUNT) {
      for (int k = 0; k < hs::COUNT; k++) slots[k] = hist[k];
    } else if (n_hist == hs::CONTACT_STORED) {
      hs::load_contact_stored(slots, hist);
    }
    if (rec) {
      load_record(slots, rec);
    } else if (n_hist == hs::COUNT) {
      for (int k = 0; k < hs::BOND_RECORD_SIZE; k++) slots[hs::kBondRecord[k]] = 0.;
    } else {
      /* no record: what the sub-models read of an unbonded pair (the bond
       * springs are read only while bonded, meltable_contact_models.h) */
      slots[hs::DELTA_B] = 0.;
      slots[hs::BOND_ENERGY] = 0.;
    }
  }

  /* ---- formation and melting (Eq. 5; fix melt/layer) ---- */
  /* One contact of two grains of the heat group whose melt changed: delta_b
   * follows Eq. 5 within [0, delta_s].  counted: this copy of the pair
   * reports it (one per pair over all ranks).  Returns FORMED, MELTED or -1. */
  struct MeltStep {
    int kind;                 /* FORMED, MELTED or -1 */
    double delta_b_old, delta_b_new;
  };
  MeltStep follow_melt(int i, int j, int *flag, double delta_s, double dD_i, double dD_j, bool counted)
  {
    double *rec = record(i, j, flag);
    MeltStep out;
    out.kind = -1;
    out.delta_b_old = rec ? rec[kRecordDeltaB] : 0.;
    out.delta_b_new = meltable::heat::bond_overlap_update(out.delta_b_old, dD_i, dD_j, delta_s);
    if (out.delta_b_new != out.delta_b_old) store_delta_b(i, j, flag, rec, out.delta_b_new);
    if (out.delta_b_old <= 0. && out.delta_b_new > 0.) {
      /* a new bond: the pair loop evaluates it also when apart */
      if (flag) *flag |= kBondFlag;
      if (counted) out.kind = FORMED;
    } else if (out.delta_b_old > 0. && out.delta_b_new == 0. && counted) {
      out.kind = MELTED;
    }
    if (out.kind >= 0 && writing_events()) note_melt_event(i, j, out.kind);
    return out;
  }

  /* ---- breakage (pair style) ---- */
  void begin_step() { my_breaks_.clear(); }
  void record_break(int i, int j, int kind, double normal_energy, int stretched);
  /* after the pair loop of a real step (collective): every rank learns every
   * break; copies still bonded are broken (spring energy to heat) */
  void synchronise_breaks(LAMMPS_NS::PairGran *pg, const BondOwner &pair, double *power_atom);
  /* breaks of step breaks_step(), the same list on every rank, sorted by
   * (tag_lo, tag_hi), one entry per pair */
  const std::vector<Event> &breaks() const { return breaks_; }
  LAMMPS_NS::bigint breaks_step() const { return breaks_step_; }

  /* ---- neighbour rebuilds (and run set-up) ---- */
  void refresh_after_rebuild(LAMMPS_NS::PairGran *pg);

  /* ---- event file ---- */
  /* collective, at each fix melt/layer init: a path other than the open
   * file's (or none) closes that file and opens (truncates) the new one on
   * rank 0; the same path keeps writing to it */
  void open_event_file(const std::string &path, const char *fix_id);
  bool writing_events() const { return !events_path_.empty(); }
  /* collective: this step's formations / meltings of all ranks and the
   * breaks, one line each, sorted by (tag_lo, tag_hi, kind) */
  void write_step_events();

 private:
  Event make_event(int i, int j, int kind) const;
  /* store_record with the record's slots given in the record's own layout */
  void store_record_values(int i, int j, int *flag, double *rec, const double *values, bool copy_to_j);
  /* follow_melt's less frequent steps, out of line: a changed bond overlap
   * stored (the other slots of the record kept), a formation or melting for
   * the file */
  void store_delta_b(int i, int j, int *flag, double *rec, double delta_b);
  void note_melt_event(int i, int j, int kind);
  void set_copy(int j, int tag_i, const double *rec);
  std::vector<Event> allgather(const std::vector<Event> &mine) const;
  std::vector<int> listed_grains_of_breaks(const LAMMPS_NS::NeighList *list) const;

  std::vector<Event> my_breaks_;      /* this rank, this step */
  std::vector<Event> breaks_;         /* all ranks, step breaks_step_ */
  LAMMPS_NS::bigint breaks_step_;
  std::vector<Event> my_melt_events_; /* formations / meltings of this rank, this step (file only) */
  bool warned_stretch_;
  LAMMPS_NS::FixMeltableBondStore *store_;
  bool copies_this_step_;
  std::string events_path_;
  FILE *events_fp_;                   /* rank 0 only */
};

}  // namespace PairStyles
}  // namespace LIGGGHTS

#endif
