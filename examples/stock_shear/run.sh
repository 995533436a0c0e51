#!/usr/bin/env bash
# Prepare and shear the stock shear cell on N ranks (default 2), then plot
# shear stress, normal stress and kinetic energy.  Output in examples/stock_shear/out/.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
np="${1:-2}"
lmp="${MELTABLE_LMP:-$repo/build/lmp_meltable}"
out="$here/out"; mkdir -p "$out"; cd "$out"
export PYTHONPATH="$repo/post${PYTHONPATH:+:$PYTHONPATH}"
export OMPI_ALLOW_RUN_AS_ROOT="${OMPI_ALLOW_RUN_AS_ROOT:-1}" OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="${OMPI_ALLOW_RUN_AS_ROOT_CONFIRM:-1}"
read -r area ntop < <(python3 -c "
from meltable_post.packing import shear_cell
g = shear_cell('shear.data', seed=1)
print(g['area'], g['n_wall'])")
vars=(-var deckdir "$here" -var area "$area" -var ntop "$ntop")
mpirun --oversubscribe -np "$np" "$lmp" -in "$here/in.prepare" -log log.prepare -screen none "${vars[@]}"
mpirun --oversubscribe -np "$np" "$lmp" -in "$here/in.shear" -log log.shear -screen none "${vars[@]}" \
  -var nshear 60000
python3 -m meltable_post.plot_thermo log.shear shear.png --x Step --y tau sig_yy ke_gouge
echo "wrote $out/log.shear and $out/shear.png"
