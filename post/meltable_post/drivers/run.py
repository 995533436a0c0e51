"""Run lmp_meltable decks under MPI from Python: the one run driver of the
tests, the benchmarks and the examples.

The executable, the MPI launcher and the run's environment: meltable_post.base.launch.

The command line (`meltable run`) runs one deck and prints a progress line
every few seconds (step, t/t_gamma, tau/sigma, melt fraction, ETA) read by
name from the thermo of its log:

    meltable run examples/shear_cell/in.shear_cell --np 2 --log log.cell \
        --var data prepared.data --var params params.in --var out cell
"""
from __future__ import annotations

import shlex
import shutil
import subprocess
import time
from pathlib import Path

from ..base.launch import REPO, executable_path, launcher, lmp_executable, mpi_env
from ..readers.logfile import read_thermo
from .packing import periodic_cell, shear_cell

STOCK_SHEAR = REPO / "examples" / "stock_shear"
SHEAR_CELL = REPO / "examples" / "shear_cell"


class LammpsError(RuntimeError):
    pass


def run_deck(deck: Path | str, nranks: int, wdir: Path, variables: dict | None = None,
             log: str = "log.liggghts", timeout: float = 1200, check: bool = True, lmp: str | None = None):
    """Run `deck` on `nranks` MPI ranks in `wdir` (`-var` for each of
    `variables`); return (thermo blocks, log + screen text, completed process).

    With check=False an error exit is returned, not raised (for bad-input tests).
    """
    screen = log + ".screen"
    cmd = launcher(nranks, fixed_ok=False) + [executable_path(lmp) if lmp else lmp_executable(), "-in", str(deck), "-log", log,
                                               "-echo", "none", "-screen", screen]
    for k, v in (variables or {}).items():
        cmd += ["-var", k, str(v)]
    proc = subprocess.run(cmd, cwd=wdir, env=mpi_env(), capture_output=True, text=True,
                          timeout=timeout)
    logpath = Path(wdir) / log
    text = logpath.read_text(errors="replace") if logpath.exists() else ""
    screen_path = Path(wdir) / screen
    screen_text = screen_path.read_text(errors="replace") if screen_path.exists() else ""
    if check and (proc.returncode != 0 or "ERROR" in text):
        errs = [l for l in (text + screen_text).splitlines() if "ERROR" in l]
        raise LammpsError(f"{' '.join(cmd)} failed (rc={proc.returncode}):\n"
                          + "\n".join(errs[-5:]) + "\n" + proc.stdout[-2000:] + proc.stderr[-2000:])
    proc.screen = screen_text
    return (read_thermo(str(logpath)) if logpath.exists() else []), text + screen_text, proc


def prepare_shear_cell(wdir: Path | str, seed: int, variables: dict | None = None, nranks: int = 1,
                       log: str = "log.prepare", lmp: str | None = None, **geometry):
    """Write a shear-cell packing (meltable_post.drivers.packing.shear_cell) to
    wdir/shear.data and compress it with examples/stock_shear/in.prepare into
    wdir/prepared.data.  Returns (geometry, common) where common holds the
    variables every stock-shear deck needs (deckdir, area, ntop) plus
    `variables`."""
    geo = shear_cell(str(Path(wdir) / "shear.data"), seed=seed, **geometry)
    common = dict({"deckdir": STOCK_SHEAR, "area": geo["area"], "ntop": geo["n_wall"]}, **(variables or {}))
    run_deck(STOCK_SHEAR / "in.prepare", nranks, wdir,
             dict(common, data="shear.data", prepared="prepared.data"), log=log, lmp=lmp)
    return geo, common


def periodic_prepare_variables(geo: dict, data: str = "periodic.data", prepared: str = "prepared.data") -> dict:
    """The variables of examples/shear_cell/in.prepare_periodic for the loose
    gouge `geo` (meltable_post.drivers.packing.periodic_cell) in `data`."""
    return {"data": data, "prepared": prepared, "lx": geo["lx"], "ly": geo["ly"], "lz": geo["lz"]}


def prepare_periodic_cell(wdir: Path | str, seed: int, variables: dict | None = None, nranks: int = 1,
                          log: str = "log.prepare", lmp: str | None = None, **geometry) -> dict:
    """Write the periodic cell's loose gouge (meltable_post.drivers.packing.periodic_cell)
    to wdir/periodic.data and compress it with
    examples/shear_cell/in.prepare_periodic into wdir/prepared.data.  Returns
    the geometry with the prepared cell's height `h` (the last thermo row)."""
    geo = periodic_cell(str(Path(wdir) / "periodic.data"), seed=seed, **geometry)
    blocks, _, _ = run_deck(SHEAR_CELL / "in.prepare_periodic", nranks, wdir,
                            dict(periodic_prepare_variables(geo), **(variables or {})), log=log, lmp=lmp)
    return dict(geo, h=float(blocks[-1]["height"][-1]), sigma_yy=float(blocks[-1]["sig_yy"][-1]))


# ---------------------------------------------------------------- progress

def _duration(seconds: float) -> str:
    seconds = int(round(max(seconds, 0)))
    h, rem = divmod(seconds, 3600)
    m, sec = divmod(rem, 60)
    return f"{h}h{m:02d}m" if h else (f"{m}m{sec:02d}s" if m else f"{sec}s")


class Progress:
    """Progress lines of a running deck, from the thermo of its log, by
    column name: the step (of the final step when known), and for the shear
    cell (examples/shear_cell/in.shear_cell: fixes `wall` and `heat`)
    t/t_gamma (time v_D / h0, h0 the first gap, as meltable_post.plots.plot_cell),
    tau/sigma and the melt fraction; the ETA from the steps per second seen
    so far.  upto: the run goes up to step nsteps (a continuation,
    examples/shear_cell/in.shear_cell with resume 1), not nsteps past its first step."""

    def __init__(self, log: Path | str, nsteps: int | None = None, vd: float | None = None, upto: bool = False):
        self.log, self.nsteps, self.vd, self.upto = Path(log), nsteps, vd, upto
        self.first = None            # (step, wall clock) of the first row seen
        self.start_step = None       # first step of the log

    def line(self) -> str | None:
        from ..readers.series import HEAT, WALL
        if not self.log.exists():
            return None
        blocks = [b for b in read_thermo(str(self.log)) if "Step" in b and b.nrows]
        if not blocks:
            return None
        b, now = blocks[-1], time.monotonic()
        step = int(b["Step"][-1])
        if self.start_step is None:
            self.start_step = int(blocks[0]["Step"][0])
        if self.first is None:
            self.first = (step, now)
        words = [f"step {step}"]
        first = 0 if self.upto else self.start_step
        final = first + self.nsteps if self.nsteps else None
        if final:
            words[0] += f"/{final} ({100.0 * (step - first) / max(self.nsteps, 1):.0f} %)"
        gap, tau = WALL("gap"), WALL("tau_over_sigma")
        if self.vd and "Time" in b and gap in b:
            words.append(f"t/t_gamma {b['Time'][-1] * self.vd / blocks[0][gap][0]:.3g}")
        if tau in b:
            words.append(f"tau/sigma {b[tau][-1]:.3f}")
        if HEAT("melt_fraction") in b:
            words.append(f"melt {b[HEAT('melt_fraction')][-1]:.4f}")
        s0, w0 = self.first
        if final and step > s0 and now > w0:
            words.append(f"ETA {_duration((final - step) * (now - w0) / (step - s0))}")
        return "  ".join(words)


def watch(proc, progress: Progress, every: float, label: str = "", timeout: float | None = None):
    """Wait for `proc`, printing `progress.line()` (prefixed by `label`) every `every`
    seconds when its step has moved (every <= 0: silent).  The process is stopped on
    an interrupt, and killed (subprocess.TimeoutExpired) after `timeout` seconds."""
    t0 = last = time.monotonic()
    shown = None
    try:
        while proc.poll() is None:
            time.sleep(min(0.2, every) if every > 0 else 0.2)
            now = time.monotonic()
            if timeout is not None and now - t0 > timeout:
                stop(proc)
                raise subprocess.TimeoutExpired(proc.args, timeout)
            if every > 0 and now - last >= every:
                last = now
                line = progress.line()
                if line and line.split("  ")[0] != shown:        # a new step only
                    shown = line.split("  ")[0]
                    print(f"  {label}{line}", flush=True)
    except BaseException:
        if proc.poll() is None:
            stop(proc)
        raise


def stop(proc, grace: float = 10.0):
    """Stop a launched run: SIGTERM, which mpirun passes on to its ranks (a SIGKILL of the
    launcher would leave them running: Open MPI puts each rank in a process group of its own),
    then SIGKILL after `grace` seconds."""
    proc.terminate()
    try:
        proc.wait(timeout=grace)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


def build_parser():
    from ..base.cliutil import ArgumentParser
    ap = ArgumentParser(prog="python -m meltable_post.drivers.run",
                        description="run one LIGGGHTS deck with lmp_meltable under MPI, printing a progress "
                                    "line (step, t/t_gamma, tau/sigma, melt fraction, ETA) every few seconds",
                        epilog="example: meltable run examples/shear_cell/in.shear_cell --np 2 \\\n"
                               "           --log log.cell --var data prepared.data --var params params.in \\\n"
                               "           --var out cell\n"
                               "launcher: $MELTABLE_MPIRUN ({np} = ranks; e.g. srun), else mpirun -np N; "
                               "executable: --lmp, else $MELTABLE_LMP, else build/lmp_meltable")
    ap.add_argument("deck", metavar="DECK", help="LIGGGHTS input deck")
    ap.add_argument("--np", type=int, default=1, help="MPI ranks (default 1)")
    ap.add_argument("--var", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"),
                    help="deck variable (LIGGGHTS -var NAME VALUE); repeat for several")
    ap.add_argument("--log", default="log.liggghts", help="log file, in --dir (default log.liggghts)")
    ap.add_argument("--dir", default=".", help="folder to run in (default: here)")
    ap.add_argument("--params", help="parameter file for the progress line (nsteps, vd); "
                                     "default: the value of --var params")
    ap.add_argument("--nsteps", type=int, help="steps of the deck, for the ETA (default: nsteps of the parameters)")
    ap.add_argument("--every", type=float, default=10.0, help="seconds between progress lines (default 10)")
    ap.add_argument("--quiet", action="store_true", help="no progress lines")
    ap.add_argument("--lmp", help="executable (default $MELTABLE_LMP, else build/lmp_meltable)")
    return ap


def progress_params(a, variables: dict, wdir: Path) -> dict:
    """The parameter file's values (nsteps, vd) for the progress line: --params, else --var params."""
    from ..readers.paramfile import read_params
    params_file = a.params or variables.get("params")
    if not params_file:
        return {}
    path = Path(params_file) if Path(params_file).is_absolute() or a.params else wdir / params_file
    if not path.is_file():
        raise FileNotFoundError(f"parameter file {path} not found")
    return read_params(path)


def main(argv=None):
    ap = build_parser()
    a = ap.parse_args(argv)
    if a.np < 1:
        raise ValueError(f"--np must be >= 1 (got {a.np})")
    if a.every <= 0:
        raise ValueError(f"--every must be > 0 (got {a.every})")
    deck = Path(a.deck).resolve()
    if not deck.is_file():
        raise FileNotFoundError(f"deck {a.deck} not found")
    wdir = Path(a.dir)
    if not wdir.is_dir():
        raise FileNotFoundError(f"--dir {a.dir}: no such folder")
    exe = executable_path(a.lmp) if a.lmp else lmp_executable()
    if not (Path(exe).is_file() or shutil.which(exe)):
        raise FileNotFoundError(f"--lmp {exe}: executable not found")
    variables = dict(a.var)
    p = progress_params(a, variables, wdir)
    nsteps = a.nsteps or (int(p["nsteps"]) if "nsteps" in p else None)
    cmd = launcher(a.np) + [exe, "-in", str(deck), "-log", a.log, "-screen", "none"]
    for k, v in a.var:
        cmd += ["-var", k, v]
    logpath = wdir / a.log
    if logpath.exists():
        logpath.unlink()             # the progress must not read an older run
    print(f"{deck.name}: {' '.join(shlex.quote(c) for c in cmd)}", flush=True)
    try:
        upto = float(variables.get("resume", 0)) > 0         # the shear-cell deck resumed: up to nsteps
    except ValueError:
        upto = False
    progress = Progress(logpath, nsteps, p.get("vd"), upto)
    t0 = time.monotonic()
    proc = subprocess.Popen(cmd, cwd=wdir, env=mpi_env())
    watch(proc, progress, 0 if a.quiet else a.every)
    text = logpath.read_text(errors="replace") if logpath.exists() else ""
    errors = [l.strip() for l in text.splitlines() if l.startswith("ERROR")]
    if proc.returncode != 0 or errors:
        raise LammpsError(f"{deck.name} stopped (exit status {proc.returncode})"
                          + (f": {errors[0]}" if errors else f"; see {logpath}"))
    line = progress.line() if not a.quiet else None
    line = line.split("  ETA")[0] if line else line
    print(f"  done in {_duration(time.monotonic() - t0)}" + (f": {line}" if line else ""), flush=True)


if __name__ == "__main__":
    from ..base.cliutil import guarded
    guarded(main, prog="python -m meltable_post.drivers.run")
