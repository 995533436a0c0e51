/* meltable: bond events (formed, melted, broken) and the one decision per
 * bonded pair that every rank takes from them. Pure functions, no LIGGGHTS
 * types (tests/unit/test_bond_events.cpp).
 *
 * A bonded pair has a copy on each rank that holds one of its grains
 * (newton off), and each copy decides from its own inputs whether the bond
 * breaks this step. The copies can disagree: the image position of a
 * periodic ghost differs by rounding, so one copy can pass the break
 * threshold and the other not, or pass another threshold first. Each rank's
 * breaks are gathered on every rank; one_break_per_pair then keeps one
 * entry per pair, the first in event_order (the lower tags, then the lower
 * kind, then the lower contact point). The gathered list is the same on every
 * rank whatever the order of its parts, so every rank keeps the same entry
 * and breaks every copy of that pair (LAMMPS's BPM likewise orders its
 * breaks by tag). */
#ifndef MELTABLE_BOND_EVENTS_H
#define MELTABLE_BOND_EVENTS_H

#include <algorithm>
#include <vector>

namespace meltable {

struct BondEvent {
  int tag_lo, tag_hi, kind;
  double x[3];            /* contact point (contact::contact_point) */
  /* breaks: Eq. 3's elastic energy the break removed, U(delta_s, delta_b)
   * - U(delta_s, 0) (negative for a compressed bond): a ledger item */
  double normal_energy;
  int stretched;          /* broken by the stretch limit (gap > half the skin) */
};

/* the pair of grains, by tag */
inline bool pair_order(const BondEvent &p, const BondEvent &q)
{
  return p.tag_lo != q.tag_lo ? p.tag_lo < q.tag_lo : p.tag_hi < q.tag_hi;
}

inline bool same_pair(const BondEvent &p, const BondEvent &q)
{
  return p.tag_lo == q.tag_lo && p.tag_hi == q.tag_hi;
}

/* (tag_lo, tag_hi, kind, contact point): a total order, so lists and files
 * do not depend on the number of ranks */
inline bool event_order(const BondEvent &p, const BondEvent &q)
{
  if (p.tag_lo != q.tag_lo) return p.tag_lo < q.tag_lo;
  if (p.tag_hi != q.tag_hi) return p.tag_hi < q.tag_hi;
  if (p.kind != q.kind) return p.kind < q.kind;
  for (int d = 0; d < 3; d++)
    if (p.x[d] != q.x[d]) return p.x[d] < q.x[d];
  return false;
}

/* the gathered breaks of all ranks -> one entry per pair, the first in
 * event_order, sorted by pair */
inline void one_break_per_pair(std::vector<BondEvent> &breaks)
{
  std::sort(breaks.begin(), breaks.end(), event_order);
  breaks.erase(std::unique(breaks.begin(), breaks.end(), same_pair), breaks.end());
}

}  // namespace meltable

#endif
