/* meltable: stopping the run from one rank (LIGGGHTS glue).
 *
 * LIGGGHTS's Error::one writes its line to the screen without flushing it,
 * then calls MPI_Abort: a screen or log that is a file loses the line and
 * whatever was buffered before it.  stop_one writes "ERROR: ..." (the form
 * of Error::all; the message names what failed) to this rank's screen and
 * log and flushes them (to stderr where the rank has neither), then calls
 * Error::one. */
#ifndef MELTABLE_ERROR_H
#define MELTABLE_ERROR_H

#include <cstdio>

#include "error.h"
#include "lammps.h"

namespace meltable {

inline void stop_one(LAMMPS_NS::LAMMPS *lmp, const char *file, int line, const char *msg)
{
  FILE *const out[2] = {lmp->screen, lmp->logfile};
  bool written = false;
  for (FILE *f : out)
    if (f) {
      fprintf(f, "ERROR: %s (%s:%d)\n", msg, file, line);
      fflush(f);
      written = true;
    }
  if (!written) fprintf(stderr, "ERROR: %s (%s:%d)\n", msg, file, line);
  lmp->error->one(file, line, msg);
}

}  // namespace meltable

#endif
