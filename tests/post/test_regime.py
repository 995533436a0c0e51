"""The regime classifier (meltable_post.analysis.regime) on constructed time series
of each class (synthetic.py: a spring-driven stick-slip with prescribed melt
and temperature histories), read from LIGGGHTS-like logs by column name."""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import synthetic
from meltable_post.readers.outputs import CLUSTER_BOND, MELT_LAYER, WALL_SHEAR_SPRING
from meltable_post.analysis.regime import Thresholds, analyse_logs, read_series

POST = Path(__file__).resolve().parents[2] / "post"
KD = 0.4 / 66.0                     # tau_p = 0.4 sigma, Delta = 66 = 10 h (h/Delta = 0.1)
T_GAMMA = synthetic.GAP / synthetic.VD
HEAT = MELT_LAYER.of("heat")             # fix melt/layer of the synthetic logs
WALL = WALL_SHEAR_SPRING.of("wall")      # fix wall/shear/spring of the synthetic logs


def write_run(d, kind, nrows=2500, order=None, extra=None):
    cols = synthetic.series(kind, nrows, KD)
    if extra:
        cols.update(extra(cols))
    (d / "log.cell").write_text(synthetic.log_text(cols, order=order))
    (d / "params.in").write_text(synthetic.params_text(KD))
    return cols


@pytest.mark.parametrize("kind", ["non_melting", "cyclic", "intermediate", "fully_melting"])
def test_each_class(tmp_path, kind):
    write_run(tmp_path, kind)
    r = analyse_logs([tmp_path / "log.cell"], tmp_path / "params.in")
    assert r["summary"]["regime"] == kind, r["summary"]["reasons"]
    assert r["summary"]["events"] >= 4


def test_events_against_the_construction(tmp_path):
    write_run(tmp_path, "cyclic")
    r = analyse_logs([tmp_path / "log.cell"], tmp_path / "params.in")
    p = synthetic.KINDS["cyclic"]
    drop = p["tau_peak"] - p["tau_low"]
    # period = stress drop / (K_D v_D): the driver rebuilds the drop, also while the wall slips
    recurrence = drop / (KD * synthetic.VD) / T_GAMMA
    assert r["summary"]["recurrence_t_gamma"] == pytest.approx(recurrence, abs=2 / T_GAMMA)
    for e in r["events"]:
        assert e["stress_drop_over_sigma"] == pytest.approx(drop, abs=0.01)
        assert e["slip"] == pytest.approx(drop / KD, rel=0.02)
        assert e["v_star_over_v_D"] == pytest.approx(drop / KD / 4 / synthetic.VD, rel=0.02)   # over 4 rows
        assert e["peak_melt_fraction"] == pytest.approx(p["melt_peak"])
        assert e["melts"] and e["bonds_before"] > 0 and e["bonds_after"] == 0
        assert e["theta_hat_after"] > e["theta_hat_before"]
    assert r["events"][1]["theta_hat_min_before_next"] < 0.1


def test_columns_are_read_by_name(tmp_path):
    write_run(tmp_path, "intermediate")
    a = analyse_logs([tmp_path / "log.cell"], tmp_path / "params.in")
    order = ["Step"] + list(reversed(synthetic.HEADERS[1:]))       # meltable_post.readers.logfile: Step first
    write_run(tmp_path, "intermediate", order=order)
    b = analyse_logs([tmp_path / "log.cell"], tmp_path / "params.in")
    assert a["events"] == b["events"]


def test_cluster_columns_when_present(tmp_path):
    cl = CLUSTER_BOND.of("cl")
    write_run(tmp_path, "cyclic", extra=lambda c: {cl("clusters"): np.minimum(c[HEAT("bonds")], 7.0),
                                                  cl("largest"): 2 * c[HEAT("bonds")]})
    r = analyse_logs([tmp_path / "log.cell"], tmp_path / "params.in")
    e = r["events"][1]
    assert e["largest_cluster_before"] == 2 * e["bonds_before"] and e["largest_cluster_after"] == 0
    assert r["summary"]["has_clusters"]


def test_welds_at_the_stress_peak(tmp_path):
    """Bonds and clusters at the peak of the grains' stress in the stick before each slip
    (where crushing welds begins) and the slips that start welded: the peak is the row of the
    largest tau between the previous slip's end and this slip's start, in the constructed
    columns (largest cluster = 2 x bonds)."""
    cl = CLUSTER_BOND.of("cl")
    cols = write_run(tmp_path, "cyclic", extra=lambda c: {cl("clusters"): np.minimum(c[HEAT("bonds")], 7.0),
                                                         cl("largest"): 2 * c[HEAT("bonds")]})
    r = analyse_logs([tmp_path / "log.cell"], tmp_path / "params.in")
    tau = cols[WALL("tau")]
    bonds = cols[HEAT("bonds")]
    ends = [0] + [e["end_step"] for e in r["events"]]
    welded = 0
    for e, stick_start in zip(r["events"], ends):
        peak = stick_start + int(np.argmax(tau[stick_start:e["start_step"] + 1]))
        assert e["peak_step"] == peak <= e["start_step"]
        assert e["bonds_at_peak"] == bonds[peak] and e["largest_cluster_at_peak"] == 2 * bonds[peak]
        welded += 2 * bonds[peak] >= Thresholds().welded_min_cluster
    assert all(e["bonds_at_peak"] > 0 for e in r["events"][1:])
    assert r["summary"]["slips_starting_welded"] == welded >= len(r["events"]) - 1
    strict = analyse_logs([tmp_path / "log.cell"], tmp_path / "params.in", thresholds=Thresholds(welded_min_cluster=1e9))
    assert strict["summary"]["slips_starting_welded"] == 0


def test_breaks_and_gap_per_slip(tmp_path):
    """Bonds broken in each slip and in the stick after it (from fix melt/layer's cumulative
    break counts, when the log has them), the gap at each slip's start and end, and the gap's
    drift per cycle: against a constructed cell that breaks one bond per row while slipping and
    compacts by 0.01 per slip."""
    def extra(c):
        slipping = np.abs(c[WALL("wall_vx")]) > 3 * synthetic.VD
        tension = np.cumsum(slipping).astype(float)
        shear = np.cumsum(~slipping & (c[HEAT("bonds")] > 0)).astype(float)
        gap = synthetic.GAP - 0.01 * np.cumsum(np.diff(slipping.astype(int), prepend=0) > 0)
        return {HEAT("bonds_broken_tension"): tension, HEAT("bonds_broken_shear"): shear, WALL("gap"): gap}
    cols = write_run(tmp_path, "cyclic", extra=extra)
    r = analyse_logs([tmp_path / "log.cell"], tmp_path / "params.in")
    ev = r["events"]
    broken = cols[HEAT("bonds_broken_tension")] + cols[HEAT("bonds_broken_shear")]
    for e, nxt in zip(ev, ev[1:] + [None]):
        k0, k1 = e["start_step"], e["end_step"]
        assert e["bonds_broken"] == broken[k1] - broken[k0] > 0
        if nxt is not None:
            assert e["bonds_broken_before_next"] == broken[nxt["start_step"]] - broken[k1] > 0
        assert e["bonds_broken_from_peak"] == broken[k1] - broken[e["peak_step"]] >= e["bonds_broken"]
        assert e["gap_before"] == cols[WALL("gap")][k0] and e["gap_after"] == cols[WALL("gap")][k1]
    assert r["summary"]["gap_drift_per_cycle"] == pytest.approx(-0.01, abs=1e-12)


def test_continuation_log_replaces_the_rows_after_the_restart(tmp_path):
    cols = write_run(tmp_path, "cyclic")
    whole = analyse_logs([tmp_path / "log.cell"], tmp_path / "params.in")
    # a killed run logged rows 0..1500 (those after 1200 garbled); the continuation starts at 1200
    broken = {k: v.copy() for k, v in cols.items()}
    broken[HEAT("melt_fraction")][1200:] = 0.9
    (tmp_path / "log.a").write_text(synthetic.log_text(broken, rows=range(0, 1501)))
    (tmp_path / "log.b").write_text(synthetic.log_text(cols, rows=range(1200, 2500)))
    s = read_series([tmp_path / "log.a", tmp_path / "log.b"])
    np.testing.assert_array_equal(s["step"], np.arange(2500))
    joined = analyse_logs([tmp_path / "log.a", tmp_path / "log.b"], tmp_path / "params.in")
    assert joined["events"] == whole["events"]


def test_thresholds_are_parameters(tmp_path):
    write_run(tmp_path, "intermediate")          # theta_hat settles at 0.55 between slips
    r = analyse_logs([tmp_path / "log.cell"], tmp_path / "params.in", Thresholds(theta_cooled=0.6))
    assert r["summary"]["regime"] == "cyclic"
    write_run(tmp_path, "cyclic")                # peak melt 0.4
    r = analyse_logs([tmp_path / "log.cell"], tmp_path / "params.in", Thresholds(melt_min=0.5))
    assert r["summary"]["regime"] == "non_melting"


def test_short_tail_is_undetermined(tmp_path):
    # the first slip is at row ~742 (stress 0.45 / (K_D v_D)); stop under 1 t_gamma after it, still molten
    write_run(tmp_path, "fully_melting", nrows=800)
    r = analyse_logs([tmp_path / "log.cell"], tmp_path / "params.in")
    assert r["summary"]["melting_events"] == 1
    assert r["summary"]["regime"] == "undetermined"
    assert "not judged" in r["events"][0]["interval"]


MELT_THROUGH = ("ERROR: fix wall/shear/spring: gouge grain 169 passed through a wall at step 518319 (gap 3.3): "
                "a molten grain's solid core is smaller than the openings between the wall grains")


def test_melt_through_ends_the_run_molten(tmp_path):
    """The short molten tail of test_short_tail_is_undetermined, ended by the wall fix's melt-through
    error: the last interval is not_refrozen, the run fully melting."""
    write_run(tmp_path, "fully_melting", nrows=800)
    log = tmp_path / "log.cell"
    log.write_text(log.read_text() + MELT_THROUGH + "\n")
    r = analyse_logs([log], tmp_path / "params.in")
    assert r["summary"]["regime"] == "fully_melting"
    assert r["events"][0]["interval"] == "not_refrozen (melted through)"
    assert r["summary"]["melted_through"].startswith("ERROR: fix wall/shear/spring: gouge grain 169")


def test_melt_through_of_a_refrozen_run_changes_nothing(tmp_path):
    """A cyclic run whose last interval has refrozen keeps its labels: the error needs melt at the end."""
    write_run(tmp_path, "cyclic")
    ref = analyse_logs([tmp_path / "log.cell"], tmp_path / "params.in")
    log = tmp_path / "log.cell"
    log.write_text(log.read_text() + MELT_THROUGH + "\n")
    r = analyse_logs([log], tmp_path / "params.in")
    assert r["summary"]["regime"] == ref["summary"]["regime"] == "cyclic"
    assert [e["interval"] for e in r["events"]] == [e["interval"] for e in ref["events"]]


def test_melt_through_messages_are_the_wall_fix_errors():
    """One owner of the message: the fragments the classifier looks for are in the wall fix's source."""
    from meltable_post.analysis.regime import MELT_THROUGH_ERRORS
    src = (POST.parent / "src_meltable" / "fix_wall_shear_spring.cpp").read_text()
    for fragment in MELT_THROUGH_ERRORS:
        assert fragment in src


def test_no_slip_yet_is_undetermined(tmp_path):
    """Undetermined, with the length it needs: 4 sticks of tau_p/(K_D v_D) at the preset's
    tau_p = 0.44 sigma, in t_gamma = gap/v_D (synthetic: gap 6.6, v_D 0.1, 399 time units ran)."""
    write_run(tmp_path, "non_melting", nrows=400)           # the first slip would come at row ~495
    r = analyse_logs([tmp_path / "log.cell"], tmp_path / "params.in")
    assert r["summary"]["events"] == 0 and r["summary"]["regime"] == "undetermined"
    t_gamma = synthetic.GAP / synthetic.VD
    need = 4 * 0.44 / (KD * synthetic.VD) / t_gamma
    hint = r["summary"]["reasons"][-1]
    assert hint.startswith("run longer") and f"need about {need:.3g} t_gamma" in hint, hint
    assert f"{399 / t_gamma:.3g} t_gamma ran" in hint


def _cli(*args):
    env = dict(os.environ, PYTHONPATH=str(POST))
    return subprocess.run([sys.executable, "-m", "meltable_post.analysis.regime", *args], capture_output=True, text=True,
                          env=env)


def test_cli_writes_events_and_summary(tmp_path):
    write_run(tmp_path, "cyclic")
    p = _cli(str(tmp_path / "log.cell"), "--out", str(tmp_path / "out"), "--theta-cooled", "0.3")
    assert p.returncode == 0, p.stderr
    s = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert s["regime"] == "cyclic" and s["thresholds"]["theta_cooled"] == 0.3
    rows = (tmp_path / "out" / "events.csv").read_text().splitlines()
    assert len(rows) == 1 + s["events"] and rows[0].startswith("event,start_step")


def test_cli_missing_column_one_line(tmp_path):
    write_run(tmp_path, "cyclic", order=[h for h in synthetic.HEADERS if h != HEAT("melt_fraction")])
    p = _cli(str(tmp_path / "log.cell"), "--out", str(tmp_path / "out"))
    assert p.returncode != 0 and "Traceback" not in p.stderr
    assert p.stderr.strip().count("\n") == 0 and "'heat[3]' (melt_fraction) missing" in p.stderr


def test_cell_fields_by_hand():
    """cell_fields from a hand-made series: a cell of area 50 whose gap
    falls from 6 (before the first slip) to 4.5, grains of volume 150 and
    walls of 40 (half of it between the walls' centre planes), 2 of 100
    atoms lost, half of the asked heat removed, the coldest grain 0.1 below
    theta_0 with dtheta_m = 2, a quarter of the heat made (from 2 to 10) by
    the melt drag (from 1 to 3)."""
    from meltable_post.analysis.regime import cell_fields
    series = {"gap": np.array([6.2, 6.0, 4.5, 5.0]), "atoms": np.array([100., 100., 99., 98.]),
              "grain_volume": np.full(4, 150.), "wall_grain_volume": np.full(4, 40.), "area": np.full(4, 50.),
              "heat_asked": np.array([0., 1., 2., 4.]), "heat_removed": np.array([0., 1., 1.5, 2.]),
              "theta_min_grain": np.array([1.0, 0.9, 0.9, 1.1]),
              "heat_generated": np.array([2., 4., 8., 10.]), "viscous_heat": np.array([1., 1., 2., 3.])}
    p = {"theta0": 1.0, "theta_m": 3.0}
    f = cell_fields(series, p, [{"gap_before": 6.0}])
    assert f == {"cell": "walls", "lost_atoms": 2, "height_min_ratio": 0.75,
                 "packing_fraction_max": (150 + 20) / (50 * 4.5), "heat_loss_ratio": 0.5,
                 "theta_min": pytest.approx(-0.05), "viscous_share": 0.25}
    assert cell_fields({"gap": series["gap"]}, dict(p, periodic=1), [])["cell"] == "periodic"
    bare = cell_fields({"gap": series["gap"]}, p, [])
    assert bare["height_min_ratio"] == 4.5 / 6.2 and bare["lost_atoms"] is None and bare["theta_min"] is None


def test_cooling_efold_of_constructed_intervals():
    """theta_hat falls from 0.8 to 0.8/e^2 over 6 t_gamma (to_next 7, slip 1): e-fold 3; the
    other melting interval from 0.9 to 0.9/e over 5: 5; the median of 3 and 5 is 4. A
    non-melting slip, a last slip and an interval that warms are left out."""
    from meltable_post.analysis.regime import cooling_efold
    import math as _m

    def row(melts, after, low, to_next, t0=0.0, t1=1.0):
        return {"melts": melts, "theta_hat_after": after, "theta_hat_min_before_next": low,
                "to_next_t_gamma": to_next, "t_start_t_gamma": t0, "t_end_t_gamma": t1}
    rows = [row(True, 0.8, 0.8 / _m.e ** 2, 7.0), row(False, 0.5, 0.1, 4.0), row(True, 0.9, 0.9 / _m.e, 6.0),
            row(True, 0.2, 0.3, 5.0), row(True, 0.9, 0.1, None)]
    assert cooling_efold(rows) == pytest.approx(4.0, rel=1e-12)
    assert cooling_efold([row(True, 0.2, 0.3, 5.0)]) is None
