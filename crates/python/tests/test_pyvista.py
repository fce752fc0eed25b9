"""Triangulation.to_pyvista / from_pyvista (pyvista is optional)."""

import sys

import numpy as np
import pytest

import tetcloud


def test_without_pyvista_import_error_is_clear(monkeypatch):
    monkeypatch.setitem(sys.modules, "pyvista", None)
    tri = tetcloud.delaunay(np.random.default_rng(31).random((50, 3)))
    with pytest.raises(ImportError, match=r"needs pyvista, which is not installed \(pip install pyvista\)"):
        tri.to_pyvista()


def test_round_trip():
    pv = pytest.importorskip("pyvista")
    pts = np.random.default_rng(32).random((300, 3))
    f = pts.sum(axis=1)
    tri = tetcloud.delaunay(pts)
    grid = tri.to_pyvista(f, name="f")
    assert isinstance(grid, pv.UnstructuredGrid)
    assert grid.n_cells == tri.nsimplex and grid.n_points == 300
    assert np.array_equal(grid.point_data["f"], f)
    assert grid.volume == pytest.approx(float(np.abs(grid.compute_cell_sizes()["Volume"]).sum()))
    assert (grid.compute_cell_sizes()["Volume"] > 0).all()
    back = tetcloud.Triangulation.from_pyvista(grid)
    assert np.array_equal(back.simplices, tri.simplices)
    assert np.array_equal(back.points, tri.points)
    img = tetcloud.render(back, grid.point_data["f"], width=16, height=16)
    assert np.array_equal(img, tetcloud.render(tri, f, width=16, height=16))


def test_from_pyvista_refuses_other_cells():
    pv = pytest.importorskip("pyvista")
    grid = pv.ImageData(dimensions=(3, 3, 3)).cast_to_unstructured_grid()
    with pytest.raises(ValueError, match=r"not VTK_TETRA.*grid\.triangulate"):
        tetcloud.Triangulation.from_pyvista(grid)
    tets = grid.triangulate()
    m = tetcloud.Triangulation.from_pyvista(tets)
    assert m.nsimplex == tets.n_cells
    with pytest.raises(TypeError, match="expected a pyvista.UnstructuredGrid"):
        tetcloud.Triangulation.from_pyvista(object())
