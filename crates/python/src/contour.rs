//! `contour`: isosurfaces by marching tetrahedra (`tetcloud-isosurface`), as
//! `tetcloud contour` extracts them.

use anyhow::Context;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use tetcloud_isosurface::{ExtractOptions, Isosurface, Ties};

use crate::convert::{self, matrix, vector};
use crate::error::{value, ToPy};
use crate::interrupt;
use crate::triangulation::{estimator, mesh_and_values};

/// The arrays behind `tetcloud.contour`: vertices (m, 3) float64, triangles (k, 3) int32
/// (counter-clockwise seen from the side of increasing values), unit normals (m, 3)
/// float64 pointing towards increasing values, and the index of each triangle's level (k,)
/// int32.
#[pyfunction]
#[pyo3(signature = (target, values, levels, *, method = "least_squares", ties = "collapse"))]
#[allow(clippy::type_complexity)]
pub fn contour_arrays<'py>(
    py: Python<'py>,
    target: &Bound<'py, PyAny>,
    values: Option<&Bound<'py, PyAny>>,
    levels: &Bound<'py, PyAny>,
    method: &str,
    ties: &str,
) -> PyResult<(
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<i32>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray1<i32>>,
)> {
    let levels = convert::float_list(levels, "levels")?;
    if let Some(c) = levels.iter().find(|c| !c.is_finite()) {
        return Err(value(format!("the isovalue {c} is not a finite number")));
    }
    let options = ExtractOptions {
        estimator: estimator(method)?,
        ties: match ties {
            "collapse" => Ties::Collapse,
            "keep" => Ties::Keep,
            _ => {
                return Err(value(format!(
                    "ties: expected \"collapse\" or \"keep\", found {ties:?}"
                )))
            }
        },
    };
    let (mesh, vals) = mesh_and_values(py, target, values)?;
    let surface = interrupt::run(py, move || {
        Isosurface::extract_with(&mesh.mesh, &vals, &levels, &options)
            .context("cannot extract the isosurface")
    })?
    .py()?;
    let vertices = surface
        .positions
        .iter()
        .flat_map(|p| p.to_array())
        .collect();
    let normals = surface.normals.iter().flat_map(|p| p.to_array()).collect();
    let triangles = convert::indices(surface.triangles.iter().copied())?;
    let level_ids = surface
        .triangle_levels
        .iter()
        .map(|&k| convert::index(k))
        .collect::<PyResult<Vec<_>>>()?;
    Ok((
        matrix(py, vertices, 3)?,
        matrix(py, triangles, 3)?,
        matrix(py, normals, 3)?,
        vector(py, level_ids),
    ))
}
