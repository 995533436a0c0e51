"""meltable h5 RUN_DIR on a constructed run folder laid out as
examples/shear_cell/in.shear_cell and fix melt/layer write it: the HDF5 file
is read back with h5py and every field compared with the values written
into the dumps, the bond events file and the logs (a killed run and its
continuation); the XDMF file is parsed with xml.etree and each data item
checked against the HDF5 dataset it names (path, shape, type), the time of
each grid against the thermo's Time at the snapshot's step."""
import gzip
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import numpy as np
import pytest

from meltable_post.drivers.h5 import convert
from meltable_post.drivers.params import deck_variables, shear_cell_params
from meltable_post.readers.outputs import MELT_LAYER, WALL_SHEAR_SPRING  # noqa: E402

POST = Path(__file__).resolve().parents[2] / "post"
COLUMNS = "id type x y z vx vy vz radius f_Temp f_meltThickness c_cl"
N = 5


def grains_at(step):
    """Rows (id order) of the constructed snapshot at `step`: every value a function of (id, step)."""
    ids = np.arange(1, N + 1)
    s = step / 10.0
    return np.column_stack([ids, 1 + ids % 2, ids + 0.5 * s, 2 * ids + 0.25, -ids * s, ids * 0.125 + s,
                            -ids * 0.25, s * 0.5 + ids, 0.4 + 0.01 * ids, 0.1 * ids + s, 0.001 * ids * s,
                            np.where(ids < 3, 1, ids)])


def snapshot_text(step, order):
    rows = grains_at(step)[order]
    body = "\n".join(" ".join(repr(float(v)) if k not in (0, 1, 11) else str(int(v)) for k, v in enumerate(r))
                     for r in rows)
    return (f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{N}\nITEM: BOX BOUNDS pp ff pp\n"
            f"0 10\n-0.5 20.9\n0 5\nITEM: ATOMS {COLUMNS}\n{body}\n")


THERMO_HEAD = "Step Time wall[6] heat[3] theta_ha theta_ha\n"


def log_text(rows, end=True):
    text = ("LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0 + meltable 0.1.0)\n"
            "fix wall top wall/shear/spring sigma 1 kd 0.1 vd 0.1 etad 0.01 bottom bottom gouge gouge\n"
            "fix heat gouge melt/layer theta0 0 bond_events cell.bond_events\n" + THERMO_HEAD)
    text += "".join(" ".join(repr(float(v)) for v in r) + "\n" for r in rows)
    return text + ("Loop time of 1 on 1 procs for 40 steps with 5 atoms\n" if end else "")


@pytest.fixture
def run_dir(tmp_path):
    d = tmp_path / "run"
    d.mkdir()
    p = shear_cell_params(1.0, 0.8, 0.3, 6.6)
    (d / "params.in").write_text(deck_variables(p, 40, 10, 20))
    # the run dumps steps 0 and 20 (rows out of id order, as several ranks write them), then is
    # killed after step 30; its continuation (from a restart at step 20) dumps 20 again and 40, gzipped
    (d / "cell.grains").write_text(snapshot_text(0, [4, 2, 0, 1, 3]) + snapshot_text(20, [1, 0, 2, 4, 3]))
    with gzip.open(d / "cell.grains.resume1.gz", "wt") as fh:
        fh.write(snapshot_text(20, [0, 1, 2, 3, 4]) + snapshot_text(40, [3, 2, 1, 0, 4]))
    first = [[s, 0.5 * s, 0.01 * s, 0.0, 0.1 * s, 0.2 * s] for s in (0, 10, 20, 30)]
    (d / "log.cell").write_text(log_text(first, end=False) + "40 2")            # cut mid-row
    cont = [[s, 0.5 * s + 0.125, 0.02 * s, 0.5, 0.3 * s, 0.4 * s] for s in (20, 30, 40)]
    (d / "log.resume1").write_text(log_text(cont))
    (d / "log.prepare").write_text("LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)\nStep Atoms KinEng\n0 5 0\n")
    (d / "cell.bond_events").write_text(
        "# bond events of fix heat melt/layer: formed (freezing), melted, tension, shear (broken)\n"
        "# step time tag1 tag2 x y z mode\n"
        "12 6.25 1 2 0.5 1.5 2.5 formed\n"
        "31 15.5 2 4 -1 0 1e-3 tension\n")
    return d


def test_grains_bonds_thermo_params_read_back(run_dir):
    out, xmf = convert(run_dir, quiet=True)
    assert out == run_dir / "run.h5" and xmf == run_dir / "run.xmf"
    assert not list(run_dir.glob("*.part"))
    with h5py.File(out, "r") as h5:
        assert h5.attrs["format"] == "meltable-h5 1"
        assert h5.attrs["code_version"]
        assert "3.8.0" in h5.attrs["liggghts_version"]
        np.testing.assert_array_equal(h5["grains/steps"][:], [0, 20, 40])
        for step in (0, 20, 40):
            g = h5[f"grains/{step:012d}"]
            ref = grains_at(step)                                   # id order
            np.testing.assert_array_equal(g["id"][:], np.arange(1, N + 1))
            assert g["id"].dtype.kind == "i" and g["cluster_id"].dtype.kind == "i"
            np.testing.assert_array_equal(g["type"][:], ref[:, 1])
            np.testing.assert_array_equal(g["position"][:], ref[:, 2:5])
            np.testing.assert_array_equal(g["velocity"][:], ref[:, 5:8])
            np.testing.assert_array_equal(g["radius"][:], ref[:, 8])
            np.testing.assert_array_equal(g["temperature"][:], ref[:, 9])
            np.testing.assert_array_equal(g["melt_thickness"][:], ref[:, 10])
            np.testing.assert_array_equal(g["cluster_id"][:], ref[:, 11])
        # thermo: the continuation replaces the killed run's rows from step 20 on
        t = h5["thermo"]
        np.testing.assert_array_equal(t["Step"][:], [0, 10, 20, 30, 40])
        np.testing.assert_array_equal(t["Time"][:], [0, 5, 10.125, 15.125, 20.125])
        np.testing.assert_array_equal(t["theta_ha"][:], [0, 1, 6, 9, 12])
        np.testing.assert_array_equal(t["theta_ha#2"][:], [0, 2, 8, 12, 16])      # same 8 characters, kept
        assert t[WALL_SHEAR_SPRING.of("wall")("tau_over_sigma")].attrs["output"] == "wall/shear/spring tau_over_sigma"
        assert t[MELT_LAYER.of("heat")("melt_fraction")].attrs["output"] == "melt/layer melt_fraction"
        # the grains' time: the thermo's Time at the snapshot's step
        np.testing.assert_array_equal(h5["grains/time"][:], [0, 10.125, 20.125])
        e = h5["bond_events"]
        np.testing.assert_array_equal(e["step"][:], [12, 31])
        np.testing.assert_array_equal(e["time"][:], [6.25, 15.5])
        np.testing.assert_array_equal(e["tag1"][:], [1, 2])
        np.testing.assert_array_equal(e["tag2"][:], [2, 4])
        np.testing.assert_array_equal(e["position"][:], [[0.5, 1.5, 2.5], [-1, 0, 1e-3]])
        assert [m.decode() for m in e["mode"][:]] == ["formed", "tension"]
        p = h5["params"].attrs
        q = shear_cell_params(1.0, 0.8, 0.3, 6.6)
        assert p["kd"] == q["kd"] and p["dt"] == q["dt"] and p["nsteps"] == 40
        assert "variable bond_springs" in p["params_in"]


def test_xdmf_points_at_the_hdf5_datasets(run_dir):
    out, xmf = convert(run_dir, quiet=True)
    root = ET.parse(xmf).getroot()
    assert root.tag == "Xdmf"
    grids = root.find("Domain").findall("Grid")
    series = next(g for g in grids if g.get("Name") == "grains")
    assert series.get("GridType") == "Collection" and series.get("CollectionType") == "Temporal"
    steps = series.findall("Grid")
    assert len(steps) == 3
    with h5py.File(out, "r") as h5:
        times = h5["grains/time"][:]
        for grid, t in zip(steps, times):
            assert float(grid.find("Time").get("Value")) == t
            topo = grid.find("Topology")
            assert topo.get("TopologyType") == "Polyvertex" and int(topo.get("NumberOfElements")) == N
            assert grid.find("Geometry").get("GeometryType") == "XYZ"
            items = [grid.find("Geometry/DataItem")] + [a.find("DataItem") for a in grid.findall("Attribute")]
            names = {a.get("Name"): a.get("AttributeType") for a in grid.findall("Attribute")}
            assert names["velocity"] == "Vector"
            for field in ("temperature", "melt_thickness", "radius", "cluster_id", "id", "type"):
                assert names[field] == "Scalar"
            for item in items:
                fname, path = item.text.strip().split(":", 1)
                assert fname == "run.h5"                       # beside the XDMF file
                d = h5[path]
                assert tuple(int(n) for n in item.get("Dimensions").split()) == d.shape
                assert item.get("NumberType") == ("Int" if d.dtype.kind == "i" else "Float")
                assert int(item.get("Precision")) == d.dtype.itemsize
        ev = next(g for g in grids if g.get("Name") == "bond_events")
        assert int(ev.find("Topology").get("NumberOfElements")) == 2


def test_failed_conversion_keeps_the_old_file(run_dir):
    (run_dir / "run.h5").write_text("old")
    with open(run_dir / "cell.bond_events", "a") as fh:
        fh.write("40 20 1 2 0 0 formed\n")                   # a line short of two fields
    with pytest.raises(ValueError, match="line 3 of events has 7 fields"):
        convert(run_dir, quiet=True)
    assert (run_dir / "run.h5").read_text() == "old"
    assert not list(run_dir.glob("*.part"))


def test_cli_one_line_errors(run_dir, tmp_path):
    env = dict(os.environ, PYTHONPATH=str(POST))
    ok = subprocess.run([sys.executable, "-m", "meltable_post.cli", "h5", str(run_dir), "--out",
                         str(tmp_path / "x.h5")], capture_output=True, text=True, env=env, timeout=120)
    assert ok.returncode == 0, ok.stderr
    assert (tmp_path / "x.h5").is_file() and (tmp_path / "x.xmf").is_file()
    assert "[h5] writing grains" in ok.stderr                 # the progress bar
    for args, text in ((["h5", str(tmp_path / "nowhere")], "not found"),
                       (["h5", str(run_dir), "--cluster-column", "c_nope"], "no column 'c_nope'")):
        bad = subprocess.run([sys.executable, "-m", "meltable_post.cli", *args], capture_output=True,
                             text=True, env=env, timeout=120)
        assert bad.returncode == 1
        lines = [l for l in bad.stderr.splitlines() if not l.startswith("[h5] ")]    # less the progress bar
        assert len(lines) == 1 and lines[0].startswith("meltable h5: error:") and text in lines[0], bad.stderr


def test_vtk_xdmf_reader_reads_the_grains(run_dir):
    """VTK's XDMF reader (the one behind ParaView's "XDMF Reader") gives the
    snapshots' times and, at each, the points and fields of the HDF5 file.
    Runs where the optional vtk package is installed."""
    xdmf2 = pytest.importorskip("vtkmodules.vtkIOXdmf2")
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline
    out, xmf = convert(run_dir, quiet=True)
    reader = xdmf2.vtkXdmfReader()
    reader.SetFileName(str(xmf))
    reader.UpdateInformation()
    times = reader.GetOutputInformation(0).Get(vtkStreamingDemandDrivenPipeline.TIME_STEPS())
    with h5py.File(out, "r") as h5:
        np.testing.assert_array_equal(times, h5["grains/time"][:])
        for step, t in zip(h5["grains/steps"][:], times):
            reader.UpdateTimeStep(t)
            data = reader.GetOutputDataObject(0)
            grains = data.GetBlock(0) if data.IsA("vtkMultiBlockDataSet") else data
            g = h5[f"grains/{step:012d}"]
            assert grains.GetNumberOfPoints() == N
            np.testing.assert_array_equal(vtk_to_numpy(grains.GetPoints().GetData()), g["position"][:])
            pd = grains.GetPointData()
            for name in ("temperature", "melt_thickness", "radius", "velocity", "cluster_id"):
                np.testing.assert_array_equal(vtk_to_numpy(pd.GetArray(name)), g[name][:])
