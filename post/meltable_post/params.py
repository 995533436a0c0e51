"""Shear-cell parameters from dimensionless targets (docs/model.md section 8).

Reduced units: grain diameter d = 1, grain density rho = 1, normal stress
sigma = 1.  A user asks for a point of the phase diagram,

    G = sigma v_D h / (k_s dtheta_m)      (Gruntfest-like number)
    M = sigma / (rho c_p dtheta_m)        (meltability)
    h / Delta,  Delta = tau_p / K_D       (slip for a full stress drop)

and gets the deck variables: c_p = 1/(M dtheta_m), k_s = v_D h/(G dtheta_m),
K_D = tau_p / Delta with tau_p = mu_eff sigma, and a time step from the Hertz
contact time of the stiffest grains.

    python -m meltable_post.params --G 1 --M 0.5 --h-over-delta 0.1 --h 8 > params.in
"""
from __future__ import annotations

import math
import re


def shear_cell_params(G: float, M: float, h_over_delta: float, h: float = 8.0, vd: float = 0.1,
                      dtheta_m: float = 1.0, theta0: float = 0.0, E: float = 1.0e4, nu: float = 0.3,
                      e: float = 0.5, mu: float = 0.5, eta: float = 0.05, mu_eff: float = 0.4,
                      latent_factor: float = 1.0, etad: float | None = None,
                      dt_fraction: float = 0.02, max_melt_depth: float = 1.0,
                      bond_strength_fraction: float = 0.01, bond_springs: str = "off") -> dict:
    """Deck variables for one phase-diagram point (see module doc).

    latent_factor: L_m = latent_factor * c_p dtheta_m (model default 1).
    etad: dashpot (stress per velocity); default a tenth of critical damping
    of the wall on its spring would need the wall mass, so the default is
    0.1 * sqrt(K_D) (documented, small).
    dt_fraction: time step as a fraction of the Hertz collision time of two
    unit grains at impact speed 1.
    max_melt_depth: meltable shell depth as a fraction of the radius (fix
    melt/layer keyword; 1 = the whole grain, as in the paper).
    bond_strength_fraction: bond strength sigma_U as a fraction of E (the
    paper finds the runs weakly sensitive to it between 0.2 % and 2 %).
    bond_springs: "on" gives bonds their shear, bending and twisting springs
    (pair keyword bond_springs); "off" (default) keeps Eq. 3's bonded branch
    alone, broken in tension at sigma_U or by melting.
    """
    if bond_springs not in ("on", "off"):
        raise ValueError("bond_springs must be 'on' or 'off'")
    if G <= 0 or M <= 0 or h_over_delta <= 0 or h <= 0 or vd <= 0 or dtheta_m <= 0:
        raise ValueError("G, M, h/Delta, h, v_D and dtheta_m must be > 0")
    sigma = 1.0
    cp = 1.0 / (M * dtheta_m)
    ks = vd * h / (G * dtheta_m)
    delta = h / h_over_delta
    kd = mu_eff * sigma / delta
    # Hertz collision time t_c = 2.87 (m_eff^2 / (R* E*^2 v))^(1/5) for d = 1, rho = 1, v = 1
    e_star = 4.0 / 3.0 * E / (2 * (1 - nu * nu))
    m_eff = 0.5 * math.pi / 6
    t_hertz = 2.87 * (m_eff**2 / (0.25 * e_star**2 * 1.0)) ** 0.2
    return {
        "E": E, "nu": nu, "e": e, "mu": mu, "eta": eta,
        "cp": cp, "ks": ks, "theta0": theta0, "theta_m": theta0 + dtheta_m,
        "latent": latent_factor * cp * dtheta_m, "max_melt_depth": max_melt_depth,
        "sigma_u": bond_strength_fraction * E, "bond_springs": bond_springs,
        "sigma": sigma, "kd": kd, "vd": vd, "etad": 0.1 * math.sqrt(kd) if etad is None else etad,
        "dt": dt_fraction * t_hertz,
        # for information
        "t_gamma": h / vd, "Delta": delta, "G": G, "M": M, "h_over_delta": h_over_delta,
    }


def deck_variables(p: dict, nsteps: int, thermo_every: int = 1000, dump_every: int = 100000) -> str:
    keys = ["E", "nu", "e", "mu", "eta", "cp", "ks", "theta0", "theta_m", "latent", "max_melt_depth",
            "sigma_u", "sigma", "kd", "vd", "etad", "dt"]
    lines = [f"# shear cell: G = {p['G']:g}, M = {p['M']:g}, h/Delta = {p['h_over_delta']:g}, "
             f"t_gamma = {p['t_gamma']:g}, Delta = {p['Delta']:g}"]
    lines += [f"variable {k:13s} equal {p[k]!r}" for k in keys]
    lines += [f"variable bond_springs  index {p.get('bond_springs', 'off')}"]
    lines += [f"variable nsteps        equal {nsteps}", f"variable thermo_every  equal {thermo_every}",
              f"variable dump_every    equal {dump_every}"]
    return "\n".join(lines) + "\n"


def read_params(path) -> dict:
    """The numeric `variable NAME equal VALUE` lines of a parameter file
    written by deck_variables: {NAME: float(VALUE)}."""
    out = {}
    for line in open(path):
        m = re.match(r"\s*variable\s+(\w+)\s+equal\s+(\S+)", line)
        if m:
            out[m.group(1)] = float(m.group(2))
    return out


def main(argv=None):
    from .cliutil import ArgumentParser
    ap = ArgumentParser(prog="python -m meltable_post.params",
                        description="shear-cell deck variables from G, M, h/Delta (docs/model.md section 8), "
                                    "printed as LIGGGHTS variable lines, then C1-C3 as comments",
                        epilog="example: meltable params --G 1 --M 0.8 --h-over-delta 0.3 --h 6.6 > params.in")
    ap.add_argument("--G", type=float, required=True, help="Gruntfest-like number sigma v_D h/(k_s dtheta_m)")
    ap.add_argument("--M", type=float, required=True, help="meltability sigma/(rho c_p dtheta_m)")
    ap.add_argument("--h-over-delta", type=float, required=True,
                    help="gouge thickness over the slip of a full stress drop, Delta = tau_p/K_D")
    ap.add_argument("--h", type=float, default=8.0, help="gouge thickness in grain diameters (default 8)")
    ap.add_argument("--vd", type=float, default=0.1, help="driver velocity v_D (default 0.1)")
    ap.add_argument("--latent-factor", type=float, default=1.0,
                    help="L_m = factor * c_p dtheta_m (model default 1)")
    ap.add_argument("--max-melt-depth", type=float, default=1.0,
                    help="meltable shell depth, fraction of the radius (1 = whole grain)")
    ap.add_argument("--bond-strength", type=float, default=0.01,
                    help="bond strength sigma_U as a fraction of E (paper: 0.002 to 0.02)")
    ap.add_argument("--bond-springs", choices=("on", "off"), default="off",
                    help="bond shear/bending/twisting springs (pair keyword bond_springs)")
    ap.add_argument("--nsteps", type=int, default=100000, help="steps of the shear run (default 100000)")
    ap.add_argument("--thermo-every", type=int, default=1000, help="thermo interval in steps (default 1000)")
    ap.add_argument("--dump-every", type=int, default=100000, help="grain dump interval in steps (default 100000)")
    a = ap.parse_args(argv)
    for name in ("nsteps", "thermo_every", "dump_every"):
        if getattr(a, name) < 1:
            raise ValueError(f"--{name.replace('_', '-')} must be >= 1 (got {getattr(a, name)})")
    p = shear_cell_params(a.G, a.M, a.h_over_delta, a.h, a.vd, latent_factor=a.latent_factor,
                          max_melt_depth=a.max_melt_depth, bond_strength_fraction=a.bond_strength,
                          bond_springs=a.bond_springs)
    print(deck_variables(p, a.nsteps, a.thermo_every, a.dump_every), end="")
    print(conditions_comments(p), end="")


# --- C1-C3 and the predicted regime of the point (meltable_post.conditions owns the formulas):
# printed by the CLI as deck comments, the cell's warnings also on stderr.
def conditions_comments(p: dict, v_ratio: float | None = None) -> str:
    import sys
    from .conditions import V_RATIO_PAPER, conditions, describe
    c = conditions(p["G"], p["M"], p["h_over_delta"], V_RATIO_PAPER if v_ratio is None else v_ratio)
    for w in c.warnings:
        print(f"meltable_post.params: warning: {w}", file=sys.stderr)
    return "".join(f"# {line}\n" for line in describe(c))


if __name__ == "__main__":
    from .cliutil import guarded
    guarded(main, prog="python -m meltable_post.params")
