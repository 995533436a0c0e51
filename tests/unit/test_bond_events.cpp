/* Unit tests of src_meltable/meltable_bond_events.h: the copies of a bond on
 * two ranks disagree (one breaks it in tension, the other in shear at a
 * contact point that differs by rounding, or not at all), and the gathered
 * list, in either rank order, leaves one decision per pair, the same for
 * both orders: the lower kind, then the lower contact point. */
#include <gtest/gtest.h>

#include <vector>

#include "meltable_bond_events.h"

namespace {

using meltable::BondEvent;

BondEvent ev(int lo, int hi, int kind, double x0)
{
  BondEvent e{};
  e.tag_lo = lo;
  e.tag_hi = hi;
  e.kind = kind;
  e.x[0] = x0;
  e.x[1] = 1.0;
  e.x[2] = 2.0;
  return e;
}

const int TENSION = 2, SHEAR = 3;   /* MeltableBonds::EventKind */

std::vector<BondEvent> gathered(const std::vector<BondEvent> &a, const std::vector<BondEvent> &b)
{
  std::vector<BondEvent> all(a);
  all.insert(all.end(), b.begin(), b.end());
  meltable::one_break_per_pair(all);
  return all;
}

}  // namespace

TEST(BondEvents, CopiesThatDisagreeEndWithOneDecisionInEitherRankOrder)
{
  /* rank 0: pair (3, 7) breaks in shear, pair (5, 9) in tension; rank 1: pair
   * (3, 7) in tension at an image point off by rounding, pair (1, 2) in shear;
   * rank 1 keeps (5, 9) bonded */
  const std::vector<BondEvent> rank0 = {ev(3, 7, SHEAR, 4.0), ev(5, 9, TENSION, 6.0)};
  const std::vector<BondEvent> rank1 = {ev(3, 7, TENSION, 4.0 + 1e-15), ev(1, 2, SHEAR, 0.5)};
  const std::vector<BondEvent> one = gathered(rank0, rank1), other = gathered(rank1, rank0);
  ASSERT_EQ(one.size(), 3u);
  ASSERT_EQ(other.size(), 3u);
  const int want[3][3] = {{1, 2, SHEAR}, {3, 7, TENSION}, {5, 9, TENSION}};
  for (int k = 0; k < 3; k++) {
    for (const std::vector<BondEvent> *list : {&one, &other}) {
      EXPECT_EQ((*list)[k].tag_lo, want[k][0]);
      EXPECT_EQ((*list)[k].tag_hi, want[k][1]);
      EXPECT_EQ((*list)[k].kind, want[k][2]);
    }
    EXPECT_EQ(one[k].x[0], other[k].x[0]);
  }
  EXPECT_EQ(one[1].x[0], 4.0 + 1e-15);    /* rank 1's tension entry */
}

TEST(BondEvents, SameKindDifferentPointsKeepsTheLowerPoint)
{
  const std::vector<BondEvent> a = {ev(4, 8, TENSION, 3.0 + 2e-15)}, b = {ev(4, 8, TENSION, 3.0)};
  for (const std::vector<BondEvent> &list : {gathered(a, b), gathered(b, a)}) {
    ASSERT_EQ(list.size(), 1u);
    EXPECT_EQ(list[0].x[0], 3.0);
  }
}

TEST(BondEvents, EventOrderIsTotalOverTagsKindAndPoint)
{
  EXPECT_TRUE(meltable::event_order(ev(1, 9, SHEAR, 0), ev(2, 3, TENSION, 0)));
  EXPECT_TRUE(meltable::event_order(ev(2, 3, SHEAR, 0), ev(2, 4, TENSION, 0)));
  EXPECT_TRUE(meltable::event_order(ev(2, 3, TENSION, 5), ev(2, 3, SHEAR, 0)));
  EXPECT_TRUE(meltable::event_order(ev(2, 3, SHEAR, 0), ev(2, 3, SHEAR, 1)));
  EXPECT_FALSE(meltable::event_order(ev(2, 3, SHEAR, 1), ev(2, 3, SHEAR, 1)));
  EXPECT_TRUE(meltable::same_pair(ev(2, 3, SHEAR, 1), ev(2, 3, TENSION, 7)));
}
