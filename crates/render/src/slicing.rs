//! Splitting cells at transfer-function breaks (paper §5), per ray.
//!
//! The paper slices each polyhedron at the contour values where the optical properties
//! change; in a tetrahedron `f` is linear, so those contours are parallel planes. The renderer
//! does the same slicing one pixel at a time: along a pixel's ray through a cell, `f` is
//! linear from the entry value to the exit value, and the ray meets the slicing plane
//! `f = b` exactly at the parameter where the linear function reaches `b`. Splitting the ray
//! segment there gives the same pieces as scan converting the sliced sub-polyhedra, without
//! building them, and every piece sees one band.

use crate::transfer::TransferFunction;

/// Calls `visit(band, length, f_a, f_b)` for each piece of a segment (world length `length`,
/// `f` linear from `f_in` at the entry to `f_out` at the exit) that lies in a band, in order
/// from the entry. Pieces outside every band (`ρ = 0`) are skipped.
///
/// ```
/// use tetcloud_render::{slicing::for_each_piece, Band, ColorMode, TransferFunction};
/// let tf = TransferFunction::new(
///     vec![Band::new([0.0, 1.0], [1.0; 3], [1.0, 1.0]),
///          Band::new([1.0, 2.0], [1.0; 3], [1.0, 1.0])],
///     1.0, ColorMode::Constant,
/// ).unwrap();
/// let mut pieces = vec![];
/// for_each_piece(&tf, 3.0, 1.5, 0.0, |b, len, fa, fb| pieces.push((b, len, fa, fb)));
/// assert_eq!(pieces, vec![(1, 1.0, 1.5, 1.0), (0, 2.0, 1.0, 0.0)]);
/// ```
#[inline]
pub fn for_each_piece(
    tf: &TransferFunction,
    length: f64,
    f_in: f64,
    f_out: f64,
    mut visit: impl FnMut(usize, f64, f64, f64),
) {
    let breaks = tf.breaks();
    let (lo, hi) = if f_in <= f_out {
        (f_in, f_out)
    } else {
        (f_out, f_in)
    };
    // Breaks strictly inside (lo, hi).
    let first = breaks.partition_point(|&b| b <= lo);
    let last = breaks.partition_point(|&b| b < hi);
    if first >= last {
        // No split: one piece, identified by its midpoint (half-open bands).
        if let Some(b) = tf.band_index(0.5 * (f_in + f_out)) {
            visit(b, length, f_in, f_out);
        }
        return;
    }
    let inv = 1.0 / (f_out - f_in);
    let mut piece = |fa: f64, fb: f64, ta: f64, tb: f64| {
        if let Some(b) = tf.band_index(0.5 * (fa + fb)) {
            visit(b, length * (tb - ta), fa, fb);
        }
    };
    let (mut fa, mut ta) = (f_in, 0.0);
    let inner = &breaks[first..last];
    let mut emit_break = |fb: f64| {
        let tb = ((fb - f_in) * inv).clamp(0.0, 1.0);
        piece(fa, fb, ta, tb);
        fa = fb;
        ta = tb;
    };
    if f_in < f_out {
        inner.iter().for_each(|&b| emit_break(b));
    } else {
        inner.iter().rev().for_each(|&b| emit_break(b));
    }
    piece(fa, f_out, ta, 1.0);
}
