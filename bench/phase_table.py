"""Markdown table of a phase-diagram CSV (sweep collect --tables), for docs/phase-diagram.md.

    python3 bench/phase_table.py docs/data/phase_diagram_h0.1.csv
"""
import csv
import sys

COLUMNS = [("G", "G"), ("M", "M"), ("predicted", "predicted_regime"), ("observed", "regime"),
           ("nearest line (factor)", "line_distance"), ("slips (melting)", None), ("welded starts", "slips_starting_welded"),
           ("recurrence (t_gamma)", "recurrence_t_gamma"), ("cooling e-fold (t_gamma)", "cooling_efold_t_gamma"),
           ("t_c (t_gamma)", "t_c_t_gamma"), ("q_b that left", "heat_loss_ratio")]


def cell(row, key):
    if key is None:
        return f"{row['events']} ({row['melting_events']})"
    v = row[key]
    if key in ("regime", "predicted_regime"):
        return v.replace("_", " ") + (" **≠**" if key == "regime" and row["agrees"] != "True" else "")
    try:
        x = float(v)
    except ValueError:
        return v or "-"
    return f"{x:.3g}"


def main(path):
    rows = list(csv.DictReader(open(path)))
    print("| " + " | ".join(name for name, _ in COLUMNS) + " |")
    print("|" + "---|" * len(COLUMNS))
    for r in rows:
        print("| " + " | ".join(cell(r, key) for _, key in COLUMNS) + " |")


if __name__ == "__main__":
    main(sys.argv[1])
