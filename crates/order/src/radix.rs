//! Sorting `(key, cell)` pairs by an `f64` key: an LSD radix sort on order-preserving key bits,
//! run on halves in parallel and merged, and a `rayon` comparison sort to compare against.
//!
//! Both produce the same order: ascending key bits, ties by ascending cell index (the radix
//! sort is stable and its input is in index order; the merge takes the left half first on
//! ties; the comparison sort compares the index too).

use rayon::prelude::*;

/// How [`crate::PowerSort`] sorts its keys. Both give the same order; they differ in speed
/// (numbers in the crate docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum SortAlgorithm {
    /// Least-significant-digit radix sort with 11-bit digits on two halves in parallel, then a
    /// parallel merge.
    #[default]
    Radix,
    /// `rayon`'s parallel unstable comparison sort on `(key, index)`.
    ParallelComparison,
}

/// Maps an `f64` to a `u64` whose unsigned order is the float's total order (with `−0 = +0`).
#[inline]
#[must_use]
pub(crate) fn key_bits(x: f64) -> u64 {
    let b = (x + 0.0).to_bits();
    if b >> 63 == 1 {
        !b
    } else {
        b | (1 << 63)
    }
}

/// A key's order-preserving bits and its cell index.
type Pair = (u64, u32);

const DIGIT_BITS: u32 = 11;
const BUCKETS: usize = 1 << DIGIT_BITS;
const PASSES: usize = 6; // 6 × 11 ≥ 64
/// Below this a half is not worth a thread.
const PARALLEL_MIN: usize = 1 << 15;

/// Sorts `items` by `(key, index)` with `algorithm`, using `scratch` as a buffer.
pub(crate) fn sort_pairs(
    items: &mut Vec<(u64, u32)>,
    scratch: &mut Vec<(u64, u32)>,
    algorithm: SortAlgorithm,
) {
    match algorithm {
        SortAlgorithm::ParallelComparison => items.par_sort_unstable(),
        SortAlgorithm::Radix => par_radix_sort(items, scratch),
    }
}

/// Radix sort of each half in parallel, then a parallel stable merge.
fn par_radix_sort(items: &mut Vec<(u64, u32)>, scratch: &mut Vec<(u64, u32)>) {
    let n = items.len();
    scratch.clear();
    scratch.resize(n, (0, 0));
    if n < 2 * PARALLEL_MIN || rayon::current_num_threads() < 2 {
        radix_sort(items, scratch);
        return;
    }
    let mid = n / 2;
    {
        let (left, right) = items.split_at_mut(mid);
        let (sl, sr) = scratch.split_at_mut(mid);
        rayon::join(|| radix_sort(left, sl), || radix_sort(right, sr));
    }
    par_merge(&items[..mid], &items[mid..], scratch);
    std::mem::swap(items, scratch);
}

/// Stable LSD radix sort by the `u64` key; `buf` has the same length as `items`.
pub(crate) fn radix_sort(items: &mut [(u64, u32)], buf: &mut [(u64, u32)]) {
    let n = items.len();
    if n <= 64 {
        items.sort_unstable();
        return;
    }
    let mut counts = vec![[0u32; BUCKETS]; PASSES];
    for &(k, _) in items.iter() {
        for (p, c) in counts.iter_mut().enumerate() {
            c[((k >> (p as u32 * DIGIT_BITS)) as usize) & (BUCKETS - 1)] += 1;
        }
    }
    let mut src_is_items = true;
    for (p, c) in counts.iter().enumerate() {
        let shift = p as u32 * DIGIT_BITS;
        let first = ((items[0].0 >> shift) as usize) & (BUCKETS - 1);
        if c[first] as usize == n {
            continue; // every key has the same digit: the pass would not move anything
        }
        let mut offsets = [0u32; BUCKETS];
        let mut sum = 0u32;
        for (o, &k) in offsets.iter_mut().zip(c.iter()) {
            *o = sum;
            sum += k;
        }
        let (src, dst): (&[Pair], &mut [Pair]) = if src_is_items {
            (&*items, &mut *buf)
        } else {
            (&*buf, &mut *items)
        };
        for &item in src {
            let digit = ((item.0 >> shift) as usize) & (BUCKETS - 1);
            dst[offsets[digit] as usize] = item;
            offsets[digit] += 1;
        }
        src_is_items = !src_is_items;
    }
    if !src_is_items {
        items.copy_from_slice(buf);
    }
}

/// Merges sorted `a` and `b` into `out` (`a` first on equal keys), in two parallel halves split
/// by co-ranking.
fn par_merge(a: &[(u64, u32)], b: &[(u64, u32)], out: &mut [(u64, u32)]) {
    let half = out.len() / 2;
    // Find i + j = half with a[..i], b[..j] exactly the first `half` outputs of a stable merge.
    let (mut lo, mut hi) = (half.saturating_sub(b.len()), half.min(a.len()));
    while lo < hi {
        let i = (lo + hi) / 2;
        let j = half - i;
        // Too few from a if a[i] should come before b[j - 1].
        if j > 0 && i < a.len() && a[i].0 <= b[j - 1].0 {
            lo = i + 1;
        } else {
            hi = i;
        }
    }
    let (i, j) = (lo, half - lo);
    let (o1, o2) = out.split_at_mut(half);
    rayon::join(
        || merge(&a[..i], &b[..j], o1),
        || merge(&a[i..], &b[j..], o2),
    );
}

fn merge(a: &[(u64, u32)], b: &[(u64, u32)], out: &mut [(u64, u32)]) {
    let (mut i, mut j) = (0, 0);
    for slot in out.iter_mut() {
        let take_a = j >= b.len() || (i < a.len() && a[i].0 <= b[j].0);
        if take_a {
            *slot = a[i];
            i += 1;
        } else {
            *slot = b[j];
            j += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(seed: &mut u64) -> u64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        *seed >> 11
    }

    #[test]
    fn key_bits_preserve_float_order() {
        let xs = [
            f64::NEG_INFINITY,
            -1e300,
            -1.0,
            -1e-300,
            -0.0,
            0.0,
            1e-310,
            1.0,
            1e300,
            f64::INFINITY,
        ];
        for w in xs.windows(2) {
            assert!(key_bits(w[0]) <= key_bits(w[1]), "{w:?}");
        }
        assert_eq!(key_bits(-0.0), key_bits(0.0));
    }

    #[test]
    fn both_algorithms_agree_with_a_reference_sort() {
        let mut seed = 7;
        for &n in &[0usize, 1, 50, 1000, 70_000, 200_001] {
            let keys: Vec<(u64, u32)> = (0..n)
                .map(|i| {
                    // Few distinct keys, so ties are common.
                    let x = (lcg(&mut seed) % 997) as f64 * 0.37 - 100.0;
                    (key_bits(x), i as u32)
                })
                .collect();
            let mut reference = keys.clone();
            reference.sort_unstable();
            for alg in [SortAlgorithm::Radix, SortAlgorithm::ParallelComparison] {
                let mut v = keys.clone();
                let mut scratch = Vec::new();
                sort_pairs(&mut v, &mut scratch, alg);
                assert_eq!(v, reference, "{alg:?} n={n}");
            }
        }
    }
}
