"""The version of meltable_post: that of the installed distribution
meltable-post, else of the source tree."""
from __future__ import annotations


def version() -> str:
    try:
        from importlib.metadata import version as dist_version
        return dist_version("meltable-post")
    except Exception:                      # not installed: running from the source tree
        return "0.1.0 (source tree)"
