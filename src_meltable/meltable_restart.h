/* meltable: the one layout of the package's fixes' global restart records
 * (no LIGGGHTS types): an int byte count, then doubles, the first two the
 * state's version and its number of values, then the values.  A fix checks
 * both on reading, so that a file of another layout is refused, never read
 * as state. */
#ifndef MELTABLE_RESTART_H
#define MELTABLE_RESTART_H

#include <cstdio>
#include <vector>

namespace meltable {
namespace restart {

/* write the record of `values` (n of them) at `version` (the caller's rank 0 only) */
inline void write_record(FILE *fp, double version, const double *values, int n)
{
  std::vector<double> all(n + 2);
  all[0] = version;
  all[1] = n;
  for (int k = 0; k < n; k++) all[k + 2] = values[k];
  const int size = (n + 2) * sizeof(double);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(all.data(), sizeof(double), n + 2, fp);
}

/* the values of a record of `version` with n values; NULL for any other */
inline const double *read_record(const char *buf, double version, int n)
{
  const double *s = reinterpret_cast<const double *>(buf);
  return s[0] == version && s[1] == n ? s + 2 : NULL;
}

}  // namespace restart
}  // namespace meltable

#endif
