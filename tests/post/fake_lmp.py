#!/usr/bin/env python3
"""A stand-in for lmp_meltable in the sweep tests (no LIGGGHTS): it follows
the command line and the few deck commands the sweep relies on, and writes a
constructed cyclic series (synthetic.py) as the thermo of the log.

- `write_data X` in the deck: writes the data file X (packing preparation);
- `include ${params}`: reads kd, vd, nsteps, thermo_every from it;
- the sweep's chunked run (step+N up to final, write_restart prefix.${sweep_now}):
  writes prefix.<step> (holding the step) every N steps and at the end;
- examples/shear_cell/in.shear_cell's own chunks (restart_every, default nsteps/4
  in thermo rows): writes ${out}.restart.<step> likewise, up to nsteps;
- `read_restart F`: starts at the step held in F ("ERROR: Invalid restart file" if unreadable;
  in examples/shear_cell/in.shear_cell only with `-var resume 1`);
- `run N` / `run N upto`.
Environment: FAKE_LMP_DIE_POINT (folder name) + FAKE_LMP_DIE_AT_STEP: that point
is killed (SIGKILL) once at that step (marker file .died); FAKE_LMP_ERROR_POINT
+ FAKE_LMP_ERROR_AT_STEP: that point stops with a LIGGGHTS-like ERROR line;
FAKE_LMP_FULL_DISK_POINT + FAKE_LMP_FULL_DISK_AT_STEP (a restart step): the disk
fills once while that restart file is written: it is left short, with no checksum,
and the run stops with fix 4's ERROR line (marker file .full);
FAKE_LMP_CALLS: a file that gets one line per invocation (cwd and deck).
"""
import hashlib
import os
import re
import signal
import sys
import time
from pathlib import Path

# run by its #! line, this may be a python3 without numpy: then the tests' interpreter
# (MELTABLE_PYTHON: set by ctest and by tests/post/conftest.py) runs it instead
# (a venv's python is a link to the system's: compare the paths as given, and re-run once)
try:
    import numpy  # noqa: F401
except ImportError:
    _py = os.environ.get("MELTABLE_PYTHON")
    if _py and not os.environ.get("FAKE_LMP_REEXEC"):
        os.environ["FAKE_LMP_REEXEC"] = "1"
        os.execv(_py, [_py, __file__] + sys.argv[1:])
    raise

sys.path.insert(0, str(Path(__file__).resolve().parent))
import synthetic  # noqa: E402


def main(argv):
    args = {"var": {}}
    k = 0
    while k < len(argv):
        if argv[k] == "-var":
            args["var"][argv[k + 1]] = argv[k + 2]
            k += 3
        else:
            args[argv[k].lstrip("-")] = argv[k + 1]
            k += 2
    var = dict(args["var"])
    cwd = Path.cwd()
    if os.environ.get("FAKE_LMP_CALLS"):
        with open(os.environ["FAKE_LMP_CALLS"], "a") as fh:
            fh.write(f"{cwd.name} {args['in']}\n")
    deck = Path(args["in"]).read_text()
    log = open(args.get("log", "log.lammps"), "w")

    def subst(text):
        return re.sub(r"\$\{(\w+)\}", lambda m: str(var[m.group(1)]), text)

    for line in deck.splitlines():
        words = line.split()
        if not words or words[0].startswith("#"):
            continue
        if words[0] == "variable" and words[2] in ("index", "equal") and words[1] not in var:
            var[words[1]] = words[3]
    if "write_data" in deck:
        Path(subst(re.search(r"write_data\s+(\S+)", deck).group(1))).write_text("fake prepared data\n")
        log.write("Loop time of 0.1 on 1 procs\n")
        return 0
    for line in Path(var["params"]).read_text().splitlines():
        m = re.match(r"variable\s+(\w+)\s+(?:equal|index)\s+(\S+)", line)
        if m:
            var.setdefault(m.group(1), m.group(2))
    nsteps, every = int(float(var["nsteps"])), int(float(var["thermo_every"]))
    start = 0
    m = re.search(r"^\s*read_restart\s+(\S+)", deck, re.M)
    if m and re.search(r"^\s*label\s+resume_from_restart", deck, re.M) and int(float(var.get("resume", 0))) <= 0:
        m = None                   # examples/shear_cell/in.shear_cell reads a restart file only with resume 1
    if m:
        try:
            start = int(Path(subst(m.group(1))).read_text())
        except ValueError:
            log.write("ERROR: Invalid restart file (fake_lmp)\n")
            return 1
    chunked = re.search(r"sweep_end equal step\+(\S+)\n.*sweep_end equal (\S+)\"", deck)   # the sweep's chunks
    if chunked:
        r_every, final = int(float(subst(chunked.group(1)))), int(float(subst(chunked.group(2))))
        r_prefix = subst(re.search(r"write_restart\s+(\S+)", deck).group(1).replace("${sweep_now}", "*"))
    elif "chunk_end equal step+${restart_every}" in deck:          # the deck's own chunks, up to nsteps
        final = nsteps
        try:
            r_every = int(float(var["restart_every"]))
        except ValueError:                                           # its default: nsteps/4, thermo rows
            r_every = nsteps // 4 // every * every
        r_prefix = subst("${out}.restart.*")
    else:
        run = re.findall(r"^\s*run\s+(\S+)(\s+upto)?", deck, re.M)[-1]
        final = int(float(subst(run[0]))) if run[1] else start + int(float(subst(run[0])))
        r_every, r_prefix = 0, None
    cols = synthetic.series("cyclic", final + 1, float(var["kd"]), float(var["vd"]))
    die = os.environ.get("FAKE_LMP_DIE_POINT") == cwd.name and not (cwd / ".died").exists()
    err = os.environ.get("FAKE_LMP_ERROR_POINT") == cwd.name
    full = os.environ.get("FAKE_LMP_FULL_DISK_POINT") == cwd.name and not (cwd / ".full").exists()
    log.write(synthetic.log_text(cols, rows=[]).split("\nLoop")[0] + "\n")
    for step in range(start, final + 1):
        if step % every == 0:
            log.write(synthetic.log_text(cols, rows=[step]).splitlines()[4] + "\n")
            if os.environ.get("FAKE_LMP_ROW_SECONDS"):          # a slow run, for progress lines
                log.flush()
                time.sleep(float(os.environ["FAKE_LMP_ROW_SECONDS"]))
        if r_every and step > start and (step % r_every == 0 or step == final):
            rf = Path(r_prefix.replace("*", str(step)))
            if full and step == int(os.environ["FAKE_LMP_FULL_DISK_AT_STEP"]):
                (cwd / ".full").write_text("")
                rf.write_text(f"{step}"[:1])
                log.write(f"ERROR on proc 0: Cannot write restart file {rf.name}: the disk is full or the file "
                          "cannot be written (fake_lmp)\n")
                return 1
            rf.write_text(f"{step}\n")
            if "sha256sum" in deck:                              # the chunked run's checksum line
                digest = hashlib.sha256(rf.read_bytes()).hexdigest()
                rf.with_name(rf.name + ".sha256").write_text(f"{digest}  {rf.name}\n")
        if die and step == int(os.environ["FAKE_LMP_DIE_AT_STEP"]):
            (cwd / ".died").write_text("")
            log.flush()
            os.kill(os.getpid(), signal.SIGKILL)
        if err and step == int(os.environ["FAKE_LMP_ERROR_AT_STEP"]):
            log.write("ERROR: Lost atoms: original 100 current 99 (fake_lmp)\n")
            return 1
    log.write(f"Loop time of 1.0 on 1 procs for {final - start} steps with 100 atoms\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
