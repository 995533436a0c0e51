"""Compare two lmp_meltable executables trajectory for trajectory.

Runs the same decks with each executable and reports whether their outputs
are byte-identical: the stock-equivalence deck (examples/stock_shear/in.shear
with `gran model meltable`, 4,000 steps) and the fault shear cell
(examples/shear_cell/in.shear_cell, the quick packing, bond springs on and
sigma_U = 0.0005 E so that bonds form and break, through its first slip with
melting), each on 1 and 2 MPI ranks.  Compared: the final per-atom state
(positions, velocities, spins, temperature, melt thickness, all at %.17g) and
the thermo output (%.15g).  Used to show that a restructure changes no
trajectory (docs/architecture.md).

    python3 bench/bit_identity.py --reference OLD_LMP --candidate NEW_LMP [--steps 300000] [--out DIR]

With --reference-dir, a directory of reference outputs written earlier by
this script (same --steps) is reused instead of rerunning the reference.
Prints one line per case; exit status 1 if any differs.
"""
from __future__ import annotations

import argparse
import filecmp
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "post"))

from meltable_post.base.launch import REPO  # noqa: E402
from meltable_post.drivers.run import run_deck  # noqa: E402
from meltable_post.drivers.packing import shear_cell  # noqa: E402
from meltable_post.drivers.params import deck_variables, shear_cell_params  # noqa: E402

STOCK = REPO / "examples" / "stock_shear"
CELL = REPO / "examples" / "shear_cell" / "in.shear_cell"
FINAL = REPO / "tests" / "decks" / "in.final_state"


def thermo_rows(log: Path) -> list[str]:
    """The thermo lines of a log (header and rows), without timings."""
    out, inside = [], False
    for line in log.read_text(errors="replace").splitlines():
        w = line.split()
        if w and w[0] == "Step":
            inside = True
        elif w and w[0] == "Loop":
            inside = False
        if inside:
            out.append(line)
    return out


def prepare(wd: Path, seed: int):
    geo = shear_cell(str(wd / "shear.data"), seed=seed)
    run_deck(STOCK / "in.prepare", 1, wd, {"deckdir": STOCK, "area": geo["area"], "ntop": geo["n_wall"],
                                           "data": "shear.data", "prepared": "prepared.data"},
             log="log.prepare")
    return geo


def run_cases(exe: str, wd: Path, steps: int, cell_deck: Path = CELL) -> list[str]:
    os.environ["MELTABLE_LMP"] = exe
    wd.mkdir(parents=True, exist_ok=True)
    names = []
    # stock-equivalence deck
    geo = prepare(wd, seed=7)
    common = {"deckdir": STOCK, "area": geo["area"], "ntop": geo["n_wall"]}
    for n in (1, 2):
        tag = f"stock_equivalence.np{n}"
        run_deck(FINAL, n, wd, dict(common, deck=STOCK / "in.shear", data="prepared.data", model="meltable",
                                    nshear=4000, thermo_every=500, state=f"{tag}.state",
                                    contacts=f"{tag}.contacts"), log=f"{tag}.log")
        names.append(tag)
    # the shear cell with bonds that form and break, through melting
    cell = wd / "cell"
    cell.mkdir(exist_ok=True)
    prepare(cell, seed=3)
    p = shear_cell_params(G=1.0, M=0.8, h_over_delta=0.3, h=6.6, eta=1e-5, latent_factor=1.0,
                          max_melt_depth=0.9, bond_strength_fraction=0.0005, bond_springs="on")
    (cell / "params.in").write_text(deck_variables(p, steps, 1000, steps))
    for n in (1, 2):
        tag = f"shear_cell.np{n}"
        # restart_every 0: one run, as the deck ran before it had restart files
        run_deck(cell_deck, n, cell, {"data": "prepared.data", "params": "params.in", "out": tag,
                                      "restart_every": 0}, log=f"{tag}.log")
        names.append("cell/" + tag)
    return names


def compare(ref: Path, new: Path, names: list[str]) -> bool:
    same_all = True
    for name in names:
        checks = []
        for suffix in (".state", ".grains"):
            a, b = ref / (name + suffix), new / (name + suffix)
            if a.exists() or b.exists():
                checks.append((suffix, a.exists() and b.exists() and filecmp.cmp(a, b, shallow=False)))
        checks.append(("thermo", thermo_rows(ref / (name + ".log")) == thermo_rows(new / (name + ".log"))))
        ok = all(c[1] for c in checks)
        same_all &= ok
        print(f"{name:32s} {'identical' if ok else 'DIFFERENT'}  " +
              " ".join(f"{k}:{'=' if v else 'x'}" for k, v in checks))
    return same_all


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--reference", help="the executable before the change")
    ap.add_argument("--reference-dir", help="outputs of an earlier --reference run (reused)")
    ap.add_argument("--candidate", required=True, help="the executable after the change")
    ap.add_argument("--steps", type=int, default=300000, help="shear-cell steps (default 300000)")
    ap.add_argument("--out", default="build/bit-identity", help="work directory")
    ap.add_argument("--cell-deck", default=str(CELL),
                    help="shear-cell deck both executables run (default: examples/shear_cell/in.shear_cell; "
                         "give the older deck when the change adds deck keywords)")
    a = ap.parse_args(argv)
    out = Path(a.out).resolve()
    if a.reference_dir:
        ref = Path(a.reference_dir).resolve()
        names = [f"stock_equivalence.np{n}" for n in (1, 2)] + [f"cell/shear_cell.np{n}" for n in (1, 2)]
    elif a.reference:
        ref = out / "reference"
        names = run_cases(a.reference, ref, a.steps, Path(a.cell_deck))
    else:
        ap.error("give --reference or --reference-dir")
    new = out / "candidate"
    run_cases(a.candidate, new, a.steps, Path(a.cell_deck))
    return 0 if compare(ref, new, names) else 1


if __name__ == "__main__":
    sys.exit(main())
