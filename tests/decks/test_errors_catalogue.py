"""docs/errors.md is the catalogue of the bad-input tests' tables
(errors_catalogue.py): every case listed once, with its input and a message
holding every fragment the test demands; no case that the tables lack."""
from errors_catalogue import changed_lines, documented, entries, input_cell


def test_catalogue_lists_exactly_the_tested_cases():
    doc = documented()
    cases = {(e["command"], e["case"]) for e in entries()}
    assert len(cases) == len(entries())
    missing = sorted(cases - set(doc))
    extra = sorted(set(doc) - cases)
    assert not missing and not extra, (f"docs/errors.md is stale (python tests/decks/errors_catalogue.py --run): "
                                       f"missing {missing}, not tested {extra}")


def test_each_documented_message_has_the_tested_fragments_and_input():
    doc = documented()
    for e in entries():
        cell, message = doc[(e["command"], e["case"])]
        assert message.startswith("ERROR: "), message
        for fragment in e["expected"]:
            assert fragment in message, f"{e['case']}: '{fragment}' not in the documented {message!r}"
        assert cell == input_cell(e), f"{e['case']}: documented input {cell!r} is not the test's {input_cell(e)!r}"
        added, dropped = changed_lines(e["deck"], e["good"])
        assert added or dropped, f"{e['case']}: the case changes nothing"
