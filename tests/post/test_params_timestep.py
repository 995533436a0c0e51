"""The parameter helper's time step stays below fix melt/layer's conduction
warning over the paper's range (docs/model.md section 10.28), and is the
Hertz-based step wherever conduction does not limit it."""
import math

import pytest

from meltable_post.drivers.params import deck_variables, shear_cell_params


def conduction_time(d, cp, ks, rho=1.0):
    """m c_p / (2 k_s R) of a sphere of diameter d (independent of the helper)."""
    m = rho * math.pi * d**3 / 6
    return m * cp / (2 * ks * d / 2)


def hertz_time(E=1e4, nu=0.3):
    """2.87 (m*^2 / (R* E*^2 v))^(1/5) of two unit grains (d = 1, rho = 1) at unit speed,
    E* = 4/3 E / (2 (1 - nu^2)) (independent of the helper)."""
    e_star = 4 / 3 * E / (2 * (1 - nu**2))
    return 2.87 * ((math.pi / 12) ** 2 / (0.25 * e_star**2)) ** 0.2


@pytest.mark.parametrize("G,M", [(1e-3, 1.0), (1e-3, 0.05), (0.02, 0.8), (1.0, 0.5), (100.0, 0.01)])
def test_conduction_ratio_below_the_warning(G, M):
    p = shear_cell_params(G=G, M=M, h_over_delta=0.1, h=6.6)
    ratio = p["dt"] / conduction_time(0.8, p["cp"], p["ks"])   # the packing's smallest grains
    assert ratio <= 0.1 * (1 + 1e-12)


def test_hertz_step_where_conduction_does_not_limit():
    base = shear_cell_params(G=1.0, M=0.5, h_over_delta=0.1, h=6.6)
    capped = shear_cell_params(G=1e-3, M=1.0, h_over_delta=0.1, h=6.6)
    # M/G = 0.5: the step of every earlier measured run (0.02 of the unit-grain Hertz time at unit speed)
    t_hertz = hertz_time()
    assert base["dt"] == pytest.approx(0.02 * t_hertz, rel=1e-12)
    # M/G = 1000: conduction limits, dt = 0.1 t_k exactly
    assert capped["dt"] == pytest.approx(0.1 * conduction_time(0.8, capped["cp"], capped["ks"]), rel=1e-12)
    assert capped["dt"] < base["dt"]


def test_dt_fraction_option(capsys):
    """--dt-fraction (the quick example's 0.05) scales the Hertz-based step; the conduction cap
    still holds; a fraction <= 0 is refused by name."""
    from meltable_post.drivers.params import main
    t_hertz = hertz_time()
    quick = shear_cell_params(G=1.0, M=0.5, h_over_delta=0.1, h=6.6, dt_fraction=0.05)
    assert quick["dt"] == pytest.approx(0.05 * t_hertz, rel=1e-12)
    capped = shear_cell_params(G=1e-3, M=1.0, h_over_delta=0.1, h=6.6, dt_fraction=0.05)
    assert capped["dt"] == pytest.approx(0.1 * conduction_time(0.8, capped["cp"], capped["ks"]), rel=1e-12)
    main(["--G", "1", "--M", "0.5", "--h-over-delta", "0.1", "--h", "6.6", "--dt-fraction", "0.05"])
    line = [l for l in capsys.readouterr().out.splitlines() if l.startswith("variable dt ")][0]
    assert float(line.split()[-1]) == pytest.approx(0.05 * t_hertz, rel=1e-12)
    with pytest.raises(SystemExit):
        main(["--G", "1", "--M", "0.5", "--h-over-delta", "0.1", "--dt-fraction", "0"])
    assert "dt_fraction must be > 0" in capsys.readouterr().err


def test_heat_every_is_written_and_bounded_by_the_conduction_time():
    """heat_every goes to the deck as the fix melt/layer keyword every; its heat
    step N dt must stay within 0.5 of the smallest grain's conduction time
    (fix melt/layer's ERROR): where conduction sets dt = 0.1 t_k, N = 5 is the
    largest allowed."""
    from meltable_post.drivers.params import deck_variables
    p = shear_cell_params(G=1.0, M=0.5, h_over_delta=0.1, h=6.6, heat_every=10)
    assert "variable heat_every            index 10" in deck_variables(p, 100)
    assert "variable heat_every            index 1\n" in deck_variables(shear_cell_params(G=1.0, M=0.5,
                                                                                        h_over_delta=0.1, h=6.6), 100)
    shear_cell_params(G=1e-3, M=1.0, h_over_delta=0.1, h=6.6, heat_every=5)
    with pytest.raises(ValueError, match="heat_every 6"):
        shear_cell_params(G=1e-3, M=1.0, h_over_delta=0.1, h=6.6, heat_every=6)
    for bad in (0, 2.5, -1):
        with pytest.raises(ValueError, match="heat_every"):
            shear_cell_params(G=1.0, M=0.5, h_over_delta=0.1, h=6.6, heat_every=bad)


def test_ledger_is_written_and_checked():
    """ledger goes to the deck as the fix melt/layer keyword (default no); only no or yes."""
    from meltable_post.drivers.params import deck_variables
    assert "variable ledger                index no\n" in deck_variables(
        shear_cell_params(G=1.0, M=0.5, h_over_delta=0.1, h=6.6), 100)
    assert "variable ledger                index yes\n" in deck_variables(
        shear_cell_params(G=1.0, M=0.5, h_over_delta=0.1, h=6.6, ledger="yes"), 100)
    with pytest.raises(ValueError, match="ledger must be one of no, yes"):
        shear_cell_params(G=1.0, M=0.5, h_over_delta=0.1, h=6.6, ledger="on")


def test_read_point_reads_what_deck_variables_writes(tmp_path):
    """The header line of a parameter file gives back the point it was written for."""
    from meltable_post.readers.paramfile import read_point
    p = shear_cell_params(G=2.0, M=0.3, h_over_delta=0.03, h=6.6)
    (tmp_path / "params.in").write_text(deck_variables(p, 100))
    point = read_point(tmp_path / "params.in")
    assert (point["G"], point["M"], point["h_over_delta"]) == (2.0, 0.3, 0.03)
    assert point["t_gamma"] == pytest.approx(66.0, rel=1e-5) and point["Delta"] == pytest.approx(220.0, rel=1e-5)
    (tmp_path / "other.in").write_text("variable E index 1\n")
    with pytest.raises(ValueError, match="no '# shear cell:' header"):
        read_point(tmp_path / "other.in")
