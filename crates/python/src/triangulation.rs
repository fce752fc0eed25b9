//! `delaunay(points)` and the `Triangulation` class.
//!
//! Index conventions follow `scipy.spatial.Delaunay`: `simplices` and `points` are in the
//! caller's numbering (row `r` of the input), `neighbors[t, i]` is the tetrahedron across the
//! face opposite vertex `i` of tetrahedron `t`, `-1` on the hull. Inside, the Rust mesh keeps
//! the triangulator's own vertex order (spatially sorted, which keeps the later passes
//! cache-friendly); `input_index` maps it to input rows, so `simplices` is exactly
//! `input_index[rust_tets]`: the same tetrahedra, in the same order, with the same vertex
//! order, as `tetcloud_delaunay::triangulate` returns.
//!
//! Exact duplicate points are merged, as the command line merges duplicate rows: one mesh
//! vertex stands for all copies and is named by the first row (so at merged points
//! `input_index` names the first row where the Rust triangulation names the copy it inserted
//! first; the coordinates are the same), `duplicates` lists `(dropped, kept)` rows, and a value
//! array given per input row is averaged over the rows of each merged point (the CLI loader's
//! rule: first value plus the mean deviation from it, in row order).

use std::sync::Arc;
use std::time::Instant;

use anyhow::{bail, Context};
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::{PyImportError, PyTypeError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyDict;
use tetcloud_delaunay::{check_delaunay, check_topology};
use tetcloud_geom::{orient3d, DVec3, Orientation, TetMesh};
use tetcloud_gradient::{vertex_gradients, Estimator};
use tetcloud_order::{PowerSort, SortDirection, View};

use crate::convert::{self, frozen, index, matrix, vector};
use crate::error::{value, warn, ToPy};
use crate::{interrupt, locate};

/// The VTK cell type number of a tetrahedron.
pub const VTK_TETRA: u8 = 10;

/// Times of the Rust triangulation call, seconds.
#[derive(Clone, Copy, Debug)]
pub struct Timings {
    /// Spatial sort.
    pub sort: f64,
    /// Insertion and compaction.
    pub insert: f64,
    /// The whole `triangulate` call (input checks included).
    pub call: f64,
}

/// A mesh with the map between its vertices and the caller's rows.
#[derive(Debug)]
pub struct MeshData {
    /// The mesh, in the triangulator's vertex order.
    pub mesh: TetMesh,
    /// `input_index[v]`: the input row of mesh vertex `v`.
    pub input_index: Vec<u32>,
    /// `(dropped, kept)` input rows of exact duplicates, sorted by the dropped row; `kept` is
    /// the first row of the point.
    pub duplicates: Vec<(u32, u32)>,
    /// `vertex_of_input[r]`: the mesh vertex of input row `r`.
    pub vertex_of_input: Vec<u32>,
    /// Whether the mesh is a Delaunay tetrahedralization made here (so its boundary is the
    /// convex hull, and the validators must pass).
    pub delaunay: bool,
    /// The Rust call's times, for a mesh triangulated here.
    pub timings: Option<Timings>,
}

impl MeshData {
    /// Triangulates `points` (one row each).
    ///
    /// # Errors
    /// The triangulator's error (too few points, coplanar, non-finite, …).
    pub fn triangulate(points: Vec<DVec3>) -> anyhow::Result<Self> {
        let n = points.len();
        let start = Instant::now();
        let tri = tetcloud_delaunay::triangulate(points)?;
        let call = start.elapsed().as_secs_f64();
        let mut vertex_of_input = vec![u32::MAX; n];
        for (v, &r) in tri.input_index.iter().enumerate() {
            vertex_of_input[r as usize] = v as u32;
        }
        for &(dropped, kept) in &tri.duplicates {
            vertex_of_input[dropped as usize] = vertex_of_input[kept as usize];
        }
        // The triangulator keeps the copy it inserted first; name each merged point by its
        // first row instead, as the CLI's loader keeps the first occurrence (the coordinates
        // are the same).
        let mut input_index = tri.input_index;
        let mut duplicates = Vec::with_capacity(tri.duplicates.len());
        if !tri.duplicates.is_empty() {
            let mut first = vec![u32::MAX; input_index.len()];
            for (r, &v) in vertex_of_input.iter().enumerate() {
                let f = &mut first[v as usize];
                if *f == u32::MAX {
                    *f = r as u32;
                } else {
                    duplicates.push((r as u32, *f));
                }
            }
            input_index = first;
        }
        Ok(Self {
            timings: Some(Timings {
                sort: tri.sort_time.as_secs_f64(),
                insert: tri.insert_time.as_secs_f64(),
                call,
            }),
            mesh: tri.mesh,
            input_index,
            duplicates,
            vertex_of_input,
            delaunay: true,
        })
    }

    /// A mesh of given tetrahedra (indices into `points`); negatively oriented ones are
    /// reoriented (two vertices swapped) and counted.
    ///
    /// # Errors
    /// A non-finite point, an index out of range, a flat tetrahedron.
    pub fn from_tets(points: Vec<DVec3>, mut tets: Vec<[u32; 4]>) -> anyhow::Result<(Self, usize)> {
        let n = points.len();
        if let Some(i) = points.iter().position(|p| !p.is_finite()) {
            bail!("point {i} has a non-finite coordinate {}", points[i]);
        }
        let mut reoriented = 0;
        for (t, tet) in tets.iter_mut().enumerate() {
            if let Some(&v) = tet.iter().find(|&&v| v as usize >= n) {
                bail!("tetrahedron {t} names point {v}, but there are {n} points");
            }
            let [a, b, c, d] = tet.map(|v| points[v as usize]);
            match orient3d(a, b, c, d) {
                // geom's `orient3d` is positive for a positive (VTK) tetrahedron.
                Orientation::Positive => {}
                Orientation::Negative => {
                    tet.swap(2, 3);
                    reoriented += 1;
                }
                Orientation::Zero => {
                    bail!("tetrahedron {t} ({tet:?}) is flat: its four points lie in one plane")
                }
            }
        }
        let mesh = TetMesh::from_tets(points, tets);
        let index: Vec<u32> = (0..n as u32).collect();
        Ok((
            Self {
                mesh,
                input_index: index.clone(),
                duplicates: Vec::new(),
                vertex_of_input: index,
                delaunay: false,
                timings: None,
            },
            reoriented,
        ))
    }

    /// Number of input rows.
    #[must_use]
    pub fn num_input(&self) -> usize {
        self.vertex_of_input.len()
    }

    /// Per-vertex values from per-row `values` (length [`MeshData::num_input`]); the rows of a
    /// merged point are averaged as the CLI's loader averages them.
    #[must_use]
    pub fn vertex_values(&self, values: &[f64]) -> Vec<f64> {
        if self.duplicates.is_empty() {
            return self
                .input_index
                .iter()
                .map(|&r| values[r as usize])
                .collect();
        }
        let nv = self.input_index.len();
        let mut base = vec![f64::NAN; nv];
        let mut seen = vec![false; nv];
        let mut sums = vec![0.0; nv];
        let mut counts = vec![1u32; nv];
        for (r, &v) in self.vertex_of_input.iter().enumerate() {
            let v = v as usize;
            if seen[v] {
                sums[v] += values[r] - base[v];
                counts[v] += 1;
            } else {
                seen[v] = true;
                base[v] = values[r];
            }
        }
        (0..nv)
            .map(|v| base[v] + sums[v] / f64::from(counts[v]))
            .collect()
    }

    /// The warning the CLI's loader would print for the merged duplicates, if any.
    #[must_use]
    pub fn duplicate_warning(&self) -> Option<String> {
        let &(dropped, kept) = self.duplicates.first()?;
        Some(format!(
            "merged {} duplicate points (exact copies of other rows: row {dropped} repeats row {kept}, …); Triangulation.duplicates lists them, and values given per row are averaged over each merged point",
            self.duplicates.len()
        ))
    }
}

/// A gradient estimator by name.
///
/// # Errors
/// `ValueError` listing the names.
pub fn estimator(name: &str) -> PyResult<Estimator> {
    match name {
        "least_squares" => Ok(Estimator::LeastSquares),
        "average" => Ok(Estimator::Average),
        "volume_weighted" => Ok(Estimator::VolumeWeighted),
        _ => Err(value(format!(
            "method: expected \"least_squares\", \"average\" or \"volume_weighted\", found {name:?}"
        ))),
    }
}

/// A 3D Delaunay tetrahedralization, or a tetrahedral mesh given by its cells.
///
/// Made by `tetcloud.delaunay(points)`, `Triangulation.from_tets(points, tets)` or
/// `Triangulation.from_pyvista(grid)`. Index arrays follow `scipy.spatial.Delaunay`:
///
/// * `points`: (n, 3) float64, the input points (row r is input row r);
/// * `simplices`: (m, 4) int32, each tetrahedron's four rows of `points`, positively
///   oriented (VTK's convention: `(b - a) x (c - a) . (d - a) > 0`);
/// * `neighbors`: (m, 4) int32, the tetrahedron across the face opposite vertex i, -1 on the
///   hull;
/// * `input_index`: (k,) int32, the rows that are mesh vertices, in the Rust mesh's vertex
///   order (`simplices == input_index[tets]` of `tetcloud_delaunay::triangulate`);
/// * `duplicates`: (d, 2) int32, `(dropped, kept)` rows of exact duplicate points.
///
/// Arrays are read-only and made once, on first access. Values (`gradients`, `render`,
/// `contour`) are given per input row, like the points.
#[pyclass(frozen, module = "tetcloud", name = "Triangulation")]
pub struct Triangulation {
    /// The mesh, shared with worker threads.
    pub data: Arc<MeshData>,
    points: PyOnceLock<Py<PyArray2<f64>>>,
    simplices: PyOnceLock<Py<PyArray2<i32>>>,
    neighbors: PyOnceLock<Py<PyArray2<i32>>>,
    input_index: PyOnceLock<Py<PyArray1<i32>>>,
    duplicates: PyOnceLock<Py<PyArray2<i32>>>,
}

impl Triangulation {
    /// Wraps a mesh.
    #[must_use]
    pub fn new(data: MeshData) -> Self {
        Self {
            data: Arc::new(data),
            points: PyOnceLock::new(),
            simplices: PyOnceLock::new(),
            neighbors: PyOnceLock::new(),
            input_index: PyOnceLock::new(),
            duplicates: PyOnceLock::new(),
        }
    }

    /// Per-vertex values from a per-row array argument.
    ///
    /// # Errors
    /// `ValueError` for a wrong length or dtype.
    pub fn vertex_values(&self, values: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
        let v = convert::values(values, self.data.num_input(), "values")?;
        Ok(self.data.vertex_values(&v))
    }
}

/// Triangulates `points` off the Python thread and warns about merged duplicates.
///
/// # Errors
/// `ValueError` with the triangulator's message.
pub fn triangulate_points(py: Python<'_>, points: Vec<DVec3>) -> PyResult<MeshData> {
    let data = interrupt::run(py, move || {
        MeshData::triangulate(points).context("cannot tetrahedralize the points")
    })?
    .py()?;
    if let Some(w) = data.duplicate_warning() {
        warn(py, &w)?;
    }
    Ok(data)
}

/// Tetrahedralizes `points` (3D Delaunay, exact predicates; lattices and other cospherical
/// sets are handled by symbolic perturbation, so every tetrahedron has positive volume).
///
/// `points`: an (n, 3) array of any real dtype. Exact duplicates are merged (a
/// `TetcloudWarning` says how many; `Triangulation.duplicates` lists them). Raises
/// `ValueError` for fewer than 4 distinct points, all points in a plane or on a line, or a
/// NaN/infinite coordinate, with the command line's message. The GIL is released while it
/// runs; Ctrl-C interrupts it.
///
/// >>> import numpy as np, tetcloud
/// >>> tri = tetcloud.delaunay(np.random.default_rng(1).random((1000, 3)))
/// >>> tri.simplices.shape == (tri.nsimplex, 4)
/// True
#[pyfunction]
#[pyo3(signature = (points))]
pub fn delaunay(py: Python<'_>, points: &Bound<'_, PyAny>) -> PyResult<Triangulation> {
    let pts = convert::points(points, "points")?;
    Ok(Triangulation::new(triangulate_points(py, pts)?))
}

#[pymethods]
impl Triangulation {
    /// A mesh of the tetrahedra `tets` ((m, 4) integer indices into `points`). Adjacency is
    /// rebuilt; negatively oriented tetrahedra are reoriented (vertices 2 and 3 swapped, with
    /// a `TetcloudWarning`). Raises `ValueError` for an index out of range, a flat
    /// tetrahedron or a non-finite point.
    #[staticmethod]
    #[pyo3(signature = (points, tets))]
    fn from_tets(
        py: Python<'_>,
        points: &Bound<'_, PyAny>,
        tets: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let pts = convert::points(points, "points")?;
        let cells = tet_rows(tets)?;
        Ok(Self::new(from_tets_checked(py, pts, cells)?))
    }

    /// The tetrahedra of a `pyvista.UnstructuredGrid` whose cells are all `VTK_TETRA`
    /// (`grid.triangulate()` splits other cells into tetrahedra first). Point `r` of the grid
    /// is row `r` here, so the grid's point data can be passed as values.
    #[staticmethod]
    #[pyo3(signature = (grid))]
    fn from_pyvista(py: Python<'_>, grid: &Bound<'_, PyAny>) -> PyResult<Self> {
        let attr = |name: &str| {
            grid.getattr(name).map_err(|_| {
                PyTypeError::new_err(format!(
                    "from_pyvista: expected a pyvista.UnstructuredGrid, found {} (it has no {name})",
                    grid.get_type()
                        .name()
                        .map_or_else(|_| "an object".to_string(), |n| n.to_string())
                ))
            })
        };
        let types = convert::float_list(&attr("celltypes")?, "grid.celltypes")?;
        if let Some((c, &t)) = types
            .iter()
            .enumerate()
            .find(|(_, &t)| t != f64::from(VTK_TETRA))
        {
            return Err(value(format!(
                "from_pyvista: cell {c} has VTK cell type {t}, not VTK_TETRA (10); split the cells into tetrahedra first (grid.triangulate())"
            )));
        }
        let conn = convert::float_list(&attr("cell_connectivity")?, "grid.cell_connectivity")?;
        if conn.len() != 4 * types.len() {
            return Err(value(format!(
                "from_pyvista: {} connectivity entries for {} tetrahedra",
                conn.len(),
                types.len()
            )));
        }
        let cells = conn
            .chunks_exact(4)
            .map(|c| {
                c.iter()
                    .map(|&v| as_index(v))
                    .collect::<PyResult<Vec<u32>>>()
                    .map(|v| [v[0], v[1], v[2], v[3]])
            })
            .collect::<PyResult<Vec<_>>>()?;
        let pts = convert::points(&attr("points")?, "grid.points")?;
        Ok(Self::new(from_tets_checked(py, pts, cells)?))
    }

    /// The input points, (n, 3) float64.
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let d = &self.data;
        let arr = self.points.get_or_try_init(py, || {
            let flat: Vec<f64> = d
                .vertex_of_input
                .iter()
                .flat_map(|&v| d.mesh.points[v as usize].to_array())
                .collect();
            frozen(matrix(py, flat, 3)?)
        })?;
        Ok(arr.bind(py).clone())
    }

    /// The tetrahedra, (m, 4) int32 rows of `points`, positively oriented.
    #[getter]
    fn simplices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i32>>> {
        let d = &self.data;
        let arr = self.simplices.get_or_try_init(py, || {
            let flat = convert::indices(
                d.mesh
                    .tets
                    .iter()
                    .map(|t| t.map(|v| d.input_index[v as usize])),
            )?;
            frozen(matrix(py, flat, 4)?)
        })?;
        Ok(arr.bind(py).clone())
    }

    /// `neighbors[t, i]`: the tetrahedron across the face opposite vertex `i` of `t`, -1 on
    /// the hull; (m, 4) int32.
    #[getter]
    fn neighbors<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i32>>> {
        let d = &self.data;
        let arr = self.neighbors.get_or_try_init(py, || {
            frozen(matrix(
                py,
                convert::indices(d.mesh.neighbors.iter().copied())?,
                4,
            )?)
        })?;
        Ok(arr.bind(py).clone())
    }

    /// The input rows that are mesh vertices, in the Rust mesh's vertex order; (k,) int32.
    #[getter]
    fn input_index<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<i32>>> {
        let d = &self.data;
        let arr = self.input_index.get_or_try_init(py, || {
            let v = d
                .input_index
                .iter()
                .map(|&r| index(r))
                .collect::<PyResult<Vec<_>>>()?;
            frozen(vector(py, v))
        })?;
        Ok(arr.bind(py).clone())
    }

    /// `(dropped, kept)` input rows of exact duplicate points, sorted by the dropped row;
    /// (d, 2) int32.
    #[getter]
    fn duplicates<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i32>>> {
        let d = &self.data;
        let arr = self.duplicates.get_or_try_init(py, || {
            frozen(matrix(
                py,
                convert::indices(d.duplicates.iter().map(|&(a, b)| [a, b]))?,
                2,
            )?)
        })?;
        Ok(arr.bind(py).clone())
    }

    /// Number of input points (rows), as in scipy.
    #[getter]
    fn npoints(&self) -> usize {
        self.data.num_input()
    }

    /// Number of tetrahedra, as in scipy.
    #[getter]
    fn nsimplex(&self) -> usize {
        self.data.mesh.num_tets()
    }

    /// Number of distinct mesh vertices (`npoints` minus merged duplicates).
    #[getter]
    fn num_vertices(&self) -> usize {
        self.data.mesh.num_vertices()
    }

    /// Seconds spent in the Rust triangulation: `{"sort", "insert", "triangulate"}` (the
    /// last is the whole call), or `None` for a mesh that was given.
    #[getter]
    fn timings<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(t) = self.data.timings else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        d.set_item("sort", t.sort)?;
        d.set_item("insert", t.insert)?;
        d.set_item("triangulate", t.call)?;
        Ok(Some(d))
    }

    /// The tetrahedron containing each query point, -1 outside (as scipy's `find_simplex`).
    ///
    /// `q`: shape (..., 3); the result has shape `q.shape[:-1]`, int32. Points on a shared
    /// face, edge or vertex get one of the tetrahedra there. Exact predicates decide.
    #[pyo3(signature = (q))]
    fn find_simplex<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (queries, shape) = convert::query_points(q, "q")?;
        let data = self.data.clone();
        let found = interrupt::run(py, move || {
            locate::locate_all(&data.mesh, &queries, data.delaunay)
        })?;
        let ids = found
            .into_iter()
            .map(|t| t.map_or(Ok(-1), index))
            .collect::<PyResult<Vec<i32>>>()?;
        if shape.is_empty() {
            return Ok(ids[0].into_pyobject(py)?.into_any());
        }
        Ok(convert::shaped(py, ids, &shape)?.into_any())
    }

    /// Runs the exact validators: topology (symmetric adjacency, positive orientation,
    /// Euler's relation) and, with `delaunay=True`, the empty-sphere property and convex hull
    /// coverage. Returns None; raises `ValueError` naming the first failure.
    #[pyo3(signature = (delaunay = true))]
    fn validate(&self, py: Python<'_>, delaunay: bool) -> PyResult<()> {
        let data = self.data.clone();
        let bug = if data.delaunay {
            " (a bug: please report it)"
        } else {
            ""
        };
        interrupt::run(py, move || -> anyhow::Result<()> {
            check_topology(&data.mesh)
                .with_context(|| format!("the mesh failed its topology check{bug}"))?;
            if delaunay {
                check_delaunay(&data.mesh)
                    .with_context(|| format!("the mesh failed its Delaunay check{bug}"))?;
            }
            Ok(())
        })?
        .py()
    }

    /// Gradient estimates of `values` (one per input row) at every input row; (n, 3)
    /// float64. `method`: "least_squares" (default; robust on slivers), "average" (the
    /// paper's mean of the incident tetrahedra's gradients) or "volume_weighted".
    #[pyo3(signature = (values, method = "least_squares"))]
    fn gradients<'py>(
        &self,
        py: Python<'py>,
        values: &Bound<'py, PyAny>,
        method: &str,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let est = estimator(method)?;
        let vals = self.vertex_values(values)?;
        let data = self.data.clone();
        let flat = interrupt::run(py, move || -> anyhow::Result<Vec<f64>> {
            let g = vertex_gradients(&data.mesh, &vals, est)
                .context("cannot estimate the gradients")?;
            Ok(data
                .vertex_of_input
                .iter()
                .flat_map(|&v| g[v as usize].to_array())
                .collect())
        })?
        .py()?;
        matrix(py, flat, 3)
    }

    /// A visibility order of the tetrahedra: indices into `simplices`, nearest first (or
    /// farthest first with `back_to_front=True`). Give `eye` (a perspective eye point) or
    /// `direction` (the direction an orthographic view looks). Exact for every interior
    /// face: where the eye is strictly on A's side of the face between A and B, A comes
    /// before B.
    #[pyo3(signature = (eye = None, *, direction = None, back_to_front = false))]
    fn visibility_order<'py>(
        &self,
        py: Python<'py>,
        eye: Option<&Bound<'py, PyAny>>,
        direction: Option<&Bound<'py, PyAny>>,
        back_to_front: bool,
    ) -> PyResult<Bound<'py, PyArray1<i32>>> {
        let view = match (eye, direction) {
            (Some(e), None) => View::perspective(convert::vec3(e, "eye")?),
            (None, Some(d)) => View::orthographic(convert::vec3(d, "direction")?),
            _ => {
                return Err(value(
                    "visibility_order: give either eye= (a perspective view) or direction= (an orthographic one)",
                ))
            }
        }
        .map_err(|e| value(format!("invalid view for the visibility order: {e}")))?;
        let dir = if back_to_front {
            SortDirection::BackToFront
        } else {
            SortDirection::FrontToBack
        };
        let data = self.data.clone();
        let cells = interrupt::run(py, move || -> anyhow::Result<Vec<u32>> {
            let sorter =
                PowerSort::new(&data.mesh).context("cannot prepare the visibility order")?;
            Ok(sorter
                .order(&view, dir)
                .context("cannot order the cells for this view")?
                .cells)
        })?
        .py()?;
        let ids = cells.into_iter().map(index).collect::<PyResult<Vec<_>>>()?;
        Ok(vector(py, ids))
    }

    /// The mesh as a `pyvista.UnstructuredGrid` of `VTK_TETRA` cells on `points`, with
    /// `values` (one per input row, optional) as point data `name`. Needs pyvista (an
    /// optional dependency: `pip install pyvista`); raises ImportError without it.
    #[pyo3(signature = (values = None, name = "values"))]
    fn to_pyvista<'py>(
        &self,
        py: Python<'py>,
        values: Option<&Bound<'py, PyAny>>,
        name: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let pv = py.import("pyvista").map_err(|e| {
            PyImportError::new_err(format!(
                "Triangulation.to_pyvista needs pyvista, which is not installed (pip install pyvista): {e}"
            ))
        })?;
        let vals = values
            .map(|v| convert::values(v, self.data.num_input(), "values"))
            .transpose()?;
        let d = &self.data;
        let mut cells = Vec::with_capacity(d.mesh.num_tets() * 5);
        for t in &d.mesh.tets {
            cells.push(4i64);
            cells.extend(t.iter().map(|&v| i64::from(d.input_index[v as usize])));
        }
        let types = vector(py, vec![VTK_TETRA; d.mesh.num_tets()]);
        let grid =
            pv.getattr("UnstructuredGrid")?
                .call1((vector(py, cells), types, self.points(py)?))?;
        if let Some(v) = vals {
            grid.getattr("point_data")?.set_item(name, vector(py, v))?;
        }
        Ok(grid)
    }

    fn __repr__(&self) -> String {
        let d = &self.data;
        let dups = if d.duplicates.is_empty() {
            String::new()
        } else {
            format!(", {} duplicates merged", d.duplicates.len())
        };
        format!(
            "<tetcloud.Triangulation: {} points, {} tetrahedra{dups}>",
            d.num_input(),
            d.mesh.num_tets()
        )
    }
}

/// An index from a float-converted integer array.
fn as_index(v: f64) -> PyResult<u32> {
    if v >= 0.0 && v < f64::from(u32::MAX) && v.fract() == 0.0 {
        Ok(v as u32)
    } else {
        Err(value(format!(
            "tets: expected non-negative integer indices, found {v}"
        )))
    }
}

/// `(m, 4)` integer rows.
fn tet_rows(obj: &Bound<'_, PyAny>) -> PyResult<Vec<[u32; 4]>> {
    let arr = obj
        .extract::<numpy::PyArrayLike2<'_, i64, numpy::AllowTypeChange>>()
        .map_err(|e| value(format!("tets: expected an (m, 4) array of integers ({e})")))?;
    let a = arr.as_array();
    if a.shape()[1] != 4 {
        return Err(value(format!(
            "tets: expected shape (m, 4), found {:?}",
            a.shape()
        )));
    }
    a.outer_iter()
        .map(|r| {
            let mut t = [0u32; 4];
            for (k, &v) in r.iter().enumerate() {
                t[k] = u32::try_from(v)
                    .ok()
                    .filter(|&v| v < u32::MAX)
                    .ok_or_else(|| {
                        value(format!("tets: expected non-negative indices, found {v}"))
                    })?;
            }
            Ok(t)
        })
        .collect()
}

/// [`MeshData::from_tets`] off the Python thread, warning about reoriented tetrahedra.
///
/// # Errors
/// As [`MeshData::from_tets`], as a `ValueError`.
pub fn from_tets_checked(
    py: Python<'_>,
    points: Vec<DVec3>,
    tets: Vec<[u32; 4]>,
) -> PyResult<MeshData> {
    let (data, reoriented) = interrupt::run(py, move || {
        MeshData::from_tets(points, tets).context("cannot build the mesh")
    })?
    .py()?;
    if reoriented > 0 {
        warn(
            py,
            &format!(
                "reoriented {reoriented} negatively oriented tetrahedra (vertices 2 and 3 swapped)"
            ),
        )?;
    }
    Ok(data)
}

/// What `render` and `contour` draw on: a `Triangulation`, a `Dataset` (its points
/// triangulated, or its tetrahedra) or an (n, 3) point array (triangulated). Returns the mesh
/// and the per-vertex values (`values`, one per input row, or the dataset's).
///
/// # Errors
/// `ValueError` for bad points or values; `TypeError` when values are missing.
pub fn mesh_and_values(
    py: Python<'_>,
    target: &Bound<'_, PyAny>,
    values: Option<&Bound<'_, PyAny>>,
) -> PyResult<(Arc<MeshData>, Vec<f64>)> {
    if let Ok(tri) = target.cast::<Triangulation>() {
        let tri = tri.get();
        let v = values.ok_or_else(|| {
            PyTypeError::new_err("values are needed: one per point of the triangulation")
        })?;
        return Ok((tri.data.clone(), tri.vertex_values(v)?));
    }
    if let Ok(ds) = target.cast::<crate::dataset::Dataset>() {
        let ds = ds.get();
        let data = Arc::new(ds.mesh(py)?);
        let v = match values {
            Some(v) => convert::values(v, data.num_input(), "values")?,
            None => ds.data.values().to_vec(),
        };
        let vv = data.vertex_values(&v);
        return Ok((data, vv));
    }
    let pts = convert::points(target, "points")?;
    let n = pts.len();
    let v = values.ok_or_else(|| PyTypeError::new_err("values are needed: one per point"))?;
    let vals = convert::values(v, n, "values")?;
    let data = triangulate_points(py, pts)?;
    let vv = data.vertex_values(&vals);
    Ok((Arc::new(data), vv))
}
