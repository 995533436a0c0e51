"""Markdown table of the same points at two time steps, for docs/phase-diagram.md ("The time
step"): each point of the second table (sweep collect --tables) beside its row in the first,
matched by (G, M, h/Delta); replicas on other packings are left out.

    python3 bench/dt_table.py docs/data/phase_diagram_h0.1.csv docs/data/campaign_dt/phase_diagram_h0.1.csv
"""
import csv
import sys

from phase_table import cell

PAIRED = [("observed", "regime"), ("slips (melting)", None), ("recurrence (t_gamma)", "recurrence_t_gamma"),
          ("cooling e-fold (t_gamma)", "cooling_efold_t_gamma")]


def rows_by_point(path):
    return {(float(r["G"]), float(r["M"]), float(r["h_over_delta"])): r
            for r in csv.DictReader(open(path)) if not r.get("packing_seed")}


def main(coarse_path, fine_path):
    coarse, fine = rows_by_point(coarse_path), rows_by_point(fine_path)
    names = ["G", "M", "predicted"] + [f"{name} {which}" for name, _ in PAIRED for which in ("0.065", "0.02")]
    print("| " + " | ".join(names) + " |")
    print("|" + "---|" * len(names))
    for point, f in fine.items():
        c = coarse[point]
        cells = [cell(f, "G"), cell(f, "M"), cell(f, "predicted_regime")]
        cells += [cell(r, key) for _, key in PAIRED for r in (c, f)]
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
