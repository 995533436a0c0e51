"""The viscous slide of a molten gouge (docs/shear-cell.md, "Melt that keeps
its volume"): over the rows of a shear-cell log where the gouge is molten
(melt fraction >= --melt) and the top slides (faster than 3 v_D), the shear
stress tau/sigma against the melt drag's own law, and the drag's share of
the heat made there.

The drag's law (docs/model.md 3.3): a contact of branch vector l n drags
with zeta v_rel, zeta = 6 pi eta R* = 1.5 pi eta d (R* = d/4).  In an affine
shear of rate g = V/h, v_rel,x = g l n_y, so over the Z N / 2 contacts of N
grains in a volume V (solid fraction phi = N pi d^3 / (6 V)), with l = d and
<n_y^2> = 1/3 (isotropic),

    tau_v = (Z N / 2V) zeta g d^2 / 3 = Z phi zeta g / (pi d) = 1.5 Z phi eta g,

9 phi eta g at Z = 6 (the script's value).

    python3 bench/molten_slide.py RUN/log.cell RUN/params.in
"""
import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "post"))
from meltable_post.readers.outputs import MELT_LAYER, WALL_SHEAR_SPRING  # noqa: E402
from meltable_post.readers.paramfile import read_params  # noqa: E402
from meltable_post.readers.series import series  # noqa: E402

HEAT, WALL = MELT_LAYER.of("heat"), WALL_SHEAR_SPRING.of("wall")


def viscous_law(eta: float, rate: np.ndarray, phi: np.ndarray, contacts_per_grain: float = 6.0) -> np.ndarray:
    """tau_v = 1.5 Z phi eta g of the melt drag in an affine shear (module doc), for unit grains."""
    return 1.5 * contacts_per_grain * phi * eta * rate


def molten_slide(log, params, melt_min=0.9):
    p = read_params(params)
    s = series(log)
    molten = (s[HEAT("melt_fraction")] >= melt_min) & (s[WALL("wall_vx")] > 3 * p["vd"])
    if not molten.any():
        return None
    gap = s[WALL("gap")]
    rate = s[WALL("wall_vx")] / gap
    phi = s["vg"] / (s["A"] * gap)
    tau = s[WALL("tau")] / p["sigma"]
    law = viscous_law(p["eta"], rate, phi) / p["sigma"]
    k = np.flatnonzero(molten)
    rows = k[k > 0]                                  # heat made from the row before to each molten row
    made = (s[HEAT("heat_generated")][rows] - s[HEAT("heat_generated")][rows - 1]).sum()
    viscous = ((s[HEAT("viscous_heat")][rows] - s[HEAT("viscous_heat")][rows - 1]).sum()
               if HEAT("viscous_heat") in s else math.nan)
    return {"rows": int(molten.sum()), "tau_over_sigma": float(np.median(tau[molten])),
            "viscous_law_over_sigma": float(np.median(law[molten])), "shear_rate": float(np.median(rate[molten])),
            "viscous_share": float(viscous / made) if made > 0 else math.nan}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log")
    ap.add_argument("params")
    ap.add_argument("--melt", type=float, default=0.9, help="molten: melt fraction at least this (default 0.9)")
    a = ap.parse_args(argv)
    r = molten_slide(a.log, a.params, a.melt)
    print("no molten slide in this run" if r is None else
          " ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}" for k, v in r.items()))


if __name__ == "__main__":
    main()
