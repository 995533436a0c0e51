/* meltable: the owner of the solid bonds (see meltable_bonds.h). */
#include "meltable_bonds.h"

#include <algorithm>
#include <cstring>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_contact_history.h"
#include "fix_meltable_bond_store.h"
#include "meltable_contact_kernel.h"
#include "meltable_contact_models.h"
#include "meltable_heat_kernel.h"
#include "neigh_list.h"
#include "pair_gran.h"
#include "update.h"

using namespace LAMMPS_NS;
namespace hs = meltable::history;

namespace LIGGGHTS {
namespace PairStyles {


MeltableBonds::MeltableBonds(LAMMPS *lmp)
  : Pointers(lmp), breaks_step_(-1), warned_stretch_(false), store_(NULL), copies_this_step_(true),
    events_fp_(NULL)
{
}

MeltableBonds::~MeltableBonds()
{
  if (events_fp_) fclose(events_fp_);
}

MeltableBonds::Event MeltableBonds::make_event(int i, int j, int kind) const
{
  const int *tag = atom->tag;
  const int lo = tag[i] < tag[j] ? i : j, hi = lo == i ? j : i;
  Event e;
  e.tag_lo = tag[lo];
  e.tag_hi = tag[hi];
  e.kind = kind;
  meltable::contact::contact_point(atom->x[lo], atom->x[hi], atom->radius[lo], atom->radius[hi], e.x);
  e.normal_energy = 0.;
  e.stretched = 0;
  return e;
}

/* the sign of each record slot in the other grain's copy (the sign rules
 * of meltable_history.h) */
static const double *mirror_signs()
{
  static double signs[hs::BOND_RECORD_SIZE];
  static bool made = false;
  if (!made) {
    for (int k = 0; k < hs::BOND_RECORD_SIZE; k++)
      signs[k] = std::strcmp(hs::slot_info(hs::kBondRecord[k]).sign_rule, "1") == 0 ? -1. : 1.;
    made = true;
  }
  return signs;
}

/* grain j's copy of a record rec of (i, j): the same slots seen from j */
void MeltableBonds::set_copy(int j, int tag_i, const double *rec)
{
  double *copy = store_->find_or_add(j, tag_i);
  const double *sign = mirror_signs();
  for (int k = 0; k < hs::BOND_RECORD_SIZE; k++) copy[k] = sign[k] * rec[k];
}

void MeltableBonds::store_record(int i, int j, int *flag, double *rec, const double *slots, bool copy_to_j)
{
  double b[hs::BOND_RECORD_SIZE];
  for (int k = 0; k < hs::BOND_RECORD_SIZE; k++) b[k] = slots[hs::kBondRecord[k]];
  store_record_values(i, j, flag, rec, b, copy_to_j);
}

void MeltableBonds::store_record_values(int i, int j, int *flag, double *rec, const double *b, bool copy_to_j)
{
  bool any = false;
  for (int k = 0; k < hs::BOND_RECORD_SIZE; k++) any = any || b[k] != 0.;
  const int *tag = atom->tag;
  const bool j_local = j < atom->nlocal;
  if (!any) {
    if (!rec) return;
    store_->erase(i, tag[j]);
    if (j_local) store_->erase(j, tag[i]);
    if (flag) *flag &= ~kRecordFlag;
    return;
  }
  if (!rec) {
    rec = store_->find_or_add(i, tag[j]);
    copy_to_j = true;
  }
  for (int k = 0; k < hs::BOND_RECORD_SIZE; k++) rec[k] = b[k];
  if (flag) *flag |= kRecordFlag;
  if (j_local && copy_to_j) set_copy(j, tag[i], b);
}

void MeltableBonds::store_delta_b(int i, int j, int *flag, double *rec, double delta_b)
{
  double values[hs::BOND_RECORD_SIZE] = {};
  if (rec)
    for (int k = 0; k < hs::BOND_RECORD_SIZE; k++) values[k] = rec[k];
  values[kRecordDeltaB] = delta_b;
  store_record_values(i, j, flag, rec, values, copies_this_step_);
}

void MeltableBonds::note_melt_event(int i, int j, int kind)
{
  my_melt_events_.push_back(make_event(i, j, kind));
}

void MeltableBonds::record_break(int i, int j, int kind, double normal_energy, int stretched)
{
  Event e = make_event(i, j, kind);
  e.normal_energy = normal_energy;
  e.stretched = stretched;
  my_breaks_.push_back(e);
}

/* The one gather of bond events: every rank gets every rank's list. */
std::vector<MeltableBonds::Event> MeltableBonds::allgather(const std::vector<Event> &mine) const
{
  const int n_mine = static_cast<int>(mine.size());
  int total = 0;
  MPI_Allreduce(&n_mine, &total, 1, MPI_INT, MPI_SUM, world);
  std::vector<Event> all;
  if (total == 0) return all;
  /* 8 doubles per event (tags, kind, flag are exact in a double) */
  const int nprocs = comm->nprocs;
  std::vector<int> counts(nprocs), displs(nprocs);
  int mine_d = 8 * n_mine;
  MPI_Allgather(&mine_d, 1, MPI_INT, &counts[0], 1, MPI_INT, world);
  int sum = 0;
  for (int p = 0; p < nprocs; p++) {
    displs[p] = sum;
    sum += counts[p];
  }
  std::vector<double> send(mine_d + 1), recv(sum + 1);
  for (int k = 0; k < n_mine; k++) {
    const Event &e = mine[k];
    double *b = &send[8 * k];
    b[0] = e.tag_lo; b[1] = e.tag_hi; b[2] = e.kind; b[3] = e.x[0]; b[4] = e.x[1]; b[5] = e.x[2];
    b[6] = e.normal_energy;
    b[7] = e.stretched;
  }
  MPI_Allgatherv(&send[0], mine_d, MPI_DOUBLE, &recv[0], &counts[0], &displs[0], MPI_DOUBLE, world);
  all.resize(total);
  for (int k = 0; k < total; k++) {
    const double *b = &recv[8 * k];
    Event &e = all[k];
    e.tag_lo = static_cast<int>(b[0]);
    e.tag_hi = static_cast<int>(b[1]);
    e.kind = static_cast<int>(b[2]);
    e.x[0] = b[3]; e.x[1] = b[4]; e.x[2] = b[5];
    e.normal_energy = b[6];
    e.stretched = static_cast<int>(b[7]);
  }
  return all;
}

/* The grains of this step's broken pairs (breaks_) in the pair style's
 * neighbour list `list`, in its order: LIGGGHTS's granular lists take the
 * local grains by index (ilist[ii] = ii, ii < inum).  Through atom->map
 * where the deck keeps one (atom_modify map), else one pass over the tags. */
std::vector<int> MeltableBonds::listed_grains_of_breaks(const NeighList *list) const
{
  std::vector<int> tags;
  tags.reserve(2 * breaks_.size());
  for (const Event &e : breaks_) {
    tags.push_back(e.tag_lo);
    tags.push_back(e.tag_hi);
  }
  std::sort(tags.begin(), tags.end());
  tags.erase(std::unique(tags.begin(), tags.end()), tags.end());
  const int inum = list->inum;
  std::vector<int> grains;
  if (atom->map_style) {
    for (const int t : tags) {
      const int i = atom->map(t);   /* a local grain's own index where it has ghost images too */
      if (i >= 0 && i < inum) grains.push_back(i);
    }
    std::sort(grains.begin(), grains.end());
  } else {
    for (int i = 0; i < inum; i++)
      if (std::binary_search(tags.begin(), tags.end(), atom->tag[i])) grains.push_back(i);
  }
  return grains;
}

/* After the pair loop of a real step: every rank learns every bond broken
 * this step (they are few), and breaks the copies of those pairs it holds
 * that are still bonded.  The two copies of a pair across ranks (or across
 * a periodic image) see the same loads up to the last bits of the ghost
 * positions, so a bond right at its strength could otherwise break one step
 * later on one side. */
void MeltableBonds::synchronise_breaks(PairGran *pg, const BondOwner &pair, double *power_atom)
{
  breaks_step_ = update->ntimestep;
  breaks_ = allgather(my_breaks_);
  if (breaks_.empty()) return;
  for (const Event &e : breaks_)
    if (e.stretched && !warned_stretch_) {
      if (comm->me == 0)
        error->warning(FLERR, "pair_style gran model meltable: a bond stretched beyond half the neighbor "
                              "skin was broken in tension (set bondStrength, or raise the skin)");
      warned_stretch_ = true;
    }
  /* one entry per pair, the same whichever rank found it first */
  meltable::one_break_per_pair(breaks_);

  /* break the copies still bonded (their loads this step were computed with
   * the bond; from the next step on every copy agrees) */
  const int *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const double dt = update->dt;
  const int dnum = pg->dnum();
  const int history_offset = pair.history_offset();
  const bool history_output = pair.history_slots() == hs::COUNT;
  int **first_flag = pg->listgranhistory ? pg->listgranhistory->firstneigh : NULL;
  double **first_hist = pg->listgranhistory ? pg->listgranhistory->firstdouble : NULL;
  if (!first_hist || !first_flag) return;
  /* only the grains of a broken pair hold a copy of it: the others'
   * neighbours are not searched (the same copies, in the same order) */
  NeighList *list = pg->list;
  for (const int i : listed_grains_of_breaks(list)) {
    if (store_->empty(i)) continue;
    const int *jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      int *const flag = &first_flag[i][jj];
      const int j = jlist[jj] & NEIGHMASK;
      double *rec = record(i, j, flag);
      if (!rec || !record_is_bonded(rec)) continue;
      Event key;
      key.tag_lo = std::min(tag[i], tag[j]);
      key.tag_hi = std::max(tag[i], tag[j]);
      if (!std::binary_search(breaks_.begin(), breaks_.end(), key, meltable::pair_order)) continue;
      /* as a break in the loop (the springs' energy becomes heat) */
      double slots[hs::COUNT] = {};
      load_record(slots, rec);
      const double heat = pair.break_copy(i, j, slots);
      store_record(i, j, flag, rec, slots, copies_this_step_);
      if (history_output) first_hist[i][dnum * jj + history_offset + hs::DISSIPATED_POWER] += heat / dt;
      /* (share_i is 0, 1/2 or 1: share_i (heat / dt) is (share_i heat) / dt to the bit) */
      meltable::heat::tally_contact_heat(power_atom, i, j, nlocal, pair.heat_share_of_i(i, j), heat / dt);
    }
  }
}

void MeltableBonds::sync_copies(PairGran *pg)
{
  int **first_flag = pg->listgranhistory ? pg->listgranhistory->firstneigh : NULL;
  NeighList *list = pg->list;
  if (!first_flag || !list || !store_) return;
  const int *tag = atom->tag;
  const int nlocal = atom->nlocal;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    if (i >= nlocal || store_->empty(i)) continue;
    const int *jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (j >= nlocal || !(first_flag[i][jj] & kRecordFlag)) continue;
      if (const double *rec = store_->find(i, tag[j])) set_copy(j, tag[i], rec);
    }
  }
}

/* After a neighbour rebuild (and at a run's set-up), for every neighbour
 * pair with a bond record: the flag bits, and the LIGGGHTS history the
 * records stand beside.  LIGGGHTS's build (neigh_gran.cpp) carries a pair's
 * history from the contact-history fix only if the pair touches (rsq <
 * (R_i + R_j)^2 times contact_distance_factor); a bonded pair in tension
 * beyond touching would lose its tangential slots, which the fix still
 * holds (stored at pre_exchange, or read from a restart file): copied back,
 * as before the bond records had a store of their own.  A record without
 * bond state (a frozen reference, stale spring slots) lives as long as the
 * pair's history: removed when the build did not carry the pair. */
void MeltableBonds::refresh_after_rebuild(PairGran *pg)
{
  int **first_flag = pg->listgranhistory ? pg->listgranhistory->firstneigh : NULL;
  double **first_hist = pg->listgranhistory ? pg->listgranhistory->firstdouble : NULL;
  if (!first_flag || !first_hist || !pg->list) return;
  FixContactHistory *fh = pg->get_fix_history();
  const int dnum = pg->dnum();
  const bool can_restore = fh && fh->get_dnum() == dnum;
  const int *tag = atom->tag;
  const int nlocal = atom->nlocal;
  store_->clear_marks();
  NeighList *list = pg->list;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      int &flag = first_flag[i][jj];
      flag &= ~(kBondFlag | kRecordFlag);
      int ki = store_->empty(i) ? -1 : store_->index_of(i, tag[j]);
      int kj = (j < nlocal && !store_->empty(j)) ? store_->index_of(j, tag[i]) : -1;
      if (ki < 0 && kj < 0) continue;
      /* both grains local: both copies (a missing one made from the other) */
      if (ki < 0) {
        set_copy(i, tag[j], store_->slots(j, kj));
        ki = store_->index_of(i, tag[j]);
      } else if (j < nlocal && kj < 0) {
        set_copy(j, tag[i], store_->slots(i, ki));
        kj = store_->index_of(j, tag[i]);
      }
      const double *rec = store_->slots(i, ki);
      const bool carried = flag != 0;
      if (record_holds_bond_state(rec)) {
        if (!carried && can_restore) {
          const int np = fh->n_partner(i);
          for (int m = 0; m < np; m++)
            if (fh->partner(i, m) == tag[j]) {
              const double *h = fh->contacthistory(i, m);
              double *dst = &first_hist[i][dnum * jj];
              for (int d = 0; d < dnum; d++) dst[d] = h[d];
              break;
            }
        }
        if (!carried) flag = 1;
        flag |= kBondFlag;
      } else if (!carried) {
        continue;   /* dropped with the pair's history */
      }
      flag |= kRecordFlag;
      store_->mark(i, ki);
      if (kj >= 0) store_->mark(j, kj);
    }
  }
  store_->erase_unmarked();
}

void MeltableBonds::open_event_file(const std::string &path, const char *fix_id)
{
  /* the same file as before: go on writing to it; another (or none): the
   * fix of this run asked for it, close the old one */
  if (path == events_path_) return;
  if (events_fp_) fclose(events_fp_);
  events_fp_ = NULL;
  events_path_ = path;
  if (path.empty()) return;
  int ok = 1;
  if (comm->me == 0) {
    events_fp_ = fopen(path.c_str(), "w");
    ok = events_fp_ != NULL;
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, world);
  if (!ok) {
    const std::string msg = "fix melt/layer: bond_events: cannot open file '" + path + "'";
    error->all(FLERR, msg.c_str());
  }
  if (events_fp_) {
    fprintf(events_fp_, "# bond events of fix %s melt/layer: formed (freezing), melted, tension, shear (broken)\n"
                        "# step time tag1 tag2 x y z mode\n", fix_id);
    fflush(events_fp_);
  }
}

void MeltableBonds::write_step_events()
{
  if (!writing_events()) return;
  std::vector<Event> all = allgather(my_melt_events_);
  my_melt_events_.clear();
  if (comm->me != 0 || !events_fp_) return;
  if (breaks_step_ == update->ntimestep) all.insert(all.end(), breaks_.begin(), breaks_.end());
  if (all.empty()) return;
  std::sort(all.begin(), all.end(), meltable::event_order);
  static const char *const names[4] = {"formed", "melted", "tension", "shear"};
  const double time = update->atime + (update->ntimestep - update->atimestep) * update->dt;
  for (const Event &e : all)
    fprintf(events_fp_, BIGINT_FORMAT " %.10g %d %d %.10g %.10g %.10g %s\n", update->ntimestep, time, e.tag_lo,
            e.tag_hi, e.x[0], e.x[1], e.x[2], names[e.kind]);
  fflush(events_fp_);
}

}  // namespace PairStyles
}  // namespace LIGGGHTS
