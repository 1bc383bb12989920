"""Reachability maps from Python: cyclik.make_reach_map writes the file cyclik.read_reach_map
reads into NumPy arrays with its attributes; files that are not maps raise cyclik.Error."""
import os

import numpy as np
import pytest

import cyclik
from conftest import ROBOTS


@pytest.fixture(scope="module")
def ur5_map(tmp_path_factory):
    urdf, base, tip = ROBOTS["ur5"]
    path = str(tmp_path_factory.mktemp("reach") / "ur5.h5")
    cyclik.make_reach_map(urdf, path, base=base, tip=tip, resolution=0.25, directions=6,
                          reached_bits=True)
    return path


def test_read_reach_map_gives_arrays_of_the_grid(ur5_map):
    m = cyclik.read_reach_map(ur5_map)
    size = m["size"]
    assert len(size) == 3 and all(n > 1 for n in size)
    assert m["count"].shape == size and m["count"].dtype == np.uint16
    for name in ("fraction", "manipulability_mean", "manipulability_max"):
        assert m[name].shape == size and m[name].dtype == np.float64
    assert m["orientations"].shape == (6, 4)
    np.testing.assert_allclose(np.linalg.norm(m["orientations"], axis=1), 1.0, atol=1e-12)
    np.testing.assert_array_equal(m["fraction"], m["count"] / 6.0)
    assert m["count"].max() > 0
    # Unreached voxels have no manipulability; reached ones the max at least the mean.
    reached = m["count"] > 0
    assert np.all(m["manipulability_mean"][~reached] == 0)
    assert np.all(m["manipulability_max"][reached] >= m["manipulability_mean"][reached])
    # The reached bits count what count counts.
    bits = np.unpackbits(m["reached"], axis=3, bitorder="little")[..., :6]
    np.testing.assert_array_equal(bits.sum(axis=3), m["count"])
    a = m["attributes"]
    assert a["robot"] == "ur5_robot" and a["tip_link"] == "tool0"
    assert a["directions"] == 6 and a["rolls"] == 1 and a["seed"] == 1
    assert a["urdf_digest"].startswith("crc32:")
    assert a["self_collision"] is True
    assert a["rejected_by_voxel"] + a["rejected_by_pose"] + a["solves"] == a["poses"]
    assert a["reached_poses"] == int(m["count"].sum())
    # Voxel [i, j, k] is at grid_origin + resolution * (i, j, k): the first joint's voxel.
    centre = np.asarray(a["reach_centre"])
    ijk = np.rint((centre - m["grid_origin"]) / m["resolution"]).astype(int)
    np.testing.assert_allclose(m["grid_origin"] + m["resolution"] * ijk, centre, atol=1e-12)


def test_the_same_arguments_give_the_same_file(ur5_map, tmp_path):
    urdf, base, tip = ROBOTS["ur5"]
    again = str(tmp_path / "again.h5")
    cyclik.make_reach_map(urdf, again, base=base, tip=tip, resolution=0.25, directions=6,
                          reached_bits=True)
    with open(ur5_map, "rb") as f, open(again, "rb") as g:
        assert f.read() == g.read()


def test_files_that_are_not_maps_raise_cyclik_error(tmp_path, ur5_map):
    text = tmp_path / "map.h5"
    text.write_text("not a map")
    with pytest.raises(cyclik.Error, match="is not an HDF5 file") as e:
        cyclik.read_reach_map(str(text))
    assert e.value.file == str(text)
    with pytest.raises(cyclik.Error, match="no such file"):
        cyclik.read_reach_map(str(tmp_path / "missing.h5"))
    cut = tmp_path / "cut.h5"
    with open(ur5_map, "rb") as f:
        cut.write_bytes(f.read()[: os.path.getsize(ur5_map) // 2])
    with pytest.raises(cyclik.Error, match="truncated"):
        cyclik.read_reach_map(str(cut))


def test_bad_arguments_raise_value_error(tmp_path):
    urdf, base, tip = ROBOTS["ur5"]
    with pytest.raises(ValueError, match="resolution = -1 m"):
        cyclik.make_reach_map(urdf, str(tmp_path / "m.h5"), tip=tip, resolution=-1)
    with pytest.raises(ValueError, match="self_collision"):
        cyclik.make_reach_map(urdf, str(tmp_path / "m.h5"), tip=tip, self_collision="maybe")
