"""Wall heat loss of fix wall/shear/spring (docs/model.md section 4): each wall face
removes q_b A = k_s (theta - theta_0)/h A, taken from the gouge grains
touching that wall, each contributing k_s (theta - theta_0)/h A/n_face, with
theta the mean temperature theta_bar of the gouge (heat_loss_temperature
mean, the default: the paper's rule) or the grain's own (face); or, with
layer, theta_bar from the whole layer: each of the N gouge grains gives
2 k_s (theta_i - theta_0)/h A/N.

A static oracle: the prepared gouge at rest (velocities and spins removed
from the data file) at a uniform temperature theta_1, no integration, the
wall made immovable (huge mass, no driver), so no heat is generated; no conduction
between grains (thermalConductivity 0; the wall uses its own ks).  Then
only the n_face grains touching a wall cool, each by explicit Euler
    theta_i(n) - theta_0 = (theta_1 - theta_0) (1 - lambda_i dt)^n,
    lambda_i = k_s A / (h C_i) * sum over its faces of 1/n_face,
with C_i = m_i c_p and h the wall gap; every other grain keeps theta_1.
With the layer rule every gouge grain cools the same way with
lambda_i = 2 k_s A / (h N C_i); with the mean rule the face grains lose
k_s (theta_bar - theta_0)/h A/n_face per face, theta_bar the mean of all
gouge grains at the start of the step (integrated in numpy step by step).
The face grains are found here with numpy from the positions (minimum
image in x and z).  The summed loss must equal sum C_i (theta_1 - theta_i),
and both the wall fix's cumulative loss and fix melt/layer's removed heat
must equal it.  Relative tolerance 1e-10.
"""
import math

import numpy as np
import pytest

from meltable_post.readers.dump import read_last
from meltable_post.drivers.packing import read_atoms
from shear_cell import DECK, HEAT, WALL, prepare, run_cell, write_params

THETA1, KS, NSTEPS = 0.8, 0.5, 2000


@pytest.fixture(scope="module", params=[("face", 1), ("face", 2), ("mean", 1), ("mean", 2), ("layer", 1)])
def result(request):
    rule, nranks = request.param
    wd, geo = prepare(f"wall_heat_loss.{rule}.{nranks}")
    p = write_params(wd / "params.in", {"ks": 0.0, "theta_m": 1.0, "dt": 5e-4, "kd": 1.0, "vd": 1e-12,
                                         "heat_loss_temperature": rule},
                     NSTEPS, 100, NSTEPS, G=1.0, M=0.5, h_over_delta=0.1)
    deck = (DECK.read_text()
            .replace("fix integrate gouge nve/sphere\n", "")
            .replace("heat_loss yes", f"heat_loss yes ks {KS} mass 1e30")
            .replace("run             ${nsteps}", f"run 0\n"
                                                  f"set group gouge property/atom Temp {THETA1}\n"
                                                  "run             ${nsteps}"))
    (wd / "in.static").write_text(deck)
    text = (wd / "prepared.data").read_text()
    (wd / "prepared.data").write_text(text[:text.index("Velocities")] if "Velocities" in text else text)
    blocks, _, _ = run_cell(wd, nranks, deck=wd / "in.static")
    return rule, wd, geo, p, blocks[-1]


def test_loss_matches_closed_form(result):
    rule, wd, geo, p, th = result
    atoms = read_atoms(wd / "prepared.data")
    ids = np.array(sorted(atoms))
    arr = np.array([atoms[i] for i in ids])       # id type diameter density x y z
    typ, rad, pos = arr[:, 1], 0.5 * arr[:, 2], arr[:, 4:7]
    mass = arr[:, 3] * 4 / 3 * math.pi * rad**3
    lx, lz = geo["lx"], geo["lz"]
    gouge = np.nonzero(typ == 1)[0]
    faces = {}
    for wall_type in (3, 2):
        w = np.nonzero(typ == wall_type)[0]
        d = pos[gouge][:, None, :] - pos[w][None, :, :]
        d[..., 0] -= lx * np.round(d[..., 0] / lx)
        d[..., 2] -= lz * np.round(d[..., 2] / lz)
        touch = (np.sqrt((d**2).sum(-1)) < rad[gouge][:, None] + rad[w][None, :]).any(axis=1)
        faces[wall_type] = set(gouge[touch])
    assert len(faces[2]) > 10 and len(faces[3]) > 10
    h = pos[typ == 3, 1].mean() - pos[typ == 2, 1].mean()
    area = geo["area"]
    dt = p["dt"]
    snap = read_last(wd / "cell.grains")
    temp = dict(zip(snap["id"].astype(int), snap["f_Temp"]))
    capacity = mass * p["cp"]
    per_face = {wt: KS * area / (h * len(faces[wt])) for wt in (2, 3)}
    theta = {}
    if rule == "face":
        for g in gouge:
            rate = sum(per_face[wt] / capacity[g] for wt in (2, 3) if g in faces[wt])
            theta[g] = THETA1 * (1 - rate * dt) ** NSTEPS        # theta_0 = 0
    elif rule == "layer":
        # a sink of the whole layer: every gouge grain, 2 k_s (theta_i - theta_0)/h A/N
        for g in gouge:
            rate = 2 * KS * area / (h * len(gouge) * capacity[g])
            theta[g] = THETA1 * (1 - rate * dt) ** NSTEPS
    else:
        # the face grains, driven by the gouge's mean temperature
        power = np.array([sum(per_face[wt] for wt in (2, 3) if g in faces[wt]) for g in gouge])
        t = np.full(len(gouge), THETA1)
        for _ in range(NSTEPS):
            t = t - power * t.mean() * dt / capacity[gouge]
        theta = dict(zip(gouge, t))
    lost = 0.0
    for g in gouge:
        assert temp[int(ids[g])] == pytest.approx(theta[g], rel=1e-10), int(ids[g])
        lost += capacity[g] * (THETA1 - theta[g])
    assert th[HEAT("heat_generated")][-1] < 1e-20                 # nothing generated
    assert th[WALL("heat_lost")][-1] == pytest.approx(lost, rel=1e-10)
    assert th[HEAT("sensible")][-1] == pytest.approx(sum(mass[gouge]) * p["cp"] * THETA1 - lost, rel=1e-10)
