/* meltable: the per-grain store of bond records (see fix_meltable_bond_store.h). */
#include "fix_meltable_bond_store.h"

#include <algorithm>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "memory.h"

using namespace LAMMPS_NS;
using namespace FixConst;

FixMeltableBondStore::FixMeltableBondStore(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
  if (narg != 3)
    error->all(FLERR, "fix meltable/bond/store: takes no arguments (it is created by pair_style gran model "
                      "meltable, not by decks)");
  restart_peratom = 1;
  create_attribute = 1;
  grow_arrays(atom->nmax);
  atom->add_callback(0);
  atom->add_callback(1);
}

FixMeltableBondStore::~FixMeltableBondStore()
{
  atom->delete_callback(id, 0);
  atom->delete_callback(id, 1);
}

int FixMeltableBondStore::setmask()
{
  return PRE_EXCHANGE | POST_RUN;
}

void FixMeltableBondStore::post_run()
{
  if (sync_) sync_();
}

/* both copies of each record in line before grains move; the exchange
 * buffer must hold one grain's records (LIGGGHTS sizes it by the largest
 * request of the fixes plus a margin) */
void FixMeltableBondStore::pre_exchange()
{
  if (sync_) sync_();
  int most = 0;
  for (int i = 0; i < atom->nlocal; i++) most = std::max(most, size(i));
  int most_all = 0;
  MPI_Allreduce(&most, &most_all, 1, MPI_INT, MPI_MAX, world);
  comm->maxexchange_fix = std::max(comm->maxexchange_fix, 1 + record_values() * most_all);
}

void FixMeltableBondStore::grow_arrays(int nmax)
{
  if (static_cast<int>(records_.size()) < nmax) records_.resize(nmax);
}

void FixMeltableBondStore::copy_arrays(int i, int j, int)
{
  records_[j] = records_[i];
}

void FixMeltableBondStore::set_arrays(int i)
{
  records_[i].clear();
}

int FixMeltableBondStore::pack_exchange(int i, double *buf)
{
  int m = 0;
  buf[m++] = static_cast<double>(records_[i].size());
  for (const Record &r : records_[i]) {
    buf[m++] = static_cast<double>(r.partner);
    for (int k = 0; k < kSlots; k++) buf[m++] = r.slots[k];
  }
  return m;
}

int FixMeltableBondStore::unpack_exchange(int nlocal, double *buf)
{
  int m = 0;
  const int n = static_cast<int>(buf[m++]);
  grow_arrays(nlocal + 1);
  std::vector<Record> &rec = records_[nlocal];
  rec.resize(n);
  for (int r = 0; r < n; r++) {
    rec[r].partner = static_cast<int>(buf[m++]);
    rec[r].seen = 0;
    for (int k = 0; k < kSlots; k++) rec[r].slots[k] = buf[m++];
  }
  return m;
}

/* restart: the count of this fix's values (LIGGGHTS's convention), the
 * number of records, then the records */
int FixMeltableBondStore::pack_restart(int i, double *buf)
{
  buf[0] = static_cast<double>(size_restart(i));
  return 1 + pack_exchange(i, buf + 1);
}

void FixMeltableBondStore::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(extra[nlocal][m]);
  unpack_exchange(nlocal, &extra[nlocal][m + 1]);
}

int FixMeltableBondStore::size_restart(int i)
{
  return 2 + record_values() * size(i);
}

int FixMeltableBondStore::maxsize_restart()
{
  int most = 2;
  for (int i = 0; i < atom->nlocal; i++) most = std::max(most, size_restart(i));
  return most;
}

double FixMeltableBondStore::memory_usage()
{
  double bytes = records_.capacity() * sizeof(std::vector<Record>);
  for (int i = 0; i < atom->nlocal; i++) bytes += records_[i].capacity() * sizeof(Record);
  return bytes;
}

double *FixMeltableBondStore::find(int i, int partner)
{
  for (Record &r : records_[i])
    if (r.partner == partner) return r.slots;
  return NULL;
}

double *FixMeltableBondStore::find_or_add(int i, int partner)
{
  if (double *s = find(i, partner)) return s;
  Record r;
  r.partner = partner;
  r.seen = 0;
  std::fill(r.slots, r.slots + kSlots, 0.);
  records_[i].push_back(r);
  return records_[i].back().slots;
}

void FixMeltableBondStore::erase(int i, int partner)
{
  std::vector<Record> &rec = records_[i];
  for (size_t k = 0; k < rec.size(); k++)
    if (rec[k].partner == partner) {
      erase_at(i, static_cast<int>(k));
      return;
    }
}

void FixMeltableBondStore::erase_at(int i, int k)
{
  std::vector<Record> &rec = records_[i];
  rec[k] = rec.back();
  rec.pop_back();
}

long FixMeltableBondStore::count_records() const
{
  long n = 0;
  for (int i = 0; i < atom->nlocal; i++) n += size(i);
  return n;
}

int FixMeltableBondStore::index_of(int i, int partner) const
{
  const std::vector<Record> &rec = records_[i];
  for (size_t k = 0; k < rec.size(); k++)
    if (rec[k].partner == partner) return static_cast<int>(k);
  return -1;
}

void FixMeltableBondStore::clear_marks()
{
  for (int i = 0; i < atom->nlocal; i++)
    for (Record &r : records_[i]) r.seen = 0;
}

void FixMeltableBondStore::erase_unmarked()
{
  for (int i = 0; i < atom->nlocal; i++) {
    std::vector<Record> &rec = records_[i];
    rec.erase(std::remove_if(rec.begin(), rec.end(), [](const Record &r) { return !r.seen; }), rec.end());
  }
}
