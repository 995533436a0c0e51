"""Rank-independent initial states written as LIGGGHTS data files (and
read back: read_atoms).

`random()` in a LIGGGHTS atom variable draws per MPI rank, so decks that must
give the same result on 1 and N ranks read their grains from a data file
written here (numpy generator, reproducible by seed).

Atom types of a shear cell: 1 = gouge, 2 = bottom wall, 3 = top wall.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

D_MIN, D_MAX = 0.8, 1.0   # gouge grain diameters, uniform in [D_MIN, D_MAX] (the grain's d = 1 is the unit)
CELLS = ("walls", "periodic")   # the shear cells: between two walls of grains, or the paper's periodic one


@dataclass
class Grain:
    type: int
    diameter: float
    density: float
    x: float
    y: float
    z: float


def write_data(path: str, grains: list[Grain], box: tuple[tuple[float, float], ...],
               ntypes: int, title: str = "meltable data file",
               velocities: list[tuple[float, ...]] | None = None,
               tilt: tuple[float, float, float] | None = None) -> None:
    """Write an `atom_style granular` data file (id type diameter density x y z),
    with an optional Velocities section (vx vy vz omegax omegay omegaz per grain);
    tilt (xy, xz, yz) makes the box triclinic."""
    (xlo, xhi), (ylo, yhi), (zlo, zhi) = box
    with open(path, "w") as fh:
        fh.write(f"{title}\n\n{len(grains)} atoms\n{ntypes} atom types\n\n")
        fh.write(f"{float(xlo)!r} {float(xhi)!r} xlo xhi\n{float(ylo)!r} {float(yhi)!r} ylo yhi\n"
                 f"{float(zlo)!r} {float(zhi)!r} zlo zhi\n")
        if tilt is not None:
            fh.write(" ".join(repr(float(t)) for t in tilt) + " xy xz yz\n")
        fh.write("\n")
        fh.write("Atoms\n\n")
        for k, g in enumerate(grains, start=1):
            vals = " ".join(repr(float(v)) for v in (g.diameter, g.density, g.x, g.y, g.z))
            fh.write(f"{k} {g.type} {vals}\n")
        if velocities is not None:
            if len(velocities) != len(grains):
                raise ValueError("one velocity row per grain")
            fh.write("\nVelocities\n\n")
            for k, row in enumerate(velocities, start=1):
                fh.write(f"{k} " + " ".join(repr(float(v)) for v in row) + "\n")


def read_atoms(path: str) -> dict:
    """The Atoms section of a data file (as write_data writes it, or
    LIGGGHTS's write_data): {id: row of id type diameter density x y z}."""
    lines = open(path).read().splitlines()
    start = next(k for k, l in enumerate(lines) if l.startswith("Atoms")) + 2
    rows = []
    for l in lines[start:]:
        if not l.strip():
            break
        rows.append([float(w) for w in l.split()[:7]])
    a = np.array(rows)
    return {int(r[0]): r for r in a}


def read_box(path: str) -> dict:
    """The box edges of a data file's header: {"lx": .., "ly": .., "lz": ..}."""
    box = {}
    for line in open(path):
        w = line.split()
        if len(w) == 4 and w[2:] in (["xlo", "xhi"], ["ylo", "yhi"], ["zlo", "zhi"]):
            box["l" + w[2][0]] = float(w[1]) - float(w[0])
        if line.startswith("Atoms"):
            break
    if len(box) != 3:
        raise ValueError(f"{path}: no xlo xhi, ylo yhi, zlo zhi lines in the header")
    return box


def loose_gouge(rng, lx: float, lz: float, layers: int, y0: float, d_min: float, d_max: float,
                density: float, spacing: float) -> list[Grain]:
    """Gouge grains (type 1, diameters uniform in [d_min, d_max]) on a loose
    cubic lattice of cell `spacing`, the first layer's centres at height y0, each shifted at random
    inside its cell so that compression gives a disordered packing."""
    gx, gz = int(lx // spacing), int(lz // spacing)
    sx, sz = lx / gx, lz / gz
    grains = []
    for layer in range(layers):
        for ix in range(gx):
            for iz in range(gz):
                d = float(rng.uniform(d_min, d_max))
                jx, jy, jz = rng.uniform(-0.5, 0.5, 3) * (np.array([sx, spacing, sz]) - d)
                grains.append(Grain(1, d, density, (ix + 0.5) * sx + jx,
                                    y0 + layer * spacing + jy, (iz + 0.5) * sz + jz))
    return grains


def check_sizes(d_min: float, d_max: float, spacing: float) -> None:
    if not d_min <= d_max <= spacing:
        raise ValueError(f"need d_min <= d_max <= spacing (got {d_min}, {d_max}, {spacing})")


def shear_cell(path: str, nx: int = 10, nz: int = 5, layers: int = 14, d_wall: float = 1.0,
               d_min: float = D_MIN, d_max: float = D_MAX, density: float = 1.0,
               spacing: float = 1.1, seed: int = 1) -> dict:
    """A loose gouge (loose_gouge) between two flat layers of wall grains
    (diameter `d_wall`, square lattice, `nx*nz` each).

    The box is periodic in x and z (length nx*d_wall, nz*d_wall) and bounded in
    y.  Returns a dict of the geometry (box, wall heights, counts).
    """
    check_sizes(d_min, d_max, spacing)
    rng = np.random.default_rng(seed)
    lx, lz = nx * d_wall, nz * d_wall
    y_bottom = 0.5 * d_wall
    grains = [Grain(2, d_wall, density, (ix + 0.5) * d_wall, y_bottom, (iz + 0.5) * d_wall)
              for ix in range(nx) for iz in range(nz)]
    y0 = d_wall + 0.5 * spacing
    gouge = loose_gouge(rng, lx, lz, layers, y0, d_min, d_max, density, spacing)
    grains += gouge
    y_top = y0 + (layers - 0.5) * spacing + 0.5 * d_wall
    grains += [Grain(3, d_wall, density, (ix + 0.5) * d_wall, y_top, (iz + 0.5) * d_wall)
               for ix in range(nx) for iz in range(nz)]
    box = ((0.0, lx), (-0.5 * d_wall, y_top + 4.0 * d_wall), (0.0, lz))
    write_data(path, grains, box, ntypes=3, title=f"shear cell seed {seed}")
    return {"box": box, "lx": lx, "lz": lz, "area": lx * lz, "y_bottom": y_bottom,
            "y_top": y_top, "n_gouge": len(gouge), "n_wall": nx * nz,
            "n_atoms": len(grains)}


def periodic_cell(path: str, lx: float = 10.0, lz: float = 5.0, layers: int = 9, loose: float = 1.25,
                  d_min: float = D_MIN, d_max: float = D_MAX, density: float = 1.0, spacing: float = 1.1,
                  seed: int = 1) -> dict:
    """The paper's fully periodic cell: a loose gouge (loose_gouge) alone in a
    triclinic box (tilt 0) periodic in x, y and z.  The box is `loose` times
    the cell's lateral size lx, lz and of height layers*spacing, so that an
    isotropic compression by 1/loose (examples/shear_cell/in.prepare_periodic)
    gives a disordered packing of height about layers*spacing/loose.  Three
    atom types are declared (only type 1 is used), so that the shear cell's
    deck reads either cell.  Returns a dict of the geometry (the cell's lx,
    lz, area, the loose box, the height after the isotropic compression)."""
    check_sizes(d_min, d_max, spacing)
    rng = np.random.default_rng(seed)
    grains = loose_gouge(rng, loose * lx, loose * lz, layers, 0.5 * spacing, d_min, d_max, density, spacing)
    box = ((0.0, loose * lx), (0.0, layers * spacing), (0.0, loose * lz))
    write_data(path, grains, box, ntypes=3, title=f"periodic shear cell seed {seed}", tilt=(0.0, 0.0, 0.0))
    return {"box": box, "lx": lx, "lz": lz, "area": lx * lz, "ly": layers * spacing / loose,
            "n_gouge": len(grains), "n_wall": 0, "n_atoms": len(grains)}


def main(argv=None):
    import json
    from ..base.cliutil import ArgumentParser
    ap = ArgumentParser(prog="python -m meltable_post.drivers.packing",
                        description="write a shear-cell packing (gouge between two walls of grains) as a "
                                    "LIGGGHTS data file; prints its geometry as JSON",
                        epilog="example: meltable packing shear.data --seed 3\n"
                               "then compress it with examples/stock_shear/in.prepare (see docs/tutorial.md)")
    ap.add_argument("data_file", metavar="DATA_FILE", help="data file to write (atom_style granular)")
    ap.add_argument("--seed", type=int, default=1, help="random seed of the grain sizes and shifts (default 1)")
    ap.add_argument("--cell", choices=CELLS, default="walls",
                    help="a gouge between two walls (default), or alone in the periodic cell's triclinic box "
                         "(compress it with examples/shear_cell/in.prepare_periodic; its --layers default 9)")
    ap.add_argument("--nx", type=int, default=10,
                    help="wall grains along x, the shear direction (default 10; periodic: the length L_x)")
    ap.add_argument("--nz", type=int, default=5, help="wall grains along z (default 5; periodic: L_z)")
    ap.add_argument("--layers", type=int, default=None,
                    help="gouge layers across the fault (default 14 with walls, 9 periodic)")
    ap.add_argument("--d-min", type=float, default=0.8, help="smallest gouge grain diameter (default 0.8)")
    ap.add_argument("--d-max", type=float, default=1.0, help="largest gouge grain diameter (default 1.0)")
    ap.add_argument("--spacing", type=float, default=1.1,
                    help="lattice cell of the loose gouge, >= d-max (default 1.1)")
    a = ap.parse_args(argv)
    if a.layers is None:
        a.layers = 14 if a.cell == "walls" else 9
    for name in ("nx", "nz", "layers"):
        if getattr(a, name) < 1:
            raise ValueError(f"--{name} must be >= 1 (got {getattr(a, name)})")
    if not 0 < a.d_min:
        raise ValueError(f"--d-min must be > 0 (got {a.d_min})")
    if a.cell == "walls":
        info = shear_cell(a.data_file, nx=a.nx, nz=a.nz, layers=a.layers, d_min=a.d_min, d_max=a.d_max,
                          spacing=a.spacing, seed=a.seed)
    else:
        info = periodic_cell(a.data_file, lx=float(a.nx), lz=float(a.nz), layers=a.layers, d_min=a.d_min,
                             d_max=a.d_max, spacing=a.spacing, seed=a.seed)
    print(json.dumps(info))


if __name__ == "__main__":
    from ..base.cliutil import guarded
    guarded(main, prog="python -m meltable_post.drivers.packing")
