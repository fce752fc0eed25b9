//! Compositing cell contributions into pixels (paper §2).
//!
//! Front to back, with an accumulated transmittance `T_acc` per pixel and channel:
//! `color += T_acc ⊙ I`, `T_acc ⊙= T`; a pixel whose `T_acc` falls below the termination
//! threshold in every channel takes no more work (early ray termination). Back to front:
//! `color = I + T ⊙ color`, and `T_acc` is still accumulated for the alpha channel. The two
//! give the same image up to rounding (and up to the light hidden behind a terminated pixel,
//! at most `threshold · max(C/σ)`).
//!
//! **Depth runs.** Front to back with constant band colours, consecutive pieces of one
//! grey-σ band along a ray compose exactly as one piece whose optical depth is their sum:
//! `I₁ + T₁·I₂ = (C/σ)(1 − T₁) + T₁(C/σ)(1 − T₂) = (C/σ)(1 − T₁T₂)`. So the tile buffer keeps a
//! pending run per pixel (band, summed depth) and composites it with one `expm1` when the
//! band changes, a general piece arrives, or the tile ends. Early termination is tested on the
//! run's depth against `ln(max_c T_acc,c / threshold)`, the same condition as
//! `T_acc < threshold` in every channel; when one grey run follows another the limit drops by
//! the first run's depth (it scaled every channel by `e^{−D}`), so no logarithm is taken. In the paper scene this leaves about one `expm1` per
//! pixel instead of one per fragment, and is more accurate, not less (the seam test's
//! telescoping lengths now sum before the exponential).

use crate::integrate::{expm1_nonpositive, expm1_nonpositive_lanes, BandKernel, Segment};
use crate::runs::LANES;

/// The order in which cells are composited.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Compositing {
    /// Nearest cell first, with early termination.
    #[default]
    FrontToBack,
    /// Farthest cell first (the visibility order reversed).
    BackToFront,
}

/// Colour and accumulated transmittance of a rectangle of pixels.
///
/// Front to back with constant band colours, consecutive pieces of one grey band along a
/// ray compose exactly as one piece with the summed optical depth
/// (`I₁ + T₁·I₂ = (C/σ)(1 − T₁T₂)`), so such pieces only add their depth to a per-pixel
/// *pending* run, and one `expm1` per run ([`TileBuffer::flush`]) composites it. Early
/// termination is then tested on the depth: the run kills the pixel once it exceeds
/// `ln(max_c T_acc,c / threshold)`, which is `T_acc < threshold` in every channel.
#[derive(Clone, Debug)]
pub(crate) struct TileBuffer {
    pub color: Vec<[f64; 3]>,
    pub trans: Vec<[f64; 3]>,
    /// Pixels not yet terminated.
    pub live: usize,
    /// Band of the pending run per pixel (`NONE` when there is none).
    run_band: Vec<u32>,
    /// Optical depth of the pending run.
    run_depth: Vec<f64>,
    /// The run depth beyond which the pixel is terminated.
    run_limit: Vec<f64>,
}

/// No pending run.
pub(crate) const NONE: u32 = u32::MAX;

/// The pending runs of a [`TileBuffer`]: band (or [`NONE`]), summed depth and termination
/// limit per pixel, with [`LANES`] padding entries.
pub(crate) struct RunsMut<'a> {
    pub band: &'a [u32],
    pub depth: &'a mut [f64],
    pub limit: &'a [f64],
}

/// Everything of a [`TileBuffer`] a layer kernel writes: runs (band, depth, limit),
/// colours and transmittances.
pub(crate) struct PixelsMut<'a> {
    pub band: &'a mut [u32],
    pub depth: &'a mut [f64],
    pub limit: &'a mut [f64],
    pub color: &'a mut [[f64; 3]],
    pub trans: &'a mut [[f64; 3]],
}

impl TileBuffer {
    pub fn new(n: usize) -> Self {
        let mut buf = Self {
            color: Vec::new(),
            trans: Vec::new(),
            live: 0,
            run_band: Vec::new(),
            run_depth: Vec::new(),
            run_limit: Vec::new(),
        };
        buf.reset(n);
        buf
    }

    /// Empties the buffer for a tile of `n` pixels, keeping the allocations.
    pub fn reset(&mut self, n: usize) {
        self.color.clear();
        self.color.resize(n, [0.0; 3]);
        self.trans.clear();
        self.trans.resize(n, [1.0; 3]);
        self.live = n;
        // Padded so that the fused kernel can load a whole group of lanes at the end.
        self.run_band.clear();
        self.run_band.resize(n + LANES, NONE);
        self.run_depth.clear();
        self.run_depth.resize(n + LANES, 0.0);
        self.run_limit.clear();
        self.run_limit.resize(n + LANES, 0.0);
    }

    /// Starts an empty run of `band` at every pixel (front to back, before any cell), with
    /// the limit [`TileBuffer::add_depth`] would give it. An empty run composites to exactly
    /// nothing, so this only saves the fused kernel ([`crate::runs`]) from starting runs.
    pub fn start_runs(&mut self, band: u32, threshold: f64) {
        let n = self.color.len();
        let limit = if threshold > 0.0 {
            (1.0 / threshold).ln()
        } else {
            f64::INFINITY
        };
        self.run_band[..n].fill(band);
        self.run_depth[..n].fill(0.0);
        self.run_limit[..n].fill(limit);
    }

    /// The pending runs, for the fused kernel ([`crate::runs`]); each array has
    /// [`LANES`] padding entries after the tile's pixels.
    #[inline]
    pub fn runs_mut(&mut self) -> RunsMut<'_> {
        RunsMut {
            band: &self.run_band,
            depth: &mut self.run_depth,
            limit: &self.run_limit,
        }
    }

    /// The pending runs, the colours and the transmittances at once, for a kernel that
    /// composites surface layers between runs ([`crate::crossings`]).
    #[inline]
    pub fn pixels_mut(&mut self) -> PixelsMut<'_> {
        PixelsMut {
            band: &mut self.run_band,
            depth: &mut self.run_depth,
            limit: &mut self.run_limit,
            color: &mut self.color,
            trans: &mut self.trans,
        }
    }

    /// Whether pixel `p` still needs work, with its pending run (if any) counted.
    #[inline(always)]
    pub fn is_live_with_run(&self, p: usize, threshold: f64) -> bool {
        if self.run_band[p] == NONE {
            self.is_live(p, threshold)
        } else {
            self.run_depth[p] <= self.run_limit[p]
        }
    }

    /// Adds `depth` (with σ) of a piece in the grey band `band` to pixel `p`'s pending run,
    /// flushing a run of another band first. Front to back only; call
    /// [`TileBuffer::end_fragment`] after the cell's pieces.
    #[inline(always)]
    pub fn add_depth(
        &mut self,
        p: usize,
        band: u32,
        depth: f64,
        kernels: &[Option<BandKernel>],
        threshold: f64,
    ) {
        if self.run_band[p] != band {
            let previous = self.run_band[p];
            let grey_run = previous != NONE && kernels[previous as usize].is_some();
            let flushed = self.run_depth[p];
            self.flush(p, kernels);
            self.run_band[p] = band;
            self.run_depth[p] = 0.0;
            self.run_limit[p] = if threshold <= 0.0 {
                f64::INFINITY
            } else if grey_run {
                // The flushed run scaled every channel by e^{−D}: ln(max T/θ) drops by D.
                self.run_limit[p] - flushed
            } else {
                let t = self.trans[p];
                (t[0].max(t[1]).max(t[2]) / threshold).ln()
            };
        }
        self.run_depth[p] += depth;
    }

    /// Ends the work on a live pixel `p` for one cell: counts it as terminated if it is no
    /// longer live.
    #[inline(always)]
    pub fn end_fragment(&mut self, p: usize, threshold: f64) {
        if threshold > 0.0 && !self.is_live_with_run(p, threshold) {
            self.live -= 1;
        }
    }

    /// Composites pixel `p`'s pending run, if any.
    #[inline(always)]
    pub fn flush(&mut self, p: usize, kernels: &[Option<BandKernel>]) {
        let b = self.run_band[p];
        if b == NONE {
            return;
        }
        self.run_band[p] = NONE;
        let Some(kern) = &kernels[b as usize] else {
            return;
        };
        if self.run_depth[p] == 0.0 {
            return; // composites to exactly nothing (e.g. the runs of start_runs)
        }
        self.composite_run(p, kern, expm1_nonpositive(-self.run_depth[p]));
    }

    /// Composites a run of `kern`'s band with `T − 1 = em1` into pixel `p`.
    #[inline(always)]
    fn composite_run(&mut self, p: usize, kern: &BandKernel, em1: f64) {
        let k = -em1 * kern.inv_sigma();
        let color = kern.color();
        let (c, t) = (&mut self.color[p], &mut self.trans[p]);
        for ch in 0..3 {
            c[ch] += t[ch] * (color[ch] * k);
            t[ch] *= 1.0 + em1;
        }
    }

    /// Composites every pending run; groups of [`LANES`] pixels with runs of one band take
    /// one lane-parallel `expm1` (the same bits as [`TileBuffer::flush`]).
    pub fn flush_all(&mut self, kernels: &[Option<BandKernel>]) {
        let n = self.color.len();
        let mut p = 0;
        while p + LANES <= n {
            let b = self.run_band[p];
            let uniform = b != NONE && self.run_band[p..p + LANES].iter().all(|&x| x == b);
            match kernels.get(b as usize).and_then(Option::as_ref) {
                Some(kern) if uniform => {
                    let mut depth = [0.0; LANES];
                    depth.copy_from_slice(&self.run_depth[p..p + LANES]);
                    let em1 = expm1_nonpositive_lanes(-wide::f64x4::new(depth)).to_array();
                    for l in 0..LANES {
                        self.run_band[p + l] = NONE;
                        if depth[l] != 0.0 {
                            self.composite_run(p + l, kern, em1[l]);
                        }
                    }
                }
                _ => (p..p + LANES).for_each(|q| self.flush(q, kernels)),
            }
            p += LANES;
        }
        (p..n).for_each(|q| self.flush(q, kernels));
    }

    /// Whether pixel `p` still needs work.
    #[inline(always)]
    pub fn is_live(&self, p: usize, threshold: f64) -> bool {
        let t = self.trans[p];
        t[0] >= threshold || t[1] >= threshold || t[2] >= threshold
    }

    /// Composites `segment(q)` into pixel `pixels[q]` for each `q` (distinct pixels), after
    /// the pixel's pending run.
    #[inline(always)]
    pub fn add_all(
        &mut self,
        pixels: &[u32],
        mut segment: impl FnMut(usize) -> Segment,
        kernels: &[Option<BandKernel>],
        mode: Compositing,
        threshold: f64,
    ) {
        for (q, &p) in pixels.iter().enumerate() {
            let p = p as usize;
            self.flush(p, kernels);
            let seg = segment(q);
            self.add(p, &seg, mode);
            self.end_fragment(p, threshold);
        }
    }

    /// Composites a segment into pixel `p` (which has no pending run); call
    /// [`TileBuffer::end_fragment`] after the cell's pieces.
    #[inline(always)]
    pub fn add(&mut self, p: usize, seg: &Segment, mode: Compositing) {
        let (c, t) = (&mut self.color[p], &mut self.trans[p]);
        match mode {
            Compositing::FrontToBack => {
                for k in 0..3 {
                    c[k] += t[k] * seg.emitted[k];
                    t[k] *= seg.transmittance[k];
                }
            }
            Compositing::BackToFront => {
                for k in 0..3 {
                    c[k] = seg.emitted[k] + seg.transmittance[k] * c[k];
                    t[k] *= seg.transmittance[k];
                }
            }
        }
    }
}
