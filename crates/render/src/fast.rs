//! The approximate mode (`--fast`, paper §4, after Shirley & Tuchman 1990).
//!
//! A tetrahedron's projection splits into three or four screen triangles over which the same
//! front and back faces project. Each has one vertex where the tetrahedron is thickest, the
//! *thick point* `P` (an inner projected vertex, or the crossing of two projected edges), and
//! its other vertices on the silhouette, where the thickness is zero. The paper's faster mode
//! integrates the ray exactly only through `P` and interpolates linearly across each triangle
//! towards the silhouette, as graphics hardware interpolates colours.
//!
//! Over a convex silhouette with `P` inside, that piecewise-linear interpolant is the tent
//! `w(q) = min_e E_e(q)`, where `E_e` is the affine function that is 0 on silhouette edge `e`
//! and 1 at `P`. So a pixel costs three or four affine evaluations and a minimum: no face
//! planes, no reciprocals. The tent is 0 on the silhouette, so pixels on edges that adjacent
//! cells share contribute nothing twice: no fill rule is needed. What is interpolated:
//!
//! * in a grey band with constant colour (the common case), the optical depth,
//!   `D = w·D_P`, which joins the pixels' depth runs ([`crate::composite`]): one `exp` per
//!   pixel at the end, none per cell. This is Stein, Becker & Max's (1994) refinement of
//!   Shirley–Tuchman (interpolate the thickness, exponentiate per pixel): exact for constant
//!   density in orthographic views, where the thickness is linear over each triangle;
//! * otherwise (coloured σ, the mixture option, back-to-front compositing), `I` and `T`
//!   themselves, as Shirley and Tuchman did: `I = w·I_P`, `T = 1 − w·(1 − T_P)`.
//!
//! Cells whose values cross a transfer-function break are rendered exactly: there the density
//! or colour changes inside the cell, which no interpolation from one ray can follow (the
//! paper slices them at the break first). So are cells the tent does not fit — not
//! tetrahedra, a vertex behind the eye, a projection too degenerate to classify exactly. The
//! error against the exact mode is measured in the crate docs.

use tetcloud_geom::predicates::orient2d;
use tetcloud_geom::Orientation;

use wide::f64x4 as V;

use crate::composite::RunsMut;
use crate::integrate::{integrate_segment_with, BandKernel, Segment};
use crate::raster::{Affine, CellSetup, Fragments, PixelRect, SmallTet, TileScan, View};
use crate::runs::{add_to_runs, same_band, RunCounts, TetHull, LANES};
use crate::transfer::TransferFunction;

/// A tetrahedron prepared for the approximate mode.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Tent {
    /// `E_e` per silhouette edge, as affine functions of the pixel indices.
    pub edges: [Affine; 4],
    /// Silhouette edges (3 or 4).
    pub n_edges: usize,
    /// The ray through the thick point: its world length inside the cell and `f` at its
    /// entry and exit.
    pub peak_ray: (f64, f64, f64),
}

/// The tent of the tetrahedron of `setup` (whose [`CellSetup::small_tet`] is `tet`), or
/// `None` when it does not apply and the cell is rendered exactly.
pub(crate) fn tent(setup: &CellSetup, tet: &SmallTet<'_>, view: &View) -> Option<Tent> {
    let (proj, _) = setup.hull();
    let [a, b, c, d] = match proj {
        &[a, b, c, d] => [a, b, c, d],
        _ => return None,
    };
    let p = [a, b, c, d];
    let side = |i: usize, j: usize, k: usize| orient2d(p[i], p[j], p[k]);
    // Silhouette (in order) and thick point.
    let mut silhouette = [[0.0; 2]; 4];
    let n_edges;
    let peak;
    // Class 1: a vertex strictly inside the triangle of the other three.
    let inner = (0..4).find(|&i| {
        let [j, k, l] = others(i);
        let o = side(j, k, l);
        o != Orientation::Zero && side(j, k, i) == o && side(k, l, i) == o && side(l, j, i) == o
    });
    if let Some(i) = inner {
        let [j, k, l] = others(i);
        silhouette[..3].copy_from_slice(&[p[j], p[k], p[l]]);
        n_edges = 3;
        peak = p[i];
    } else {
        // Class 2: two projected edges cross properly; the silhouette alternates their ends.
        let pairs = [([0, 1], [2, 3]), ([0, 2], [1, 3]), ([0, 3], [1, 2])];
        let ([i, j], [k, l]) = pairs.into_iter().find(|&([i, j], [k, l])| {
            let (s1, s2) = (side(i, j, k), side(i, j, l));
            let (s3, s4) = (side(k, l, i), side(k, l, j));
            [s1, s2, s3, s4].iter().all(|&s| s != Orientation::Zero) && s1 != s2 && s3 != s4
        })?;
        let (pi, pj, pk, pl) = (p[i], p[j], p[k], p[l]);
        // P = pi + s·(pj − pi) with s from the crossing of the two lines.
        let r = [pj[0] - pi[0], pj[1] - pi[1]];
        let q = [pl[0] - pk[0], pl[1] - pk[1]];
        let den = r[0] * q[1] - r[1] * q[0];
        let s = ((pk[0] - pi[0]) * q[1] - (pk[1] - pi[1]) * q[0]) / den;
        if !(s > 0.0 && s < 1.0) {
            return None;
        }
        silhouette = [pi, pk, pj, pl];
        n_edges = 4;
        peak = [pi[0] + s * r[0], pi[1] + s * r[1]];
    }
    let mut edges = [Affine::default(); 4];
    for e in 0..n_edges {
        let (u, v) = (silhouette[e], silhouette[(e + 1) % n_edges]);
        // Cross product (v − u) × (x − u), scaled to 1 at the peak; pixel (i, j) has its centre
        // at (i + 0.5, j + 0.5).
        let (ex, ey) = (v[0] - u[0], v[1] - u[1]);
        let at = |x: f64, y: f64| ex * (y - u[1]) - ey * (x - u[0]);
        let scale = at(peak[0], peak[1]);
        if scale == 0.0 || !scale.is_finite() {
            return None;
        }
        let inv = 1.0 / scale;
        edges[e] = Affine {
            c: at(0.5, 0.5) * inv,
            di: -ey * inv,
            dj: ex * inv,
        };
    }
    Some(Tent {
        edges,
        n_edges,
        peak_ray: ray_through(tet, view, peak)?,
    })
}

/// The vertices other than `i`, in cyclic order.
fn others(i: usize) -> [usize; 3] {
    [(i + 1) % 4, (i + 2) % 4, (i + 3) % 4]
}

/// World length and `f` at entry and exit of the ray through screen point `at` (pixel units,
/// centres at `i + 0.5`), from the cell's exact planes; `None` if it misses the cell.
fn ray_through(tet: &SmallTet<'_>, view: &View, at: [f64; 2]) -> Option<(f64, f64, f64)> {
    let (i, j) = (at[0] - 0.5, at[1] - 0.5);
    let eval = |a: &Affine| a.c + a.di * i + a.dj * j;
    if view.perspective {
        let w_in = tet.front.iter().map(eval).fold(f64::INFINITY, f64::min);
        let w_out = tet.back.iter().map(eval).fold(0.0, f64::max);
        if !(w_in > w_out && w_out > 0.0) {
            return None;
        }
        let (t_in, t_out) = (1.0 / w_in, 1.0 / w_out);
        let (u, v) = (view.du * i + view.u0, view.dv * j + view.v0);
        let k = (1.0 + u * u + v * v).sqrt();
        let g = eval(&tet.g);
        Some((
            k * (t_out - t_in),
            tet.fe.c + t_in * g,
            tet.fe.c + t_out * g,
        ))
    } else {
        let t_in = tet.front.iter().map(eval).fold(0.0, f64::max);
        let t_out = tet.back.iter().map(eval).fold(f64::INFINITY, f64::min);
        if !(t_in < t_out && t_out < f64::INFINITY) {
            return None;
        }
        let f0 = eval(&tet.fe);
        Some((t_out - t_in, f0 + t_in * tet.g.c, f0 + t_out * tet.g.c))
    }
}

impl Tent {
    /// The tent's weight at pixel `(i, j)` (0 outside the silhouette).
    #[inline(always)]
    pub fn weight(&self, i: f64, j: f64) -> f64 {
        let mut w = f64::INFINITY;
        for e in &self.edges[..self.n_edges] {
            w = w.min(e.c + e.di * i + e.dj * j);
        }
        w.max(0.0)
    }

    /// The exact piece through the thick point.
    pub fn peak(&self, tf: &TransferFunction, kernels: &[Option<BandKernel>]) -> Segment {
        let (len, f_in, f_out) = self.peak_ray;
        integrate_segment_with(tf, kernels, len, f_in, f_out)
    }

    /// The piece interpolated at weight `w` from the thick point's `peak` (Shirley–Tuchman's
    /// `I` and `T`).
    #[inline(always)]
    pub fn piece(peak: &Segment, w: f64) -> Segment {
        let (i, t) = (peak.emitted, peak.transmittance);
        Segment {
            emitted: [w * i[0], w * i[1], w * i[2]],
            transmittance: [
                1.0 - w * (1.0 - t[0]),
                1.0 - w * (1.0 - t[1]),
                1.0 - w * (1.0 - t[2]),
            ],
        }
    }
}

/// Adds tent `t`'s interpolated optical depth `w·D_P` (`depth_peak`, of grey band `band`) to
/// the pending depth runs ([`crate::composite`]) of the live pixels of `rect` it covers, in
/// groups of [`LANES`] pixels. Covered pixels whose run is of another band are appended to
/// `rest` (pixel, and the weight in `length`) for the caller.
#[allow(clippy::too_many_arguments)]
pub(crate) fn scan_tent_depths(
    t: &Tent,
    depth_peak: f64,
    setup: &CellSetup,
    rect: PixelRect,
    scan: &TileScan,
    band: u32,
    runs: RunsMut<'_>,
    rest: &mut Fragments,
) -> RunCounts {
    let RunsMut {
        band: run_band,
        depth: run_depth,
        limit: run_limit,
    } = runs;
    let tile = scan.rect;
    let mut counts = RunCounts::default();
    let mut n_rest = rest.count;
    let d_peak = V::splat(depth_peak);
    let hull = TetHull::new(setup);
    let lane = V::new([0.0, 1.0, 2.0, 3.0]);
    let n = t.n_edges;
    let mut di = [V::ZERO; 4];
    for (d, e) in di.iter_mut().zip(&t.edges[..n]) {
        *d = V::splat(e.di);
    }
    for j in rect.y0..rect.y1 {
        let span = match &hull {
            Some(h) => h.row_span(rect, j),
            None => setup.row_span(rect, j),
        };
        let Some((x0, x1)) = span else {
            continue;
        };
        let jf = f64::from(j);
        // Each edge's row constant; a missing fourth edge never wins the minimum.
        let mut row = [V::splat(f64::INFINITY); 4];
        for (r, e) in row.iter_mut().zip(&t.edges[..n]) {
            *r = V::splat(e.c + e.dj * jf);
        }
        let (x0f, x1f) = (V::splat(f64::from(x0)), V::splat(f64::from(x1)));
        let row_start = (j - tile.y0) as usize * scan.tw;
        let mut gx = tile.x0 + ((x0 - tile.x0) & !(LANES as u32 - 1));
        while gx < x1 {
            let base = row_start + (gx - tile.x0) as usize;
            let x = V::splat(f64::from(gx)) + lane;
            let inside = x.simd_ge(x0f) & x.simd_lt(x1f);
            let w = (row[0] + di[0] * x)
                .fast_min(row[1] + di[1] * x)
                .fast_min(row[2] + di[2] * x)
                .fast_min(row[3] + di[3] * x);
            let covered = inside & w.simd_gt(V::ZERO);
            let covered_bits = covered.to_bitmask();
            gx += LANES as u32;
            if covered_bits == 0 {
                continue;
            }
            if covered_bits & !same_band(&run_band[base..base + LANES], band) != 0 {
                let w = w.to_array();
                for (l, &wl) in w.iter().enumerate() {
                    if covered_bits & (1 << l) != 0 {
                        rest.pixel[n_rest] = (base + l) as u32;
                        rest.length[n_rest] = wl;
                        n_rest += 1;
                    }
                }
                continue;
            }
            add_to_runs(
                run_depth,
                run_limit,
                base,
                covered,
                covered,
                w * d_peak,
                &mut counts,
            );
        }
    }
    rest.count = n_rest;
    counts
}
