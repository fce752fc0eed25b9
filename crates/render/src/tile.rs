//! One screen tile: its cells in visibility order, each sent down the cheapest path that
//! gives the exact answer (paper §4–§6).
//!
//! Per cell, in this order of preference:
//!
//! 1. **Layers** ([`crate::layers`]): the cell holds a contour value or a clip plane cuts it.
//!    A tetrahedron in one grey band still takes a fused kernel that hands back the lanes
//!    crossing a contour ([`crate::runs::LaneExclusion`]), or shades them itself
//!    ([`crate::crossings`]).
//! 2. **Tents** ([`crate::fast`]): the fast mode, for small cells inside one band.
//! 3. **One band** ([`crate::runs`]): a tetrahedron or a lattice box ([`crate::rays`]) seen
//!    from outside whose values meet one grey band: depth runs (constant colours) or direct
//!    compositing (the mixture option).
//! 4. **Two bands** ([`crate::twoband`]): the same across a break between two touching bands.
//! 5. **General**: scan conversion into fragments ([`crate::raster::scan_cell`]), each
//!    integrated and composited on its own.
//!
//! Pixels a fused kernel cannot take come back as fragments and go through the general
//! path's arithmetic, so every path gives the general path's bits (tested).

use crate::cells::{CellField, ConvexCells, TET_FACES};
use crate::composite::{Compositing, TileBuffer};
use crate::crossings::{scan_crossings, CrossingShade};
use crate::fast::{scan_tent_depths, tent, Tent};
use crate::integrate::{expm1_nonpositive, integrate_band, integrate_segment_with, BandKernel};
use crate::layers::{
    draw_cell, draw_tet, finish_fragment, split_order, LayerCell, LayerContext, LayerScratch,
};
use crate::output::TileRow;
use crate::raster::{scan_cell, CellSetup, Fragments, PixelRect, SetupError, TileScan, View};
use crate::rays::LaneCell;
use crate::runs::{
    scan_direct, scan_direct_excluding, scan_runs, scan_runs_excluding, LaneExclusion,
};
use crate::slicing::for_each_piece;
use crate::surfaces::Transparency;
use crate::transfer::{ColorMode, TransferFunction};
use crate::twoband::{scan_two_bands_direct, scan_two_bands_runs, TwoBands};
use crate::RenderOptions;
use tetcloud_geom::{simplex::tet_gradient, DVec3};

/// Tests: turns the fused kernels off, so that their images can be compared with the general
/// path's (which must give the same bits).
#[cfg(test)]
pub(crate) static FUSED_OFF: std::sync::atomic::AtomicBool =
    std::sync::atomic::AtomicBool::new(false);

/// What every tile of a frame shares.
pub(crate) struct FrameContext<'a, M: ConvexCells + ?Sized> {
    pub mesh: &'a M,
    pub values: &'a [f64],
    pub view: &'a View,
    pub tf: &'a TransferFunction,
    pub kernels: &'a [Option<BandKernel>],
    pub layers: &'a LayerContext<'a>,
    pub options: &'a RenderOptions,
    /// Where the next band below each band ends (−∞ if none): the fused kernels' cut at a
    /// band's lower end needs `f` below it to be in no band.
    pub below_end: Vec<f64>,
    /// Front to back with constant colours: depth runs.
    pub accumulate: bool,
    /// The depth-run fused kernels may be used.
    pub fused: bool,
    /// The direct fused kernels (front to back, the mixture option) may be used.
    pub direct: bool,
    pub mode: Compositing,
    pub thr: f64,
}

impl<'a, M: ConvexCells + ?Sized> FrameContext<'a, M> {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        mesh: &'a M,
        values: &'a [f64],
        view: &'a View,
        tf: &'a TransferFunction,
        kernels: &'a [Option<BandKernel>],
        layers: &'a LayerContext<'a>,
        options: &'a RenderOptions,
    ) -> Self {
        let mode = options.compositing;
        let accumulate = mode == Compositing::FrontToBack && tf.mode() == ColorMode::Constant;
        #[cfg(not(test))]
        let fused_allowed = true;
        #[cfg(test)]
        let fused_allowed = !FUSED_OFF.load(std::sync::atomic::Ordering::Relaxed);
        let below_end = tf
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
        Self {
            mesh,
            values,
            view,
            tf,
            kernels,
            layers,
            options,
            below_end,
            accumulate,
            fused: accumulate && fused_allowed,
            direct: fused_allowed && mode == Compositing::FrontToBack && !accumulate,
            mode,
            thr: match mode {
                Compositing::FrontToBack => options.termination,
                Compositing::BackToFront => 0.0,
            },
        }
    }
}

/// A cell filed into a tile: its id, screen bounds, and whether it has surface layers.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BinnedCell {
    pub cell: u32,
    pub rect: PixelRect,
    pub layered: bool,
}

/// A worker's buffers, reused across its tiles.
pub(crate) struct TileScratch {
    scan: TileScan,
    buf: TileBuffer,
    frags: Fragments,
    depths: Vec<f64>,
    setup: CellSetup,
    layer_scratch: LayerScratch,
}

impl TileScratch {
    pub fn new(view: &View, npix: usize) -> Self {
        let empty = PixelRect {
            x0: 0,
            y0: 0,
            x1: 0,
            y1: 0,
        };
        Self {
            scan: TileScan::new(view, empty),
            buf: TileBuffer::new(npix),
            frags: Fragments::new(npix),
            depths: vec![0.0; npix],
            setup: CellSetup::default(),
            layer_scratch: LayerScratch::default(),
        }
    }
}

/// One cell within one tile, prepared: its setup is in the scratch's `setup`.
struct Cell<'k> {
    id: usize,
    /// The part of the cell's bounds inside the tile.
    rect: PixelRect,
    /// The cell's whole screen bounds.
    bounds: PixelRect,
    lo: f64,
    hi: f64,
    /// The first band with a batch kernel that the cell's value range meets.
    kernel: Option<(usize, &'k BandKernel)>,
    /// Whether that band is the only one the values meet and they stay below its upper end:
    /// then the cell's pieces are all of that band (below it, nothing).
    alone: bool,
}

/// Renders one tile; returns its fragment count.
pub(crate) fn render_tile<M: ConvexCells + ?Sized>(
    ctx: &FrameContext<'_, M>,
    cells: &[BinnedCell],
    tile: PixelRect,
    scratch: &mut TileScratch,
    out: &mut [TileRow<'_>],
) -> u64 {
    scratch.scan.reset(ctx.view, tile);
    let npix = scratch.scan.num_pixels();
    scratch.buf.reset(npix);
    scratch.frags.reserve(npix);
    if scratch.depths.len() < npix {
        scratch.depths.resize(npix, 0.0);
    }
    if ctx.accumulate {
        if let Some(b) = ctx.kernels.iter().position(Option::is_some) {
            scratch.buf.start_runs(b as u32, ctx.thr);
        }
    }
    let mut total = 0u64;
    match ctx.mode {
        Compositing::FrontToBack => {
            for cell in cells {
                if ctx.thr > 0.0 && scratch.buf.live == 0 {
                    break;
                }
                total += draw(ctx, scratch, cell, tile);
            }
        }
        Compositing::BackToFront => {
            for cell in cells.iter().rev() {
                total += draw(ctx, scratch, cell, tile);
            }
        }
    }
    let buf = &mut scratch.buf;
    buf.flush_all(ctx.kernels);
    let tw = scratch.scan.tw;
    for (k, (color, trans)) in out.iter_mut().enumerate() {
        color.copy_from_slice(&buf.color[k * tw..(k + 1) * tw]);
        trans.copy_from_slice(&buf.trans[k * tw..(k + 1) * tw]);
    }
    total
}

/// Draws one cell of the tile down the first path that takes it (module docs).
fn draw<M: ConvexCells + ?Sized>(
    ctx: &FrameContext<'_, M>,
    s: &mut TileScratch,
    binned: &BinnedCell,
    tile: PixelRect,
) -> u64 {
    let Some(rect) = binned.rect.intersect(&tile) else {
        return 0;
    };
    let id = binned.cell as usize;
    if let Err(SetupError::TooManyFaces(_)) = s.setup.prepare(ctx.mesh, ctx.values, id, ctx.view) {
        return 0; // rejected by validate()
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &v in ctx.mesh.cell_vertices(id) {
        lo = lo.min(ctx.values[v as usize]);
        hi = hi.max(ctx.values[v as usize]);
    }
    let (tf, kernels) = (ctx.tf, ctx.kernels);
    let kernel = tf
        .bands()
        .iter()
        .zip(kernels)
        .position(|(b, k)| k.is_some() && b.range[0] <= hi && lo < b.range[1])
        .and_then(|k| Some((k, kernels[k].as_ref()?)));
    let alone = kernel.is_some_and(|(band, kern)| {
        hi < kern.range().1
            && tf
                .bands()
                .iter()
                .enumerate()
                .all(|(b, r)| b == band || !(r.range[0] <= hi && lo < r.range[1]))
    });
    let cell = Cell {
        id,
        rect,
        bounds: binned.rect,
        lo,
        hi,
        kernel,
        alone,
    };
    if binned.layered {
        return draw_layered(ctx, s, &cell);
    }
    if let Some(n) = draw_tent(ctx, s, &cell) {
        return n;
    }
    if let Some(n) = draw_one_band(ctx, s, &cell) {
        return n;
    }
    if let Some(n) = draw_two_bands(ctx, s, &cell) {
        return n;
    }
    draw_general(ctx, s, &cell)
}

/// A cell holding contours or cut by a clip plane. A tetrahedron seen from outside in one
/// grey band takes the fused kernels, which leave the lanes that cross a contour value (or
/// come close to one) to be finished, or redone exactly, with their layers; for one opaque or
/// translucent contour the crossings are shaded in lanes too. A box holding contours is split
/// into its five tetrahedra (in their own visibility order), each taking the same route.
/// Other cells go pixel by pixel.
fn draw_layered<M: ConvexCells + ?Sized>(
    ctx: &FrameContext<'_, M>,
    s: &mut TileScratch,
    cell: &Cell<'_>,
) -> u64 {
    let layers = ctx.layers;
    let verts = ctx.mesh.cell_vertices(cell.id);
    let fused = (ctx.fused || ctx.direct) && layers.surfaces.clips().is_empty();
    let alone = cell.kernel.filter(|_| fused && cell.alone);
    if let (Some(kernel), 4) = (alone, verts.len()) {
        if let CellField::Linear { gradient, .. } = ctx.mesh.cell_field(cell.id, ctx.values) {
            let ids = [verts[0], verts[1], verts[2], verts[3]];
            if let Some(n) = layered_tet(ctx, s, ids, gradient, cell.rect, kernel) {
                return n;
            }
        }
    }
    let split = alone
        .zip(ctx.mesh.split_tets(cell.id))
        .filter(|_| layers.surfaces.has_level_in(cell.lo, cell.hi));
    if let Some((kernel, tets)) = split {
        let points = ctx.mesh.points();
        let mut total = 0;
        for t in split_order(points, &tets, ctx.view) {
            let ids = tets[t];
            let p = ids.map(|v| points[v as usize]);
            let f = ids.map(|v| ctx.values[v as usize]);
            let gradient = tet_gradient(p, f).unwrap_or(DVec3::ZERO);
            let field = CellField::Linear {
                origin: p[0],
                value: f[0],
                gradient,
            };
            // As layers::draw_tet prepares it (no clip planes here).
            s.setup
                .prepare_cell(points, &ids, TET_FACES, field, ctx.view);
            total += match layered_tet(ctx, s, ids, gradient, cell.rect, kernel) {
                Some(n) => n,
                None => draw_tet(
                    layers,
                    points,
                    ctx.values,
                    ids,
                    cell.rect,
                    &mut s.setup,
                    &s.scan,
                    &mut s.buf,
                    &mut s.layer_scratch,
                ),
            };
        }
        return total;
    }
    let TileScratch {
        scan,
        buf,
        setup,
        layer_scratch,
        ..
    } = s;
    draw_cell(
        layers,
        ctx.mesh,
        ctx.values,
        cell.id,
        cell.rect,
        setup,
        scan,
        buf,
        layer_scratch,
    )
}

/// The fused route of [`draw_layered`] for the tetrahedron `ids` (with gradient `gradient`)
/// whose planes `s.setup` holds, in the one band `kernel`; `None` when it does not apply (some
/// vertex behind the eye, an edge-on face, more than four levels).
fn layered_tet<M: ConvexCells + ?Sized>(
    ctx: &FrameContext<'_, M>,
    s: &mut TileScratch,
    ids: [u32; 4],
    gradient: DVec3,
    rect: PixelRect,
    (band, kern): (usize, &BandKernel),
) -> Option<u64> {
    let layers = ctx.layers;
    let TileScratch {
        scan,
        buf,
        frags,
        setup,
        layer_scratch,
        ..
    } = s;
    let tet = setup.small_tet()?;
    let points = ctx.mesh.points();
    let lc = LayerCell::tet(
        layers,
        points,
        ctx.values,
        ids,
        gradient,
        &mut layer_scratch.polygons,
    );
    let exclude = LaneExclusion {
        levels: lc.levels(layers.surfaces),
        near: lc.near(),
    };
    if exclude.levels.len() > 4 {
        return None;
    }
    {
        frags.count = 0;
        let (view, thr) = (ctx.view, ctx.thr);
        let below = ctx.below_end[band];
        let single = match exclude.levels {
            [level] => layers
                .surfaces
                .contours()
                .iter()
                .find(|c| c.value == *level),
            _ => None,
        };
        let mut total = 0;
        match single.map(|c| (c, c.transparency)) {
            Some((contour, Transparency::Opacity(alpha))) if ctx.fused => {
                let shade = CrossingShade {
                    contour,
                    t: 1.0 - alpha,
                    near: lc.near(),
                    normals: lc.normals(),
                    gradient: lc.gradient(),
                    lights: layers.shader.lights(),
                };
                let (b, pixels) = (band as u32, buf.pixels_mut());
                let counts = if view.perspective {
                    scan_crossings::<true>(
                        setup, &tet, rect, scan, view, kern, b, below, &shade, thr, pixels, frags,
                    )
                } else {
                    scan_crossings::<false>(
                        setup, &tet, rect, scan, view, kern, b, below, &shade, thr, pixels, frags,
                    )
                };
                total += counts.fragments;
                buf.live -= counts.terminated;
            }
            _ if ctx.fused => {
                let (b, runs) = (band as u32, buf.runs_mut());
                let counts = if view.perspective {
                    scan_runs_excluding::<true>(
                        setup, &tet, rect, scan, kern, b, below, runs, exclude, frags,
                    )
                } else {
                    scan_runs_excluding::<false>(
                        setup, &tet, rect, scan, kern, b, below, runs, exclude, frags,
                    )
                };
                total += counts.fragments;
                buf.live -= counts.terminated;
            }
            _ => {
                let cm = ctx.tf.mode();
                total += if view.perspective {
                    scan_direct_excluding::<true>(
                        setup, &tet, rect, scan, kern, below, cm, buf, thr, exclude, frags,
                    )
                } else {
                    scan_direct_excluding::<false>(
                        setup, &tet, rect, scan, kern, below, cm, buf, thr, exclude, frags,
                    )
                };
            }
        }
        let polygons = &layer_scratch.polygons;
        total += for_live(buf, frags, thr, |buf, q, p| {
            let frag = (frags.length[q], frags.f_in[q], frags.f_out[q]);
            let alone = Some((band, kern));
            finish_fragment(layers, &lc, setup, scan, buf, polygons, p, frag, alone);
        });
        Some(total)
    }
}

/// The fast mode's tent, for a cell whose values stay inside one band and that is small on
/// screen: across a break the density or colour changes within the cell, which
/// interpolation from one ray cannot follow, and big cells would show the interpolation.
fn draw_tent<M: ConvexCells + ?Sized>(
    ctx: &FrameContext<'_, M>,
    s: &mut TileScratch,
    cell: &Cell<'_>,
) -> Option<u64> {
    let (tf, opts) = (ctx.tf, ctx.options);
    let homogeneous = tf
        .band_index(cell.lo)
        .is_some_and(|b| cell.hi < tf.bands()[b].range[1]);
    let (b, cap) = (cell.bounds, opts.fast_max_cell_pixels);
    let small = b.x1 - b.x0 <= cap && b.y1 - b.y0 <= cap;
    if !(opts.fast && homogeneous && small) {
        return None;
    }
    let TileScratch {
        scan,
        buf,
        frags,
        setup,
        ..
    } = s;
    let t = tent(setup, &setup.small_tet()?, ctx.view)?;
    let (kernels, thr) = (ctx.kernels, ctx.thr);
    match cell.kernel {
        Some((band, kern)) if ctx.accumulate => {
            // Grey band, constant colour: the optical depth is interpolated and joins the
            // pixels' depth runs.
            let (len, f_in, f_out) = t.peak_ray;
            let depth = kern.depth(len, f_in, f_out);
            frags.count = 0;
            let band = band as u32;
            let runs = buf.runs_mut();
            let counts = scan_tent_depths(&t, depth, setup, cell.rect, scan, band, runs, frags);
            buf.live -= counts.terminated;
            Some(
                counts.fragments
                    + for_live(buf, frags, thr, |buf, q, p| {
                        buf.add_depth(p, band, frags.length[q] * depth, kernels, thr);
                        buf.end_fragment(p, thr);
                    }),
            )
        }
        _ => Some(scan_tent(
            &t, tf, setup, cell.rect, scan, buf, kernels, ctx.mode, thr,
        )),
    }
}

/// A tetrahedron or a lattice box seen from outside whose values meet one grey band: the
/// fused kernels (depth runs, or the mixture option's direct compositing); the pixels they
/// leave go the general way.
fn draw_one_band<M: ConvexCells + ?Sized>(
    ctx: &FrameContext<'_, M>,
    s: &mut TileScratch,
    cell: &Cell<'_>,
) -> Option<u64> {
    let (band, kern) = cell.kernel.filter(|_| cell.alone)?;
    if !(ctx.fused || ctx.direct) {
        return None;
    }
    let TileScratch {
        scan,
        buf,
        frags,
        setup,
        ..
    } = s;
    let lanes = Lanes {
        setup,
        scan,
        rect: cell.rect,
    };
    if let Some(tet) = setup.small_tet() {
        return Some(one_band(ctx, &lanes, &tet, band, kern, buf, frags));
    }
    let cube = setup.small_box(ctx.view)?;
    Some(one_band(ctx, &lanes, &cube, band, kern, buf, frags))
}

/// What a lane kernel reads of the tile beside its cell.
struct Lanes<'s> {
    setup: &'s CellSetup,
    scan: &'s TileScan,
    rect: PixelRect,
}

/// [`draw_one_band`] for one kind of lane cell.
fn one_band<M: ConvexCells + ?Sized, C: LaneCell>(
    ctx: &FrameContext<'_, M>,
    lanes: &Lanes<'_>,
    cell: &C,
    band: usize,
    kern: &BandKernel,
    buf: &mut TileBuffer,
    frags: &mut Fragments,
) -> u64 {
    let Lanes { setup, scan, rect } = *lanes;
    let (view, thr, below) = (ctx.view, ctx.thr, ctx.below_end[band]);
    let (tf, kernels) = (ctx.tf, ctx.kernels);
    frags.count = 0;
    let none = LaneExclusion::NONE;
    if ctx.fused {
        let (b, runs) = (band as u32, buf.runs_mut());
        let counts = if view.perspective {
            scan_runs::<true, _>(setup, cell, rect, scan, kern, b, below, runs, none, frags)
        } else {
            scan_runs::<false, _>(setup, cell, rect, scan, kern, b, below, runs, none, frags)
        };
        buf.live -= counts.terminated;
        return counts.fragments
            + for_live(buf, frags, thr, |buf, q, p| {
                let (len, f_in, f_out) = (frags.length[q], frags.f_in[q], frags.f_out[q]);
                accumulate_fragment(buf, tf, kernels, p, b, kern, len, f_in, f_out, thr);
            });
    }
    let cm = tf.mode();
    let n = if view.perspective {
        scan_direct::<true, _>(
            setup, cell, rect, scan, kern, below, cm, buf, thr, none, frags,
        )
    } else {
        scan_direct::<false, _>(
            setup, cell, rect, scan, kern, below, cm, buf, thr, none, frags,
        )
    };
    n + finish_direct(ctx, buf, frags, kern)
}

/// The pixels a direct kernel left, composited as the general path would (`add_all` with
/// the cell's first band's kernel).
fn finish_direct<M: ConvexCells + ?Sized>(
    ctx: &FrameContext<'_, M>,
    buf: &mut TileBuffer,
    frags: &Fragments,
    kern: &BandKernel,
) -> u64 {
    let (tf, kernels, thr, mode) = (ctx.tf, ctx.kernels, ctx.thr, ctx.mode);
    for_live(buf, frags, thr, |buf, q, p| {
        let (len, f_in, f_out) = (frags.length[q], frags.f_in[q], frags.f_out[q]);
        let seg = if kern.contains(f_in, f_out) {
            let em1 = expm1_nonpositive(-kern.depth(len, f_in, f_out));
            kern.segment(em1, tf.mode(), f_in, f_out)
        } else {
            integrate_segment_with(tf, kernels, len, f_in, f_out)
        };
        buf.add(p, &seg, mode);
        buf.end_fragment(p, thr);
    })
}

/// A tetrahedron or a lattice box seen from outside across the break between two touching
/// grey bands: the two-band kernels; the pixels they leave go the general way.
fn draw_two_bands<M: ConvexCells + ?Sized>(
    ctx: &FrameContext<'_, M>,
    s: &mut TileScratch,
    cell: &Cell<'_>,
) -> Option<u64> {
    if !(ctx.fused || ctx.direct) {
        return None;
    }
    let (k, lower, upper) = two_bands(ctx.tf, ctx.kernels, cell.lo, cell.hi)?;
    let TileScratch {
        scan,
        buf,
        frags,
        setup,
        ..
    } = s;
    let two = TwoBands {
        lower,
        upper,
        index: k as u32,
    };
    let lanes = Lanes {
        setup,
        scan,
        rect: cell.rect,
    };
    if let Some(tet) = setup.small_tet() {
        return Some(two_band(ctx, &lanes, &tet, &two, buf, frags));
    }
    let cube = setup.small_box(ctx.view)?;
    Some(two_band(ctx, &lanes, &cube, &two, buf, frags))
}

/// [`draw_two_bands`] for one kind of lane cell.
fn two_band<M: ConvexCells + ?Sized, C: LaneCell>(
    ctx: &FrameContext<'_, M>,
    lanes: &Lanes<'_>,
    cell: &C,
    two: &TwoBands<'_>,
    buf: &mut TileBuffer,
    frags: &mut Fragments,
) -> u64 {
    let Lanes { setup, scan, rect } = *lanes;
    let (view, thr) = (ctx.view, ctx.thr);
    let (tf, kernels) = (ctx.tf, ctx.kernels);
    frags.count = 0;
    if ctx.fused {
        let pixels = buf.pixels_mut();
        let counts = if view.perspective {
            scan_two_bands_runs::<true, _>(setup, cell, rect, scan, two, thr, pixels, frags)
        } else {
            scan_two_bands_runs::<false, _>(setup, cell, rect, scan, two, thr, pixels, frags)
        };
        buf.live -= counts.terminated;
        let (b, lower) = (two.index, two.lower);
        return counts.fragments
            + for_live(buf, frags, thr, |buf, q, p| {
                let (len, f_in, f_out) = (frags.length[q], frags.f_in[q], frags.f_out[q]);
                accumulate_fragment(buf, tf, kernels, p, b, lower, len, f_in, f_out, thr);
            });
    }
    let cm = tf.mode();
    let n = if view.perspective {
        scan_two_bands_direct::<true, _>(setup, cell, rect, scan, two, cm, buf, thr, frags)
    } else {
        scan_two_bands_direct::<false, _>(setup, cell, rect, scan, two, cm, buf, thr, frags)
    };
    n + finish_direct(ctx, buf, frags, two.lower)
}

/// The general path: the cell's fragments (any convex cell, any field), each integrated —
/// in a batch where they lie in the cell's first grey band — and composited.
fn draw_general<M: ConvexCells + ?Sized>(
    ctx: &FrameContext<'_, M>,
    s: &mut TileScratch,
    cell: &Cell<'_>,
) -> u64 {
    let TileScratch {
        scan,
        buf,
        frags,
        depths,
        setup,
        ..
    } = s;
    let (tf, kernels, thr, mode) = (ctx.tf, ctx.kernels, ctx.thr, ctx.mode);
    scan_cell(
        setup,
        ctx.view,
        cell.rect,
        scan,
        |p| thr <= 0.0 || buf.is_live_with_run(p, thr),
        frags,
    );
    let n = frags.count;
    let (pix, len) = (&frags.pixel[..n], &frags.length[..n]);
    let (f_in, f_out) = (&frags.f_in[..n], &frags.f_out[..n]);
    match cell.kernel {
        Some((band, kern)) if ctx.accumulate => {
            let depth = &mut depths[..n];
            kern.depths(len, f_in, f_out, depth);
            for q in 0..n {
                let p = pix[q] as usize;
                if kern.contains(f_in[q], f_out[q]) {
                    buf.add_depth(p, band as u32, depth[q], kernels, thr);
                    buf.end_fragment(p, thr);
                } else {
                    let (l, a, b) = (len[q], f_in[q], f_out[q]);
                    accumulate_fragment(buf, tf, kernels, p, band as u32, kern, l, a, b, thr);
                }
            }
        }
        Some((_, kern)) => {
            let em1 = &mut depths[..n];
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
    n as u64
}

/// The two contiguous grey bands `k` and `k + 1` that a cell with values in `[lo, hi]`
/// meets, when it meets exactly those (from inside the lower one's range to below the upper
/// one's end) and both have batch kernels.
fn two_bands<'k>(
    tf: &TransferFunction,
    kernels: &'k [Option<BandKernel>],
    lo: f64,
    hi: f64,
) -> Option<(usize, &'k BandKernel, &'k BandKernel)> {
    let k = tf.band_index(lo)?;
    let (a, b) = (tf.bands().get(k)?, tf.bands().get(k + 1)?);
    let contiguous = a.range[1] == b.range[0];
    (contiguous && hi >= b.range[0] && hi < b.range[1])
        .then(|| Some((k, kernels[k].as_ref()?, kernels[k + 1].as_ref()?)))
        .flatten()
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
