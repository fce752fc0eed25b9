//! Predicates against exact integer arithmetic (`i128`) on small integer coordinates, which
//! are exactly representable and maximally degenerate, scaled by powers of two (exact) to
//! reach huge and tiny magnitudes.

use super::*;
use proptest::prelude::*;

fn det3(m: [[i128; 3]; 3]) -> i128 {
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}

fn det4(m: [[i128; 4]; 4]) -> i128 {
    (0..4)
        .map(|c| {
            let minor: Vec<[i128; 3]> = (1..4)
                .map(|r| {
                    let mut row = [0; 3];
                    let mut k = 0;
                    for (j, &v) in m[r].iter().enumerate() {
                        if j != c {
                            row[k] = v;
                            k += 1;
                        }
                    }
                    row
                })
                .collect();
            let s = if c % 2 == 0 { 1 } else { -1 };
            s * m[0][c] * det3([minor[0], minor[1], minor[2]])
        })
        .sum()
}

fn exact_orient(p: [[i64; 3]; 4]) -> i128 {
    let d = |i: usize, k: usize| i128::from(p[i][k] - p[0][k]);
    det3([
        [d(1, 0), d(1, 1), d(1, 2)],
        [d(2, 0), d(2, 1), d(2, 2)],
        [d(3, 0), d(3, 1), d(3, 2)],
    ])
}

/// Lifted determinant relative to e with an optional per-point lift perturbation:
/// rows [a−e, |a−e|²·big + pert] for a..d. Positive means e is inside for a *negative*
/// (our convention) tetrahedron, i.e. the sign of robust's raw insphere.
fn exact_lifted(p: [[i64; 3]; 5], big: i128, pert: [i128; 5]) -> i128 {
    // Use the 5x5 form via 4x4 relative to e: lift_i = |p_i − e|² + (pert_i − pert_e) works
    // because |p_i|² − |p_i − e|² is affine in p_i (a column combination).
    let mut m = [[0i128; 4]; 4];
    for i in 0..4 {
        let d: Vec<i128> = (0..3).map(|k| i128::from(p[i][k] - p[4][k])).collect();
        m[i] = [
            d[0],
            d[1],
            d[2],
            (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) * big + pert[i] - pert[4],
        ];
    }
    det4(m)
}

/// Swaps the first two points if the first four are negatively oriented.
fn positive(mut p: [[i64; 3]; 5]) -> [[i64; 3]; 5] {
    if exact_orient([p[0], p[1], p[2], p[3]]) < 0 {
        p.swap(0, 1);
    }
    p
}

fn to_vec(p: [i64; 3], scale: f64, shift: f64) -> DVec3 {
    DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64) * scale + DVec3::splat(shift)
}

fn sgn(v: i128) -> Orientation {
    match v.signum() {
        1 => Orientation::Positive,
        -1 => Orientation::Negative,
        _ => Orientation::Zero,
    }
}

/// The sign of `x` as −1, 0 or 1 (`f64::signum` maps ±0 to ±1).
fn sign(x: f64) -> f64 {
    if x == 0.0 {
        0.0
    } else {
        x.signum()
    }
}

fn small_point(r: i64) -> impl Strategy<Value = [i64; 3]> {
    [-r..=r, -r..=r, -r..=r]
}

proptest! {
    #![proptest_config(tetcloud_testkit::proptest_config(4000, 0x9e0_0001))]

    #[test]
    fn orient3d_is_exact(p in [small_point(3), small_point(3), small_point(3), small_point(3)],
                         exp in -12i32..12) {
        let s = 2f64.powi(exp * 25);
        let v: Vec<DVec3> = p.iter().map(|&q| to_vec(q, s, 0.0)).collect();
        prop_assert_eq!(orient3d(v[0], v[1], v[2], v[3]), sgn(exact_orient(p)));
    }

    #[test]
    fn insphere_is_exact(p in [small_point(2), small_point(2), small_point(2), small_point(2), small_point(2)],
                         exp in -7i32..7) {
        let p = positive(p);
        prop_assume!(exact_orient([p[0], p[1], p[2], p[3]]) != 0);
        let s = 2f64.powi(exp * 25);
        let v: Vec<DVec3> = p.iter().map(|&q| to_vec(q, s, 0.0)).collect();
        let raw = exact_lifted(p, 1, [0; 5]);
        let expected = match raw.signum() { -1 => SphereSide::Inside, 1 => SphereSide::Outside, _ => SphereSide::On };
        prop_assert_eq!(insphere(v[0], v[1], v[2], v[3], v[4]), expected);
    }

    /// SoS equals the sign of the determinant with lifts raised by B^(rank position),
    /// B large enough that each level dominates all lower ones combined.
    #[test]
    fn insphere_sos_matches_explicit_perturbation(
        p in [small_point(2), small_point(2), small_point(2), small_point(2), small_point(2)],
        rank in Just([0u32, 1, 2, 3, 4]).prop_shuffle(),
        shift in prop_oneof![Just(0.0), Just(1e6), Just(-3.0)],
    ) {
        let p = positive(p);
        prop_assume!(exact_orient([p[0], p[1], p[2], p[3]]) != 0);
        let b: i128 = 1 << 20;
        let pert: [i128; 5] = std::array::from_fn(|i| b.pow(rank[i]));
        let raw = exact_lifted(p, b.pow(5), pert);
        prop_assert!(raw != 0);
        let expected = if raw < 0 { SphereSide::Inside } else { SphereSide::Outside };
        let v: [DVec3; 5] = std::array::from_fn(|i| to_vec(p[i], 1.0, shift));
        prop_assert_eq!(insphere_sos(v, rank), expected);
    }

    /// The float filter never disagrees with the fully adaptive predicate, on points that
    /// are nearly (not exactly) coplanar / cospherical after rounding.
    #[test]
    fn filter_agrees_with_robust_near_degeneracy(
        p in [small_point(8), small_point(8), small_point(8), small_point(8), small_point(8)],
        noise in proptest::collection::vec(-1e-12f64..1e-12, 15),
    ) {
        let v: Vec<DVec3> = (0..5).map(|i| to_vec(p[i], 0.1, 0.0)
            + DVec3::new(noise[3 * i], noise[3 * i + 1], noise[3 * i + 2])).collect();
        let expected = -robust::orient3d(coord(v[0]), coord(v[1]), coord(v[2]), coord(v[3]));
        prop_assert_eq!(orient3d(v[0], v[1], v[2], v[3]), sign_of(expected));
        let ins = robust::insphere(coord(v[0]), coord(v[1]), coord(v[2]), coord(v[3]), coord(v[4]));
        prop_assert_eq!(sign(insphere_raw(v[0], v[1], v[2], v[3], v[4])), sign(ins));
    }
}

proptest! {
    #![proptest_config(tetcloud_testkit::proptest_config(3000, 0x9e0_0002))]

    /// Decimal grids (`i/49` rounded): exact differences too wide for 128-bit integers go
    /// through the 384-bit stage, which must agree with robust's expansion arithmetic.
    #[test]
    fn wide_integer_stage_agrees_with_robust(
        p in [small_point(49), small_point(49), small_point(49), small_point(49), small_point(49)],
        denominator in prop_oneof![Just(49.0), Just(10.0), Just(3.0), Just(1e3)],
        shift in prop_oneof![Just(0.0), Just(0.5), Just(7.0)],
    ) {
        let v: Vec<DVec3> = p.iter().map(|&q| to_vec(q, 1.0, 0.0) / denominator + DVec3::splat(shift)).collect();
        let o = robust::orient3d(coord(v[0]), coord(v[1]), coord(v[2]), coord(v[3]));
        prop_assert_eq!(sign(orient3d_raw(v[0], v[1], v[2], v[3])), sign(o));
        let i = robust::insphere(coord(v[0]), coord(v[1]), coord(v[2]), coord(v[3]), coord(v[4]));
        prop_assert_eq!(sign(insphere_raw(v[0], v[1], v[2], v[3], v[4])), sign(i));
    }

    /// Boxes stay exactly cospherical after rounding: the exact stages must return zero.
    #[test]
    fn rounded_boxes_are_exactly_cospherical(lo in small_point(40), size in [1i64..5, 1i64..5, 1i64..5]) {
        let c = |i: usize, k: usize| (lo[k] + if i >> k & 1 == 1 { size[k] } else { 0 }) as f64 / 49.0;
        let corner = |i: usize| DVec3::new(c(i, 0), c(i, 1), c(i, 2));
        prop_assert_eq!(insphere_raw(corner(0), corner(1), corner(2), corner(4), corner(7)), 0.0);
        prop_assert_eq!(orient3d_raw(corner(0), corner(1), corner(2), corner(3)), 0.0);
    }
}

proptest! {
    #![proptest_config(tetcloud_testkit::proptest_config(3000, 0x9e0_0003))]

    /// The static box filter answers exactly like the full chain, on near-degenerate and
    /// exactly degenerate points (small integers plus tiny noise, or none), at any scale.
    #[test]
    fn static_box_filter_agrees_with_insphere(
        p in [small_point(3), small_point(3), small_point(3), small_point(3), small_point(3)],
        noise in proptest::collection::vec(prop_oneof![Just(0.0), -1e-13f64..1e-13], 15),
        exp in -20i32..20,
    ) {
        let p = positive(p);
        prop_assume!(exact_orient([p[0], p[1], p[2], p[3]]) != 0);
        let s = 2f64.powi(exp * 5);
        let v: Vec<DVec3> = (0..5).map(|i| (to_vec(p[i], 1.0, 0.0)
            + DVec3::new(noise[3 * i], noise[3 * i + 1], noise[3 * i + 2])) * s).collect();
        let (lo, hi) = v.iter().fold((v[0], v[0]), |(lo, hi), &q| (lo.min(q), hi.max(q)));
        let filter = InsphereFilter::for_extent((hi - lo).max_element());
        prop_assert_eq!(filter.insphere(v[0], v[1], v[2], v[3], v[4]), insphere(v[0], v[1], v[2], v[3], v[4]));
    }
}

/// The case a CI run found (the test compared `f64::signum`, which maps 0 to 1): repeated
/// points on an `i/49` grid give exact zeros through the wide stage.
#[test]
fn repeated_points_on_a_decimal_grid_are_exactly_degenerate() {
    let a = DVec3::new(7.0, -19.0, -15.0) / 49.0;
    assert_eq!(orient3d_raw(DVec3::ZERO, a, DVec3::ZERO, DVec3::ZERO), 0.0);
    assert_eq!(
        insphere_raw(DVec3::ZERO, a, DVec3::ZERO, DVec3::ZERO, DVec3::ZERO),
        0.0
    );
    assert_eq!(
        orient3d(DVec3::ZERO, a, DVec3::ZERO, DVec3::ZERO),
        Orientation::Zero
    );
}

#[test]
fn static_box_filter_never_decides_out_of_range() {
    let t = [
        DVec3::ZERO,
        DVec3::X,
        DVec3::Y,
        DVec3::Z,
        DVec3::splat(0.25),
    ];
    for extent in [0.0, 1e-80, 1e80, f64::INFINITY, f64::NAN] {
        let f = InsphereFilter::for_extent(extent);
        assert_eq!(f.insphere(t[0], t[1], t[2], t[3], t[4]), SphereSide::Inside);
    }
}

#[test]
fn shift_by_1e6_keeps_lattice_degeneracy_exact() {
    // Eight cube corners translated far away stay exactly cospherical.
    let s = DVec3::splat(1e6);
    let c = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z].map(|p| p + s);
    assert_eq!(
        insphere(c[0], c[1], c[2], c[3], DVec3::ONE + s),
        SphereSide::On
    );
}

#[test]
fn collinear_is_exact() {
    let a = DVec3::new(0.1, 0.2, 0.3);
    assert!(collinear(a, a * 2.0, a * 4.0));
    let c = a * 4.0;
    let nudged = DVec3::new(c.x, c.y, f64::from_bits(c.z.to_bits() + 1));
    assert!(!collinear(a, a * 2.0, nudged));
}
