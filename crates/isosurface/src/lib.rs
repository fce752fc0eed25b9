//! Isosurfaces of a piecewise-linear scalar field on a tetrahedral mesh: marching tetrahedra
//! (Doi & Koide 1991) on [`TetMesh`], for one or many isovalues, with welded vertices,
//! consistent orientation and gradient normals.
//!
//! # Why tetrahedra
//!
//! Inside a tetrahedron the field is the linear interpolant of its four vertex values, so a
//! contour `f = c` through it is planar: a triangle or a quadrilateral, and no ambiguous cases
//! arise (paper §5: "any contour surface through a tetrahedron is a planar surface"; the same
//! observation is why the renderer slices tetrahedra at contour values). Neighbouring
//! tetrahedra share the face, hence the contour segment on it, so the pieces meet without holes.
//!
//! # Design
//!
//! * **Tie rule (simulation of simplicity on the value).** A vertex is *above* when `f ≥ c`
//!   and *below* when `f < c`: a value exactly equal to the isovalue is treated as infinitesimally
//!   larger. Every vertex is then strictly on one side, each tetrahedron falls into one of the
//!   16 cases of the table in `cases`, and the result is the level set of a perturbed field
//!   that has no vertex on the level — a 2-manifold (closed if the level set stays inside the
//!   hull), with no holes, no duplicate and no two-sided triangles however many values tie.
//! * **Collapsing ties ([`Ties::Collapse`], the default).** Crossings on the edges of a tied
//!   vertex `b` all lie at `b` itself, so the perturbed surface has coincident vertices and
//!   zero-area triangles there (and a closed surface of zero size around a local maximum whose
//!   value is the isovalue). Those crossings are merged into one vertex at `b` and degenerate
//!   triangles dropped, cluster by cluster, unless a merge would break the manifold: where the
//!   exact level set is itself pinched (e.g. the apex of a cone `x² + y² = z²` at a lattice
//!   vertex) the crossings stay apart, coincident, one on each sheet (with the zero-area
//!   triangles between them, if any). [`Ties::Keep`] returns the perturbed surface unchanged.
//! * **Welding.** A crossing is keyed by its mesh edge (the vertex pair, smaller id first);
//!   keys of all crossed tetrahedra are sorted and deduplicated, and a vertex's id is its key's
//!   rank. One vertex per crossed mesh edge per isovalue, shared by every tetrahedron around
//!   that edge, so the surface is connected exactly where the level set is.
//! * **Crossing points.** `t = (c − f_lo) / (f_hi − f_lo)` and `p = p_lo + t·(p_hi − p_lo)`,
//!   always from the smaller vertex id `lo`, so the bits do not depend on which tetrahedron
//!   asks; a tied end is returned exactly. The interpolated field at `p` is `c` up to rounding.
//! * **Orientation.** Each case lists its triangles counter-clockwise seen from the above
//!   side; for a positively oriented tetrahedron (the [`TetMesh`] invariant) that makes every
//!   right-hand normal point towards increasing `f`. The choice is combinatorial, so it holds for
//!   slivers too, and neighbouring triangles agree on their shared edges.
//! * **Normals.** The caller's vertex gradients (by default the gradient crate's default
//!   [`Estimator`]), interpolated along the edge with the same `t` and normalized, pointing
//!   towards increasing `f`. Where that gradient vanishes, the area-weighted normal of the
//!   triangles around the vertex is used; where that vanishes too (only zero-area triangles),
//!   the gradient of the triangle's own tetrahedron.
//! * **Values and levels.** Every vertex carries its isovalue; [`Isosurface::triangle_levels`]
//!   says which isovalue each triangle belongs to. Levels are extracted independently, one after
//!   the other, and stored level by level.
//! * **Parallel and deterministic.** Classification, keys, welding and placement run on rayon
//!   with ordered collects and sorts of distinct keys; the tie collapse and the fallback
//!   normals are sequential. The output is bit-identical at any thread count.
//!
//! Cost per level: one pass over the tetrahedra (four value comparisons each), then work
//! proportional to the number of crossed tetrahedra `k` (`O(k log k)` for the sort). Vertex
//! gradients are estimated only at the ends of crossed edges
//! ([`tetcloud_gradient::vertex_gradients_at`], bit-identical to estimating every vertex): one
//! more pass over the mesh, for all levels together, that does work only for the tetrahedra
//! touching those vertices.

mod cases;
mod extract;
mod ties;
pub mod topology;

use rayon::prelude::*;
use tetcloud_geom::{simplex::tet_gradient, DVec3, TetMesh};
pub use tetcloud_gradient::Estimator;
use tetcloud_gradient::{normal_from_gradient, vertex_gradients_at, GradientError};

pub use topology::Topology;

/// What to do with crossings that land exactly on a mesh vertex (see the crate docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Ties {
    /// Merge the coincident crossings at a tied vertex into one vertex and drop the
    /// zero-area triangles between them, wherever that keeps the surface a manifold.
    #[default]
    Collapse,
    /// Keep the perturbed surface of the tie rule: one vertex per crossed edge, even where
    /// several coincide.
    Keep,
}

/// Options of [`Isosurface::extract_with`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct ExtractOptions {
    /// How vertex gradients (hence normals) are estimated.
    pub estimator: Estimator,
    /// What to do with exact ties.
    pub ties: Ties,
}

/// Why a surface could not be extracted.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IsosurfaceError {
    /// One value per vertex is needed.
    #[error("the mesh has {expected} vertices but {got} values were given")]
    ValueCount {
        /// Number of vertices.
        expected: usize,
        /// Number of values.
        got: usize,
    },
    /// One gradient per vertex is needed.
    #[error("the mesh has {expected} vertices but {got} gradients were given")]
    GradientCount {
        /// Number of vertices.
        expected: usize,
        /// Number of gradients.
        got: usize,
    },
    /// A value is NaN or infinite.
    #[error("the value at vertex {vertex} is not finite ({value})")]
    NonFiniteValue {
        /// The vertex.
        vertex: usize,
        /// The value.
        value: f64,
    },
    /// A vertex position is NaN or infinite.
    #[error("vertex {vertex} has a non-finite position")]
    NonFinitePoint {
        /// The vertex.
        vertex: usize,
    },
    /// An isovalue is NaN or infinite.
    #[error("isovalue number {index} is not finite ({level})")]
    NonFiniteLevel {
        /// Its position in the list.
        index: usize,
        /// The isovalue.
        level: f64,
    },
    /// A tetrahedron names a vertex that does not exist.
    #[error("tetrahedron {tet} names vertex {vertex}, but the mesh has {num_vertices} vertices")]
    BadVertex {
        /// The tetrahedron.
        tet: usize,
        /// The vertex id.
        vertex: u32,
        /// Number of vertices.
        num_vertices: usize,
    },
    /// The surface would have more vertices than `u32` ids can number.
    #[error("the surface of isovalue {level} would have {vertices} vertices, more than 2^32 − 1")]
    TooLarge {
        /// The isovalue.
        level: f64,
        /// Its vertex count.
        vertices: usize,
    },
    /// The vertex gradients could not be estimated.
    #[error("cannot estimate vertex gradients: {0}")]
    Gradient(#[from] GradientError),
}

/// A triangulated isosurface of one or more isovalues.
///
/// Vertices and triangles are stored level by level, in the order of [`levels`](Self::levels).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Isosurface {
    /// The isovalues, as given.
    pub levels: Vec<f64>,
    /// Vertex positions.
    pub positions: Vec<DVec3>,
    /// Unit vertex normals, pointing towards increasing values.
    pub normals: Vec<DVec3>,
    /// The isovalue at each vertex.
    pub values: Vec<f64>,
    /// The mesh edge `[lo, hi]` (`lo < hi`) each vertex lies on, or `[b, b]` for a vertex that
    /// is mesh vertex `b` (a collapsed tie).
    pub vertex_edges: Vec<[u32; 2]>,
    /// Triangles (vertex ids), counter-clockwise seen from the side of increasing values.
    pub triangles: Vec<[u32; 3]>,
    /// Index into [`levels`](Self::levels) of each triangle.
    pub triangle_levels: Vec<u32>,
    /// The mesh tetrahedron each triangle lies in.
    pub triangle_tets: Vec<u32>,
}

impl Isosurface {
    /// The isosurfaces of `values` (one per mesh vertex) at each of `levels`, with normals from
    /// the default gradient estimator and collapsed ties ([`ExtractOptions::default`]).
    ///
    /// # Errors
    ///
    /// [`IsosurfaceError`] for inconsistent input: a value count that differs from the vertex
    /// count, non-finite values, positions or levels, tetrahedra naming missing vertices.
    ///
    /// # Example
    ///
    /// ```
    /// use tetcloud_geom::{DVec3, TetMesh};
    /// use tetcloud_isosurface::Isosurface;
    /// // Two tetrahedra sharing a face; f = x.
    /// let points = vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z, DVec3::new(1.0, 1.0, 1.0)];
    /// let mesh = TetMesh::from_tets(points, vec![[0, 1, 2, 3], [1, 4, 2, 3]]);
    /// let f: Vec<f64> = mesh.points.iter().map(|p| p.x).collect();
    /// let s = Isosurface::extract(&mesh, &f, &[0.5]).unwrap();
    /// // A triangle in the first, a quadrilateral (two triangles) in the second; the crossings
    /// // on the shared edges 1-2 and 1-3 are one vertex each.
    /// assert_eq!(s.num_triangles(), 3);
    /// assert_eq!(s.num_vertices(), 5);
    /// assert!(s.positions.iter().all(|p| p.x == 0.5));
    /// // Normals point towards increasing f.
    /// assert!(s.normals.iter().all(|&n| (n - DVec3::X).length() < 1e-12));
    /// assert_eq!(s.values, vec![0.5; 5]);
    /// assert_eq!(s.topology().boundary_edges, 5); // an open patch, cut by the hull
    /// ```
    pub fn extract(
        mesh: &TetMesh,
        values: &[f64],
        levels: &[f64],
    ) -> Result<Self, IsosurfaceError> {
        Self::extract_with(mesh, values, levels, &ExtractOptions::default())
    }

    /// As [`extract`](Self::extract), with the gradient estimator and tie handling chosen.
    ///
    /// # Errors
    ///
    /// As [`extract`](Self::extract).
    pub fn extract_with(
        mesh: &TetMesh,
        values: &[f64],
        levels: &[f64],
        options: &ExtractOptions,
    ) -> Result<Self, IsosurfaceError> {
        check(mesh, values, levels)?;
        let crossings = all_crossings(mesh, values, levels)?;
        // Gradients only at the ends of crossed edges: one pass over the mesh for all levels.
        let mut needed: Vec<u32> = crossings.iter().flat_map(|x| x.endpoints()).collect();
        needed.par_sort_unstable();
        needed.dedup();
        let gradients = vertex_gradients_at(mesh, values, options.estimator, &needed)?;
        let gradient = |v: u32| match needed.binary_search(&v) {
            Ok(i) => gradients[i],
            Err(_) => DVec3::ZERO, // never asked: every endpoint is in `needed`
        };
        build(mesh, values, levels, crossings, &gradient, options.ties)
    }

    /// As [`extract`](Self::extract), with vertex gradients the caller already has (one per
    /// mesh vertex; normals point along them).
    ///
    /// # Errors
    ///
    /// As [`extract`](Self::extract), and [`IsosurfaceError::GradientCount`].
    pub fn extract_with_gradients(
        mesh: &TetMesh,
        values: &[f64],
        levels: &[f64],
        gradients: &[DVec3],
        ties: Ties,
    ) -> Result<Self, IsosurfaceError> {
        check(mesh, values, levels)?;
        if gradients.len() != mesh.points.len() {
            return Err(IsosurfaceError::GradientCount {
                expected: mesh.points.len(),
                got: gradients.len(),
            });
        }
        let crossings = all_crossings(mesh, values, levels)?;
        build(
            mesh,
            values,
            levels,
            crossings,
            &|v| gradients[v as usize],
            ties,
        )
    }

    /// Number of vertices.
    #[must_use]
    pub fn num_vertices(&self) -> usize {
        self.positions.len()
    }

    /// Number of triangles.
    #[must_use]
    pub fn num_triangles(&self) -> usize {
        self.triangles.len()
    }

    /// The area of triangle `t`.
    #[must_use]
    pub fn triangle_area(&self, t: usize) -> f64 {
        let p = self.triangles[t].map(|v| self.positions[v as usize]);
        0.5 * (p[1] - p[0]).cross(p[2] - p[0]).length()
    }

    /// Total area (summed in triangle order, so it is deterministic; `0.0` when empty).
    #[must_use]
    pub fn area(&self) -> f64 {
        (0..self.triangles.len())
            .map(|t| self.triangle_area(t))
            .sum()
    }

    /// The range of triangles of level `k` (triangles are stored level by level).
    #[must_use]
    pub fn level_triangles(&self, k: usize) -> std::ops::Range<usize> {
        let k = k as u32;
        let start = self.triangle_levels.partition_point(|&l| l < k);
        let end = self.triangle_levels.partition_point(|&l| l <= k);
        start..end
    }

    /// The combinatorial summary of the whole surface (all levels).
    #[must_use]
    pub fn topology(&self) -> Topology {
        Topology::of(&self.triangles)
    }

    /// The combinatorial summary of level `k` alone.
    #[must_use]
    pub fn level_topology(&self, k: usize) -> Topology {
        Topology::of(&self.triangles[self.level_triangles(k)])
    }
}

/// The checks made before any work.
fn check(mesh: &TetMesh, values: &[f64], levels: &[f64]) -> Result<(), IsosurfaceError> {
    let nv = mesh.points.len();
    if values.len() != nv {
        return Err(IsosurfaceError::ValueCount {
            expected: nv,
            got: values.len(),
        });
    }
    if let Some(vertex) = values.iter().position(|f| !f.is_finite()) {
        return Err(IsosurfaceError::NonFiniteValue {
            vertex,
            value: values[vertex],
        });
    }
    if let Some(vertex) = mesh.points.iter().position(|p| !p.is_finite()) {
        return Err(IsosurfaceError::NonFinitePoint { vertex });
    }
    if let Some(index) = levels.iter().position(|c| !c.is_finite()) {
        return Err(IsosurfaceError::NonFiniteLevel {
            index,
            level: levels[index],
        });
    }
    mesh.tets.par_iter().enumerate().try_for_each(|(t, tet)| {
        match tet.iter().find(|&&v| v as usize >= nv) {
            Some(&vertex) => Err(IsosurfaceError::BadVertex {
                tet: t,
                vertex,
                num_vertices: nv,
            }),
            None => Ok(()),
        }
    })
}

/// The crossings of every level.
fn all_crossings(
    mesh: &TetMesh,
    values: &[f64],
    levels: &[f64],
) -> Result<Vec<extract::Crossings>, IsosurfaceError> {
    levels
        .iter()
        .map(|&c| {
            extract::crossings(mesh, values, c)
                .map_err(|vertices| IsosurfaceError::TooLarge { level: c, vertices })
        })
        .collect()
}

/// Places, collapses and orients every level and concatenates them.
fn build(
    mesh: &TetMesh,
    values: &[f64],
    levels: &[f64],
    crossings: Vec<extract::Crossings>,
    gradient: &(impl Fn(u32) -> DVec3 + Sync),
    ties: Ties,
) -> Result<Isosurface, IsosurfaceError> {
    let mut out = Isosurface {
        levels: levels.to_vec(),
        ..Isosurface::default()
    };
    for (k, (&c, crossings)) in levels.iter().zip(crossings).enumerate() {
        let mut s = extract::place(mesh, values, c, crossings, gradient);
        if ties == Ties::Collapse {
            ties::collapse(&mut s);
        }
        let normals = normals(mesh, values, &s);
        let offset = out.positions.len();
        if offset + s.positions.len() > u32::MAX as usize {
            return Err(IsosurfaceError::TooLarge {
                level: c,
                vertices: offset + s.positions.len(),
            });
        }
        let offset = offset as u32;
        out.values.resize(out.values.len() + s.positions.len(), c);
        out.positions.extend_from_slice(&s.positions);
        out.normals.extend_from_slice(&normals);
        out.vertex_edges.extend_from_slice(&s.edges);
        out.triangles
            .extend(s.triangles.iter().map(|t| t.map(|v| v + offset)));
        out.triangle_levels
            .resize(out.triangle_levels.len() + s.triangles.len(), k as u32);
        out.triangle_tets.extend_from_slice(&s.tets);
    }
    Ok(out)
}

/// The unit vector along `g`, or `None` if it has no direction.
fn unit(g: DVec3) -> Option<DVec3> {
    // normal_from_gradient gives −g/|g|, robust to huge and tiny magnitudes.
    let n = normal_from_gradient(-g, DVec3::ZERO);
    (n != DVec3::ZERO).then_some(n)
}

/// Vertex normals: interpolated gradients, else area-weighted face normals, else the
/// gradient of a tetrahedron the vertex's triangles lie in (see the crate docs).
fn normals(mesh: &TetMesh, values: &[f64], s: &extract::LevelSurface) -> Vec<DVec3> {
    let mut normals: Vec<Option<DVec3>> = s.gradients.par_iter().map(|&g| unit(g)).collect();
    if normals.iter().all(Option::is_some) {
        return normals.into_iter().flatten().collect();
    }
    // Fallbacks, sequential over the triangles so the sums are deterministic.
    let mut face_sum = vec![DVec3::ZERO; normals.len()];
    let mut some_tet = vec![u32::MAX; normals.len()];
    for (tri, &t) in s.triangles.iter().zip(&s.tets) {
        let p = tri.map(|v| s.positions[v as usize]);
        let n = (p[1] - p[0]).cross(p[2] - p[0]);
        for &v in tri {
            let v = v as usize;
            if normals[v].is_none() {
                face_sum[v] += n;
                if some_tet[v] == u32::MAX {
                    some_tet[v] = t;
                }
            }
        }
    }
    normals
        .iter_mut()
        .enumerate()
        .filter(|(_, n)| n.is_none())
        .for_each(|(v, n)| {
            *n = unit(face_sum[v]).or_else(|| {
                let t = *mesh.tets.get(some_tet[v] as usize)?;
                let g = tet_gradient(
                    t.map(|i| mesh.points[i as usize]),
                    t.map(|i| values[i as usize]),
                )?;
                unit(g)
            });
        });
    // A crossed tetrahedron has differing values, so only a flat one can leave no direction.
    normals.into_iter().map(|n| n.unwrap_or(DVec3::Z)).collect()
}
