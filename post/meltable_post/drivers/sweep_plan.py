"""The plan of a (G, M) sweep (meltable_post.sweep), written before anything
runs: each point's deck variables, C1-C3 and length, its folder (params.json,
params.in, in.cell: examples/shear_cell/in.shear_cell with its run in chunks
that each end with a restart file, in.resume: the deck that continues it
from one), the packings of each size and cell, and the predicted cost of the
plan (--estimate, meltable_post.analysis.cost)."""
from __future__ import annotations

import itertools
import json
import re
from pathlib import Path

from ..analysis.conditions import conditions
from ..analysis.cost import estimate_lines, point_core_seconds
from ..base import atomic
from ..base.launch import REPO
from . import params as params_mod
from .run import periodic_prepare_variables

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


def option_value(text: str):
    try:
        return int(text)
    except ValueError:
        try:
            return float(text)
        except ValueError:
            return text


def option_pairs(items, option):
    out = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        if not sep or not name:
            raise SweepError(f"sweep run: {option} '{item}': expected NAME=VALUE")
        out[name] = option_value(value)
    return out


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


def packing_dir(sweep_dir: Path, size: str, cell: str = "walls", seed: int | None = None) -> Path:
    name = f"packing_{size}" if cell == "walls" else f"packing_{cell}_{size}"
    return sweep_dir / (name + (f"_seed{seed}" if seed is not None else ""))


def packing_deck(pack: Path, size: str, cell: str, seed: int | None = None) -> tuple[Path, dict]:
    """Write the loose packing into pack (the size's, or with another seed); the preparation
    deck and its variables."""
    from .packing import periodic_cell, shear_cell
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
    from .packing import read_box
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


# the prepared packings' geometry (h, L_x L_z), for --estimate before a packing exists
NOMINAL_GEOMETRY = {("periodic", "quick"): {"h": 6.58, "area": 50.0},
                    ("periodic", "paper"): {"h": 16.79, "area": 288.0}}


def estimate(a) -> list[str]:
    """--estimate: the predicted core-hours of each point and of the sweep (meltable_post.analysis.cost),
    from its plan alone: nothing is prepared, written or run."""
    overrides, variables = option_pairs(a.set, "--set"), option_pairs(a.var, "--var")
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
