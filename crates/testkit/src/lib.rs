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

/// A synthetic particle set with a heavy-tailed density, in the unit cube: 15% of the `n`
/// points uniform (the "field"), 85% in 24 Plummer spheres (density
/// `∝ (1 + r²/a²)^(−5/2)`) with core radii `a` from `1e-3` to `3e-2` (log-uniform), masses
/// drawn log-uniformly and cut off at `10a`; centres uniform in `[0.1, 0.9]³`. The DTFE
/// density of 10,000 such points spans more than eight decades. Coordinates are rounded to
/// 6 decimals (as the shipped CSV stores them); exact duplicates may result and are the
/// loader's to merge.
#[must_use]
pub fn clustered_particles(seed: u64, n: usize) -> Vec<DVec3> {
    let mut r = rng(seed);
    let clusters: Vec<(DVec3, f64, f64)> = (0..24)
        .map(|_| {
            let c = DVec3::new(
                r.gen_range(0.1..0.9),
                r.gen_range(0.1..0.9),
                r.gen_range(0.1..0.9),
            );
            let a = 10f64.powf(r.gen_range(-3.0..-1.5));
            let mass = 10f64.powf(r.gen_range(0.0..1.5));
            (c, a, mass)
        })
        .collect();
    let total: f64 = clusters.iter().map(|c| c.2).sum();
    let n_field = n * 15 / 100;
    let round = |x: f64| (x * 1e6).round() / 1e6;
    let mut out = Vec::with_capacity(n);
    for _ in 0..n_field {
        out.push(DVec3::new(r.gen(), r.gen(), r.gen()));
    }
    while out.len() < n {
        // A cluster by mass, then a Plummer radius by inverting its cumulative mass
        // `M(<r) = r³ / (r² + a²)^(3/2)`, cut at 10a, in a uniform direction.
        let mut pick = r.gen_range(0.0..total);
        let mut k = 0;
        while k + 1 < clusters.len() && pick >= clusters[k].2 {
            pick -= clusters[k].2;
            k += 1;
        }
        let (c, a, _) = clusters[k];
        let m: f64 = r.gen_range(1e-9..1.0f64);
        let radius = a / (m.powf(-2.0 / 3.0) - 1.0).sqrt();
        if radius > 10.0 * a {
            continue;
        }
        let dir = loop {
            let d = DVec3::new(
                r.gen_range(-1.0..1.0),
                r.gen_range(-1.0..1.0),
                r.gen_range(-1.0..1.0),
            );
            if d.length_squared() <= 1.0 && d.length_squared() > 1e-6 {
                break d.normalize();
            }
        };
        out.push(c + dir * radius);
    }
    out.into_iter()
        .map(|p| DVec3::new(round(p.x), round(p.y), round(p.z)))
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
    use num_bigint::BigInt;
    use num_rational::BigRational;
    use num_traits::Zero;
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

    /// `x = m·2^e` exactly, with `m` an integer (`x` finite).
    fn decompose(x: f64) -> (BigInt, i32) {
        let bits = x.to_bits();
        let exponent = ((bits >> 52) & 0x7ff) as i32;
        let fraction = bits & ((1u64 << 52) - 1);
        let (m, e) = if exponent == 0 {
            (fraction, -1074)
        } else {
            (fraction | (1u64 << 52), exponent - 1075)
        };
        let m = BigInt::from(m);
        (if x.is_sign_negative() { -m } else { m }, e)
    }

    /// The numbers `xs` as integers times one common power of two `2^e`: `(integers, e)`.
    fn common_scale<const N: usize>(xs: [f64; N]) -> ([BigInt; N], i32) {
        let parts = xs.map(decompose);
        let e = parts
            .iter()
            .filter(|(m, _)| !m.is_zero())
            .map(|&(_, e)| e)
            .min()
            .unwrap_or(0);
        (
            parts.map(|(m, k)| {
                if m.is_zero() {
                    m
                } else {
                    m << (k - e) as usize
                }
            }),
            e,
        )
    }

    fn det3_int(r: &[[BigInt; 3]; 3]) -> BigInt {
        &r[0][0] * (&r[1][1] * &r[2][2] - &r[1][2] * &r[2][1])
            - &r[0][1] * (&r[1][0] * &r[2][2] - &r[1][2] * &r[2][0])
            + &r[0][2] * (&r[1][0] * &r[2][1] - &r[1][1] * &r[2][0])
    }

    /// The exact gradient of the linear interpolant of `f` on the tetrahedron `p` (both taken
    /// exactly as the rationals they are): solves `(p_i − p_0)·g = f_i − f_0`, `i = 1..3`, by
    /// Cramer's rule, in integers (every coordinate and value scaled by a common power of
    /// two), with one rational division at the end. `None` for a flat tetrahedron.
    #[must_use]
    pub fn tet_gradient(p: [DVec3; 4], f: [f64; 4]) -> Option<[Q; 3]> {
        let coords: [f64; 12] = std::array::from_fn(|k| p[k / 3][k % 3]);
        let (c, ep) = common_scale(coords);
        let (v, ef) = common_scale(f);
        let rows: [[BigInt; 3]; 3] =
            std::array::from_fn(|i| std::array::from_fn(|a| &c[3 * (i + 1) + a] - &c[a]));
        let rhs: [BigInt; 3] = std::array::from_fn(|i| &v[i + 1] - &v[0]);
        let det = det3_int(&rows);
        if det.is_zero() {
            return None;
        }
        // g = N / det · 2^(ef − ep): the rows carry 2^ep, the right-hand side 2^ef.
        let shift = ef - ep;
        Some(std::array::from_fn(|col| {
            let mut m = rows.clone();
            for (r, row) in m.iter_mut().enumerate() {
                row[col] = rhs[r].clone();
            }
            let n = det3_int(&m);
            if shift >= 0 {
                Q::new(n << shift as usize, det.clone())
            } else {
                Q::new(n, det.clone() << (-shift) as usize)
            }
        }))
    }

    /// The same gradient by rational Cramer's rule, written the obvious way (slow: every
    /// operation reduces a fraction); checks [`tet_gradient`]'s integer scaling.
    #[must_use]
    pub fn tet_gradient_rational(p: [DVec3; 4], f: [f64; 4]) -> Option<[Q; 3]> {
        let p: Vec<[Q; 3]> = p.iter().map(|&x| qv(x)).collect();
        let rows: [[Q; 3]; 3] = std::array::from_fn(|i| sub(&p[i + 1], &p[0]));
        let rhs: [Q; 3] = std::array::from_fn(|i| q(f[i + 1]) - q(f[0]));
        let det = det3(&rows);
        if det.is_zero() {
            return None;
        }
        Some(std::array::from_fn(|col| {
            let mut m = rows.clone();
            for (r, row) in m.iter_mut().enumerate() {
                row[col] = rhs[r].clone();
            }
            det3(&m) / &det
        }))
    }

    /// `x` as a nearby `f64` (`NaN` if it has none).
    #[must_use]
    pub fn to_f64(x: &Q) -> f64 {
        use num_traits::ToPrimitive;
        x.to_f64().unwrap_or(f64::NAN)
    }
}

#[cfg(test)]
mod tests {
    use super::exact::{q, tet_gradient, tet_gradient_rational};
    use super::random_points;
    use tetcloud_geom::DVec3;

    #[test]
    fn integer_and_rational_gradients_agree() {
        // Mixed scales, subnormals, zeros and negative values.
        let cases: Vec<([DVec3; 4], [f64; 4])> = vec![
            (
                [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
                [1.0, 2.0, 3.0, 4.0],
            ),
            (
                [
                    DVec3::new(1e-300, 0.0, 0.0),
                    DVec3::new(1.0, 1e-310, 0.0),
                    DVec3::new(0.0, 1.0, 5e-324),
                    DVec3::new(0.1, 0.2, 1e10),
                ],
                [0.0, -1e-320, 3.5, 1e300],
            ),
        ];
        let mut all = cases;
        for s in 0..20u64 {
            let p = random_points(s, 4, 10f64.powi(s as i32 - 10), DVec3::splat(s as f64));
            let f = random_points(s + 100, 2, 1.0, DVec3::ZERO);
            all.push(([p[0], p[1], p[2], p[3]], [f[0].x, f[0].y, f[1].x, f[1].y]));
        }
        for (p, f) in all {
            assert_eq!(
                tet_gradient(p, f),
                tet_gradient_rational(p, f),
                "{p:?} {f:?}"
            );
        }
        // The unit tet's gradient of 1 + x + 2y + 3z, exactly.
        let g = tet_gradient(
            [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
            [1.0, 2.0, 3.0, 4.0],
        );
        assert_eq!(g, Some([q(1.0), q(2.0), q(3.0)]));
        assert_eq!(tet_gradient([DVec3::ZERO; 4], [0.0; 4]), None);
    }
}
