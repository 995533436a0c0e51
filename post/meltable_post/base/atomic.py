"""Result files are written whole or not at all: the one way meltable_post
writes a file that a later step reads as finished (summary.json, events.csv,
the tables, figures and HDF5 files).

    from .atomic import replacing, write_text, copy
    with replacing(out / "table.csv") as tmp:      # write tmp; it becomes the file at the end
        ...
    write_text(out / "summary.json", text)

The content goes to a temporary file beside the target, which replaces the
target only once it is complete. If anything fails on the way (a full disk,
an unwritable or missing folder), the temporary file is removed, the target is
left as it was, and the OSError names the target and says why.
"""
from __future__ import annotations

import os
import shutil
from contextlib import contextmanager
from pathlib import Path


def write_error(path, err: OSError) -> OSError:
    """err as an OSError whose message names the file that could not be written."""
    new = OSError(f"cannot write {path}: {err.strerror or err}")
    new.errno = err.errno
    return new


@contextmanager
def replacing(path, tmp_name: str | None = None):
    """Yield a temporary path beside `path`; it replaces `path` when the block ends
    without an error. tmp_name: the temporary's file name (default NAME.tmp; a
    writer that reads the format from the suffix gives one that keeps it)."""
    path = Path(path)
    tmp = path.with_name(tmp_name or path.name + ".tmp")
    try:
        yield tmp
        os.replace(tmp, path)
    except OSError as err:
        _remove(tmp)
        raise write_error(path, err) from err
    except BaseException:
        _remove(tmp)
        raise


def _remove(tmp: Path) -> None:
    try:
        tmp.unlink(missing_ok=True)
    except OSError:
        pass                                  # the folder itself is gone or unwritable


def write_text(path, text: str) -> None:
    with replacing(path) as tmp:
        with open(tmp, "w") as fh:
            fh.write(text)


def copy(src, dst) -> None:
    with replacing(dst) as tmp:
        shutil.copyfile(src, tmp)
