//! Seeded point sets for tests and benches, one copy for every crate: the same seed gives the
//! same points everywhere. Lattices live in `tetcloud_geom::lattice` (they are a product
//! feature); this crate holds only test inputs.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tetcloud_geom::DVec3;

/// A seeded proptest configuration with `cases` cases and seed `seed` (so CI runs are
/// reproducible), overridden by the environment for longer soaks: `TETCLOUD_SOAK_CASES=N`
/// and `TETCLOUD_SOAK_SEED=S`. Failures are not persisted to files.
#[must_use]
pub fn proptest_config(cases: u32, seed: u64) -> proptest::test_runner::Config {
    let env = |name: &str| std::env::var(name).ok().and_then(|v| v.parse::<u64>().ok());
    let cases = env("TETCLOUD_SOAK_CASES").map_or(cases, |n| n as u32);
    proptest::test_runner::Config {
        cases,
        // Rejected inputs (`prop_assume!`) grow with the cases; proptest's fixed default
        // limit would abort long soaks.
        max_global_rejects: cases.saturating_mul(4).max(1024),
        rng_seed: proptest::test_runner::RngSeed::Fixed(env("TETCLOUD_SOAK_SEED").unwrap_or(seed)),
        failure_persistence: None,
        ..proptest::test_runner::Config::default()
    }
}

/// The generator every test input is drawn from.
#[must_use]
pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// `n` points uniform in the cube `offset + [-scale, scale]³`.
#[must_use]
pub fn random_points(seed: u64, n: usize, scale: f64, offset: DVec3) -> Vec<DVec3> {
    let mut r = rng(seed);
    (0..n)
        .map(|_| {
            offset
                + DVec3::new(
                    r.gen_range(-1.0..1.0),
                    r.gen_range(-1.0..1.0),
                    r.gen_range(-1.0..1.0),
                ) * scale
        })
        .collect()
}

/// `n` points on the sphere of `radius` about the origin (rounded, so nearly cospherical).
#[must_use]
pub fn sphere_points(seed: u64, n: usize, radius: f64) -> Vec<DVec3> {
    let mut r = rng(seed);
    (0..n)
        .map(|_| loop {
            let p = DVec3::new(
                r.gen_range(-1.0..1.0),
                r.gen_range(-1.0..1.0),
                r.gen_range(-1.0..1.0),
            );
            let l = p.length();
            if l > 0.1 && l < 1.0 {
                break p / l * radius;
            }
        })
        .collect()
}

/// `n` points in a thin slab: z in `[-thickness, thickness]`, x and y in `[-1, 1]`.
#[must_use]
pub fn slab_points(seed: u64, n: usize, thickness: f64) -> Vec<DVec3> {
    let mut r = rng(seed);
    (0..n)
        .map(|_| {
            DVec3::new(
                r.gen_range(-1.0..1.0),
                r.gen_range(-1.0..1.0),
                r.gen_range(-thickness..thickness),
            )
        })
        .collect()
}
