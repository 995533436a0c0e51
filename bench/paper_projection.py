"""Predicted core-hours (meltable_post.analysis.cost) of the paper's 24 points at 10,000 grains:
the sweep's plan of docs/data/paper_campaign_points.csv with the paper-size cell's
footprint (24 x 12) made 10,000/7,371 times as high.

    .venv/bin/python bench/paper_projection.py
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "post"))
from meltable_post.analysis import cost  # noqa: E402
from meltable_post.drivers import params  # noqa: E402
from meltable_post.drivers import sweep_plan  # noqa: E402
from meltable_post.base.launch import REPO  # noqa: E402
from meltable_post.analysis.conditions import conditions  # noqa: E402

GRAINS = 10_000
HEIGHT = sweep_plan.NOMINAL_GEOMETRY[("periodic", "paper")]["h"] * GRAINS / cost.GRAINS[("periodic", "paper")]

rows = []
for hd, G, M, _ in sweep_plan.read_points(REPO / "docs/data/paper_campaign_points.csv"):
    p = params.shear_cell_params(G, M, hd, h=HEIGHT, dt_fraction=0.065)
    n = sweep_plan.default_nsteps(sweep_plan.PERIODIC_SIZES["paper"]["nsteps"], hd, p["t_gamma"], p["dt"])
    predicted = conditions(G, M, hd).predicted
    rows.append((sweep_plan.point_name(G, M, hd), n, predicted,
                 cost.point_core_seconds(n, "periodic", "paper", predicted, grains=GRAINS)))
print("\n".join(cost.estimate_lines(rows)))
