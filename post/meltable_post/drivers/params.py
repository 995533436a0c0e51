"""Shear-cell parameters from dimensionless targets (docs/model.md section 8).

Reduced units: grain diameter d = 1, grain density rho = 1, normal stress
sigma = 1.  A user asks for a point of the phase diagram,

    G = sigma v_D h / (k_s dtheta_m)      (Gruntfest-like number)
    M = sigma / (rho c_p dtheta_m)        (meltability)
    h / Delta,  Delta = tau_p / K_D       (slip for a full stress drop)

and gets the deck variables: c_p = 1/(M dtheta_m), k_s = v_D h/(G dtheta_m),
K_D = tau_p / Delta with the one tau_p of the preset, and a time step from
the Hertz contact time of the stiffest grains.  The defaults are the paper
preset (constants below, each traced in docs/shear-cell.md).

    python -m meltable_post.drivers.params --G 1 --M 0.5 --h-over-delta 0.1 --h 8 > params.in
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

from ..analysis.conditions import TAU_P_OVER_SIGMA, V_RATIO_PAPER, conditions, describe
from .packing import CELLS, D_MIN


# ---- the paper preset (docs/shear-cell.md "The paper preset"; docs/model.md section 10) --------------
# Every default below is the paper's setting or a measured property of the cell; the other choices are
# named options (the CLI's --help says what each does).  The one tau_p, TAU_P_OVER_SIGMA, is that of
# C1-C3 (meltable_post.analysis.conditions).
BULK_MODULUS_OVER_SIGMA = 130.0  # Young's modulus of the prepared 604-grain packing at sigma = 1, grain
                             # E = 1e4 sigma, from an oedometric loading (docs/shear-cell.md)
BULK_MODULUS_GRAIN_E = 1.0e4     # the grain modulus of that measurement (E_bulk ~ E^(2/3), Hertz packings)
BOND_STRENGTH_FRACTION = 0.01  # sigma_U = 1 % of the grains' E: the paper's "bulk Young's modulus" read as
                             # the grains' (paper: 0.2 % to 2 %, results weakly sensitive; docs/model.md 10.23)
BOND_STRENGTH_BULK_FRACTION = 0.01  # the other reading, --bond-strength-bulk: 1 % of the gouge's E_bulk
VISCOUS_NUMBER = 1.0e-4      # viscous over frictional force at the slip speed, the paper's field value
                             # (eta ~ 1 Pa s, sigma ~ 1e8 Pa, v* ~ 1 m/s, d ~ 1 mm: 9.4e-5)
SLIP_SPEED_OVER_VD = 12.0    # measured peak wall speed in a slip (v*/v_D), to turn VISCOUS_NUMBER into eta
MAX_MELT_DEPTH = 0.9         # an unmeltable core of 0.1 R keeps the walled cell from collapsing (the
                             # paper's cell has no walls; docs/model.md section 10)
BROKEN_BOND = "hertz"        # a broken bond returns to Hertz (the paper's literal rule); the option
                             # frozen_reference locks in the melt compaction (measured: docs/model.md 10.10)
MELT_MODULUS_FRACTION = 0.01  # E_m of the melt shells (meltModulus, docs/model.md 3.7) over the grains' E:
                             # a molten gouge keeps its height (docs/model.md 10.17); 0: melt without volume
LEDGER = "no"                # fix melt/layer ledger: its outputs 16 and 18 (diagnostics) left out; the
                             # deck's own default too (examples/shear_cell/in.shear_cell)
DT_FRACTION = 0.02           # dt = 0.02 of the Hertz collision time of two unit grains at unit speed (a
                             # numerical choice, docs/model.md 10.25; the quick example takes 0.05)
CONDUCTION_DT_FRACTION = 0.1  # dt <= 0.1 of the conduction time of a grain of diameter D_MIN (fix melt/layer warns above)


def bulk_modulus(E: float, sigma: float = 1.0) -> float:
    """Young's modulus of the gouge (measured at E = 1e4 sigma; scaled as E^(2/3) sigma^(1/3),
    the effective-medium law of Hertz packings, for other grain moduli)."""
    return BULK_MODULUS_OVER_SIGMA * sigma * (E / (BULK_MODULUS_GRAIN_E * sigma)) ** (2.0 / 3.0)


def viscosity_from_viscous_number(Vi: float, mu: float, vd: float, sigma: float = 1.0, d: float = 1.0,
                                  slip_speed_over_vd: float = SLIP_SPEED_OVER_VD) -> float:
    """eta such that the melt drag zeta v* = 6 pi eta (d/4) v* is Vi times the friction mu sigma d^2 at
    the slip speed v* (zeta = 6 pi eta R*, R* = d/4: docs/pair_gran_meltable.md)."""
    return Vi * mu * sigma * d / (1.5 * math.pi * slip_speed_over_vd * vd)


@dataclass(frozen=True)
class CellOptions:
    """The model options of one shear-cell point; the defaults are the paper preset.

    dtheta_m, theta0: melting range and ambient; E, nu, e, mu: the grains' Young's modulus,
    Poisson ratio, restitution and friction.
    eta: melt viscosity; default from viscous_number (viscosity_from_viscous_number).
    tau_p_over_sigma: the one peak stress: K_D = tau_p/Delta, so Delta = tau_p/K_D is the Delta of C1-C3.
    latent_factor: L_m = latent_factor * c_p dtheta_m (paper: 1).
    etad: dashpot (stress per velocity); default 0.1 * sqrt(K_D) (documented, small).
    dt_fraction: time step as a fraction of the Hertz collision time of two unit grains at speed 1,
    at most CONDUCTION_DT_FRACTION of the conduction time of the smallest grain (docs/model.md 10.28).
    max_melt_depth: meltable shell depth as a fraction of the radius (fix melt/layer keyword; 1 = the
    whole grain, as in the paper's wall-less cell).
    bond_strength_fraction: sigma_U as a fraction of the grain's E (default BOND_STRENGTH_FRACTION);
    bond_strength_bulk_fraction, if given instead, as a fraction of the gouge's Young's modulus
    (bulk_modulus, the other reading of the paper's "bulk Young's modulus").
    bond_springs: "on" (paper) gives bonds shear, bending and twisting springs; "off" keeps Eq. 3's
    bonded branch alone.
    broken_bond: pair keyword (frozen_reference | hertz); heat_loss_temperature: fix wall/shear/spring
    keyword (mean | face | layer); heat_loss_from: fix shear/periodic/spring keyword (faces: the
    grains touching the cut, the paper's faces | layer: every grain by its own excess, the loss of
    a well-mixed layer); edge_contact_heat: fix melt/layer keyword (inside | split);
    wall_contain: fix wall/shear/spring keyword contain (no | yes: the walls' centre planes hold
    the solid cores of molten grains, docs/model.md 10.21).
    heat_every: fix melt/layer keyword every (heat integrated every N steps; 1 = every step,
    docs/fix_melt_layer.md "Heat every N steps").
    ledger: fix melt/layer keyword ledger (no: its outputs 16 and 18, the energy ledger's elastic
    items, are not computed, which changes no other result; yes computes them).
    melt_modulus_fraction: E_m of the melt shells' normal load (meltModulus) over E; 0: none.
    """
    dtheta_m: float = 1.0
    theta0: float = 0.0
    E: float = 1.0e4
    nu: float = 0.3
    e: float = 0.5
    mu: float = 0.5
    eta: float | None = None
    viscous_number: float = VISCOUS_NUMBER
    tau_p_over_sigma: float = TAU_P_OVER_SIGMA
    latent_factor: float = 1.0
    etad: float | None = None
    dt_fraction: float = DT_FRACTION
    max_melt_depth: float = MAX_MELT_DEPTH
    bond_strength_bulk_fraction: float | None = None
    bond_strength_fraction: float | None = None
    bond_springs: str = "on"
    broken_bond: str = BROKEN_BOND
    heat_loss_temperature: str = "mean"
    heat_loss_from: str = "faces"
    edge_contact_heat: str = "inside"
    wall_contain: str = "no"
    heat_every: int = 1
    ledger: str = LEDGER
    melt_modulus_fraction: float = MELT_MODULUS_FRACTION

    def check(self):
        """ValueError naming the first bad option."""
        for name, allowed in (("bond_springs", ("on", "off")), ("broken_bond", ("frozen_reference", "hertz")),
                              ("heat_loss_temperature", ("mean", "face", "layer")),
                              ("heat_loss_from", ("faces", "layer")),
                              ("edge_contact_heat", ("inside", "split")), ("wall_contain", ("no", "yes")),
                              ("ledger", ("no", "yes"))):
            if getattr(self, name) not in allowed:
                raise ValueError(f"{name} must be one of {', '.join(allowed)} (got {getattr(self, name)!r})")
        if self.dtheta_m <= 0:
            raise ValueError("G, M, h/Delta, h, v_D and dtheta_m must be > 0")
        if not 0 < self.max_melt_depth <= 1:
            raise ValueError(f"max_melt_depth must lie in (0, 1] (got {self.max_melt_depth!r})")
        if self.tau_p_over_sigma <= 0 or self.viscous_number < 0:
            raise ValueError("tau_p_over_sigma must be > 0 and viscous_number >= 0")
        if not (isinstance(self.heat_every, int) and self.heat_every >= 1):
            raise ValueError(f"heat_every must be an integer >= 1 (got {self.heat_every!r})")
        if not self.melt_modulus_fraction >= 0:
            raise ValueError(f"melt_modulus_fraction must be >= 0 (got {self.melt_modulus_fraction!r})")
        if not self.dt_fraction > 0:
            raise ValueError(f"dt_fraction must be > 0 (got {self.dt_fraction!r})")
        if self.bond_strength_fraction is not None and self.bond_strength_bulk_fraction is not None:
            raise ValueError("give the bond strength as a fraction of E or of the bulk modulus, not both")


def option_names() -> list[str]:
    """The names CellOptions takes (sweep --set)."""
    return [f.name for f in fields(CellOptions)]


def bond_strength(o: CellOptions, sigma: float = 1.0) -> float:
    """sigma_U: a fraction of E (the preset) or of the gouge's Young's modulus."""
    if o.bond_strength_bulk_fraction is not None:
        return o.bond_strength_bulk_fraction * bulk_modulus(o.E, sigma)
    return (BOND_STRENGTH_FRACTION if o.bond_strength_fraction is None else o.bond_strength_fraction) * o.E


def time_step(o: CellOptions, cp: float, ks: float) -> tuple[float, float]:
    """(dt, the smallest grain's conduction time) of a point (module doc; docs/model.md 10.25, 10.28)."""
    # the helper's Hertz time 2.87 (m_eff^2 / (R* E*^2 v))^(1/5) for d = 1, rho = 1, v = 1, with the
    # package's E* = 4/3 Y_eff (the true collision time takes Y_eff: this is 0.89 of it; docs/model.md 10.25)
    e_star = 4.0 / 3.0 * o.E / (2 * (1 - o.nu * o.nu))
    m_eff = 0.5 * math.pi / 6
    t_hertz = 2.87 * (m_eff**2 / (0.25 * e_star**2 * 1.0)) ** 0.2
    # the conduction time m c_p / (2 k_s R) of the packing's smallest grain (rho = 1), whose
    # 0.1 is fix melt/layer's time-step warning (docs/model.md 10.28)
    r_min = 0.5 * D_MIN
    t_conduction = (math.pi / 6 * D_MIN**3) * cp / (2 * ks * r_min)
    dt = min(o.dt_fraction * t_hertz, CONDUCTION_DT_FRACTION * t_conduction)
    # fix melt/layer every N integrates conduction with the step N dt: its ERROR above 0.5 t_k
    if o.heat_every * dt > 0.5 * t_conduction:
        raise ValueError(f"heat_every {o.heat_every}: heat step {o.heat_every} x dt = {o.heat_every * dt:.3g} "
                         f"exceeds 0.5 of the conduction time {t_conduction:.3g} of the smallest grain (allowed: "
                         f"heat_every <= {int(0.5 * t_conduction / dt)} at this point)")
    return dt, t_conduction


def shear_cell_params(G: float, M: float, h_over_delta: float, h: float = 8.0, vd: float = 0.1,
                      options: CellOptions | None = None, **changes) -> dict:
    """Deck variables for one phase-diagram point (see module doc): the gap h, the drive's v_D and
    the model options (CellOptions, the paper preset; `changes` replace single options by name)."""
    try:
        o = replace(options or CellOptions(), **changes)
    except TypeError:
        bad = [k for k in changes if k not in option_names()]
        raise TypeError(f"unexpected keyword argument {bad[0]!r}" if bad else "bad option") from None
    o.check()
    if G <= 0 or M <= 0 or h_over_delta <= 0 or h <= 0 or vd <= 0:
        raise ValueError("G, M, h/Delta, h, v_D and dtheta_m must be > 0")
    sigma = 1.0
    cp = 1.0 / (M * o.dtheta_m)
    ks = vd * h / (G * o.dtheta_m)
    delta = h / h_over_delta
    kd = o.tau_p_over_sigma * sigma / delta
    eta = viscosity_from_viscous_number(o.viscous_number, o.mu, vd, sigma) if o.eta is None else o.eta
    dt, _ = time_step(o, cp, ks)
    return {
        "E": o.E, "nu": o.nu, "e": o.e, "mu": o.mu, "eta": eta,
        "cp": cp, "ks": ks, "theta0": o.theta0, "theta_m": o.theta0 + o.dtheta_m,
        "latent": o.latent_factor * cp * o.dtheta_m, "max_melt_depth": o.max_melt_depth,
        "sigma_u": bond_strength(o, sigma), "melt_modulus": o.melt_modulus_fraction * o.E,
        "bond_springs": o.bond_springs, "broken_bond": o.broken_bond,
        "heat_loss_temperature": o.heat_loss_temperature, "heat_loss_from": o.heat_loss_from,
        "edge_contact_heat": o.edge_contact_heat,
        "wall_contain": o.wall_contain, "heat_every": o.heat_every, "ledger": o.ledger,
        "sigma": sigma, "kd": kd, "vd": vd, "etad": 0.1 * math.sqrt(kd) if o.etad is None else o.etad,
        "dt": dt,
        # for information
        "t_gamma": h / vd, "Delta": delta, "G": G, "M": M, "h_over_delta": h_over_delta,
        "tau_p_over_sigma": o.tau_p_over_sigma,
    }


def periodic_cell_params(h: float, area: float, E: float = 1.0e4, sigma: float = 1.0, density: float = 1.0) -> dict:
    """The deck variables of the periodic cell's top (fix shear/periodic/spring,
    in.shear_cell -var periodic 1): its mass that of one layer of unit grains
    over the area A, as the walled cell's top wall (rho pi/6 per unit area);
    the height servo's modulus the gouge's (bulk_modulus) and its response
    time that mass's inertial time on the gouge, sqrt(M h / (B A))."""
    mass = density * math.pi / 6 * area
    modulus = bulk_modulus(E, sigma)
    return {"periodic": 1, "mass": mass, "modulus": modulus, "response": math.sqrt(mass * h / (modulus * area))}


# deck variables that are words (index style), with the default a parameter file without them gets
WORD_VARIABLES = {"bond_springs": "on", "broken_bond": BROKEN_BOND, "heat_loss_temperature": "mean",
                  "heat_loss_from": "faces",
                  "edge_contact_heat": "inside", "wall_contain": "no", "heat_every": 1, "ledger": LEDGER}


def deck_variables(p: dict, nsteps: int, thermo_every: int = 1000, dump_every: int = 100000) -> str:
    keys = ["E", "nu", "e", "mu", "eta", "cp", "ks", "theta0", "theta_m", "latent", "max_melt_depth",
            "sigma_u", "melt_modulus", "sigma", "kd", "vd", "etad", "dt"]
    lines = [f"# shear cell: G = {p['G']:g}, M = {p['M']:g}, h/Delta = {p['h_over_delta']:g}, "
             f"t_gamma = {p['t_gamma']:g}, Delta = {p['Delta']:g}, "
             f"tau_p/sigma = {p.get('tau_p_over_sigma', TAU_P_OVER_SIGMA):g}"]
    # index variables: a -var NAME VALUE on the command line comes first and wins
    lines += [f"variable {k:13s} index {p[k]!r}" for k in keys if k in p]
    lines += [f"variable {k:21s} index {p.get(k, v)}" for k, v in WORD_VARIABLES.items()]
    lines += [f"variable {k:13s} index {p[k]!r}" for k in ("periodic", "mass", "response", "modulus") if k in p]
    lines += [f"variable nsteps        index {nsteps}", f"variable thermo_every  index {thermo_every}",
              f"variable dump_every    index {dump_every}"]
    return "\n".join(lines) + "\n"


def _model_args(ap):
    """The model options of the CLI (CellOptions)."""
    ap.add_argument("--latent-factor", type=float, default=1.0,
                    help="L_m = factor * c_p dtheta_m (paper: 1)")
    ap.add_argument("--max-melt-depth", type=float, default=MAX_MELT_DEPTH,
                    help="meltable shell depth, fraction of the radius (1 = whole grain; default %(default)g)")
    ap.add_argument("--bond-strength", type=float, default=None,
                    help=f"bond strength sigma_U as a fraction of the grain's E (paper: 0.002 to 0.02; "
                         f"default {BOND_STRENGTH_FRACTION:g})")
    ap.add_argument("--bond-strength-bulk", type=float, default=None,
                    help="sigma_U as a fraction of the gouge's Young's modulus instead (the other reading of "
                         f"the paper's bulk modulus, e.g. {BOND_STRENGTH_BULK_FRACTION:g}; docs/model.md 10.23)")
    ap.add_argument("--melt-modulus", type=float, default=MELT_MODULUS_FRACTION,
                    help="E_m of the melt shells' normal load (meltModulus: melt keeps its volume) as a "
                         "fraction of the grain's E (default %(default)g; 0: melt without volume)")
    ap.add_argument("--bond-springs", choices=("on", "off"), default="on",
                    help="bond shear/bending/twisting springs (pair keyword bond_springs; paper: on)")
    ap.add_argument("--broken-bond", choices=("frozen_reference", "hertz"), default=BROKEN_BOND,
                    help="what a broken bond leaves (pair keyword broken_bond; default %(default)s)")
    ap.add_argument("--viscous-number", type=float, default=VISCOUS_NUMBER,
                    help="melt drag over friction at the slip speed, sets eta (default %(default)g, the "
                         "paper's field value)")
    ap.add_argument("--eta", type=float, default=None, help="melt viscosity (overrides --viscous-number)")
    ap.add_argument("--tau-p-over-sigma", type=float, default=TAU_P_OVER_SIGMA,
                    help="the one peak stress tau_p/sigma: K_D = tau_p/Delta (default %(default)g, measured)")
    ap.add_argument("--heat-loss-from", choices=("faces", "layer"), default="faces",
                    help="periodic cell: which grains give q_b (fix shear/periodic/spring heat_loss_from; "
                         "faces: those touching the cut, the paper's, default; layer: every grain)")
    ap.add_argument("--heat-loss-temperature", choices=("mean", "face", "layer"), default="mean",
                    help="wall loss of the fault mean from the face grains (paper's q_b, default), of the face "
                         "grains' own temperatures, or from the whole layer (fix wall/shear/spring)")
    ap.add_argument("--edge-contact-heat", choices=("inside", "split"), default="inside",
                    help="heat of gouge-wall contacts to the gouge grain or split (fix melt/layer)")
    ap.add_argument("--wall-contain", choices=("no", "yes"), default="no",
                    help="the walls' centre planes hold the solid cores of molten grains (fix wall/shear/spring "
                         "contain; default no)")
    ap.add_argument("--heat-every", type=int, default=1,
                    help="integrate heat and melt every N steps (fix melt/layer every; default 1; "
                         "docs/fix_melt_layer.md)")
    ap.add_argument("--ledger", choices=("no", "yes"), default=LEDGER,
                    help="fix melt/layer ledger: yes also computes its outputs 16 and 18 (the energy ledger's "
                         "elastic items; no other result changes; default no)")
    ap.add_argument("--dt-fraction", type=float, default=DT_FRACTION,
                    help="time step as a fraction of the Hertz collision time of two unit grains at unit "
                         "speed, capped by the conduction bound (default %(default)g; docs/model.md 10.28)")


def build_parser():
    from ..base.cliutil import ArgumentParser
    ap = ArgumentParser(prog="python -m meltable_post.drivers.params",
                        description="shear-cell deck variables from G, M, h/Delta (the paper preset; "
                                    "docs/shear-cell.md), printed as LIGGGHTS variable lines, then C1-C3 as "
                                    "comments",
                        epilog="example: meltable params --G 1 --M 0.3 --h-over-delta 0.1 --h 6.6 > params.in")
    ap.add_argument("--G", type=float, required=True, help="Gruntfest-like number sigma v_D h/(k_s dtheta_m)")
    ap.add_argument("--M", type=float, required=True, help="meltability sigma/(rho c_p dtheta_m)")
    ap.add_argument("--h-over-delta", type=float, required=True,
                    help="gouge thickness over the slip of a full stress drop, Delta = tau_p/K_D")
    ap.add_argument("--h", type=float, default=8.0, help="gouge thickness in grain diameters (default 8)")
    ap.add_argument("--vd", type=float, default=0.1, help="driver velocity v_D (default 0.1)")
    _model_args(ap)
    ap.add_argument("--cell", choices=CELLS, default="periodic",
                    help="the paper's periodic cell (fix shear/periodic/spring, default; its packing from "
                         "examples/shear_cell/in.prepare_periodic) or the walled one (fix wall/shear/spring)")
    ap.add_argument("--area", type=float, default=50.0,
                    help="the cell's area L_x L_z normal to y, for --cell periodic (default 50)")
    ap.add_argument("--nsteps", type=int, default=100000, help="steps of the shear run (default 100000)")
    ap.add_argument("--thermo-every", type=int, default=1000, help="thermo interval in steps (default 1000)")
    ap.add_argument("--dump-every", type=int, default=100000, help="grain dump interval in steps (default 100000)")
    return ap


def main(argv=None):
    ap = build_parser()
    a = ap.parse_args(argv)
    for name in ("nsteps", "thermo_every", "dump_every"):
        if getattr(a, name) < 1:
            ap.error(f"--{name.replace('_', '-')} must be >= 1 (got {getattr(a, name)})")
    try:
        p = shear_cell_params(a.G, a.M, a.h_over_delta, a.h, a.vd, latent_factor=a.latent_factor,
                              max_melt_depth=a.max_melt_depth, bond_strength_bulk_fraction=a.bond_strength_bulk,
                              bond_strength_fraction=a.bond_strength, bond_springs=a.bond_springs,
                              broken_bond=a.broken_bond, viscous_number=a.viscous_number, eta=a.eta,
                              tau_p_over_sigma=a.tau_p_over_sigma, heat_loss_temperature=a.heat_loss_temperature,
                              heat_loss_from=a.heat_loss_from,
                              edge_contact_heat=a.edge_contact_heat, wall_contain=a.wall_contain,
                              dt_fraction=a.dt_fraction, heat_every=a.heat_every, ledger=a.ledger,
                              melt_modulus_fraction=a.melt_modulus)
    except ValueError as err:
        ap.error(str(err))
    if a.cell == "periodic":
        p.update(periodic_cell_params(a.h, a.area, p["E"], p["sigma"]))
    print(deck_variables(p, a.nsteps, a.thermo_every, a.dump_every), end="")
    print(conditions_comments(p), end="")


# --- C1-C3 and the predicted regime of the point (meltable_post.analysis.conditions owns the formulas):
# printed by the CLI as deck comments, the cell's warnings also on stderr.
def conditions_comments(p: dict, v_ratio: float | None = None) -> str:
    import sys
    c = conditions(p["G"], p["M"], p["h_over_delta"], V_RATIO_PAPER if v_ratio is None else v_ratio)
    for w in c.warnings:
        print(f"meltable_post.params: warning: {w}", file=sys.stderr)
    return "".join(f"# {line}\n" for line in describe(c))


if __name__ == "__main__":
    from ..base.cliutil import guarded
    guarded(main, prog="python -m meltable_post.drivers.params")
