//! The fused kernels for a tetrahedron or a lattice box ([`crate::rays`]) whose values span
//! two contiguous grey bands.
//!
//! With several bands (the command line's default transfer function has four), most cells
//! that do not fit inside one band cross exactly one break `b` between two bands that touch
//! there. Along a pixel's ray such a cell gives one piece in either band or two pieces split
//! at `b`, exactly as [`crate::slicing::for_each_slice`] cuts them; this module handles them
//! on groups of four lanes like [`crate::runs`] does for one band:
//!
//! * **depth runs** (front to back, constant colours): each piece joins the pixel's pending
//!   run of its band; a change of band composites the pending run (one lane-parallel
//!   `expm1`) and starts the next, whose termination limit drops by the composited depth
//!   ([`crate::composite`]);
//! * **direct** (the mixture option): each piece is integrated — with the band kernel's
//!   formulas for a piece that fills the cell's segment, with `integrate_band`'s for a piece
//!   cut at `b`, as the general path does — and the pieces are composited front to back.
//!
//! Every lane's arithmetic is the general path's, in the same order, so the image is the
//! same bit for bit (the fused-kernel property test covers two contiguous bands). Lanes the
//! kernel cannot take — `f` leaving the two bands, a pending run of a third band — go back to
//! the caller.

use wide::f64x4 as V;

use crate::composite::{PixelsMut, TileBuffer};
use crate::integrate::{expm1_nonpositive_lanes, BandKernel, Segment};
use crate::raster::{CellSetup, Fragments, PixelRect, TileScan};
use crate::rays::LaneCell;
use crate::runs::{add_to_runs, for_lane_groups, hand_back, hand_back_lanes, lanes, same_band};
use crate::runs::{DepthKernel, RunCounts};
use crate::runs::{LaneGroup, LANES};
use crate::transfer::ColorMode;

/// Two contiguous grey bands: `lower` (band `index`) ends where `upper` (band `index + 1`)
/// begins.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TwoBands<'a> {
    pub lower: &'a BandKernel,
    pub upper: &'a BandKernel,
    pub index: u32,
}

/// How each lane's segment is cut (see the module docs).
#[derive(Clone, Copy)]
struct Cut {
    /// `f` stays inside the two bands.
    handled: V,
    /// Cut at the break, into a piece in each band.
    split: V,
    /// Not cut, and in the upper band.
    upper: V,
    /// `f` rises along the ray (a split's first piece is in the lower band).
    rising: V,
    /// The break's ray parameter (split lanes).
    tb: V,
}

impl Cut {
    #[inline(always)]
    fn new(g: &LaneGroup, lo: V, b: V, hi: V) -> Self {
        let (f_lo, f_hi) = (g.f_in.fast_min(g.f_out), g.f_in.fast_max(g.f_out));
        let split = f_lo.simd_lt(b) & b.simd_lt(f_hi);
        let mut tb = V::ZERO;
        if (g.covered & split).any() {
            let inv = V::ONE / (g.f_out - g.f_in);
            tb = ((b - g.f_in) * inv).fast_max(V::ZERO).fast_min(V::ONE);
        }
        Self {
            handled: f_lo.simd_ge(lo) & f_hi.simd_lt(hi),
            split,
            upper: (V::splat(0.5) * (g.f_in + g.f_out)).simd_ge(b),
            rising: g.f_in.simd_lt(g.f_out),
            tb,
        }
    }

    /// The split lanes' two pieces as `(length, f_a, f_b)` in ray order.
    #[inline(always)]
    fn pieces(&self, g: &LaneGroup, b: V) -> [(V, V, V); 2] {
        [
            (g.len * (self.tb - V::ZERO), g.f_in, b),
            (g.len * (V::ONE - self.tb), b, g.f_out),
        ]
    }
}

/// `integrate_band` of one grey band on lanes: the `T − 1` and the factor `k` of its
/// emission (`I = C(f̄)·k`), with its formulas in its order.
struct BandLanes<'a> {
    kern: &'a BandKernel,
    depth_of: DepthKernel,
    sigma: V,
    inv_sigma: V,
}

impl<'a> BandLanes<'a> {
    fn new(kern: &'a BandKernel) -> Self {
        Self {
            kern,
            depth_of: DepthKernel::new(kern),
            sigma: V::splat(kern.sigma()),
            inv_sigma: V::splat(kern.inv_sigma()),
        }
    }

    /// A piece that fills the cell's segment: the band kernel (`BandKernel::segment`).
    #[inline(always)]
    fn whole(&self, len: V, f_a: V, f_b: V) -> (V, V) {
        let em1 = expm1_nonpositive_lanes(-self.depth_of.depth(len, f_a, f_b));
        (em1, -em1 * self.inv_sigma)
    }

    /// A piece cut at a break: `integrate_band`.
    #[inline(always)]
    fn cut(&self, len: V, f_a: V, f_b: V) -> (V, V) {
        let band = self.kern.band();
        let (r0, r1) = (V::splat(band.range[0]), V::splat(band.range[1]));
        let (d0, d1) = (V::splat(band.density[0]), V::splat(band.density[1]));
        let density_at = |f: V| d0 + (d1 - d0) * ((f - r0) / (r1 - r0));
        let half = V::splat(0.5);
        let rho_mean = half * (density_at(f_a) + density_at(f_b));
        let depth = V::splat(self.kern.density_scale()) * len * rho_mean.fast_max(V::ZERO);
        let em1 = depth
            .simd_gt(V::ZERO)
            .select(expm1_nonpositive_lanes(-(self.sigma * depth)), V::ZERO);
        (em1, -em1 / self.sigma)
    }

    /// The band's colour at `f` (`Band::color_at` in mixture mode).
    #[inline(always)]
    fn colour(&self, mode: ColorMode, f: V) -> [V; 3] {
        let band = self.kern.band();
        let c = band.color;
        match (mode, band.color_hi) {
            (ColorMode::Mixture, Some(hi)) => {
                let (r0, r1) = (V::splat(band.range[0]), V::splat(band.range[1]));
                let x = ((f - r0) / (r1 - r0)).fast_max(V::ZERO).fast_min(V::ONE);
                std::array::from_fn(|ch| V::splat(c[ch]) + V::splat(hi[ch] - c[ch]) * x)
            }
            _ => c.map(V::splat),
        }
    }
}

/// Composites the two-band tetrahedron `tet` front to back into the live pixels of `rect` it
/// covers, each pixel's pieces integrated on their own (the mixture option's path); pixels
/// the kernel cannot take are appended to `rest`. Returns the fragments composited.
#[allow(clippy::too_many_arguments)]
#[inline(never)]
pub(crate) fn scan_two_bands_direct<const PERSPECTIVE: bool, C: LaneCell>(
    setup: &CellSetup,
    tet: &C,
    rect: PixelRect,
    scan: &TileScan,
    two: &TwoBands<'_>,
    mode: ColorMode,
    buf: &mut TileBuffer,
    thr: f64,
    rest: &mut Fragments,
) -> u64 {
    let mut n_rest = rest.count;
    let mut fragments = 0u64;
    let (lower, upper) = (BandLanes::new(two.lower), BandLanes::new(two.upper));
    let (lo, b, hi) = (
        V::splat(two.lower.range().0),
        V::splat(two.lower.range().1),
        V::splat(two.upper.range().1),
    );
    let half = V::splat(0.5);
    for_lane_groups::<PERSPECTIVE, _>(setup, tet, rect, scan, |g| {
        let cut = Cut::new(g, lo, b, hi);
        if g.covered_bits & !cut.handled.to_bitmask() != 0 {
            hand_back(g, rest, &mut n_rest);
            return;
        }
        let mid = half * (g.f_in + g.f_out);
        // One piece: the band kernel of the band holding it — but integrate_band for a piece
        // of the lower band that reaches the break exactly (the general path finds it not
        // strictly inside the band and slices it, into one piece).
        let (mut em1_l, mut k_l) = lower.whole(g.len, g.f_in, g.f_out);
        let touching = g.f_in.fast_max(g.f_out).simd_ge(b) & !cut.split & !cut.upper & g.covered;
        if touching.any() {
            let (e, kk) = lower.cut(g.len, g.f_in, g.f_out);
            em1_l = touching.select(e, em1_l);
            k_l = touching.select(kk, k_l);
        }
        let (em1_u, k_u) = upper.whole(g.len, g.f_in, g.f_out);
        let (col_l, col_u) = (lower.colour(mode, mid), upper.colour(mode, mid));
        let mut em1 = [cut.upper.select(em1_u, em1_l), V::ZERO];
        let mut k = [cut.upper.select(k_u, k_l), V::ZERO];
        let mut colour = [
            std::array::from_fn::<V, 3, _>(|ch| cut.upper.select(col_u[ch], col_l[ch])),
            [V::ZERO; 3],
        ];
        let split_bits = (g.covered & cut.split).to_bitmask();
        if split_bits != 0 {
            // Two pieces, each integrate_band of its band: the lower first when f rises.
            let pieces = cut.pieces(g, b);
            for (n, &(len, fa, fb)) in pieces.iter().enumerate() {
                let in_lower = if n == 0 { cut.rising } else { !cut.rising };
                let (el, kl) = lower.cut(len, fa, fb);
                let (eu, ku) = upper.cut(len, fa, fb);
                let m = half * (fa + fb);
                let (cl, cu) = (lower.colour(mode, m), upper.colour(mode, m));
                let e = in_lower.select(el, eu);
                let kk = in_lower.select(kl, ku);
                em1[n] = cut.split.select(e, em1[n]);
                k[n] = cut.split.select(kk, k[n]);
                for ch in 0..3 {
                    colour[n][ch] = cut
                        .split
                        .select(in_lower.select(cl[ch], cu[ch]), colour[n][ch]);
                }
            }
        }
        let em1 = em1.map(|v| v.to_array());
        let k = k.map(|v| v.to_array());
        let colour = colour.map(|c| c.map(|v| v.to_array()));
        for l in 0..LANES {
            if g.covered_bits & (1 << l) == 0 {
                continue;
            }
            let p = g.base + l;
            if thr > 0.0 && !buf.is_live(p, thr) {
                continue;
            }
            fragments += 1;
            let piece = |n: usize| Segment {
                emitted: std::array::from_fn(|ch| colour[n][ch][l] * k[n][l]),
                transmittance: [1.0 + em1[n][l]; 3],
            };
            let seg = if split_bits & (1 << l) != 0 {
                // integrate_segment: EMPTY.then(first).then(second).
                Segment::EMPTY.then(piece(0)).then(piece(1))
            } else {
                piece(0)
            };
            buf.add(p, &seg, crate::composite::Compositing::FrontToBack);
            buf.end_fragment(p, thr);
        }
    });
    rest.count = n_rest;
    fragments
}

/// Adds the pieces of the two-band tetrahedron `tet` to the pending runs of the live pixels
/// of `rect` it covers, compositing a run where the band changes (front to back, constant
/// colours); pixels the kernel cannot take are appended to `rest`.
#[allow(clippy::too_many_arguments)]
#[inline(never)]
pub(crate) fn scan_two_bands_runs<const PERSPECTIVE: bool, C: LaneCell>(
    setup: &CellSetup,
    tet: &C,
    rect: PixelRect,
    scan: &TileScan,
    two: &TwoBands<'_>,
    thr: f64,
    pixels: PixelsMut<'_>,
    rest: &mut Fragments,
) -> RunCounts {
    let PixelsMut {
        band: run_band,
        depth: run_depth,
        limit: run_limit,
        color,
        trans,
    } = pixels;
    let mut counts = RunCounts::default();
    let mut n_rest = rest.count;
    let (dl, du) = (DepthKernel::new(two.lower), DepthKernel::new(two.upper));
    let (lo, b, hi) = (
        V::splat(two.lower.range().0),
        V::splat(two.lower.range().1),
        V::splat(two.upper.range().1),
    );
    let (k_lower, k_upper) = (two.index, two.index + 1);
    let kern_of = |band: u32| {
        if band == k_lower {
            two.lower
        } else {
            two.upper
        }
    };
    for_lane_groups::<PERSPECTIVE, _>(setup, tet, rect, scan, |g| {
        let cut = Cut::new(g, lo, b, hi);
        // The pending run must be of one of the two bands (else the general path flushes it).
        let mut ours = 0u32;
        for l in 0..LANES {
            let rb = run_band[g.base + l];
            ours |= u32::from(rb == k_lower || rb == k_upper) << l;
        }
        let handled = cut.handled.to_bitmask() & ours;
        if g.covered_bits & !handled != 0 {
            if g.covered_bits & handled == 0 {
                hand_back(g, rest, &mut n_rest);
                return;
            }
            hand_back_lanes(g, g.covered_bits & !handled, rest, &mut n_rest);
        }
        let todo = g.covered_bits & handled;
        // Depths as the general path adds them: one piece of the band holding it, or two.
        let d_whole = cut.upper.select(
            du.depth(g.len, g.f_in, g.f_out),
            dl.depth(g.len, g.f_in, g.f_out),
        );
        let split_bits = (g.covered & cut.split).to_bitmask() & todo;
        let mut d_split = [V::ZERO; 2];
        if split_bits != 0 {
            for (n, (len, fa, fb)) in cut.pieces(g, b).into_iter().enumerate() {
                let in_lower = if n == 0 { cut.rising } else { !cut.rising };
                d_split[n] = in_lower.select(dl.depth(len, fa, fb), du.depth(len, fa, fb));
            }
        }
        let (rising, upper) = (cut.rising.to_bitmask(), cut.upper.to_bitmask());
        if split_bits == 0 && todo == g.covered_bits {
            // Every lane's piece continues its pixel's pending run (the common case inside
            // a band): only depth to add, on lanes, as scan_runs does — bitwise the loop
            // below, which adds the same depths to the same runs.
            let run = &run_band[g.base..g.base + LANES];
            let stays = (same_band(run, k_upper) & upper) | (same_band(run, k_lower) & !upper);
            if todo & !stays == 0 {
                let (c, d) = (g.covered, d_whole);
                add_to_runs(run_depth, run_limit, g.base, c, c, d, &mut counts);
                return;
            }
        }
        let (d_whole, d_split) = (d_whole.to_array(), d_split.map(|v| v.to_array()));
        // The runs to composite: the pending one where the first piece's band differs, and
        // the first piece's where a split changes band. Their `expm1`s in lanes.
        let old = lanes(run_depth, g.base);
        let mut first_band = [0u32; LANES];
        let mut flush_old = [0.0f64; LANES];
        let mut mid_run = [0.0f64; LANES];
        for l in 0..LANES {
            let split = split_bits & (1 << l) != 0;
            first_band[l] = match (split, rising & (1 << l) != 0, upper & (1 << l) != 0) {
                (true, true, _) | (false, _, false) => k_lower,
                _ => k_upper,
            };
            let change = run_band[g.base + l] != first_band[l];
            flush_old[l] = if change { old[l] } else { 0.0 };
            let start = if change { 0.0 } else { old[l] };
            mid_run[l] = start + if split { d_split[0][l] } else { d_whole[l] };
        }
        // (Skipped where no lane changes band: then no run is composited here.)
        let em1_old = if flush_old.iter().any(|&d| d != 0.0) {
            expm1_nonpositive_lanes(-V::new(flush_old)).to_array()
        } else {
            [0.0; LANES]
        };
        let em1_mid = if split_bits != 0 {
            expm1_nonpositive_lanes(-V::new(mid_run)).to_array()
        } else {
            [0.0; LANES]
        };
        for l in 0..LANES {
            if todo & (1 << l) == 0 {
                continue;
            }
            let p = g.base + l;
            let (mut depth, mut limit) = (run_depth[p], run_limit[p]);
            if depth > limit {
                continue; // terminated
            }
            counts.fragments += 1;
            let mut composite = |band: u32, em1: f64, depth: f64| {
                if depth == 0.0 {
                    return;
                }
                let kern = kern_of(band);
                let k = -em1 * kern.inv_sigma();
                let c = kern.color();
                let (co, tr) = (&mut color[p], &mut trans[p]);
                for ch in 0..3 {
                    co[ch] += tr[ch] * (c[ch] * k);
                    tr[ch] *= 1.0 + em1;
                }
            };
            let mut band = run_band[p];
            // TileBuffer::add_depth for the first piece.
            if band != first_band[l] {
                composite(band, em1_old[l], depth);
                if thr > 0.0 {
                    limit -= depth;
                }
                band = first_band[l];
                depth = 0.0;
            }
            if split_bits & (1 << l) != 0 {
                depth += d_split[0][l];
                // ... and for the second, in the other band.
                composite(band, em1_mid[l], depth);
                if thr > 0.0 {
                    limit -= depth;
                }
                band = if band == k_lower { k_upper } else { k_lower };
                depth = 0.0 + d_split[1][l];
            } else {
                depth += d_whole[l];
            }
            run_band[p] = band;
            run_depth[p] = depth;
            run_limit[p] = limit;
            if thr > 0.0 && depth > limit {
                counts.terminated += 1;
            }
        }
    });
    rest.count = n_rest;
    counts
}
