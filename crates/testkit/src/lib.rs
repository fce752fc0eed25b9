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

/// Exact rational arithmetic on `f64` input, for oracles (every `f64` is a rational).
pub mod exact {
    use num_rational::BigRational;
    use tetcloud_geom::DVec3;

    /// An exact rational.
    pub type Q = BigRational;

    /// `x` exactly.
    #[must_use]
    pub fn q(x: f64) -> Q {
        Q::from_float(x).expect("finite")
    }

    /// `p` exactly.
    #[must_use]
    pub fn qv(p: DVec3) -> [Q; 3] {
        [q(p.x), q(p.y), q(p.z)]
    }

    /// `a − b`.
    #[must_use]
    pub fn sub(a: &[Q; 3], b: &[Q; 3]) -> [Q; 3] {
        [&a[0] - &b[0], &a[1] - &b[1], &a[2] - &b[2]]
    }

    /// `a · b`.
    #[must_use]
    pub fn dot(a: &[Q; 3], b: &[Q; 3]) -> Q {
        &a[0] * &b[0] + &a[1] * &b[1] + &a[2] * &b[2]
    }

    /// The determinant of the rows `r`.
    #[must_use]
    pub fn det3(r: &[[Q; 3]; 3]) -> Q {
        &r[0][0] * (&r[1][1] * &r[2][2] - &r[1][2] * &r[2][1])
            - &r[0][1] * (&r[1][0] * &r[2][2] - &r[1][2] * &r[2][0])
            + &r[0][2] * (&r[1][0] * &r[2][1] - &r[1][1] * &r[2][0])
    }

    /// The exact circumcentre of a non-flat tetrahedron: solves
    /// `2(p_i − p_0)·C = |p_i|² − |p_0|²` by Cramer's rule.
    #[must_use]
    pub fn circumcenter(p: [DVec3; 4]) -> [Q; 3] {
        let p: Vec<[Q; 3]> = p.iter().map(|&x| qv(x)).collect();
        let two = q(2.0);
        let rows: [[Q; 3]; 3] = std::array::from_fn(|i| {
            let d = sub(&p[i + 1], &p[0]);
            [&two * &d[0], &two * &d[1], &two * &d[2]]
        });
        let rhs: [Q; 3] = std::array::from_fn(|i| dot(&p[i + 1], &p[i + 1]) - dot(&p[0], &p[0]));
        let det = det3(&rows);
        std::array::from_fn(|col| {
            let mut m = rows.clone();
            for (r, row) in m.iter_mut().enumerate() {
                row[col] = rhs[r].clone();
            }
            det3(&m) / &det
        })
    }
}
