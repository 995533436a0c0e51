"""Oracle of the deck tests' energy balances: the elastic energy stored in
the contacts, from the dumped per-contact state (numpy, independent of the
pair style's code).  Grains of E = 1e4, nu = 0.3 (the shear-cell decks).

The contacts are a dump local of compute pair/gran/local ... id ...
history, read by meaning (meltable_post.readers.contacts): the tags id_i, id_j, the
tangential spring shear, delta_b (< 0: a broken bond's frozen reference)
and delta_s; and, when the dump has them (in.ledger), the bond's shear,
bending (bond_roll) and twisting springs.
"""
import numpy as np

E, NU = 1.0e4, 0.3
E_STAR = 4 / 3 * E / (2 * (1 - NU**2))
G_EFF = E / (4 * (2 - NU) * (1 + NU))


def melt_shell_energy(c, atoms, e_melt):
    """The melt shells' energy (docs/model.md 3.7) of the contacts `c`:
    2/5 E_m sqrt(R*) min(delta, S)^5/2 with S = D_i + D_j, delta = delta_s + S
    and R* of the whole grains."""
    R_i = np.array([atoms[int(t)][0] for t in c["id_i"]])
    R_j = np.array([atoms[int(t)][0] for t in c["id_j"]])
    S = np.array([atoms[int(a)][1] + atoms[int(b)][1] for a, b in zip(c["id_i"], c["id_j"])])
    delta = c["delta_s"] + S
    dm = np.clip(np.minimum(delta, S), 0, None)
    return float((0.4 * e_melt * np.sqrt(R_i * R_j / (R_i + R_j)) * dm**2.5).sum())


def elastic_energy(c, atoms, e_melt=0.0):
    """Elastic energy of the contacts `c` (meltable_post.readers.contacts.Contacts) between grains
    atoms = {id: (radius, melt thickness)}: Eq. 3 integrated over delta_s
    on the solid cores, the tangential springs k_t |xi|^2 / 2 (k_t = 8 G_eff
    a_s), the bond springs when dumped, and with e_melt > 0 the melt shells'."""
    if len(c) == 0:
        return 0.0
    if e_melt > 0:
        return elastic_energy(c, atoms) + melt_shell_energy(c, atoms, e_melt)
    rs_i = np.array([atoms[int(t)][0] - atoms[int(t)][1] for t in c["id_i"]])
    rs_j = np.array([atoms[int(t)][0] - atoms[int(t)][1] for t in c["id_j"]])
    rs = np.where(rs_i + rs_j > 0, rs_i * rs_j / np.maximum(rs_i + rs_j, 1e-300), 0.0)
    ds, db = c["delta_s"], c["delta_b"]
    u = np.zeros(len(c))
    for m in range(len(c)):
        s, b, r = ds[m], db[m], rs[m]
        if b > 0 and s <= b:
            u[m] = 0.75 * E_STAR * np.sqrt(r * b) * (s - b) ** 2
        elif b < 0:
            # a broken bond's frozen reference overlap -b (pair keyword broken_bond
            # frozen_reference): Eq. 3 about it without tension, 0 while open
            ref = -b
            if s > ref:
                u[m] = E_STAR * np.sqrt(r) * (0.4 * (s**2.5 - ref**2.5) - ref**1.5 * (s - ref))
        elif s > 0:
            bb = max(b, 0.0)
            u[m] = E_STAR * np.sqrt(r) * (0.4 * (s**2.5 - bb**2.5) - bb**1.5 * (s - bb))
    a_s = np.sqrt(rs * np.clip(ds, 0, None))
    u_t = 0.5 * 8 * G_EFF * a_s * (c.vector("shear") ** 2).sum(axis=1)
    # bond springs over the disc a_b (docs/model.md section 3): shear K_s = lambda 3/2 E* a_b,
    # bending K_b = 3/8 E* a_b^3, twisting K_w = lambda 3/4 E* a_b^3, lambda = 4 G_eff / Y_eff
    if "bond_shearx" not in c:           # dump without the bond springs (no bonds)
        assert not (db > 0).any()
        return float(u.sum() + u_t.sum())
    lam = 4 * G_EFF / (0.75 * E_STAR)
    a_b = np.sqrt(rs * np.clip(db, 0, None))
    u_b = 0.5 * (lam * 1.5 * E_STAR * a_b * (c.vector("bond_shear") ** 2).sum(axis=1)
                 + 3 / 8 * E_STAR * a_b**3 * (c.vector("bond_roll") ** 2).sum(axis=1)
                 + lam * 3 / 4 * E_STAR * a_b**3 * c["bond_twist"] ** 2)
    return float(u.sum() + u_t.sum() + u_b.sum())
