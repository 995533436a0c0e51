"""Bad input to pair_style gran model meltable stops with a LIGGGHTS ERROR
that names the command, the keyword and what is allowed; never a crash,
a hang or a silently ignored argument."""
import pytest

from lmprun import TWO_GRAINS, expect_error, expect_good_deck_runs, expect_warning, table_catalogue

BASE = TWO_GRAINS + """fix m1 all property/global youngsModulus peratomtype {E}
fix m2 all property/global poissonsRatio peratomtype {nu}
fix m3 all property/global coefficientRestitution peratomtypepair 1 {e}
fix m4 all property/global coefficientFriction peratomtypepair 1 {mu}
{visc}
pair_style gran model meltable {model_args}
pair_coeff * *
{extra}
timestep {dt}
fix integrate all nve/sphere
run 10
"""

GOOD = dict(newton="newton off", E="1.0e4", nu="0.3", e="0.5", mu="0.5", visc="fix m5 all property/global meltViscosity peratomtype 1.0",
            model_args="tangential history", extra="", dt="1e-4")

CASES = {
    "missing_viscosity": (dict(visc=""), ["meltViscosity"]),
    "zero_modulus": (dict(E="0.0"), ["youngsModulus"]),
    "restitution_above_one": (dict(e="1.5"), ["coefficientRestitution", "<= 1"]),
    # nu = 0.5 passes LIGGGHTS's own check (0 <= nu <= 0.5) but gives no finite shear modulus
    "poisson_half": (dict(nu="0.5"), ["pair_style gran model meltable", "poissonsRatio of atom type 1 is 0.5",
                                      "allowed: 0 <= nu < 0.5"]),
    "negative_friction": (dict(mu="-0.1"), ["pair_style gran model meltable", "coefficientFriction of types 1 1",
                                            "allowed: >= 0"]),
    "negative_viscosity": (dict(visc="fix m5 all property/global meltViscosity peratomtype -1.0"),
                           ["pair_style gran model meltable", "meltViscosity", "allowed: > 0"]),
    "zero_viscous_factor": (dict(extra="fix m6 all property/global meltViscousFactor scalar 0.0"),
                            ["meltViscousFactor", "allowed: > 0"]),
    "negative_melt_modulus": (dict(extra="fix m9 all property/global meltModulus peratomtype -2.0"),
                              ["pair_style gran model meltable", "meltModulus of atom type 1 is -2", "allowed: >= 0"]),
    "melt_modulus_scalar": (dict(extra="fix m9 all property/global meltModulus scalar 2.0"),
                            ["meltModulus", "peratomtype"]),
    "unknown_keyword": (dict(model_args="tangential history colour blue"),
                        ["pair_style gran model meltable", "unknown keyword 'colour'", "allowed"]),
    "bad_viscosity_law": (dict(model_args="tangential history viscosity vogel"),
                          ["viscosity 'vogel'", "allowed: constant, arrhenius"]),
    "bad_broken_bond": (dict(model_args="tangential history broken_bond glue"),
                        ["pair_style gran model meltable", "broken_bond 'glue'", "allowed: hertz, frozen_reference"]),
    "bad_onoff": (dict(model_args="tangential history tangential_damping maybe"),
                  ["tangential_damping 'maybe'", "allowed: on, off"]),
    "missing_value": (dict(model_args="tangential history viscosity"), ["'viscosity' needs a value"]),
    "no_history": (dict(model_args="tangential no_history"), ["tangential history"]),
    "cohesion": (dict(model_args="tangential history cohesion sjkr"), ["tangential history", "cohesion"]),
    "newton_on": (dict(newton="newton on"), ["newton pair off"]),
    "arrhenius_without_temperature": (
        dict(model_args="tangential history viscosity arrhenius",
             extra="fix m7 all property/global meltViscosityActivationTemperature peratomtype 10.0\n"
                   "fix m8 all property/global meltViscosityReferenceTemperature peratomtype 1.0"),
        ["viscosity arrhenius", "Temp"]),
    "arrhenius_missing_activation": (dict(model_args="tangential history viscosity arrhenius"),
                                     ["meltViscosityActivationTemperature"]),
    "zero_bond_strength": (dict(extra="fix b1 all property/global bondStrength peratomtypepair 1 0.0"),
                           ["pair_style gran model meltable", "bondStrength", "allowed: > 0"]),
    "negative_bond_strength": (dict(extra="fix b1 all property/global bondStrength peratomtypepair 1 -5.0"),
                               ["bondStrength of types 1 1 is -5", "allowed: > 0"]),
    "zero_shear_stiffness_ratio": (dict(extra="fix b2 all property/global bondShearStiffnessRatio scalar 0.0"),
                                   ["bondShearStiffnessRatio", "allowed: > 0"]),
    "negative_shear_stiffness_ratio": (dict(extra="fix b2 all property/global bondShearStiffnessRatio scalar -1"),
                                       ["bondShearStiffnessRatio is -1", "allowed: > 0"]),
    "bad_contact_output": (dict(model_args="tangential history contact_output all"),
                           ["pair_style gran model meltable", "contact_output 'all'", "allowed: yes, no"]),
    "bad_bond_damping": (dict(model_args="tangential history bond_damping sometimes"),
                         ["bond_damping 'sometimes'", "allowed: on, off"]),
    # Rayleigh time of the grains (d = 1, rho = 1, E = 1e4, nu = 0.3): 0.0274 (docs/model.md 10.28)
    "timestep_beyond_rayleigh_time": (dict(dt="0.02"), ["pair_style gran model meltable", "timestep 0.02",
                                                         "Rayleigh time", "allowed: timestep <= 0.5 x"]),
    "wall_gran": (dict(extra="fix wall all wall/gran model meltable tangential history primitive type 1 xplane -1.5"),
                  ["wall/gran", "meltable", "not available for walls"]),
}



def catalogue():
    """The cases for docs/errors.md (tests/decks/errors_catalogue.py)."""
    return table_catalogue("pair_style gran model meltable", BASE, GOOD, CASES)


@pytest.mark.parametrize("name", sorted(CASES))
def test_error(name):
    changes, expected = CASES[name]
    expect_error(f"bad_input/{name}", BASE.format(**dict(GOOD, **changes)), expected)


# the melt volume's property (meltModulus, docs/model.md 10.17) is refused on every rank count
@pytest.mark.parametrize("name", ["negative_melt_modulus", "melt_modulus_scalar"])
def test_melt_volume_error_on_2_ranks(name):
    changes, expected = CASES[name]
    expect_error(f"bad_input/{name}.np2", BASE.format(**dict(GOOD, **changes)), expected, nranks=2)


def test_good_deck_runs():
    expect_good_deck_runs("bad_input/good", BASE.format(**GOOD), 10)


def test_timestep_warning():
    """dt = 0.3 t_R: a warning naming the Rayleigh time, and the run goes on."""
    expect_warning("bad_input/timestep_warning", BASE.format(**dict(GOOD, dt="0.008")),
                   ["pair_style gran model meltable", "timestep 0.008", "Rayleigh time", "warning above 0.2 x"], 10)
