//! Spatially coherent numbering: items sorted by the Morton code of a representative point
//! (a centroid), so that mesh neighbours mostly sit near each other in memory. Both ordering
//! methods keep their per-cell data in this order; the orders they return are unaffected
//! except through documented, deterministic tie-breaks.

use rayon::prelude::*;
use tetcloud_geom::DVec3;

/// Indices `0..n` sorted by the Morton code of `point(i)` in the box `[lo, hi]`, then by index
/// (deterministic, whatever the threads).
pub(crate) fn morton_order(
    n: usize,
    lo: DVec3,
    hi: DVec3,
    point: impl Fn(usize) -> DVec3 + Sync,
) -> Vec<u32> {
    /// Spreads the low 21 bits of `x` to every third bit.
    fn spread(x: u64) -> u64 {
        let mut x = x & 0x1f_ffff;
        x = (x | x << 32) & 0x1f00000000ffff;
        x = (x | x << 16) & 0x1f0000ff0000ff;
        x = (x | x << 8) & 0x100f00f00f00f00f;
        x = (x | x << 4) & 0x10c30c30c30c30c3;
        (x | x << 2) & 0x1249249249249249
    }
    let extent = hi - lo;
    let scale = DVec3::select(
        extent.cmpgt(DVec3::ZERO),
        DVec3::splat(2_097_151.0) / extent,
        DVec3::ZERO,
    );
    let mut codes: Vec<(u64, u32)> = (0..n)
        .into_par_iter()
        .map(|i| {
            // Saturating casts; a NaN coordinate would give 0.
            let q = ((point(i) - lo) * scale).clamp(DVec3::ZERO, DVec3::splat(2_097_151.0));
            let code = spread(q.x as u64) | spread(q.y as u64) << 1 | spread(q.z as u64) << 2;
            (code, i as u32)
        })
        .collect();
    codes.par_sort_unstable();
    codes.into_par_iter().map(|(_, i)| i).collect()
}
