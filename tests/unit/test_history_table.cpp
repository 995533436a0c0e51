/* The per-contact history table (src_meltable/meltable_history.h): one
 * owner for the enum, the registered names and the docs table.  Checks
 * that names are unique and round-trip, that the layout is the restart
 * layout the pair style versions, and that docs/pair_gran_meltable.md shows
 * exactly this table. */
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "meltable_history.h"

namespace hs = meltable::history;

/* The rows the docs must hold, generated from the table. */
static std::string expected_docs_rows()
{
  std::ostringstream out;
  out << "| slot | name | under i<->j | kind | owner | meaning |\n";
  out << "|---|---|---|---|---|---|\n";
  for (int k = 0; k < hs::COUNT; k++) {
    const hs::SlotInfo &s = hs::slot_info(k);
    out << "| " << k + 1 << " | `" << s.name << "` | " << (std::strcmp(s.sign_rule, "1") == 0 ? "flips" : "same")
        << " | " << s.kind << " | " << s.owner << " | " << s.meaning << " |\n";
  }
  return out.str();
}

TEST(HistoryTable, NamesUniqueAndRoundTrip)
{
  std::set<std::string> names;
  for (int k = 0; k < hs::COUNT; k++) {
    const hs::SlotInfo &s = hs::slot_info(k);
    EXPECT_TRUE(names.insert(s.name).second) << "duplicate name " << s.name;
    EXPECT_EQ(hs::slot_of(s.name), k);
    EXPECT_TRUE(std::strcmp(s.sign_rule, "0") == 0 || std::strcmp(s.sign_rule, "1") == 0) << s.name;
    EXPECT_TRUE(std::strcmp(s.kind, "state") == 0 || std::strcmp(s.kind, "diagnostic") == 0) << s.name;
  }
  EXPECT_EQ(hs::slot_of("no_such_slot"), -1);
  EXPECT_EQ(hs::slot_of("shear"), -1);       /* prefixes do not match */
  EXPECT_EQ(hs::slot_of("shearxx"), -1);
}

TEST(HistoryTable, RestartLayout)
{
  /* the layout of restart version 4 (docs/pair_gran_meltable.md); a change
   * here needs a new version in write_restart_settings */
  EXPECT_EQ(hs::COUNT, 18);
  EXPECT_EQ(hs::SHEAR, 0);
  EXPECT_EQ(hs::DELTA_B, 3);
  EXPECT_EQ(hs::CONTACT_RADIUS, 4);
  EXPECT_EQ(hs::TANGENTIAL_STIFFNESS, 8);
  EXPECT_EQ(hs::BOND_SHEAR, 9);
  EXPECT_EQ(hs::BOND_ROLL, 12);
  EXPECT_EQ(hs::BOND_TWIST, 15);
  EXPECT_EQ(hs::BOND_ENERGY, 17);
  /* vectors from j to i flip sign when i and j swap; scalars do not */
  for (int k = hs::SHEAR_X; k <= hs::SHEAR_Z; k++) EXPECT_STREQ(hs::slot_info(k).sign_rule, "1");
  for (int k = hs::BOND_SHEAR_X; k <= hs::BOND_ROLL_Z; k++) EXPECT_STREQ(hs::slot_info(k).sign_rule, "1");
  EXPECT_STREQ(hs::slot_info(hs::DELTA_B).sign_rule, "0");
  EXPECT_STREQ(hs::slot_info(hs::BOND_TWIST).sign_rule, "0");
}

/* Where the slots are stored (pair history by default, bond records): every
 * state slot in exactly one place, nothing else stored but the bond
 * failure index (a diagnostic the record keeps for output), and the
 * records hold exactly the bond-owned slots. */
TEST(HistoryTable, EveryStateSlotStoredOnce)
{
  int where[hs::COUNT] = {0};
  for (int k = 0; k < hs::CONTACT_STORED; k++) where[hs::kContactStored[k]] += 1;
  for (int k = 0; k < hs::BOND_RECORD_SIZE; k++) where[hs::kBondRecord[k]] += 2;
  for (int k = 0; k < hs::COUNT; k++) {
    const hs::SlotInfo &s = hs::slot_info(k);
    const bool state = std::strcmp(s.kind, "state") == 0;
    const bool bond = std::strcmp(s.owner, "bond") == 0;
    if (state) {
      EXPECT_TRUE(where[k] == 1 || where[k] == 2) << s.name << " is state, stored " << where[k];
    } else if (!bond) {
      EXPECT_EQ(where[k], 0) << s.name << " is a diagnostic, stored";
    }
    if (bond) {
      EXPECT_EQ(where[k], 2) << s.name << " is a bond slot, not in the bond record";
    } else {
      EXPECT_NE(where[k], 2) << s.name << " is in the bond record, not a bond slot";
    }
  }
  /* the record's first and last slots are what MeltableBonds reads */
  EXPECT_EQ(hs::kBondRecord[0], hs::DELTA_B);
  EXPECT_EQ(hs::kBondRecord[hs::BOND_RECORD_SIZE - 1], hs::BOND_ENERGY);
  EXPECT_EQ(hs::CONTACT_STORED, 4);
  EXPECT_EQ(hs::BOND_RECORD_SIZE, 10);
}

TEST(HistoryTable, DocsShowTheTable)
{
  const std::string path = std::string(MELTABLE_SOURCE_DIR) + "/docs/pair_gran_meltable.md";
  std::ifstream in(path);
  ASSERT_TRUE(in.good()) << path;
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string doc = buf.str();
  const std::string begin = "<!-- history-table begin -->\n", end = "<!-- history-table end -->";
  const size_t b = doc.find(begin), e = doc.find(end);
  ASSERT_NE(b, std::string::npos) << "no history-table markers in " << path;
  ASSERT_NE(e, std::string::npos);
  EXPECT_EQ(doc.substr(b + begin.size(), e - b - begin.size()), expected_docs_rows())
      << "docs/pair_gran_meltable.md's history table must be:\n" << expected_docs_rows();
}

/* The written-out copies of the stored contact slots follow the table
 * kContactStored both ways, and touch no other slot. */
TEST(HistoryTable, ContactStoredCopiesFollowTheTable)
{
  double hist[hs::CONTACT_STORED], slots[hs::COUNT], back[hs::CONTACT_STORED];
  for (int k = 0; k < hs::CONTACT_STORED; k++) hist[k] = 10. + k;
  for (int k = 0; k < hs::COUNT; k++) slots[k] = -1.;
  hs::load_contact_stored(slots, hist);
  int written = 0;
  for (int k = 0; k < hs::COUNT; k++) written += slots[k] != -1.;
  EXPECT_EQ(written, hs::CONTACT_STORED);
  for (int k = 0; k < hs::CONTACT_STORED; k++) EXPECT_EQ(slots[hs::kContactStored[k]], 10. + k);
  hs::store_contact_stored(back, slots);
  for (int k = 0; k < hs::CONTACT_STORED; k++) EXPECT_EQ(back[k], hist[k]);
}
