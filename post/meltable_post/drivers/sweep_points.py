"""Running the points of a sweep (meltable_post.sweep): a point runs from its
start, or continues from its newest whole restart file that its logs reach,
and is classified when it ends (meltable_post.analysis.regime); points run
side by side, or as the tasks of a Slurm job array (slurm_script); and
where each point stands (status_lines)."""
from __future__ import annotations

import fcntl
import itertools
import json
import re
import shlex
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from ..analysis.conditions import conditions
from ..analysis.regime import RegimeError, analyse_logs, read_series, write_outputs
from ..base.launch import POST, launcher, mpi_env
from ..readers.logfile import loop_core_seconds
from .campaign import run_logs
from .run import Progress, watch
from .sweep_plan import CHECKSUM_SUFFIX, CHECKSUM_TOOL, RESTART_PREFIX, SweepError, packing_deck, packing_dir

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


def restart_files(pdir: Path) -> list[tuple[int, Path]]:
    """(step, path) of the point's restart files, newest first."""
    out = []
    for f in pdir.glob(RESTART_PREFIX + ".*"):
        m = re.fullmatch(re.escape(RESTART_PREFIX) + r"\.(\d+)", f.name)
        if m:
            out.append((int(m.group(1)), f))
    return sorted(out, reverse=True)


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
