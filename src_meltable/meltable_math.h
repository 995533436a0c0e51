/* meltable: the numbers and small formulas every kernel shares (no LIGGGHTS
 * types).  One owner for pi and for the mixing of two grains' properties. */
#ifndef MELTABLE_MATH_H
#define MELTABLE_MATH_H

/* For the per-contact sub-models of the pair loop: inlined into each
 * specialisation of the loop (GCC otherwise keeps the largest out of line
 * and passes geometry, kinematics and load through memory). */
#if defined(__GNUC__)
#define MELTABLE_CONTACT_INLINE inline __attribute__((always_inline))
#else
#define MELTABLE_CONTACT_INLINE inline
#endif

namespace meltable {

constexpr double kPi = 3.14159265358979323846;

/* Harmonic mean 2 k_i k_j / (k_i + k_j) (0 if both are 0): how two types'
 * conductivities mix at a contact (docs/model.md section 4). */
inline double harmonic_mean(double k_i, double k_j)
{
  const double s = k_i + k_j;
  return s > 0. ? 2. * k_i * k_j / s : 0.;
}

/* Plain 3-vector helpers, evaluated left to right (the pair loop's sums are
 * written in this order so that results stay bit-identical to stock). */
inline double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

}  // namespace meltable

#endif
