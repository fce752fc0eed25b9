//! `render`: the command line's `tetcloud render` pipeline on arrays, and the `Frame` it
//! returns.
//!
//! The steps are the CLI's, in its order: the mesh (Delaunay of the points, as
//! `tetcloud render` makes it), the values in mesh order, the scene resolved against the
//! mesh's bounding box and values, the power-sort visibility order for the camera's view, and
//! the frame. So a CSV read with `load(path, detect_lattice=False)` and rendered with a scene
//! file gives the pixels of `tetcloud render PATH --scene FILE --exr out.exr`, bit for bit.
//! Contours, lights, clip planes and sub-pixel samples are drawn too (vertex gradients by the
//! default estimator give the contours' normals).

use std::path::PathBuf;
use std::sync::Arc;

use anyhow::Context;
use numpy::{PyArray3, PyReadonlyArray3};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use tetcloud_geom::DVec3;
use tetcloud_gradient::{vertex_gradients, Estimator};
use tetcloud_order::{PowerSort, SortDirection, View};
use tetcloud_render::output::srgb8;
use tetcloud_render::{
    render_appearance, Appearance, Background, Image, Projection, RenderOptions, RenderStats,
};

use crate::convert::{self, frozen};
use crate::error::{value, warn, ToPy};
use crate::interrupt;
use crate::scene::{self, GivenScene};
use crate::triangulation::{mesh_and_values, MeshData};

/// A rendered frame: the renderer's image (linear premultiplied colour and per-channel
/// transmittance, in double precision) and the scene's background.
#[pyclass(frozen, module = "tetcloud", name = "Frame")]
pub struct Frame {
    image: Image,
    background: Background,
    stats: RenderStats,
}

#[pymethods]
impl Frame {
    /// Linear premultiplied RGBA, (height, width, 4) float32: the EXR's pixels (alpha is
    /// 1 − mean transmittance). Read-only; the array owns its memory (no copy was made).
    fn rgba<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<f32>>> {
        let (w, h) = (self.image.width(), self.image.height());
        let mut flat = Vec::with_capacity(w as usize * h as usize * 4);
        for j in 0..h {
            for i in 0..w {
                flat.extend(self.image.rgba(i, j));
            }
        }
        let arr = convert::shaped(py, flat, &[h as usize, w as usize, 4])?;
        let arr = arr.cast_into::<PyArray3<f32>>()?;
        Ok(frozen(arr)?.into_bound(py))
    }

    /// The PNG file's bytes, as `tetcloud render -o` writes them: composited over the
    /// scene's background per channel, sRGB.
    fn png_bytes(&self) -> PyResult<Vec<u8>> {
        self.image
            .to_png_bytes(&self.background)
            .context("cannot encode the PNG")
            .py()
    }

    /// The EXR file's bytes, as `tetcloud render --exr` writes them.
    fn exr_bytes(&self) -> PyResult<Vec<u8>> {
        self.image
            .to_exr_bytes()
            .context("cannot encode the EXR")
            .py()
    }

    /// Writes the PNG (atomically: a temporary file renamed, so no partial file is left).
    fn write_png(&self, path: PathBuf) -> PyResult<()> {
        let bytes = self.png_bytes()?;
        write_file(&path, &bytes)
    }

    /// Writes the EXR (atomically).
    fn write_exr(&self, path: PathBuf) -> PyResult<()> {
        let bytes = self.exr_bytes()?;
        write_file(&path, &bytes)
    }

    /// Width in pixels.
    #[getter]
    fn width(&self) -> u32 {
        self.image.width()
    }

    /// Height in pixels.
    #[getter]
    fn height(&self) -> u32 {
        self.image.height()
    }

    /// The renderer's counters and phase times.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = &self.stats;
        let d = PyDict::new(py);
        d.set_item("cells", s.cells)?;
        d.set_item("culled_transparent", s.culled_transparent)?;
        d.set_item("culled_outside", s.culled_outside)?;
        d.set_item("culled_clipped", s.culled_clipped)?;
        d.set_item("layered_cells", s.layered_cells)?;
        d.set_item("fragments", s.fragments)?;
        d.set_item("setup_seconds", s.setup_seconds)?;
        d.set_item("tiles_seconds", s.tiles_seconds)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "<tetcloud.Frame: {}x{}, {} tetrahedra, {} fragments>",
            self.image.width(),
            self.image.height(),
            self.stats.cells,
            self.stats.fragments
        )
    }
}

fn write_file(path: &std::path::Path, bytes: &[u8]) -> PyResult<()> {
    // The error names the file already.
    tetcloud_io::atomic_write_all(&[(path, bytes)]).py()
}

/// Everything one frame needs, owned, for the worker thread.
struct Job {
    mesh: Arc<MeshData>,
    values: Vec<f64>,
    file: GivenScene,
    fast: bool,
    threads: Option<usize>,
}

impl Job {
    fn run(self) -> anyhow::Result<(Frame, Vec<String>)> {
        let Some(n) = self.threads else {
            // rayon's global pool: one thread per core, as the CLI's default.
            return self.frame();
        };
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .context("cannot start worker threads")?;
        pool.install(|| self.frame())
    }

    fn frame(&self) -> anyhow::Result<(Frame, Vec<String>)> {
        let mesh = &self.mesh.mesh;
        let values = &self.values;
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for &p in &mesh.points {
            lo = lo.min(p);
            hi = hi.max(p);
        }
        // The command line's defaults: the value mapping, and the default bands from the
        // volume-weighted quantiles of the mapped values (without the legend's framing strip:
        // the package draws no annotations, as `tetcloud render --no-annotations`).
        let choice = tetcloud_cli::mapping::choose_for_scene(values, None, &self.file.file)
            .with_context(|| self.file.context.clone())?;
        let map = choice.map;
        let mapped = map.apply(values);
        let weights = tetcloud_cli::dataset::vertex_volumes(mesh);
        let resolved = self
            .file
            .file
            .resolve_with(
                &tetcloud_cli::scene::DataSummary { lo, hi, values },
                &tetcloud_cli::scene::Defaults {
                    map,
                    framing: tetcloud_cli::scene::Framing::default(),
                    weights: Some(&weights),
                },
            )
            .with_context(|| self.file.context.clone())?;
        let surfaces = tetcloud_cli::surfaces::surfaces_mapped(&resolved, &map, &mapped)
            .with_context(|| self.file.context.clone())?;
        let gradients = if resolved.contours.is_empty() {
            None
        } else {
            Some(
                vertex_gradients(mesh, &mapped, Estimator::default())
                    .context("cannot estimate the vertex gradients for the contours' normals")?,
            )
        };
        let sorter = PowerSort::new(mesh).context("cannot prepare the visibility order")?;
        let cam = &resolved.camera;
        let view = match cam.projection() {
            Projection::Perspective { .. } => View::perspective(cam.eye()),
            Projection::Orthographic { .. } => View::orthographic(cam.forward()),
        }
        .context("invalid view for the visibility order")?;
        let order = sorter
            .order(&view, SortDirection::FrontToBack)
            .context("cannot order the cells for this view")?;
        let look = Appearance {
            transfer: &resolved.transfer,
            surfaces: &surfaces,
            gradients: gradients.as_deref(),
        };
        let options = RenderOptions {
            fast: self.fast,
            samples: resolved.samples,
            ..RenderOptions::default()
        };
        let out = render_appearance(mesh, &mapped, &order.cells, cam, &look, &options, None)
            .context("cannot render")?;
        Ok((
            Frame {
                image: out.image,
                background: resolved.background,
                stats: out.stats,
            },
            resolved.warnings,
        ))
    }
}

/// The frame behind `tetcloud.render` (which wraps it in a `tetcloud.Image`).
#[pyfunction]
#[pyo3(signature = (target, values = None, scene = None, *, width = None, height = None, samples = None, fast = false, threads = None))]
#[allow(clippy::too_many_arguments)]
pub fn render_frame(
    py: Python<'_>,
    target: &Bound<'_, PyAny>,
    values: Option<&Bound<'_, PyAny>>,
    scene: Option<&Bound<'_, PyAny>>,
    width: Option<u32>,
    height: Option<u32>,
    samples: Option<i64>,
    fast: bool,
    threads: Option<usize>,
) -> PyResult<Frame> {
    if threads == Some(0) {
        return Err(value(
            "threads: expected a number of worker threads of at least 1 (None uses every core)",
        ));
    }
    // The scene is checked before the slow steps, as on the command line.
    let file = scene::given(scene)?.with_overrides(width, height, samples)?;
    let (mesh, values) = mesh_and_values(py, target, values)?;
    let job = Job {
        mesh,
        values,
        file,
        fast,
        threads,
    };
    let (frame, warnings) = interrupt::run(py, move || job.run())?.py()?;
    for w in warnings {
        warn(py, &w)?;
    }
    Ok(frame)
}

/// The background argument of `to_png` for a plain array: a linear RGB triple.
fn background(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Background> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(Background::Color([0.0; 3]));
    };
    let c = convert::vec3(obj, "background")?.to_array();
    if c.iter().any(|x| !x.is_finite() || *x < 0.0) {
        return Err(value(format!(
            "background: expected three finite non-negative numbers, found {c:?}"
        )));
    }
    Ok(Background::Color(c))
}

/// PNG bytes of a premultiplied linear RGBA float array (height, width, 4), composited over
/// `background` with `rgb + (1 − a)·background` and sRGB-encoded as the renderer encodes.
#[pyfunction]
#[pyo3(signature = (rgba, background = None))]
pub fn encode_png(
    rgba: PyReadonlyArray3<'_, f32>,
    background: Option<&Bound<'_, PyAny>>,
) -> PyResult<Vec<u8>> {
    let bg = self::background(background)?;
    let a = rgba.as_array();
    let (h, w, c) = a.dim();
    if c != 4 || w == 0 || h == 0 {
        return Err(value(format!(
            "image: expected an array of shape (height, width, 4), found {:?}",
            a.shape()
        )));
    }
    let (wu, hu) = (
        u32::try_from(w).map_err(|_| value("image: too wide"))?,
        u32::try_from(h).map_err(|_| value("image: too tall"))?,
    );
    let mut rgb = Vec::with_capacity(w * h * 3);
    for j in 0..h {
        for i in 0..w {
            let b = bg.at(i as u32, j as u32);
            let alpha = f64::from(a[[j, i, 3]]);
            for k in 0..3 {
                let x = f64::from(a[[j, i, k]]) + (1.0 - alpha) * b[k];
                rgb.push(srgb8(x));
            }
        }
    }
    let mut buf = std::io::Cursor::new(Vec::new());
    image::write_buffer_with_format(
        &mut buf,
        &rgb,
        wu,
        hu,
        image::ExtendedColorType::Rgb8,
        image::ImageFormat::Png,
    )
    .map_err(|e| value(format!("cannot encode the PNG: {e}")))?;
    Ok(buf.into_inner())
}

/// Writes `data` to `path` atomically (a temporary file in the same directory, renamed).
#[pyfunction]
pub fn write_png(path: PathBuf, data: &[u8]) -> PyResult<()> {
    write_file(&path, data)
}
