//! Merging duplicate points, deterministically.
//!
//! 1. **Exact duplicates** (bit-equal coordinates, with `-0.0 == 0.0`) are found with a hash
//!    table keyed on the coordinates' bits. The first occurrence keeps its position and its
//!    place in the output; later ones are folded into it.
//! 2. **Near duplicates** (optional tolerance `tol`): the distinct points are visited in
//!    first-occurrence order. A point becomes a *representative* unless some earlier
//!    representative lies at distance `< tol`; then it joins the nearest such representative
//!    (ties: the earliest). Representatives never move, so the result depends only on the
//!    input order, never on the R*-tree's layout. Merging is not transitive: two points
//!    `1.5·tol` apart that both join a representative between them end up merged, but a chain
//!    of points each `0.9·tol` from the next does not collapse into one.
//!
//! The value of a merged point is the mean of the values of all rows folded into it,
//! accumulated as the first value plus the mean deviation from it, so that rows with equal
//! values keep that value exactly.

use rstar::primitives::GeomWithData;
use rstar::RTree;
use tetcloud_geom::DVec3;

/// The coordinates' bit patterns, with `-0.0` made `+0.0` (adding `0.0` does that and leaves
/// every other finite value unchanged).
#[inline]
fn key(p: DVec3) -> [u64; 3] {
    [
        (p.x + 0.0).to_bits(),
        (p.y + 0.0).to_bits(),
        (p.z + 0.0).to_bits(),
    ]
}

/// Multiply-xorshift mixing of a key, for the open-addressing table's top bits.
#[inline]
fn hash(k: [u64; 3]) -> u64 {
    let h = k[0].wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ k[1].wrapping_mul(0xC2B2_AE3D_27D4_EB4F)
        ^ k[2].wrapping_mul(0x1656_67B1_9E37_79F9);
    (h ^ (h >> 32)).wrapping_mul(0xD6E8_FEB8_6659_FD93)
}

/// For each row that repeats an earlier point exactly: `(row, first row with that point)`,
/// in row order. An open-addressing table of row numbers (4 bytes a slot, at most half full)
/// keeps this pass cache-friendly at a million rows.
fn exact_duplicates(points: &[DVec3]) -> Vec<(u32, u32)> {
    let bits = (points.len() * 2)
        .next_power_of_two()
        .max(16)
        .trailing_zeros();
    let mask = (1usize << bits) - 1;
    // Slot value 0 is empty, otherwise row + 1.
    let mut table = vec![0u32; 1 << bits];
    let mut dups = Vec::new();
    for (i, &p) in points.iter().enumerate() {
        let k = key(p);
        let mut slot = (hash(k) >> (64 - bits)) as usize;
        loop {
            match table[slot] {
                0 => {
                    table[slot] = i as u32 + 1;
                    break;
                }
                stored => {
                    let j = stored - 1;
                    if key(points[j as usize]) == k {
                        dups.push((i as u32, j));
                        break;
                    }
                    slot = (slot + 1) & mask;
                }
            }
        }
    }
    dups
}

/// Merges the points in place; returns the number of input rows folded into an earlier point.
///
/// At most `u32::MAX - 1` points.
pub(crate) fn merge_duplicates(
    points: &mut Vec<DVec3>,
    values: &mut Vec<f64>,
    tolerance: Option<f64>,
) -> usize {
    let n = points.len();
    assert!(n < u32::MAX as usize, "too many points for u32 indices");
    let dups = exact_duplicates(points);
    let tolerance = tolerance.filter(|&t| t > 0.0);
    if dups.is_empty() && tolerance.is_none() {
        return 0;
    }

    // Per distinct point, in first-occurrence order: its first value `base`, the sum of the
    // deviations of the other values from it, and the number of rows.
    let mut is_dup = vec![false; n];
    for &(i, _) in &dups {
        is_dup[i as usize] = true;
    }
    let mut slot_of = vec![u32::MAX; n];
    let mut distinct: Vec<DVec3> = Vec::with_capacity(n - dups.len());
    let mut base: Vec<f64> = Vec::with_capacity(n - dups.len());
    for i in 0..n {
        if !is_dup[i] {
            slot_of[i] = distinct.len() as u32;
            distinct.push(points[i]);
            base.push(values[i]);
        }
    }
    let mut sums = vec![0.0; distinct.len()];
    let mut counts = vec![1u32; distinct.len()];
    for &(i, j) in &dups {
        let k = slot_of[j as usize] as usize;
        sums[k] += values[i as usize] - base[k];
        counts[k] += 1;
    }
    drop((is_dup, slot_of, dups));

    if let Some(tol) = tolerance {
        merge_near(&mut distinct, &mut base, &mut sums, &mut counts, tol);
    }

    let merged = n - distinct.len();
    *values = (0..distinct.len())
        .map(|k| base[k] + sums[k] / f64::from(counts[k]))
        .collect();
    *points = distinct;
    merged
}

/// The near-duplicate pass over distinct points (see the module doc).
fn merge_near(
    points: &mut Vec<DVec3>,
    base: &mut Vec<f64>,
    sums: &mut Vec<f64>,
    counts: &mut Vec<u32>,
    tol: f64,
) {
    let n = points.len();
    let tol2 = tol * tol;
    let tree = RTree::bulk_load(
        points
            .iter()
            .enumerate()
            .map(|(i, p)| GeomWithData::new([p.x, p.y, p.z], i))
            .collect(),
    );
    // `owner[i]`: the representative point `i` was folded into (itself if it is one).
    let mut owner: Vec<usize> = (0..n).collect();
    for i in 0..n {
        let p = points[i];
        let mut best: Option<(f64, usize)> = None;
        // The query radius is inclusive; the exact test below makes it strict.
        for cand in tree.locate_within_distance([p.x, p.y, p.z], tol2) {
            let j = cand.data;
            if j >= i || owner[j] != j {
                continue;
            }
            let d2 = (points[j] - p).length_squared();
            if d2 < tol2 && best.is_none_or(|(bd, bj)| (d2, j) < (bd, bj)) {
                best = Some((d2, j));
            }
        }
        if let Some((_, j)) = best {
            owner[i] = j;
        }
    }
    // Fold, keeping representatives in order.
    let mut new_index = vec![usize::MAX; n];
    let mut out_points = Vec::new();
    let mut out_base: Vec<f64> = Vec::new();
    let mut out_sums: Vec<f64> = Vec::new();
    let mut out_counts: Vec<u32> = Vec::new();
    for i in 0..n {
        if owner[i] == i {
            new_index[i] = out_points.len();
            out_points.push(points[i]);
            out_base.push(base[i]);
            out_sums.push(sums[i]);
            out_counts.push(counts[i]);
        } else {
            let k = new_index[owner[i]];
            out_sums[k] += sums[i] + f64::from(counts[i]) * (base[i] - out_base[k]);
            out_counts[k] += counts[i];
        }
    }
    *points = out_points;
    *base = out_base;
    *sums = out_sums;
    *counts = out_counts;
}
