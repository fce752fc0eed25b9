//! Combinatorial checks of a triangle surface: which edges are on the boundary, used by more
//! than two triangles or inconsistently oriented; which triangles repeat a vertex set; which
//! vertices are pinched (their triangles form more than one fan); connected components and the
//! Euler characteristic.
//!
//! A surface is a *closed 2-manifold* when every edge lies in exactly two triangles that run
//! through it in opposite directions (so the orientation is consistent), no two triangles share
//! their vertex set, and the triangles around every vertex form a single fan. For a closed
//! connected orientable surface of genus `g`, `χ = V − E + F = 2 − 2g`.
//!
//! Everything is computed by sorting (no hashing), so the reports are deterministic.

use rayon::prelude::*;

/// A combinatorial summary of a triangle surface (see the [module doc](self)).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Topology {
    /// Vertices used by at least one triangle.
    pub vertices: usize,
    /// Distinct undirected edges.
    pub edges: usize,
    /// Triangles.
    pub triangles: usize,
    /// Edges in exactly one triangle.
    pub boundary_edges: usize,
    /// Edges in more than two triangles.
    pub non_manifold_edges: usize,
    /// Edges in two triangles that run through it in the same direction.
    pub misoriented_edges: usize,
    /// Triangles with the vertex set of an earlier triangle, or with a repeated vertex.
    pub duplicate_triangles: usize,
    /// Vertices whose triangles form more than one fan.
    pub pinched_vertices: usize,
    /// Connected components (through shared vertices).
    pub components: usize,
}

impl Topology {
    /// The summary of `triangles`.
    ///
    /// ```
    /// use tetcloud_isosurface::Topology;
    /// // A tetrahedron's boundary, outward oriented: a closed sphere.
    /// let t = Topology::of(&[[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]);
    /// assert!(t.is_closed_manifold());
    /// assert_eq!(t.euler_characteristic(), 2);
    /// ```
    #[must_use]
    pub fn of(triangles: &[[u32; 3]]) -> Self {
        let a = Analysis::new(triangles);
        Topology {
            vertices: a.vertices,
            edges: a.edges,
            triangles: triangles.len(),
            boundary_edges: a.boundary_edges,
            non_manifold_edges: a.overused.len(),
            misoriented_edges: a.misoriented.len(),
            duplicate_triangles: a.duplicates.len(),
            pinched_vertices: a.pinched.len(),
            components: a.components,
        }
    }

    /// `V − E + F`.
    #[must_use]
    pub fn euler_characteristic(&self) -> i64 {
        self.vertices as i64 - self.edges as i64 + self.triangles as i64
    }

    /// Every edge in exactly two oppositely oriented triangles, no duplicate triangle, no
    /// pinched vertex.
    #[must_use]
    pub fn is_closed_manifold(&self) -> bool {
        self.boundary_edges == 0 && self.is_manifold()
    }

    /// As [`is_closed_manifold`](Self::is_closed_manifold) but allowing boundary edges (a
    /// surface cut by the mesh's hull).
    #[must_use]
    pub fn is_manifold(&self) -> bool {
        self.non_manifold_edges == 0
            && self.misoriented_edges == 0
            && self.duplicate_triangles == 0
            && self.pinched_vertices == 0
    }
}

/// The detailed findings behind [`Topology`], with the offending vertices, for the tie
/// collapse to act on.
pub(crate) struct Analysis {
    pub(crate) vertices: usize,
    pub(crate) edges: usize,
    pub(crate) boundary_edges: usize,
    /// Edges in more than two triangles.
    pub(crate) overused: Vec<[u32; 2]>,
    /// Edges in two triangles with the same direction.
    pub(crate) misoriented: Vec<[u32; 2]>,
    /// Triangles repeating an earlier vertex set or a vertex.
    pub(crate) duplicates: Vec<[u32; 3]>,
    /// Vertices with more than one fan.
    pub(crate) pinched: Vec<u32>,
    pub(crate) components: usize,
}

/// Union–find with path halving; the smaller root wins, so results do not depend on order
/// of discovery beyond the input's.
struct UnionFind(Vec<u32>);

impl UnionFind {
    fn new(n: usize) -> Self {
        UnionFind((0..n as u32).collect())
    }
    fn find(&mut self, mut x: u32) -> u32 {
        while self.0[x as usize] != x {
            let up = self.0[self.0[x as usize] as usize];
            self.0[x as usize] = up;
            x = up;
        }
        x
    }
    fn union(&mut self, a: u32, b: u32) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            let (lo, hi) = (ra.min(rb), ra.max(rb));
            self.0[hi as usize] = lo;
        }
    }
}

impl Analysis {
    pub(crate) fn new(triangles: &[[u32; 3]]) -> Self {
        let n_vertices = triangles
            .iter()
            .flatten()
            .max()
            .map_or(0, |&m| m as usize + 1);
        // Directed edges a → b as (min, max, forward, triangle).
        let mut half: Vec<(u32, u32, bool, u32)> = triangles
            .par_iter()
            .enumerate()
            .flat_map_iter(|(t, tri)| {
                (0..3).map(move |k| {
                    let (a, b) = (tri[k], tri[(k + 1) % 3]);
                    (a.min(b), a.max(b), a < b, t as u32)
                })
            })
            .collect();
        half.par_sort_unstable();

        let mut corners = UnionFind::new(3 * triangles.len());
        let corner = |t: u32, v: u32| {
            let k = triangles[t as usize]
                .iter()
                .position(|&x| x == v)
                .unwrap_or(0);
            3 * t + k as u32
        };
        let mut a = Analysis {
            vertices: 0,
            edges: 0,
            boundary_edges: 0,
            overused: Vec::new(),
            misoriented: Vec::new(),
            duplicates: Vec::new(),
            pinched: Vec::new(),
            components: 0,
        };
        for group in half.chunk_by(|x, y| (x.0, x.1) == (y.0, y.1)) {
            let edge = [group[0].0, group[0].1];
            if edge[0] == edge[1] {
                continue; // a repeated vertex; reported as a duplicate triangle below
            }
            a.edges += 1;
            match group.len() {
                1 => a.boundary_edges += 1,
                2 => {
                    if group[0].2 == group[1].2 {
                        a.misoriented.push(edge);
                    }
                    let (t1, t2) = (group[0].3, group[1].3);
                    for v in edge {
                        corners.union(corner(t1, v), corner(t2, v));
                    }
                }
                _ => a.overused.push(edge),
            }
        }

        // Fans: distinct corner classes per vertex.
        let mut fans: Vec<(u32, u32)> = Vec::with_capacity(3 * triangles.len());
        for (t, tri) in triangles.iter().enumerate() {
            for (k, &v) in tri.iter().enumerate() {
                fans.push((v, corners.find(3 * t as u32 + k as u32)));
            }
        }
        fans.par_sort_unstable();
        fans.dedup();
        for group in fans.chunk_by(|x, y| x.0 == y.0) {
            a.vertices += 1;
            if group.len() > 1 {
                a.pinched.push(group[0].0);
            }
        }

        // Duplicate vertex sets, and triangles with a repeated vertex.
        let mut sets: Vec<([u32; 3], u32)> = triangles
            .par_iter()
            .enumerate()
            .map(|(t, tri)| {
                let mut s = *tri;
                s.sort_unstable();
                (s, t as u32)
            })
            .collect();
        sets.par_sort_unstable();
        for (i, (s, _)) in sets.iter().enumerate() {
            if s[0] == s[1] || s[1] == s[2] || (i > 0 && sets[i - 1].0 == *s) {
                a.duplicates.push(*s);
            }
        }

        // Components through shared vertices.
        let mut verts = UnionFind::new(n_vertices);
        for tri in triangles {
            verts.union(tri[0], tri[1]);
            verts.union(tri[0], tri[2]);
        }
        let mut roots: Vec<u32> = triangles.iter().map(|t| verts.find(t[0])).collect();
        roots.par_sort_unstable();
        roots.dedup();
        a.components = roots.len();
        a
    }

    /// Whether nothing was found (boundary edges allowed).
    pub(crate) fn is_manifold(&self) -> bool {
        self.overused.is_empty()
            && self.misoriented.is_empty()
            && self.duplicates.is_empty()
            && self.pinched.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The outward boundary of the tetrahedron on `v`.
    fn tet(v: [u32; 4]) -> Vec<[u32; 3]> {
        let [a, b, c, d] = v;
        vec![[a, c, b], [a, b, d], [a, d, c], [b, c, d]]
    }

    #[test]
    fn finds_each_kind_of_defect() {
        let closed = Topology::of(&tet([0, 1, 2, 3]));
        assert!(closed.is_closed_manifold());
        assert_eq!((closed.vertices, closed.edges, closed.triangles), (4, 6, 4));

        // Two spheres sharing one vertex: a pinch, every edge still fine.
        let mut pinched = tet([0, 1, 2, 3]);
        pinched.extend(tet([3, 4, 5, 6]));
        let t = Topology::of(&pinched);
        assert_eq!(
            (t.pinched_vertices, t.non_manifold_edges, t.boundary_edges),
            (1, 0, 0)
        );
        assert_eq!(t.components, 1);
        assert!(!t.is_manifold());

        // A flipped triangle: its three edges are traversed twice in one direction.
        let mut flipped = tet([0, 1, 2, 3]);
        flipped[0].swap(1, 2);
        let t = Topology::of(&flipped);
        assert_eq!(t.misoriented_edges, 3);

        // Three triangles on one edge.
        let t = Topology::of(&[[0, 1, 2], [1, 0, 3], [0, 1, 4]]);
        assert_eq!((t.non_manifold_edges, t.boundary_edges), (1, 6));

        // A repeated triangle, and one with a repeated vertex.
        let t = Topology::of(&[[0, 1, 2], [2, 1, 0], [0, 0, 1]]);
        assert_eq!(t.duplicate_triangles, 2);

        // An open disc: boundary edges only.
        let t = Topology::of(&[[0, 1, 2], [0, 2, 3]]);
        assert!(t.is_manifold() && !t.is_closed_manifold());
        assert_eq!((t.boundary_edges, t.euler_characteristic()), (4, 1));

        // A torus: 3×3 grid with wrap-around.
        let id = |i: u32, j: u32| (i % 3) * 3 + j % 3;
        let torus: Vec<[u32; 3]> = (0..3)
            .flat_map(|i| {
                (0..3).flat_map(move |j| {
                    [
                        [id(i, j), id(i + 1, j), id(i + 1, j + 1)],
                        [id(i, j), id(i + 1, j + 1), id(i, j + 1)],
                    ]
                })
            })
            .collect();
        let t = Topology::of(&torus);
        assert!(t.is_closed_manifold(), "{t:?}");
        assert_eq!(t.euler_characteristic(), 0);
        assert_eq!(Topology::of(&[]), Topology::default());
    }
}
