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
import fcntl
import itertools
import json
import os
import re
import shlex
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from .base import atomic
from .drivers import params as params_mod
from .analysis.conditions import REGIMES, V_RATIO_PAPER, conditions, lines
from .base.launch import POST, REPO, default_lmp, launcher, mpi_env
from .drivers.run import Progress, periodic_prepare_variables, watch
from .analysis.regime import RegimeError, Thresholds, analyse_logs, read_series, write_outputs
from .base.cliutil import ArgumentParser
from .drivers.campaign import cycle_times, point_series, publish, read_events, run_logs
from .analysis.cost import estimate_lines, point_core_seconds
from .readers.logfile import loop_core_seconds

DECK = REPO / "examples" / "shear_cell" / "in.shear_cell"
PREPARE_DECK = REPO / "examples" / "stock_shear" / "in.prepare"

# Packings: geometry for meltable_post.drivers.packing.shear_cell, preparation steps
# for in.prepare, the gap h used to set the deck variables, default length.
SIZES = {
    "quick": {"packing": {"seed": 3}, "prepare": {}, "h": 6.6, "nsteps": 1_500_000},       # examples/quick
    "paper": {"packing": {"nx": 24, "nz": 12, "layers": 21, "seed": 11},                    # examples/regimes
              "prepare": {"ncompress": 30000, "nrelax": 15000}, "h": 10.0, "nsteps": 3_000_000},
}
# The periodic cell's packings (meltable_post.drivers.packing.periodic_cell, then
# examples/shear_cell/in.prepare_periodic); h is the prepared packing's.
PERIODIC_SIZES = {
    "quick": {"packing": {"seed": 3}, "prepare": {}, "nsteps": 1_500_000},                    # examples/quick
    "paper": {"packing": {"lx": 24.0, "lz": 12.0, "layers": 21, "seed": 11}, "prepare": {}, "nsteps": 3_000_000},
}
CELL_SIZES = {"walls": SIZES, "periodic": PERIODIC_SIZES}
PREPARE_PERIODIC_DECK = REPO / "examples" / "shear_cell" / "in.prepare_periodic"
RESTART_PREFIX = "cell.restart"
RESTORED_BY_RESTART = {"units", "atom_style", "boundary", "dimension"}
AFTER_READ_RESTART = {"newton", "communicate", "comm_modify"}


class SweepError(RuntimeError):
    pass


def point_name(G: float, M: float, r: float, replica: int = 0, seed: int | None = None) -> str:
    return f"G{G:g}_M{M:g}_r{r:g}" + (f"_rep{replica}" if replica else "") + (f"_seed{seed}" if seed is not None else "")


# the time step of replica k: dt (1 + replica_offset(k) REPLICA_DT_STEP)
REPLICA_DT_STEP = 1e-6


def replica_offset(k: int) -> int:
    """0, +1, -1, +2, -2, ... for k = 0, 1, 2, 3, 4, ..."""
    return (k + 1) // 2 * (1 if k % 2 else -1)


def replica_dt_factor(k: int) -> float:
    return 1 + replica_offset(k) * REPLICA_DT_STEP


def _value(text: str):
    try:
        return int(text)
    except ValueError:
        try:
            return float(text)
        except ValueError:
            return text


def _pairs(items, option):
    out = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        if not sep or not name:
            raise SweepError(f"sweep run: {option} '{item}': expected NAME=VALUE")
        out[name] = _value(value)
    return out


# ---------------------------------------------------------------- decks

CHUNK_MARK = "# --- meltable_post.sweep: the run in chunks, each ending with a restart file ---"
# where examples/shear_cell/in.shear_cell starts its own (chunked) run; the sweep cuts it there
DECK_RUN_MARK = "# ---- the run:"


def chunked_run(final: str) -> list[str]:
    """Replace `run N` by runs of ${restart_every} steps up to N, each followed by
    write_restart cell.restart.<step>.  Measured (2026-12-15, 604 grains, 1 rank):
    a continuation from a mid-run `restart N` file departs from the run it
    continues at once (x_wall by 2e-6 within 6,000 steps), whereas one from
    write_restart between two runs continues it bit for bit
    (tests/decks/test_sweep_point.py), so the sweep splits the run itself."""
    return [CHUNK_MARK,
            "thermo_modify   flush yes",
            "label           sweep_chunk",
            "variable        sweep_end equal step+${restart_every}",
            f'if              "${{sweep_end}} > {final}" then "variable sweep_end equal {final}"',
            "run             ${sweep_end} upto",
            "variable        sweep_now equal step",
            f"write_restart   {RESTART_PREFIX}.${{sweep_now}}",
            # its checksum, written once the file is whole (restart_problem checks it before a resume)
            f"shell           {CHECKSUM_TOOL} {RESTART_PREFIX}.${{sweep_now}} > {RESTART_PREFIX}.${{sweep_now}}{CHECKSUM_SUFFIX}",
            f'if              "${{sweep_now}} < {final}" then "jump SELF sweep_chunk"']


CHECKSUM_TOOL = "sha256sum"
CHECKSUM_SUFFIX = ".sha256"


def restart_problem(rfile: Path) -> str | None:
    """Why a restart file must not be read (None: it is whole). The chunked run writes each
    restart file's checksum beside it once the file is written (chunked_run); a point whose
    deck predates the checksums is not checked."""
    import hashlib
    deck = rfile.parent / "in.cell"
    if deck.is_file() and CHECKSUM_TOOL not in deck.read_text():
        return None
    side = rfile.with_name(rfile.name + CHECKSUM_SUFFIX)
    words = side.read_text().split() if side.is_file() else []
    if not words:
        return "it has no checksum: the run stopped while writing it"
    if hashlib.sha256(rfile.read_bytes()).hexdigest() != words[0]:
        return f"its content differs from the checksum written with it ({side.name}): cut short or corrupted"
    return None


def set_aside(rfile: Path):
    """Rename an unreadable restart file (and its checksum) to *.bad."""
    for f in (rfile, rfile.with_name(rfile.name + CHECKSUM_SUFFIX)):
        if f.exists():
            f.replace(f.with_name(f.name + ".bad"))


def restart_deck(deck_text: str) -> str:
    """The shear-cell deck with its run split by chunked_run: from the deck's
    DECK_RUN_MARK on (its own run and its `resume 1` branch), else its final `run N`."""
    lines_ = deck_text.rstrip("\n").split("\n")
    marks = [k for k, l in enumerate(lines_) if l.startswith(DECK_RUN_MARK)]
    if marks:
        return "\n".join(lines_[:marks[0]] + chunked_run("${nsteps}")) + "\n"
    runs = [k for k, l in enumerate(lines_) if re.match(r"\s*run\s", l)]
    if not runs:
        raise SweepError("sweep: the shear-cell deck has no run command")
    k = runs[-1]
    final = lines_[k].split()
    if len(final) != 2:
        raise SweepError(f"sweep: the deck's final run must be 'run N' (got '{lines_[k]}')")
    return "\n".join(lines_[:k] + chunked_run(final[1]) + lines_[k + 1:]) + "\n"


def resume_deck(cell_text: str) -> str:
    """in.cell continued from ${restart_file} (at step ${restart_step}) to the same final step."""
    lines_ = cell_text.rstrip("\n").split("\n")
    reads = [k for k, l in enumerate(lines_) if re.match(r"\s*read_data\s", l)]
    if len(reads) != 1 or CHUNK_MARK not in lines_:
        raise SweepError("sweep: the shear-cell deck needs one read_data and the sweep's chunked run")
    mark = lines_.index(CHUNK_MARK)
    before, after = [], []
    for l in lines_[:reads[0]]:
        word = l.split()[0] if l.split() else ""
        if word in RESTORED_BY_RESTART:
            continue
        (after if word in AFTER_READ_RESTART else before).append(l)
    return "\n".join(["# continuation of in.cell from a restart file (meltable_post.sweep)"] + before
                     + ["read_restart    ${restart_file}"] + after + lines_[reads[0] + 1:mark]
                     + ["# LIGGGHTS counts `time` from the restart's step unless the step is reset here",
                        "# (after a read_restart, reset_timestep must come just before the run)",
                        "reset_timestep  ${restart_step}"] + lines_[mark:]) + "\n"


def restart_files(pdir: Path) -> list[tuple[int, Path]]:
    """(step, path) of the point's restart files, newest first."""
    out = []
    for f in pdir.glob(RESTART_PREFIX + ".*"):
        m = re.fullmatch(re.escape(RESTART_PREFIX) + r"\.(\d+)", f.name)
        if m:
            out.append((int(m.group(1)), f))
    return sorted(out, reverse=True)




# ---------------------------------------------------------------- running

def executable(lmp: str) -> str:
    """--lmp as every point folder sees it: a path (it names a folder) made absolute,
    since each point runs in its own folder; a bare name is left to PATH."""
    return str(Path(lmp).resolve()) if os.sep in lmp else lmp


def point_launcher(cfg: dict) -> list[str]:
    """The launcher prefix of a point's runs: cfg's --mpirun template for cfg's --np ranks."""
    try:
        return launcher(cfg["np"], cfg["mpirun"])
    except ValueError:
        raise SweepError("sweep: --mpirun none runs one process; use --np 1") from None


def _run(cmd, cwd, log_path, timeout=None, progress=None):
    """Run LIGGGHTS; returns (rc, first ERROR line of the log or None).

    progress: (label, meltable_post.drivers.run.Progress of the log, seconds): a progress line
    (step, t/t_gamma, tau/sigma, melt fraction, ETA) every that many seconds."""
    env = mpi_env()
    with open(Path(cwd) / (Path(log_path).name + ".out"), "w") as out:
        proc = subprocess.Popen(cmd, cwd=cwd, env=env, stdout=out, stderr=subprocess.STDOUT)
        if progress:
            watch(proc, progress[1], progress[2], label=f"{progress[0]}: ", timeout=timeout)
        else:
            proc.wait(timeout=timeout)
    error = None
    for path in (Path(cwd) / log_path, Path(cwd) / (Path(log_path).name + ".out")):
        if path.exists():
            for line in path.read_text(errors="replace").splitlines():
                if line.lstrip().startswith("ERROR"):
                    error = re.sub(r"[^\x20-\x7e]", "?", line.strip())
                    break
        if error:
            break
    return proc.returncode, error


def packing_dir(sweep_dir: Path, size: str, cell: str = "walls", seed: int | None = None) -> Path:
    name = f"packing_{size}" if cell == "walls" else f"packing_{cell}_{size}"
    return sweep_dir / (name + (f"_seed{seed}" if seed is not None else ""))


def prepare_packing(sweep_dir: Path, size: str, cfg: dict, cell: str = "walls", seed: int | None = None) -> Path:
    """DIR/packing_<size>/prepared.data (the periodic cell: packing_periodic_<size>; another
    seed than the size's: ..._seed<seed>), made once (a file lock serialises concurrent callers)."""
    pack = packing_dir(sweep_dir, size, cell, seed)
    pack.mkdir(parents=True, exist_ok=True)
    prepared = pack / "prepared.data"
    with open(pack / ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if prepared.exists():
            return prepared
        deck, variables = packing_deck(pack, size, cell, seed)
        cmd = point_launcher(cfg) + [cfg["lmp"], "-in", str(deck), "-log", "log.prepare",
                                                    "-screen", "none"]
        for k, v in variables.items():
            cmd += ["-var", k, str(v)]
        rc, error = _run(cmd, pack, "log.prepare")
        if rc != 0 or not (pack / "prepared.data.tmp").exists():
            raise SweepError(f"sweep: packing preparation failed in {pack} (rc={rc}): {error or 'see log.prepare'}")
        (pack / "prepared.data.tmp").replace(prepared)
    return prepared


def packing_deck(pack: Path, size: str, cell: str, seed: int | None = None) -> tuple[Path, dict]:
    """Write the loose packing into pack (the size's, or with another seed); the preparation
    deck and its variables."""
    from .drivers.packing import periodic_cell, shear_cell
    spec = CELL_SIZES[cell][size]["packing"]
    spec = dict(spec, seed=seed) if seed is not None else spec
    if cell == "periodic":
        geo = periodic_cell(str(pack / "periodic.data"), **spec)
        return PREPARE_PERIODIC_DECK, dict(periodic_prepare_variables(geo, prepared="prepared.data.tmp"),
                                           **PERIODIC_SIZES[size]["prepare"])
    geo = shear_cell(str(pack / "shear.data"), **spec)
    return PREPARE_DECK, {"deckdir": PREPARE_DECK.parent, "area": geo["area"], "ntop": geo["n_wall"],
                          "data": "shear.data", "prepared": "prepared.data.tmp", **SIZES[size]["prepare"]}


def cell_geometry(cell: str, size: str, prepared: Path | None) -> dict:
    """The gap h of the parameters and, for the periodic cell, its top's
    variables' area: the walled cell's nominal h (SIZES), the periodic
    cell's from its prepared packing's box."""
    from .drivers.packing import read_box
    if cell == "walls":
        return {"h": SIZES[size]["h"]}
    box = read_box(str(prepared))
    return {"h": box["ly"], "area": box["lx"] * box["lz"]}


STICKS = 4     # a point's default length: the first stick and STICKS more


def default_nsteps(minimum: int, h_over_delta: float, t_gamma: float, dt: float, sticks: int = STICKS) -> int:
    """Steps for sticks + 1 sticks of t_stick = (Delta/h) t_gamma, the stick of
    C1-C3 (docs/model.md section 8), rounded up to 10,000; at least minimum."""
    steps = (sticks + 1) / h_over_delta * t_gamma / dt
    return max(minimum, int(-(-steps // 10000)) * 10000)


def steps_for_length(length_t_gamma: float, t_gamma: float, dt: float) -> int:
    """Steps for a run of length_t_gamma t_gamma at the time step dt, rounded up to 10,000."""
    return max(10000, int(-(-(length_t_gamma * t_gamma / dt) // 10000)) * 10000)


def plan_point(G, M, r, a, overrides, variables, replica: int = 0, geometry: dict | None = None,
               length_t_gamma: float | None = None) -> tuple[dict, dict, object]:
    """A point's deck variables, settings and C1-C3, written nowhere (make_point writes them).
    replica > 0: its time step times replica_dt_factor(replica).
    geometry: cell_geometry of the point's cell (a.cell) and size.
    length_t_gamma: the run's length in t_gamma (a --points row), instead of --nsteps or the default."""
    cell = getattr(a, "cell", "walls")
    size = CELL_SIZES[cell][a.size]
    geometry = geometry or cell_geometry(cell, a.size, None)
    try:
        p = params_mod.shear_cell_params(G, M, r, h=geometry["h"], **overrides)
    except TypeError as err:
        allowed = ["vd"] + params_mod.option_names()
        raise SweepError(f"sweep run: --set: {err}; allowed names: {', '.join(allowed)}")
    except ValueError as err:
        raise SweepError(f"sweep run: {err}")
    if cell == "periodic":
        p.update(params_mod.periodic_cell_params(geometry["h"], geometry["area"], p["E"], p["sigma"]))
    if length_t_gamma:
        nsteps = steps_for_length(length_t_gamma, p["t_gamma"], p["dt"] * (replica_dt_factor(replica) if replica else 1))
    else:
        nsteps = a.nsteps or default_nsteps(size["nsteps"], r, p["t_gamma"], p["dt"])
    restart_every = a.restart_every or max(a.thermo_every, (nsteps // 20) // a.thermo_every * a.thermo_every)
    unknown = [k for k in variables if k not in p]
    if unknown:
        raise SweepError(f"sweep run: --var {unknown[0]}: not a deck variable (allowed: {', '.join(p)})")
    p.update(variables)
    c = conditions(G, M, r, a.v_ratio)
    settings = {"G": G, "M": M, "h_over_delta": r, "size": a.size, "cell": cell, "nsteps": nsteps, "thermo_every": a.thermo_every,
                "restart_every": restart_every, "set": overrides, "var": variables, "v_ratio": a.v_ratio}
    if replica:
        # (replica 0 keeps the settings of a sweep without replicas: such a sweep goes on)
        p["dt"] = p["dt"] * replica_dt_factor(replica)
        settings.update(replica=replica, dt_factor=replica_dt_factor(replica))
    seed = getattr(a, "packing_seed", None)
    if seed is not None:
        settings["packing_seed"] = seed
    return p, settings, c


def make_point(sweep_dir: Path, G, M, r, a, overrides, variables, replica: int = 0, geometry: dict | None = None,
               length_t_gamma: float | None = None) -> Path:
    """Write the point's folder (params.json, params.in, in.cell, in.resume) as plan_point
    plans it; returns it.  A folder made with other settings is refused."""
    p, settings, c = plan_point(G, M, r, a, overrides, variables, replica, geometry, length_t_gamma)
    nsteps = settings["nsteps"]
    pdir = sweep_dir / point_name(G, M, r, replica, settings.get("packing_seed"))
    pj = pdir / "params.json"
    if pj.exists():
        old = json.loads(pj.read_text())
        old_settings = dict({"cell": "walls"}, **old.get("settings", {}))    # points made before cells had names
        if old_settings != settings:
            diff = sorted(k for k in settings if old_settings.get(k) != settings[k])
            raise SweepError(f"sweep run: {pdir} was made with other settings ({', '.join(diff)}); "
                             "use another --out or remove the point")
        return pdir
    pdir.mkdir(parents=True, exist_ok=True)
    deck_text = restart_deck(Path(a.deck).read_text())
    (pdir / "in.cell").write_text(deck_text)
    (pdir / "in.resume").write_text(resume_deck(deck_text))
    (pdir / "params.in").write_text(params_mod.deck_variables(p, nsteps, a.thermo_every, a.dump_every or nsteps))
    atomic.write_text(pj, json.dumps({"settings": settings, "deck_variables": p, "conditions": c.as_dict(),
                                      "predicted_regime": c.predicted,
                                      "prepared": (str(Path(a.prepared).resolve()) if a.prepared else None)},
                                     indent=1) + "\n")
    return pdir


POINTS_COLUMNS = ("G", "M", "h_over_delta")      # a --points file's columns; length_t_gamma is optional


def read_points(path: Path) -> list[tuple[float, float, float, float | None]]:
    """The rows (h/Delta, G, M, length in t_gamma or None) of a --points CSV file
    (columns G, M, h_over_delta and, optionally, length_t_gamma; '#' lines are comments)."""
    import csv
    try:
        lines_ = [ln for ln in Path(path).read_text().splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    except OSError as err:
        raise SweepError(f"sweep run: --points {path}: {err.strerror}")
    rows = list(csv.DictReader(lines_))
    missing = [c for c in POINTS_COLUMNS if not rows or c not in rows[0]]
    if missing:
        raise SweepError(f"sweep run: --points {path}: needs the columns {', '.join(POINTS_COLUMNS)} "
                         f"(and optionally length_t_gamma); missing {', '.join(missing)}")
    out = []
    for k, row in enumerate(rows, start=2):
        try:
            vals = [float(row[c]) for c in POINTS_COLUMNS]
            length = float(row["length_t_gamma"]) if (row.get("length_t_gamma") or "").strip() else None
        except ValueError:
            raise SweepError(f"sweep run: --points {path}: row {k} is not a number in each column: {row}")
        if not all(v > 0 for v in vals) or (length is not None and not length > 0):
            raise SweepError(f"sweep run: --points {path}: row {k}: every value must be > 0: {row}")
        out.append((vals[2], vals[0], vals[1], length))
    return out


def sweep_points(a) -> list[tuple[float, float, float, float | None]]:
    """The points (h/Delta, G, M, length in t_gamma or None) of 'sweep run': --points, or the
    grid of --G, --M and --h-over-delta."""
    if a.points:
        if a.G or a.M or a.nsteps:
            raise SweepError("sweep run: --points gives the points and their lengths; leave out --G, --M and --nsteps")
        return read_points(Path(a.points))
    if not a.G or not a.M:
        raise SweepError("sweep run: give --G and --M (a grid), or --points FILE")
    for name in ("G", "M", "h_over_delta"):
        if any(not v > 0 for v in getattr(a, name)):
            raise SweepError(f"sweep run: --{name.replace('_', '-')} values must be > 0")
    return [(hd, G, M, None) for hd, G, M in itertools.product(a.h_over_delta, a.G, a.M)]


def run_legs(pdir: Path, pj: dict, cfg: dict, prepared: Path) -> tuple[int, str | None, str]:
    """Run a point from its start or from its newest restart file that the logs reach, and
    again from an older one where a restart file is unreadable; returns (rc, ERROR line, how)."""
    settings, nsteps = pj["settings"], pj["settings"]["nsteps"]
    base = point_launcher(cfg) + [cfg["lmp"]]
    common = ["-screen", "none", "-var", "params", "params.in", "-var", "restart_every",
              str(settings["restart_every"])]
    how = "ran"
    while True:
        # continue from the newest restart file the logs reach (rows after it are run again)
        try:
            logged = int(read_series(run_logs(pdir))["step"][-1])
        except RegimeError:
            logged = -1
        candidates = [c for c in restart_files(pdir) if c[0] <= logged]
        problems = [(rf, restart_problem(rf)) for _, rf in candidates[:1]]
        if problems and problems[0][1]:
            print(f"{pdir.name}: {problems[0][0].name} refused: {problems[0][1]}", flush=True)
            set_aside(problems[0][0])
            continue
        if not candidates:
            for f in pdir.glob("log.resume*"):
                f.unlink()
            log = "log.cell"
            cmd = base + ["-in", "in.cell", "-log", log] + common + ["-var", "data", str(prepared), "-var", "out", "cell"]
            resumed_from = None
        else:
            step, rfile = candidates[0]
            k = len(run_logs(pdir))            # log.cell counts: the first continuation is log.resume1
            log = f"log.resume{k}"
            cmd = base + ["-in", "in.resume", "-log", log] + common + ["-var", "restart_file", rfile.name,
                                                                       "-var", "restart_step", str(step),
                                                                       "-var", "out", f"resume{k}"]
            resumed_from = step
            how = f"resumed from step {step}"
            print(f"{pdir.name}: resumes from step {step} ({rfile.name})", flush=True)
        monitor = Progress(pdir / log, nsteps, pj["deck_variables"].get("vd"), upto=resumed_from is not None)
        rc, error = _run(cmd, pdir, log, progress=(pdir.name, monitor, cfg.get("progress_every", 0)))
        if resumed_from is not None and rc != 0 and error and "restart" in error.lower():
            set_aside(rfile)                                          # unreadable: try the next older one
            (pdir / log).unlink(missing_ok=True)
            continue
        break
    return rc, error, how


# LIGGGHTS's errors about a file it cannot open or write (a full disk, an
# unwritable folder: cmake/liggghts-fixes.cmake, fix 4)
FILE_ERROR = re.compile(r"Cannot (open|write) \w+ file")


def run_point(pdir: Path, cfg: dict) -> dict:
    """Run, continue or skip one point; returns {"status": ..., "line": progress text, ...}."""
    pdir = Path(pdir).resolve()
    if (pdir / "summary.json").exists():
        s = json.loads((pdir / "summary.json").read_text())
        return {"status": "skipped", "line": f"skipped (summary.json: {s.get('regime')})"}
    if not (pdir / "params.json").exists():
        raise SweepError(f"sweep: {pdir} has no params.json (make it with 'sweep run')")
    pj = json.loads((pdir / "params.json").read_text())
    settings = pj["settings"]
    nsteps = settings["nsteps"]
    prepared = (Path(pj["prepared"]) if pj.get("prepared")
                else prepare_packing(pdir.parent, settings["size"], cfg, settings.get("cell", "walls"),
                                     settings.get("packing_seed")))
    t0 = time.time()
    rc, error, how = run_legs(pdir, pj, cfg, prepared)
    wall = time.time() - t0
    logs = run_logs(pdir)
    last_step = None
    try:
        last_step = int(read_series(logs)["step"][-1])
    except RegimeError:
        pass
    if rc != 0 and not error:
        return {"status": "interrupted", "line": f"interrupted (rc={rc}) at step {last_step}; run again to continue"}
    if error and FILE_ERROR.search(error):       # the machine's fault, not the point's: nothing is summarised
        return {"status": "interrupted", "line": f"stopped at step {last_step}: {error}; "
                                                 "make room or fix the path, then run again to continue"}
    if rc == 0 and last_step != nsteps:
        error = f"the run ended at step {last_step}, not {nsteps}"
    extra = {"G": settings["G"], "M": settings["M"], "h_over_delta": settings["h_over_delta"],
             "size": settings["size"], "nsteps": nsteps, "predicted_regime": pj["predicted_regime"],
             "conditions": pj["conditions"], "status": "error" if error else "ok", "error": error,
             "logs": [f.name for f in logs], "wall_s": wall, "np": cfg["np"], "how": how,
             "core_s": sum(loop_core_seconds(str(f)) for f in logs)}
    s = analyse_point(pdir, logs, extra, cfg.get("thresholds"))
    for step, f in restart_files(pdir)[1:]:            # keep the newest restart file only
        f.unlink()
        f.with_name(f.name + CHECKSUM_SUFFIX).unlink(missing_ok=True)
    rec = s.get("recurrence_t_gamma")
    line = (f"{'ERROR' if error else 'done'} in {wall:.0f} s ({how}): {s['regime']} (predicted {s['predicted_regime']}), "
            f"{s['events']} slip events, recurrence {'-' if rec is None else f'{rec:.3g}'} t_gamma"
            + (f"; {error}" if error else ""))
    return {"status": "error" if error else "done", "line": line}


def analyse_point(pdir: Path, logs: list[Path], extra: dict, thresholds=None) -> dict:
    """The regime of a point from its logs (meltable_post.analysis.regime), written with `extra` (the
    sweep's own fields) to events.csv and summary.json; returns the summary."""
    extra = dict(extra)
    try:
        result = analyse_logs(logs, pdir / "params.in", thresholds)
        v = result["summary"]["v_star_over_v_D"]
        if v:
            extra["predicted_regime_measured_v"] = conditions(extra["G"], extra["M"], extra["h_over_delta"],
                                                              v).predicted
    except RegimeError as err:
        result = {"events": [], "summary": {"regime": None, "events": 0, "recurrence_t_gamma": None,
                                            "reasons": [str(err)]}}
    return write_outputs(result, pdir, extra)


# the fields of a point's summary.json that the sweep writes (the rest comes from meltable_post.analysis.regime)
SWEEP_FIELDS = ("G", "M", "h_over_delta", "size", "nsteps", "predicted_regime", "conditions", "status", "error",
                "logs", "wall_s", "np", "how", "core_s")


def reanalyse(sweep_dir: Path) -> int:
    """Classify every finished point again from its logs (after a change of the classifier)."""
    n = 0
    for sj in sorted(sweep_dir.glob("*/summary.json")):
        old = json.loads(sj.read_text())
        analyse_point(sj.parent, [sj.parent / f for f in old.get("logs", [])] or run_logs(sj.parent),
                      {k: old[k] for k in SWEEP_FIELDS if k in old})
        n += 1
    return n


# ---------------------------------------------------------------- slurm

def slurm_script(sweep_dir: Path, names: list[str], cfg: dict, a) -> str:
    arr = " ".join(shlex.quote(n) for n in names)
    opts = "".join(f"#SBATCH {o}\n" for o in a.slurm_option)
    return f"""#!/bin/bash
# Job array of the sweep in {sweep_dir}: one point per task (meltable_post.sweep).
# Submit with: sbatch {sweep_dir / 'sweep.slurm'}   (nothing was submitted)
#SBATCH --job-name=meltable-sweep
#SBATCH --array=0-{len(names) - 1}
#SBATCH --ntasks={cfg['np']}
#SBATCH --time={a.slurm_time}
#SBATCH --output={sweep_dir}/slurm-%A_%a.out
{opts}set -euo pipefail
points=({arr})
point="${{points[$SLURM_ARRAY_TASK_ID]}}"
export PYTHONPATH={shlex.quote(str(POST))}${{PYTHONPATH:+:$PYTHONPATH}}
exec {shlex.quote(sys.executable)} -m meltable_post.sweep point {shlex.quote(str(sweep_dir))}/"$point" \\
  --lmp {shlex.quote(cfg['lmp'])} --mpirun srun --np {cfg['np']}
"""


# ---------------------------------------------------------------- collect

TABLE_FIELDS = ["point", "G", "M", "h_over_delta", "regime", "predicted_regime", "predicted_regime_measured_v",
                "agrees", "line_distance", "events", "melting_events", "recurrence_t_gamma", "v_star_over_v_D",
                "stress_drop_over_sigma", "max_melt_fraction", "cooling_efold_t_gamma", "t_c_t_gamma",
                "heat_loss_ratio", "slips_starting_welded", "duration_t_gamma", "status", "wall_s", "replica",
                "dt_factor", "packing_seed", "cell", "np", "core_s", "reasons"]
MAJORITY_FIELDS = ["G", "M", "h_over_delta", "replicas", "regimes", "majority", "majority_count", "predicted_regime",
                   "agrees", "line_distance"]
MARKERS = {"cyclic": ("o", "tab:green"), "fully_melting": ("s", "tab:red"), "non_melting": ("^", "tab:blue"),
           "intermediate": ("D", "tab:orange"), "undetermined": ("x", "0.4"), "None": ("x", "0.4"), "split": ("*", "k")}


def table(sweep_dir: Path) -> list[dict]:
    rows = []
    for sj in sorted(sweep_dir.glob("*/summary.json")):
        s = json.loads(sj.read_text())
        c = s.get("conditions", {})
        row = {k: s.get(k) for k in TABLE_FIELDS}
        row["point"] = sj.parent.name
        row["reasons"] = "; ".join(s.get("reasons") or [])
        row["line_distance"] = c.get("line_distance")
        row["t_c_t_gamma"] = s["G"] / s["M"] if s.get("G") and s.get("M") else None    # t_c = (G/M) t_gamma
        row["agrees"] = s.get("regime") == s.get("predicted_regime")
        settings = json.loads((sj.parent / "params.json").read_text())["settings"] \
            if (sj.parent / "params.json").exists() else {}
        row["replica"] = settings.get("replica", 0)
        row["dt_factor"] = settings.get("dt_factor", 1.0)
        row["packing_seed"] = settings.get("packing_seed")
        rows.append(row)
    return sorted(rows, key=lambda r: (r["h_over_delta"] or 0, r["G"] or 0, r["M"] or 0, r["replica"], seed_key(r)))


def seed_key(row) -> int:
    """A row's packing seed for sorting (-1: the size's own packing)."""
    return -1 if row.get("packing_seed") is None else row["packing_seed"]


def has_replicas(rows) -> bool:
    """Whether a point (G, M, h/Delta) has more than one run: replicas or other packings."""
    return len({(r["h_over_delta"], r["G"], r["M"]) for r in rows}) < len(rows)


def by_majority(rows) -> list[dict]:
    """One row per point (G, M, h/Delta) over its replicas: their regimes in replica order,
    the majority regime (held by more than half of them; else "split") and its count."""
    groups = {}
    for r in rows:
        groups.setdefault((r["h_over_delta"], r["G"], r["M"]), []).append(r)
    out = []
    for (hd, G, M), reps in sorted(groups.items(), key=lambda kv: tuple(v or 0 for v in kv[0])):
        reps = sorted(reps, key=lambda r: (r["replica"], seed_key(r)))
        regimes = [str(r["regime"]) for r in reps]
        top = max(sorted(set(regimes)), key=regimes.count)
        count = regimes.count(top)
        majority = top if 2 * count > len(regimes) else "split"
        predicted = reps[0]["predicted_regime"]
        out.append({"G": G, "M": M, "h_over_delta": hd, "replicas": len(reps), "regimes": " ".join(regimes),
                    "majority": majority, "majority_count": count if majority != "split" else None,
                    "predicted_regime": predicted, "agrees": majority == predicted,
                    "line_distance": reps[0]["line_distance"]})
    return out


def write_csv(path: Path, fields: list[str], rows):
    """rows (dicts) as a CSV file with the columns `fields`; None as an empty cell."""
    import csv
    with atomic.replacing(path) as tmp, open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r[k] is None else r[k]) for k in fields})


def write_majority_table(rows, sweep_dir: Path):
    write_csv(sweep_dir / "points_by_majority.csv", MAJORITY_FIELDS, rows)


FAR = 3.0      # a point farther than this factor from every line is expected to be as predicted (issue 35)


def agreement_lines(rows) -> list[str]:
    """Per h/Delta: how many points lie farther than FAR from every line and how many of
    them came out as predicted; the core-hours of the runs (core_s)."""
    out = []
    for hd in sorted({r["h_over_delta"] for r in rows}):
        pts = [r for r in rows if r["h_over_delta"] == hd]
        far = [r for r in pts if (r["line_distance"] or 0) > FAR]
        ok = sum(1 for r in far if r["agrees"])
        share = f"{100 * ok / len(far):.0f} %" if far else "-"
        core = sum(float(r["core_s"] or 0) for r in pts) / 3600
        out.append(f"h/Delta = {hd:g}: {len(pts)} runs; {len(far)} farther than a factor {FAR:g} from every line, "
                   f"{ok} of them as predicted ({share}); {core:.2f} core-hours")
    return out


def ratio_table_name(h_over_delta: float) -> str:
    return f"phase_diagram_h{h_over_delta:g}.csv"


def write_ratio_tables(rows, folder: Path):
    """One table per h/Delta (ratio_table_name), with the columns of points.csv."""
    folder.mkdir(parents=True, exist_ok=True)
    for hd in sorted({r["h_over_delta"] for r in rows}):
        write_csv(folder / ratio_table_name(hd), TABLE_FIELDS, [r for r in rows if r["h_over_delta"] == hd])


def write_table(rows, sweep_dir: Path):
    import h5py
    import numpy as np
    write_csv(sweep_dir / "points.csv", TABLE_FIELDS, rows)
    with h5py.File(sweep_dir / "points.h5", "w") as h5:
        g = h5.create_group("points")
        for k in TABLE_FIELDS:
            vals = [r[k] for r in rows]
            if all(isinstance(v, (int, float, bool)) or v is None for v in vals) and not all(v is None for v in vals):
                g.create_dataset(k, data=np.array([np.nan if v is None else float(v) for v in vals]))
            else:
                g.create_dataset(k, data=np.array(["" if v is None else str(v) for v in vals], dtype=object),
                                 dtype=h5py.string_dtype())
        g.attrs["description"] = "one row per sweep point (meltable_post.sweep collect)"


def plot_phase_diagram(rows, png, v_ratio=V_RATIO_PAPER):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    ratios = sorted({r["h_over_delta"] for r in rows})
    if has_replicas(rows):                    # one marker per point: its replicas' majority
        rows = [dict(m, regime=m["majority"]) for m in by_majority(rows)]
    fig, axes = plt.subplots(1, len(ratios), figsize=(5.5 * len(ratios), 4.8), squeeze=False)
    for ax, hd in zip(axes[0], ratios):
        pts = [r for r in rows if r["h_over_delta"] == hd]
        Gs = [r["G"] for r in pts]
        Ms = [r["M"] for r in pts]
        gx = np.logspace(np.log10(min(Gs + [1 / v_ratio])) - 1, np.log10(max(Gs + [1 / v_ratio])) + 1, 200)
        my = (min(Ms + [2 * hd]) / 10, max(Ms + [2 * hd]) * 10)
        L = lines(hd, v_ratio)
        band = 10 ** 1.0
        ax.axhline(L["C1_M"], color="k", ls="--", lw=1)
        ax.axhspan(L["C1_M"] / band, L["C1_M"] * band, color="tab:purple", alpha=0.08)
        ax.axvline(L["C2_G"], color="k", ls="-.", lw=1)
        ax.axvspan(L["C2_G"] / band, L["C2_G"] * band, color="tab:cyan", alpha=0.08)
        ax.plot(gx, L["C3_slope"] * gx, color="k", ls=":", lw=1.2)
        ax.fill_between(gx, L["C3_slope"] * gx / band, L["C3_slope"] * gx * band, color="tab:red", alpha=0.08)
        ax.text(gx[-1], L["C1_M"], "C1 ", va="bottom", ha="right", fontsize=8)
        ax.text(L["C2_G"], my[1], " C2", va="top", fontsize=8)
        g3 = min(gx[-1] / 1.5, my[1] / L["C3_slope"] / 1.5)
        ax.text(g3, L["C3_slope"] * g3, "C3 ", va="bottom", ha="right", fontsize=8)
        seen = set()
        for r in pts:
            key = str(r["regime"])
            mk, col = MARKERS.get(key, MARKERS["None"])
            ax.scatter(r["G"], r["M"], marker=mk, color=col, s=55, zorder=3,
                       edgecolor="k" if r["agrees"] else col, label=None if key in seen else key)
            if r.get("replicas", 1) > 1:
                ax.annotate(f"{r['majority_count'] or '-'}/{r['replicas']}", (r["G"], r["M"]), fontsize=7,
                            xytext=(5, 4), textcoords="offset points")
            seen.add(key)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(gx[0], gx[-1])
        ax.set_ylim(*my)
        ax.set_xlabel("G")
        ax.set_ylabel("M")
        ax.set_title(f"h/Delta = {hd:g}, v*/v_D = {v_ratio:g}: C1 --, C2 -., C3 : with one-order bands;\n"
                     "black edge: observed as predicted", fontsize=9)
        ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


TYPICAL = ("fully_melting", "cyclic", "non_melting")      # the paper's Fig. 3b, in its order


def mark_cycle(axes, times: dict, col):
    """Fig. 3b's marks on a cyclic run: t_slip, t_theta_m, t_stick and t_c as bars with labels."""
    spans = (("t_slip", times["slip_start"], times["t_slip"], 1.3), ("t_theta_m", times["slip_start"],
             times["t_theta_m"], 1.55), ("t_stick", times["slip_end"], times["t_stick"], 1.3),
             ("t_c", times["slip_end"], times["t_c"], 1.8))
    for name, t0, length, y in spans:
        axes[1].annotate("", xy=(t0 + length, y), xytext=(t0, y),
                         arrowprops=dict(arrowstyle="<->", color=col, lw=0.9))
        label = {"t_slip": r"$t_{slip}$", "t_theta_m": r"$t_{\theta_m}$", "t_stick": r"$t_{stick}$",
                 "t_c": r"$t_c$"}[name]
        axes[1].text(t0 + length / 2, y + 0.02, label, ha="center", va="bottom", fontsize=7, color=col)


def plot_typical_runs(rows, sweep_dir: Path, png):
    """The paper's Fig. 3b: tau/sigma and theta_hat of one run per regime (TYPICAL), with
    t_slip, t_theta_m, t_stick and t_c marked on the cyclic one (campaign.cycle_times)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    for regime in TYPICAL:
        cands = [r for r in rows if r["regime"] == regime]
        if not cands:
            continue
        # runs that reached their end first, then agreeing ones, then the farthest from the lines
        r = max(cands, key=lambda r: (r["status"] == "ok", bool(r["agrees"]), r["line_distance"] or 0))
        pdir = sweep_dir / r["point"]
        try:
            s = point_series(pdir)
        except RegimeError:
            continue
        mk, col = MARKERS.get(r["regime"], MARKERS["None"])
        lab = f"{r['regime']} (G={r['G']:g}, M={r['M']:g}, h/Delta={r['h_over_delta']:g})"
        axes[0].plot(s["t_over_t_gamma"], s["tau_over_sigma"], lw=0.7, color=col, label=lab)
        axes[1].plot(s["t_over_t_gamma"], s["theta_hat"], lw=1.0, color=col, label=lab)
        times = cycle_times(read_events(pdir), s, r["G"], r["M"]) if regime == "cyclic" else None
        if times:
            mark_cycle(axes, times, col)
    axes[0].set_ylabel(r"$\tau/\sigma_{yy}$")
    axes[1].set_ylabel(r"$(\bar\theta-\theta_0)/\Delta\theta_m$")
    axes[1].axhline(1.0, color="k", ls="--", lw=0.6)
    axes[1].set_xlabel(r"$t/t_\gamma$")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def status_lines(sweep_dir: Path) -> list[str]:
    out = []
    for pj in sorted(sweep_dir.glob("*/params.json")):
        pdir = pj.parent
        settings = json.loads(pj.read_text())["settings"]
        if (pdir / "summary.json").exists():
            s = json.loads((pdir / "summary.json").read_text())
            out.append(f"{pdir.name}: {s.get('status')} {s.get('regime')} (predicted {s.get('predicted_regime')})")
            continue
        try:
            step = int(read_series(run_logs(pdir))["step"][-1])
            out.append(f"{pdir.name}: step {step} of {settings['nsteps']} ({100 * step / settings['nsteps']:.0f} %)")
        except RegimeError:
            out.append(f"{pdir.name}: not started")
    return out


# ---------------------------------------------------------------- CLI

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
    overrides, variables = _pairs(a.set, "--set"), _pairs(a.var, "--var")
    plan = sweep_points(a)
    out = Path(a.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    # the periodic cell's parameters need its prepared packing's height: prepared first
    prepared = Path(a.prepared) if a.prepared else (prepare_packing(out, a.size, cfg, a.cell, a.packing_seed)
                                                    if a.cell == "periodic" else None)
    geometry = cell_geometry(a.cell, a.size, prepared)
    return out, [make_point(out, G, M, hd, a, overrides, variables, k, geometry, length)
                 for hd, G, M, length in plan for k in range(a.replicas)]


def run_points(points: list[Path], cfg: dict, jobs: int) -> list[str]:
    """Run the points, `jobs` side by side, a line per point as it ends; returns those that failed."""
    lock = threading.Lock()
    count = itertools.count(1)
    failures = []

    def one(p):
        try:
            res = run_point(p, cfg)
        except (SweepError, OSError) as err:
            res = {"status": "failed", "line": f"failed: {err}"}
        with lock:
            print(f"[{next(count)}/{len(points)}] {p.name}: {res['line']}", flush=True)
            if res["status"] not in ("done", "skipped"):
                failures.append(p.name)

    with ThreadPoolExecutor(max_workers=jobs) as pool:
        list(pool.map(one, points))
    return failures


# the prepared packings' geometry (h, L_x L_z), for --estimate before a packing exists
NOMINAL_GEOMETRY = {("periodic", "quick"): {"h": 6.58, "area": 50.0},
                    ("periodic", "paper"): {"h": 16.79, "area": 288.0}}


def estimate(a) -> list[str]:
    """--estimate: the predicted core-hours of each point and of the sweep (meltable_post.analysis.cost),
    from its plan alone: nothing is prepared, written or run."""
    overrides, variables = _pairs(a.set, "--set"), _pairs(a.var, "--var")
    pack = Path(a.prepared) if a.prepared else packing_dir(Path(a.out), a.size, a.cell, a.packing_seed) / "prepared.data"
    if a.cell == "periodic":
        geometry = cell_geometry(a.cell, a.size, pack) if pack.is_file() else NOMINAL_GEOMETRY[(a.cell, a.size)]
    else:
        geometry = cell_geometry(a.cell, a.size, None)
    rows = []
    for hd, G, M, length in sweep_points(a):
        for k in range(a.replicas):
            p, settings, c = plan_point(G, M, hd, a, overrides, variables, k, geometry, length)
            core = point_core_seconds(settings["nsteps"], a.cell, a.size, c.predicted)
            rows.append((point_name(G, M, hd, k, a.packing_seed), settings["nsteps"], c.predicted, core))
    return estimate_lines(rows)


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
    cfg = {"lmp": executable(a.lmp), "mpirun": a.mpirun, "np": a.np, "progress_every": a.progress_every}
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
