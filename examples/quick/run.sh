#!/usr/bin/env bash
# Quick stick-slip example: the paper's fully periodic fault shear cell, 495
# grains (h ~ 6.6 grain diameters), in the cyclic-melting regime with the
# paper preset, on N MPI ranks (default 2), then a
# plot of tau/sigma and (theta_mean - theta_0)/dtheta_m against t/t_gamma.
# Output in examples/quick/out/: log.cell, params.in, quick.png, the packing.
# About 3 minutes on 2 idle cores; QUICK_NSTEPS changes the length.  See docs/shear-cell.md.
# The runs print a progress line every 10 s (step, t/t_gamma, tau/sigma, melt
# fraction, ETA: meltable_post.drivers.run).  The launcher: MELTABLE_MPIRUN ({np} =
# ranks; e.g. "srun"; default "mpirun -np N", allowed to oversubscribe).
# Python: MELTABLE_PYTHON, else .venv/bin/python (scripts/setup.sh), else python3.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
np="${1:-2}"
lmp="${MELTABLE_LMP:-$repo/build/lmp_meltable}"
py="${MELTABLE_PYTHON:-}"
if [ -z "$py" ]; then
  if [ -x "$repo/.venv/bin/python" ]; then py="$repo/.venv/bin/python"; else py=python3; fi
fi
out="${MELTABLE_QUICK_OUT:-$here/out}"; mkdir -p "$out"; cd "$out"
export PYTHONPATH="$repo/post${PYTHONPATH:+:$PYTHONPATH}"
export OMPI_ALLOW_RUN_AS_ROOT="${OMPI_ALLOW_RUN_AS_ROOT:-1}" OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="${OMPI_ALLOW_RUN_AS_ROOT_CONFIRM:-1}"
# shellcheck source=/dev/null
source "$here/settings.sh"
# the paper's periodic cell: the loose gouge, compressed to sigma (meltable_post.drivers.run.prepare_periodic_cell)
read -r area h n < <("$py" -c "
from meltable_post.drivers.run import prepare_periodic_cell
g = prepare_periodic_cell('.', seed=$QUICK_SEED, nranks=$np, lmp='$lmp')
print(g['area'], g['h'], g['n_atoms'])")
echo "quick example: $n grains (periodic cell, height $h), G=$QUICK_G M=$QUICK_M h/Delta=$QUICK_H_OVER_DELTA, $QUICK_NSTEPS steps on $np ranks"
"$py" -m meltable_post.drivers.params --G "$QUICK_G" --M "$QUICK_M" --h-over-delta "$QUICK_H_OVER_DELTA" \
  --h "$h" --cell periodic --area "$area" --nsteps "$QUICK_NSTEPS" --dt-fraction "$QUICK_DT_FRACTION" \
  --thermo-every "$QUICK_THERMO_EVERY" --dump-every "$QUICK_NSTEPS" > params.in
"$py" -m meltable_post.drivers.run "$repo/examples/shear_cell/in.shear_cell" --np "$np" --lmp "$lmp" --log log.cell \
  --var data prepared.data --var params params.in --var out quick --var restart_every "$QUICK_RESTART_EVERY"
"$py" -m meltable_post.plots.plot_cell log.cell --params params.in --out quick.png
echo "wrote $out/log.cell and $out/quick.png"
