#!/usr/bin/env bash
# Quick stick-slip example: a 604-grain fault shear cell (h ~ 6.6 grain
# diameters) in the cyclic-melting regime, on N MPI ranks (default 2), then a
# plot of tau/sigma and (theta_mean - theta_0)/dtheta_m against t/t_gamma.
# Output in examples/quick/out/: log.cell, params.in, quick.png.
# About 2-3 minutes on 2 cores; QUICK_NSTEPS changes the length.  See docs/shear-cell.md.
# The launcher: MELTABLE_MPIRUN (default "mpirun --oversubscribe -np N"; e.g. "srun").
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
np="${1:-2}"
lmp="${MELTABLE_LMP:-$repo/build/lmp_meltable}"
mpirun_cmd="${MELTABLE_MPIRUN:-mpirun --oversubscribe -np $np}"
out="${MELTABLE_QUICK_OUT:-$here/out}"; mkdir -p "$out"; cd "$out"
export PYTHONPATH="$repo/post${PYTHONPATH:+:$PYTHONPATH}"
export OMPI_ALLOW_RUN_AS_ROOT="${OMPI_ALLOW_RUN_AS_ROOT:-1}" OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="${OMPI_ALLOW_RUN_AS_ROOT_CONFIRM:-1}"
# shellcheck source=/dev/null
source "$here/settings.sh"
read -r area ntop < <(python3 -c "
from meltable_post.packing import shear_cell
g = shear_cell('shear.data', seed=$QUICK_SEED)
print(g['area'], g['n_wall'])")
stock="$repo/examples/stock_shear"
$mpirun_cmd "$lmp" -in "$stock/in.prepare" -log log.prepare -screen none \
  -var deckdir "$stock" -var area "$area" -var ntop "$ntop" -var data shear.data -var prepared prepared.data
python3 -m meltable_post.params --G "$QUICK_G" --M "$QUICK_M" --h-over-delta "$QUICK_H_OVER_DELTA" \
  --h "$QUICK_H" --nsteps "$QUICK_NSTEPS" \
  --thermo-every "$QUICK_THERMO_EVERY" --dump-every "$QUICK_NSTEPS" > params.in
$mpirun_cmd "$lmp" -in "$repo/examples/shear_cell/in.shear_cell" -log log.cell \
  -screen none -var data prepared.data -var params params.in -var out quick
python3 -m meltable_post.plot_cell log.cell params.in quick.png
echo "wrote $out/log.cell and $out/quick.png"
