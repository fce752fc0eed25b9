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
use crate::cells::CellField;
use crate::cells::ConvexCells;
use crate::composite::{Compositing, TileBuffer};
use crate::crossings::{scan_tet_crossings, CrossingShade};
use crate::fast::{scan_tent_depths, tent, Tent};
use crate::integrate::{expm1_nonpositive, integrate_band, integrate_segment_with, BandKernel};
use crate::layers::{
    clip_fate, draw_cell, finish_fragment, ClipFate, LayerCell, LayerContext, LayerScratch,
};
use crate::output::{Image, TileRow};
use crate::raster::{
    scan_cell, screen_bounds, CellSetup, Fragments, PixelRect, SetupError, TileScan, View,
    MAX_FACES,
};
use crate::runs::{
    scan_tet_direct, scan_tet_direct_excluding, scan_tet_runs, scan_tet_runs_excluding,
    LaneExclusion,
};
use crate::slicing::for_each_piece;
use crate::surfaces::{Shader, Surfaces, Transparency};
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
    /// Rays per pixel along each axis: `N` takes the `N×N` stratified sub-pixel centres and
    /// averages their linear premultiplied colour and transmittance (smooth edges). `1`: one
    /// ray through the pixel centre.
    pub samples: u32,
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            compositing: Compositing::FrontToBack,
            termination: 1e-4,
            // 64 measured faster than 32 on the paper scene (fewer cell setups per cell; a
            // 64² tile's buffers stay in L2) and no slower at 1024² with 1M tets.
            tile_size: 64,
            fast: false,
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
                let frags = render_tile(
                    mesh, values, cells, &view, tf, &kernels, &layers, options, rect, scratch,
                    &mut rows,
                );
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

/// Renders one tile: its cells in order, each scan converted inside the tile into a batch of
/// fragments, integrated (vectorized when the cell lies in one grey band) and composited.
#[allow(clippy::too_many_arguments)]
fn render_tile<M: ConvexCells + ?Sized>(
    mesh: &M,
    values: &[f64],
    cells: &[BinnedCell],
    view: &View,
    tf: &TransferFunction,
    kernels: &[Option<BandKernel>],
    layers: &LayerContext<'_>,
    options: &RenderOptions,
    tile: PixelRect,
    scratch: &mut TileScratch,
    out: &mut [TileRow<'_>],
) -> u64 {
    let TileScratch {
        scan,
        buf,
        frags,
        depths: scratch,
        setup,
        layer_scratch,
    } = scratch;
    scan.reset(view, tile);
    let npix = scan.num_pixels();
    buf.reset(npix);
    frags.reserve(npix);
    if scratch.len() < npix {
        scratch.resize(npix, 0.0);
    }
    // Depth runs (see TileBuffer): front to back with constant band colours.
    let accumulate =
        options.compositing == Compositing::FrontToBack && tf.mode() == ColorMode::Constant;
    let mode = options.compositing;
    let thr = match mode {
        Compositing::FrontToBack => options.termination,
        Compositing::BackToFront => 0.0,
    };
    // The fused kernels (crate::runs) take tetrahedra that meet one grey band.
    #[cfg(not(test))]
    let fused_allowed = true;
    #[cfg(test)]
    let fused_allowed = !FUSED_OFF.load(std::sync::atomic::Ordering::Relaxed);
    let fused = accumulate && fused_allowed;
    if accumulate {
        if let Some(b) = kernels.iter().position(Option::is_some) {
            buf.start_runs(b as u32, thr);
        }
    }
    // Front to back without depth runs (the mixture option): the direct fused kernel.
    let direct = fused_allowed && mode == Compositing::FrontToBack && !accumulate;
    // Where the next band below each band ends (−∞ if none): the fused kernels' cut at a
    // band's lower end needs `f` below it to be in no band.
    let below_end: Vec<f64> = tf
        .bands()
        .iter()
        .map(|b| {
            tf.bands()
                .iter()
                .map(|r| r.range[1])
                .filter(|&end| end <= b.range[0])
                .fold(f64::NEG_INFINITY, f64::max)
        })
        .collect();
    let mut total = 0u64;
    let mut one = |buf: &mut TileBuffer, binned: &BinnedCell| {
        let (c, r) = (binned.cell, binned.rect);
        let Some(rect) = r.intersect(&tile) else {
            return;
        };
        if let Err(SetupError::TooManyFaces(_)) = setup.prepare(mesh, values, c as usize, view) {
            return; // rejected by validate()
        }
        // The first band with a batch kernel that the cell's value range meets. Fragments
        // that lie inside it (in the paper scene, all but those crossing a band boundary)
        // take the batch kernel; the others are split by the general path.
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for &v in mesh.cell_vertices(c as usize) {
            lo = lo.min(values[v as usize]);
            hi = hi.max(values[v as usize]);
        }
        let kernel = tf
            .bands()
            .iter()
            .zip(kernels)
            .position(|(b, k)| k.is_some() && b.range[0] <= hi && lo < b.range[1])
            .and_then(|k| Some((k, kernels[k].as_ref()?)));
        // Whether that band is the only one the cell's values meet and the cell does not reach
        // its upper end: then the cell's pieces are all of that band (below it, nothing).
        let alone = kernel.is_some_and(|(band, kern)| {
            hi < kern.range().1
                && tf
                    .bands()
                    .iter()
                    .enumerate()
                    .all(|(b, r)| b == band || !(r.range[0] <= hi && lo < r.range[1]))
        });
        if binned.layered {
            // A tetrahedron holding contours, seen from outside, in one grey band: the fused
            // kernels take every pixel but those that cross a contour value or come close to
            // one, which are finished (or redone exactly) with their layers.
            let verts = mesh.cell_vertices(c as usize);
            let route = (verts.len() == 4 && layers.surfaces.clips().is_empty() && alone)
                .then_some(kernel)
                .flatten()
                .zip(setup.small_tet())
                .filter(|_| fused || direct);
            if let (Some(((band, kern), tet)), CellField::Linear { gradient, .. }) =
                (route, mesh.cell_field(c as usize, values))
            {
                let ids = [verts[0], verts[1], verts[2], verts[3]];
                let cell = LayerCell::tet(
                    layers,
                    mesh.points(),
                    values,
                    ids,
                    gradient,
                    &mut layer_scratch.polygons,
                );
                let exclude = LaneExclusion {
                    levels: cell.levels(layers.surfaces),
                    near: cell.near(),
                };
                if exclude.levels.len() <= 4 {
                    frags.count = 0;
                    let below = below_end[band];
                    let contours = layers.surfaces.contours();
                    let single = match exclude.levels {
                        [_] => Some(
                            &contours[layers
                                .surfaces
                                .levels()
                                .partition_point(|&v| v < exclude.levels[0])],
                        ),
                        _ => None,
                    };
                    if let (true, Some(contour), Transparency::Opacity(alpha)) = (
                        fused,
                        single,
                        single.map_or(Transparency::Glass(0.0), |c| c.transparency),
                    ) {
                        // One opaque or translucent contour: the crossings too are done in
                        // lanes.
                        let shade = CrossingShade {
                            contour,
                            t: 1.0 - alpha,
                            near: cell.near(),
                            normals: cell.normals(),
                            gradient: cell.gradient(),
                            lights: layers.shader.lights(),
                        };
                        let b = band as u32;
                        let pixels = buf.pixels_mut();
                        let counts = if view.perspective {
                            scan_tet_crossings::<true>(
                                setup, &tet, rect, scan, view, kern, b, below, &shade, thr, pixels,
                                frags,
                            )
                        } else {
                            scan_tet_crossings::<false>(
                                setup, &tet, rect, scan, view, kern, b, below, &shade, thr, pixels,
                                frags,
                            )
                        };
                        total += counts.fragments;
                        buf.live -= counts.terminated;
                    } else if fused {
                        let runs = buf.runs_mut();
                        let b = band as u32;
                        let counts = if view.perspective {
                            scan_tet_runs_excluding::<true>(
                                setup, &tet, rect, scan, kern, b, below, runs, exclude, frags,
                            )
                        } else {
                            scan_tet_runs_excluding::<false>(
                                setup, &tet, rect, scan, kern, b, below, runs, exclude, frags,
                            )
                        };
                        total += counts.fragments;
                        buf.live -= counts.terminated;
                    } else {
                        let cm = tf.mode();
                        total += if view.perspective {
                            scan_tet_direct_excluding::<true>(
                                setup, &tet, rect, scan, kern, below, cm, buf, thr, exclude, frags,
                            )
                        } else {
                            scan_tet_direct_excluding::<false>(
                                setup, &tet, rect, scan, kern, below, cm, buf, thr, exclude, frags,
                            )
                        };
                    }
                    let polygons = &layer_scratch.polygons;
                    total += for_live(buf, frags, thr, |buf, q, p| {
                        let frag = (frags.length[q], frags.f_in[q], frags.f_out[q]);
                        let alone = Some((band, kern));
                        finish_fragment(layers, &cell, setup, scan, buf, polygons, p, frag, alone);
                    });
                    return;
                }
            }
            total += draw_cell(
                layers,
                mesh,
                values,
                c as usize,
                rect,
                setup,
                scan,
                buf,
                layer_scratch,
            );
            return;
        }
        // The fast mode's tents, for cells whose values stay inside one band: across a
        // break the density or colour changes within the cell, which interpolation from
        // one ray cannot follow, so those cells are rendered exactly.
        let homogeneous = tf
            .band_index(lo)
            .is_some_and(|b| hi < tf.bands()[b].range[1]);
        if let (true, true, Some(tet)) = (options.fast, homogeneous, setup.small_tet()) {
            if let Some(t) = tent(setup, &tet, view) {
                match kernel {
                    Some((band, kern)) if accumulate => {
                        // Grey band, constant colour: the optical depth is interpolated and
                        // joins the pixels' depth runs.
                        let (len, f_in, f_out) = t.peak_ray;
                        let depth = kern.depth(len, f_in, f_out);
                        frags.count = 0;
                        let band = band as u32;
                        let runs = buf.runs_mut();
                        let counts =
                            scan_tent_depths(&t, depth, setup, rect, scan, band, runs, frags);
                        total += counts.fragments;
                        buf.live -= counts.terminated;
                        total += for_live(buf, frags, thr, |buf, q, p| {
                            buf.add_depth(p, band, frags.length[q] * depth, kernels, thr);
                            buf.end_fragment(p, thr);
                        });
                    }
                    _ => {
                        total += scan_tent(&t, tf, setup, rect, scan, buf, kernels, mode, thr);
                    }
                }
                return;
            }
        }
        if let (true, Some((band, kern)), Some(tet)) = (fused, kernel, setup.small_tet()) {
            // The fused kernel emits nothing below the band, and only the band's pieces.
            if alone {
                // The fused kernel; the pixels it leaves go through the general path below.
                frags.count = 0;
                let runs = buf.runs_mut();
                let band = band as u32;
                let below = below_end[band as usize];
                let counts = if view.perspective {
                    scan_tet_runs::<true>(
                        setup,
                        &tet,
                        rect,
                        scan,
                        kern,
                        band,
                        below,
                        runs,
                        LaneExclusion::NONE,
                        frags,
                    )
                } else {
                    scan_tet_runs::<false>(
                        setup,
                        &tet,
                        rect,
                        scan,
                        kern,
                        band,
                        below,
                        runs,
                        LaneExclusion::NONE,
                        frags,
                    )
                };
                total += counts.fragments;
                buf.live -= counts.terminated;
                total += for_live(buf, frags, thr, |buf, q, p| {
                    let (len, f_in, f_out) = (frags.length[q], frags.f_in[q], frags.f_out[q]);
                    accumulate_fragment(buf, tf, kernels, p, band, kern, len, f_in, f_out, thr);
                });
                return;
            }
        }
        if let (true, true, Some((band, kern)), Some(tet)) =
            (direct, alone, kernel, setup.small_tet())
        {
            frags.count = 0;
            let (below, cm) = (below_end[band], tf.mode());
            total += if view.perspective {
                let none = LaneExclusion::NONE;
                scan_tet_direct::<true>(
                    setup, &tet, rect, scan, kern, below, cm, buf, thr, none, frags,
                )
            } else {
                let none = LaneExclusion::NONE;
                scan_tet_direct::<false>(
                    setup, &tet, rect, scan, kern, below, cm, buf, thr, none, frags,
                )
            };
            total += for_live(buf, frags, thr, |buf, q, p| {
                let (len, f_in, f_out) = (frags.length[q], frags.f_in[q], frags.f_out[q]);
                // As add_all below would composite it.
                let seg = if kern.contains(f_in, f_out) {
                    let em1 = expm1_nonpositive(-kern.depth(len, f_in, f_out));
                    kern.segment(em1, tf.mode(), f_in, f_out)
                } else {
                    integrate_segment_with(tf, kernels, len, f_in, f_out)
                };
                buf.add(p, &seg, mode);
                buf.end_fragment(p, thr);
            });
            return;
        }
        scan_cell(
            setup,
            view,
            rect,
            scan,
            |p| thr <= 0.0 || buf.is_live_with_run(p, thr),
            frags,
        );
        let n = frags.count;
        total += n as u64;
        let (pix, len) = (&frags.pixel[..n], &frags.length[..n]);
        let (f_in, f_out) = (&frags.f_in[..n], &frags.f_out[..n]);
        match kernel {
            Some((band, kern)) if accumulate => {
                let depth = &mut scratch[..n];
                kern.depths(len, f_in, f_out, depth);
                for q in 0..n {
                    let p = pix[q] as usize;
                    if kern.contains(f_in[q], f_out[q]) {
                        buf.add_depth(p, band as u32, depth[q], kernels, thr);
                        buf.end_fragment(p, thr);
                    } else {
                        accumulate_fragment(
                            buf,
                            tf,
                            kernels,
                            p,
                            band as u32,
                            kern,
                            len[q],
                            f_in[q],
                            f_out[q],
                            thr,
                        );
                    }
                }
            }
            Some((_, kern)) => {
                let em1 = &mut scratch[..n];
                kern.expm1_depths(len, f_in, f_out, em1);
                let em1 = &*em1;
                buf.add_all(
                    pix,
                    |q| {
                        if kern.contains(f_in[q], f_out[q]) {
                            kern.segment(em1[q], tf.mode(), f_in[q], f_out[q])
                        } else {
                            integrate_segment_with(tf, kernels, len[q], f_in[q], f_out[q])
                        }
                    },
                    kernels,
                    mode,
                    thr,
                );
            }
            None => buf.add_all(
                pix,
                |q| integrate_segment_with(tf, kernels, len[q], f_in[q], f_out[q]),
                kernels,
                mode,
                thr,
            ),
        }
    };
    match mode {
        Compositing::FrontToBack => {
            for cell in cells {
                if thr > 0.0 && buf.live == 0 {
                    break;
                }
                one(buf, cell);
            }
        }
        Compositing::BackToFront => cells.iter().rev().for_each(|cell| one(buf, cell)),
    }
    buf.flush_all(kernels);
    let tw = scan.tw;
    for (k, (color, trans)) in out.iter_mut().enumerate() {
        color.copy_from_slice(&buf.color[k * tw..(k + 1) * tw]);
        trans.copy_from_slice(&buf.trans[k * tw..(k + 1) * tw]);
    }
    total
}

/// Tests: turns the exact mode's fused kernel off, so that its images can be compared with
/// the general path's (which must give the same bits).
#[cfg(test)]
pub(crate) static FUSED_OFF: std::sync::atomic::AtomicBool =
    std::sync::atomic::AtomicBool::new(false);

/// A cell filed into a tile: its id, screen bounds, and whether it has surface layers.
#[derive(Clone, Copy, Debug)]
struct BinnedCell {
    cell: u32,
    rect: PixelRect,
    layered: bool,
}

/// A worker's buffers, reused across its tiles.
struct TileScratch {
    scan: TileScan,
    buf: TileBuffer,
    frags: Fragments,
    depths: Vec<f64>,
    setup: CellSetup,
    layer_scratch: LayerScratch,
}

impl TileScratch {
    fn new(view: &View, npix: usize) -> Self {
        Self {
            scan: TileScan::new(
                view,
                PixelRect {
                    x0: 0,
                    y0: 0,
                    x1: 0,
                    y1: 0,
                },
            ),
            buf: TileBuffer::new(npix),
            frags: Fragments::new(npix),
            depths: vec![0.0; npix],
            setup: CellSetup::default(),
            layer_scratch: LayerScratch::default(),
        }
    }
}

/// Composites one fragment of a live pixel `p` front to back with depth runs: into the run
/// of `band` when it lies inside it, else split at band boundaries (grey-band pieces join
/// runs too, the others are integrated in full); then ends the fragment.
#[allow(clippy::too_many_arguments)]
#[inline]
fn accumulate_fragment(
    buf: &mut TileBuffer,
    tf: &TransferFunction,
    kernels: &[Option<BandKernel>],
    p: usize,
    band: u32,
    kern: &BandKernel,
    len: f64,
    f_in: f64,
    f_out: f64,
    thr: f64,
) {
    if kern.contains(f_in, f_out) {
        buf.add_depth(p, band, kern.depth(len, f_in, f_out), kernels, thr);
    } else {
        for_each_piece(tf, len, f_in, f_out, |b, l, fa, fb| {
            if let Some(k) = &kernels[b] {
                buf.add_depth(p, b as u32, k.depth(l, fa, fb), kernels, thr);
            } else {
                buf.flush(p, kernels);
                let seg = integrate_band(&tf.bands()[b], tf.density_scale(), tf.mode(), l, fa, fb);
                buf.add(p, &seg, Compositing::FrontToBack);
            }
        });
    }
    buf.end_fragment(p, thr);
}

/// Composites tent `t` ([`crate::fast`]) into the live pixels of `rect` it covers; returns the
/// number of fragments.
#[allow(clippy::too_many_arguments)]
fn scan_tent(
    t: &Tent,
    tf: &TransferFunction,
    setup: &CellSetup,
    rect: PixelRect,
    scan: &TileScan,
    buf: &mut TileBuffer,
    kernels: &[Option<BandKernel>],
    mode: Compositing,
    thr: f64,
) -> u64 {
    let tile = scan.rect;
    let peak = t.peak(tf, kernels);
    let mut n = 0;
    for j in rect.y0..rect.y1 {
        let Some((x0, x1)) = setup.row_span(rect, j) else {
            continue;
        };
        let jf = f64::from(j);
        let row = (j - tile.y0) as usize * scan.tw;
        for i in x0..x1 {
            let w = t.weight(f64::from(i), jf);
            let p = row + (i - tile.x0) as usize;
            if w > 0.0 && (thr <= 0.0 || buf.is_live_with_run(p, thr)) {
                buf.flush(p, kernels);
                buf.add(p, &Tent::piece(&peak, w), mode);
                buf.end_fragment(p, thr);
                n += 1;
            }
        }
    }
    n
}

/// Calls `visit(buf, q, pixel)` for each of the `frags` a fused kernel handed back whose pixel
/// is still live; returns how many.
#[inline]
fn for_live(
    buf: &mut TileBuffer,
    frags: &Fragments,
    thr: f64,
    mut visit: impl FnMut(&mut TileBuffer, usize, usize),
) -> u64 {
    let mut n = 0;
    for q in 0..frags.count {
        let p = frags.pixel[q] as usize;
        if thr > 0.0 && !buf.is_live_with_run(p, thr) {
            continue;
        }
        n += 1;
        visit(buf, q, p);
    }
    n
}
