"""Plot a shear-cell run: tau/sigma and (theta_mean - theta_0)/dtheta_m
against t/t_gamma (t_gamma = h0/v_D, h0 the initial gap), with the melt
fraction, from the thermo of
examples/shear_cell/in.shear_cell; slip events marked.

    python -m meltable_post.plot_cell log.cell params.in out.png
"""
from __future__ import annotations

import argparse

import numpy as np

from .events import find_events
from .logfile import read_thermo
from .outputs import MELT_LAYER, WALL_SHEAR_SPRING
from .params import read_params

# the fixes of examples/shear_cell/in.shear_cell
HEAT, WALL = MELT_LAYER.of("heat"), WALL_SHEAR_SPRING.of("wall")


def series(log):
    """The thermo of the shear-cell runs of a log (the blocks with the wall's
    outputs), joined: column name -> array."""
    blocks = [b for b in read_thermo(log) if WALL("tau_over_sigma") in b]
    return {k: np.concatenate([b[k] for b in blocks]) for k in blocks[0]}


def slip_events(s, p):
    """find_events over a shear-cell series `s` with the parameters `p` of
    its params.in: (events, granular noise)."""
    return find_events(s["Time"], s[WALL("driver_x")], s[WALL("wall_x")], s[WALL("wall_vx")],
                       s[WALL("tau")], p["kd"], p["vd"])


def main(argv=None):
    ap = argparse.ArgumentParser(description="plot a shear-cell run")
    ap.add_argument("log")
    ap.add_argument("params")
    ap.add_argument("png")
    a = ap.parse_args(argv)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    p = read_params(a.params)
    s = series(a.log)
    events, noise = slip_events(s, p)
    # t_gamma = h0 / v_D with h0 the gap at the start (the gap shrinks as melt compacts the gouge)
    t = s["Time"] * p["vd"] / s[WALL("gap")][0]
    fig, ax = plt.subplots(3, 1, sharex=True, figsize=(8, 7))
    ax[0].plot(t, s[WALL("tau_over_sigma")], lw=0.5, color="0.6", label="grains on wall")
    ax[0].plot(t, p["kd"] * (s[WALL("driver_x")] - s[WALL("wall_x")]) / p["sigma"], lw=1.2, label="spring")
    for ev in events:
        ax[0].axvspan(t[ev.start], t[ev.end], color="tab:red", alpha=0.25)
    ax[0].set_ylabel(r"$\tau/\sigma_{yy}$")
    ax[0].legend(loc="lower right", fontsize=8)
    ax[1].plot(t, s["theta_ha"], lw=1)
    ax[1].axhline(1.0, ls="--", color="k", lw=0.6)
    ax[1].set_ylabel(r"$(\theta-\theta_0)/\Delta\theta_m$")
    ax[2].plot(t, s[HEAT("melt_fraction")], lw=1, label="melt fraction")
    ax[2].set_ylabel("melt volume fraction")
    ax[2].set_xlabel(r"$t/t_\gamma$")
    fig.suptitle(f"{len(events)} slip events (stress drop > 3 x granular noise {noise:.3g})", fontsize=10)
    fig.tight_layout()
    fig.savefig(a.png, dpi=110)
    print(f"{len(events)} slip events; granular noise {noise:.4g}; plot {a.png}")


if __name__ == "__main__":
    main()
