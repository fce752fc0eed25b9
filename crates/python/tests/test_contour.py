"""tetcloud.contour against the isosurface crate's guarantees."""

import numpy as np
import pytest

import tetcloud


def test_linear_field_surface_is_exact():
    pts = np.random.default_rng(21).random((800, 3))
    tri = tetcloud.delaunay(pts)
    s = tetcloud.contour(tri, pts[:, 0], 0.4)
    v, t, n = s
    assert v.shape[1] == 3 and t.shape[1] == 3 and n.shape == v.shape
    assert t.dtype == np.int32 and len(t) > 0
    assert np.abs(v[:, 0] - 0.4).max() < 1e-12
    assert np.abs(n - [1.0, 0.0, 0.0]).max() < 1e-9


def test_sphere_is_closed_and_oriented():
    pts = np.random.default_rng(22).random((4000, 3))
    f = np.linalg.norm(pts - 0.5, axis=1)
    v, t, n = tetcloud.contour(pts, f, [0.3])
    edges = np.sort(np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    assert (counts == 2).all(), "not a closed 2-manifold"
    # Normals point towards increasing f: outwards.
    assert (np.einsum("ij,ij->i", n, v - 0.5) > 0).mean() > 0.99
    assert np.abs(np.linalg.norm(v - 0.5, axis=1) - 0.3).max() < 0.05


def test_several_levels_and_errors():
    pts = np.random.default_rng(23).random((500, 3))
    both = tetcloud.contour(pts, pts[:, 2], [0.3, 0.6])
    one = tetcloud.contour(pts, pts[:, 2], 0.3)
    assert len(both.triangles) > len(one.triangles)
    with pytest.raises(ValueError, match="not a finite number"):
        tetcloud.contour(pts, pts[:, 2], [np.nan])
    with pytest.raises(ValueError, match="ties: expected"):
        tetcloud.contour(pts, pts[:, 2], 0.5, ties="maybe")
