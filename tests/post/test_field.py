"""meltable_post.analysis.field against hand computations: the paper's 10-year
example (v_D = 10 cm/yr, h = 1 cm, 100 t_gamma), its natural-fault h/Delta,
and G, M of a Table 1 row (ref. [25]: H = 7 km, theta_0 = 210 C,
theta_m = 1000 C, rho = 2700 kg/m^3, c_p = 1000 J/(kg C), k_s = 1.89 W/(m C))."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from meltable_post.analysis.field import Fault, field_point, quantity

POST = Path(__file__).resolve().parents[2] / "post"
YEAR_S = 365.25 * 86400


def row25(**kw):
    base = dict(H=7000.0, theta0=210.0, theta_m=1000.0, rho=2700.0, cp=1000.0, ks=1.89, h=0.01,
                vd=0.1 / YEAR_S, kd=1e8, tau_p=1e8)
    base.update(kw)
    return Fault(**base)


def test_ten_year_example():
    r = field_point(row25(), recurrence_t_gamma=100.0)
    # t_gamma = h / v_D = 1 cm / (10 cm/yr) = 0.1 yr; 100 t_gamma = 10 yr
    assert r["t_gamma_years"] == pytest.approx(0.1, rel=1e-12)
    assert r["recurrence_years"] == pytest.approx(10.0, rel=1e-12)
    # K_D ~ 1e8 Pa/m, tau_p ~ 1e8 Pa, h ~ 1e-2 m: Delta = 1 m, h/Delta = 1e-2 (section 5)
    assert r["Delta"] == pytest.approx(1.0)
    assert r["h_over_delta"] == pytest.approx(1e-2)
    # the stick time tau_p/(K_D v_D) = Delta/v_D = 1 m / (10 cm/yr) = 10 yr
    assert r["t_stick_years"] == pytest.approx(10.0)


def test_G_M_of_table1_row():
    r = field_point(row25())
    # M = g H/(c_p dtheta_m) = 9.8 * 7000 / (1000 * 790)
    assert r["M"] == pytest.approx(0.0868354, rel=1e-6)
    # G = rho g H v_D h/(k_s dtheta_m) = 2700*9.8*7000 * 3.16881e-9 * 0.01 / (1.89*790)
    assert r["G"] == pytest.approx(3.930927e-6, rel=1e-6)
    # C2 fails by far at v_D = 10 cm/yr (G << v_D/v* = 0.1): predicted non-melting
    assert not r["conditions"]["c2"] and r["predicted_regime"] == "non_melting"
    assert r["sigma_yy"] == pytest.approx(2700 * 9.8 * 7000)


def test_shear_modulus_and_default_tau_p():
    r = field_point(row25(kd=None, shear_modulus=30e9, tau_p=None))
    assert r["kd"] == pytest.approx(30e9 / 7000)                 # K_D = mu / H
    assert r["tau_p"] == pytest.approx(2700 * 9.8 * 7000)        # tau_p ~ rho g H
    assert r["Delta"] == pytest.approx(1.8522e8 / (30e9 / 7000))  # 43.2 m
    with pytest.raises(ValueError, match="not both"):
        field_point(row25(shear_modulus=30e9))
    with pytest.raises(ValueError, match="theta_m must exceed"):
        field_point(row25(theta_m=100.0))


def test_units():
    assert quantity("10cm/yr", "velocity") == pytest.approx(0.1 / YEAR_S)
    assert quantity("7km", "length") == 7000.0
    assert quantity("1e8", "stiffness") == 1e8
    assert quantity("100MPa", "stress") == 1e8
    with pytest.raises(ValueError, match="not a velocity unit"):
        quantity("3 furlong", "velocity")


def _cli(*args):
    env = dict(os.environ, PYTHONPATH=str(POST))
    return subprocess.run([sys.executable, "-m", "meltable_post.analysis.field", *args], capture_output=True, text=True,
                          env=env)


ARGS = ["--H", "7km", "--theta0", "210", "--theta-m", "1000", "--rho", "2700", "--cp", "1000", "--ks", "1.89",
        "--h", "1cm", "--vd", "10cm/yr", "--kd", "1e8Pa/m", "--tau-p", "1e8Pa"]


def test_cli_recurrence_from_summary(tmp_path):
    (tmp_path / "summary.json").write_text(json.dumps({"recurrence_t_gamma": 50.0}))
    p = _cli(*ARGS, "--summary", str(tmp_path / "summary.json"), "--json")
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["recurrence_years"] == pytest.approx(5.0)
    p = _cli(*ARGS)
    assert "recurrence 100 t_gamma = 10 years" in p.stdout


def test_cli_v_star():
    # v* = 1 m/s over v_D = 10 cm/yr: v*/v_D = 3.15576e8, so C2 (G >= v_D/v*) holds at G = 3.93e-6
    p = _cli(*ARGS, "--v-star", "1m/s", "--json")
    c = json.loads(p.stdout)["conditions"]
    assert c["v_ratio"] == pytest.approx(3.15576e8) and c["c2"] and c["c1"] and c["c3"]
    assert json.loads(p.stdout)["predicted_regime"] == "cyclic"


def test_cli_bad_unit_one_line():
    p = _cli(*[a if a != "10cm/yr" else "10parsec/yr" for a in ARGS])
    assert p.returncode != 0 and "Traceback" not in p.stderr
    assert p.stderr.strip().count("\n") == 0 and "not a velocity unit" in p.stderr
