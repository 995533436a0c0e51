"""Constructed shear-cell time series (no LIGGGHTS) for the regime tests,
written as a LIGGGHTS log with the thermo headers of
examples/shear_cell/in.shear_cell.

A spring-driven stick-slip: the driver moves at v_D; during a stick the wall
is still and the drive stress K_D (x_D - x_w) rises; when it reaches
`tau_peak` the wall slips over `slip_rows` rows until the drive stress is
`tau_low`.  The grains' stress is the drive stress plus a small seeded noise.
After each slip the melt fraction jumps to `melt_peak` and relaxes toward
`melt_floor` with the time constant `t_freeze`; theta_hat jumps by
`theta_jump` and relaxes toward `theta_floor` with `t_cool`.
"""
from __future__ import annotations

import numpy as np
from meltable_post.readers.outputs import MELT_LAYER, WALL_SHEAR_SPRING

W = WALL_SHEAR_SPRING.of("wall")         # the thermo names of examples/shear_cell/in.shear_cell
H = MELT_LAYER.of("heat")

GAP = 6.6
VD = 0.1

# kind -> parameters (stress over sigma, times in the time unit, t_gamma = GAP/VD = 66)
KINDS = {
    "non_melting": dict(tau_peak=0.30, tau_low=0.25, melt_peak=0.0, melt_floor=0.0, t_freeze=20.0,
                        theta_jump=0.03, theta_floor=0.2, t_cool=300.0),
    "cyclic": dict(tau_peak=0.45, tau_low=0.2, melt_peak=0.4, melt_floor=0.0, t_freeze=20.0,
                   theta_jump=0.9, theta_floor=0.02, t_cool=60.0),
    "intermediate": dict(tau_peak=0.45, tau_low=0.2, melt_peak=0.4, melt_floor=0.0, t_freeze=20.0,
                         theta_jump=0.5, theta_floor=0.55, t_cool=60.0),
    "fully_melting": dict(tau_peak=0.45, tau_low=0.2, melt_peak=0.6, melt_floor=0.25, t_freeze=20.0,
                          theta_jump=0.5, theta_floor=0.95, t_cool=60.0),
}

HEADERS = ["Step", "Time", "t_norm", W("driver_x"), W("wall_x"), W("wall_vx"), W("tau"), W("tau_over_sigma"), W("sigma_yy"),
           W("gap"), "theta_ha", H("max_temp"), H("melt_fraction"), H("bonds"), H("bonds_formed")]


def series(kind, nrows, kd, vd=VD, row_dt=1.0, slip_rows=4, seed=1, sigma=1.0):
    """Columns by thermo header; row k is at step k (Time = k row_dt)."""
    p = KINDS[kind]
    rng = np.random.default_rng(seed)
    t = np.arange(nrows) * row_dt
    xd = vd * t
    xw = np.zeros(nrows)
    vw = np.zeros(nrows)
    melt = np.zeros(nrows)
    theta = np.zeros(nrows)
    bonds = np.zeros(nrows)
    x, slipping, target = 0.0, 0, 0.0
    m, th, b = 0.0, p["theta_floor"] if kind != "cyclic" else 0.0, 0.0
    x_prev = 0.0
    for k in range(nrows):
        if slipping:
            x += (target - x) / slipping
            slipping -= 1
        elif kd * (xd[k] - x) >= p["tau_peak"] * sigma:
            target = xd[k] - p["tau_low"] * sigma / kd
            slipping = slip_rows
            x += (target - x) / slipping
            slipping -= 1
            m = max(m, p["melt_peak"])
            th = th + p["theta_jump"]
            b = 0.0
        else:
            m = p["melt_floor"] + (m - p["melt_floor"]) * np.exp(-row_dt / p["t_freeze"])
            th = p["theta_floor"] + (th - p["theta_floor"]) * np.exp(-row_dt / p["t_cool"])
            if m < 0.01 and p["melt_peak"] > 0:
                b += 1.0
        xw[k] = x
        vw[k] = (x - x_prev) / row_dt
        x_prev = x
        melt[k] = m if m > 1e-4 else 0.0
        theta[k] = th
        bonds[k] = b
    drive = kd * (xd - xw)
    tau = drive + 0.002 * rng.standard_normal(nrows)
    return {"Step": np.arange(nrows, dtype=float), "Time": t, "t_norm": t * vd / GAP, W("driver_x"): xd,
            W("wall_x"): xw, W("wall_vx"): vw, W("tau"): tau, W("tau_over_sigma"): tau / sigma, W("sigma_yy"): np.full(nrows, sigma),
            W("gap"): np.full(nrows, GAP), "theta_ha": theta, H("max_temp"): theta + 0.1, H("melt_fraction"): melt,
            H("bonds"): bonds, H("bonds_formed"): np.cumsum(bonds > 0)}


def log_text(cols, rows=None, order=None):
    """A LIGGGHTS-like log of one run: a few commands, the thermo header, rows, Loop time."""
    order = order or list(cols)
    idx = range(len(cols["Step"])) if rows is None else rows
    out = ["LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)", "thermo 1", "Setting up run ...",
           " ".join(f"{h:>14s}" for h in order)]
    for k in idx:
        out.append(" ".join(f"{int(cols[h][k]):8d}" if h == "Step" else f"{cols[h][k]:.17g}" for h in order))
    out.append(f"Loop time of 1.0 on 1 procs for {len(idx)} steps with 100 atoms")
    return "\n".join(out) + "\n"


def params_text(kd, vd=VD, sigma=1.0):
    return (f"# constructed\nvariable kd            equal {kd!r}\nvariable vd            equal {vd!r}\n"
            f"variable sigma         equal {sigma!r}\n")
