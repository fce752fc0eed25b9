//! Compositing cell contributions into pixels (paper §2).
//!
//! Front to back, with an accumulated transmittance `T_acc` per pixel and channel:
//! `color += T_acc ⊙ I`, `T_acc ⊙= T`; a pixel whose `T_acc` falls below the termination
//! threshold in every channel takes no more work (early ray termination). Back to front:
//! `color = I + T ⊙ color`, and `T_acc` is still accumulated for the alpha channel. The two
//! give the same image up to rounding (and up to the light hidden behind a terminated pixel,
//! at most `threshold · max(C/σ)`).

use crate::integrate::Segment;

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
#[derive(Clone, Debug)]
pub(crate) struct TileBuffer {
    pub color: Vec<[f64; 3]>,
    pub trans: Vec<[f64; 3]>,
    /// Pixels not yet terminated.
    pub live: usize,
}

impl TileBuffer {
    pub fn new(n: usize) -> Self {
        Self {
            color: vec![[0.0; 3]; n],
            trans: vec![[1.0; 3]; n],
            live: n,
        }
    }

    /// Whether pixel `p` still needs work.
    #[inline(always)]
    pub fn is_live(&self, p: usize, threshold: f64) -> bool {
        let t = self.trans[p];
        t[0] >= threshold || t[1] >= threshold || t[2] >= threshold
    }

    /// Composites `segment(q)` into pixel `pixels[q]` for each `q` (distinct pixels).
    #[inline(always)]
    pub fn add_all(
        &mut self,
        pixels: &[u32],
        mut segment: impl FnMut(usize) -> Segment,
        mode: Compositing,
        threshold: f64,
    ) {
        let (color, trans) = (&mut self.color[..], &mut self.trans[..]);
        let mut died = 0usize;
        for (q, &p) in pixels.iter().enumerate() {
            let seg = segment(q);
            let (c, t) = (&mut color[p as usize], &mut trans[p as usize]);
            match mode {
                Compositing::FrontToBack => {
                    for k in 0..3 {
                        c[k] += t[k] * seg.emitted[k];
                        t[k] *= seg.transmittance[k];
                    }
                    died +=
                        usize::from(!(t[0] >= threshold || t[1] >= threshold || t[2] >= threshold));
                }
                Compositing::BackToFront => {
                    for k in 0..3 {
                        c[k] = seg.emitted[k] + seg.transmittance[k] * c[k];
                        t[k] *= seg.transmittance[k];
                    }
                }
            }
        }
        self.live -= died;
    }
}
