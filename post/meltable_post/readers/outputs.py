"""Names of the global outputs of the package's fixes: the one table Python
reads them by.

A fix's global vector is `f_ID[n]` in a deck and the thermo column `ID[n]`
in the log, n = 1, 2, ... in the order of the fix's C++ `enum Output`
(src_meltable/fix_melt_layer.h; src_meltable/meltable_drive.h for the top
of the shear cell, which fix wall/shear/spring and fix shear/periodic/spring
share).
Each output's name here is its enum name without `OUT_`, in lower case
(OUT_MELT_FRACTION -> melt_fraction); tests/post/test_output_names.py
checks the tables against the headers, name for name and index for index.

    from meltable_post.readers.outputs import MELT_LAYER, WALL_SHEAR_SPRING, column
    heat = MELT_LAYER.of("heat")            # the fix melt/layer whose ID is heat
    block[heat("melt_fraction")]            # block["heat[3]"]
    heat.ref("melt_fraction")               # "f_heat[3]", for a deck
    column(block, "heat", "melt_fraction")  # the same series, the style found by name
"""
from __future__ import annotations

from dataclasses import dataclass, replace


@dataclass(frozen=True)
class FixOutputs:
    """The global vector of one fix style: names in the order of its enum."""
    style: str
    header: str              # the C++ header that holds the enum, relative to the repository
    names: tuple[str, ...]
    prefix: str = "f"        # deck reference f_ID[n] (a fix) or c_ID[n] (a compute)

    def index(self, name: str) -> int:
        """1-based position n of output `name` (f_ID[n])."""
        try:
            return self.names.index(name) + 1
        except ValueError:
            raise KeyError(f"fix {self.style} has no output '{name}' "
                           f"(allowed: {', '.join(self.names)})") from None

    def of(self, fix_id: str) -> "FixColumns":
        """The outputs of the fix of this style whose ID is `fix_id`."""
        return FixColumns(self, fix_id)


@dataclass(frozen=True)
class FixColumns:
    """The outputs of one fix (style and ID) of a deck."""
    outputs: FixOutputs
    fix_id: str

    def __call__(self, name: str) -> str:
        """Thermo column of output `name`: 'ID[n]'."""
        return f"{self.fix_id}[{self.outputs.index(name)}]"

    def ref(self, name: str) -> str:
        """Deck reference of output `name`: 'f_ID[n]' ('c_ID[n]' for a compute)."""
        return f"{self.outputs.prefix}_{self(name)}"

    def refs(self, *names: str) -> str:
        """Deck references of several outputs, space separated (for thermo_style)."""
        return " ".join(self.ref(n) for n in names)

    def series(self, block, name: str):
        """The series of output `name` in a thermo block."""
        return block[self(name)]


# enum FixMeltLayer::Output (docs/fix_melt_layer.md, "Output")
MELT_LAYER = FixOutputs("melt/layer", "src_meltable/fix_melt_layer.h", (
    "mean_temp",                 # mean temperature
    "max_temp",                  # maximum temperature
    "melt_fraction",             # sum V_m / sum V
    "latent",                    # latent heat stored, sum rho L_m V_m
    "sensible",                  # sensible heat, sum m c_p theta
    "heat_generated",            # by the contacts (cumulative)
    "heat_removed",              # by sinks and negative sources (cumulative)
    "heat_added",                # by positive sources (cumulative)
    "bonds",                     # bonded contacts now
    "bonds_formed",              # by freezing (cumulative)
    "bonds_melted",              # removed by melting (cumulative)
    "melt_contacts",             # melt-involved contacts now
    "heat_outside",              # generated in grains outside the group (cumulative)
    "bonds_broken_tension",      # (cumulative)
    "bonds_broken_shear",        # (cumulative)
    "melt_elastic_release",      # Eq. 3 and melt-shell energy freed by melt changes (cumulative)
    "break_elastic_release",     # Eq. 3 energy removed by bond breaks (cumulative)
    "stiffness_elastic_release", # spring energy freed by stiffness changes (cumulative; docs/model.md 10.7)
    "heat_pending",              # heat of the steps since the last heat step, not yet in the grains (every N > 1)
    "viscous_heat",              # the melt drag's part of the contacts' heat (cumulative, grains in the group or not)
))

# enum meltable::drive::Output, the top of the shear cell: fix wall/shear/spring and
# fix shear/periodic/spring (docs/fix_wall_shear_spring.md and
# docs/fix_shear_periodic_spring.md, "Output")
WALL_SHEAR_SPRING = FixOutputs("wall/shear/spring", "src_meltable/meltable_drive.h", (
    "driver_x",                  # driver displacement x_D
    "wall_x",                    # wall displacement x_w
    "wall_vx",                   # wall velocity v_x
    "drive_force",               # A [K_D (x_D - x_w) - eta_D (v_x - v_D)]
    "tau",                       # shear stress of the grains on the wall
    "tau_over_sigma",
    "sigma_yy",                  # normal stress of the grains on the wall
    "gap",                       # h, top wall minus bottom wall
    "driver_work",               # (cumulative)
    "wall_vy",
    "wall_y",
    "load_work",                 # -sigma A y_w
    "heat_lost",                 # through the walls (cumulative)
    "dashpot_heat",              # (cumulative)
    "contained",                 # gouge grains pressing the walls' centre planes this step (contain yes)
    "contain_energy",            # elastic energy of those contacts this step
    "tilt",                      # the box tilt xy (periodic cell)
    "flips",                     # box flips so far (periodic cell)
))
SHEAR_PERIODIC_SPRING = replace(WALL_SHEAR_SPRING, style="shear/periodic/spring")

# by output name (names are unique here); STYLE_TABLES by fix style
FIX_STYLES = (MELT_LAYER, WALL_SHEAR_SPRING)
STYLE_TABLES = {s.style: s for s in FIX_STYLES + (SHEAR_PERIODIC_SPRING,)}

# enum ComputeClusterBond::Output (docs/compute_cluster_bond.md): the counts, then the size
# histogram, bin k holding the clusters of 2^(k+1) to 2^(k+2) - 1 grains (OUT_HIST0 + k)
CLUSTER_HISTOGRAM_BINS = 16      # ComputeClusterBond::NBINS
CLUSTER_BOND = FixOutputs("cluster/bond", "src_meltable/compute_cluster_bond.h", (
    "clusters",                  # clusters of two grains or more
    "largest",                   # grains in the largest cluster
    "in_clusters",               # grains in clusters
) + tuple(f"hist{k}" for k in range(CLUSTER_HISTOGRAM_BINS)), prefix="c")
COMPUTE_STYLES = (CLUSTER_BOND,)


def style_of(name: str) -> FixOutputs:
    """The fix style that has an output called `name` (names are unique across styles)."""
    found = [s for s in FIX_STYLES if name in s.names]
    if len(found) != 1:
        allowed = ", ".join(n for s in FIX_STYLES for n in s.names)
        what = f"no fix output '{name}'" if not found else f"fix output '{name}' is ambiguous"
        raise KeyError(f"{what} (allowed: {allowed})")
    return found[0]


def key(fix_id: str, name: str) -> str:
    """Thermo column of output `name` of the fix with ID `fix_id`: 'ID[n]'."""
    return style_of(name).of(fix_id)(name)


def column(block, fix_id: str, name: str):
    """The series of output `name` of the fix with ID `fix_id` in a thermo block."""
    return block[key(fix_id, name)]
