"""remesh.read / remesh.write through every format, and meshio."""

import meshio
import numpy as np
import pytest

import remesh


def small_mesh(cube1k):
    labels = (np.arange(len(cube1k.tets)) % 3).astype(np.int32)
    markers = (np.arange(len(cube1k.points)) % 2).astype(np.int32)
    return cube1k.points, cube1k.tets, labels, markers


@pytest.mark.parametrize("name", ["m.node", "m", "m.mesh", "m.vtu", "m.vtk"])
def test_round_trip_every_format(tmp_path, cube1k, name):
    points, tets, labels, markers = small_mesh(cube1k)
    remesh.write(tmp_path / name, points, tets, tet_labels=labels, point_markers=markers)
    back = remesh.read(tmp_path / name if name != "m" else tmp_path / "m.node")
    assert back.points.dtype == np.float64 and back.tets.dtype == np.int32
    np.testing.assert_array_equal(back.points, points)  # doubles are written to read back exactly
    np.testing.assert_array_equal(back.tets, tets)
    np.testing.assert_array_equal(back.tet_labels, labels)
    np.testing.assert_array_equal(back.point_markers, markers)


@pytest.mark.parametrize("ext", ["node", "mesh", "vtu", "vtk"])
def test_marked_faces_round_trip(tmp_path, cube1k, ext):
    # Two boundary triangles of the cube: the faces of tets whose vertices lie on x = 0.
    p, t = cube1k.points, cube1k.tets
    on = p[:, 0] == p[:, 0].min()
    faces = []
    for tet in t:
        f = [v for v in tet if on[v]]
        if len(f) == 3:
            faces.append(f)
        if len(faces) == 2:
            break
    faces = np.array(faces, dtype=np.int32)
    remesh.write(tmp_path / f"f.{ext}", p, t, faces=faces, face_markers=[7, 9])
    back = remesh.read(tmp_path / f"f.{ext}")
    assert sorted(map(sorted, back.faces.tolist())) == sorted(map(sorted, faces.tolist()))
    assert sorted(back.face_markers.tolist()) == [7, 9]


def test_write_star_mesh_and_extra_arrays(tmp_path, cube1k):
    remesh.write(tmp_path / "a.mesh", *cube1k)
    assert remesh.read(tmp_path / "a.mesh").tets.shape == cube1k.tets.shape
    strain = np.arange(len(cube1k.tets) * 9, dtype=float).reshape(-1, 9)
    velocity = np.ones((len(cube1k.points), 3))
    remesh.write(tmp_path / "b.vtu", cube1k.points, cube1k.tets, cell_data={"strain": strain},
                 point_data={"velocity": velocity})
    m = meshio.read(tmp_path / "b.vtu")
    np.testing.assert_array_equal(m.cell_data["strain"][0], strain)
    np.testing.assert_array_equal(m.point_data["velocity"], velocity)
    with pytest.raises(remesh.OptionError, match="vtu"):
        remesh.write(tmp_path / "b.mesh", cube1k.points, cube1k.tets, cell_data={"strain": strain})
    with pytest.raises(ValueError, match=r"cell_data\['strain'\]"):
        remesh.write(tmp_path / "c.vtu", cube1k.points, cube1k.tets, cell_data={"strain": strain[:5]})


def test_meshio_both_ways(tmp_path, cube1k):
    points, tets, labels, _ = small_mesh(cube1k)
    m = remesh.to_meshio(points, tets, tet_labels=labels, point_data={"x": points[:, 0]})
    m.write(tmp_path / "by_meshio.vtu")  # meshio's default: compressed binary
    back = remesh.read(tmp_path / "by_meshio.vtu")
    np.testing.assert_array_equal(back.points, points)
    np.testing.assert_array_equal(back.tets, tets)
    np.testing.assert_array_equal(back.tet_labels, labels)
    remesh.write(tmp_path / "by_remesh.vtu", points, tets, tet_labels=labels)
    mesh = remesh.from_meshio(meshio.read(tmp_path / "by_remesh.vtu"))
    np.testing.assert_array_equal(mesh.points, points)
    np.testing.assert_array_equal(mesh.tets, tets)
    np.testing.assert_array_equal(mesh.tet_labels, labels)
    assert remesh.to_meshio(mesh).cells[0].data.shape == tets.shape
    with pytest.raises(ValueError, match="no tetra"):
        remesh.from_meshio(meshio.Mesh(points, [("triangle", tets[:, :3])]))


def test_io_errors(tmp_path, cube1k):
    with pytest.raises(remesh.IoError) as e:
        remesh.read(tmp_path / "missing.vtu")
    assert isinstance(e.value, OSError) and isinstance(e.value, remesh.Error)
    assert e.value.file.endswith("missing.vtu")
    bad = tmp_path / "bad.node"
    bad.write_text("3 3 0 0\n0 0 0 0\n1 x 0 0\n")
    with pytest.raises(remesh.IoError, match=r"bad.node:3") as e:
        remesh.read(bad)
    assert e.value.line == 3
    with pytest.raises(remesh.IoError, match="extension"):
        remesh.write(tmp_path / "m.stl", cube1k.points, cube1k.tets)
