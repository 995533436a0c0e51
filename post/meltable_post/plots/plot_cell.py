"""Plot a shear-cell run: tau/sigma and (theta_mean - theta_0)/dtheta_m
against t/t_gamma (t_gamma = h0/v_D, h0 the initial gap), with the melt
fraction, from the thermo of
examples/shear_cell/in.shear_cell; slip events marked.

    python -m meltable_post.plots.plot_cell log.cell [log.resume1 ...] [--params params.in] [--out out.png]
    meltable plot log.cell --out out.png
"""
from __future__ import annotations

from pathlib import Path

from ..analysis.events import find_events
from ..readers.paramfile import read_params
from ..readers.series import HEAT, WALL, series


def slip_events(s, p):
    """find_events over a shear-cell series `s` with the parameters `p` of
    its params.in: (events, granular noise)."""
    return find_events(s["Time"], s[WALL("driver_x")], s[WALL("wall_x")], s[WALL("wall_vx")],
                       s[WALL("tau")], p["kd"], p["vd"])


def main(argv=None):
    from ..base.cliutil import ArgumentParser
    ap = ArgumentParser(prog="python -m meltable_post.plots.plot_cell",
                        description="plot a shear-cell run (examples/shear_cell/in.shear_cell): tau/sigma, "
                                    "theta_hat and the melt fraction against t/t_gamma, slip events marked",
                        epilog="example: meltable plot out/log.cell --out out/cell.png\n"
                               "(other thermo columns: python -m meltable_post.plots.plot_thermo)")
    ap.add_argument("logs", nargs="+", metavar="LOG",
                    help="LIGGGHTS log(s) of one run, in order (a run and its continuations)")
    ap.add_argument("--params", help="deck variables file (kd, vd, sigma); default: params.in beside the first log")
    ap.add_argument("--out", metavar="PNG", help="picture to write; default: the first log's path + .png")
    a = ap.parse_args(argv)
    # the form before the options existed: plot_cell LOG PARAMS PNG
    if a.params is None and a.out is None and len(a.logs) == 3 and a.logs[2].endswith(".png"):
        a.logs, a.params, a.out = [a.logs[0]], a.logs[1], a.logs[2]
    params = a.params or str(Path(a.logs[0]).parent / "params.in")
    out = a.out or a.logs[0] + ".png"
    for f in a.logs + [params]:
        if not Path(f).is_file():
            raise FileNotFoundError(f"no such file: {f}" + (" (--params)" if f == params else ""))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    p = read_params(params)
    for k in ("kd", "vd", "sigma"):
        if k not in p:
            raise ValueError(f"{params} lacks 'variable {k} equal ...' (--params)")
    s = series(a.logs)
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
    fig.savefig(out, dpi=110)
    print(f"{len(events)} slip events; granular noise {noise:.4g}; plot {out}")


if __name__ == "__main__":
    from ..base.cliutil import guarded
    guarded(main, prog="python -m meltable_post.plots.plot_cell")
