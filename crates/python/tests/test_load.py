"""tetcloud.load: every format the io crate reads, the CLI's column options and messages."""

import warnings

import numpy as np
import pytest

import tetcloud
from conftest import DATA

VTK_LATTICE = """# vtk DataFile Version 3.0
two cubes
ASCII
DATASET STRUCTURED_POINTS
DIMENSIONS 3 2 2
ORIGIN 0 0 0
SPACING 0.5 1 1
POINT_DATA 12
SCALARS f float
LOOKUP_TABLE default
0 1 2 3 4 5 6 7 8 9 10 11
"""


def test_csv_points():
    ds = tetcloud.load(DATA / "torus.csv")
    assert ds.kind == "points" and len(ds) == 3000
    assert ds.points.shape == (3000, 3) and ds.values.shape == (3000,)
    assert ds.value_name == "f" and ds.path.endswith("torus.csv")
    assert ds.merged_duplicates == 0 and ds.sample_type == "float64"
    assert not ds.points.flags.writeable


def test_csv_lattice_is_detected_unless_asked_not_to():
    ds = tetcloud.load(str(DATA / "torus_lattice.csv"))
    assert ds.kind == "lattice" and ds.dims == (17, 17, 17)
    assert ds.points.shape == (17**3, 3)
    rows = tetcloud.load(DATA / "torus_lattice.csv", detect_lattice=False)
    assert rows.kind == "points"
    # The lattice's points are origin + index * spacing, the rows' are the file's decimals.
    a = rows.points[np.lexsort(np.round(rows.points, 9).T)]
    b = ds.points[np.lexsort(np.round(ds.points, 9).T)]
    assert np.abs(a - b).max() < 1e-12


def test_vtk_lattice(tmp_path):
    p = tmp_path / "grid.vtk"
    p.write_text(VTK_LATTICE)
    ds = tetcloud.load(p)
    assert ds.kind == "lattice" and ds.dims == (3, 2, 2)
    assert ds.origin == (0.0, 0.0, 0.0) and ds.spacing == (0.5, 1.0, 1.0)
    assert ds.values.tolist() == list(range(12)) and ds.sample_type == "float32"
    assert ds.points[11].tolist() == [1.0, 1.0, 1.0]
    img = tetcloud.render(ds, width=16, height=16)
    assert img.shape == (16, 16, 4)


def test_vtu_mesh_round_trip(cli, tmp_path):
    from conftest import run_cli

    out = tmp_path / "m.vtu"
    run_cli(cli, "mesh", DATA / "torus.csv", "-o", out)
    ds = tetcloud.load(out)
    assert ds.kind == "mesh" and (ds.cell_types == 10).all()
    assert ds.offsets[-1] == len(ds.cells)
    tri = tetcloud.delaunay(tetcloud.load(DATA / "torus.csv").points)
    assert tri.nsimplex == len(ds.cell_types)
    img = tetcloud.render(ds, width=16, height=16)
    assert img[..., 3].max() > 0


def test_column_options(tmp_path):
    p = tmp_path / "c.csv"
    p.write_text("a;b;c;temp;x_m;y_m;z_m\n" + "".join(f"1;2;3;{i};{i % 3};{i // 3 % 3};{i // 9}\n" for i in range(27)))
    ds = tetcloud.load(p, value="temp", detect_lattice=False)
    assert ds.value_name == "temp" and ds.values.tolist() == list(range(27))
    with pytest.warns(tetcloud.TetcloudWarning, match="merged 26 duplicate rows"):
        ds = tetcloud.load(p, x="a", y="b", z="c", value="temp", delimiter=";", detect_lattice=False)
    assert ds.merged_duplicates == 26


def test_bad_cell_names_file_line_and_column(tmp_path):
    p = tmp_path / "bad.csv"
    p.write_text("x,y,z,f\n0,0,0,1\n1,0,0,2\n0,1,zero,3\n")
    with pytest.raises(ValueError, match=r'bad.csv:4:3: the cell "zero" in column 3 \("z"\) is not a number'):
        tetcloud.load(p)
    with pytest.warns(tetcloud.TetcloudWarning, match="skipped 1 invalid rows"):
        ds = tetcloud.load(p, skip_invalid=True)
    assert ds.skipped_rows == 1 and "zero" in ds.skipped_messages[0]


def test_duplicate_rows_are_merged_with_a_warning(tmp_path):
    p = tmp_path / "d.csv"
    p.write_text("x,y,z,f\n0,0,0,1\n1,0,0,2\n0,0,0,3\n0,1,0,4\n0,0,1,5\n")
    with pytest.warns(tetcloud.TetcloudWarning, match="merged 1 duplicate rows"):
        ds = tetcloud.load(p)
    assert ds.values.tolist() == [2.0, 2.0, 4.0, 5.0]


def test_files_that_cannot_be_read_raise_oserror(tmp_path):
    with pytest.raises(FileNotFoundError, match="cannot load .*missing.csv"):
        tetcloud.load(tmp_path / "missing.csv")
    with pytest.raises(OSError):
        tetcloud.load(tmp_path)
    with pytest.raises(ValueError, match="delimiter: expected"):
        tetcloud.load(DATA / "torus.csv", delimiter="|")


def test_malformed_vtk_names_the_format(tmp_path):
    p = tmp_path / "broken.vtk"
    p.write_text("# vtk DataFile Version 3.0\nx\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 3 2\n")
    with pytest.raises(ValueError, match="broken.vtk"):
        tetcloud.load(p)
