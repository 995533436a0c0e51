"""docs/data/recurrence.csv from the committed runs of the periodic cell with
the preset (docs/shear-cell.md, "Melt that keeps its volume"): for each run
folder's summary.json and params.in, h/Delta, G, M, the measured recurrence,
the stick time t_stick = (Delta/h) t_gamma of C1-C3, and the slips.

    python3 bench/recurrence_table.py docs/data/melt_volume/h0.3_shells_61 \\
        docs/data/melt_volume/cyclic_point_shells_130 docs/data/melt_volume/h0.03_shells_130 ... \\
        > docs/data/recurrence.csv
"""
import csv
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "post"))
from meltable_post.readers.paramfile import read_point  # noqa: E402

FIELDS = ["h_over_delta", "G", "M", "recurrence_t_gamma", "t_stick_t_gamma", "slips"]


def row(run: Path) -> dict:
    s = json.loads((run / "summary.json").read_text())
    point = read_point(run / "params.in")
    return {"h_over_delta": point["h_over_delta"], "G": point["G"], "M": point["M"],
            "recurrence_t_gamma": s["recurrence_t_gamma"], "t_stick_t_gamma": 1.0 / point["h_over_delta"],
            "slips": s["events"]}


def main(argv=None):
    runs = [Path(a) for a in (argv if argv is not None else sys.argv[1:])]
    w = csv.DictWriter(sys.stdout, FIELDS, lineterminator="\n")
    w.writeheader()
    for r in sorted((row(run) for run in runs), key=lambda r: -r["h_over_delta"]):
        w.writerow(r)


if __name__ == "__main__":
    main()
