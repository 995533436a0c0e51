"""C1-C3 (model section 8, the paper's Eqs. 6-8) and the predicted regime,
against hand computations."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

from meltable_post.analysis.conditions import CYCLIC, FULLY_MELTING, NON_MELTING, conditions, lines

POST = Path(__file__).resolve().parents[2] / "post"


def test_cyclic_point_by_hand():
    # G = 1, M = 0.5, h/Delta = 0.1, v*/v_D = 10:
    # C1: 0.5 >= 0.2 (x2.5); C2: 1 >= 0.1 (x10); C3: 0.5 >= 0.1 (x5)
    c = conditions(1.0, 0.5, 0.1, 10.0)
    assert (c.c1, c.c2, c.c3) == (True, True, True)
    assert c.margin_c1 == pytest.approx(2.5)
    assert c.margin_c2 == pytest.approx(10.0)
    assert c.margin_c3 == pytest.approx(5.0)
    assert c.predicted == CYCLIC and not c.ambiguous
    assert c.line_distance == pytest.approx(2.5)       # C1 is the nearest line


@pytest.mark.parametrize("G, M, r, v, failing, regime", [
    (1.0, 0.1, 0.1, 10.0, "c1", NON_MELTING),      # 0.1 < 2 x 0.1
    (0.05, 0.5, 0.1, 10.0, "c2", NON_MELTING),     # 0.05 < 1/10 (C3: 10 >= 0.1 holds)
    (10.0, 0.5, 0.1, 10.0, "c3", FULLY_MELTING),   # 0.05 < 0.1
    (1.0, 0.5, 0.1, 0.5, "c2", NON_MELTING),       # v*/v_D = 0.5: C2 needs G >= 2
])
def test_one_condition_fails(G, M, r, v, failing, regime):
    c = conditions(G, M, r, v)
    assert [k for k in ("c1", "c2", "c3") if not getattr(c, k)] == [failing]
    assert c.predicted == regime and not c.ambiguous


def test_lines_hold_on_the_line():
    assert conditions(1.0, 0.2, 0.1).c1                # M = 2 h/Delta exactly: C1 holds (>=)
    assert conditions(0.1, 0.5, 0.1).c2                # G = v_D/v* exactly
    assert conditions(5.0, 0.5, 0.1).c3                # M/G = h/Delta exactly
    assert lines(0.1, 10.0) == pytest.approx({"C1_M": 0.2, "C2_G": 0.1, "C3_slope": 0.1})


def test_c3_and_c1_both_fail_is_flagged():
    c = conditions(10.0, 0.1, 0.1)                     # C1: 0.1 < 0.2; C3: 0.01 < 0.1
    assert not c.c1 and not c.c3
    assert c.predicted == FULLY_MELTING and c.ambiguous


def test_cell_warnings():
    assert any("M = 1 >= 1" in w for w in conditions(1.0, 1.0, 0.1).warnings)
    assert not any("M = 0.8 >=" in w for w in conditions(1.0, 0.8, 0.1).warnings)
    assert any("no point of the cell" in w for w in conditions(1.0, 0.8, 0.5).warnings)   # C1 needs M >= 1
    assert any("simulated range" in w for w in conditions(1e-4, 0.5, 0.1).warnings)
    assert conditions(1e-4, 0.5, 0.1, cell=False).warnings == []


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_point(bad):
    with pytest.raises(ValueError, match="must be a finite number > 0"):
        conditions(bad, 0.5, 0.1)


def _cli(module, *args):
    env = dict(os.environ, PYTHONPATH=str(POST))
    return subprocess.run([sys.executable, "-m", module, *args], capture_output=True, text=True, env=env)


def test_params_cli_prints_conditions_as_comments():
    p = _cli("meltable_post.drivers.params", "--G", "1", "--M", "1.2", "--h-over-delta", "0.1")
    assert p.returncode == 0
    comments = [l for l in p.stdout.splitlines() if l.startswith("# C") or l.startswith("# predicted")]
    assert len(comments) == 4 and "# predicted regime: cyclic" in p.stdout
    assert "warning: M = 1.2 >= 1" in p.stderr
    # the deck variables are unchanged: every non-comment line is a LIGGGHTS variable
    assert all(l.startswith("variable") for l in p.stdout.splitlines() if not l.startswith("#"))


def test_conditions_cli_bad_input_one_line():
    p = _cli("meltable_post.analysis.conditions", "--G", "1", "--M", "-1", "--h-over-delta", "0.1")
    assert p.returncode != 0 and "Traceback" not in p.stderr
    assert p.stderr.strip().count("\n") == 0 and "M must be" in p.stderr



def test_heating_time_by_hand():
    # tau_p = 0.44 sigma, M = 0.05: 1/(0.44 * 0.05) = 45.45 t_gamma
    c = conditions(2.0, 0.05, 0.1)
    assert c.heating_time_t_gamma == pytest.approx(45.4545, rel=1e-4)
    assert c.predicted == "fully_melting"                  # the paper's rule is kept
    assert any("no less than 45.5 t_gamma" in w for w in c.warnings)
    # M = 0.8: 2.84 t_gamma, a short run can show it: no warning
    c = conditions(30.0, 0.8, 0.1)
    assert c.predicted == "fully_melting" and c.heating_time_t_gamma == pytest.approx(2.8409, rel=1e-4)
    assert not any("fully melting by C3" in w for w in c.warnings)
    # only where C3 predicts fully melting
    assert not any("fully melting by C3" in w for w in conditions(0.02, 0.05, 0.1).warnings)
