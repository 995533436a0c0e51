/* meltable: compute cluster/bond -- clusters ("super-particles") of grains
 * welded by solidification: the connected components of the bond graph
 * (contacts of pair_style gran model meltable whose bond record is bonded, MeltableBonds::is_bonded), across MPI
 * ranks.  docs/compute_cluster_bond.md.
 *
 *   compute ID group cluster/bond
 *
 * Per-atom: cluster id = the smallest atom ID in the grain's cluster (its
 * own ID when unbonded).  Global vector: number of clusters (>= 2 grains),
 * largest cluster size, grains in clusters, then a size histogram in
 * octaves (sizes 2-3, 4-7, 8-15, ...). */
#ifdef COMPUTE_CLASS
ComputeStyle(cluster/bond,ComputeClusterBond)
#else

#ifndef LMP_COMPUTE_CLUSTER_BOND_H
#define LMP_COMPUTE_CLUSTER_BOND_H

#include "compute.h"

namespace LIGGGHTS {
namespace PairStyles {
class MeltableBonds;
}
}

namespace LAMMPS_NS {

class ComputeClusterBond : public Compute {
 public:
  /* size histogram: bins [2,4), [4,8), ..., the last one open */
  static const int NBINS = 16;
  /* global vector, 1-based in c_ID[n]; OUT_HIST0 .. OUT_HIST0 + NBINS - 1: the histogram */
  enum Output { OUT_CLUSTERS = 0, OUT_LARGEST, OUT_IN_CLUSTERS, OUT_HIST0, OUT_COUNT = OUT_HIST0 + NBINS };

  ComputeClusterBond(class LAMMPS *, int &iarg, int, char **);
  ~ComputeClusterBond() override;
  void init() override;
  void compute_peratom() override;
  void compute_vector() override;
  int pack_comm(int, int *, double *, int, int *) override;
  void unpack_comm(int, int, double *) override;
  double memory_usage() override;

 private:
  void label();
  class PairGran *pair_;
  LIGGGHTS::PairStyles::MeltableBonds *bonds_;   /* the pair style's bonds */
  int nmax_;
  double *cluster_;
};

}  // namespace LAMMPS_NS

#endif
#endif
