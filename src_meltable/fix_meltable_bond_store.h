/* meltable: `fix meltable/bond/store`, the per-grain store of bond records.
 *
 * Created by `pair_style gran model meltable` (ID meltable_bond_store); not a
 * command for decks.  A bond record holds the slots kBondRecord of
 * meltable_history.h (delta_b, the bond springs, failure index, spring
 * energy) of one pair; only pairs whose
 * slots are not all 0 have one, so the per-contact history of every other
 * neighbour pair stays at the tangential slots (docs/pair_gran_meltable.md
 * "Contact history").  Every grain keeps the records of its pairs keyed by
 * the partner's tag, the values seen from the grain (vectors from the
 * partner to the grain), so both grains of a pair hold one record each, as
 * LIGGGHTS's contact-history fix keeps a contact's history for both of its
 * grains.  Between neighbour rebuilds the pair loop updates only the copy of
 * the grain that lists the pair; the other copy is brought in line before
 * atoms migrate (pre_exchange), at the end of a run and on steps that write
 * a restart file.  The records travel with the grain between ranks and into restart
 * files.  No physics here (MeltableBonds owns the rules). */
#ifdef FIX_CLASS

FixStyle(meltable/bond/store,FixMeltableBondStore)

#else

#ifndef LMP_FIX_MELTABLE_BOND_STORE_H
#define LMP_FIX_MELTABLE_BOND_STORE_H

#include <functional>
#include <vector>

#include "fix.h"
#include "meltable_history.h"

namespace LAMMPS_NS {

class FixMeltableBondStore : public Fix {
 public:
  static const int kSlots = meltable::history::BOND_RECORD_SIZE;
  static const char *id_name() { return "meltable_bond_store"; }

  FixMeltableBondStore(class LAMMPS *lmp, int narg, char **arg);
  ~FixMeltableBondStore() override;
  int setmask() override;
  void pre_exchange() override;
  void post_run() override;
  /* called before atoms change rank or order (pre_exchange) and at the end
   * of a run: the pair style brings both grains' copies of each record in
   * line (MeltableBonds::sync_copies) */
  void set_sync(std::function<void()> sync) { sync_ = sync; }

  void grow_arrays(int nmax) override;
  void copy_arrays(int i, int j, int delflag) override;
  void set_arrays(int i) override;
  int pack_exchange(int i, double *buf) override;
  int unpack_exchange(int nlocal, double *buf) override;
  int pack_restart(int i, double *buf) override;
  void unpack_restart(int nlocal, int nth) override;
  int size_restart(int i) override;
  int maxsize_restart() override;
  double memory_usage() override;

  /* local grain i */
  bool empty(int i) const { return records_[i].empty(); }
  int size(int i) const { return static_cast<int>(records_[i].size()); }
  int partner(int i, int k) const { return records_[i][k].partner; }
  double *slots(int i, int k) { return records_[i][k].slots; }
  /* the record of i with the grain of tag `partner`, NULL if none */
  double *find(int i, int partner);
  /* the record of i with `partner`, created with all slots 0 if none */
  double *find_or_add(int i, int partner);
  /* removes i's record with `partner` (none: nothing) */
  void erase(int i, int partner);
  /* removes i's k-th record (the last one moves to k) */
  void erase_at(int i, int k);
  long count_records() const;
  /* marks for a sweep over the local grains' records: index of i's record
   * with partner (-1 if none), clear all, mark one, remove the unmarked */
  int index_of(int i, int partner) const;
  void clear_marks();
  void mark(int i, int k) { records_[i][k].seen = 1; }
  void erase_unmarked();

 private:
  struct Record {
    int partner;
    int seen;                 /* sweep mark (not stored) */
    double slots[kSlots];
  };
  int record_values() const { return 1 + kSlots; }
  std::vector<std::vector<Record> > records_;
  std::function<void()> sync_;
};

}  // namespace LAMMPS_NS

#endif
#endif
