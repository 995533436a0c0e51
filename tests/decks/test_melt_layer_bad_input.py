"""Bad input to fix melt/layer stops with an ERROR naming the command, the
keyword or property, and what is allowed."""
import pytest

from lmprun import TWO_GRAINS, expect_error, expect_good_deck_runs, expect_warning, table_catalogue

BASE = TWO_GRAINS + """fix m1 all property/global youngsModulus peratomtype 1.0e4
fix m2 all property/global poissonsRatio peratomtype 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
{visc}
{k}
{cp}
{tm}
{latent}
pair_style gran model {model} tangential history
pair_coeff * *
fix heat all melt/layer {fixargs}
timestep {dt}
fix integrate all nve/sphere
run 10
"""

GOOD = dict(k="fix t1 all property/global thermalConductivity peratomtype 1.0",
            cp="fix t2 all property/global thermalCapacity peratomtype 1.0",
            tm="fix t3 all property/global meltingTemperature peratomtype 2.0",
            latent="", model="meltable", fixargs="theta0 1.0", newton="newton off",
            visc="fix m5 all property/global meltViscosity peratomtype 1.0", dt="1e-4")

CASES = {
    "melting_below_theta0": (dict(tm="fix t3 all property/global meltingTemperature peratomtype 0.5"),
                             ["fix melt/layer", "meltingTemperature", "allowed: > theta0 = 1"]),
    "melting_at_theta0": (dict(tm="fix t3 all property/global meltingTemperature peratomtype 1.0"),
                          ["meltingTemperature", "> theta0"]),
    "negative_capacity": (dict(cp="fix t2 all property/global thermalCapacity peratomtype -1.0"),
                          ["fix melt/layer", "thermalCapacity", "allowed: > 0"]),
    "negative_conductivity": (dict(k="fix t1 all property/global thermalConductivity peratomtype -0.1"),
                              ["thermalConductivity", "allowed: >= 0"]),
    "negative_latent": (dict(latent="fix t4 all property/global latentHeat peratomtype -3.0"),
                        ["latentHeat", "allowed: > 0"]),
    "missing_capacity": (dict(cp=""), ["thermalCapacity"]),
    "missing_melting_temperature": (dict(tm=""), ["meltingTemperature"]),
    "missing_theta0": (dict(fixargs=""), ["fix melt/layer", "theta0", "required"]),
    "bad_theta0": (dict(fixargs="theta0 warm"), ["theta0 'warm'"]),
    "unknown_keyword": (dict(fixargs="theta0 1.0 colour red"), ["fix melt/layer", "unknown keyword 'colour'",
                                                                 "allowed: theta0, max_melt_depth, bond_events, edge_contact_heat"]),
    "bad_edge_contact_heat": (dict(fixargs="theta0 1.0 edge_contact_heat wall"),
                              ["fix melt/layer", "edge_contact_heat 'wall'", "allowed: inside, split"]),
    "max_melt_depth_zero": (dict(fixargs="theta0 1.0 max_melt_depth 0"),
                            ["max_melt_depth '0'", "allowed: 0 < f <= 1"]),
    "max_melt_depth_above_one": (dict(fixargs="theta0 1.0 max_melt_depth 1.5"), ["max_melt_depth '1.5'"]),
    "stock_pair_style": (dict(model="hertz"), ["fix melt/layer", "needs pair_style gran model meltable"]),
    "bond_events_no_file": (dict(fixargs="theta0 1.0 bond_events"), ["fix melt/layer", "'bond_events' needs a value"]),
    "bond_events_unwritable": (dict(fixargs="theta0 1.0 bond_events /nonexistent/dir/events.txt"),
                               ["fix melt/layer", "bond_events", "cannot open", "/nonexistent/dir/events.txt"]),
    # grains of d = 1, rho = 1 (docs/model.md 10.28): conduction time m c_p / (2 k_s R) = 5.2e-5 at k_s = 1e4;
    # viscous time m*/zeta = 0.0556/eta = 5.6e-6 at eta = 1e4
    "timestep_beyond_conduction_time": (dict(k="fix t1 all property/global thermalConductivity peratomtype 1.0e4"),
                                        ["fix melt/layer", "timestep 0.0001", "conduction time",
                                         "allowed: timestep <= 0.5 x"]),
    "every_zero": (dict(fixargs="theta0 1.0 every 0"),
                   ["fix melt/layer", "every '0'", "allowed: an integer, 1 <= N <= 1e9"]),
    "every_too_large": (dict(fixargs="theta0 1.0 every 2e9"), ["fix melt/layer", "every '2e9'", "1 <= N <= 1e9"]),
    "every_not_an_integer": (dict(fixargs="theta0 1.0 every 2.5"), ["fix melt/layer", "every '2.5'"]),
    # k_s = 1e3: conduction time 5.2e-4; heat step every x timestep = 4e-4 = 0.77 of it
    "every_beyond_conduction_time": (dict(k="fix t1 all property/global thermalConductivity peratomtype 1.0e3",
                                          fixargs="theta0 1.0 every 4"),
                                     ["fix melt/layer", "every x timestep 0.0004", "conduction time",
                                      "allowed: every x timestep <= 0.5 x"]),
    "timestep_beyond_viscous_time": (dict(visc="fix m5 all property/global meltViscosity peratomtype 1.0e4"),
                                     ["fix melt/layer", "timestep 0.0001", "viscous time", "allowed: timestep <= 1 x"]),
    # dt = 1e-4: at speed 2000 a grain of R = 0.5 moves 0.4 of its radius per step
    "grain_too_fast": (dict(fixargs="theta0 1.0\nvelocity all set 2000.0 0.0 0.0"),
                       ["fix melt/layer", "atom 1 at step 1: speed", "of its radius per step",
                        "allowed: at most 0.2"]),
    "bad_ledger": (dict(fixargs="theta0 1.0 ledger maybe"), ["fix melt/layer", "ledger 'maybe'", "allowed: yes, no"]),
    # outputs 16 and 18 are not computed with ledger no: reading one stops the run, naming it and the keyword
    "ledger_no_output_16": (dict(fixargs="theta0 1.0 ledger no\nthermo_style custom step f_heat[16]"),
                            ["fix melt/layer", "output 16 (melt_elastic_release)", "'ledger no'",
                             "allowed: ledger yes"]),
    "ledger_no_output_18": (dict(fixargs="theta0 1.0 ledger no\nthermo_style custom step f_heat[18]"),
                            ["fix melt/layer", "output 18 (stiffness_elastic_release)", "'ledger no'"]),
}

# A run with `ledger {first}`, its restart file, and a run from it with ledger yes that reads
# output 16 (or 18): the sums left out the first run's steps, which the restart file records.
# Both runs are the good deck: the first as it is, the second after read_restart with its
# properties, pair style and fix defined again.
FIX_LINE = "fix heat all melt/layer "
_first_run = BASE.format(**dict(GOOD, fixargs="theta0 1.0 ledger {first}  # the run before write_restart"))
_grains = TWO_GRAINS.format(newton=GOOD["newton"])
_properties, _after_fix = BASE.format(**GOOD)[len(_grains):].split(FIX_LINE)
_tail = _after_fix.split("\n", 1)[1]            # timestep, integration, run
RESTART_AFTER_LEDGER = (_first_run + "write_restart ledger.restart\nclear\natom_modify map array\n"
                        "read_restart ledger.restart\nnewton off\ncommunicate single vel yes\n" + _properties
                        + FIX_LINE + "theta0 1.0 ledger yes\nthermo_style custom step f_heat[{output}]\n" + _tail)
RESTART_AFTER_LEDGER_NO = ["fix melt/layer", "output 16 (melt_elastic_release)",
                           "leaves out the steps run with 'ledger no' before the restart file",
                           "allowed: ledger yes in every run since the data file"]


def catalogue():
    """The cases for docs/errors.md (tests/decks/errors_catalogue.py)."""
    yield from table_catalogue("fix melt/layer", BASE, GOOD, CASES)
    yield dict(command="fix melt/layer", case="ledger_yes_after_restart_of_ledger_no",
               deck=RESTART_AFTER_LEDGER.format(first="no", output=16),
               good=RESTART_AFTER_LEDGER.format(first="yes", output=16), expected=RESTART_AFTER_LEDGER_NO,
               variables=None, setup=None)


@pytest.mark.parametrize("name", sorted(CASES))
def test_error(name):
    changes, expected = CASES[name]
    expect_error(f"melt_layer_bad_input/{name}", BASE.format(**dict(GOOD, **changes)), expected)


@pytest.mark.parametrize("output,nranks", [(16, 1), (18, 1), (16, 2)])
def test_ledger_yes_after_restart_of_ledger_no(output, nranks):
    """The restart file records that outputs 16 and 18 left out steps (ledger no): a run from it
    with ledger yes stops where it reads one (on 2 ranks too: every rank reads the record); from
    a restart of ledger yes it reads them."""
    expected = [w.replace("16 (melt_elastic_release)", f"{output} (stiffness_elastic_release)")
                if output == 18 else w for w in RESTART_AFTER_LEDGER_NO]
    expect_error(f"melt_layer_bad_input/restart_ledger_no_{output}_np{nranks}",
                 RESTART_AFTER_LEDGER.format(first="no", output=output), expected, nranks=nranks)
    expect_good_deck_runs(f"melt_layer_bad_input/restart_ledger_yes_{output}",
                          RESTART_AFTER_LEDGER.format(first="yes", output=output), 20)


def test_good_deck_runs():
    expect_good_deck_runs("melt_layer_bad_input/good", BASE.format(**GOOD), 10)


@pytest.mark.parametrize("what,changes", [
    ("conduction", dict(k="fix t1 all property/global thermalConductivity peratomtype 1.5e3")),  # 0.29 t_k
    ("viscous", dict(visc="fix m5 all property/global meltViscosity peratomtype 200.0")),        # 0.36 t_v
])
def test_timestep_warning(what, changes):
    """Between the warning and the error: a warning naming the time, and the run goes on."""
    expect_warning(f"melt_layer_bad_input/timestep_warning_{what}", BASE.format(**dict(GOOD, **changes)),
                   ["fix melt/layer", "timestep 0.0001", f"{what} time", "warning above"], 10)
