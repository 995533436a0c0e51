"""The thermo of a shear-cell run (examples/shear_cell/in.shear_cell) by
column name, its logs joined; HEAT and WALL name the outputs of its fixes
`heat` (fix melt/layer) and `wall` (fix wall/shear/spring or
shear/periodic/spring).

    from meltable_post.readers.series import WALL, series
    s = series(["log.cell", "log.resume1"])
    tau = s[WALL("tau_over_sigma")]
"""
from __future__ import annotations

from pathlib import Path

from .logfile import join_blocks, read_thermo
from .outputs import MELT_LAYER, WALL_SHEAR_SPRING

# the fixes of examples/shear_cell/in.shear_cell
HEAT, WALL = MELT_LAYER.of("heat"), WALL_SHEAR_SPRING.of("wall")


def series(logs):
    """The thermo of the shear-cell runs of a log, or of several logs of one
    run in order (a run and its continuations), joined: column name -> array.
    Only the blocks with the wall's outputs count; a block starting at step s
    replaces the rows at steps >= s before it (a continuation)."""
    logs = [logs] if isinstance(logs, (str, Path)) else list(logs)
    blocks = [b for log in logs for b in read_thermo(str(log)) if WALL("tau_over_sigma") in b and b.nrows]
    if not blocks:
        raise ValueError(f"no shear-cell thermo (column {WALL('tau_over_sigma')}) in {', '.join(map(str, logs))}")
    return join_blocks(blocks)
