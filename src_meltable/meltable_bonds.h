/* meltable: the one owner of the solid bonds of Meltable-DEM (docs/model.md
 * sections 3 and 6; docs/architecture.md).
 *
 * A bond lives in the contact history of `pair_style gran model meltable`
 * (slots DELTA_B and BOND_* of meltable_history.h).  This class holds every
 * rule about it that is not a force:
 *   - what "bonded" means (is_bonded) and what must be carried while the
 *     grains are apart (holds_bond_state, cached in the contact flag bit
 *     kBondFlag);
 *   - formation and melting by Eq. 5, called by fix melt/layer;
 *   - breakage events from the pair loop, synchronised across ranks after it
 *     (every copy of a pair, periodic images included, is keyed by its two
 *     atom tags, smaller first, and every copy breaks in the same step);
 *   - the history of bonded pairs that are apart, put back after a
 *     neighbour rebuild;
 *   - one event type, one gather, one event file (fix melt/layer's
 *     bond_events keyword).
 * The springs and the breakage test themselves are the pure sub-model
 * meltable::model::bond_springs. */
#ifndef MELTABLE_BONDS_H
#define MELTABLE_BONDS_H

#include <cstdio>
#include <string>
#include <vector>

#include "lmptype.h"
#include "meltable_history.h"
#include "pointers.h"

namespace LAMMPS_NS {
class PairGran;
}

namespace LIGGGHTS {
namespace PairStyles {

class GranularMeltable;

class MeltableBonds : protected LAMMPS_NS::Pointers {
 public:
  /* kinds of bond event (the order is the event file's tie-break) */
  enum EventKind { FORMED = 0, MELTED = 1, BROKEN_TENSION = 2, BROKEN_SHEAR = 3 };
  struct Event {
    int tag_lo, tag_hi, kind;
    double x[3];            /* contact point (contact::contact_point) */
    /* breaks: Eq. 3's elastic energy the break removed, U(delta_s, delta_b)
     * - U(delta_s, 0) (negative for a compressed bond): a ledger item */
    double normal_energy;
    int stretched;          /* broken by the stretch limit (gap > half the skin) */
  };
  /* a bit of the contact flag (unused by LIGGGHTS): the pair holds bond
   * state, so the pair loop evaluates it also when apart */
  static const int kBondFlag = 1 << 20;

  explicit MeltableBonds(LAMMPS_NS::LAMMPS *lmp);
  ~MeltableBonds();

  /* slots: the style's history slots of one contact (offset applied) */
  static bool is_bonded(const double *slots) { return slots[meltable::history::DELTA_B] > 0.; }
  static bool holds_bond_state(const double *slots)
  {
    return is_bonded(slots) || slots[meltable::history::BOND_ENERGY] != 0.;
  }

  /* ---- formation and melting (Eq. 5; fix melt/layer) ---- */
  /* One contact of two grains of the heat group whose melt changed: delta_b
   * follows Eq. 5 within [0, delta_s].  counted: this copy of the pair
   * reports it (one per pair over all ranks).  Returns FORMED, MELTED or -1. */
  int follow_melt(int i, int j, double *slots, int *flag, double delta_s, double dD_i, double dD_j, bool counted);

  /* ---- breakage (pair style) ---- */
  void begin_step() { my_breaks_.clear(); }
  void record_break(int i, int j, int kind, double normal_energy, int stretched);
  /* after the pair loop of a real step (collective): every rank learns every
   * break; copies still bonded are broken (spring energy to heat) */
  void synchronise_breaks(LAMMPS_NS::PairGran *pg, const GranularMeltable &pair, double *power_atom);
  /* breaks of step breaks_step(), the same list on every rank, sorted by
   * (tag_lo, tag_hi), one entry per pair */
  const std::vector<Event> &breaks() const { return breaks_; }
  LAMMPS_NS::bigint breaks_step() const { return breaks_step_; }

  /* ---- neighbour rebuilds ---- */
  void restore_separated(LAMMPS_NS::PairGran *pg, int history_offset);

  /* ---- event file ---- */
  /* collective; the first call opens the file (rank 0), later calls keep it */
  void open_event_file(const std::string &path, const char *fix_id);
  bool writing_events() const { return !events_path_.empty(); }
  /* collective: this step's formations / meltings of all ranks and the
   * breaks, one line each, sorted by (tag_lo, tag_hi, kind) */
  void write_step_events();

 private:
  Event make_event(int i, int j, int kind) const;
  std::vector<Event> allgather(const std::vector<Event> &mine) const;

  std::vector<Event> my_breaks_;      /* this rank, this step */
  std::vector<Event> breaks_;         /* all ranks, step breaks_step_ */
  LAMMPS_NS::bigint breaks_step_;
  std::vector<Event> my_melt_events_; /* formations / meltings of this rank, this step (file only) */
  bool warned_stretch_;
  std::string events_path_;
  FILE *events_fp_;                   /* rank 0 only */
};

}  // namespace PairStyles
}  // namespace LIGGGHTS

#endif
