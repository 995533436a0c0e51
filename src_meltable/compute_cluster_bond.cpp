/* meltable: compute cluster/bond (see compute_cluster_bond.h). */
#include "compute_cluster_bond.h"

#include <algorithm>
#include <map>
#include <vector>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "pair_gran.h"
#include "pair_gran_meltable.h"
#include "update.h"

using namespace LAMMPS_NS;
using LIGGGHTS::PairStyles::MeltableBonds;

ComputeClusterBond::ComputeClusterBond(LAMMPS *lmp, int &iarg, int narg, char **arg)
  : Compute(lmp, iarg, narg, arg), pair_(NULL), bonds_(NULL), nmax_(0), cluster_(NULL)
{
  if (narg != iarg) error->all(FLERR, "compute cluster/bond: takes no keywords (compute ID group cluster/bond)");
  peratom_flag = 1;
  size_peratom_cols = 0;
  vector_flag = 1;
  size_vector = OUT_COUNT;
  extvector = 0;
  comm_forward = 1;
  vector = new double[OUT_COUNT];
  for (int k = 0; k < OUT_COUNT; k++) vector[k] = 0.;
}

ComputeClusterBond::~ComputeClusterBond()
{
  memory->destroy(cluster_);
  delete[] vector;
}

void ComputeClusterBond::init()
{
  pair_ = static_cast<PairGran *>(force->pair_match("gran", 1));
  LIGGGHTS::PairStyles::GranularMeltable *meltable = LIGGGHTS::PairStyles::GranularMeltable::instance(lmp);
  if (!pair_ || !pair_->contact_match("normal", "meltable") || !meltable)
    error->all(FLERR, "compute cluster/bond: needs pair_style gran model meltable tangential history");
  bonds_ = &meltable->bonds();
}

/* Connected components by label propagation: every grain starts with its
 * own ID; across each bonded contact both take the smaller label; repeat
 * (labels sent to ghosts each sweep) until no label changes on any rank.
 * A contact across ranks is held by both (newton off), so both owners see
 * it. */
void ComputeClusterBond::label()
{
  /* recomputed at every call: atoms may have been re-sorted or migrated
   * since the last one, even within the same time step */
  if (atom->nmax > nmax_) {
    memory->destroy(cluster_);
    nmax_ = atom->nmax;
    memory->create(cluster_, nmax_, "cluster/bond:cluster");
    vector_atom = cluster_;
  }
  const int nlocal = atom->nlocal;
  const int *mask = atom->mask;
  for (int i = 0; i < nlocal; i++) cluster_[i] = atom->tag[i];
  NeighList *list = pair_->list;
  int **first_flag = pair_->listgranhistory ? pair_->listgranhistory->firstneigh : NULL;
  int changed_all = 1;
  while (changed_all) {
    comm->forward_comm_compute(this);
    int changed = 0;
    if (list && first_flag)
      for (int ii = 0; ii < list->inum; ii++) {
        const int i = list->ilist[ii];
        if (!(mask[i] & groupbit)) continue;
        const int *flags = first_flag[i];
        for (int jj = 0; jj < list->numneigh[i]; jj++) {
          const int j = list->firstneigh[i][jj] & NEIGHMASK;
          if (!(mask[j] & groupbit) || !bonds_->is_bonded(i, j, &flags[jj])) continue;
          const double m = std::min(cluster_[i], cluster_[j]);
          if (cluster_[i] > m) { cluster_[i] = m; changed = 1; }
          if (cluster_[j] > m) { cluster_[j] = m; if (j < nlocal) changed = 1; }
        }
      }
    MPI_Allreduce(&changed, &changed_all, 1, MPI_INT, MPI_MAX, world);
  }
  for (int i = 0; i < nlocal; i++)
    if (!(mask[i] & groupbit)) cluster_[i] = 0.;
}

void ComputeClusterBond::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  label();
}

void ComputeClusterBond::compute_vector()
{
  invoked_vector = update->ntimestep;
  label();
  /* sizes: count grains per label on each rank, gather all (label, count) */
  std::map<double, double> local;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & groupbit) local[cluster_[i]] += 1.;
  std::vector<double> mine;
  for (const auto &kv : local) { mine.push_back(kv.first); mine.push_back(kv.second); }
  int n = mine.size();
  std::vector<int> counts(comm->nprocs), displs(comm->nprocs, 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  for (int p = 1; p < comm->nprocs; p++) displs[p] = displs[p - 1] + counts[p - 1];
  std::vector<double> all(displs.back() + counts.back());
  MPI_Allgatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, world);
  std::map<double, double> sizes;
  for (size_t k = 0; k + 1 < all.size(); k += 2) sizes[all[k]] += all[k + 1];
  for (int k = 0; k < OUT_COUNT; k++) vector[k] = 0.;
  for (const auto &kv : sizes) {
    const double s = kv.second;
    if (s < 2.) continue;
    vector[OUT_CLUSTERS] += 1.;
    vector[OUT_LARGEST] = std::max(vector[OUT_LARGEST], s);
    vector[OUT_IN_CLUSTERS] += s;
    int bin = 0;
    for (double lo = 4.; s >= lo && bin < NBINS - 1; lo *= 2.) bin++;
    vector[OUT_HIST0 + bin] += 1.;
  }
}

int ComputeClusterBond::pack_comm(int n, int *list, double *buf, int, int *)
{
  for (int k = 0; k < n; k++) buf[k] = cluster_[list[k]];
  return 1;  /* datums per atom */
}

void ComputeClusterBond::unpack_comm(int n, int first, double *buf)
{
  for (int k = 0; k < n; k++) cluster_[first + k] = buf[k];
}

double ComputeClusterBond::memory_usage()
{
  return nmax_ * sizeof(double);
}
