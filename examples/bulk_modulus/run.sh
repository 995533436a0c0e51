#!/usr/bin/env bash
# Bulk (Young's) modulus of the prepared 604-grain quick packing: prepare it as the quick example
# does, load it oedometrically in steps of the normal stress (in.modulus, stock Hertz contacts, which
# the meltable contact equals without melt), fit the slopes (fit_modulus.py).  About 1 minute on 1 core.
# Output in examples/bulk_modulus/out/: levels.dat, log.modulus, modulus.png.  See docs/shear-cell.md.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
lmp="${MELTABLE_LMP:-$repo/build/lmp_meltable}"
mpirun="${MELTABLE_MPIRUN:-mpirun}"
out="${MELTABLE_MODULUS_OUT:-$here/out}"; mkdir -p "$out"; cd "$out"
export PYTHONPATH="$repo/post${PYTHONPATH:+:$PYTHONPATH}"
export OMPI_ALLOW_RUN_AS_ROOT="${OMPI_ALLOW_RUN_AS_ROOT:-1}" OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="${OMPI_ALLOW_RUN_AS_ROOT_CONFIRM:-1}"
read -r area ntop < <(python3 -c "
from meltable_post.packing import shear_cell
g = shear_cell('shear.data', seed=3)
print(g['area'], g['n_wall'])")
stock="$repo/examples/stock_shear"
$mpirun -np 1 "$lmp" -in "$stock/in.prepare" -log log.prepare -screen none \
  -var deckdir "$stock" -var area "$area" -var ntop "$ntop" -var data shear.data -var prepared prepared.data
$mpirun -np 1 "$lmp" -in "$here/in.modulus" -log log.modulus -screen none -var data prepared.data
python3 "$here/fit_modulus.py"
