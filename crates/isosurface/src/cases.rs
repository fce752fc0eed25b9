//! The marching-tetrahedra case table.
//!
//! A tetrahedron's vertices are classified *above* (`f ≥ c`, bit `i` of the case set) or
//! *below* (`f < c`). The level set crosses exactly the edges whose ends differ: three edges
//! around a lone vertex (a triangle) or four edges between two pairs (a quadrilateral, split
//! into two triangles along a fixed diagonal). The quadrilateral's diagonal lies inside the
//! tetrahedron, so the choice never has to agree with a neighbour.
//!
//! Triangles are listed counter-clockwise seen from the above side, so their right-hand normal
//! points towards increasing `f` — for a *positively oriented* tetrahedron (see
//! `tetcloud_geom`). The sign is combinatorial: moving the crossing points inside their open
//! edges, or the tetrahedron among positive ones, never flattens a triangle, so the orientation
//! found on the reference tetrahedron holds for all (the table was derived on the reference
//! tetrahedron `0, X, Y, Z` and the test below re-derives it on random ones).

/// The six edges of a tetrahedron as pairs of vertex slots.
pub(crate) const EDGES: [[usize; 2]; 6] = [[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]];

/// Number of triangles for each case (bit `i` set: vertex `i` is above).
pub(crate) const TRIANGLE_COUNT: [u8; 16] = [0, 1, 1, 2, 1, 2, 2, 1, 1, 2, 2, 1, 2, 1, 1, 0];

/// The triangles of each case, as indices into [`EDGES`] (unused entries are zero).
pub(crate) const TRIANGLES: [[[u8; 3]; 2]; 16] = [
    [[0, 0, 0], [0, 0, 0]], // 0000
    [[0, 2, 1], [0, 0, 0]], // 0001
    [[0, 3, 4], [0, 0, 0]], // 0010
    [[1, 3, 4], [1, 4, 2]], // 0011
    [[1, 5, 3], [0, 0, 0]], // 0100
    [[0, 2, 5], [0, 5, 3]], // 0101
    [[0, 1, 5], [0, 5, 4]], // 0110
    [[2, 5, 4], [0, 0, 0]], // 0111
    [[2, 4, 5], [0, 0, 0]], // 1000
    [[0, 4, 5], [0, 5, 1]], // 1001
    [[0, 3, 5], [0, 5, 2]], // 1010
    [[1, 3, 5], [0, 0, 0]], // 1011
    [[1, 2, 4], [1, 4, 3]], // 1100
    [[0, 4, 3], [0, 0, 0]], // 1101
    [[0, 1, 2], [0, 0, 0]], // 1110
    [[0, 0, 0], [0, 0, 0]], // 1111
];

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use tetcloud_geom::{simplex::tet_gradient, DVec3};

    fn point() -> impl Strategy<Value = DVec3> {
        (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64).prop_map(|(x, y, z)| DVec3::new(x, y, z))
    }

    #[test]
    fn every_crossed_edge_is_used_and_no_other() {
        for case in 0..16usize {
            let above = |v: usize| case >> v & 1 == 1;
            let mut used = [false; 6];
            for tri in &TRIANGLES[case][..TRIANGLE_COUNT[case] as usize] {
                for &e in tri {
                    used[e as usize] = true;
                }
            }
            for (e, [a, b]) in EDGES.iter().enumerate() {
                assert_eq!(used[e], above(*a) != above(*b), "case {case:04b} edge {e}");
            }
        }
    }

    proptest! {
        #![proptest_config(tetcloud_testkit::proptest_config(256, 0x15_0ca5e))]

        /// On random positive tetrahedra with random values, every triangle's normal points
        /// along the gradient of the linear interpolant.
        #[test]
        fn triangles_face_increasing_values(
            p in [point(), point(), point(), point()],
            f in [-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64],
            c in -0.9..0.9f64,
        ) {
            let vol = (p[1] - p[0]).cross(p[2] - p[0]).dot(p[3] - p[0]);
            prop_assume!(vol.abs() > 1e-3);
            // Make the tetrahedron positive by swapping two vertices.
            let (p, f) = if vol > 0.0 { (p, f) } else {
                ([p[1], p[0], p[2], p[3]], [f[1], f[0], f[2], f[3]])
            };
            let case = (0..4).fold(0, |m, i| m | (usize::from(f[i] >= c) << i));
            prop_assume!(f.iter().all(|&x| (x - c).abs() > 1e-3));
            let g = tet_gradient(p, f).expect("not flat");
            let cross = |[a, b]: [usize; 2]| {
                let t = (c - f[a]) / (f[b] - f[a]);
                p[a] + (p[b] - p[a]) * t
            };
            for tri in &TRIANGLES[case][..TRIANGLE_COUNT[case] as usize] {
                let q = tri.map(|e| cross(EDGES[e as usize]));
                let n = (q[1] - q[0]).cross(q[2] - q[0]);
                prop_assert!(n.dot(g) > 0.0, "case {case:04b}");
            }
        }
    }
}
