//! `load(path, …)`: every input format `tetcloud_io::load_any` reads, as a `Dataset`.

use std::path::PathBuf;
use std::sync::Arc;

use anyhow::Context;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyTuple;
use tetcloud_geom::DVec3;
use tetcloud_io::{
    load_any, CsvOptions, Dataset as IoDataset, Delimiter, LoadOptions, SampleType, ValueLocation,
};

use crate::convert::{frozen, matrix, vector};
use crate::error::{value, warn, ToPy};
use crate::interrupt;
use crate::triangulation::{from_tets_checked, MeshData};

/// What a file holds, as `tetcloud.load` read it.
///
/// `kind` is "points" (a CSV of scattered samples, duplicates merged), "lattice" (NRRD, VTK
/// STRUCTURED_POINTS, or a CSV whose rows form a complete lattice), "curvilinear" (VTK
/// STRUCTURED_GRID) or "mesh" (VTK UNSTRUCTURED_GRID, .vtu). Every kind has `points`
/// ((n, 3) float64) and `values` ((n,) float64, one per point) and can be passed to
/// `render` and `contour` as is (points are triangulated; a mesh of tetrahedra is used as
/// it is). Lattices also have `dims`, `origin`, `spacing`; meshes `cells`, `offsets`,
/// `cell_types` (VTK's flat layout and type numbers).
#[pyclass(frozen, module = "tetcloud", name = "Dataset")]
pub struct Dataset {
    /// What was read.
    pub data: Arc<IoDataset>,
    points: PyOnceLock<Py<PyArray2<f64>>>,
    values: PyOnceLock<Py<PyArray1<f64>>>,
}

fn delimiter(name: &str) -> PyResult<Delimiter> {
    match name {
        "," | "comma" => Ok(Delimiter::Comma),
        ";" | "semicolon" => Ok(Delimiter::Semicolon),
        "\t" | "tab" => Ok(Delimiter::Tab),
        " " | "whitespace" => Ok(Delimiter::Whitespace),
        _ => Err(value(format!(
            "delimiter: expected \",\", \";\", \"\\t\" or \" \" (runs of whitespace), found {name:?}"
        ))),
    }
}

/// Reads a data file: CSV (scattered `x, y, z, value` samples; comma, semicolon, tab or
/// whitespace delimited, sniffed), legacy VTK (STRUCTURED_POINTS, STRUCTURED_GRID,
/// UNSTRUCTURED_GRID), VTU, NRRD. The format is detected from the content.
///
/// Column options (CSV) are those of the command line: `value` (the value column, or the
/// VTK/VTU point data array), `x`, `y`, `z` (coordinate columns; default `x`, `y`, `z` in any
/// case, or names starting `x_`), `skip_invalid` (skip bad rows instead of stopping; a
/// `TetcloudWarning` counts them), `merge_tolerance` (also merge points closer than this;
/// exact duplicates are always merged, values averaged), `delimiter` (",", ";", "\t" or " "
/// for runs of whitespace; default: sniffed). `detect_lattice=False` keeps a CSV whose points
/// form a complete lattice as scattered points, in file order, exactly as `tetcloud render`
/// reads it.
///
/// Raises `OSError` (e.g. FileNotFoundError) when the file cannot be read and `ValueError`
/// for bad content, with the command line's message (file, line, column, text).
#[pyfunction]
#[pyo3(signature = (path, *, value = None, x = None, y = None, z = None, skip_invalid = false, merge_tolerance = None, delimiter = None, detect_lattice = true))]
#[allow(clippy::too_many_arguments)]
pub fn load(
    py: Python<'_>,
    path: PathBuf,
    value: Option<String>,
    x: Option<String>,
    y: Option<String>,
    z: Option<String>,
    skip_invalid: bool,
    merge_tolerance: Option<f64>,
    delimiter: Option<&str>,
    detect_lattice: bool,
) -> PyResult<Dataset> {
    let opts = LoadOptions {
        value,
        csv: CsvOptions {
            x,
            y,
            z,
            value: None,
            delimiter: delimiter.map(self::delimiter).transpose()?,
            skip_invalid,
            merge_tolerance,
            ..CsvOptions::default()
        },
        detect_csv_lattice: detect_lattice,
    };
    let p = path.clone();
    let data = interrupt::run(py, move || {
        load_any(&p, &opts).with_context(|| format!("cannot load {}", p.display()))
    })?
    .py()?;
    if let IoDataset::Points(cloud) = &data {
        if cloud.skipped_rows > 0 {
            let mut msg = format!("skipped {} invalid rows, for example:", cloud.skipped_rows);
            for m in &cloud.skipped_messages {
                msg.push_str("\n  ");
                msg.push_str(m);
            }
            warn(py, &msg)?;
        }
        if cloud.merged_duplicates > 0 {
            warn(
                py,
                &format!(
                    "merged {} duplicate rows of {} (values averaged)",
                    cloud.merged_duplicates,
                    path.display()
                ),
            )?;
        }
    }
    Ok(Dataset {
        data: Arc::new(data),
        points: PyOnceLock::new(),
        values: PyOnceLock::new(),
    })
}

fn sample_type_name(t: SampleType) -> &'static str {
    t.name()
}

fn location_name(l: ValueLocation) -> &'static str {
    match l {
        ValueLocation::Points => "points",
        ValueLocation::CellsAveraged => "cells_averaged",
    }
}

impl Dataset {
    /// The points, one per value.
    fn point_list(&self) -> Vec<DVec3> {
        match &*self.data {
            IoDataset::Points(p) => p.points.clone(),
            IoDataset::Lattice(l) => l.points(),
            IoDataset::Curvilinear(g) => g.points.clone(),
            IoDataset::Mesh(m) => m.points.clone(),
        }
    }

    /// The mesh `render` and `contour` draw: the Delaunay tetrahedralization of the points,
    /// or a file's tetrahedra.
    ///
    /// # Errors
    /// `ValueError` for a mesh with other cells than tetrahedra, or the triangulator's error.
    pub fn mesh(&self, py: Python<'_>) -> PyResult<MeshData> {
        if let IoDataset::Mesh(m) = &*self.data {
            if let Some((c, t)) = m
                .cell_types
                .iter()
                .enumerate()
                .find(|(_, t)| **t != tetcloud_io::CellType::Tetra)
            {
                return Err(value(format!(
                    "{}: cell {c} is {}; render and contour take meshes of tetrahedra only (split the cells first, e.g. with pyvista's grid.triangulate() and Triangulation.from_pyvista, or triangulate dataset.points)",
                    m.path.display(),
                    t.name()
                )));
            }
            let tets = m
                .connectivity
                .chunks_exact(4)
                .map(|c| [c[0], c[1], c[2], c[3]])
                .collect();
            return from_tets_checked(py, m.points.clone(), tets);
        }
        let pts = self.point_list();
        crate::triangulation::triangulate_points(py, pts)
    }
}

#[pymethods]
impl Dataset {
    /// "points", "lattice", "curvilinear" or "mesh".
    #[getter]
    fn kind(&self) -> &'static str {
        match &*self.data {
            IoDataset::Points(_) => "points",
            IoDataset::Lattice(_) => "lattice",
            IoDataset::Curvilinear(_) => "curvilinear",
            IoDataset::Mesh(_) => "mesh",
        }
    }

    /// The sample positions, (n, 3) float64 (a lattice's points x fastest).
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let arr = self.points.get_or_try_init(py, || {
            let flat: Vec<f64> = self
                .point_list()
                .iter()
                .flat_map(|p| p.to_array())
                .collect();
            frozen(matrix(py, flat, 3)?)
        })?;
        Ok(arr.bind(py).clone())
    }

    /// One value per point, (n,) float64.
    #[getter]
    fn values<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let arr = self
            .values
            .get_or_try_init(py, || frozen(vector(py, self.data.values().to_vec())))?;
        Ok(arr.bind(py).clone())
    }

    /// The value column's or array's name.
    #[getter]
    fn value_name(&self) -> &str {
        self.data.value_name()
    }

    /// The file read.
    #[getter]
    fn path(&self) -> String {
        let p = match &*self.data {
            IoDataset::Points(p) => &p.path,
            IoDataset::Lattice(l) => &l.path,
            IoDataset::Curvilinear(g) => &g.path,
            IoDataset::Mesh(m) => &m.path,
        };
        p.display().to_string()
    }

    /// Rows merged into an earlier point (CSV), else 0.
    #[getter]
    fn merged_duplicates(&self) -> usize {
        match &*self.data {
            IoDataset::Points(p) => p.merged_duplicates,
            _ => 0,
        }
    }

    /// Rows skipped as invalid (CSV with `skip_invalid=True`), else 0.
    #[getter]
    fn skipped_rows(&self) -> usize {
        match &*self.data {
            IoDataset::Points(p) => p.skipped_rows,
            _ => 0,
        }
    }

    /// The messages of the first skipped rows.
    #[getter]
    fn skipped_messages(&self) -> Vec<String> {
        match &*self.data {
            IoDataset::Points(p) => p.skipped_messages.clone(),
            _ => Vec::new(),
        }
    }

    /// Points per axis of a lattice or curvilinear grid, else None.
    #[getter]
    fn dims<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyTuple>>> {
        match &*self.data {
            IoDataset::Lattice(l) => Ok(Some(PyTuple::new(py, l.dims)?)),
            IoDataset::Curvilinear(g) => Ok(Some(PyTuple::new(py, g.dims)?)),
            _ => Ok(None),
        }
    }

    /// A lattice's point (0, 0, 0), else None.
    #[getter]
    fn origin(&self) -> Option<(f64, f64, f64)> {
        match &*self.data {
            IoDataset::Lattice(l) => Some(l.origin.into()),
            _ => None,
        }
    }

    /// A lattice's spacing along each axis, else None.
    #[getter]
    fn spacing(&self) -> Option<(f64, f64, f64)> {
        match &*self.data {
            IoDataset::Lattice(l) => Some(l.spacing.into()),
            _ => None,
        }
    }

    /// A mesh's cell point indices, one cell after the other (int64), else None.
    #[getter]
    fn cells<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<i64>>> {
        match &*self.data {
            IoDataset::Mesh(m) => Some(vector(
                py,
                m.connectivity.iter().map(|&v| i64::from(v)).collect(),
            )),
            _ => None,
        }
    }

    /// A mesh's `num_cells + 1` offsets into `cells` (int64), else None.
    #[getter]
    fn offsets<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<i64>>> {
        match &*self.data {
            IoDataset::Mesh(m) => Some(vector(py, m.offsets.iter().map(|&v| v as i64).collect())),
            _ => None,
        }
    }

    /// A mesh's VTK cell type numbers (uint8: 10 tetra, 11 voxel, 12 hexahedron, 13 wedge,
    /// 14 pyramid), else None.
    #[getter]
    fn cell_types<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<u8>>> {
        match &*self.data {
            IoDataset::Mesh(m) => Some(vector(
                py,
                m.cell_types.iter().map(|t| t.vtk_id()).collect(),
            )),
            _ => None,
        }
    }

    /// The number type the values were stored as ("float64" for CSV text).
    #[getter]
    fn sample_type(&self) -> &'static str {
        match &*self.data {
            IoDataset::Points(_) => "float64",
            IoDataset::Lattice(l) => sample_type_name(l.sample_type),
            IoDataset::Curvilinear(g) => sample_type_name(g.sample_type),
            IoDataset::Mesh(m) => sample_type_name(m.sample_type),
        }
    }

    /// "points", or "cells_averaged" when the file had cell data (averaged onto points).
    #[getter]
    fn value_location(&self) -> &'static str {
        match &*self.data {
            IoDataset::Points(_) => "points",
            IoDataset::Lattice(l) => location_name(l.value_location),
            IoDataset::Curvilinear(g) => location_name(g.value_location),
            IoDataset::Mesh(m) => location_name(m.value_location),
        }
    }

    fn __len__(&self) -> usize {
        self.data.values().len()
    }

    fn __repr__(&self) -> String {
        format!(
            "<tetcloud.Dataset: {} from {} (value \"{}\")>",
            self.data.describe(),
            self.path(),
            self.data.value_name()
        )
    }
}
