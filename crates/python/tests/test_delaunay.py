"""tetcloud.delaunay and Triangulation against the Rust API (through the CLI), scipy and the
exact validators."""

import itertools
import warnings

import numpy as np
import pytest

import tetcloud
from conftest import DATA, run_cli

scipy_spatial = pytest.importorskip("scipy.spatial")


def tet_set(simplices):
    return {tuple(sorted(t)) for t in np.asarray(simplices).tolist()}


def signed_volumes(points, simplices):
    """Six times each tetrahedron's signed volume (exact for small integer coordinates)."""
    p = np.asarray(points)[np.asarray(simplices)]
    a, b, c, d = p[:, 0], p[:, 1], p[:, 2], p[:, 3]
    return np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a)


def test_same_simplices_as_the_rust_api(cli, tmp_path):
    """`tetcloud mesh` writes tetcloud_delaunay::triangulate's mesh as it is (vertex order,
    tet order, each tet's vertex order, coordinates bit-exact); the Python triangulation of
    the same points is that mesh renumbered by input row."""
    meshio = pytest.importorskip("meshio")
    src = DATA / "torus.csv"
    out = tmp_path / "torus.vtu"
    run_cli(cli, "mesh", src, "-o", out)
    vtu = meshio.read(out)
    rust_points = vtu.points
    rust_tets = vtu.cells_dict["tetra"]

    ds = tetcloud.load(src)
    tri = tetcloud.delaunay(ds.points)
    assert tri.nsimplex == len(rust_tets)
    assert np.array_equal(tri.points[tri.input_index], rust_points)
    assert np.array_equal(tri.simplices, tri.input_index[rust_tets])
    # The values the CLI wrote per mesh vertex are the dataset's per row, reordered.
    assert np.array_equal(np.ravel(vtu.point_data["f"]), ds.values[tri.input_index])


def test_agrees_with_scipy_on_random_points(rng):
    pts = rng.random((3000, 3))
    ours = tetcloud.delaunay(pts)
    theirs = scipy_spatial.Delaunay(pts)
    assert tet_set(ours.simplices) == tet_set(theirs.simplices)
    assert ours.npoints == theirs.npoints == 3000


def test_neighbors_follow_scipy_convention(cloud):
    pts, _ = cloud
    tri = tetcloud.delaunay(pts)
    s, nb = tri.simplices, tri.neighbors
    hull = 0
    for t in range(0, tri.nsimplex, 7):
        for i in range(4):
            n = nb[t, i]
            face = set(s[t]) - {s[t, i]}
            if n == -1:
                hull += 1
                continue
            assert face <= set(s[n]) and t in nb[n]
    assert hull > 0
    assert (nb >= -1).all() and (nb < tri.nsimplex).all()


def test_lattice_scipy_is_flat_tetcloud_is_not():
    """Lattices are massively cospherical: Qhull's triangulated output has flat tetrahedra
    (zero volume, exactly, for integer coordinates); tetcloud's are all positive and tile
    the cube exactly."""
    n = 8
    pts = np.array(list(itertools.product(range(n), repeat=3)), dtype=float)
    theirs = scipy_spatial.Delaunay(pts)
    vol_theirs = signed_volumes(pts, theirs.simplices)
    assert (np.abs(vol_theirs) == 0).sum() > 0, "Qhull gave no flat tetrahedra on this lattice"

    ours = tetcloud.delaunay(pts)
    vol = signed_volumes(pts, ours.simplices)
    assert (vol > 0).all()
    assert vol.sum() == 6.0 * (n - 1) ** 3
    ours.validate()


def test_validate_passes_and_reports():
    pts = np.random.default_rng(3).random((500, 3))
    tri = tetcloud.delaunay(pts)
    tri.validate()
    # A mesh that is not Delaunay: a tall bipyramid split into three tetrahedra around its
    # axis (its Delaunay tetrahedralization is the two on either side of the equator).
    p = np.array([[0, 0, -2], [0, 0, 2], [1, 0, 0], [-0.5, 0.9, 0], [-0.5, -0.9, 0]], float)
    tets = [[0, 1, 2, 3], [0, 1, 3, 4], [0, 1, 4, 2]]
    m = tetcloud.Triangulation.from_tets(p, tets)
    m.validate(delaunay=False)
    with pytest.raises(ValueError, match="Delaunay check"):
        m.validate()


def test_find_simplex_matches_barycentric_containment(cloud, rng):
    pts, _ = cloud
    tri = tetcloud.delaunay(pts)
    q = rng.random((500, 3)) * 1.2 - 0.1
    found = tri.find_simplex(q)
    assert found.shape == (500,) and found.dtype == np.int32
    ref = scipy_spatial.Delaunay(pts).find_simplex(q)
    # Outside the hull both say -1; inside, the tetrahedron found contains the point.
    assert np.array_equal(found == -1, ref == -1)
    inside = found >= 0
    p = tri.points[tri.simplices[found[inside]]]
    t = np.linalg.solve(
        np.stack([p[:, 1] - p[:, 0], p[:, 2] - p[:, 0], p[:, 3] - p[:, 0]], axis=2),
        (q[inside] - p[:, 0])[:, :, None],
    )[:, :, 0]
    bary = np.column_stack([1 - t.sum(axis=1), t])
    assert (bary > -1e-12).all()
    # Shapes: one point gives a scalar, (2, 3, 3) gives (2, 3).
    assert tri.find_simplex(q[0]) == found[0]
    assert tri.find_simplex(q[:6].reshape(2, 3, 3)).shape == (2, 3)
    assert tri.find_simplex([np.nan, 0, 0]) == -1
    # Every vertex is found (on the boundary of its tetrahedra).
    assert (tri.find_simplex(pts[:200]) >= 0).all()


def test_duplicates_are_merged_and_reported(rng):
    pts = rng.random((100, 3))
    with_dups = np.vstack([pts, pts[[5, 7, 5]]])
    with pytest.warns(tetcloud.TetcloudWarning, match="merged 3 duplicate points"):
        tri = tetcloud.delaunay(with_dups)
    assert tri.npoints == 103 and tri.num_vertices == 100
    assert tri.duplicates.tolist() == [[100, 5], [101, 7], [102, 5]]
    assert tet_set(tri.simplices) == tet_set(tetcloud.delaunay(pts).simplices)
    # Values at a merged point are averaged, as the CLI's loader averages duplicate rows.
    f = np.arange(103, dtype=float)
    g = tri.gradients(f)
    assert np.array_equal(g[100], g[5]) and np.array_equal(g[102], g[5])


def test_any_real_dtype_is_accepted():
    pts = np.random.default_rng(4).random((300, 3))
    ref = tetcloud.delaunay(pts).simplices
    for dtype in (np.float32, np.float16, np.longdouble):
        conv = pts.astype(dtype)
        tri = tetcloud.delaunay(conv)
        assert tet_set(tri.simplices) == tet_set(scipy_spatial.Delaunay(conv.astype(float)).simplices)
    assert np.array_equal(tetcloud.delaunay(pts.tolist()).simplices, ref)
    assert np.array_equal(tetcloud.delaunay(np.asfortranarray(pts)).simplices, ref)
    lattice = np.array(list(itertools.product(range(4), repeat=3)), dtype=np.int64)
    assert tetcloud.delaunay(lattice).nsimplex > 0


@pytest.mark.parametrize(
    "points, message",
    [
        (np.zeros((3, 3)), "at least 4 distinct points, but the input has 3"),
        (np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [2, 3, 0]], float), "lie in one plane"),
        (np.array([[0, 0, 0], [1, 1, 1], [2, 2, 2], [3, 3, 3]], float), "lie on one line"),
        (np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, np.nan]]), "point 3 has a non-finite coordinate"),
        (np.zeros((5, 2)), r"expected an array of shape \(n, 3\)"),
        ("not points", "expected an array of real numbers"),
    ],
)
def test_bad_points_raise_value_error_with_the_cli_message(points, message):
    with pytest.raises(ValueError, match=message):
        tetcloud.delaunay(points)


def test_arrays_are_not_copied():
    """Output arrays own Rust memory moved into NumPy (no copy), are read-only, and are made
    once: every access returns the same object."""
    tri = tetcloud.delaunay(np.random.default_rng(5).random((400, 3)))
    for name in ("points", "simplices", "neighbors", "input_index", "duplicates"):
        a = getattr(tri, name)
        assert a is getattr(tri, name), name
        assert not a.flags.writeable and not a.flags.owndata, name
        assert a.flags.c_contiguous, name
        assert type(a.base).__name__ == "PySliceContainer", name
        with pytest.raises(ValueError):
            a[0] = 0
    g = tri.gradients(np.zeros(400))
    assert type(g.base).__name__ == "PySliceContainer" and g.flags.writeable


def test_gradients_of_a_linear_field_are_exact():
    pts = np.random.default_rng(6).random((400, 3))
    f = pts @ np.array([3.0, -1.0, 0.5]) + 2.0
    tri = tetcloud.delaunay(pts)
    for method in ("least_squares", "average", "volume_weighted"):
        g = tri.gradients(f, method=method)
        assert g.shape == (400, 3)
        assert np.abs(g - [3.0, -1.0, 0.5]).max() < 1e-9, method
    with pytest.raises(ValueError, match="method: expected"):
        tri.gradients(f, method="magic")
    with pytest.raises(ValueError, match="399 values given for 400 points"):
        tri.gradients(f[:-1])


def test_visibility_order_respects_every_face():
    pts = np.random.default_rng(7).random((600, 3))
    tri = tetcloud.delaunay(pts)
    eye = np.array([2.5, -1.5, 1.8])
    order = tri.visibility_order(eye)
    assert sorted(order.tolist()) == list(range(tri.nsimplex))
    rank = np.empty(tri.nsimplex, int)
    rank[order] = np.arange(tri.nsimplex)
    s, nb, p = tri.simplices, tri.neighbors, tri.points
    checked = 0
    for t in range(tri.nsimplex):
        for i in range(4):
            n = nb[t, i]
            if n < 0:
                continue
            face = [v for k, v in enumerate(s[t]) if k != i]
            a, b, c = p[face]
            normal = np.cross(b - a, c - a)
            # Outward from t: away from t's opposite vertex.
            if normal @ (p[s[t, i]] - a) > 0:
                normal = -normal
            side = normal @ (eye - a)
            if side < -1e-9 * np.linalg.norm(normal):  # eye strictly on t's side
                assert rank[t] < rank[n]
                checked += 1
    assert checked > 1000
    back = tri.visibility_order(eye, back_to_front=True)
    assert np.array_equal(back, order[::-1])
    ortho = tri.visibility_order(direction=[0, 0, -1])
    assert sorted(ortho.tolist()) == list(range(tri.nsimplex))
    with pytest.raises(ValueError, match="either eye= .* or direction="):
        tri.visibility_order()


def test_from_tets_reorients_and_checks():
    p = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]], float)
    with pytest.warns(tetcloud.TetcloudWarning, match="reoriented 1"):
        m = tetcloud.Triangulation.from_tets(p, [[0, 1, 2, 3], [1, 4, 3, 2]])
    assert (signed_volumes(p, m.simplices) > 0).all()
    assert m.neighbors.tolist()[0].count(1) == 1
    with pytest.raises(ValueError, match="names point 9, but there are 5 points"):
        tetcloud.Triangulation.from_tets(p, [[0, 1, 2, 9]])
    with pytest.raises(ValueError, match="is flat"):
        tetcloud.Triangulation.from_tets(p, [[0, 1, 2, 2]])


def test_help_shows_the_docs():
    assert "Tetrahedralizes" in tetcloud.delaunay.__doc__
    assert "scipy" in tetcloud.Triangulation.find_simplex.__doc__
    assert "least_squares" in tetcloud.Triangulation.gradients.__doc__
    assert "premultiplied" in tetcloud.render.__doc__
    import pydoc

    text = pydoc.plain(pydoc.render_doc(tetcloud.Triangulation))
    assert "simplices" in text and "visibility_order" in text


def test_repr():
    tri = tetcloud.delaunay(np.random.default_rng(8).random((50, 3)))
    assert repr(tri).startswith("<tetcloud.Triangulation: 50 points, ")
