"""From a real fault (the quantities of the paper's Table 1) to the phase
diagram: G, M, h/Delta, the conditions C1-C3, the predicted regime, and a
simulated recurrence interval in t_gamma converted to years (model section 8).

    t_gamma = h / v_D                       shear time
    t_c     = rho c_p h^2 / k_s             cooling time
    t_m     = c_p dtheta_m h / (g H v_D)    melting time, dtheta_m = theta_m - theta_0
    G = t_c / t_m = rho g H v_D h / (k_s dtheta_m)
    M = t_gamma / t_m = g H / (c_p dtheta_m)
    Delta = tau_p / K_D,  tau_p ~ sigma_yy = rho g H unless given,
    K_D given, or K_D = mu / H from the rock's shear modulus mu (model section 7)
    t_stick = tau_p / (K_D v_D)

The paper's example: v_D = 10 cm/yr and h = 1 cm give t_gamma = 0.1 yr, so a
simulated interval of about 100 t_gamma is about 10 years.  C2 takes v*/v_D
(--v-ratio, default the paper's 10) or v* itself (--v-star): at plate speeds
G is small (about 4e-6 for the example), so C2 decides whether such a fault
can melt; a seismic v* ~ 1 m/s gives v*/v_D ~ 3e8.

Quantities take a unit (SI when none): lengths m, cm, mm, km; velocities
m/s, cm/yr, mm/yr, m/yr; stresses Pa, kPa, MPa, GPa; stiffness Pa/m, MPa/m,
GPa/m.  A year is the Julian year (365.25 days).

    python -m meltable_post.analysis.field --H 7km --theta0 210 --theta-m 1000 --rho 2700 --cp 1000 \\
        --ks 1.89 --h 1cm --vd 10cm/yr --kd 1e8Pa/m --tau-p 1e8Pa --recurrence-t-gamma 100
"""
from __future__ import annotations

import argparse
import json
import re
import sys
from dataclasses import asdict, dataclass
from pathlib import Path

from .conditions import V_RATIO_PAPER, conditions, describe
from ..base.cliutil import ArgumentParser

G_ACCEL = 9.8                      # m/s^2, the paper's value (section 2)
YEAR = 365.25 * 86400.0            # s, Julian year
RECURRENCE_T_GAMMA_PAPER = 100.0   # the paper's simulated interval between slips (section 4.2)

UNITS = {
    "length": {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "km": 1e3},
    "velocity": {"m/s": 1.0, "cm/yr": 1e-2 / YEAR, "mm/yr": 1e-3 / YEAR, "m/yr": 1.0 / YEAR},
    "stress": {"Pa": 1.0, "kPa": 1e3, "MPa": 1e6, "GPa": 1e9},
    "stiffness": {"Pa/m": 1.0, "MPa/m": 1e6, "GPa/m": 1e9},
}


def quantity(text: str, kind: str) -> float:
    """'10cm/yr' -> m/s; a bare number is SI."""
    m = re.fullmatch(r"\s*([-+0-9.eE]+)\s*([A-Za-z/]*)\s*", str(text))
    if not m:
        raise ValueError(f"'{text}' is not a number with an optional unit")
    value, unit = float(m.group(1)), m.group(2)
    if not unit:
        return value
    if unit not in UNITS[kind]:
        raise ValueError(f"unit '{unit}' is not a {kind} unit (allowed: {', '.join(UNITS[kind])})")
    return value * UNITS[kind][unit]


@dataclass
class Fault:
    H: float            # depth (m)
    theta0: float       # ambient temperature (C or K)
    theta_m: float      # melting temperature (same unit)
    rho: float          # density (kg/m^3)
    cp: float           # heat capacity (J/(kg K))
    ks: float           # thermal conductivity (W/(m K))
    h: float            # fault core (gouge) thickness (m)
    vd: float           # drive velocity (m/s)
    kd: float | None = None             # effective shear stiffness (Pa/m)
    shear_modulus: float | None = None  # rock's shear modulus (Pa): K_D = mu/H when kd is None
    tau_p: float | None = None          # peak shear stress (Pa); default rho g H
    g: float = G_ACCEL


def field_point(f: Fault, v_ratio: float = V_RATIO_PAPER,
                recurrence_t_gamma: float = RECURRENCE_T_GAMMA_PAPER) -> dict:
    """Time scales, G, M, h/Delta, C1-C3 and the recurrence in years (module doc)."""
    for name in ("H", "rho", "cp", "ks", "h", "vd", "g"):
        if not getattr(f, name) > 0:
            raise ValueError(f"field: {name} must be > 0 (got {getattr(f, name)!r})")
    dtheta = f.theta_m - f.theta0
    if not dtheta > 0:
        raise ValueError(f"field: theta_m must exceed theta0 (got {f.theta_m!r} <= {f.theta0!r})")
    if f.kd is None and f.shear_modulus is None:
        raise ValueError("field: give K_D or the rock's shear modulus")
    if f.kd is not None and f.shear_modulus is not None:
        raise ValueError("field: give K_D or the rock's shear modulus, not both")
    kd = f.kd if f.kd is not None else f.shear_modulus / f.H          # model section 7: K_D = G/H
    sigma = f.rho * f.g * f.H
    tau_p = f.tau_p if f.tau_p is not None else sigma
    if not (kd > 0 and tau_p > 0):
        raise ValueError("field: K_D and tau_p must be > 0")
    t_gamma = f.h / f.vd
    t_c = f.rho * f.cp * f.h ** 2 / f.ks
    t_m = f.cp * dtheta * f.h / (f.g * f.H * f.vd)
    delta = tau_p / kd
    t_stick = tau_p / (kd * f.vd)
    G, M, r = t_c / t_m, t_gamma / t_m, f.h / delta
    c = conditions(G, M, r, v_ratio, cell=False)
    return {
        "inputs": asdict(f), "sigma_yy": sigma, "tau_p": tau_p, "kd": kd, "dtheta_m": dtheta,
        "t_gamma_s": t_gamma, "t_c_s": t_c, "t_m_s": t_m, "t_stick_s": t_stick,
        "t_gamma_years": t_gamma / YEAR, "t_stick_years": t_stick / YEAR,
        "G": G, "M": M, "Delta": delta, "h_over_delta": r,
        "conditions": c.as_dict(), "predicted_regime": c.predicted,
        "recurrence_t_gamma": recurrence_t_gamma,
        "recurrence_years": recurrence_t_gamma * t_gamma / YEAR,
    }


def main(argv=None):
    ap = ArgumentParser(
        prog="python -m meltable_post.analysis.field", formatter_class=argparse.RawDescriptionHelpFormatter,
        description="G, M, h/Delta, C1-C3, the predicted regime and the recurrence in years of a real fault",
        epilog="example (the paper's 10-year interval):\n  python -m meltable_post.analysis.field --H 7km --theta0 210 "
               "--theta-m 1000 --rho 2700 --cp 1000 --ks 1.89 \\\n    --h 1cm --vd 10cm/yr --kd 1e8Pa/m "
               "--tau-p 1e8Pa --recurrence-t-gamma 100")
    ap.add_argument("--H", required=True, help="depth (length, e.g. 7km)")
    ap.add_argument("--theta0", type=float, required=True, help="ambient temperature (C)")
    ap.add_argument("--theta-m", type=float, required=True, help="melting temperature (C)")
    ap.add_argument("--rho", type=float, required=True, help="density (kg/m^3)")
    ap.add_argument("--cp", type=float, required=True, help="heat capacity (J/(kg K))")
    ap.add_argument("--ks", type=float, required=True, help="thermal conductivity (W/(m K))")
    ap.add_argument("--h", required=True, help="fault core thickness (length, e.g. 1cm)")
    ap.add_argument("--vd", required=True, help="drive velocity (e.g. 10cm/yr)")
    stiff = ap.add_mutually_exclusive_group(required=True)
    stiff.add_argument("--kd", help="effective shear stiffness K_D (e.g. 1e8Pa/m)")
    stiff.add_argument("--shear-modulus", help="rock's shear modulus mu (e.g. 30GPa): K_D = mu/H")
    ap.add_argument("--tau-p", help="peak shear stress (e.g. 100MPa; default rho g H)")
    ap.add_argument("--g", type=float, default=G_ACCEL, help="gravity (default %(default)g m/s^2)")
    vs = ap.add_mutually_exclusive_group()
    vs.add_argument("--v-ratio", type=float, default=V_RATIO_PAPER,
                    help="v*/v_D for C2 (default %(default)g, the paper's value in section 5)")
    vs.add_argument("--v-star", help="slip velocity v* (e.g. 1m/s): v*/v_D = v*/v_D for C2")
    rec = ap.add_mutually_exclusive_group()
    rec.add_argument("--recurrence-t-gamma", type=float, default=RECURRENCE_T_GAMMA_PAPER,
                     help="simulated interval between slips in t_gamma (default %(default)g, the paper's)")
    rec.add_argument("--summary", help="take the interval from a run's summary.json (recurrence_t_gamma)")
    ap.add_argument("--json", action="store_true", help="print the result as JSON")
    a = ap.parse_args(argv)
    try:
        n_gamma = a.recurrence_t_gamma
        if a.summary:
            try:
                n_gamma = json.loads(Path(a.summary).read_text())["recurrence_t_gamma"]
            except (OSError, ValueError, KeyError) as err:
                raise ValueError(f"field: --summary {a.summary}: no readable recurrence_t_gamma ({err})")
            if n_gamma is None:
                raise ValueError(f"field: --summary {a.summary}: the run has no recurrence (fewer than 2 slips)")
        f = Fault(H=quantity(a.H, "length"), theta0=a.theta0, theta_m=a.theta_m, rho=a.rho, cp=a.cp, ks=a.ks,
                  h=quantity(a.h, "length"), vd=quantity(a.vd, "velocity"),
                  kd=quantity(a.kd, "stiffness") if a.kd else None,
                  shear_modulus=quantity(a.shear_modulus, "stress") if a.shear_modulus else None,
                  tau_p=quantity(a.tau_p, "stress") if a.tau_p else None, g=a.g)
        v_ratio = quantity(a.v_star, "velocity") / f.vd if a.v_star else a.v_ratio
        r = field_point(f, v_ratio, n_gamma)
    except ValueError as err:
        sys.exit(f"error: {err}")
    if a.json:
        print(json.dumps(r, indent=1))
        return
    print(f"t_gamma = {r['t_gamma_s']:.4g} s ({r['t_gamma_years']:.4g} yr), t_c = {r['t_c_s']:.4g} s, "
          f"t_m = {r['t_m_s']:.4g} s, t_stick = {r['t_stick_s']:.4g} s ({r['t_stick_years']:.4g} yr)")
    print(f"G = {r['G']:.4g}, M = {r['M']:.4g}, h/Delta = {r['h_over_delta']:.4g} "
          f"(Delta = {r['Delta']:.4g} m, K_D = {r['kd']:.4g} Pa/m, tau_p = {r['tau_p']:.4g} Pa)")
    from .conditions import Conditions
    print("\n".join(describe(Conditions(**{k: v for k, v in r["conditions"].items() if k != "line_distance"}))))
    print(f"recurrence {r['recurrence_t_gamma']:g} t_gamma = {r['recurrence_years']:.4g} years")


if __name__ == "__main__":
    main()
