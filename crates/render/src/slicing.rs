//! Splitting cells at transfer-function breaks and contour values (paper §5), per ray.
//!
//! The paper slices each polyhedron at the contour values where the optical properties
//! change; in a tetrahedron `f` is linear, so those contours are parallel planes. The renderer
//! does the same slicing one pixel at a time: along a pixel's ray through a cell, `f` is
//! linear from the entry value to the exit value, and the ray meets the slicing plane
//! `f = b` exactly at the parameter where the linear function reaches `b`. Splitting the ray
//! segment there gives the same pieces as scan converting the sliced sub-polyhedra, without
//! building them, and every piece sees one band.
//!
//! Contour surfaces are slicing planes too: [`for_each_slice`] walks band breaks and contour
//! values together in ray order, so the cloud piece in front of a surface, the surface's
//! layer and the piece behind it come out in that order. A band break splits a segment only
//! strictly inside its value range; a contour `c` is crossed when the entry and exit values
//! lie on different sides of it, a value equal to `c` counting as above (`f ≥ c`): so a ray
//! that leaves one cell exactly on the surface and enters the next there crosses it once, not
//! twice or never, provided both cells see the same value at their shared face.

use crate::transfer::TransferFunction;

/// One step along a ray segment, in order from the entry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Slice {
    /// A piece inside band `band`: world length `length`, `f` from `f_a` to `f_b`.
    Piece {
        /// The band.
        band: usize,
        /// World length.
        length: f64,
        /// `f` at the piece's near end.
        f_a: f64,
        /// `f` at its far end.
        f_b: f64,
    },
    /// The segment crosses contour `contour` (an index into the levels) at fraction `at` of
    /// its length from the entry.
    Crossing {
        /// Index into the sorted contour values.
        contour: usize,
        /// Fraction of the segment, in `[0, 1]`.
        at: f64,
    },
}

/// Calls `visit` for each band piece and contour crossing of a segment (world length
/// `length`, `f` linear from `f_in` at the entry to `f_out` at the exit), in order from the
/// entry. `levels` are the sorted contour values. Pieces outside every band (`ρ = 0`) are
/// skipped. With no levels this is exactly [`for_each_piece`].
///
/// ```
/// use tetcloud_render::{slicing::{for_each_slice, Slice}, Band, ColorMode, TransferFunction};
/// let tf = TransferFunction::new(vec![Band::new([0.0, 1.0], [1.0; 3], [1.0, 1.0])], 1.0,
///     ColorMode::Constant).unwrap();
/// let mut steps = vec![];
/// for_each_slice(&tf, &[0.25], 2.0, 0.0, 0.5, |s| steps.push(s));
/// assert_eq!(steps, vec![
///     Slice::Piece { band: 0, length: 1.0, f_a: 0.0, f_b: 0.25 },
///     Slice::Crossing { contour: 0, at: 0.5 },
///     Slice::Piece { band: 0, length: 1.0, f_a: 0.25, f_b: 0.5 },
/// ]);
/// ```
#[inline]
pub fn for_each_slice(
    tf: &TransferFunction,
    levels: &[f64],
    length: f64,
    f_in: f64,
    f_out: f64,
    mut visit: impl FnMut(Slice),
) {
    let breaks = tf.breaks();
    let ascending = f_in <= f_out;
    let (lo, hi) = if ascending {
        (f_in, f_out)
    } else {
        (f_out, f_in)
    };
    // Breaks strictly inside (lo, hi).
    let first = breaks.partition_point(|&b| b <= lo);
    let last = breaks.partition_point(|&b| b < hi);
    // Levels crossed: in (lo, hi] (a value equal to a level counts as above it).
    let (l_first, l_last) = if lo < hi {
        (
            levels.partition_point(|&c| c <= lo),
            levels.partition_point(|&c| c <= hi),
        )
    } else {
        (0, 0)
    };
    if first >= last && l_first >= l_last {
        // No split: one piece, identified by its midpoint (half-open bands).
        if let Some(b) = tf.band_index(0.5 * (f_in + f_out)) {
            visit(Slice::Piece {
                band: b,
                length,
                f_a: f_in,
                f_b: f_out,
            });
        }
        return;
    }
    let inv = 1.0 / (f_out - f_in);
    let (mut fa, mut ta) = (f_in, 0.0);
    // A macro rather than a closure: the piece and the crossings both call `visit`.
    macro_rules! piece_to {
        ($fb:expr, $tb:expr) => {{
            let (fb, tb) = ($fb, $tb);
            if let Some(b) = tf.band_index(0.5 * (fa + fb)) {
                visit(Slice::Piece {
                    band: b,
                    length: length * (tb - ta),
                    f_a: fa,
                    f_b: fb,
                });
            }
            fa = fb;
            ta = tb;
        }};
    }
    let inner = &breaks[first..last];
    let crossed = l_first..l_last;
    // Merge the breaks and the crossed levels in ray order; at equal values the break comes
    // first (the piece before it ends there either way).
    let n_b = inner.len();
    let n_l = crossed.len();
    let (mut ib, mut il) = (0usize, 0usize);
    let at = |k: usize, n: usize| if ascending { k } else { n - 1 - k };
    while ib < n_b || il < n_l {
        let next_break = (ib < n_b).then(|| inner[at(ib, n_b)]);
        let next_level = (il < n_l).then(|| levels[l_first + at(il, n_l)]);
        let take_break = match (next_break, next_level) {
            (Some(b), Some(c)) => {
                if ascending {
                    b <= c
                } else {
                    b >= c
                }
            }
            (Some(_), None) => true,
            _ => false,
        };
        if take_break {
            let fb = inner[at(ib, n_b)];
            let tb = ((fb - f_in) * inv).clamp(0.0, 1.0);
            piece_to!(fb, tb);
            ib += 1;
        } else {
            let k = l_first + at(il, n_l);
            let c = levels[k];
            let tc = ((c - f_in) * inv).clamp(0.0, 1.0);
            piece_to!(c, tc);
            visit(Slice::Crossing { contour: k, at: tc });
            il += 1;
        }
    }
    piece_to!(f_out, 1.0);
    let _ = (fa, ta);
}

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
    for_each_slice(tf, &[], length, f_in, f_out, |s| {
        if let Slice::Piece {
            band,
            length,
            f_a,
            f_b,
        } = s
        {
            visit(band, length, f_a, f_b);
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::transfer::{Band, ColorMode};

    /// `vol{f < c} / vol` of a tetrahedron with distinct vertex values `f`:
    /// `Σ_i (c − f_i)₊³ / Π_{j≠i} (f_j − f_i)` (the simplex's linear-function distribution).
    fn fraction_below(f: [f64; 4], c: f64) -> f64 {
        (0..4)
            .map(|i| {
                let num = (c - f[i]).max(0.0).powi(3);
                let den: f64 = (0..4).filter(|&j| j != i).map(|j| f[j] - f[i]).product();
                num / den
            })
            .sum()
    }

    /// Slicing a tetrahedron's rays at band breaks and contour values: on every ray the
    /// pieces tile the segment (lengths add up, values chain, crossings in order at the
    /// right value), and summed over a fine orthographic grid of rays the pieces of each slab
    /// give its volume (the analytic distribution of a linear function on a simplex).
    #[test]
    fn slab_volumes_of_a_sliced_tet_add_up() {
        let p = [
            tetcloud_geom::DVec3::new(0.1, 0.05, 0.0),
            tetcloud_geom::DVec3::new(1.2, 0.2, 0.1),
            tetcloud_geom::DVec3::new(0.3, 1.1, 0.05),
            tetcloud_geom::DVec3::new(0.4, 0.35, 0.9),
        ];
        let f = [0.05, 0.9, 0.4, 0.7];
        let grad = tetcloud_geom::simplex::tet_gradient(p, f).unwrap();
        let edges = [0.0, 0.25, 0.5, 0.75, 1.0];
        let bands: Vec<Band> = edges
            .windows(2)
            .map(|w| Band::new([w[0], w[1]], [1.0; 3], [1.0, 1.0]))
            .collect();
        let tf = TransferFunction::new(bands, 1.0, ColorMode::Constant).unwrap();
        let levels = [0.3, 0.6];
        let volume = tetcloud_geom::simplex::signed_volume(p);
        // Rays along z through a grid over the tet's xy shadow.
        let n = 800;
        let (x0, x1, y0, y1) = (0.0, 1.3, 0.0, 1.2);
        let (dx, dy) = ((x1 - x0) / n as f64, (y1 - y0) / n as f64);
        let mut slab = [0.0f64; 4];
        let mut crossings = [0usize; 2];
        let faces = tetcloud_geom::FACE_VERTICES;
        for a in 0..n {
            for b in 0..n {
                let (x, y) = (x0 + (a as f64 + 0.5) * dx, y0 + (b as f64 + 0.5) * dy);
                // z range inside the tet: each face plane bounds z from one side.
                let (mut zlo, mut zhi) = (f64::NEG_INFINITY, f64::INFINITY);
                for (k, fv) in faces.iter().enumerate() {
                    let [q0, q1, q2] = fv.map(|s| p[s]);
                    let nrm = (q1 - q0).cross(q2 - q0);
                    let opp = p[k];
                    let sign = nrm.dot(opp - q0);
                    // Inside: sign·(n·(X − q0)) ≥ 0 with X = (x, y, z).
                    let c0 = nrm.x * (x - q0.x) + nrm.y * (y - q0.y) - nrm.z * q0.z;
                    let (cz, cc) = (nrm.z * sign, c0 * sign);
                    if cz > 0.0 {
                        zlo = zlo.max(-cc / cz);
                    } else if cz < 0.0 {
                        zhi = zhi.min(-cc / cz);
                    } else if cc < 0.0 {
                        zhi = f64::NEG_INFINITY;
                    }
                }
                if zlo >= zhi {
                    continue;
                }
                let at = |z: f64| f[0] + grad.dot(tetcloud_geom::DVec3::new(x, y, z) - p[0]);
                let (len, f_in, f_out) = (zhi - zlo, at(zlo), at(zhi));
                let (mut total, mut last_f, mut last_at) = (0.0, f_in, 0.0);
                for_each_slice(&tf, &levels, len, f_in, f_out, |s| match s {
                    Slice::Piece {
                        band,
                        length,
                        f_a,
                        f_b,
                    } => {
                        assert_eq!(f_a, last_f);
                        last_f = f_b;
                        total += length;
                        slab[band] += length * dx * dy;
                    }
                    Slice::Crossing { contour, at } => {
                        assert!(at >= last_at, "crossings out of order");
                        assert_eq!(last_f, levels[contour]);
                        last_at = at;
                        crossings[contour] += 1;
                    }
                });
                assert_eq!(last_f, f_out);
                assert!(
                    (total - len).abs() <= 1e-15 * len.max(1.0),
                    "{total} vs {len}"
                );
            }
        }
        let mut sum = 0.0;
        for (k, w) in edges.windows(2).enumerate() {
            let want = volume * (fraction_below(f, w[1]) - fraction_below(f, w[0]));
            assert!(
                (slab[k] - want).abs() < 2e-3 * volume,
                "slab {k}: {} vs {want}",
                slab[k]
            );
            sum += slab[k];
        }
        assert!((sum - volume).abs() < 2e-3 * volume, "{sum} vs {volume}");
        assert!(crossings.iter().all(|&c| c > 1000));
    }

    #[test]
    fn a_ray_ending_on_a_level_crosses_it_once() {
        let tf = TransferFunction::new(vec![], 1.0, ColorMode::Constant).unwrap();
        let count = |f_in: f64, f_out: f64| {
            let mut n = 0;
            for_each_slice(&tf, &[0.5], 1.0, f_in, f_out, |s| {
                n += usize::from(matches!(s, Slice::Crossing { .. }));
            });
            n
        };
        // Up through 0.5 in two cells meeting exactly at it: counted once, in the first.
        assert_eq!(count(0.2, 0.5) + count(0.5, 0.8), 1);
        // Down through it: counted once, in the second.
        assert_eq!(count(0.8, 0.5) + count(0.5, 0.2), 1);
        // Touching from below and turning back: the value is "above", so twice.
        assert_eq!(count(0.2, 0.5) + count(0.5, 0.3), 2);
        assert_eq!(count(0.5, 0.5), 0);
    }
}
