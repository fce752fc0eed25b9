//! The fused kernel of the common case: a tetrahedron or a lattice box (the renderer's `rays`)
//! seen from outside whose value range meets one grey band only (and stays below its upper
//! end), composited front to back with constant colours.
//!
//! Such a cell only adds optical depth to the pixels' pending runs ([`crate::composite`]), so
//! scan conversion, integration and compositing fuse into one pass over each row, in groups of
//! four adjacent pixels with masks instead of branches: the entry and exit planes, the
//! reciprocals, the length and `f` at both ends, the band's depth, the liveness test and the
//! add all run lane-parallel on contiguous pixels, with no compaction and no scatter, so the
//! compiler turns each group into a few vector instructions (256-bit AVX in the default
//! x86-64-v3 build). Every lane's arithmetic is exactly that of [`crate::raster`]'s per-pixel
//! path and of the band kernel's depth, in the same order, so the image is bitwise the one the
//! general path gives.
//!
//! A group goes to the general path instead (handed back to the caller as fragments) when one of
//! its covered pixels has no pending run of this band (another band's must be flushed first)
//! or when `f` leaves the band at its upper end. Below the band nothing is emitted (the caller
//! makes sure no other band meets the cell's value range), so a piece crossing the band's
//! lower boundary is cut there exactly as [`crate::slicing::for_each_piece`] cuts it.

use crate::composite::{RunsMut, TileBuffer};
use crate::integrate::BandKernel;
use crate::integrate::{expm1_nonpositive_lanes, Segment};
use crate::transfer::ColorMode;
use wide::f64x4 as V;

use crate::raster::{
    ceil_i64, floor_i64, Affine, CellSetup, Fragments, PixelRect, SmallTet, TileScan,
};
use crate::rays::{LaneCell, RowSpans};

/// Pixels per group.
pub(crate) const LANES: usize = 4;

/// What [`scan_runs`] did.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct RunCounts {
    /// Live covered pixels whose runs took the cell's depth.
    pub fragments: u64,
    /// Of those, the pixels that the cell terminated.
    pub terminated: usize,
}

/// One group of [`LANES`] pixels of a cell: the tile-local index of its first pixel,
/// which lanes the cell covers (a mask, and as bits), and per lane the world length inside
/// the cell and `f` at its entry and exit.
#[derive(Clone, Copy)]
pub(crate) struct LaneGroup {
    pub base: usize,
    pub covered: V,
    pub covered_bits: u32,
    pub len: V,
    pub f_in: V,
    pub f_out: V,
    /// The lanes' pixel columns and their row.
    pub x: V,
    pub jf: f64,
}

/// Calls `visit` for every group of `rect`'s rows that `cell` (a tetrahedron or a box, of
/// `setup`) covers at least partly. Every lane's arithmetic is that of [`crate::raster`]'s per-pixel
/// path, in the same order.
#[inline(always)]
pub(crate) fn for_lane_groups<const PERSPECTIVE: bool, C: LaneCell>(
    setup: &CellSetup,
    cell: &C,
    rect: PixelRect,
    scan: &TileScan,
    mut visit: impl FnMut(&LaneGroup),
) {
    let tile = scan.rect;
    let tw = scan.tw;
    let (front_pad, back_pad) = if PERSPECTIVE {
        (f64::INFINITY, 0.0)
    } else {
        (0.0, f64::INFINITY)
    };
    let lane = V::new([0.0, 1.0, 2.0, 3.0]);
    let hull = C::Hull::new(setup);
    for j in rect.y0..rect.y1 {
        let span = match &hull {
            Some(h) => h.row_span(rect, j),
            None => setup.row_span(rect, j),
        };
        let Some((x0, x1)) = span else {
            continue;
        };
        let jf = f64::from(j);
        // Planes padded with the identities of min / max, as in raster::row_small.
        let padded = |planes: &[Affine], pad: f64| {
            let mut row = [V::splat(pad); 3];
            let mut di = [V::ZERO; 3];
            for (q, a) in planes.iter().enumerate() {
                row[q] = V::splat(a.row(jf));
                di[q] = V::splat(a.di);
            }
            (row, di)
        };
        let (front, back) = cell.planes();
        let (fr, fd) = padded(front, front_pad);
        let (br, bd) = padded(back, back_pad);
        let field_row = cell.row::<PERSPECTIVE>(jf);
        let (x0f, x1f) = (V::splat(f64::from(x0)), V::splat(f64::from(x1)));
        let row_start = (j - tile.y0) as usize * tw;
        // Groups aligned to the tile's columns.
        let mut gx = tile.x0 + ((x0 - tile.x0) & !(LANES as u32 - 1));
        while gx < x1 {
            let base = row_start + (gx - tile.x0) as usize;
            let x = V::splat(f64::from(gx)) + lane;
            gx += LANES as u32;
            let inside = x.simd_ge(x0f) & x.simd_lt(x1f);
            let (covered, len, t_in, t_out) = if PERSPECTIVE {
                let k = V::new(lanes(&scan.k, base));
                let w_in = V::splat(f64::INFINITY)
                    .fast_min(fr[0] + fd[0] * x)
                    .fast_min(fr[1] + fd[1] * x)
                    .fast_min(fr[2] + fd[2] * x);
                let w_out = V::ZERO
                    .fast_max(br[0] + bd[0] * x)
                    .fast_max(br[1] + bd[1] * x)
                    .fast_max(br[2] + bd[2] * x);
                let covered = inside & w_in.simd_gt(w_out) & w_out.simd_gt(V::ZERO);
                let (t_in, t_out) = (V::ONE / w_in, V::ONE / w_out);
                (covered, k * (t_out - t_in), t_in, t_out)
            } else {
                let t_in = V::ZERO
                    .fast_max(fr[0] + fd[0] * x)
                    .fast_max(fr[1] + fd[1] * x)
                    .fast_max(fr[2] + fd[2] * x);
                let t_out = V::splat(f64::INFINITY)
                    .fast_min(br[0] + bd[0] * x)
                    .fast_min(br[1] + bd[1] * x)
                    .fast_min(br[2] + bd[2] * x);
                let covered = inside & t_in.simd_lt(t_out) & t_out.simd_lt(V::splat(f64::INFINITY));
                (covered, t_out - t_in, t_in, t_out)
            };
            let covered_bits = covered.to_bitmask();
            if covered_bits != 0 {
                let (f_in, f_out) = cell.ends::<PERSPECTIVE>(&field_row, x, t_in, t_out);
                visit(&LaneGroup {
                    base,
                    covered,
                    covered_bits,
                    len,
                    f_in,
                    f_out,
                    x,
                    jf,
                });
            }
        }
    }
}

/// How each lane's piece relates to the band `[lo, hi)`, as
/// [`crate::slicing::for_each_piece`] would cut it: the whole piece inside the band, a piece
/// crossing `lo` (rising or falling `f`), or nothing (below). Below `lo`, `f` must stay in
/// no band: at or above `below_end`, where the next band down ends (−∞ if none); `handled`
/// fails where it does not, or where `f` reaches `hi`. `tb` is the cut's ray parameter, bit
/// for bit for_each_piece's (only meaningful in `cut` lanes).
#[derive(Clone, Copy)]
pub(crate) struct BandCut {
    pub inside: V,
    pub cut: V,
    pub rising: V,
    pub falling: V,
    pub handled: V,
    pub tb: V,
}

impl BandCut {
    #[inline(always)]
    pub fn new(g: &LaneGroup, lo: V, hi: V, below_end: V) -> Self {
        let (f_lo, f_hi) = (g.f_in.fast_min(g.f_out), g.f_in.fast_max(g.f_out));
        let inside = f_lo.simd_ge(lo) & f_hi.simd_lt(hi);
        let gap = f_lo.simd_ge(below_end);
        let cut = f_lo.simd_lt(lo) & lo.simd_lt(f_hi) & f_hi.simd_lt(hi) & gap;
        let mut tb = V::ZERO;
        if (g.covered & cut).any() {
            let inv = V::ONE / (g.f_out - g.f_in);
            tb = ((lo - g.f_in) * inv).fast_max(V::ZERO).fast_min(V::ONE);
        }
        Self {
            inside,
            cut,
            rising: cut & g.f_in.simd_lt(g.f_out),
            falling: cut & g.f_in.simd_gt(g.f_out),
            handled: inside | cut | (f_hi.simd_le(lo) & gap),
            tb,
        }
    }
}

/// Appends the covered lanes of `g` to `rest` for the general path.
#[inline(always)]
pub(crate) fn hand_back(g: &LaneGroup, rest: &mut Fragments, n_rest: &mut usize) {
    hand_back_lanes(g, g.covered_bits, rest, n_rest);
}

/// Appends the lanes of `g` set in `bits` to `rest` for the general path.
#[inline(always)]
pub(crate) fn hand_back_lanes(g: &LaneGroup, bits: u32, rest: &mut Fragments, n_rest: &mut usize) {
    let (len, f_in, f_out) = (g.len.to_array(), g.f_in.to_array(), g.f_out.to_array());
    for l in 0..LANES {
        if bits & (1 << l) != 0 {
            rest.pixel[*n_rest] = (g.base + l) as u32;
            rest.length[*n_rest] = len[l];
            rest.f_in[*n_rest] = f_in[l];
            rest.f_out[*n_rest] = f_out[l];
            *n_rest += 1;
        }
    }
}

/// Lanes a fused kernel must leave to its caller, on top of those it cannot do itself: for a
/// cell holding contour surfaces, the lanes whose ray crosses a contour value or comes close
/// enough to one that only the exact face values can tell ([`crate::layers`]). `NONE` for
/// cells without surfaces.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LaneExclusion<'a> {
    /// The contour values the cell's values straddle.
    pub levels: &'a [f64],
    /// Lanes whose `f` at either end is within this of a level are excluded.
    pub near: f64,
}

impl LaneExclusion<'_> {
    /// Excludes nothing.
    pub const NONE: LaneExclusion<'static> = LaneExclusion {
        levels: &[],
        near: 0.0,
    };

    /// The excluded covered lanes of `g`, as a mask and as bits.
    #[inline(always)]
    fn lanes(&self, g: &LaneGroup) -> (V, u32) {
        let mut ex = V::ZERO.simd_ne(V::ZERO);
        if self.levels.is_empty() {
            return (ex, 0);
        }
        let near = V::splat(self.near);
        for &c in self.levels {
            let c = V::splat(c);
            let cross = g.f_in.simd_lt(c) ^ g.f_out.simd_lt(c);
            let close = (g.f_in - c).abs().simd_le(near) | (g.f_out - c).abs().simd_le(near);
            ex |= cross | close;
        }
        ex &= g.covered;
        (ex, ex.to_bitmask())
    }
}

/// Adds the optical depth of the tetrahedron or box `tet` (in band `band`, whose kernel is `kern`) to
/// the pending runs of the live pixels of `rect` it covers; pixels that need the general path
/// are appended to `rest` (whose `count` the caller resets), liveness not yet tested.
///
/// `tet` is `setup`'s [`CellSetup::small_tet`]; `below_end` is where the next band below
/// `band` ends (see `BandCut`).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn scan_runs<const PERSPECTIVE: bool, C: LaneCell>(
    setup: &CellSetup,
    tet: &C,
    rect: PixelRect,
    scan: &TileScan,
    kern: &BandKernel,
    band: u32,
    below_end: f64,
    runs: RunsMut<'_>,
    exclude: LaneExclusion<'_>,
    rest: &mut Fragments,
) -> RunCounts {
    let RunsMut {
        band: run_band,
        depth: run_depth,
        limit: run_limit,
    } = runs;
    let mut counts = RunCounts::default();
    let mut n_rest = rest.count;
    let (band_lo, band_hi) = kern.range();
    let depth_of = DepthKernel::new(kern);
    let (v_band_lo, v_band_hi) = (V::splat(band_lo), V::splat(band_hi));
    let below_end = V::splat(below_end);
    for_lane_groups::<PERSPECTIVE, _>(setup, tet, rect, scan, |g| {
        let c = BandCut::new(g, v_band_lo, v_band_hi, below_end);
        let same_band = same_band(&run_band[g.base..g.base + LANES], band);
        let (ex_mask, ex) = exclude.lanes(g);
        if g.covered_bits & !ex & !(c.handled.to_bitmask() & same_band) != 0 {
            hand_back(g, rest, &mut n_rest);
            return;
        }
        let mut covered = g.covered;
        if ex != 0 {
            hand_back_lanes(g, ex, rest, &mut n_rest);
            covered &= !ex_mask;
        }
        let mut d = depth_of.depth(g.len, g.f_in, g.f_out);
        if (g.covered & c.cut).any() {
            // for_each_piece's cut at `band_lo`: the piece above it runs from parameter `tb`
            // to 1 (rising `f`) or from 0 to `tb` (falling).
            let d_rising = depth_of.depth(g.len * (V::ONE - c.tb), v_band_lo, g.f_out);
            let d_falling = depth_of.depth(g.len * c.tb, g.f_in, v_band_lo);
            d = c.rising.select(d_rising, c.falling.select(d_falling, d));
        }
        add_to_runs(
            run_depth,
            run_limit,
            g.base,
            covered,
            c.inside | c.cut,
            d,
            &mut counts,
        );
    });
    rest.count = n_rest;
    counts
}

/// [`scan_runs`] for a cell holding contours, compiled on its own: inlined into the tile
/// loop beside the cloud's own instances it was not optimized as well (the per-group closure
/// stayed a call), which cost a third more instructions per group.
#[allow(clippy::too_many_arguments)]
#[inline(never)]
pub(crate) fn scan_runs_excluding<const PERSPECTIVE: bool>(
    setup: &CellSetup,
    tet: &SmallTet<'_>,
    rect: PixelRect,
    scan: &TileScan,
    kern: &BandKernel,
    band: u32,
    below_end: f64,
    runs: RunsMut<'_>,
    exclude: LaneExclusion<'_>,
    rest: &mut Fragments,
) -> RunCounts {
    scan_runs::<PERSPECTIVE, _>(
        setup, tet, rect, scan, kern, band, below_end, runs, exclude, rest,
    )
}

/// [`scan_direct`] for a cell holding contours, compiled on its own (see
/// [`scan_runs_excluding`]).
#[allow(clippy::too_many_arguments)]
#[inline(never)]
pub(crate) fn scan_direct_excluding<const PERSPECTIVE: bool>(
    setup: &CellSetup,
    tet: &SmallTet<'_>,
    rect: PixelRect,
    scan: &TileScan,
    kern: &BandKernel,
    below_end: f64,
    mode: ColorMode,
    buf: &mut TileBuffer,
    thr: f64,
    exclude: LaneExclusion<'_>,
    rest: &mut Fragments,
) -> u64 {
    scan_direct::<PERSPECTIVE, _>(
        setup, tet, rect, scan, kern, below_end, mode, buf, thr, exclude, rest,
    )
}

/// Composites the tetrahedron or box `tet` (whose values meet the grey band of `kern` only, and stay
/// below its upper end) front to back into the live pixels of `rect` it covers, each pixel's
/// piece integrated on its own: the mixture option's path (no depth runs), bitwise the
/// general path's — the kernel's formulas for pieces inside the band, `integrate_band`'s for
/// pieces cut at its lower end. Pixels that need the general path are appended to `rest`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn scan_direct<const PERSPECTIVE: bool, C: LaneCell>(
    setup: &CellSetup,
    tet: &C,
    rect: PixelRect,
    scan: &TileScan,
    kern: &BandKernel,
    below_end: f64,
    mode: ColorMode,
    buf: &mut TileBuffer,
    thr: f64,
    exclude: LaneExclusion<'_>,
    rest: &mut Fragments,
) -> u64 {
    let below_end = V::splat(below_end);
    let mut n_rest = rest.count;
    let mut fragments = 0u64;
    let band = kern.band();
    let (band_lo, band_hi) = kern.range();
    let depth_of = DepthKernel::new(kern);
    let (v_band_lo, v_band_hi) = (V::splat(band_lo), V::splat(band_hi));
    let sigma = V::splat(kern.sigma());
    let inv_sigma = V::splat(kern.inv_sigma());
    let scale = V::splat(kern.density_scale());
    let half = V::splat(0.5);
    // Band::density_at and Band::color_at on lanes.
    let (r0, r1) = (V::splat(band.range[0]), V::splat(band.range[1]));
    let (d0, d1) = (V::splat(band.density[0]), V::splat(band.density[1]));
    let density_at = |f: V| d0 + (d1 - d0) * ((f - r0) / (r1 - r0));
    let colour_at = |f: V| -> [V; 3] {
        let c = band.color;
        match (mode, band.color_hi) {
            (ColorMode::Mixture, Some(hi)) => {
                let x = ((f - r0) / (r1 - r0)).fast_max(V::ZERO).fast_min(V::ONE);
                std::array::from_fn(|ch| V::splat(c[ch]) + V::splat(hi[ch] - c[ch]) * x)
            }
            _ => c.map(V::splat),
        }
    };
    for_lane_groups::<PERSPECTIVE, _>(setup, tet, rect, scan, |g| {
        let c = BandCut::new(g, v_band_lo, v_band_hi, below_end);
        let (_, ex) = exclude.lanes(g);
        if g.covered_bits & !ex & !c.handled.to_bitmask() != 0 {
            hand_back(g, rest, &mut n_rest);
            return;
        }
        if ex != 0 {
            hand_back_lanes(g, ex, rest, &mut n_rest);
        }
        let todo = g.covered_bits & !ex;
        // Inside the band: BandKernel::expm1_depths and BandKernel::segment.
        let em1_in = expm1_nonpositive_lanes(-depth_of.depth(g.len, g.f_in, g.f_out));
        let mut em1 = em1_in;
        let mut k = -em1_in * inv_sigma;
        let mut colour = colour_at(half * (g.f_in + g.f_out));
        if (g.covered & c.cut).any() {
            // Cut at the band's lower end: integrate_band on the piece above it.
            let (l, fa, fb) = (
                c.rising.select(g.len * (V::ONE - c.tb), g.len * c.tb),
                c.rising.select(v_band_lo, g.f_in),
                c.rising.select(g.f_out, v_band_lo),
            );
            let rho_mean = half * (density_at(fa) + density_at(fb));
            let depth = scale * l * rho_mean.fast_max(V::ZERO);
            let valid = depth.simd_gt(V::ZERO);
            let em1_cut = valid.select(expm1_nonpositive_lanes(-(sigma * depth)), V::ZERO);
            let k_cut = -em1_cut / sigma;
            let colour_cut = colour_at(half * (fa + fb));
            em1 = c.cut.select(em1_cut, em1);
            k = c.cut.select(k_cut, k);
            for ch in 0..3 {
                colour[ch] = c.cut.select(colour_cut[ch], colour[ch]);
            }
        }
        // Below the band: nothing.
        let some = c.inside | c.cut;
        let (em1, k) = (some.select(em1, V::ZERO), some.select(k, V::ZERO));
        let (em1, k) = (em1.to_array(), k.to_array());
        let colour = colour.map(|v| v.to_array());
        for l in 0..LANES {
            if todo & (1 << l) == 0 {
                continue;
            }
            let p = g.base + l;
            if thr > 0.0 && !buf.is_live(p, thr) {
                continue;
            }
            fragments += 1;
            let emitted = [
                colour[0][l] * k[l],
                colour[1][l] * k[l],
                colour[2][l] * k[l],
            ];
            let seg = Segment {
                emitted,
                transmittance: [1.0 + em1[l]; 3],
            };
            buf.add(p, &seg, crate::composite::Compositing::FrontToBack);
            buf.end_fragment(p, thr);
        }
    });
    rest.count = n_rest;
    fragments
}

/// Set bits of a lane mask (baseline x86-64 has no `popcnt`; its software fallback cost more
/// than the rest of a group's bookkeeping).
pub(crate) const ONES: [u8; 1 << LANES] = [0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4];

/// Bit `l` set where `bands[l] == band` (`bands` holds [`LANES`] entries).
#[inline(always)]
pub(crate) fn same_band(bands: &[u32], band: u32) -> u32 {
    let mut b = [0u32; LANES];
    b.copy_from_slice(bands);
    wide::u32x4::new(b)
        .simd_eq(wide::u32x4::splat(band))
        .to_bitmask()
}

/// Adds depth lanes `d` to the runs at `base..base + LANES` where `add` holds, for the
/// covered pixels that are still live, and counts them and those it terminates.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn add_to_runs(
    run_depth: &mut [f64],
    run_limit: &[f64],
    base: usize,
    covered: V,
    add: V,
    d: V,
    counts: &mut RunCounts,
) {
    let old = V::new(lanes(run_depth, base));
    let limit = V::new(lanes(run_limit, base));
    let take = covered & old.simd_le(limit);
    let new = old + (take & add).select(d, V::ZERO);
    run_depth[base..base + LANES].copy_from_slice(&new.to_array());
    let took = take.to_bitmask();
    let ended = took & !new.simd_le(limit).to_bitmask();
    counts.fragments += u64::from(ONES[took as usize]);
    counts.terminated += usize::from(ONES[ended as usize]);
}

/// `LANES` values of `v` from `base`.
#[inline(always)]
pub(crate) fn lanes(v: &[f64], base: usize) -> [f64; LANES] {
    let mut out = [0.0; LANES];
    out.copy_from_slice(&v[base..base + LANES]);
    out
}

/// [`BandKernel::depth`] on lanes, with the same operations in the same order.
#[derive(Clone, Copy)]
pub(crate) struct DepthKernel {
    density_lo: V,
    density_step: V,
    range_lo: V,
    inv_width: V,
    depth_scale: V,
}

impl DepthKernel {
    pub fn new(kern: &BandKernel) -> Self {
        let c = kern.depth_constants();
        Self {
            density_lo: V::splat(c.density_lo),
            density_step: V::splat(c.density_step),
            range_lo: V::splat(c.range_lo),
            inv_width: V::splat(c.inv_width),
            depth_scale: V::splat(c.depth_scale),
        }
    }

    #[inline(always)]
    pub fn depth(&self, length: V, f_a: V, f_b: V) -> V {
        let rho_mean = self.density_lo
            + self.density_step * ((V::splat(0.5) * (f_a + f_b) - self.range_lo) * self.inv_width);
        // `max(0)` maps NaN to 0, as f64::max does.
        let depth = self.depth_scale * length * rho_mean.fast_max(V::ZERO);
        depth.simd_gt(V::ZERO).select(depth, V::ZERO)
    }
}

/// [`CellSetup::row_span`] lane-parallel for a cell's projected vertices (`VG` groups of
/// lanes) and vertex pairs (`PG` groups): the same candidates, the same minimum and maximum,
/// the same columns.
pub(crate) struct LaneHull<const VG: usize, const PG: usize> {
    /// Vertices, padded with NaN, which is never on a row.
    vx: [V; VG],
    vy: [V; VG],
    /// Pairs, padded with NaN rows, which never cross a row.
    ya: [V; PG],
    yb: [V; PG],
    xa: [V; PG],
    slope: [V; PG],
}

/// A tetrahedron's four vertices and six pairs.
pub(crate) type TetHull = LaneHull<1, 2>;

/// A box's eight vertices and twelve edges.
pub(crate) type BoxHull = LaneHull<2, 3>;

impl<const VG: usize, const PG: usize> LaneHull<VG, PG> {
    /// `None` unless the cell has projected vertices (some vertex behind the eye leaves
    /// none) and they and its pairs fit.
    pub fn new(setup: &CellSetup) -> Option<Self> {
        let (proj, pairs) = setup.hull();
        if proj.is_empty() || proj.len() > VG * LANES || pairs.len() > PG * LANES {
            return None;
        }
        let vertex = |g: usize, c: usize| {
            V::new(std::array::from_fn(|l| {
                proj.get(LANES * g + l).map_or(f64::NAN, |p| p[c])
            }))
        };
        let pair = |g: usize, c: usize| {
            V::new(std::array::from_fn(|l| {
                pairs.get(LANES * g + l).map_or(f64::NAN, |p| p[c])
            }))
        };
        Some(Self {
            vx: std::array::from_fn(|g| vertex(g, 0)),
            vy: std::array::from_fn(|g| vertex(g, 1)),
            ya: std::array::from_fn(|g| pair(g, 0)),
            yb: std::array::from_fn(|g| pair(g, 1)),
            xa: std::array::from_fn(|g| pair(g, 2)),
            slope: std::array::from_fn(|g| pair(g, 3)),
        })
    }

    #[inline(always)]
    pub fn row_span(&self, rect: PixelRect, j: u32) -> Option<(u32, u32)> {
        let y = V::splat(f64::from(j) + 0.5);
        let (inf, neg_inf) = (V::splat(f64::INFINITY), V::splat(f64::NEG_INFINITY));
        let (mut lo, mut hi) = (inf, neg_inf);
        for g in 0..VG {
            let on = self.vy[g].simd_eq(y);
            lo = lo.fast_min(on.select(self.vx[g], inf));
            hi = hi.fast_max(on.select(self.vx[g], neg_inf));
        }
        for g in 0..PG {
            let crosses = ((self.ya[g] - y) * (self.yb[g] - y)).simd_lt(V::ZERO);
            let x = self.xa[g] + (y - self.ya[g]) * self.slope[g];
            lo = lo.fast_min(crosses.select(x, inf));
            hi = hi.fast_max(crosses.select(x, neg_inf));
        }
        let lo = lo.to_array().into_iter().fold(f64::INFINITY, f64::min);
        let hi = hi.to_array().into_iter().fold(f64::NEG_INFINITY, f64::max);
        if lo > hi {
            return None;
        }
        let x0 = rect.x0.max((ceil_i64(lo - 0.5) - 1).max(0) as u32);
        let x1 = rect
            .x1
            .min((floor_i64(hi - 0.5) + 2).clamp(0, i64::from(u32::MAX)) as u32);
        (x0 < x1).then_some((x0, x1))
    }
}
