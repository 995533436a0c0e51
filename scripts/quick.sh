#!/usr/bin/env bash
# Set up, build, and run the quick example on 2 MPI ranks, then plot it.
# Output: examples/<example>/out/ (log, plot PNG).  MELTABLE_NP sets the ranks.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
bash scripts/setup.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
exec bash examples/quick/run.sh "${MELTABLE_NP:-2}"
