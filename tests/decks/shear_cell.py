"""Helpers for the shear-cell deck tests: prepare a packing once, write a
parameter file, run examples/shear_cell/in.shear_cell."""
from pathlib import Path

from lmprun import workdir
from meltable_post.drivers.params import deck_variables, shear_cell_params
from meltable_post.readers.series import HEAT, WALL  # noqa: F401  (the outputs of the deck's fixes)
from meltable_post.base.launch import REPO
from meltable_post.drivers.run import prepare_shear_cell, run_deck

DECK = REPO / "examples" / "shear_cell" / "in.shear_cell"


def prepare(name, seed=3, **geometry):
    wd = workdir(name)
    geo, _ = prepare_shear_cell(wd, seed, **geometry)
    return wd, geo


def write_params(path, overrides, nsteps, thermo_every, dump_every, **targets):
    p = shear_cell_params(**targets)
    p.update(overrides)
    Path(path).write_text(deck_variables(p, nsteps, thermo_every, dump_every))
    return p


def run_cell(wd, nranks, params="params.in", deck=DECK, log="log.cell", out="cell", restart_every=0,
             data="prepared.data", **variables):
    """Run the deck in wd.  restart_every=0 (the default here): one run, no
    restart files, one thermo block; None: the deck's own default.  Other
    keywords are deck variables (None leaves one out)."""
    v = {"data": data, "params": params, "out": out, "restart_every": restart_every, **variables}
    return run_deck(deck, nranks, wd, {k: x for k, x in v.items() if x is not None}, log=log)


# The history columns of `compute pair/gran/local ... history` the ledger's elastic energy needs
# (contact_energy.elastic_energy reads them by meaning): the tags, slots 1-8 and the bond springs.
LEDGER_CONTACT_COLUMNS = [1, 2] + list(range(10, 18)) + list(range(19, 26))


def ledger_deck(text, every="${nsteps}"):
    """The shear deck with what its energy ledger needs (docs/model.md section 4.5): the contacts
    and the grains' melt thickness dumped every `every` steps (cell.contacts, cell.contacts.atoms),
    the rotational kinetic energy, the wall fix's and fix melt/layer's cumulative items and the
    smallest per-grain dissipated power, stiffness power and temperature in the thermo."""
    cols = " ".join(f"c_contacts[{k}]" for k in LEDGER_CONTACT_COLUMNS)
    fmt = " ".join(["%.17g"] * len(LEDGER_CONTACT_COLUMNS))
    extra = ("compute ke_gouge gouge ke\ncompute erot gouge erotate/sphere\n"
             "compute contacts all pair/gran/local id force_normal force_tangential history\n"
             f"dump contacts all local {every} cell.contacts {cols}\n"
             f"dump_modify contacts format \"{fmt}\"\n"
             f"dump melt all custom {every} cell.contacts.atoms id radius f_meltThickness\n"
             "dump_modify melt sort id format \"%d %.17g %.17g\"\n"
             "compute pmin all reduce min f_dissipatedPower\n"
             "compute smin all reduce min f_stiffnessPower\n"
             "compute tmin gouge reduce min f_Temp")
    items = HEAT.refs("heat_outside", "heat_removed", "melt_elastic_release", "break_elastic_release",
                      "stiffness_elastic_release")
    pair = "pair_style      gran model meltable tangential history"
    assert text.count(pair) == 1, "the shear deck's pair_style changed"
    # fix melt/layer's ledger on whatever the parameter file or the deck's default says
    ledger = "ledger ${ledger}"
    assert text.count(ledger) == 1, "the shear deck's fix melt/layer line changed"
    out = (text.replace(pair, pair + " contact_output yes")
           .replace(ledger, "ledger yes")
           .replace("compute ke_gouge gouge ke", extra)
           .replace(f"c_ke_gouge {WALL.ref('driver_work')}",
                    f"c_ke_gouge c_erot {WALL.refs('dashpot_heat', 'load_work', 'wall_vy')} {items} "
                    f"c_pmin c_smin c_tmin {WALL.ref('driver_work')}"))
    assert out.count("c_pmin") == 1 and out.count("dump contacts") == 1, "the shear deck changed"
    return out


def cell_ledger(wd, geo, p, th, first, last):
    """The ledger of a shear-cell run of ledger_deck from step `first` to `last` (thermo th holds
    both; the dumps hold both):

        W_driver + W_load = d(KE_gouge + KE_wall + U_spring) + dU_contacts + E_dashpot
                            + d(sensible + latent) + Q_lost + Q_walls + U_melt + U_break + U_stiffness

    Returns each term and the mismatch (left minus right) over the driver work."""
    import math

    import numpy as np

    from contact_energy import elastic_energy
    from meltable_post.readers.contacts import deck_keywords, read_contact_steps
    from meltable_post.readers.dump import read_steps
    from meltable_post.drivers.packing import read_atoms

    steps = np.asarray(th["Step"]).astype(int)
    k0, k1 = int(np.flatnonzero(steps == first)[0]), int(np.flatnonzero(steps == last)[-1])
    atoms = read_atoms(wd / "prepared.data")
    m_wall = sum(r[3] * math.pi / 6 * r[2] ** 3 for r in atoms.values() if r[1] == 3)
    periodic = bool(p.get("periodic"))     # the top: the fix's mass moving in x (its height is a servo)

    def mech(k):
        ke = th["ke_gouge"][k] + th["erot"][k]
        if periodic:
            ke_wall = 0.5 * p["mass"] * th[WALL("wall_vx")][k] ** 2
        else:
            ke_wall = 0.5 * m_wall * (th[WALL("wall_vx")][k] ** 2 + th[WALL("wall_vy")][k] ** 2)
        spring = 0.5 * geo["area"] * p["kd"] * (th[WALL("driver_x")][k] - th[WALL("wall_x")][k]) ** 2
        return ke + ke_wall + spring

    def sizes(snap):
        return {int(t): (r, d) for t, r, d in snap.cols("id", "radius", "f_meltThickness")}

    def change(name, of=HEAT):
        return th[of(name)][k1] - th[of(name)][k0]

    local = read_contact_steps(wd / "cell.contacts", deck_keywords(wd / "in.ledger"))
    melt = read_steps(wd / "cell.contacts.atoms")
    du = elastic_energy(local[last], sizes(melt[last])) - elastic_energy(local[first], sizes(melt[first]))
    heat = np.asarray(th[HEAT("latent")]) + np.asarray(th[HEAT("sensible")])
    out = {"work": change("driver_work", WALL) + change("load_work", WALL), "dmech": mech(k1) - mech(k0),
           "du": du, "dash": change("dashpot_heat", WALL), "dheat": heat[k1] - heat[k0],
           "lost": change("heat_removed"), "requested": change("heat_lost", WALL),
           "generated": change("heat_generated"), "walls": change("heat_outside"),
           "melt_release": change("melt_elastic_release"), "break_release": change("break_elastic_release"),
           "stiffness": change("stiffness_elastic_release"),
           "power_min": np.min(th["pmin"][k0 + 1:k1 + 1]), "stiffness_min": np.min(th["smin"][k0 + 1:k1 + 1]),
           "temp_min": np.min(th["tmin"][k0:k1 + 1]), "theta0": p["theta0"]}
    booked = sum(out[k] for k in ("dmech", "du", "dash", "dheat", "lost", "walls", "melt_release",
                                  "break_release", "stiffness"))
    out["mismatch"] = (out["work"] - booked) / change("driver_work", WALL)
    return out
