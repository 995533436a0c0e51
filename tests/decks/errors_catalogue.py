"""docs/errors.md: the catalogue of refused inputs, generated from the tables
the bad-input tests iterate over (test_bad_input.py, test_melt_layer_bad_input.py,
test_wall_bad_input.py, test_periodic_bad_input.py: each module's catalogue()).

    python tests/decks/errors_catalogue.py --run     # runs every case, rewrites docs/errors.md

Each case's deck is run and its first ERROR line is written as printed (the
source location cut off). test_errors_catalogue.py checks, without running
anything, that the document lists exactly the tables' cases, with their input
and a message holding every fragment the tests demand.
"""
from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import test_bad_input  # noqa: E402
import test_melt_layer_bad_input  # noqa: E402
import test_periodic_bad_input  # noqa: E402
import test_wall_bad_input  # noqa: E402
from lmprun import first_error  # noqa: E402
from meltable_post.base.launch import REPO  # noqa: E402

DOC = REPO / "docs" / "errors.md"
BEGIN, END = "<!-- catalogue begin (tests/decks/errors_catalogue.py --run) -->", "<!-- catalogue end -->"
MODULES = (test_bad_input, test_melt_layer_bad_input, test_wall_bad_input, test_periodic_bad_input)


def entries() -> list[dict]:
    return [e for m in MODULES for e in m.catalogue()]


def changed_lines(deck: str, good: str) -> tuple[list[str], list[str]]:
    """(lines the case adds or changes, lines of the good deck it drops)."""
    d = [l.strip() for l in deck.splitlines() if l.strip()]
    g = [l.strip() for l in good.splitlines() if l.strip()]
    return [l for l in d if l not in g], [l for l in g if l not in d]


def input_cell(e: dict) -> str:
    added, dropped = changed_lines(e["deck"], e["good"])
    # a changed line shows as its new text; a removed one as "without ..."
    parts = [f"`{l}`" for l in added] if added else [f"without `{l}`" for l in dropped]
    return "<br>".join(parts).replace("|", "\\|")


def clean(message: str) -> str:
    """The ERROR line without LIGGGHTS's source location."""
    return re.sub(r"\s*\([^()]*\.(?:cpp|h):\d+\)\s*$", "", message.strip())


def render(messages: dict) -> str:
    rows = []
    command = None
    for e in entries():
        if e["command"] != command:
            command = e["command"]
            rows += ["", f"### `{command}`", "", "| case | input (against a deck that runs) | message |", "|---|---|---|"]
        msg = messages[(e["command"], e["case"])].replace("|", "\\|")
        rows.append(f"| `{e['case']}` | {input_cell(e)} | {msg} |")
    return "\n".join([BEGIN] + rows + ["", END])


def documented() -> dict:
    """(command, case) -> (input cell, message) as docs/errors.md has them."""
    text = DOC.read_text()
    block = text[text.index(BEGIN):text.index(END)]
    out, command = {}, None
    for line in block.splitlines():
        m = re.match(r"### `(.+)`", line)
        if m:
            command = m.group(1)
            continue
        m = re.match(r"\| `([^`]+)` \| (.*) \| (.*) \|$", line)
        if m and command:
            out[(command, m.group(1))] = (m.group(2), m.group(3).replace("\\|", "|"))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--run", action="store_true", help="run every case and rewrite docs/errors.md")
    a = ap.parse_args(argv)
    if not a.run:
        ap.print_help()
        return 0
    messages = {}
    for e in entries():
        proc, error, _ = first_error(f"errors_catalogue/{e['command'].split()[-1].replace('/', '_')}/{e['case']}",
                                     e["deck"], e["variables"], setup=e["setup"])
        if proc.returncode == 0 or not error:
            print(f"{e['command']} {e['case']}: no ERROR (rc={proc.returncode})", file=sys.stderr)
            return 1
        messages[(e["command"], e["case"])] = clean(error)
        print(f"{e['command']:32s} {e['case']:36s} ok")
    text = DOC.read_text()
    DOC.write_text(text[:text.index(BEGIN)] + render(messages) + text[text.index(END) + len(END):])
    print(f"wrote {DOC} ({len(messages)} cases)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
