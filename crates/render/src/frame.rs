//! One frame: validation, projection and culling, binning into tiles, and the parallel tile
//! loop.
//!
//! The frame is split into square screen tiles. A cheap pass over the cells in visibility
//! order (parallel, order-preserving) drops cells whose value range is transparent under the
//! transfer function or that fall outside the view, and computes each remaining cell's
//! screen bounds; a sequential pass files the cell ids into the tiles they overlap, keeping
//! the visibility order. Tiles are then rendered independently with `rayon`: each owns its
//! pixels and scratch buffers, so there are no locks, and every pixel's arithmetic is the
//! same whatever the thread count, so the image is bit-identical at 1 and N threads.

use std::time::Instant;

use rayon::prelude::*;
use tetcloud_geom::DVec3;
use thiserror::Error;

use crate::camera::Camera;
use crate::cells::ConvexCells;
use crate::composite::Compositing;
use crate::integrate::BandKernel;
use crate::layers::{clip_fate, ClipFate, LayerContext};
use crate::output::Image;
use crate::raster::{screen_bounds, PixelRect, View, MAX_FACES};
use crate::surfaces::{Shader, Surfaces};
use crate::tile::{render_tile, BinnedCell, FrameContext, TileScratch};
use crate::transfer::{ColorMode, TransferFunction};

/// Options of a frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderOptions {
    /// Compositing direction.
    pub compositing: Compositing,
    /// Front-to-back early termination: a pixel stops once `T_acc` is below this in every
    /// channel. `0` disables it.
    pub termination: f64,
    /// Tile edge in pixels.
    pub tile_size: u32,
    /// The approximate mode ([`crate::fast`]): tetrahedra are integrated exactly only
    /// through their thickest point and interpolated across their projection.
    pub fast: bool,
    /// In the fast mode, the largest cells (screen bounding box, pixels per side) that are
    /// interpolated; larger ones are integrated exactly, which caps the error where cells are
    /// big on screen (see [`crate::fast`]).
    pub fast_max_cell_pixels: u32,
    /// Rays per pixel along each axis: `N` takes the `N×N` stratified sub-pixel centres and
    /// averages their linear premultiplied colour and transmittance (smooth edges). `1`: one
    /// ray through the pixel centre.
    pub samples: u32,
}

/// [`RenderOptions::fast_max_cell_pixels`]'s default (chosen by the error it leaves; see
/// [`crate::fast`]).
pub const FAST_MAX_CELL_PIXELS: u32 = 16;

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            compositing: Compositing::FrontToBack,
            termination: 1e-4,
            // 64 measured faster than 32 on the paper scene (fewer cell setups per cell; a
            // 64² tile's buffers stay in L2) and no slower at 1024² with 1M tets.
            tile_size: 64,
            fast: false,
            fast_max_cell_pixels: FAST_MAX_CELL_PIXELS,
            samples: 1,
        }
    }
}

/// Counters and phase times of a frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RenderStats {
    /// Cells in the visibility order.
    pub cells: usize,
    /// Cells dropped as transparent (their value range sees `ρ = 0`).
    pub culled_transparent: usize,
    /// Cells dropped as outside the view.
    pub culled_outside: usize,
    /// Cells dropped as wholly on the discarded side of a clip plane.
    pub culled_clipped: usize,
    /// Cells drawn with surface layers (holding a contour, or cut by a clip plane).
    pub layered_cells: usize,
    /// Cell–tile pairs rasterized.
    pub cell_tiles: usize,
    /// Pixel–cell pairs integrated.
    pub fragments: u64,
    /// Seconds spent validating, projecting, culling and binning.
    pub setup_seconds: f64,
    /// Seconds spent rasterizing, integrating and compositing the tiles.
    pub tiles_seconds: f64,
}

/// Invalid input to [`render`].
#[derive(Clone, Debug, Error, PartialEq)]
pub enum RenderError {
    /// The value array does not match the points.
    #[error("{values} values given for {points} points")]
    ValueCount {
        /// Values given.
        values: usize,
        /// Points in the mesh.
        points: usize,
    },
    /// A vertex value or position is NaN or infinite.
    #[error("vertex {vertex} has a non-finite {what}")]
    NotFinite {
        /// Vertex id.
        vertex: usize,
        /// `value` or `position`.
        what: &'static str,
    },
    /// The order names a cell that does not exist.
    #[error("visibility order entry {position} is cell {cell}, but the mesh has {cells} cells")]
    BadCell {
        /// Index in the order.
        position: usize,
        /// The id found.
        cell: u32,
        /// Number of cells.
        cells: usize,
    },
    /// The order names a cell twice.
    #[error("visibility order lists cell {cell} twice")]
    DuplicateCell {
        /// The id.
        cell: u32,
    },
    /// A cell has more faces than the rasterizer supports.
    #[error("cell {cell} has {faces} faces; at most {max} are supported")]
    TooManyFaces {
        /// The cell.
        cell: usize,
        /// Its face count.
        faces: usize,
        /// The limit.
        max: usize,
    },
    /// A tile size of zero.
    #[error("tile size must be positive")]
    ZeroTile,
    /// The mesh cannot be drawn (`ConvexCells::drawable` says why).
    #[error("the mesh cannot be drawn: {0}")]
    NotDrawable(&'static str),
    /// The gradient array does not match the points.
    #[error("{gradients} vertex gradients given for {points} points")]
    GradientCount {
        /// Gradients given.
        gradients: usize,
        /// Points in the mesh.
        points: usize,
    },
    /// Zero samples per pixel, or more than 16.
    #[error("samples per pixel must be 1 to 16 along each axis, found {0}")]
    Samples(u32),
    /// The supersampled image would not fit in 32-bit pixel coordinates.
    #[error("{width}x{height} pixels with {samples}x{samples} samples is too large")]
    TooLarge {
        /// Width.
        width: u32,
        /// Height.
        height: u32,
        /// Samples per axis.
        samples: u32,
    },
}

/// What a frame draws on a mesh: the cloud's transfer function, the contour surfaces, lights
/// and clip planes, and the per-vertex gradients that give the surfaces their normals.
#[derive(Clone, Copy, Debug)]
pub struct Appearance<'a> {
    /// The cloud.
    pub transfer: &'a TransferFunction,
    /// Contours, lights and clip planes.
    pub surfaces: &'a Surfaces,
    /// Per-vertex gradients (e.g. `tetcloud-gradient`'s `vertex_gradients`); `None` shades
    /// each tetrahedron with its own gradient (flat facets).
    pub gradients: Option<&'a [DVec3]>,
}

/// Receives progress from the tile loop (called from worker threads).
pub trait Progress: Sync {
    /// `done` of `total` tiles are finished.
    fn tiles_done(&self, done: usize, total: usize);
}

/// A rendered frame.
#[derive(Clone, Debug)]
pub struct Rendered {
    /// The image.
    pub image: Image,
    /// Counters and times.
    pub stats: RenderStats,
}

/// Renders the cloud of `values` on `mesh`, compositing the cells of `order` (front-to-back
/// cell ids; cells not listed are not drawn).
///
/// ```
/// use tetcloud_geom::{DVec3, TetMesh, NO_NEIGHBOR};
/// use tetcloud_render::*;
/// let mesh = TetMesh {
///     points: vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
///     tets: vec![[0, 1, 2, 3]],
///     neighbors: vec![[NO_NEIGHBOR; 4]],
/// };
/// let cam = Camera::new(DVec3::new(2.0, 2.0, 2.0), DVec3::splat(0.25), DVec3::Z,
///     Projection::Perspective { fov_y_degrees: 40.0 }, 32, 32).unwrap();
/// let tf = TransferFunction::new(vec![Band::new([0.0, 2.0], [1.0; 3], [1.0, 1.0])], 3.0,
///     ColorMode::Constant).unwrap();
/// let out = render(&mesh, &[1.0; 4], &[0], &cam, &tf, &RenderOptions::default()).unwrap();
/// assert!(out.image.alpha(16, 16) > 0.0);
/// ```
pub fn render<M: ConvexCells + ?Sized>(
    mesh: &M,
    values: &[f64],
    order: &[u32],
    camera: &Camera,
    tf: &TransferFunction,
    options: &RenderOptions,
) -> Result<Rendered, RenderError> {
    render_with_progress(mesh, values, order, camera, tf, options, None)
}

/// [`render`] reporting tile progress.
pub fn render_with_progress<M: ConvexCells + ?Sized>(
    mesh: &M,
    values: &[f64],
    order: &[u32],
    camera: &Camera,
    tf: &TransferFunction,
    options: &RenderOptions,
    progress: Option<&dyn Progress>,
) -> Result<Rendered, RenderError> {
    let surfaces = Surfaces::none();
    let look = Appearance {
        transfer: tf,
        surfaces: &surfaces,
        gradients: None,
    };
    render_appearance(mesh, values, order, camera, &look, options, progress)
}

/// Renders the cloud and the surfaces of `look` on `mesh` (see [`render`]), with
/// `options.samples²` rays per pixel.
///
/// ```
/// use tetcloud_geom::{DVec3, TetMesh, NO_NEIGHBOR};
/// use tetcloud_render::*;
/// let mesh = TetMesh {
///     points: vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
///     tets: vec![[0, 1, 2, 3]],
///     neighbors: vec![[NO_NEIGHBOR; 4]],
/// };
/// let values: Vec<f64> = mesh.points.iter().map(|p| p.x + p.y + p.z).collect();
/// let cam = Camera::new(DVec3::new(2.0, 2.0, 2.0), DVec3::splat(0.25), DVec3::Z,
///     Projection::Perspective { fov_y_degrees: 40.0 }, 32, 32).unwrap();
/// let tf = TransferFunction::new(vec![], 1.0, ColorMode::Constant).unwrap();
/// // An opaque contour at f = 0.3 inside the tetrahedron: every pixel that sees it is opaque.
/// let surfaces = Surfaces::new(vec![Contour::new(0.3, [1.0, 0.8, 0.6],
///     Transparency::Opacity(1.0))], vec![], vec![], [0.0, 1.0]).unwrap();
/// let look = Appearance { transfer: &tf, surfaces: &surfaces, gradients: None };
/// let out = render_appearance(&mesh, &values, &[0], &cam, &look,
///     &RenderOptions::default(), None).unwrap();
/// assert_eq!(out.stats.layered_cells, 1);
/// assert!((0..32).any(|j| (0..32).any(|i| out.image.alpha(i, j) == 1.0)));
/// ```
pub fn render_appearance<M: ConvexCells + ?Sized>(
    mesh: &M,
    values: &[f64],
    order: &[u32],
    camera: &Camera,
    look: &Appearance<'_>,
    options: &RenderOptions,
    progress: Option<&dyn Progress>,
) -> Result<Rendered, RenderError> {
    let n = options.samples;
    if n == 0 || n > 16 {
        return Err(RenderError::Samples(n));
    }
    if n == 1 {
        return render_frame(mesh, values, order, camera, look, options, progress);
    }
    let too_large = RenderError::TooLarge {
        width: camera.width(),
        height: camera.height(),
        samples: n,
    };
    let (w, h) = (
        camera.width().checked_mul(n).ok_or(too_large.clone())?,
        camera.height().checked_mul(n).ok_or(too_large.clone())?,
    );
    let fine = camera.with_size(w, h).map_err(|_| too_large)?;
    let out = render_frame(mesh, values, order, &fine, look, options, progress)?;
    Ok(Rendered {
        image: out.image.downsample(n),
        stats: out.stats,
    })
}

/// One frame at the camera's resolution.
fn render_frame<M: ConvexCells + ?Sized>(
    mesh: &M,
    values: &[f64],
    order: &[u32],
    camera: &Camera,
    look: &Appearance<'_>,
    options: &RenderOptions,
    progress: Option<&dyn Progress>,
) -> Result<Rendered, RenderError> {
    let tf = look.transfer;
    let surfaces = look.surfaces;
    let start = Instant::now();
    let points = mesh.points();
    validate(mesh, values, order, options)?;
    if let Some(g) = look.gradients {
        if g.len() != points.len() {
            return Err(RenderError::GradientCount {
                gradients: g.len(),
                points: points.len(),
            });
        }
    }
    let (width, height) = (camera.width(), camera.height());
    let view = View::new(camera);
    let cam: Vec<DVec3> = points
        .par_iter()
        .map(|&p| camera.world_to_camera(p))
        .collect();

    // Cull and bound, in order.
    #[derive(Clone, Copy)]
    enum Fate {
        Transparent,
        Outside,
        Clipped,
        Drawn(u32, PixelRect, bool),
    }
    let fates: Vec<Fate> = order
        .par_iter()
        .map(|&c| {
            let verts = mesh.cell_vertices(c as usize);
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for &v in verts {
                lo = lo.min(values[v as usize]);
                hi = hi.max(values[v as usize]);
            }
            let clip = if surfaces.clips().is_empty() {
                ClipFate::Whole
            } else {
                clip_fate(surfaces, verts.iter().map(|&v| points[v as usize]))
            };
            let capped = matches!(clip, ClipFate::Cut(k)
                if surfaces.clips().iter().enumerate().any(|(i, c)| c.cap && k & (1 << i) != 0));
            let contour = surfaces.has_level_in(lo, hi);
            if clip == ClipFate::Discarded {
                return Fate::Clipped;
            }
            if tf.is_transparent_on(lo, hi) && !contour && !capped {
                return Fate::Transparent;
            }
            let layered = contour || clip != ClipFate::Whole;
            // A small stack array for tetrahedra and boxes (zeroing a large one per cell
            // cost more than the bounds themselves at 1M cells).
            let mut cc = [DVec3::ZERO; 8];
            let heap: Vec<DVec3>;
            let cc: &[DVec3] = if verts.len() <= cc.len() {
                for (dst, &v) in cc.iter_mut().zip(verts) {
                    *dst = cam[v as usize];
                }
                &cc[..verts.len()]
            } else {
                heap = verts.iter().map(|&v| cam[v as usize]).collect();
                &heap
            };
            match screen_bounds(camera, cc) {
                Some(r) => Fate::Drawn(c, r, layered),
                None => Fate::Outside,
            }
        })
        .collect();
    let mut stats = RenderStats {
        cells: order.len(),
        ..RenderStats::default()
    };

    // Bin into tiles, keeping the order.
    let ts = options.tile_size;
    let (tx, ty) = (width.div_ceil(ts), height.div_ceil(ts));
    let mut bins: Vec<Vec<BinnedCell>> = vec![Vec::new(); (tx * ty) as usize];
    for f in &fates {
        match *f {
            Fate::Transparent => stats.culled_transparent += 1,
            Fate::Outside => stats.culled_outside += 1,
            Fate::Clipped => stats.culled_clipped += 1,
            Fate::Drawn(c, r, layered) => {
                stats.layered_cells += usize::from(layered);
                for by in r.y0 / ts..=(r.y1 - 1) / ts {
                    for bx in r.x0 / ts..=(r.x1 - 1) / ts {
                        bins[(by * tx + bx) as usize].push(BinnedCell {
                            cell: c,
                            rect: r,
                            layered,
                        });
                    }
                }
            }
        }
    }
    drop(fates);
    stats.cell_tiles = bins.iter().map(Vec::len).sum();
    stats.setup_seconds = start.elapsed().as_secs_f64();

    let tiles_start = Instant::now();
    let kernels: Vec<Option<BandKernel>> = tf
        .bands()
        .iter()
        .map(|b| BandKernel::new(b, tf.density_scale()))
        .collect();
    let shader = Shader::new(surfaces, camera.forward());
    let layers = LayerContext {
        tf,
        kernels: &kernels,
        surfaces,
        shader: &shader,
        gradients: look.gradients,
        view: &view,
        mode: options.compositing,
        thr: match options.compositing {
            Compositing::FrontToBack => options.termination,
            Compositing::BackToFront => 0.0,
        },
        accumulate: options.compositing == Compositing::FrontToBack
            && tf.mode() == ColorMode::Constant,
    };
    let frame = FrameContext::new(mesh, values, &view, tf, &kernels, &layers, options);
    let done = std::sync::atomic::AtomicUsize::new(0);
    let total = bins.len();
    let mut image = Image::zeroed(width, height);
    let tiles = image.tiles_mut(ts);
    let npix = (ts * ts) as usize;
    stats.fragments = tiles
        .into_par_iter()
        .zip(bins.par_iter())
        .enumerate()
        .map_init(
            || TileScratch::new(&view, npix),
            |scratch, (t, (mut rows, cells))| {
                let t = t as u32;
                let rect = PixelRect {
                    x0: (t % tx) * ts,
                    y0: (t / tx) * ts,
                    x1: ((t % tx + 1) * ts).min(width),
                    y1: ((t / tx + 1) * ts).min(height),
                };
                let frags = render_tile(&frame, cells, rect, scratch, &mut rows);
                if let Some(p) = progress {
                    let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                    p.tiles_done(d, total);
                }
                frags
            },
        )
        .sum();
    stats.tiles_seconds = tiles_start.elapsed().as_secs_f64();
    Ok(Rendered { image, stats })
}

fn validate<M: ConvexCells + ?Sized>(
    mesh: &M,
    values: &[f64],
    order: &[u32],
    options: &RenderOptions,
) -> Result<(), RenderError> {
    let points = mesh.points();
    if options.tile_size == 0 {
        return Err(RenderError::ZeroTile);
    }
    mesh.drawable().map_err(RenderError::NotDrawable)?;
    if values.len() != points.len() {
        return Err(RenderError::ValueCount {
            values: values.len(),
            points: points.len(),
        });
    }
    if let Some(v) = values.iter().position(|x| !x.is_finite()) {
        return Err(RenderError::NotFinite {
            vertex: v,
            what: "value",
        });
    }
    if let Some(v) = points.iter().position(|p| !p.is_finite()) {
        return Err(RenderError::NotFinite {
            vertex: v,
            what: "position",
        });
    }
    let n = mesh.num_cells();
    let mut seen = vec![false; n];
    for (position, &cell) in order.iter().enumerate() {
        let c = cell as usize;
        if c >= n {
            return Err(RenderError::BadCell {
                position,
                cell,
                cells: n,
            });
        }
        if std::mem::replace(&mut seen[c], true) {
            return Err(RenderError::DuplicateCell { cell });
        }
        let faces = mesh.cell_faces(c).len();
        if faces > MAX_FACES {
            return Err(RenderError::TooManyFaces {
                cell: c,
                faces,
                max: MAX_FACES,
            });
        }
    }
    Ok(())
}
