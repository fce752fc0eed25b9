//! Inputs that the hostile-input checks (`crates/hostile`, the `points` fuzz target and its
//! proptest equivalent) found failing, kept as named tests.

use tetcloud_delaunay::{check_delaunay, check_topology, triangulate};
use tetcloud_geom::DVec3;

fn bits(p: [u64; 3]) -> DVec3 {
    DVec3::from_array(p.map(f64::from_bits))
}

/// Four nearly coplanar points at 1e8 (exact volume 2.8e-6 against coordinates of 1e8): the
/// tetrahedron is right, but `check_delaunay`'s float volume sum used to call it an overlap
/// (`Volume { tets: 3.8e7, hull: 2.2e7 }`), its tolerance scaled by the noisy volumes
/// themselves instead of by the rounding error's bound.
#[test]
fn volume_check_of_a_flat_tet_at_1e8() {
    let points = vec![
        bits([4730986895511650304, 4726483295884279808, 4530839991990218125]),
        bits([4738316373166391296, 4737168216739020800, 4541027782865676528]),
        bits([4726550404748279808, 4726483295884279808, 4726483295884279808]),
        bits([4726483295884279808, 0, 0]),
    ];
    let tri = triangulate(points).expect("four affinely independent points");
    assert_eq!(tri.mesh.num_tets(), 1);
    check_topology(&tri.mesh).expect("topology");
    check_delaunay(&tri.mesh).expect("a single positive tetrahedron is valid");
}
