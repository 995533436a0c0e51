#!/usr/bin/env bash
# Set up a machine for meltable and build lmp_meltable.
#   - installs what a Debian 12 machine lacks (compilers, cmake, ninja, ccache,
#     Open MPI, GoogleTest; Python packages numpy, h5py, matplotlib, pytest,
#     scipy, networkx), only when something is missing;
#   - configures and builds in ./build (incremental: a second run recompiles
#     nothing that did not change).
# Idempotent; quick when all is there.  Environment:
#   MELTABLE_BUILD_DIR (default build), MELTABLE_JOBS (default nproc),
#   MELTABLE_CMAKE_ARGS (extra cmake arguments, e.g. -DLIGGGHTS_SOURCE_DIR=...)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
build_dir="${MELTABLE_BUILD_DIR:-build}"
jobs="${MELTABLE_JOBS:-$(nproc)}"

say() { printf '[setup] %s\n' "$*"; }

as_root() {
  if [ "$(id -u)" = 0 ]; then "$@"
  elif command -v sudo >/dev/null; then sudo "$@"
  else echo "[setup] need root (or sudo) to run: $*" >&2; exit 1; fi
}

# --- system packages -----------------------------------------------------------
need_pkgs=()
command -v g++      >/dev/null || need_pkgs+=(g++)
command -v make     >/dev/null || need_pkgs+=(make)
command -v cmake    >/dev/null || need_pkgs+=(cmake)
command -v ninja    >/dev/null || need_pkgs+=(ninja-build)
command -v ccache   >/dev/null || need_pkgs+=(ccache)
command -v mpicxx   >/dev/null || need_pkgs+=(libopenmpi-dev)
command -v mpirun   >/dev/null || need_pkgs+=(openmpi-bin)
command -v xz       >/dev/null || need_pkgs+=(xz-utils)
[ -f /usr/include/gtest/gtest.h ] || need_pkgs+=(libgtest-dev)
command -v python3  >/dev/null || need_pkgs+=(python3 python3-pip)
if [ ${#need_pkgs[@]} -gt 0 ]; then
  if ! command -v apt-get >/dev/null; then
    echo "[setup] missing: ${need_pkgs[*]}; install them with your package manager" >&2; exit 1
  fi
  say "installing ${need_pkgs[*]}"
  export DEBIAN_FRONTEND=noninteractive
  as_root apt-get update -q
  as_root apt-get install -y -q --no-install-recommends "${need_pkgs[@]}"
fi

# --- Python packages -------------------------------------------------------------
py_missing=()
for mod in numpy h5py matplotlib pytest scipy networkx; do
  python3 -c "import $mod" 2>/dev/null || py_missing+=("$mod")
done
if [ ${#py_missing[@]} -gt 0 ]; then
  say "installing Python packages ${py_missing[*]}"
  if ! python3 -m pip install -q "${py_missing[@]}" 2>/dev/null; then
    # Debian's own python3 refuses pip by default; use Debian's packages there.
    debs=(); for m in "${py_missing[@]}"; do debs+=("python3-$m"); done
    as_root apt-get install -y -q --no-install-recommends "${debs[@]}" \
      || python3 -m pip install -q --break-system-packages "${py_missing[@]}"
  fi
fi

# --- configure and build -----------------------------------------------------------
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  say "configuring $build_dir"
  # shellcheck disable=SC2086
  cmake -S . -B "$build_dir" "${generator[@]}" ${MELTABLE_CMAKE_ARGS:-}
elif [ -n "${MELTABLE_CMAKE_ARGS:-}" ]; then
  # shellcheck disable=SC2086
  cmake -S . -B "$build_dir" ${MELTABLE_CMAKE_ARGS}
fi
say "building lmp_meltable and the tests in $build_dir ($jobs jobs)"
cmake --build "$build_dir" -j "$jobs"
say "ready: $build_dir/lmp_meltable"
