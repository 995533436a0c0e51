/* meltable: the per-contact state of `pair_style gran model meltable`, as
 * one table: the working layout the sub-models of meltable_contact_models.h
 * read and write for one pair.  It is stored in two places: LIGGGHTS's
 * per-contact history of every neighbour pair holds the CONTACT_STORED
 * slots of kContactStored (all COUNT slots in table order with
 * `contact_output yes`, for compute pair/gran/local), and the bond record of
 * a pair (fix meltable/bond/store; only pairs with bond state have one)
 * the BOND_RECORD_SIZE slots of kBondRecord.  The other slots are rewritten
 * every step.  The enum of slots, their registration with LIGGGHTS
 * (add_history_value), the names that compute pair/gran/local and
 * get_history_offset() know, and the table in docs/pair_gran_meltable.md all
 * come from MELTABLE_HISTORY_TABLE below (tests/unit/test_history_table.cpp
 * checks the docs table against it).  No LIGGGHTS types.
 *
 * Columns: slot id, LIGGGHTS name, i-j sign rule ("1": the value changes sign
 * when i and j swap, as a vector from j to i does; "0": symmetric), kind
 * (state: carried from step to step; diagnostic: rewritten every step from
 * state and positions), owner (the sub-model that writes it), meaning.
 *
 * The slot order and the two lists are the restart layout: changing them
 * needs a new restart version in GranularMeltable::write_restart_settings. */
#ifndef MELTABLE_HISTORY_H
#define MELTABLE_HISTORY_H

namespace meltable {
namespace history {

#define MELTABLE_HISTORY_TABLE(X) \
  X(SHEAR_X, "shearx", "1", "state", "tangential", "Mindlin spring displacement xi, x (Coulomb-limited)") \
  X(SHEAR_Y, "sheary", "1", "state", "tangential", "Mindlin spring displacement xi, y") \
  X(SHEAR_Z, "shearz", "1", "state", "tangential", "Mindlin spring displacement xi, z") \
  X(DELTA_B, "delta_b", "0", "state", "bond", "bond overlap delta_b (Eq. 5; > 0: bonded)") \
  X(CONTACT_RADIUS, "contact_radius", "0", "diagnostic", "geometry", \
    "total contact radius a = sqrt(R* delta) of this step: fix melt/layer conducts through it") \
  X(DELTA_S, "delta_s", "0", "diagnostic", "geometry", "solid overlap delta_s = delta - (D_i + D_j)") \
  X(MELT_INVOLVED, "melt_involved", "0", "diagnostic", "geometry", "1 if D_i + D_j > 0") \
  X(DISSIPATED_POWER, "dissipated_power", "0", "diagnostic", "heat tally", \
    "power the contact turned into heat at the last step") \
  X(TANGENTIAL_STIFFNESS, "tangential_stiffness", "0", "state", "tangential", \
    "k_t of the last step (the spring-energy bookkeeping of the next)") \
  X(BOND_SHEAR_X, "bond_shearx", "1", "state", "bond", "bond shear displacement xi_b, x") \
  X(BOND_SHEAR_Y, "bond_sheary", "1", "state", "bond", "bond shear displacement xi_b, y") \
  X(BOND_SHEAR_Z, "bond_shearz", "1", "state", "bond", "bond shear displacement xi_b, z") \
  X(BOND_ROLL_X, "bond_rollx", "1", "state", "bond", "bond bending rotation theta_r (perpendicular to n), x") \
  X(BOND_ROLL_Y, "bond_rolly", "1", "state", "bond", "bond bending rotation theta_r, y") \
  X(BOND_ROLL_Z, "bond_rollz", "1", "state", "bond", "bond bending rotation theta_r, z") \
  X(BOND_TWIST, "bond_twist", "0", "state", "bond", "bond twist angle theta_w (about n)") \
  X(BOND_FAILURE_INDEX, "bond_failure_index", "0", "diagnostic", "bond", \
    "Mohr-Coulomb failure index of the last step, in [0, 1) while the bond holds") \
  X(BOND_ENERGY, "bond_energy", "0", "state", "bond", \
    "elastic energy of the bond springs at the last step (!= 0: springs to release)")

enum Slot {
#define MELTABLE_HISTORY_ENUM(id, name, sign, kind, owner, meaning) id,
  MELTABLE_HISTORY_TABLE(MELTABLE_HISTORY_ENUM)
#undef MELTABLE_HISTORY_ENUM
  COUNT,
  /* first slots of the vector-valued entries */
  SHEAR = SHEAR_X, BOND_SHEAR = BOND_SHEAR_X, BOND_ROLL = BOND_ROLL_X,
  CONTACT_STORED = 4,
  BOND_RECORD_SIZE = 10
};

/* the slots of the per-contact history (without contact_output), in order */
inline constexpr int kContactStored[CONTACT_STORED] = {SHEAR_X, SHEAR_Y, SHEAR_Z, TANGENTIAL_STIFFNESS};
/* the stored contact slots from a contact's history into the working
 * layout, and back (written out: the pair loop does this per contact, and a
 * loop over the table is not unrolled at -O2) */
inline void load_contact_stored(double *slots, const double *hist)
{
  static_assert(CONTACT_STORED == 4, "load_contact_stored copies 4 slots");
  slots[kContactStored[0]] = hist[0];
  slots[kContactStored[1]] = hist[1];
  slots[kContactStored[2]] = hist[2];
  slots[kContactStored[3]] = hist[3];
}
inline void store_contact_stored(double *hist, const double *slots)
{
  static_assert(CONTACT_STORED == 4, "store_contact_stored copies 4 slots");
  hist[0] = slots[kContactStored[0]];
  hist[1] = slots[kContactStored[1]];
  hist[2] = slots[kContactStored[2]];
  hist[3] = slots[kContactStored[3]];
}
/* the slots of a bond record, in order */
inline constexpr int kBondRecord[BOND_RECORD_SIZE] = {DELTA_B, BOND_SHEAR_X, BOND_SHEAR_Y, BOND_SHEAR_Z,
                                                  BOND_ROLL_X, BOND_ROLL_Y, BOND_ROLL_Z, BOND_TWIST,
                                                  BOND_FAILURE_INDEX, BOND_ENERGY};

struct SlotInfo {
  const char *name, *sign_rule, *kind, *owner, *meaning;
};

inline const SlotInfo &slot_info(int slot)
{
  static const SlotInfo table[COUNT] = {
#define MELTABLE_HISTORY_INFO(id, name, sign, kind, owner, meaning) {name, sign, kind, owner, meaning},
    MELTABLE_HISTORY_TABLE(MELTABLE_HISTORY_INFO)
#undef MELTABLE_HISTORY_INFO
  };
  return table[slot];
}

/* Slot of a LIGGGHTS history name, -1 if none. */
inline int slot_of(const char *name)
{
  for (int k = 0; k < COUNT; k++) {
    const char *a = slot_info(k).name, *b = name;
    while (*a && *a == *b) { a++; b++; }
    if (*a == '\0' && *b == '\0') return k;
  }
  return -1;
}

}  // namespace history
}  // namespace meltable

#endif
