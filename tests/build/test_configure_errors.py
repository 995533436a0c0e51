"""Bad build input stops the configure with one message that says what is
wrong and how to fix it (docs/building.md).  Each case fails before any
source is copied, so these run in seconds."""
import hashlib
import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def configure(tmp_path, *args):
    env = dict(os.environ)
    proc = subprocess.run(["cmake", "-S", str(REPO), "-B", str(tmp_path / "b"), *args],
                          capture_output=True, text=True, env=env, timeout=300)
    return proc.returncode, proc.stdout + proc.stderr


def test_source_dir_that_is_not_liggghts(tmp_path):
    (tmp_path / "notliggghts").mkdir()
    rc, out = configure(tmp_path, f"-DLIGGGHTS_SOURCE_DIR={tmp_path / 'notliggghts'}")
    assert rc != 0
    assert "has no src/ folder" in out and "LIGGGHTS_SOURCE_DIR" in out


def test_source_dir_with_wrong_version(tmp_path):
    src = tmp_path / "old" / "src"
    src.mkdir(parents=True)
    for f in ("pair_gran.h", "granular_pair_style.h", "fix_contact_history.cpp"):
        (src / f).write_text("")
    (src / "version_liggghts.txt").write_text("3.7.0\n")
    rc, out = configure(tmp_path, f"-DLIGGGHTS_SOURCE_DIR={tmp_path / 'old'}")
    assert rc != 0
    assert "version '3.7.0'" in out and "needs 3.8.0" in out


def test_tarball_with_wrong_hash(tmp_path):
    bad = tmp_path / "liggghts_3.8.0+repack1.orig.tar.xz"
    bad.write_bytes(b"not the tarball")
    rc, out = configure(tmp_path, f"-DLIGGGHTS_TARBALL={bad}")
    assert rc != 0
    assert hashlib.sha256(b"not the tarball").hexdigest() in out
    assert "c18721d9a870c5170f03b91e4f1ffe13335c66ed1f0ff2c64ebd3be91c37867a" in out


def test_no_network(tmp_path):
    # an empty cache and a mirror nobody listens on: the download fails
    rc, out = configure(tmp_path, f"-DLIGGGHTS_CACHE_DIR={tmp_path / 'cache'}",
                        "-DLIGGGHTS_TARBALL_URLS=http://127.0.0.1:9/liggghts.tar.xz")
    assert rc != 0
    assert "could not obtain the LIGGGHTS 3.8.0 source tarball" in out
    assert "LIGGGHTS_TARBALL" in out and "LIGGGHTS_SOURCE_DIR" in out
    assert not (tmp_path / "cache" / "liggghts_3.8.0+repack1.orig.tar.xz").exists()
