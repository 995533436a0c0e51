"""Plot thermo columns of a LIGGGHTS log against one another.

    python -m meltable_post.plots.plot_thermo log.liggghts out.png --x Step --y c_ke v_tau
All runs of the log are joined; each y column gets its own panel.
"""
from __future__ import annotations

import numpy as np

from ..readers.logfile import read_thermo


def main(argv=None) -> None:
    from ..base.cliutil import ArgumentParser
    ap = ArgumentParser(prog="python -m meltable_post.plots.plot_thermo", description=__doc__.splitlines()[0])
    ap.add_argument("log", help="LIGGGHTS log file")
    ap.add_argument("png", help="picture to write")
    ap.add_argument("--x", default="Step", help="column on the x axis (default Step)")
    ap.add_argument("--y", nargs="+", required=True, help="columns to plot, one panel each (thermo header names)")
    a = ap.parse_args(argv)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    blocks = [b for b in read_thermo(a.log) if a.x in b]
    if not blocks:
        raise SystemExit(f"no thermo column {a.x!r} in {a.log}")
    fig, axes = plt.subplots(len(a.y), 1, sharex=True, figsize=(7, 2.2 * len(a.y)), squeeze=False)
    for name in a.y:
        if not any(name in b for b in blocks):
            raise SystemExit(f"no thermo column {name!r} in {a.log} (columns: {' '.join(blocks[0])})")
    for ax, name in zip(axes[:, 0], a.y):
        xs = np.concatenate([b[a.x] for b in blocks if name in b])
        ys = np.concatenate([b[name] for b in blocks if name in b])
        ax.plot(xs, ys, lw=0.8)
        ax.set_ylabel(name)
    axes[-1, 0].set_xlabel(a.x)
    fig.tight_layout()
    fig.savefig(a.png, dpi=110)


if __name__ == "__main__":
    from ..base.cliutil import guarded
    guarded(main, prog="python -m meltable_post.plots.plot_thermo")
