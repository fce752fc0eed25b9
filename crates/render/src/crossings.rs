//! Contour crossings inside the fused kernel (paper §6 shading, lane-parallel).
//!
//! A tetrahedron holding one opaque-or-translucent (not glass) contour, inside one grey band,
//! drawn front to back with depth runs: most of its pixels cross the surface, and each such
//! pixel needs the same few steps, which run here on groups of four lanes instead of one
//! pixel at a time ([`crate::layers`]):
//!
//! 1. the piece in front of the crossing joins the pixel's run, and the run is composited
//!    (one lane-parallel `expm1`);
//! 2. the layer: the crossing point on the cell's plane `f = c`, the vertex gradients
//!    interpolated there and normalized, turned to the eye, Blinn–Phong for every light
//!    (integer exponents by repeated squaring), composited with the layer's transmittance;
//! 3. the piece behind starts a new run, whose termination limit follows from the old one
//!    without a logarithm: `ln(max T′/θ) = ln(max T/θ) − D + ln t` (grey factors scale every
//!    channel alike).
//!
//! Lanes too close to the level for the cell's own field to decide the crossing (see
//! [`crate::layers`]), and crossings where the cell also leaves the band, go back to the
//! caller like every lane the kernel cannot take.

use tetcloud_geom::{DMat3, DVec3};
use wide::f64x4 as V;

use crate::composite::PixelsMut;
use crate::integrate::{expm1_nonpositive_lanes, BandKernel};
use crate::raster::{CellSetup, Fragments, PixelRect, SmallTet, TileScan, View};
use crate::runs::{
    add_to_runs, for_lane_groups, hand_back, hand_back_lanes, lanes, same_band, BandCut,
    DepthKernel, RunCounts, LANES,
};
use crate::surfaces::Contour;

/// What the kernel needs to shade one cell's crossings.
#[derive(Clone, Copy, Debug)]
pub(crate) struct CrossingShade<'a> {
    /// The contour.
    pub contour: &'a Contour,
    /// Its layer transmittance (`1 − opacity`).
    pub t: f64,
    /// Lanes whose `f` at either end is within this of the level are left to the caller.
    pub near: f64,
    /// The gradient interpolant `g(x) = g0 + M·(x − p0)`, or `None` for the cell's own
    /// gradient everywhere.
    pub normals: Option<(DVec3, DVec3, DMat3)>,
    /// The cell's gradient (the fallback normal).
    pub gradient: DVec3,
    /// Lights as (unit vector towards the light, colour).
    pub lights: &'a [(DVec3, [f64; 3])],
}

/// Three lanes of vectors.
#[derive(Clone, Copy)]
struct V3 {
    x: V,
    y: V,
    z: V,
}

impl V3 {
    #[inline(always)]
    fn splat(v: DVec3) -> Self {
        Self {
            x: V::splat(v.x),
            y: V::splat(v.y),
            z: V::splat(v.z),
        }
    }
    #[inline(always)]
    fn dot(self, o: V3) -> V {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    #[inline(always)]
    fn scale(self, k: V) -> V3 {
        V3 {
            x: self.x * k,
            y: self.y * k,
            z: self.z * k,
        }
    }
    #[inline(always)]
    fn add(self, o: V3) -> V3 {
        V3 {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }
    #[inline(always)]
    fn select(mask: V, a: V3, b: V3) -> V3 {
        V3 {
            x: mask.select(a.x, b.x),
            y: mask.select(a.y, b.y),
            z: mask.select(a.z, b.z),
        }
    }
}

/// `x^n` on lanes by repeated squaring (`n ≥ 0`).
#[inline(always)]
fn powi_lanes(mut x: V, mut n: u32) -> V {
    let mut acc = V::ONE;
    while n > 0 {
        if n & 1 == 1 {
            acc *= x;
        }
        x *= x;
        n >>= 1;
    }
    acc
}

/// [`crate::runs::scan_runs`] for a tetrahedron holding one contour: pixels that do not
/// cross it add their depth to the runs as there; pixels that cross it are composited with
/// their layer here (module docs); the rest are appended to `rest`.
#[allow(clippy::too_many_arguments)]
#[inline(never)]
pub(crate) fn scan_crossings<const PERSPECTIVE: bool>(
    setup: &CellSetup,
    tet: &SmallTet<'_>,
    rect: PixelRect,
    scan: &TileScan,
    view: &View,
    kern: &BandKernel,
    band: u32,
    below_end: f64,
    shade: &CrossingShade<'_>,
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
    let (band_lo, band_hi) = kern.range();
    let depth_of = DepthKernel::new(kern);
    let (v_lo, v_hi, below) = (V::splat(band_lo), V::splat(band_hi), V::splat(below_end));
    let c = shade.contour;
    let level = V::splat(c.value);
    let near = V::splat(shade.near);
    let (a_layer, ln_t) = (1.0 - shade.t, shade.t.ln());
    let band_color = kern.color();
    let inv_sigma = kern.inv_sigma();
    let whole_exponent =
        (c.shininess.fract() == 0.0 && c.shininess <= 1024.0).then_some(c.shininess as u32);
    let (p0, g0, m) = shade
        .normals
        .unwrap_or((DVec3::ZERO, shade.gradient, DMat3::ZERO));
    let (p0, g0) = (V3::splat(p0), V3::splat(g0));
    let m_cols = [m.x_axis, m.y_axis, m.z_axis].map(V3::splat);
    let fallback = V3::splat(shade.gradient.normalize_or(-view.forward));
    let (eye, forward) = (V3::splat(view.eye), V3::splat(view.forward));
    let (right, up) = (V3::splat(view.right), V3::splat(view.up));
    let lights: Vec<(V3, [V; 3])> = shade
        .lights
        .iter()
        .map(|(l, col)| (V3::splat(*l), col.map(V::splat)))
        .collect();
    let (ka, kd, ks) = (V::splat(c.ka), V::splat(c.kd), V::splat(c.ks));
    let surface_color = c.color.map(V::splat);
    for_lane_groups::<PERSPECTIVE, _>(setup, tet, rect, scan, |g| {
        let cut = BandCut::new(g, v_lo, v_hi, below);
        let same = same_band(&run_band[g.base..g.base + LANES], band);
        let close = (g.f_in - level).abs().simd_le(near) | (g.f_out - level).abs().simd_le(near);
        let cross = g.f_in.simd_lt(level) ^ g.f_out.simd_lt(level);
        let crossing = g.covered & cross & cut.inside & !close;
        let handed = g.covered & (close | (cross & !cut.inside));
        let plain = g.covered & !cross & !close;
        let need = (plain | crossing).to_bitmask();
        if need & !(cut.handled.to_bitmask() & same) != 0 {
            hand_back(g, rest, &mut n_rest);
            return;
        }
        let handed_bits = handed.to_bitmask();
        if handed_bits != 0 {
            hand_back_lanes(g, handed_bits, rest, &mut n_rest);
        }
        if plain.any() {
            let mut d = depth_of.depth(g.len, g.f_in, g.f_out);
            if (plain & cut.cut).any() {
                let d_rising = depth_of.depth(g.len * (V::ONE - cut.tb), v_lo, g.f_out);
                let d_falling = depth_of.depth(g.len * cut.tb, g.f_in, v_lo);
                d = cut
                    .rising
                    .select(d_rising, cut.falling.select(d_falling, d));
            }
            add_to_runs(
                run_depth,
                run_limit,
                g.base,
                plain,
                cut.inside | cut.cut,
                d,
                &mut counts,
            );
        }
        if !crossing.any() {
            return;
        }
        let old = V::new(lanes(run_depth, g.base));
        let limit = V::new(lanes(run_limit, g.base));
        let take = crossing & old.simd_le(limit);
        let take_bits = take.to_bitmask();
        if take_bits == 0 {
            return;
        }
        // The pieces on either side of the crossing and the run up to it.
        let at = ((level - g.f_in) / (g.f_out - g.f_in))
            .fast_max(V::ZERO)
            .fast_min(V::ONE);
        let d_front = depth_of.depth(g.len * at, g.f_in, level);
        let d_back = depth_of.depth(g.len * (V::ONE - at), level, g.f_out);
        let run = old + d_front;
        let em1 = expm1_nonpositive_lanes(-run);
        // The crossing point on the cell's plane f = c, and the unit vector to the eye.
        let u = V::splat(view.du) * g.x + V::splat(view.u0);
        let v = V::splat(view.dv * g.jf + view.v0);
        let (point, to_eye) = if PERSPECTIVE {
            let gg = V::splat(tet.g.row(g.jf)) + V::splat(tet.g.di) * g.x;
            let tau = (level - V::splat(tet.fe.c)) / gg;
            let dir = forward.add(right.scale(u)).add(up.scale(v));
            let k = V::new(lanes(&scan.k, g.base));
            (eye.add(dir.scale(tau)), dir.scale(-V::ONE / k))
        } else {
            let f0 = V::splat(tet.fe.row(g.jf)) + V::splat(tet.fe.di) * g.x;
            let t = (level - f0) / V::splat(tet.g.c);
            let origin = eye.add(right.scale(u)).add(up.scale(v));
            (origin.add(forward.scale(t)), forward.scale(-V::ONE))
        };
        // The interpolated gradient, normalized (the cell's own where it vanishes), facing
        // the eye.
        let rel = V3 {
            x: point.x - p0.x,
            y: point.y - p0.y,
            z: point.z - p0.z,
        };
        let n = g0
            .add(m_cols[0].scale(rel.x))
            .add(m_cols[1].scale(rel.y))
            .add(m_cols[2].scale(rel.z));
        let nn = n.dot(n);
        let usable = nn.simd_gt(V::ZERO) & nn.simd_lt(V::splat(f64::INFINITY));
        let n = V3::select(usable, n.scale(V::ONE / nn.sqrt()), fallback);
        let facing = n.dot(to_eye).simd_lt(V::ZERO);
        let n = V3::select(facing, n.scale(-V::ONE), n);
        let (mut diffuse, mut specular) = ([V::ZERO; 3], [V::ZERO; 3]);
        for (l, col) in &lights {
            let nl = n.dot(*l).fast_max(V::ZERO);
            let h = l.add(to_eye);
            let hh = h.dot(h);
            let nh = (n.dot(h) / hh.sqrt()).fast_max(V::ZERO);
            let nh = hh.simd_gt(V::ZERO).select(nh, V::ZERO);
            let spec = if c.ks > 0.0 {
                ks * match whole_exponent {
                    Some(e) => powi_lanes(nh, e),
                    None => V::new(nh.to_array().map(|x| x.powf(c.shininess))),
                }
            } else {
                V::ZERO
            };
            for ch in 0..3 {
                diffuse[ch] += kd * nl * col[ch];
                specular[ch] += spec * col[ch];
            }
        }
        let emitted: [[f64; LANES]; 3] = std::array::from_fn(|ch| {
            (V::splat(a_layer) * (ka * surface_color[ch] + diffuse[ch] * surface_color[ch])
                + specular[ch])
                .to_array()
        });
        let (em1, run, old_limit, d_back) = (
            em1.to_array(),
            run.to_array(),
            limit.to_array(),
            d_back.to_array(),
        );
        for l in 0..LANES {
            if take_bits & (1 << l) == 0 {
                continue;
            }
            let p = g.base + l;
            let (co, tr) = (&mut color[p], &mut trans[p]);
            // The run up to the crossing (TileBuffer::composite_run), then the layer.
            let k = -em1[l] * inv_sigma;
            for ch in 0..3 {
                co[ch] += tr[ch] * (band_color[ch] * k);
                tr[ch] *= 1.0 + em1[l];
            }
            for ch in 0..3 {
                co[ch] += tr[ch] * emitted[ch][l];
                tr[ch] *= shade.t;
            }
            // The piece behind starts the next run.
            run_depth[p] = d_back[l];
            let new_limit = if thr > 0.0 {
                old_limit[l] - run[l] + ln_t
            } else {
                f64::INFINITY
            };
            run_limit[p] = new_limit;
            counts.fragments += 1;
            // NaN (an opaque layer: −∞ − D) counts as terminated.
            let live = d_back[l] <= new_limit;
            if thr > 0.0 && !live {
                counts.terminated += 1;
            }
        }
    });
    rest.count = n_rest;
    counts
}
