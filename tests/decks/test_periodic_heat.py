"""The periodic cell's heat faces (fix shear/periodic/spring heat_loss yes,
docs/fix_shear_periodic_spring.md) on a static lattice of 64 overlapping
grains, layers at y = 0.5 ... 3.5, the bottom layer at theta = 1 and the
rest at 0.5 (tests/decks/in.periodic_heat).

- The cut: the top layer touches the bottom layer only across the plane
  y = ylo, and the layer below it has its own temperature, so in the first
  step it only loses its face share, q_b A / 16 each:
      theta_top(dt) = 0.5 - dt q_b / (m c_p),  q_b = k_s theta_bar / L_y.
  Without heat_loss the same layer warms (conduction through the face).
- The booking: each step removes 2 q_b A dt, so the mean follows
      theta_bar_n = theta_bar_0 (1 - 2 k_s A dt / (L_y N m c_p))^n
  (explicit Euler, no grain reaches theta_0), fix melt/layer removes
  what the faces ask, and the heat content falls by that amount.
- heat_loss_from layer: every grain gives 2 k_s (theta_i - theta_0)/L_y A/N,
  so the top layer (cut from the bottom one) loses exactly that in the first
  step, and the mean decays at the same rate as with the faces.
"""
import math

import numpy as np
import pytest

from lmprun import workdir
from meltable_post.base.launch import REPO
from meltable_post.drivers.run import run_deck

DECK = REPO / "tests" / "decks" / "in.periodic_heat"
N, L, D, K, CP, DT = 64, 4.0, 1.02, 0.5, 1.0, 1e-3
AREA = L * L
MASS = math.pi / 6 * D**3                   # density 1
INIT = ("set group all property/atom Temp 0.5\n"
        "region hot block INF INF 0 1 INF INF units box\n"
        "set region hot property/atom Temp 1.0\n")


def run(name, nranks=1, **variables):
    wd = workdir(f"periodic_heat/{name}.{nranks}")
    (wd / "init.in").write_text(INIT)
    blocks, _, _ = run_deck(DECK, nranks, wd, dict(dict(n=4, d=D, k=K, cp=CP, dt=DT, init="init.in"),
                                                   **variables), timeout=120)
    return blocks[-1]            # after the deck's run 0


@pytest.mark.parametrize("nranks", [1, 2])
def test_cut_face_loses_only_its_share(nranks):
    b = run("first_step", nranks, nsteps=1)
    theta_bar = (16 * 1.0 + 48 * 0.5) / N
    q_b = K * theta_bar / L
    assert b["tbar"][0] == theta_bar
    assert abs(b["t_top"][1] - (0.5 - DT * q_b / (MASS * CP))) < 1e-14
    assert abs(b["lost"][1] - 2 * q_b * AREA * DT) < 1e-15


def test_without_heat_loss_the_face_conducts():
    b = run("no_loss", nsteps=1, heat_loss="no")
    assert b["t_top"][1] > 0.5 + 1e-6          # heat from the bottom layer through the face
    assert b["lost"][1] == 0 and abs(b["tbar"][1] - b["tbar"][0]) < 1e-15


@pytest.fixture(scope="module")
def decay():
    return {nr: run("decay", nr, nsteps=400, thermo_every=50) for nr in (1, 2)}


@pytest.mark.parametrize("nranks", [1, 2])
def test_faces_book_q_b_exactly(decay, nranks):
    b = decay[nranks]
    n = b["Step"]
    assert np.all(np.abs(b["height"] - L) < 1e-10)
    rate = 2 * K * AREA * DT / (L * N * MASS * CP)
    assert np.allclose(b["tbar"], b["tbar"][0] * (1 - rate) ** n, rtol=1e-12, atol=0)
    assert np.allclose(b["removed"], b["lost"], rtol=1e-12, atol=0)
    content = N * MASS * CP * (b["tbar"][0] - b["tbar"])
    assert np.allclose(content, b["lost"], rtol=1e-10, atol=1e-15)


def test_same_on_1_and_2_ranks(decay):
    for key in ("tbar", "t_top", "t_bot", "lost"):
        assert np.allclose(decay[1][key], decay[2][key], rtol=1e-13, atol=0), key


def test_layer_rule_takes_each_grains_share():
    b = run("layer", nsteps=200, thermo_every=1, heat_loss_from="layer")
    share = 2 * K * 0.5 / L * AREA / N
    assert abs(b["t_top"][1] - (0.5 - DT * share / (MASS * CP))) < 1e-14
    rate = 2 * K * AREA * DT / (L * N * MASS * CP)
    assert np.allclose(b["tbar"], b["tbar"][0] * (1 - rate) ** b["Step"], rtol=1e-12, atol=0)
    assert np.allclose(b["removed"], b["lost"], rtol=1e-12, atol=0)
