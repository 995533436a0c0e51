/* meltable: the LIGGGHTS side of the time-step guards (meltable_timestep.h;
 * docs/model.md section 10.28): the smallest characteristic time over all
 * ranks, and the warning or ERROR that names it. */
#ifndef MELTABLE_TIMESTEP_CHECK_H
#define MELTABLE_TIMESTEP_CHECK_H

#include <mpi.h>

#include <cstdio>
#include <limits>

#include "error.h"
#include "meltable_timestep.h"

namespace meltable {
namespace timestep {

/* The smallest of the local times over all ranks, and the tag of its grain. */
struct Smallest {
  double t = std::numeric_limits<double>::infinity();
  int tag = 0;
  void offer(double t_atom, int tag_atom)
  {
    if (t_atom < t) {
      t = t_atom;
      tag = tag_atom;
    }
  }
  void reduce(MPI_Comm world)
  {
    struct {
      double t;
      int tag;
    } in = {t, tag}, out;
    MPI_Allreduce(&in, &out, 1, MPI_DOUBLE_INT, MPI_MINLOC, world);
    t = out.t;
    tag = out.tag;
  }
};

/* After Smallest::reduce (the same on every rank): a warning (printed once)
 * or an ERROR naming the caller, the step checked (`timestep`, or fix
 * melt/layer's heat step "every x timestep") and what is allowed. */
inline void check(LAMMPS_NS::Error *error, int me, const char *caller, double dt, const Smallest &s,
                  const Guard &g, const char *step_name = "timestep")
{
  const Verdict v = judge(dt, s.t, g);
  if (v == Verdict::OK) return;
  char buf[640];
  snprintf(buf, sizeof(buf),
           "%s: %s %g is %.3g x the %s = %g of grain %d (allowed: %s <= %g x that time; "
           "a warning above %g x; docs/model.md section 10.28)",
           caller, step_name, dt, dt / s.t, g.time_name, s.t, s.tag, step_name, g.error_fraction, g.warn_fraction);
  if (v == Verdict::ERROR)
    error->all(FLERR, buf);
  else if (me == 0)
    error->warning(FLERR, buf);
}

}  // namespace timestep
}  // namespace meltable

#endif
