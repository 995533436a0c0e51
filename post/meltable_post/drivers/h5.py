"""One HDF5 file per run, and an XDMF file beside it for ParaView.

    meltable h5 RUN_DIR [--out FILE.h5]       (python -m meltable_post.drivers.h5)

RUN_DIR is a run folder: examples/quick/out, a sweep point, any folder with
the output of examples/shear_cell/in.shear_cell.  What it holds is found by
content, every column read by the NAME in its header:

- grain dumps (`dump custom`, plain or gzipped: meltable_post.readers.dump), every
  snapshot of every such file, by step (a later file wins a step);
- `dump local` files (e.g. bonds or contacts from compute pair/gran/local);
- the bond events file of fix melt/layer (`bond_events FILE`; header
  `# step time tag1 tag2 x y z mode`);
- the thermo of the run's logs: log.cell then log.resume1, log.resume2, ...
  (a continuation replaces the rows from its first step on), else every
  file `log.*` with thermo; `--log` names them;
- params.in (and params.json of a sweep point).

Layout of the HDF5 file (default RUN_DIR/run.h5):

    /                    attrs: format, code_version (git describe of the
                         repository, else the package version),
                         liggghts_version, run_dir, sources (JSON list)
    /params              attrs: each `variable NAME equal VALUE` of
                         params.in; params_in (its text), params_json
    /grains/steps        (n_snap,) int64;  /grains/time  (n_snap,) float
    /grains/<step>/      one group per snapshot, <step> with 12 digits:
        id, type                       (n,) int64
        position, velocity             (n, 3)  from x y z, vx vy vz
        radius                         (n,)    radius (or diameter / 2)
        temperature                    (n,)    f_Temp
        melt_thickness                 (n,)    f_meltThickness
        cluster_id                     (n,)    compute cluster/bond (--cluster-column)
        columns/<name>                 every other column under its dump name
    /local/<file>/<step>/<name>        dump local columns by name
    /bond_events/        step, tag1, tag2 (int64), time, position (n, 3),
                         mode (strings: formed, melted, tension, shear)
    /thermo/<name>       the joined thermo series, one dataset per header
                         key (meltable_post.readers.logfile); attr `output` names a
                         fix output ("melt/layer melt_fraction") where the
                         log's `fix` lines tell the style of the column's ID

The grains' time is the thermo's Time at the snapshot's step (interpolated),
else step * dt of params.in.  The file is written as FILE.part and renamed
when complete; then FILE.xmf (XDMF 3) is written the same way: a temporal
collection of point grids (Polyvertex) with the grains' fields as point
attributes, and the bond events as points.  In ParaView: File > Open
run.xmf (reader "XDMF Reader"), Apply, then a Glyph filter (sphere, scale
by radius) and colour by temperature.
"""
from __future__ import annotations

import json
import re
import subprocess
import sys
import time
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from ..base import atomic
from ..readers import dump as dump_mod
from ..base.launch import REPO
from ..readers.logfile import join_blocks, read_thermo
from ..readers.outputs import STYLE_TABLES

FORMAT = "meltable-h5 1"
# field of the HDF5 file -> dump custom column names (first found wins)
GRAIN_VECTORS = {
    "position": (("x", "y", "z"), ("xu", "yu", "zu")),
    "velocity": (("vx", "vy", "vz"),),
}
GRAIN_SCALARS = {
    "id": ("id",),
    "type": ("type",),
    "radius": ("radius",),
    "temperature": ("f_Temp",),
    "melt_thickness": ("f_meltThickness",),
}
INTEGER_FIELDS = ("id", "type", "cluster_id")
# compute cluster/bond per-atom output, under the IDs meltable_post.analysis.regime reads
CLUSTER_COLUMNS = ("c_cl", "c_clus", "c_cb", "c_cluster", "c_clusters")
BOND_EVENTS_HEADER = "# step time tag1 tag2 x y z mode"


class H5Error(ValueError):
    pass


# ---------------------------------------------------------------- finding the run's files

def _head(path: Path, n: int = 256) -> str:
    try:
        with dump_mod._open_text(path) as fh:
            return fh.read(n)
    except (OSError, UnicodeDecodeError, EOFError):
        return ""


def classify(path: Path) -> str | None:
    """'dump', 'log', 'bond_events' or None, from the first lines of `path`."""
    if not path.is_file() or path.suffix in (".h5", ".xmf", ".part", ".png", ".json", ".csv"):
        return None
    head = _head(path)
    if head.startswith("ITEM: TIMESTEP"):
        return "dump"
    if head.startswith("LIGGGHTS (") or head.startswith("LAMMPS ("):
        return "log"
    if head.startswith("# bond events") and BOND_EVENTS_HEADER in head:
        return "bond_events"
    return None


def run_logs(run_dir: Path, found: list[Path]) -> list[Path]:
    """The logs of the run: log.cell, log.resume<k> in order, else every log."""
    names = {p.name: p for p in found}
    if "log.cell" in names:
        resumes = sorted((int(m.group(1)), p) for p in found if (m := re.fullmatch(r"log\.resume(\d+)", p.name)))
        return [names["log.cell"]] + [p for _, p in resumes]
    return sorted(found)


def code_version() -> str:
    """git describe of the repository holding this package, else its version."""
    if (REPO / ".git").exists():
        try:
            out = subprocess.run(["git", "-C", str(REPO), "describe", "--always", "--dirty", "--tags"],
                                 capture_output=True, text=True, timeout=20)
            if out.returncode == 0 and out.stdout.strip():
                return "git " + out.stdout.strip()
        except (OSError, subprocess.SubprocessError):
            pass
    from ..base.version import version
    return "meltable-post " + version()


# ---------------------------------------------------------------- reading

def join_thermo(logs: list[Path]) -> dict:
    """The thermo blocks of `logs` joined: a block starting at step s
    replaces the rows at steps >= s before it.  Only the blocks with the
    columns of the last log's last block count (the run, not a preparation
    in the same log)."""
    blocks = [b for log in logs for b in read_thermo(str(log)) if "Step" in b and b.nrows]
    if not blocks:
        return {}
    return join_blocks(blocks, blocks[-1].keys())


def fix_styles_in_logs(logs: list[Path]) -> dict:
    """Fix ID -> style from the `fix ID group style ...` lines the logs echo."""
    styles = {}
    for log in logs:
        for line in open(log, errors="replace"):
            w = line.split()
            if len(w) >= 4 and w[0] == "fix":
                styles[w[1]] = w[3]
    return styles


def output_names(columns, styles: dict) -> dict:
    """Thermo key 'ID[n]' -> 'style name' of the package's fix outputs."""
    by_style = STYLE_TABLES
    out = {}
    for col in columns:
        m = re.fullmatch(r"(\w+)\[(\d+)\]", col)
        if m and styles.get(m.group(1)) in by_style:
            table = by_style[styles[m.group(1)]]
            n = int(m.group(2))
            if 1 <= n <= len(table.names):
                out[col] = f"{table.style} {table.names[n - 1]}"
    return out


def read_bond_events(path: Path) -> dict:
    """The bond events file of fix melt/layer, by the names of its header line."""
    names = None
    rows = []
    with dump_mod._open_text(path) as fh:
        for line in fh:
            if line.startswith("#"):
                words = line[1:].split()
                if words[:1] == ["step"]:
                    names = words
                continue
            if line.strip():
                rows.append(line.split())
    if names is None:
        raise H5Error(f"{path}: no '# step ...' header line")
    for k, r in enumerate(rows):
        if len(r) != len(names):
            raise H5Error(f"{path}: line {k + 1} of events has {len(r)} fields, the header {len(names)}")
    cols = {n: [r[i] for r in rows] for i, n in enumerate(names)}
    need = ("step", "time", "tag1", "tag2", "x", "y", "z", "mode")
    missing = [n for n in need if n not in cols]
    if missing:
        raise H5Error(f"{path}: bond events lack the column(s) {', '.join(missing)}")
    return {
        "step": np.array(cols["step"], dtype=np.int64),
        "time": np.array(cols["time"], dtype=float),
        "tag1": np.array(cols["tag1"], dtype=np.int64),
        "tag2": np.array(cols["tag2"], dtype=np.int64),
        "position": np.array([cols["x"], cols["y"], cols["z"]], dtype=float).T.reshape(-1, 3),
        "mode": np.array(cols["mode"], dtype="S"),
    }


def grain_fields(snap: dump_mod.Snapshot, cluster_column: str | None) -> tuple[dict, dict]:
    """(named fields, other columns) of one dump custom snapshot."""
    fields, used = {}, set()
    for name, options in GRAIN_VECTORS.items():
        for cols in options:
            if all(c in snap for c in cols):
                fields[name] = snap.cols(*cols)
                used.update(cols)
                break
    for name, options in GRAIN_SCALARS.items():
        for c in options:
            if c in snap:
                fields[name] = snap[c]
                used.add(c)
                break
    if "radius" not in fields and "diameter" in snap:
        fields["radius"] = 0.5 * snap["diameter"]
        used.add("diameter")
    candidates = (cluster_column,) if cluster_column else CLUSTER_COLUMNS
    for c in candidates:
        if c in snap:
            fields["cluster_id"] = snap[c]
            used.add(c)
            break
    else:
        if cluster_column:
            raise H5Error(f"dump at step {snap.step} has no column '{cluster_column}' (--cluster-column; "
                          f"columns: {' '.join(snap.columns)})")
    for name in INTEGER_FIELDS:
        if name in fields:
            fields[name] = np.rint(fields[name]).astype(np.int64)
    others = {c: snap[c] for c in snap.columns if c not in used}
    return fields, others


# ---------------------------------------------------------------- progress bar

class Bar:
    """A progress bar on stderr: redrawn in place on a terminal, else a line
    every 10 %."""

    def __init__(self, total: int, label: str, quiet: bool = False):
        self.total, self.label, self.quiet = max(total, 1), label, quiet
        self.tty = sys.stderr.isatty()
        self.t0, self.last_decile = time.monotonic(), -1

    def update(self, done: int):
        if self.quiet:
            return
        frac = min(done / self.total, 1.0)
        bar = "#" * int(30 * frac) + "." * (30 - int(30 * frac))
        elapsed = time.monotonic() - self.t0
        eta = f", ETA {elapsed * (1 - frac) / frac:.0f} s" if 0 < frac < 1 else ""
        text = f"[h5] {self.label} [{bar}] {done}/{self.total}{eta}"
        if self.tty:
            sys.stderr.write("\r" + text + ("\n" if done >= self.total else ""))
            sys.stderr.flush()
        elif int(10 * frac) > self.last_decile:
            self.last_decile = int(10 * frac)
            print(text, file=sys.stderr, flush=True)


# ---------------------------------------------------------------- writing

def _step_name(step: int) -> str:
    return f"{step:012d}"


def _write(tmp, run_dir, kinds, logs, grains, local, thermo, p, params_in, steps, times, liggghts,
           cluster_column, quiet):
    import h5py
    with h5py.File(tmp, "w") as h5:
        h5.attrs["format"] = FORMAT
        h5.attrs["code_version"] = code_version()
        h5.attrs["liggghts_version"] = liggghts
        h5.attrs["run_dir"] = str(run_dir.resolve())
        h5.attrs["sources"] = json.dumps([str(x.name) for x in kinds["dump"] + logs + kinds["bond_events"]])
        h5.attrs["created"] = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
        gp = h5.create_group("params")
        for k, v in p.items():
            gp.attrs[k] = v
        if params_in.is_file():
            gp.attrs["params_in"] = params_in.read_text()
        if (run_dir / "params.json").is_file():
            gp.attrs["params_json"] = (run_dir / "params.json").read_text()
        gg = h5.create_group("grains")
        gg.create_dataset("steps", data=steps)
        gg.create_dataset("time", data=times)
        gg["time"].attrs["from"] = ("thermo Time at the step" if thermo and "Time" in thermo
                                    else "step * dt" if "dt" in p else "step (no time known)")
        bar = Bar(len(steps), "writing grains", quiet)
        for k, step in enumerate(steps):
            fields, others = grain_fields(grains[int(step)], cluster_column)
            g = gg.create_group(_step_name(int(step)))
            g.attrs["step"], g.attrs["time"] = int(step), float(times[k])
            g.attrs["box"] = grains[int(step)].box
            for name, arr in fields.items():
                g.create_dataset(name, data=arr, compression="gzip", compression_opts=4)
            gc = g.create_group("columns")
            for name, arr in others.items():
                gc.create_dataset(name.replace("/", "_"), data=arr, compression="gzip", compression_opts=4)
            bar.update(k + 1)
        if local:
            gl = h5.create_group("local")
            for fname, snaps in local.items():
                gf = gl.create_group(fname)
                for step, s in sorted(snaps.items()):
                    g = gf.create_group(_step_name(step))
                    g.attrs["step"] = step
                    for c in s.columns:
                        g.create_dataset(c.replace("/", "_"), data=s[c])
        if kinds["bond_events"]:
            ev = [read_bond_events(f) for f in kinds["bond_events"]]
            ge = h5.create_group("bond_events")
            ge.attrs["files"] = json.dumps([f.name for f in kinds["bond_events"]])
            for name in ev[0]:
                ge.create_dataset(name, data=np.concatenate([e[name] for e in ev]))
        if thermo:
            gt = h5.create_group("thermo")
            gt.attrs["logs"] = json.dumps([str(l.name) for l in logs])
            names = output_names(thermo, fix_styles_in_logs(logs))
            for name, arr in thermo.items():
                d = gt.create_dataset(name.replace("/", "_"), data=arr)
                if name in names:
                    d.attrs["output"] = names[name]


def read_dumps(paths, quiet=False) -> tuple[dict, dict]:
    """Grain snapshots by step and local dumps by file and step (a later file wins a step)."""
    grains: dict[int, dump_mod.Snapshot] = {}
    local: dict[str, dict[int, dump_mod.Snapshot]] = {}
    bar = Bar(len(paths), "reading dumps", quiet)
    for k, path in enumerate(paths):
        for s in dump_mod.read_dump(path):
            if s.kind == "ATOMS":
                grains[s.step] = s.sorted_by("id") if "id" in s else s
            else:
                local.setdefault(path.name, {})[s.step] = s
        bar.update(k + 1)
    return grains, local


def convert(run_dir, out=None, logs=None, cluster_column=None, quiet=False) -> tuple[Path, Path]:
    """Write RUN_DIR's HDF5 file and its XDMF file; returns their paths."""
    import h5py  # noqa: F401  (fails early, before any reading, when h5py is missing)
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise H5Error(f"run folder {run_dir} not found")
    out = Path(out) if out else run_dir / "run.h5"
    kinds: dict[str, list[Path]] = {"dump": [], "log": [], "bond_events": []}
    for p in sorted(run_dir.iterdir()):
        kind = classify(p)
        if kind:
            kinds[kind].append(p)
    if logs is not None:
        logs = [Path(l) for l in logs]
        for l in logs:
            if not l.is_file():
                raise H5Error(f"log {l} not found (--log)")
    else:
        logs = run_logs(run_dir, kinds["log"])
    if not kinds["dump"] and not logs:
        raise H5Error(f"{run_dir}: no dump, no log with thermo: nothing to convert")

    grains, local = read_dumps(kinds["dump"], quiet)
    thermo = join_thermo(logs) if logs else {}
    p = {}
    params_in = run_dir / "params.in"
    if params_in.is_file():
        from ..readers.paramfile import read_params
        p = read_params(params_in)
    steps = np.array(sorted(grains), dtype=np.int64)
    if thermo and "Time" in thermo and len(thermo["Step"]) > 1:
        times = np.interp(steps, thermo["Step"], thermo["Time"])
    elif "dt" in p:
        times = steps * p["dt"]
    else:
        times = steps.astype(float)

    liggghts = open(logs[0], errors="replace").readline().strip() if logs else ""
    with atomic.replacing(out, out.name + ".part") as tmp:
        _write(tmp, run_dir, kinds, logs, grains, local, thermo, p, params_in, steps, times, liggghts,
               cluster_column, quiet)
    xmf = out.with_suffix(".xmf")
    atomic.write_text(xmf, xdmf(out))
    return out, xmf


# ---------------------------------------------------------------- XDMF

def _data_item(h5name: str, path: str, shape, dtype) -> str:
    kind = "Int" if np.issubdtype(dtype, np.integer) else "Float"
    dims = " ".join(str(n) for n in shape)
    return (f'<DataItem Dimensions="{dims}" NumberType="{kind}" Precision="{dtype.itemsize}" '
            f'Format="HDF">{h5name}:{path}</DataItem>')


def xdmf(h5_path) -> str:
    """The XDMF 3 text describing the grains (and bond events) of an HDF5
    file written by convert(): one point grid per snapshot, in time."""
    import h5py
    h5_path = Path(h5_path)
    name = h5_path.name
    parts = ['<?xml version="1.0" ?>', '<Xdmf Version="3.0">', " <Domain>"]
    with h5py.File(h5_path, "r") as h5:
        gg = h5["grains"]
        parts.append('  <Grid Name="grains" GridType="Collection" CollectionType="Temporal">')
        for step, t in zip(gg["steps"][:], gg["time"][:]):
            g = gg[_step_name(int(step))]
            if "position" not in g:
                continue
            n = g["position"].shape[0]
            base = f"/grains/{_step_name(int(step))}"
            parts += [f'   <Grid Name="step {int(step)}" GridType="Uniform">',
                      f'    <Time Value="{float(t)!r}"/>',
                      f'    <Topology TopologyType="Polyvertex" NumberOfElements="{n}" NodesPerElement="1"/>',
                      '    <Geometry GeometryType="XYZ">',
                      "     " + _data_item(name, base + "/position", (n, 3), g["position"].dtype),
                      "    </Geometry>"]
            attrs = [(k, g[k]) for k in g if k != "position" and isinstance(g[k], h5py.Dataset)]
            attrs += [(k, g["columns"][k]) for k in g["columns"]]
            for k, d in attrs:
                if d.shape[:1] != (n,) or d.ndim > 2 or (d.ndim == 2 and d.shape[1] != 3):
                    continue
                kind = "Vector" if d.ndim == 2 else "Scalar"
                parts += [f'    <Attribute Name={quoteattr(k)} AttributeType="{kind}" Center="Node">',
                          "     " + _data_item(name, d.name, d.shape, d.dtype), "    </Attribute>"]
            parts.append("   </Grid>")
        parts.append("  </Grid>")
        if "bond_events" in h5 and len(h5["bond_events/step"]):
            ge = h5["bond_events"]
            n = len(ge["step"])
            parts += ['  <Grid Name="bond_events" GridType="Uniform">',
                      f'   <Topology TopologyType="Polyvertex" NumberOfElements="{n}" NodesPerElement="1"/>',
                      '   <Geometry GeometryType="XYZ">',
                      "    " + _data_item(name, "/bond_events/position", (n, 3), ge["position"].dtype),
                      "   </Geometry>"]
            for k in ("step", "time", "tag1", "tag2"):
                parts += [f'   <Attribute Name="{k}" AttributeType="Scalar" Center="Node">',
                          "    " + _data_item(name, f"/bond_events/{k}", (n,), ge[k].dtype), "   </Attribute>"]
            parts.append("  </Grid>")
    parts += [" </Domain>", "</Xdmf>"]
    return "\n".join(parts) + "\n"


# ---------------------------------------------------------------- command line

def main(argv=None):
    from ..base.cliutil import ArgumentParser
    ap = ArgumentParser(prog="python -m meltable_post.drivers.h5",
                        description="one HDF5 file of a run folder (grains over time, bonds and bond events, "
                                    "the thermo series, parameters and code version) and an XDMF file beside "
                                    "it for ParaView",
                        epilog="example: meltable h5 examples/quick/out      (writes out/run.h5, out/run.xmf)\n"
                               "ParaView: open run.xmf with the XDMF Reader, Apply, Glyph (sphere, scale by "
                               "radius), colour by temperature")
    ap.add_argument("run_dir", metavar="RUN_DIR", help="folder with the run's dumps, logs and params.in")
    ap.add_argument("--out", help="HDF5 file to write (default RUN_DIR/run.h5; the XDMF file gets .xmf)")
    ap.add_argument("--log", action="append", metavar="LOG",
                    help="the run's log(s), in order (default: log.cell, log.resume1, ... else every log.*)")
    ap.add_argument("--cluster-column", metavar="NAME",
                    help="dump column of the cluster id (default: the first of " + ", ".join(CLUSTER_COLUMNS) + ")")
    ap.add_argument("--quiet", action="store_true", help="no progress bar")
    a = ap.parse_args(argv)
    try:
        out, xmf = convert(a.run_dir, a.out, a.log, a.cluster_column, a.quiet)
    except ImportError as err:
        raise RuntimeError(f"h5py is needed ({err}); pip install h5py, or run scripts/setup.sh") from None
    print(f"wrote {out} and {xmf}")


if __name__ == "__main__":
    from ..base.cliutil import guarded
    guarded(main, prog="python -m meltable_post.drivers.h5")
