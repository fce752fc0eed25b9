//! Sorting cells by a key quantized to 32 bits, packed with the cell index into one `u64`: an
//! LSD radix sort on the top 32 bits (three 11-bit passes over 8-byte items), run on halves in
//! parallel and merged, and a `rayon` comparison sort to compare against.
//!
//! Both sort by the quantized key. Ties keep their input order in the radix sort (it is
//! stable) and go by the low 32 bits in the comparison sort, so the two agree exactly when the
//! input is in ascending low-bits order (the tests); [`crate::PowerSort`] feeds them in its
//! spatial slot order and re-sorts every run of equal quantized keys by its full comparison,
//! so its final order does not depend on the algorithm, the quantization or the threads.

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

/// Radix digits over the top 32 bits of an item (the quantized key); the low 32 bits (the
/// cell index) are never looked at: the sort is stable and its input is in index order.
const DIGIT_BITS: u32 = 11;
const BUCKETS: usize = 1 << DIGIT_BITS;
const SHIFTS: [u32; 3] = [32, 43, 54];
/// Below this a half is not worth a thread.
const PARALLEL_MIN: usize = 1 << 15;

/// `(quantized key << 32) | cell index`.
#[inline]
pub(crate) fn item(quantized: u32, cell: u32) -> u64 {
    (u64::from(quantized) << 32) | u64::from(cell)
}

/// Sorts `items` by quantized key (ties: see the module docs) with `algorithm`, using
/// `scratch` as a buffer.
pub(crate) fn sort_items(items: &mut Vec<u64>, scratch: &mut Vec<u64>, algorithm: SortAlgorithm) {
    match algorithm {
        SortAlgorithm::ParallelComparison => items.par_sort_unstable(),
        SortAlgorithm::Radix => par_radix_sort(items, scratch),
    }
}

/// Radix sort of each half in parallel, then a parallel merge.
fn par_radix_sort(items: &mut Vec<u64>, scratch: &mut Vec<u64>) {
    let n = items.len();
    scratch.clear();
    scratch.resize(n, 0);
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

/// Stable LSD radix sort by the top 32 bits; `buf` has the same length as `items`. Items that
/// start in ascending order end ascending as whole `u64`s.
pub(crate) fn radix_sort(items: &mut [u64], buf: &mut [u64]) {
    let n = items.len();
    if n <= 64 {
        items.sort_unstable();
        return;
    }
    let mut counts = vec![[0u32; BUCKETS]; SHIFTS.len()];
    for &k in items.iter() {
        for (c, &shift) in counts.iter_mut().zip(&SHIFTS) {
            c[((k >> shift) as usize) & (BUCKETS - 1)] += 1;
        }
    }
    let mut src_is_items = true;
    for (c, &shift) in counts.iter().zip(&SHIFTS) {
        let first = ((items[0] >> shift) as usize) & (BUCKETS - 1);
        if c[first] as usize == n {
            continue; // every key has the same digit: the pass would not move anything
        }
        let mut offsets = [0u32; BUCKETS];
        let mut sum = 0u32;
        for (o, &k) in offsets.iter_mut().zip(c.iter()) {
            *o = sum;
            sum += k;
        }
        let (src, dst): (&[u64], &mut [u64]) = if src_is_items {
            (&*items, &mut *buf)
        } else {
            (&*buf, &mut *items)
        };
        for &item in src {
            let digit = ((item >> shift) as usize) & (BUCKETS - 1);
            dst[offsets[digit] as usize] = item;
            offsets[digit] += 1;
        }
        src_is_items = !src_is_items;
    }
    if !src_is_items {
        items.copy_from_slice(buf);
    }
}

/// Merges sorted `a` and `b` into `out`, in two parallel halves split by co-ranking. Items are
/// distinct (they contain the cell index), so the merge is unique.
fn par_merge(a: &[u64], b: &[u64], out: &mut [u64]) {
    let half = out.len() / 2;
    // Find i + j = half with a[..i], b[..j] exactly the first `half` outputs of the merge.
    let (mut lo, mut hi) = (half.saturating_sub(b.len()), half.min(a.len()));
    while lo < hi {
        let i = (lo + hi) / 2;
        let j = half - i;
        // Too few from a if a[i] should come before b[j - 1].
        if j > 0 && i < a.len() && a[i] <= b[j - 1] {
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

fn merge(a: &[u64], b: &[u64], out: &mut [u64]) {
    let (mut i, mut j) = (0, 0);
    for slot in out.iter_mut() {
        let take_a = j >= b.len() || (i < a.len() && a[i] <= b[j]);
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
            let keys: Vec<u64> = (0..n)
                .map(|i| {
                    // Few distinct keys, so ties are common; some use all 32 bits.
                    let q = if i % 3 == 0 {
                        (lcg(&mut seed) >> 20) as u32
                    } else {
                        (lcg(&mut seed) % 997) as u32
                    };
                    item(q, i as u32)
                })
                .collect();
            let mut reference = keys.clone();
            reference.sort_unstable();
            for alg in [SortAlgorithm::Radix, SortAlgorithm::ParallelComparison] {
                let mut v = keys.clone();
                let mut scratch = Vec::new();
                sort_items(&mut v, &mut scratch, alg);
                assert_eq!(v, reference, "{alg:?} n={n}");
            }
        }
    }
}
