"""Resumable sweeps of the fault shear cell over the (G, M) phase diagram
(model section 8), on a laptop or on a cluster.

    python -m meltable_post.sweep run --G 0.1 1 10 --M 0.05 0.3 0.8 [--h-over-delta 0.1]
        [--size quick|paper] [--cell periodic|walls] [--np N] [--jobs J] --out DIR [--slurm]
    python -m meltable_post.sweep collect DIR
    python -m meltable_post.sweep status DIR
    python -m meltable_post.sweep point DIR/POINT      (one point; what a --slurm task runs)

`run` makes one folder per point, DIR/G<g>_M<m>_r<h/Delta>/, holding
params.json (the point, its deck variables, C1-C3), params.in (the deck
variables, from meltable_post.drivers.params), in.cell (examples/shear_cell/in.shear_cell
with its final run split into chunks that each end with a restart file),
the logs and, when the run has
ended, events.csv and summary.json (meltable_post.analysis.regime).  A point with a
summary.json is skipped.  A point without one (killed half way) continues
from its newest restart file cell.restart.<step>: in.resume reads it
(read_restart, `newton off` again, reset_timestep to the restart's step so
that `time` goes on) and runs the same deck body `upto` the same final step,
logging to log.resume<k>; only restart files that the logs reach are used
(the deck gets `thermo_modify flush yes`); a restart file that cannot be
read is renamed *.bad and the next older one is tried.  A run that stops on
a LIGGGHTS ERROR (for example a collapsed gap) is not retried: its summary
holds status "error", the ERROR line and the classification of what ran.

`--cell periodic` (the default) runs the paper's fully periodic cell
(fix shear/periodic/spring); its packing is prepared once per size in
DIR/packing_periodic_<size>/ (meltable_post.drivers.packing.periodic_cell, then
examples/shear_cell/in.prepare_periodic), as examples/quick/run.sh does
(size quick: 495 grains, h ~ 6.6; paper: 7,371 grains), and the
points' h is the prepared packing's.  `--cell walls` runs the walled cell,
its packing in DIR/packing_<size>/ (meltable_post.drivers.packing.shear_cell, then
examples/stock_shear/in.prepare; quick: 604 grains, h ~ 6.6; paper: about
5,000 grains, h ~ 10, as examples/regimes/run.sh).

`--jobs J` runs J points side by side (each on --np ranks); one progress
line is printed per point.  `--slurm` writes DIR/sweep.slurm, a job array
with one unfinished point per task (`srun` launches LIGGGHTS inside), and
submits nothing.  `collect` writes DIR/points.csv, DIR/points.h5,
DIR/phase_diagram.png (points by observed regime over the C1-C3 lines of each
h/Delta, one-order bands; the paper's Fig. 3a) and DIR/typical_runs.png
(tau/sigma and theta_hat against t/t_gamma, one run per observed regime; Fig. 3b).

`--replicas N` runs each point N times, replica k with the time step
changed by one part in a million times replica_offset(k) (0, +1, -1,
+2, -2, ...: replica 0 is the point itself, in its usual folder; replica k
> 0 in DIR/G<g>_M<m>_r<h/Delta>_rep<k>/).  The runs are chaotic: such a
change gives other slips from the first one on (bench/records/2026-12-17-phase-diagram-walls.md).
`collect` then also writes DIR/points_by_majority.csv, one row per point:
the regimes of its replicas and the majority (more than half of them; else
"split"), which phase_diagram.png then shows, with the count of agreeing
replicas beside each point.

Model options go to meltable_post.drivers.params.shear_cell_params with
`--set NAME=VALUE` (e.g. --set bond_springs=on --set max_melt_depth=0.9);
single deck variables can be overridden after it with `--var NAME=VALUE`.
The executable is --lmp (default $MELTABLE_LMP, else build/lmp_meltable) and
the launcher --mpirun (a template with {np}; default $MELTABLE_MPIRUN, else
"mpirun -np {np}"; "none" runs the executable directly).
"""
from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from .analysis.conditions import V_RATIO_PAPER
from .analysis.regime import RegimeError
from .base.cliutil import ArgumentParser
from .base.launch import default_lmp, executable_path
from .drivers.campaign import publish
from .drivers.sweep_plan import (CELL_SIZES, DECK, SIZES, SweepError, cell_geometry, estimate, make_point,
                                 option_pairs, sweep_points)
from .drivers.sweep_points import (prepare_packing, reanalyse, run_point, run_points, slurm_script,
                                   status_lines)
from .drivers.sweep_tables import (agreement_lines, by_majority, has_replicas, table, write_majority_table,
                                   write_ratio_tables, write_table)
from .plots.phase_diagram import plot_phase_diagram, plot_typical_runs


def _exe_args(p):
    p.add_argument("--lmp", default=default_lmp(),
                   help="LIGGGHTS executable (default $MELTABLE_LMP, else build/lmp_meltable)")
    p.add_argument("--mpirun", default=os.environ.get("MELTABLE_MPIRUN") or "mpirun -np {np}",
                   help="launcher template, {np} = ranks ('none': run the executable directly)")
    p.add_argument("--np", type=int, default=1, help="MPI ranks per point (default 1)")
    p.add_argument("--progress-every", type=float, default=60.0, metavar="SECONDS",
                   help="a progress line per running point (step, t/t_gamma, tau/sigma, melt fraction, ETA) "
                        "every this many seconds (default 60; 0: none)")


def _run_args(r):
    """The options of 'sweep run'."""
    r.add_argument("--G", type=float, nargs="+", help="Gruntfest-like numbers (model section 8)")
    r.add_argument("--M", type=float, nargs="+", help="meltabilities")
    r.add_argument("--points", help="CSV file of points instead of the grid of --G, --M and --h-over-delta: "
                                    "columns G, M, h_over_delta, optionally length_t_gamma (the run's length)")
    r.add_argument("--h-over-delta", type=float, nargs="+", default=[0.1], help="default %(default)s")
    r.add_argument("--size", choices=sorted(SIZES), default="quick",
                   help="quick: the 495-grain periodic packing (604 with walls); paper: 7,371 "
                        "periodic (5,000 with walls)")
    r.add_argument("--cell", choices=sorted(CELL_SIZES), default="periodic",
                   help="the paper's periodic cell (default) or the walled one")
    r.add_argument("--jobs", type=int, default=1, help="points run side by side (default 1)")
    r.add_argument("--out", required=True, help="sweep folder")
    r.add_argument("--nsteps", type=int, help="steps per point (default: five sticks of (Delta/h) t_gamma, "
                                              "at least 1.5M for quick, 3M for paper)")
    r.add_argument("--thermo-every", type=int, default=1000)
    r.add_argument("--dump-every", type=int, help="grain dump interval (default: the first and the final state only)")
    r.add_argument("--restart-every", type=int, help="restart interval (default about nsteps/20)")
    r.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="keyword of meltable_post.drivers.params.shear_cell_params (the model options)")
    r.add_argument("--var", action="append", default=[], metavar="NAME=VALUE",
                   help="override one deck variable after the parameter helper")
    r.add_argument("--v-ratio", type=float, default=V_RATIO_PAPER, help="v*/v_D for the predicted C2")
    r.add_argument("--replicas", type=int, default=1,
                   help="runs per point, the time step of replica k changed by 1e-6 times 0, +1, -1, +2, ... "
                        "(default 1)")
    r.add_argument("--prepared", help="use this prepared packing (data file) instead of preparing one")
    r.add_argument("--packing-seed", type=int, help="prepare the packing with this seed instead of the size's "
                                                    "(its points are folders ..._seed<N>: replicas on other packings)")
    r.add_argument("--deck", default=str(DECK), help="shear-cell deck (default examples/shear_cell/in.shear_cell)")
    r.add_argument("--slurm", action="store_true", help="write DIR/sweep.slurm (job array) and submit nothing")
    r.add_argument("--estimate", action="store_true",
                   help="print the predicted core-hours of each point and of the sweep, and run nothing")
    r.add_argument("--slurm-time", default="24:00:00", help="time limit per task (default %(default)s)")
    r.add_argument("--slurm-option", action="append", default=[], metavar="OPT",
                   help="extra #SBATCH option, e.g. --slurm-option=--partition=compute")
    _exe_args(r)


def build_parser() -> argparse.ArgumentParser:
    ap = ArgumentParser(prog="python -m meltable_post.sweep", formatter_class=argparse.RawDescriptionHelpFormatter,
                                 description="resumable shear-cell sweeps over the (G, M) phase diagram",
                                 epilog="example: python -m meltable_post.sweep run --G 0.1 1 10 --M 0.05 0.3 0.8 "
                                        "--h-over-delta 0.1 --jobs 2 --out sweep\n"
                                        "         python -m meltable_post.sweep collect sweep")
    sub = ap.add_subparsers(dest="cmd", required=True)
    _run_args(sub.add_parser("run", help="run (or continue) the points of a sweep"))
    pt = sub.add_parser("point", help="run (or continue) one point folder (a --slurm task)")
    pt.add_argument("point_dir")
    _exe_args(pt)
    c = sub.add_parser("collect", help="table, phase_diagram.png and typical_runs.png of a sweep")
    c.add_argument("dir")
    c.add_argument("--v-ratio", type=float, default=V_RATIO_PAPER, help="v*/v_D for the C2 line")
    c.add_argument("--tables", help="folder for phase_diagram_h<h/Delta>.csv, one table per h/Delta "
                                    "(default: the sweep folder)")
    c.add_argument("--figures", help="folder for phase_diagram.png and typical_runs.png (default: the sweep folder)")
    c.add_argument("--reanalyse", action="store_true",
                   help="classify every finished point again from its logs first (rewrites its summary.json)")
    pb = sub.add_parser("publish", help="copy the finished points' small results (summary, events, series) "
                                        "to a folder that collect can read alone")
    pb.add_argument("dir")
    pb.add_argument("dest")
    st = sub.add_parser("status", help="where each point of a sweep stands")
    st.add_argument("dir")
    return ap


def cmd_collect(a):
    d = Path(a.dir)
    if a.reanalyse:
        print(f"reanalysed {reanalyse(d)} points")
    rows = table(d)
    if not rows:
        raise SweepError(f"sweep collect: no */summary.json in {d}")
    write_table(rows, d)
    write_ratio_tables(rows, Path(a.tables) if a.tables else d)
    figures = Path(a.figures) if a.figures else d
    figures.mkdir(parents=True, exist_ok=True)
    plot_phase_diagram(rows, figures / "phase_diagram.png", a.v_ratio)
    plot_typical_runs(rows, d, figures / "typical_runs.png")
    ok = sum(1 for r in rows if r["agrees"])
    print(f"{len(rows)} runs, {ok} as predicted; wrote {d}/points.csv, points.h5, {figures}/phase_diagram.png, "
          "typical_runs.png")
    print("\n".join(agreement_lines(rows)))
    for r in rows:
        if r["regime"] == "undetermined":
            print(f"{r['point']}: undetermined: {r['reasons']}")
    if has_replicas(rows):
        majority = by_majority(rows)
        write_majority_table(majority, d)
        ok = sum(1 for r in majority if r["agrees"])
        split = sum(1 for r in majority if r["majority"] == "split")
        print(f"{len(majority)} points by majority of their replicas, {ok} as predicted, {split} split; "
              f"wrote {d}/points_by_majority.csv")


def check_run_args(a):
    """Refuse bad 'sweep run' options before anything is written."""
    if a.jobs < 1:
        raise SweepError(f"sweep run: --jobs must be >= 1 (got {a.jobs})")
    if not 1 <= a.replicas <= 1000:
        raise SweepError(f"sweep run: --replicas must be 1 to 1000 (got {a.replicas})")
    if a.nsteps is not None and a.nsteps < 1:
        raise SweepError("sweep run: --nsteps must be >= 1")
    if not Path(a.deck).is_file():
        raise SweepError(f"sweep run: --deck {a.deck}: no such file")
    if a.prepared and a.packing_seed is not None:
        raise SweepError("sweep run: --prepared and --packing-seed: give one (a packing, or the seed of one to prepare)")
    if a.prepared and not Path(a.prepared).is_file():
        raise SweepError(f"sweep run: --prepared {a.prepared}: no such file")
    if not (a.slurm or a.estimate) and not (Path(a.lmp).is_file() or shutil_which(a.lmp)):
        raise SweepError(f"sweep run: --lmp {a.lmp}: executable not found (build first, or set MELTABLE_LMP)")


def make_points(a, cfg) -> tuple[Path, list[Path]]:
    """The sweep folder and its point folders (made where missing), the packing prepared first."""
    overrides, variables = option_pairs(a.set, "--set"), option_pairs(a.var, "--var")
    plan = sweep_points(a)
    out = Path(a.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    # the periodic cell's parameters need its prepared packing's height: prepared first
    prepared = Path(a.prepared) if a.prepared else (prepare_packing(out, a.size, cfg, a.cell, a.packing_seed)
                                                    if a.cell == "periodic" else None)
    geometry = cell_geometry(a.cell, a.size, prepared)
    return out, [make_point(out, G, M, hd, a, overrides, variables, k, geometry, length)
                 for hd, G, M, length in plan for k in range(a.replicas)]


def cmd_run(a, cfg):
    check_run_args(a)
    if a.estimate:
        print("\n".join(estimate(a)))
        return
    out, points = make_points(a, cfg)
    todo = [p for p in points if not (p / "summary.json").exists()]
    if a.slurm:
        if not todo:
            print(f"all {len(points)} points have a summary.json; no script written")
            return
        script = out / "sweep.slurm"
        script.write_text(slurm_script(out, [p.name for p in todo], cfg, a))
        print(f"wrote {script}: {len(todo)} tasks of {a.np} ranks (submit with: sbatch {script})")
        return
    print(f"sweep {out}: {len(points)} points, {len(points) - len(todo)} done, {len(todo)} to run "
          f"({a.jobs} side by side, {a.np} ranks each)", flush=True)
    if todo and not a.prepared:
        cells = {(s["size"], s.get("cell", "walls"), s.get("packing_seed"))
                 for s in (json.loads((p / 'params.json').read_text())["settings"] for p in todo)}
        for size, cell, seed in cells:
            prepare_packing(out, size, cfg, cell, seed)
    failures = run_points(points, cfg, a.jobs)
    if failures:
        sys.exit(f"error: {len(failures)} point(s) did not finish: {', '.join(failures)}")


def dispatch(a):
    if a.cmd == "collect":
        return cmd_collect(a)
    if a.cmd == "publish":
        names = publish(Path(a.dir), Path(a.dest))
        print(f"published {len(names)} points to {a.dest}" + (": " + " ".join(names) if names else ""))
        return
    if a.cmd == "status":
        print("\n".join(status_lines(Path(a.dir))) or "no points")
        return
    if a.np < 1:
        raise SweepError(f"sweep {a.cmd}: --np must be >= 1 (got {a.np})")
    cfg = {"lmp": executable_path(a.lmp), "mpirun": a.mpirun, "np": a.np, "progress_every": a.progress_every}
    if a.cmd == "point":
        res = run_point(Path(a.point_dir), cfg)
        print(f"{Path(a.point_dir).name}: {res['line']}", flush=True)
        sys.exit(0 if res["status"] in ("done", "skipped") else 1)
    cmd_run(a, cfg)


def main(argv=None):
    a = build_parser().parse_args(argv)
    try:
        dispatch(a)
    except (SweepError, RegimeError, OSError, ValueError) as err:
        sys.exit(f"error: {err}")
    except KeyboardInterrupt:
        sys.exit("interrupted: run the same command again to continue")


def shutil_which(name):
    import shutil
    return shutil.which(name)


if __name__ == "__main__":
    main()
