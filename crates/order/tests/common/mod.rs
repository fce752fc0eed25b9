//! Mesh generators shared by the tests and benches: lattices (Kuhn and 5-tet splits), brute
//! force Delaunay of small point sets, adjacency from tets, and an exact rational oracle for
//! power distances.
#![allow(dead_code, missing_docs, unused_imports)] // each test binary uses a subset

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use tetcloud_geom::{insphere, orient3d, DVec3, Orientation, SphereSide, TetMesh, NO_NEIGHBOR};

/// The views the order bench and `examples/order_timing.rs` time: an eye outside the unit
/// cube, one inside it, and an orthographic direction.
pub fn timing_views() -> [(&'static str, tetcloud_order::View); 3] {
    use tetcloud_order::View;
    [
        (
            "outside",
            View::Perspective {
                eye: DVec3::new(3.0, 2.0, 2.5),
            },
        ),
        (
            "inside",
            View::Perspective {
                eye: DVec3::new(0.1, -0.2, 0.05),
            },
        ),
        (
            "ortho",
            View::Orthographic {
                direction: DVec3::new(-0.3, 1.0, -0.4),
            },
        ),
    ]
}

/// Fills `neighbors` by matching faces; tets must already be positive.
pub fn with_adjacency(points: Vec<DVec3>, tets: Vec<[u32; 4]>) -> TetMesh {
    TetMesh::from_tets(points, tets)
}

/// Makes `tet` positively oriented by swapping two vertices if needed.
pub fn positive(points: &[DVec3], mut tet: [u32; 4]) -> [u32; 4] {
    let p = |k: usize| points[tet[k] as usize];
    if orient3d(p(0), p(1), p(2), p(3)) == Orientation::Negative {
        tet.swap(2, 3);
    }
    tet
}

/// `n` cubes per axis, each split into the 6 Kuhn tets around its main diagonal. Delaunay
/// (every cube's corners are cospherical) and massively tied.
pub fn kuhn_lattice(n: [usize; 3], spacing: DVec3, origin: DVec3) -> TetMesh {
    tetcloud_geom::lattice::kuhn_lattice(n, spacing, origin)
}

/// `n` cubes per axis, each split into 5 tets. Delaunay too.
pub fn five_tet_lattice(n: [usize; 3], spacing: DVec3, origin: DVec3) -> TetMesh {
    tetcloud_geom::lattice::five_tet_lattice(n, spacing, origin)
}

/// Delaunay tetrahedralization by brute force: every 4-subset that is not flat and whose
/// circumsphere has no point strictly inside. Correct for points in general position (no 5
/// cospherical); `None` for cospherical input, or if the result does not tile the convex hull
/// ([`tiles_the_hull`], checked exactly).
pub fn brute_delaunay(points: Vec<DVec3>) -> Option<TetMesh> {
    let n = points.len();
    let mut tets = Vec::new();
    for a in 0..n {
        for b in a + 1..n {
            for c in b + 1..n {
                for d in c + 1..n {
                    let t = [a as u32, b as u32, c as u32, d as u32];
                    let p = |k: usize| points[t[k] as usize];
                    let o = orient3d(p(0), p(1), p(2), p(3));
                    if o == Orientation::Zero {
                        continue;
                    }
                    let t = positive(&points, t);
                    let q = |k: usize| points[t[k] as usize];
                    let mut empty = true;
                    for (e, &pe) in points.iter().enumerate() {
                        if t.contains(&(e as u32)) {
                            continue;
                        }
                        match insphere(q(0), q(1), q(2), q(3), pe) {
                            SphereSide::Inside => {
                                empty = false;
                                break;
                            }
                            SphereSide::On => return None,
                            SphereSide::Outside => {}
                        }
                    }
                    if empty {
                        tets.push(t);
                    }
                }
            }
        }
    }
    let mesh = with_adjacency(points, tets);
    tiles_the_hull(&mesh).then_some(mesh)
}

/// Whether the positively oriented tets of `mesh` tile the convex hull of its points, checked
/// exactly: every point is a vertex of some tet; every face belongs to one or two tets; the
/// two tets of a shared face lie on opposite sides of its plane; and every face of only one
/// tet has all points on that tet's side of its plane or on it (a hull face). Then the number
/// of tets covering a point is the same everywhere inside the hull (it changes only across
/// faces, and crossing a shared face leaves one tet and enters one), and it is one next to a
/// hull face: a tiling.
pub fn tiles_the_hull(mesh: &TetMesh) -> bool {
    let opposite = |o: Orientation| match o {
        Orientation::Negative => Orientation::Positive,
        Orientation::Zero => Orientation::Zero,
        Orientation::Positive => Orientation::Negative,
    };
    use std::collections::HashMap;
    let mut used = vec![false; mesh.points.len()];
    let mut faces: HashMap<[u32; 3], Vec<(usize, usize)>> = HashMap::new();
    for (t, tet) in mesh.tets.iter().enumerate() {
        let p = mesh.tet_points(t);
        if orient3d(p[0], p[1], p[2], p[3]) != Orientation::Positive {
            return false;
        }
        for &v in tet {
            used[v as usize] = true;
        }
        for i in 0..4 {
            let mut key = mesh.face_vertices(t, i);
            key.sort_unstable();
            faces.entry(key).or_default().push((t, i));
        }
    }
    if used.contains(&false) {
        return false;
    }
    for (key, owners) in &faces {
        let [a, b, c] = key.map(|v| mesh.points[v as usize]);
        // The side of the plane (a, b, c) that the vertex opposite face i of tet t is on.
        let side =
            |&(t, i): &(usize, usize)| orient3d(a, b, c, mesh.points[mesh.tets[t][i] as usize]);
        match owners.as_slice() {
            [one] => {
                let inside = side(one);
                if mesh
                    .points
                    .iter()
                    .any(|&q| orient3d(a, b, c, q) == opposite(inside))
                {
                    return false;
                }
            }
            [x, y] => {
                let (sx, sy) = (side(x), side(y));
                if sx == Orientation::Zero || sx != opposite(sy) {
                    return false;
                }
            }
            _ => return false,
        }
    }
    true
}

pub use tetcloud_testkit::{random_points, rng, slab_points, sphere_points};

/// Interior faces `(tet, local face, neighbour)` with `tet < neighbour`.
pub fn interior_faces(mesh: &TetMesh) -> Vec<(usize, usize, usize)> {
    let mut out = Vec::new();
    for (t, row) in mesh.neighbors.iter().enumerate() {
        for (i, &n) in row.iter().enumerate() {
            if n != NO_NEIGHBOR && (n as usize) > t {
                out.push((t, i, n as usize));
            }
        }
    }
    out
}

/// Viewpoints for a mesh: outside near and far, inside (a tet centroid), on a face's plane
/// (a point of the plane through an interior face), and a vertex.
pub fn eyes(mesh: &TetMesh, seed: u64) -> Vec<DVec3> {
    let mut r = rng(seed);
    let (lo, hi) = mesh.points.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    );
    let c = (lo + hi) * 0.5;
    let size = (hi - lo).max_element().max(1e-300);
    let dir = |r: &mut ChaCha8Rng| {
        DVec3::new(
            r.gen_range(-1.0..1.0),
            r.gen_range(-1.0..1.0),
            r.gen_range(-1.0..1.0),
        )
        .normalize_or(DVec3::X)
    };
    let mut out = vec![
        c + dir(&mut r) * size * 1.5,
        c + dir(&mut r) * size * 1e6,
        c + dir(&mut r) * size * 0.1,
    ];
    if !mesh.tets.is_empty() {
        let t = r.gen_range(0..mesh.tets.len());
        out.push(mesh.tet_points(t).iter().copied().sum::<DVec3>() * 0.25);
        let f = interior_faces(mesh);
        if let Some(&(t, i, _)) = f.get(r.gen_range(0..f.len().max(1)).min(f.len().max(1) - 1)) {
            let [a, b, cc] = mesh.face_vertices(t, i).map(|v| mesh.points[v as usize]);
            // a + (b − a) * 2 lies on the face's line, so on its plane, when exact; the
            // vertex a itself always does.
            out.push(a);
            out.push(b + (b - cc));
        }
        out.push(mesh.points[r.gen_range(0..mesh.points.len())]);
    }
    out
}

pub fn directions(seed: u64) -> Vec<DVec3> {
    let mut r = rng(seed);
    let mut out = vec![DVec3::X, -DVec3::Z, DVec3::new(1.0, 1.0, 1.0)];
    for _ in 0..3 {
        out.push(DVec3::new(
            r.gen_range(-1.0..1.0),
            r.gen_range(-1.0..1.0),
            r.gen_range(-1.0..1.0),
        ));
    }
    out
}
