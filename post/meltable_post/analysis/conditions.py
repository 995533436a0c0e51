"""The conditions C1-C3 of the cyclic-melting regime and the regime they
predict for a point of the phase diagram (model section 8; the paper's
Eqs. 6-8).

A point is (G, M, h/Delta) with

    G = t_c / t_m = sigma v_D h / (k_s dtheta_m)   (Gruntfest-like number)
    M = t_gamma / t_m = sigma / (rho c_p dtheta_m) (meltability)
    Delta = tau_p / K_D                            (slip for a full stress drop)

and v*/v_D, the slip velocity over the drive velocity (the paper's natural
value is 10; in a run it is measured: meltable_post.analysis.regime).  The
cyclic-melting regime needs

    C1  M >= 2 h/Delta      (Eq. 6: a slip makes enough heat to melt)
    C2  G >= v_D / v*       (Eq. 7: heat escapes slower than it is made in a slip)
    C3  M/G >= h/Delta      (Eq. 8: the stick time tau_p/(K_D v_D) >= the cooling time t_c)

Predicted regime (model section 8): fully melting when C3 fails, otherwise
non-melting when C1 or C2 fails, otherwise cyclic.  Where C3 fails together
with C1 or C2 the model's two rules disagree; C3 is taken first (the fault
cannot cool between slips, so the heat of every slip stays in it) and the
point is flagged `ambiguous`.

    python -m meltable_post.analysis.conditions --G 1 --M 0.5 --h-over-delta 0.1 [--v-ratio 10]
"""
from __future__ import annotations

import math
import sys
from dataclasses import asdict, dataclass, field

from ..base.cliutil import ArgumentParser

NON_MELTING = "non_melting"
CYCLIC = "cyclic"
FULLY_MELTING = "fully_melting"
INTERMEDIATE = "intermediate"          # observed only (meltable_post.analysis.regime): t_c ~ t_stick
REGIMES = (NON_MELTING, CYCLIC, FULLY_MELTING, INTERMEDIATE)

# the one tau_p of the model and of the paper preset (meltable_post.drivers.params): K_D = tau_p/Delta, so the
# h/Delta of a point is the h/Delta of C1-C3 (the paper's Eqs. 6-8); measured peak shear stress of the
# dry gouge at its first slip, 0.438-0.449 sigma (docs/shear-cell.md)
TAU_P_OVER_SIGMA = 0.44

V_RATIO_PAPER = 10.0                   # v*/v_D of the paper's natural faults (section 5)
BAND_DECADES = 1.0                     # the paper's Fig. 3a shades one order about each line

# The cell's range (docs/shear-cell.md, "Units and scaling"; the paper's Table 2)
M_CELL_MAX = 1.0        # M >= 1: the normal load's work on the melt compaction feeds melting
SIM_G_RANGE = (1e-3, 1e2)   # the paper's simulated range (Table 2)
SIM_M_RANGE = (1e-2, 1.0)
LONG_STICK_T_GAMMA = 30.0   # a stick lasting more than this many t_gamma makes a long run


@dataclass
class Conditions:
    G: float
    M: float
    h_over_delta: float
    v_ratio: float                      # v*/v_D used for C2
    c1: bool
    c2: bool
    c3: bool
    margin_c1: float                    # M / (2 h/Delta): > 1 where C1 holds
    margin_c2: float                    # G v*/v_D: > 1 where C2 holds
    margin_c3: float                    # (M/G) / (h/Delta): > 1 where C3 holds
    predicted: str
    ambiguous: bool
    warnings: list = field(default_factory=list)
    # the fault's heating time (bench/records/2026-12-17-phase-diagram-walls.md), not part of C1-C3: the drive's work, at most
    # tau_p v_D per unit wall area, heats the gouge by dtheta_m in no less than sigma/(tau_p M) t_gamma
    heating_time_t_gamma: float = math.nan

    @property
    def line_distance(self) -> float:
        """Factor (>= 1) by which the point lies from the nearest of the three lines."""
        return 10 ** min(abs(math.log10(m)) for m in (self.margin_c1, self.margin_c2, self.margin_c3))

    def as_dict(self) -> dict:
        d = asdict(self)
        d["line_distance"] = self.line_distance
        return d


def _check_point(G, M, h_over_delta, v_ratio):
    for name, value in (("G", G), ("M", M), ("h/Delta", h_over_delta), ("v*/v_D", v_ratio)):
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise ValueError(f"conditions: {name} must be a finite number > 0 (got {value!r})")


def cell_warnings(G: float, M: float, h_over_delta: float) -> list[str]:
    """Why the shear cell may not run this point as the model means it."""
    out = []
    if M >= M_CELL_MAX:
        out.append(f"M = {M:g} >= {M_CELL_MAX:g}: the normal load's work on the melt compaction is about M "
                   "times the latent heat, so melting feeds itself until the gouge is molten and the wall "
                   "sinks through it (docs/shear-cell.md); the cell needs M < 1")
    if not SIM_G_RANGE[0] <= G <= SIM_G_RANGE[1]:
        out.append(f"G = {G:g} is outside the paper's simulated range [{SIM_G_RANGE[0]:g}, {SIM_G_RANGE[1]:g}]")
    if not SIM_M_RANGE[0] <= M <= SIM_M_RANGE[1]:
        out.append(f"M = {M:g} is outside the paper's simulated range [{SIM_M_RANGE[0]:g}, {SIM_M_RANGE[1]:g}]")
    if 2 * h_over_delta >= M_CELL_MAX:
        out.append(f"h/Delta = {h_over_delta:g}: C1 needs M >= {2 * h_over_delta:g}, so no point of the cell "
                   "(M < 1) can be cyclic at this h/Delta")
    if 1.0 / h_over_delta > LONG_STICK_T_GAMMA:
        out.append(f"h/Delta = {h_over_delta:g}: one stick lasts about Delta/h = {1 / h_over_delta:g} t_gamma "
                   "(t_stick = tau_p/(K_D v_D)); several cycles need a long run")
    return out


def heating_time(M: float, tau_p_over_sigma: float = TAU_P_OVER_SIGMA) -> float:
    """The least time, in t_gamma, in which the drive can heat the fault by dtheta_m.

    The work of the drive is at most tau_p v_D per unit wall area, and the gouge
    holds rho c_p h dtheta_m per unit area: with no loss and no latent heat the
    time is rho c_p h dtheta_m/(tau_p v_D) = sigma/(tau_p M) t_gamma (t_gamma = h/v_D).
    A fully melting point can show itself only in a longer run.
    """
    return 1.0 / (tau_p_over_sigma * M)


def conditions(G: float, M: float, h_over_delta: float, v_ratio: float = V_RATIO_PAPER,
               cell: bool = True) -> Conditions:
    """C1-C3 (Eqs. 6-8) and the predicted regime of a point (see module doc);
    cell=True adds the shear cell's warnings (cell_warnings) and, where C3
    predicts fully melting, whether the fault can heat up within a long run (heating_time)."""
    _check_point(G, M, h_over_delta, v_ratio)
    m1 = M / (2.0 * h_over_delta)           # C1: M >= 2 h/Delta
    m2 = G * v_ratio                        # C2: G >= v_D/v*
    m3 = (M / G) / h_over_delta             # C3: M/G >= h/Delta
    c1, c2, c3 = m1 >= 1.0, m2 >= 1.0, m3 >= 1.0
    if not c3:
        predicted = FULLY_MELTING
    elif not (c1 and c2):
        predicted = NON_MELTING
    else:
        predicted = CYCLIC
    heating = heating_time(M)
    warnings = cell_warnings(G, M, h_over_delta) if cell else []
    if cell and predicted == FULLY_MELTING and heating > LONG_STICK_T_GAMMA:
        warnings.append(f"fully melting by C3, but the drive heats the fault by dtheta_m in no less than "
                        f"{heating:.3g} t_gamma (sigma/(tau_p M)): a run must be longer than that")
    return Conditions(G, M, h_over_delta, v_ratio, c1, c2, c3, m1, m2, m3, predicted,
                      ambiguous=(not c3) and not (c1 and c2), warnings=warnings,
                      heating_time_t_gamma=heating)


def lines(h_over_delta: float, v_ratio: float = V_RATIO_PAPER) -> dict:
    """The three lines in the (G, M) plane: C1 M = 2 h/Delta, C2 G = v_D/v*, C3 M = G h/Delta."""
    return {"C1_M": 2.0 * h_over_delta, "C2_G": 1.0 / v_ratio, "C3_slope": h_over_delta}


def describe(c: Conditions) -> list[str]:
    """Human-readable lines (used by the CLIs; printed as deck comments by meltable_post.drivers.params)."""
    def mark(ok):
        return "holds" if ok else "fails"
    out = [f"C1 M >= 2 h/Delta: {c.M:g} >= {2 * c.h_over_delta:g} {mark(c.c1)} (margin x{c.margin_c1:.3g})",
           f"C2 G >= v_D/v*: {c.G:g} >= {1 / c.v_ratio:g} (v*/v_D = {c.v_ratio:g}) {mark(c.c2)} "
           f"(margin x{c.margin_c2:.3g})",
           f"C3 M/G >= h/Delta: {c.M / c.G:g} >= {c.h_over_delta:g} {mark(c.c3)} (margin x{c.margin_c3:.3g})",
           f"predicted regime: {c.predicted}" + (" (ambiguous: C3 and C1/C2 both fail)" if c.ambiguous else "")
           + f"; nearest line a factor {c.line_distance:.3g} away"]
    out += [f"warning: {w}" for w in c.warnings]
    return out


def main(argv=None):
    ap = ArgumentParser(prog="python -m meltable_post.analysis.conditions",
                                 description="C1-C3 (model section 8) and the predicted regime of a point")
    ap.add_argument("--G", type=float, required=True, help="Gruntfest-like number")
    ap.add_argument("--M", type=float, required=True, help="meltability")
    ap.add_argument("--h-over-delta", type=float, required=True, help="h/Delta, Delta = tau_p/K_D")
    ap.add_argument("--v-ratio", type=float, default=V_RATIO_PAPER,
                    help="v*/v_D for C2, given or measured (default %(default)g, the paper's natural value)")
    a = ap.parse_args(argv)
    try:
        c = conditions(a.G, a.M, a.h_over_delta, a.v_ratio)
    except ValueError as err:
        sys.exit(f"error: {err}")
    print("\n".join(describe(c)))


if __name__ == "__main__":
    main()
