#!/usr/bin/env bash
# Set up a machine for meltable and build lmp_meltable (docs/building.md).
#   - checks the tools: a C++17 compiler, make, CMake, MPI (mpicxx, mpirun),
#     xz, Python 3 with venv; ninja and ccache are used when present, never
#     required; GoogleTest only when the tests are built;
#   - installs what is missing with apt-get, only on Debian/Ubuntu and only
#     when something is missing (as root, or through sudo); anywhere else
#     (a cluster login node with modules) it names what is missing and stops;
#   - makes a Python virtual environment (default .venv in the repository,
#     with the system's site packages visible) and installs into it, with
#     pip, the Python packages that are missing (numpy, h5py, matplotlib,
#     scipy, pytest, networkx; pyvista with the tests) and meltable_post itself (editable: the
#     `meltable` command, .venv/bin/meltable);
#   - configures and builds in ./build (incremental: a second run recompiles
#     nothing that did not change); the ctest Python tests run with the
#     virtual environment's python.
# Idempotent; quick when all is there.  Environment:
#   MELTABLE_BUILD_DIR    build folder (default build)
#   MELTABLE_JOBS         parallel compile jobs (default nproc)
#   MELTABLE_CMAKE_ARGS   extra cmake arguments (e.g. -DLIGGGHTS_SOURCE_DIR=...)
#   MELTABLE_VENV         the virtual environment (default <repository>/.venv)
#   MELTABLE_PIP_ARGS     extra pip arguments (e.g. --index-url URL, --find-links DIR)
#   MELTABLE_TESTS        1: the tests are needed (GoogleTest installed or an
#                         error); 0: build no tests; default: build them when
#                         GoogleTest is there or can be installed
#   MELTABLE_PICTURES=1   also install PyVista (`meltable stages`; MELTABLE_TESTS=1 does too)
#   MELTABLE_PREFIX       after the build, cmake --install into this prefix
#                         (bin/lmp_meltable)
#   MELTABLE_CONFIGURE_ONLY=1  stop after the configure
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
build_dir="${MELTABLE_BUILD_DIR:-build}"
jobs="${MELTABLE_JOBS:-$(nproc 2>/dev/null || echo 2)}"
venv="$(realpath -ms "${MELTABLE_VENV:-$here/.venv}")"     # absolute, as its scripts name it
tests="${MELTABLE_TESTS:-auto}"

say() { printf '[setup] %s\n' "$*"; }
die() { printf '[setup] error: %s\n' "$*" >&2; exit 1; }

can_root() { [ "$(id -u)" = 0 ] || command -v sudo >/dev/null; }
as_root() { if [ "$(id -u)" = 0 ]; then "$@"; else sudo "$@"; fi; }
have_gtest() {
  local d
  for d in /usr/include /usr/local/include ${GTEST_ROOT:+"$GTEST_ROOT/include"}; do
    [ -f "$d/gtest/gtest.h" ] && return 0
  done
  return 1
}

# --- system tools ------------------------------------------------------------------
need_pkgs=()
missing_tools=()
want() { command -v "$1" >/dev/null || { missing_tools+=("$1"); need_pkgs+=("$2"); }; }
want g++     g++
want make    make
want cmake   cmake
want mpicxx  libopenmpi-dev
want mpirun  openmpi-bin
want xz      xz-utils
want python3 python3
if ! command -v python3 >/dev/null; then need_pkgs+=(python3-venv)
elif ! python3 -c "import ensurepip, venv" 2>/dev/null; then
  missing_tools+=("python3 venv module"); need_pkgs+=(python3-venv)
fi
case "$tests" in
  0|1|auto) ;;
  *) die "MELTABLE_TESTS='$tests': allowed 0, 1 or unset (auto)" ;;
esac
if [ "$tests" != 0 ] && ! have_gtest; then
  if [ "$tests" = 1 ] || { command -v apt-get >/dev/null && can_root; }; then
    missing_tools+=(GoogleTest); need_pkgs+=(libgtest-dev)
  else
    say "GoogleTest not found (and no apt-get/root to install it): building without the tests"
    tests=0
  fi
fi
if [ ${#need_pkgs[@]} -gt 0 ]; then
  if ! command -v apt-get >/dev/null || ! can_root; then
    die "missing: ${missing_tools[*]}. Install or load them (e.g. 'module load gcc cmake openmpi python'), then run this again; see docs/building.md, 'On a cluster'."
  fi
  # when apt-get runs anyway, take the optional build speed-ups too
  command -v ninja  >/dev/null || need_pkgs+=(ninja-build)
  command -v ccache >/dev/null || need_pkgs+=(ccache)
  [ -f /etc/ssl/certs/ca-certificates.crt ] || need_pkgs+=(ca-certificates)
  say "installing with apt-get: ${need_pkgs[*]}"
  export DEBIAN_FRONTEND=noninteractive
  as_root apt-get update -q
  as_root apt-get install -y -q --no-install-recommends "${need_pkgs[@]}"
fi
[ "$tests" = auto ] && tests=1

# --- Python: a virtual environment ---------------------------------------------------
py="$venv/bin/python"
# a venv copied from another folder runs that folder's code: its scripts name the old path
if [ -f "$venv/bin/meltable" ] && [ "$(head -n 1 "$venv/bin/meltable")" != "#!$venv/bin/python" ]; then
  say "$venv was made for another folder ($(head -n 1 "$venv/bin/meltable" | cut -c3-)): making it again"
  rm -rf "$venv"
fi
if ! "$py" -m pip --version >/dev/null 2>&1; then
  say "making the Python virtual environment $venv"
  if ! python3 -m venv --clear --system-site-packages "$venv"; then
    command -v apt-get >/dev/null && can_root \
      || die "python3 -m venv $venv failed (Debian: apt-get install python3-venv; elsewhere a Python with venv and ensurepip)"
    say "installing python3-venv with apt-get"
    as_root apt-get install -y -q --no-install-recommends python3-venv
    python3 -m venv --clear --system-site-packages "$venv" || die "python3 -m venv $venv failed"
  fi
fi
py_missing=()
py_needed=(numpy h5py matplotlib scipy pytest networkx)
# PyVista (VTK) renders the grain pictures of `meltable stages`: with the tests, or on request
if [ "${MELTABLE_TESTS:-}" = 1 ] || [ "${MELTABLE_PICTURES:-}" = 1 ]; then py_needed+=(pyvista); fi
for mod in "${py_needed[@]}"; do
  "$py" -c "import $mod" 2>/dev/null || py_missing+=("$mod")
done
# shellcheck disable=SC2086
pip_install() { "$py" -m pip install --disable-pip-version-check -q ${MELTABLE_PIP_ARGS:-} "$@"; }
if [ ${#py_missing[@]} -gt 0 ]; then
  say "installing Python packages into $venv: ${py_missing[*]}"
  pip_install "${py_missing[@]}" \
    || die "pip could not install ${py_missing[*]} into $venv (offline? set MELTABLE_PIP_ARGS, e.g. --find-links DIR)"
fi
if [ ! -x "$venv/bin/meltable" ] || ! "$py" -c "import meltable_post.cli" 2>/dev/null; then
  say "installing meltable_post (editable) into $venv: the meltable command"
  pip_install -e "$here/post" || pip_install --no-build-isolation -e "$here/post" \
    || die "pip could not install $here/post into $venv"
fi

# --- configure and build -----------------------------------------------------------
generator=()
if command -v ninja >/dev/null; then generator=(-G Ninja)
else say "ninja not found: using make"; fi
use_ccache=ON
command -v ccache >/dev/null || { use_ccache=OFF; say "ccache not found: compiling without it"; }
cache="$build_dir/CMakeCache.txt"
# a build folder copied from another clone keeps that clone's paths: CMake refuses it
if [ -f "$cache" ]; then
  made_for="$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$cache")"
  if [ -n "$made_for" ] && [ "$made_for" != "$here" ]; then
    say "$build_dir was configured for $made_for: building it again here"
    rm -rf "$build_dir"
  fi
fi
configure_args=("-DPython3_EXECUTABLE:FILEPATH=$py" "-DMELTABLE_BUILD_TESTS=$([ "$tests" = 1 ] && echo ON || echo OFF)"
                "-DMELTABLE_USE_CCACHE=$use_ccache")
if [ ! -f "$cache" ]; then
  say "configuring $build_dir"
  # shellcheck disable=SC2086
  cmake -S . -B "$build_dir" "${generator[@]}" "${configure_args[@]}" ${MELTABLE_CMAKE_ARGS:-}
elif [ -n "${MELTABLE_CMAKE_ARGS:-}" ] || ! grep -qxF "Python3_EXECUTABLE:FILEPATH=$py" "$cache" \
     || ! grep -qx "MELTABLE_BUILD_TESTS:BOOL=$([ "$tests" = 1 ] && echo ON || echo OFF)" "$cache"; then
  say "reconfiguring $build_dir"
  # shellcheck disable=SC2086
  cmake -S . -B "$build_dir" "${configure_args[@]}" ${MELTABLE_CMAKE_ARGS:-}
fi
if [ "${MELTABLE_CONFIGURE_ONLY:-0}" = 1 ]; then
  say "configured $build_dir (MELTABLE_CONFIGURE_ONLY=1: not built)"
  exit 0
fi
say "building lmp_meltable$([ "$tests" = 1 ] && echo ' and the tests') in $build_dir ($jobs jobs)"
cmake --build "$build_dir" -j "$jobs"
if [ -n "${MELTABLE_PREFIX:-}" ]; then
  cmake --install "$build_dir" --prefix "$MELTABLE_PREFIX"
  say "installed $MELTABLE_PREFIX/bin/lmp_meltable"
fi
say "ready: $build_dir/lmp_meltable; Python tools: $venv/bin/meltable (or: source $venv/bin/activate)"
