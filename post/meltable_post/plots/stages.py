"""The four stages of one cyclic slip, drawn as the paper's Figure 4.

The paper shows a slip of its cyclic run in four stages, each as two
pictures of the grains: all grains coloured by temperature, and the grains
of welded clusters ("super-particles") coloured by their cluster's size.
Here the stages are those of one melting slip that begins welded:

    stick      halfway between the end of the previous slip and the stress
               peak: the stress rises, the clusters stand
    crushing   the dump nearest the slip's start, after the stress peak: the
               welds of the stick break (the paper's comminution stage)
    melting    the dump of the slip with the largest melt fraction
    refreezing the first dump after it with at most half that melt

The run needs grain dumps with `f_Temp` and `c_cl` (examples/shear_cell/
in.shear_cell writes them every `dump_every` steps) and its events
(meltable_post.analysis.regime).  The pictures are rendered offscreen with PyVista
(VTK), looking along z onto the shear plane (x the slip direction, y the
height).

    meltable stages RUN_DIR [--event K] [--out docs/figures/stages.png]

RUN_DIR holds log.cell (and its continuations), params.in, cell.grains and
events.csv (a sweep point's folder, or a run analysed by `meltable regime`).
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from ..base import atomic

STAGES = ("stick", "crushing", "melting", "refreezing")
WELDED_MIN = 10        # a slip begins welded: a cluster of at least this many grains at its stress peak


class StageError(ValueError):
    pass


def _nearest(steps: np.ndarray, target: float) -> int:
    return int(steps[np.argmin(np.abs(steps - target))])


def pick_event(events: list[dict], event: int | None = None) -> int:
    """Index of the slip to draw: the given event number, else the first melting slip
    that begins welded (largest cluster at its peak >= WELDED_MIN) and has a slip before it."""
    for k, ev in enumerate(events):
        if event is not None:
            if int(ev["event"]) == event:
                return k
            continue
        if k > 0 and ev["melts"] in ("True", "1") and float(ev["largest_cluster_at_peak"] or 0) >= WELDED_MIN:
            return k
    raise StageError(f"stages: no {'event ' + str(event) if event is not None else 'melting slip that begins welded'}"
                     f" among the {len(events)} events")


def stage_steps(events: list[dict], k: int, dump_steps, melt_steps, melt) -> dict:
    """The dump step of each stage (module doc) of events[k]; melt_steps/melt: the thermo
    series of the melt fraction.  Raises StageError when the dumps do not cover the slip."""
    ev, prev = events[k], events[k - 1]
    dump_steps = np.asarray(sorted(dump_steps), float)
    peak, start, end = float(ev["peak_step"]), float(ev["start_step"]), float(ev["end_step"])
    stop = float(events[k + 1]["start_step"]) if k + 1 < len(events) else np.inf
    steps = {"stick": _nearest(dump_steps[dump_steps < peak], (float(prev["end_step"]) + peak) / 2)
             if (dump_steps < peak).any() else None}
    after_peak = dump_steps[(dump_steps >= peak) & (dump_steps <= end)]
    steps["crushing"] = _nearest(after_peak, start) if after_peak.size else None
    in_slip = dump_steps[(dump_steps >= start) & (dump_steps < stop)]
    melt_at = np.interp(in_slip, melt_steps, melt) if in_slip.size else np.empty(0)
    steps["melting"] = int(in_slip[np.argmax(melt_at)]) if in_slip.size else None
    if steps["melting"] is not None:
        later = (in_slip > steps["melting"]) & (melt_at <= 0.5 * melt_at.max())
        steps["refreezing"] = int(in_slip[later][0]) if later.any() else None
    missing = [s for s in STAGES if steps.get(s) is None]
    if missing:
        raise StageError(f"stages: the dumps hold no step for {', '.join(missing)} of event {ev['event']} "
                         f"(peak {peak:.0f}, slip {start:.0f}-{end:.0f}); dump more often (dump_every)")
    return steps


def cluster_sizes(cluster_id: np.ndarray) -> np.ndarray:
    """Each grain's cluster size (1: unbonded), from the per-grain cluster ids (c_cl)."""
    ids, inverse, counts = np.unique(cluster_id, return_inverse=True, return_counts=True)
    return counts[inverse]


def load_run(run_dir: Path):
    """events, the melt series (steps, fraction), the dumps by step, and theta_0, dtheta_m of a run."""
    from ..drivers.campaign import read_events, run_logs
    from ..readers.dump import read_dump
    from ..readers.paramfile import read_params
    from ..analysis.regime import RegimeError, read_series
    run_dir = Path(run_dir)
    for name in ("events.csv", "params.in", "cell.grains"):
        if not (run_dir / name).is_file():
            raise StageError(f"stages: {run_dir / name} not found (a run folder holds log.cell, params.in, "
                             "cell.grains and events.csv)")
    try:
        series = read_series(run_logs(run_dir))
    except RegimeError as err:
        raise StageError(f"stages: {err}")
    snaps = {s.step: s for s in read_dump(run_dir / "cell.grains")}
    for s in snaps.values():
        for col in ("x", "y", "z", "radius", "f_Temp", "c_cl"):
            if col not in s:
                raise StageError(f"stages: {run_dir / 'cell.grains'} has no column {col} (in.shear_cell dumps it)")
    p = read_params(run_dir / "params.in")
    return read_events(run_dir), series, snaps, float(p["theta0"]), float(p["theta_m"]) - float(p["theta0"])


def _spheres(snap, mask):
    import pyvista as pv
    cloud = pv.PolyData(snap.cols("x", "y", "z")[mask])
    cloud["radius"] = snap["radius"][mask]
    return cloud


def _glyphs(cloud):
    import pyvista as pv
    return cloud.glyph(scale="radius", factor=1.0, orient=False, geom=pv.Sphere(radius=1.0, theta_resolution=14,
                                                                                 phi_resolution=14))


def _bar(title: str) -> dict:
    """A vertical colour bar at the right edge of its picture."""
    return {"title": title, "vertical": True, "position_x": 0.86, "position_y": 0.15, "width": 0.08,
            "height": 0.7, "title_font_size": 12, "label_font_size": 10, "fmt": "%.1f"}


def render(snaps: dict, theta0: float, dtheta_m: float, titles: dict, png: Path):
    """Two rows of STAGES pictures: grains by temperature, clustered grains by cluster size."""
    import pyvista as pv
    pv.OFF_SCREEN = True
    n = len(next(iter(snaps.values())))
    plotter = pv.Plotter(shape=(2, len(STAGES)), off_screen=True, window_size=(440 * len(STAGES), 640), border=False)
    for col, stage in enumerate(STAGES):
        snap = snaps[stage]
        plotter.subplot(0, col)
        cloud = _spheres(snap, np.ones(len(snap), bool))
        g = _glyphs(cloud)
        g["theta"] = np.repeat((snap["f_Temp"] - theta0) / dtheta_m, g.n_points // len(snap))
        plotter.add_mesh(g, scalars="theta", cmap="inferno", clim=(0.0, 1.2), show_scalar_bar=col == len(STAGES) - 1,
                         scalar_bar_args=_bar("theta_hat"))
        plotter.add_text(titles[stage], font_size=9)
        plotter.view_xy()
        plotter.enable_parallel_projection()
        plotter.camera.zoom(1.35)
        plotter.subplot(1, col)
        sizes = cluster_sizes(snap["c_cl"])
        welded = (sizes >= 2) & (snap["c_cl"] > 0)
        if welded.any():
            g = _glyphs(_spheres(snap, welded))
            g["log2 size"] = np.repeat(np.log2(sizes[welded]), g.n_points // int(welded.sum()))
            plotter.add_mesh(g, scalars="log2 size", cmap="viridis", clim=(1.0, np.log2(n)),
                             show_scalar_bar=col == len(STAGES) - 1,
                             scalar_bar_args=_bar("log2 size"))
        outline = _glyphs(_spheres(snap, ~welded))
        plotter.add_mesh(outline, color=[0.85, 0.85, 0.85], opacity=0.15)
        plotter.add_text(f"clusters: {int(welded.sum())} grains, largest {int(sizes[welded].max()) if welded.any() else 0}",
                         font_size=8)
        plotter.view_xy()
        plotter.enable_parallel_projection()
        plotter.camera.zoom(1.35)
    png = Path(png)
    png.parent.mkdir(parents=True, exist_ok=True)
    with atomic.replacing(png, png.stem + ".tmp.png") as tmp:      # the suffix gives the format
        try:
            plotter.screenshot(str(tmp))
        finally:
            plotter.close()


def main(argv=None):
    from ..base.cliutil import ArgumentParser
    ap = ArgumentParser(prog="python -m meltable_post.plots.stages",
                        description="the four stages of one cyclic slip (the paper's Fig. 4), rendered offscreen")
    ap.add_argument("run_dir", help="a run folder: log.cell, params.in, cell.grains (with c_cl), events.csv")
    ap.add_argument("--event", type=int, help="the slip (events.csv's event; default: the first melting slip "
                                              f"that begins welded, a cluster of at least {WELDED_MIN} grains)")
    ap.add_argument("--out", default="stages.png", help="the figure (default %(default)s)")
    a = ap.parse_args(argv)
    try:
        events, series, snaps, theta0, dtheta_m = load_run(Path(a.run_dir))
        k = pick_event(events, a.event)
        steps = stage_steps(events, k, list(snaps), series["step"], series["melt_fraction"])
    except StageError as err:
        sys.exit(f"error: {err}")
    try:
        import pyvista  # noqa: F401
    except ImportError:
        sys.exit("error: stages: needs PyVista (pip install pyvista; scripts/setup.sh installs it with the tests)")
    ev = events[k]
    titles = {s: f"{s}: step {steps[s]}, melt {np.interp(steps[s], series['step'], series['melt_fraction']):.2f}"
              for s in STAGES}
    render({s: snaps[steps[s]] for s in STAGES}, theta0, dtheta_m, titles, Path(a.out))
    print(f"event {ev['event']}: " + ", ".join(f"{s} at step {steps[s]}" for s in STAGES) + f"; wrote {a.out}")


if __name__ == "__main__":
    main()
