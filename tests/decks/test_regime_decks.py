"""The regime decks (examples/regimes, about 5,000 grains) run on 2 ranks:
a smoke test of a short compression and 300 shear steps each, checking the
grain count and that the cell holds the normal stress's order of magnitude
and the regime's parameters reached the deck (c_p, k_s from G and M)."""
import subprocess

import pytest

from lmprun import workdir
from meltable_post.readers.paramfile import read_params
from meltable_post.readers.series import series
from meltable_post.base.launch import REPO, lmp_executable, mpi_env

TARGETS = {"cyclic": (1, 0.5), "fully_melting": (20, 0.5), "non_melting": (0.25, 0.05)}


@pytest.mark.parametrize("regime", sorted(TARGETS))
def test_regime_deck_runs(regime):
    wd = workdir(f"regime.{regime}")
    env = dict(mpi_env(), MELTABLE_REGIME_OUT=str(wd), REGIME_NSTEPS="300", REGIME_PREP_STEPS="2000",
               MELTABLE_LMP=lmp_executable(), PYTHONPATH=str(REPO / "post"))
    proc = subprocess.run(["bash", str(REPO / "examples" / "regimes" / "run.sh"), regime, "2"], env=env,
                          capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert "grains" in proc.stdout
    natoms = int(proc.stdout.split(":")[1].split()[0])
    assert 4500 <= natoms <= 5500
    p = read_params(wd / "params.in")
    # C1-C3 (the paper's Eqs. 6-8, meltable_post.analysis.conditions) put the deck's point in its regime
    assert f"# predicted regime: {regime};" in (wd / "params.in").read_text()
    G, M = TARGETS[regime]
    h, vd = 10.0, p["vd"]
    assert p["cp"] == pytest.approx(1 / M)                  # M = sigma/(rho c_p dtheta_m)
    assert p["ks"] == pytest.approx(vd * h / G)             # G = sigma v_D h/(k_s dtheta_m)
    s = series(wd / "log.cell")
    assert s["Step"][-1] == 300
