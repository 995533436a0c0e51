#!/usr/bin/env bash
# Bulk (Young's) modulus of the prepared 604-grain quick packing: prepare it as the quick example
# does, load it oedometrically in steps of the normal stress (in.modulus, stock Hertz contacts, which
# the meltable contact equals without melt), fit the slopes (fit_modulus.py).  About 1 minute on 1 core.
# Output in examples/bulk_modulus/out/: levels.dat, log.modulus, modulus.png.  See docs/shear-cell.md.
# The launcher: MELTABLE_MPIRUN ({np} = ranks; e.g. "srun"; default "mpirun -np 1"), as the other
# examples (meltable_post.drivers.run).  Python: MELTABLE_PYTHON, else .venv/bin/python (scripts/setup.sh),
# else python3.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
lmp="${MELTABLE_LMP:-$repo/build/lmp_meltable}"
py="${MELTABLE_PYTHON:-}"
if [ -z "$py" ]; then
  if [ -x "$repo/.venv/bin/python" ]; then py="$repo/.venv/bin/python"; else py=python3; fi
fi
out="${MELTABLE_MODULUS_OUT:-$here/out}"; mkdir -p "$out"; cd "$out"
export PYTHONPATH="$repo/post${PYTHONPATH:+:$PYTHONPATH}"
export OMPI_ALLOW_RUN_AS_ROOT="${OMPI_ALLOW_RUN_AS_ROOT:-1}" OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="${OMPI_ALLOW_RUN_AS_ROOT_CONFIRM:-1}"
read -r area ntop < <("$py" -c "
from meltable_post.drivers.packing import shear_cell
g = shear_cell('shear.data', seed=3)
print(g['area'], g['n_wall'])")
stock="$repo/examples/stock_shear"
"$py" -m meltable_post.drivers.run "$stock/in.prepare" --np 1 --lmp "$lmp" --log log.prepare --quiet \
  --var deckdir "$stock" --var area "$area" --var ntop "$ntop" --var data shear.data --var prepared prepared.data
"$py" -m meltable_post.drivers.run "$here/in.modulus" --np 1 --lmp "$lmp" --log log.modulus --quiet --var data prepared.data
"$py" "$here/fit_modulus.py"
