"""fix wall/shear/spring with a sheared gouge, stiff spring, no melting
(docs/model.md section 7): steady sliding at v_D.

- the wall slides at v_D on average;
- the mean drive (spring + dashpot) stress equals the mean shear stress the
  grains exert on the wall: the wall's momentum balance, M dv/dt = F_grains
  + F_drive, averaged over the run leaves M (v_end - v_start)/T, far below
  the tolerance (2 % of tau plus 4 standard errors of the difference series);
- the normal stress the grains put on the wall holds sigma within 1 % on
  average;
- on 1 and 2 ranks the same to 1e-9 over the first 2,000 steps.
"""
import numpy as np
import pytest

from shear_cell import WALL, prepare, run_cell, write_params

NSTEPS = 20000


@pytest.fixture(scope="module")
def runs():
    wd, geo = prepare("shear_cell_sliding")
    p = write_params(wd / "params.in", {"kd": 10.0, "etad": 3.0, "theta_m": 1e6, "ks": 0.0, "dt": 5e-4},
                     NSTEPS, 10, NSTEPS, G=1.0, M=0.5, h_over_delta=0.1)
    out = {}
    for n in (1, 2):
        blocks, _, _ = run_cell(wd, n, log=f"log.{n}")
        out[n] = blocks[-1]
    return out, p, geo


def test_slides_at_driver_velocity(runs):
    out, p, _ = runs
    th = out[1]
    half = th.nrows // 2
    assert th[WALL("wall_vx")][half:].mean() == pytest.approx(p["vd"], rel=0.05)


def test_drive_stress_equals_grain_shear_stress(runs):
    out, p, geo = runs
    th = out[1]
    skip = th.nrows // 10
    tau = th[WALL("tau")][skip:]
    # drive stress from the driver and wall state: K_D (x_D - x_w) - eta_D (v_x - v_D)
    xd, xw, vx = (th[WALL(name)][skip:] for name in ("driver_x", "wall_x", "wall_vx"))
    drive = p["kd"] * (xd - xw) - p["etad"] * (vx - p["vd"])
    diff = drive - tau
    blocks = np.array_split(diff, 10)
    se = np.std([b.mean() for b in blocks], ddof=1) / np.sqrt(10)
    assert abs(diff.mean()) <= 0.02 * tau.mean() + 4 * se
    assert tau.mean() > 0.1                      # a frictional gouge resists


def test_normal_stress_holds_sigma(runs):
    out, p, _ = runs
    th = out[1]
    sig = th[WALL("sigma_yy")][th.nrows // 10:]
    assert sig.mean() == pytest.approx(p["sigma"], rel=0.01)


def test_same_on_two_ranks(runs):
    out, _, _ = runs
    a, b = out[1], out[2]
    early = a["Step"] <= 2000
    for col in map(WALL, ("wall_x", "wall_vx", "tau", "sigma_yy")):
        scale = np.abs(a[col][early]).max()
        assert np.abs(a[col][early] - b[col][early]).max() <= 1e-9 * scale, col
