"""Conduction between two touching grains at fixed overlap (docs/model.md section 4):
Q = 2 a k_s (theta_j - theta_i), a = sqrt(R* delta).  The temperature
difference decays as exp(-t/tau), 1/tau = 2 a k (1/C_1 + 1/C_2), C = m c_p.

Oracle: the closed form.  Explicit Euler gives (1 - dt/tau)^n instead of
exp(-n dt/tau): relative error ~ (t/tau)(dt/tau)/2; with t/tau = 0.2 and
dt/tau = 2.5e-6 that is 2.5e-7, and the test asks 1e-6.  Two different
conductivities check the harmonic mean.  Energy: C_1 theta_1 + C_2 theta_2
is conserved to round-off.  Same on 1 and 2 ranks (the pair straddles the
rank boundary on 2).
"""
import math

import pytest

from lmprun import workdir
from meltable_post.readers.dump import read_last
from meltable_post.drivers.packing import Grain, write_data
from meltable_post.drivers.run import run_deck
from thermal import DECK, run_thermal

R1, R2, DELTA, RHO = 0.5, 0.4, 0.02, 1.0
K, CP = 0.3, 2.0


@pytest.fixture(scope="module", params=[1, 2])
def result(request):
    n = request.param
    grains = [Grain(1, 2 * R1, RHO, -(R1 - DELTA / 2), 0, 0), Grain(1, 2 * R2, RHO, R2 - DELTA / 2, 0, 0)]
    m1, m2 = (4 / 3 * math.pi * R**3 * RHO for R in (R1, R2))
    a = math.sqrt(R1 * R2 / (R1 + R2) * DELTA)
    rate = 2 * a * K * (1 / (m1 * CP) + 1 / (m2 * CP))
    tau = 1 / rate
    dt = 2.5e-6 * tau
    nsteps = 80000
    wd = workdir(f"conduction.{n}")
    blocks, dumps = run_thermal(wd, grains, n, ["set atom 1 property/atom Temp 1.0",
                                                "set atom 2 property/atom Temp 0.0"],
                                box=((-1.5, 1.5), (-1.5, 1.5), (-1.5, 1.5)),
                                k=K, cp=CP, theta_m=10.0, theta0=0.0, dt=dt, nsteps=nsteps, every=8000)
    return dumps, tau, dt, (m1 * CP, m2 * CP)


def test_exponential_decay(result):
    dumps, tau, dt, _ = result
    assert len(dumps) == 11
    for a in dumps:
        diff = a["f_Temp"][0] - a["f_Temp"][1]
        expected = math.exp(-a.step * dt / tau)
        assert diff == pytest.approx(expected, rel=1e-6), a.step
    assert dumps[-1]["f_Temp"][0] - dumps[-1]["f_Temp"][1] < 0.85       # it did decay (t = 0.2 tau)


def test_energy_conserved(result):
    dumps, _, _, (c1, c2) = result
    e0 = c1 * 1.0
    for a in dumps:
        assert c1 * a["f_Temp"][0] + c2 * a["f_Temp"][1] == pytest.approx(e0, rel=1e-13)


def test_harmonic_mean_of_two_conductivities(tmp_path):
    k1, k2 = 0.2, 0.8
    kh = 2 * k1 * k2 / (k1 + k2)
    grains = [Grain(1, 2 * R1, RHO, -(R1 - DELTA / 2), 0, 0), Grain(1, 2 * R2, RHO, R2 - DELTA / 2, 0, 0)]
    grains[1] = Grain(2, 2 * R2, RHO, R2 - DELTA / 2, 0, 0)
    m1, m2 = (4 / 3 * math.pi * R**3 * RHO for R in (R1, R2))
    a = math.sqrt(R1 * R2 / (R1 + R2) * DELTA)
    tau = 1 / (2 * a * kh * (1 / (m1 * CP) + 1 / (m2 * CP)))
    dt, nsteps = 2.5e-6 * tau, 8000
    wd = workdir("conduction.twotypes")
    write_data(str(wd / "grains.data"), grains, ((-1.5, 1.5), (-1.5, 1.5), (-1.5, 1.5)), ntypes=2)
    (wd / "init.in").write_text("set atom 1 property/atom Temp 1.0\nset atom 2 property/atom Temp 0.0\n")
    (wd / "props.in").write_text("")
    (wd / "stage2.in").write_text("")
    deck = (DECK.read_text()
            .replace("peratomtype 1.0e4", "peratomtype 1.0e4 1.0e4")
            .replace("poissonsRatio peratomtype 0.3", "poissonsRatio peratomtype 0.3 0.3")
            .replace("peratomtypepair 1 0.5", "peratomtypepair 2 0.5 0.5 0.5 0.5")
            .replace("meltViscosity peratomtype ${eta}", "meltViscosity peratomtype ${eta} ${eta}")
            .replace("thermalConductivity peratomtype ${k}", f"thermalConductivity peratomtype {k1} {k2}")
            .replace("thermalCapacity peratomtype ${cp}", "thermalCapacity peratomtype ${cp} ${cp}")
            .replace("meltingTemperature peratomtype ${theta_m}", "meltingTemperature peratomtype ${theta_m} ${theta_m}"))
    (wd / "in.deck").write_text(deck)
    run_deck(wd / "in.deck", 1, wd, dict(data="grains.data", init="init.in", props="props.in", state="state",
                                         stage2="stage2.in",
                                         cp=CP, theta_m=10.0, theta0=0.0, dt=dt, nsteps=nsteps, every=nsteps))
    a = read_last(wd / "state")
    assert a["f_Temp"][0] - a["f_Temp"][1] == pytest.approx(math.exp(-a.step * dt / tau), rel=1e-7)


def test_unfix_stops_conduction_and_the_pair_goes_on():
    """`unfix` of fix melt/layer clears the pair style's heat model (GranularMeltable::
    clear_heat_model) and the pair style runs on: the two grains conduct during the first run (the
    closed form's decay), keep their temperatures to the bit through a second run without the fix
    (nothing integrates heat), and a fix melt/layer defined again (set_heat_model after the clear)
    conducts again at the same rate from there."""
    grains = [Grain(1, 2 * R1, RHO, -(R1 - DELTA / 2), 0, 0), Grain(1, 2 * R2, RHO, R2 - DELTA / 2, 0, 0)]
    m1, m2 = (4 / 3 * math.pi * R**3 * RHO for R in (R1, R2))
    a = math.sqrt(R1 * R2 / (R1 + R2) * DELTA)
    tau = 1 / (2 * a * K * (1 / (m1 * CP) + 1 / (m2 * CP)))
    dt, nsteps = 2.5e-6 * tau, 8000
    stage2 = ("thermo_style custom step\nunfix heat\nrun 8000\n"
              "fix heat all melt/layer theta0 0.0\nrun 8000")
    wd = workdir("conduction.unfix")
    _, dumps = run_thermal(wd, grains, 1, ["set atom 1 property/atom Temp 1.0", "set atom 2 property/atom Temp 0.0"],
                           box=((-1.5, 1.5), (-1.5, 1.5), (-1.5, 1.5)), stage2=stage2,
                           k=K, cp=CP, theta_m=10.0, theta0=0.0, dt=dt, nsteps=nsteps, every=8000)
    by_step = {d.step: d for d in dumps}
    first, without, again = by_step[nsteps], by_step[2 * nsteps], by_step[3 * nsteps]
    diff = lambda d: d["f_Temp"][0] - d["f_Temp"][1]
    assert diff(first) == pytest.approx(math.exp(-nsteps * dt / tau), rel=1e-6)
    assert list(without["f_Temp"]) == list(first["f_Temp"])
    assert diff(again) == pytest.approx(diff(first) * math.exp(-nsteps * dt / tau), rel=1e-6)
