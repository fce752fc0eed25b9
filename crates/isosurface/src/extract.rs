//! One isovalue: classify, triangulate each crossed tetrahedron by the case table, weld the
//! crossing points by mesh edge, place them.

use rayon::prelude::*;
use tetcloud_geom::{DVec3, TetMesh};

use crate::cases::{EDGES, TRIANGLES, TRIANGLE_COUNT};

/// The surface of one isovalue before normals.
pub(crate) struct LevelSurface {
    /// Crossing points.
    pub(crate) positions: Vec<DVec3>,
    /// The vertex gradients interpolated to each crossing point.
    pub(crate) gradients: Vec<DVec3>,
    /// The mesh edge `[lo, hi]` (`lo < hi`) each crossing lies on; `[b, b]` once a tie at
    /// mesh vertex `b` is collapsed.
    pub(crate) edges: Vec<[u32; 2]>,
    /// The mesh vertex a crossing coincides with exactly (its value equals the isovalue).
    pub(crate) pinned: Vec<Option<u32>>,
    /// Triangles, oriented towards increasing values.
    pub(crate) triangles: Vec<[u32; 3]>,
    /// The tetrahedron each triangle comes from.
    pub(crate) tets: Vec<u32>,
}

/// The key of the mesh edge between `a` and `b`: the smaller id in the high half, so keys
/// sort by the smaller id, then the larger.
#[inline]
fn edge_key(a: u32, b: u32) -> u64 {
    (u64::from(a.min(b)) << 32) | u64::from(a.max(b))
}

/// The case of tetrahedron `tet`: bit `i` set when vertex `i` is *above*, `f ≥ c` (the tie
/// rule: a value equal to the isovalue counts as above).
#[inline]
pub(crate) fn case_of(values: &[f64], tet: &[u32; 4], c: f64) -> usize {
    (0..4).fold(0, |m, i| {
        m | (usize::from(values[tet[i] as usize] >= c) << i)
    })
}

/// Where the level `c` crosses the edge from `lo` to `hi` (ids `lo < hi`, values on opposite
/// sides of the tie rule): the parameter `t` from `lo`, the point, and which end it is
/// exactly, if any. Always computed from the smaller id, so every tetrahedron sharing the
/// edge gets the same bits.
#[inline]
pub(crate) fn crossing(
    p: [DVec3; 2],
    f: [f64; 2],
    g: [DVec3; 2],
    c: f64,
) -> (DVec3, DVec3, Option<usize>) {
    // Only the end that is above can hold the isovalue itself.
    if f[0] == c {
        return (p[0], g[0], Some(0));
    }
    if f[1] == c {
        return (p[1], g[1], Some(1));
    }
    let mut t = (c - f[0]) / (f[1] - f[0]);
    if !t.is_finite() {
        // The differences overflowed (values near ±f64::MAX): halving is exact here.
        t = (0.5 * c - 0.5 * f[0]) / (0.5 * f[1] - 0.5 * f[0]);
    }
    let t = t.clamp(0.0, 1.0);
    (p[0] + (p[1] - p[0]) * t, g[0] + (g[1] - g[0]) * t, None)
}

/// The combinatorial part of one level: the crossed mesh edges (sorted keys) and the
/// triangles as indices into them, with their tetrahedra.
pub(crate) struct Crossings {
    /// Keys of the crossed edges ([`edge_key`]), sorted and distinct: vertex `i` of the
    /// surface lies on edge `keys[i]`.
    pub(crate) keys: Vec<u64>,
    triangles: Vec<[u32; 3]>,
    tets: Vec<u32>,
}

impl Crossings {
    /// The two mesh vertices of every crossed edge.
    pub(crate) fn endpoints(&self) -> impl Iterator<Item = u32> + '_ {
        self.keys.iter().flat_map(|&k| [(k >> 32) as u32, k as u32])
    }
}

/// Classifies the tetrahedra against level `c`, triangulates the crossed ones by the case
/// table and welds their corners by mesh edge (see the crate docs); `Err` with the vertex count
/// when the surface would have more vertices than `u32` ids can number.
pub(crate) fn crossings(mesh: &TetMesh, values: &[f64], c: f64) -> Result<Crossings, usize> {
    // Triangles as edge keys, in tetrahedron order (an ordered parallel collect).
    let keyed: Vec<([u64; 3], u32)> = mesh
        .tets
        .par_iter()
        .enumerate()
        .flat_map_iter(|(t, tet)| {
            let case = case_of(values, tet, c);
            TRIANGLES[case][..TRIANGLE_COUNT[case] as usize]
                .iter()
                .map(move |tri| {
                    let keys = tri.map(|e| {
                        let [a, b] = EDGES[e as usize];
                        edge_key(tet[a], tet[b])
                    });
                    (keys, t as u32)
                })
        })
        .collect();

    // Welding: one vertex per distinct crossed edge, numbered in key order.
    let mut keys: Vec<u64> = keyed
        .par_iter()
        .flat_map_iter(|(k, _)| k.iter().copied())
        .collect();
    keys.par_sort_unstable();
    keys.dedup();
    if keys.len() > u32::MAX as usize {
        return Err(keys.len());
    }
    let (triangles, tets): (Vec<[u32; 3]>, Vec<u32>) = keyed
        .par_iter()
        .map(|(k, t)| {
            let ids = k.map(|key| keys.binary_search(&key).unwrap_or_else(|i| i) as u32);
            (ids, *t)
        })
        .unzip();
    Ok(Crossings {
        keys,
        triangles,
        tets,
    })
}

/// Places the crossings of level `c` on their edges, with the vertex gradients `gradient(v)`
/// interpolated to them.
pub(crate) fn place(
    mesh: &TetMesh,
    values: &[f64],
    c: f64,
    crossings: Crossings,
    gradient: &(impl Fn(u32) -> DVec3 + Sync),
) -> LevelSurface {
    let placed: Vec<(DVec3, DVec3, [u32; 2], Option<u32>)> = crossings
        .keys
        .par_iter()
        .map(|&key| {
            let e = [(key >> 32) as u32, key as u32];
            let [a, b] = e.map(|v| v as usize);
            let (p, g, end) = crossing(
                [mesh.points[a], mesh.points[b]],
                [values[a], values[b]],
                e.map(gradient),
                c,
            );
            (p, g, e, end.map(|k| e[k]))
        })
        .collect();
    let mut s = LevelSurface {
        positions: Vec::with_capacity(placed.len()),
        gradients: Vec::with_capacity(placed.len()),
        edges: Vec::with_capacity(placed.len()),
        pinned: Vec::with_capacity(placed.len()),
        triangles: crossings.triangles,
        tets: crossings.tets,
    };
    for (p, g, e, pin) in placed {
        s.positions.push(p);
        s.gradients.push(g);
        s.edges.push(e);
        s.pinned.push(pin);
    }
    s
}
