//! Spatial sort: Biased Randomized Insertion Order (Amenta, Choi & Rote 2003) with each round
//! sorted along a 3D Hilbert curve.
//!
//! Insertion in Hilbert order keeps consecutive points close, so the point-location walk from
//! the previous insertion is a few steps long and the working set stays in cache. The random
//! rounds (each an eighth of the next) keep the expected cavity sizes of a random insertion
//! order, which a pure curve order can lose on structured data such as lattices.

use tetcloud_geom::DVec3;

/// Bits per axis used by [`brio_order`]: 3 × 19 = 57 bits leave 4 for the round number.
const MAX_BITS: u32 = 19;
/// Each BRIO round holds this fraction of the points of the next one (a power of 1/2).
const ROUND_RATIO: f64 = 0.125;
/// Rounds below this size are not split further.
const MIN_ROUND: usize = 1000;

/// Hilbert index of a point with integer coordinates below `2^bits` (`1 ≤ bits ≤ 21`).
///
/// Skilling's transpose algorithm ("Programming the Hilbert curve", AIP Conf. Proc. 707,
/// 2004): Gray-code the axes in place, then interleave the bits.
#[must_use]
pub fn hilbert_key(mut x: [u32; 3], bits: u32) -> u64 {
    let m = 1u32 << (bits - 1);
    let mut q = m;
    while q > 1 {
        let p = q - 1;
        for i in 0..3 {
            if x[i] & q != 0 {
                x[0] ^= p;
            } else {
                let t = (x[0] ^ x[i]) & p;
                x[0] ^= t;
                x[i] ^= t;
            }
        }
        q >>= 1;
    }
    x[1] ^= x[0];
    x[2] ^= x[1];
    let mut t = 0;
    let mut q = m;
    while q > 1 {
        if x[2] & q != 0 {
            t ^= q - 1;
        }
        q >>= 1;
    }
    (spread_bits(x[0] ^ t) << 2) | (spread_bits(x[1] ^ t) << 1) | spread_bits(x[2] ^ t)
}

/// Spreads the low 21 bits of `v` so that bit `k` lands on bit `3k`.
#[inline]
fn spread_bits(v: u32) -> u64 {
    let mut x = u64::from(v) & 0x1f_ffff;
    x = (x | x << 32) & 0x001f_0000_0000_ffff;
    x = (x | x << 16) & 0x001f_0000_ff00_00ff;
    x = (x | x << 8) & 0x100f_00f0_0f00_f00f;
    x = (x | x << 4) & 0x10c3_0c30_c30c_30c3;
    x = (x | x << 2) & 0x1249_2492_4924_9249;
    x
}

/// A small, fast, seeded generator (SplitMix64): the spatial sort must be reproducible.
pub(crate) struct SplitMix64(pub u64);

impl SplitMix64 {
    #[inline]
    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
}

/// The insertion order of `points`: a permutation of `0..points.len()`, BRIO rounds each in
/// Hilbert order. Deterministic for a given `seed`. Points must be finite.
#[must_use]
pub fn brio_order(points: &[DVec3], seed: u64) -> Vec<u32> {
    let n = points.len();
    if n == 0 {
        return Vec::new();
    }
    let (lo, hi) = points.iter().fold((points[0], points[0]), |(lo, hi), &p| {
        (lo.min(p), hi.max(p))
    });
    let extent = (hi - lo).max_element();
    // A grid of about 64 cells per point is fine enough to order them; fewer bits make the
    // key cheaper.
    let bits = ((usize::BITS - n.leading_zeros()) / 3 + 2).clamp(2, MAX_BITS);
    let scale = if extent > 0.0 {
        (f64::from(1u32 << bits) - 1.0) / extent
    } else {
        0.0
    };
    let quantize = |p: DVec3| {
        let q = (p - lo) * scale;
        [q.x as u32, q.y as u32, q.z as u32]
    };
    // BRIO rounds without a shuffle: each point draws its round from a geometric law (a
    // point is in an earlier round with probability ROUND_RATIO per round), and one sort by
    // (round, Hilbert key) lays the rounds out in order, each along the curve.
    let rounds = {
        let mut r = 0u32;
        let mut size = n as f64;
        while size > MIN_ROUND as f64 && r < 15 {
            size *= ROUND_RATIO;
            r += 1;
        }
        r
    };
    let levels_per_round = (1.0 / ROUND_RATIO).log2() as u32;
    let mut rng = SplitMix64(seed);
    let key_bits = 3 * bits;
    let mut keyed: Vec<(u64, u32)> = points
        .iter()
        .enumerate()
        .map(|(i, &p)| {
            let earlier = (rng.next_u64().leading_zeros() / levels_per_round).min(rounds);
            let round = u64::from(rounds - earlier);
            (
                (round << key_bits) | hilbert_key(quantize(p), bits),
                i as u32,
            )
        })
        .collect();
    keyed.sort_unstable_by_key(|&(k, _)| k);
    keyed.into_iter().map(|(_, i)| i).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn consecutive_hilbert_cells_are_face_adjacent() {
        // On the coarse 2^3 grid embedded at the top bits, consecutive keys differ by one
        // step along one axis: the defining property of a Hilbert curve.
        let bits = 21;
        let shift = bits - 3;
        let mut cells: Vec<(u64, [i64; 3])> = Vec::new();
        for x in 0..8u32 {
            for y in 0..8u32 {
                for z in 0..8u32 {
                    let k = hilbert_key([x << shift, y << shift, z << shift], bits);
                    cells.push((k, [x.into(), y.into(), z.into()]));
                }
            }
        }
        cells.sort_unstable();
        for w in cells.windows(2) {
            let d: i64 = (0..3).map(|i| (w[0].1[i] - w[1].1[i]).abs()).sum();
            assert_eq!(d, 1, "{:?} -> {:?}", w[0], w[1]);
        }
    }

    #[test]
    fn brio_order_is_a_permutation() {
        let pts: Vec<DVec3> = (0..5000)
            .map(|i| DVec3::new(f64::from(i % 17), f64::from(i % 13), f64::from(i % 7)))
            .collect();
        let mut o = brio_order(&pts, 7);
        o.sort_unstable();
        assert!(o.iter().enumerate().all(|(i, &v)| v as usize == i));
    }
}
