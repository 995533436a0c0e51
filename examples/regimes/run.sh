#!/usr/bin/env bash
# The three regimes of the fault shear cell at the paper's size (about 5,000
# grains: 24 x 12 wall grains, 21 gouge layers, h ~ 10 d), on N ranks:
#
#   bash examples/regimes/run.sh cyclic|fully_melting|non_melting [N]
#
# Points of the phase diagram (docs/model.md section 8, h/Delta = 0.1), each at least a factor 2
# inside its region by C1-C3, with the paper preset of meltable_post.drivers.params (docs/shear-cell.md):
#   cyclic          G = 1,  M = 0.5    (all of C1-C3 hold: C1 x2.5, C2 x10, C3 x5)
#   fully_melting   G = 20, M = 0.5    (C3 fails x4: M/G < h/Delta, the gouge cannot cool)
#   non_melting     G = 0.25, M = 0.05 (C1 fails x4: M < 2 h/Delta, a slip cannot melt; C2 x2.5, C3 x2)
# Environment: REGIME_NSTEPS (default 3,000,000 steps: several cycles; hours
# on a laptop, minutes on a cluster node), REGIME_PREP_STEPS (compression
# steps, default 30000), MELTABLE_REGIME_OUT (output folder, default
# examples/regimes/out/<regime>).  With srun: MELTABLE_MPIRUN="srun".
# Progress lines every 60 s (step, t/t_gamma, tau/sigma, melt fraction, ETA).
# Python: MELTABLE_PYTHON, else .venv/bin/python (scripts/setup.sh), else python3.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
regime="${1:?usage: run.sh cyclic|fully_melting|non_melting [N]}"
np="${2:-2}"
case "$regime" in
  cyclic)        G=1;  M=0.5 ;;
  fully_melting) G=20; M=0.5 ;;
  non_melting)   G=0.25; M=0.05 ;;
  *) echo "unknown regime '$regime' (allowed: cyclic, fully_melting, non_melting)" >&2; exit 2 ;;
esac
nsteps="${REGIME_NSTEPS:-3000000}"
prep="${REGIME_PREP_STEPS:-30000}"
lmp="${MELTABLE_LMP:-$repo/build/lmp_meltable}"
py="${MELTABLE_PYTHON:-}"
if [ -z "$py" ]; then
  if [ -x "$repo/.venv/bin/python" ]; then py="$repo/.venv/bin/python"; else py=python3; fi
fi
out="${MELTABLE_REGIME_OUT:-$here/out/$regime}"; mkdir -p "$out"; cd "$out"
export PYTHONPATH="$repo/post${PYTHONPATH:+:$PYTHONPATH}"
export OMPI_ALLOW_RUN_AS_ROOT="${OMPI_ALLOW_RUN_AS_ROOT:-1}" OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="${OMPI_ALLOW_RUN_AS_ROOT_CONFIRM:-1}"
read -r area ntop natoms < <("$py" -c "
from meltable_post.drivers.packing import shear_cell
g = shear_cell('shear.data', nx=24, nz=12, layers=21, seed=11)
print(g['area'], g['n_wall'], g['n_atoms'])")
echo "regime $regime: $natoms grains, G=$G M=$M, $nsteps steps on $np ranks"
echo "if the shear run stops, continue it in $out: $py -m meltable_post.drivers.run $repo/examples/shear_cell/in.shear_cell --np $np --lmp $lmp --log log.resume1 --var params params.in --var out $regime --var resume 1"
stock="$repo/examples/stock_shear"
"$py" -m meltable_post.drivers.run "$stock/in.prepare" --np "$np" --lmp "$lmp" --log log.prepare \
  --nsteps "$((prep + prep / 2))" --every 60 --var deckdir "$stock" \
  --var area "$area" --var ntop "$ntop" --var data shear.data --var prepared prepared.data \
  --var ncompress "$prep" --var nrelax "$((prep / 2))"
"$py" -m meltable_post.drivers.params --G "$G" --M "$M" --h-over-delta 0.1 --h 10 --cell walls \
  --nsteps "$nsteps" --thermo-every 1000 --dump-every 100000 > params.in
"$py" -m meltable_post.drivers.run "$repo/examples/shear_cell/in.shear_cell" --np "$np" --lmp "$lmp" --log log.cell \
  --every 60 --var data prepared.data --var params params.in --var out "$regime"
"$py" -m meltable_post.plots.plot_cell log.cell --params params.in --out "$regime.png"
