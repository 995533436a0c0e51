"""Read a parameter file written by meltable_post.drivers.params (deck_variables):
its numeric deck variables and the point of its header line.

    from meltable_post.readers.paramfile import read_params
    p = read_params("params.in")          # {"kd": .., "vd": .., ...}
"""
from __future__ import annotations

import re


def read_point(path) -> dict:
    """The point a parameter file was written for, from the header line of
    deck_variables ("# shear cell: G = 1, M = 0.5, h/Delta = 0.1, ..."):
    {"G": .., "M": .., "h_over_delta": .., "t_gamma": .., "Delta": .., "tau_p_over_sigma": ..}."""
    head = open(path).readline()
    if not head.startswith("# shear cell:"):
        raise ValueError(f"{path}: no '# shear cell:' header (not written by meltable_post.params)")
    names = {"h/Delta": "h_over_delta", "tau_p/sigma": "tau_p_over_sigma"}
    pairs = (part.strip().split(" = ") for part in head.split(":", 1)[1].split(","))
    return {names.get(k, k): float(v) for k, v in pairs}


def read_params(path) -> dict:
    """The numeric `variable NAME index|equal VALUE` lines of a parameter file
    written by deck_variables: {NAME: float(VALUE)} (word values are left out)."""
    out = {}
    for line in open(path):
        m = re.match(r"\s*variable\s+(\w+)\s+(?:equal|index)\s+(\S+)", line)
        if m:
            try:
                out[m.group(1)] = float(m.group(2))
            except ValueError:
                continue
    return out
