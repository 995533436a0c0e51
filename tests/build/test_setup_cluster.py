"""scripts/setup.sh as on a cluster login node (docs/building.md, "On a
cluster"): compilers, CMake, MPI and Python on PATH, but no ninja, no
ccache, and no apt-get or sudo to call (stand-ins that record a call and
fail).  It must configure with make, without ccache, with the ctest Python
tests on the virtual environment's python, and never try to install.  With
a tool missing and nothing to install it with, it stops with one message
naming the tool and the module to load.  Configure only
(MELTABLE_CONFIGURE_ONLY=1), in a temporary build folder."""
import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
DROPPED = {"ninja", "ninja-build", "ccache"}


def path_without(tmp_path, dropped, installer_stubs=True):
    """A PATH of one folder: links to every program on PATH but `dropped`,
    and apt-get and sudo stand-ins that leave a mark and fail (or none)."""
    farm = tmp_path / "bin"
    farm.mkdir()
    for d in os.environ.get("PATH", "").split(os.pathsep):
        if not d or not os.path.isdir(d):
            continue
        for name in os.listdir(d):
            f = os.path.join(d, name)
            if name in dropped or (farm / name).exists() or not os.access(f, os.X_OK) or os.path.isdir(f):
                continue
            (farm / name).symlink_to(f)
    for name in ("apt-get", "sudo"):
        stub = farm / name
        if stub.exists() or stub.is_symlink():
            stub.unlink()
        if not installer_stubs:
            continue
        stub.write_text(f"#!/bin/sh\necho {name} \"$@\" >> {tmp_path}/installer-called\nexit 1\n")
        stub.chmod(0o755)
    return str(farm)


def venv_dir(tmp_path):
    """The virtual environment the tests run in (ctest: setup.sh's), else a new one."""
    return sys.prefix if sys.prefix != sys.base_prefix else str(tmp_path / "venv")


def setup(tmp_path, path, **env):
    e = dict(os.environ, PATH=path, MELTABLE_BUILD_DIR=str(tmp_path / "b"), MELTABLE_CONFIGURE_ONLY="1",
             MELTABLE_VENV=venv_dir(tmp_path), **env)
    e.pop("MELTABLE_CMAKE_ARGS", None)
    return subprocess.run(["bash", str(REPO / "scripts" / "setup.sh")], capture_output=True, text=True,
                          env=e, timeout=600)


def test_setup_without_ninja_ccache_or_root(tmp_path):
    proc = setup(tmp_path, path_without(tmp_path, DROPPED))
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out[-4000:]
    assert not (tmp_path / "installer-called").exists(), (tmp_path / "installer-called").read_text()
    assert "ninja not found: using make" in out and "ccache not found" in out
    cache = (tmp_path / "b" / "CMakeCache.txt").read_text()
    assert "CMAKE_GENERATOR:INTERNAL=Unix Makefiles" in cache
    assert "MELTABLE_USE_CCACHE:BOOL=OFF" in cache
    assert "ccache" not in "".join(l for l in cache.splitlines() if "COMPILER_LAUNCHER" in l)
    py = Path(venv_dir(tmp_path)) / "bin" / "python"
    assert f"Python3_EXECUTABLE:FILEPATH={py}" in cache
    assert (tmp_path / "b" / "Makefile").is_file()
    ctest = (tmp_path / "b" / "tests" / "CTestTestfile.cmake").read_text()
    assert f'"{py}" "-m" "pytest"' in ctest                  # the Python tests use the venv's python
    assert (Path(venv_dir(tmp_path)) / "bin" / "meltable").exists()


def test_missing_tool_without_installer_names_it(tmp_path):
    proc = setup(tmp_path, path_without(tmp_path, DROPPED | {"cmake"}, installer_stubs=False))
    assert proc.returncode != 0
    errors = [l for l in proc.stderr.splitlines() if l.startswith("[setup] error:")]
    assert len(errors) == 1, proc.stderr
    assert "missing: cmake" in errors[0] and "module load" in errors[0]
    assert not (tmp_path / "b").exists()
