//! Probing a tetrahedral mesh: the interpolated value and gradient at arbitrary points.
//!
//! # Location
//!
//! [`Locator::locate`] finds the tetrahedron holding a query point `q` in two steps:
//!
//! 1. the mesh vertex nearest to `q`, by an R*-tree (`rstar`), and a tetrahedron incident to
//!    it: a start that is already close;
//! 2. a *visibility walk* (Devillers, Pion & Teillaud, "Walking in a triangulation", 2002):
//!    from the current tetrahedron, cross any face whose plane has `q` strictly on its outer
//!    side, decided by the exact `orient3d` of `tetcloud-geom`; stop when no face does. The
//!    faces are tried in a pseudo-random order from a fixed seed (the *stochastic* walk,
//!    which terminates on any triangulation with probability 1, and on a Delaunay one in any
//!    order), and the face just crossed is not tried again.
//!
//! The walk ends in a tetrahedron that holds `q` in its *closed* interior — points exactly on
//! a face, an edge or a vertex are found too, in one of the cells that share it — or at a hull
//! face with `q` strictly outside its plane: then `q` is outside the convex hull (a Delaunay
//! mesh's boundary is convex) and the answer is [`Location::Outside`]. On a mesh whose
//! boundary is not convex, such a `q` may lie in a concavity or in another part; the walk
//! reports outside too, and a step limit (the number of cells) ends walks that cycle on broken
//! meshes with a linear scan.
//!
//! # Interpolation
//!
//! Inside a tetrahedron the field is linear (paper §4): [`Probe::sample`] evaluates it as
//! `f_k + g·(q − p_k)` from the corner `p_k` nearest to `q`, with `g` the tetrahedron's
//! gradient (geom's `tet_gradient`), which is the barycentric interpolant written around the
//! nearest corner (less cancellation than summing four weighted values). A linear field is
//! returned to rounding. Optionally ([`Probe::with_vertex_gradients`]) the gradient is also
//! interpolated barycentrically from vertex gradients (the smooth normals the renderer
//! shades with). Outside the hull every number is NaN.

use rstar::primitives::GeomWithData;
use rstar::RTree;
use tetcloud_geom::simplex::{barycentric, tet_gradient};
use tetcloud_geom::{orient3d, DVec3, Orientation, TetMesh, FACE_VERTICES, NO_NEIGHBOR};
use tetcloud_gradient::{vertex_gradients, Estimator, GradientError};

/// Why a mesh cannot be probed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ProbeError {
    /// The mesh has no tetrahedra.
    #[error("the mesh has no tetrahedra")]
    Empty,
    /// The number of values differs from the number of vertices.
    #[error("the mesh has {vertices} vertices but {values} values")]
    ValueCount {
        /// Vertices.
        vertices: usize,
        /// Values.
        values: usize,
    },
    /// A tetrahedron names a vertex that does not exist.
    #[error("tetrahedron {tet} names vertex {vertex}, beyond the mesh's {vertices} vertices")]
    BadVertex {
        /// The tetrahedron.
        tet: usize,
        /// The vertex id.
        vertex: u32,
        /// Number of vertices.
        vertices: usize,
    },
    /// Vertex gradients could not be estimated.
    #[error("cannot estimate vertex gradients: {0}")]
    Gradient(#[from] GradientError),
}

/// Where a query point is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Location {
    /// In the closed tetrahedron `tet`.
    Inside {
        /// The tetrahedron.
        tet: u32,
    },
    /// Outside the mesh (strictly beyond a hull face's plane), or not finite.
    Outside,
}

/// Point location in a tetrahedral mesh (see the [crate docs](crate)).
#[derive(Debug)]
pub struct Locator<'m> {
    mesh: &'m TetMesh,
    tree: RTree<GeomWithData<[f64; 3], u32>>,
    /// A tetrahedron incident to each vertex (`u32::MAX` for unused vertices).
    vertex_tet: Vec<u32>,
}

impl<'m> Locator<'m> {
    /// Indexes `mesh` (its used vertices in an R*-tree, bulk loaded).
    ///
    /// ```
    /// use tetcloud_geom::{DVec3, TetMesh};
    /// use tetcloud_probe::{Locator, Location};
    /// let p = vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE];
    /// let mesh = TetMesh::from_tets(p, vec![[0, 1, 2, 3], [1, 2, 3, 4]]);
    /// let locator = Locator::new(&mesh).unwrap();
    /// assert_eq!(locator.locate(DVec3::splat(0.1)), Location::Inside { tet: 0 });
    /// assert_eq!(locator.locate(DVec3::splat(0.6)), Location::Inside { tet: 1 });
    /// assert_eq!(locator.locate(DVec3::splat(2.0)), Location::Outside);
    /// ```
    ///
    /// # Errors
    /// [`ProbeError::Empty`] for a mesh without tetrahedra, [`ProbeError::BadVertex`] for a
    /// vertex id out of range.
    pub fn new(mesh: &'m TetMesh) -> Result<Self, ProbeError> {
        if mesh.tets.is_empty() {
            return Err(ProbeError::Empty);
        }
        let n = mesh.points.len();
        let mut vertex_tet = vec![u32::MAX; n];
        for (t, tet) in mesh.tets.iter().enumerate() {
            for &v in tet {
                let slot = vertex_tet
                    .get_mut(v as usize)
                    .ok_or(ProbeError::BadVertex {
                        tet: t,
                        vertex: v,
                        vertices: n,
                    })?;
                if *slot == u32::MAX {
                    *slot = t as u32;
                }
            }
        }
        let items = (0..n)
            .filter(|&v| vertex_tet[v] != u32::MAX)
            .map(|v| GeomWithData::new(mesh.points[v].to_array(), v as u32))
            .collect();
        Ok(Self {
            mesh,
            tree: RTree::bulk_load(items),
            vertex_tet,
        })
    }

    /// The mesh.
    #[must_use]
    pub fn mesh(&self) -> &'m TetMesh {
        self.mesh
    }

    /// The tetrahedron holding `q` (see the [crate docs](crate)).
    #[must_use]
    pub fn locate(&self, q: DVec3) -> Location {
        if !q.is_finite() {
            return Location::Outside;
        }
        let Some(nearest) = self.tree.nearest_neighbor(&q.to_array()) else {
            return Location::Outside;
        };
        let start = self.vertex_tet[nearest.data as usize];
        self.walk(start, q).unwrap_or_else(|| self.scan(q))
    }

    /// The visibility walk from `start`; `None` if it did not end within the step limit.
    fn walk(&self, start: u32, q: DVec3) -> Option<Location> {
        let mesh = self.mesh;
        let mut t = start as usize;
        let mut came_from = usize::MAX;
        // xorshift64, fixed seed: the walk is reproducible.
        let mut state = 0x9E37_79B9_7F4A_7C15u64 ^ (start as u64);
        for _ in 0..=mesh.tets.len() {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let first = (state % 4) as usize;
            let mut next = None;
            for k in 0..4 {
                let i = (first + k) % 4;
                let n = mesh.neighbors[t][i];
                if n as usize == came_from {
                    continue;
                }
                let [a, b, c] = FACE_VERTICES[i].map(|s| mesh.points[mesh.tets[t][s] as usize]);
                if orient3d(a, b, c, q) == Orientation::Positive {
                    next = Some(n);
                    break;
                }
            }
            match next {
                None => return Some(Location::Inside { tet: t as u32 }),
                Some(NO_NEIGHBOR) => return Some(Location::Outside),
                Some(n) => {
                    came_from = t;
                    t = n as usize;
                }
            }
        }
        None
    }

    /// Every tetrahedron in turn (a fallback for walks that cycle on broken meshes).
    fn scan(&self, q: DVec3) -> Location {
        let mesh = self.mesh;
        (0..mesh.tets.len())
            .find(|&t| {
                (0..4).all(|i| {
                    let [a, b, c] = FACE_VERTICES[i].map(|s| mesh.points[mesh.tets[t][s] as usize]);
                    orient3d(a, b, c, q) != Orientation::Positive
                })
            })
            .map_or(Location::Outside, |t| Location::Inside { tet: t as u32 })
    }
}

/// The field at one query point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// The interpolated value (NaN outside).
    pub value: f64,
    /// The gradient of the containing tetrahedron's linear interpolant (NaN outside).
    pub gradient: DVec3,
    /// The vertex gradients interpolated barycentrically, if asked for (NaN outside).
    pub smooth_gradient: Option<DVec3>,
    /// Where the point is.
    pub location: Location,
}

/// A mesh with values, ready to be probed.
#[derive(Debug)]
pub struct Probe<'m> {
    locator: Locator<'m>,
    values: &'m [f64],
    vertex_gradients: Option<Vec<DVec3>>,
}

impl<'m> Probe<'m> {
    /// A probe of `values` (one per vertex) on `mesh`.
    ///
    /// ```
    /// use tetcloud_geom::{DVec3, TetMesh};
    /// use tetcloud_probe::Probe;
    /// let p = vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
    /// let f: Vec<f64> = p.iter().map(|q| 1.0 + 2.0 * q.x - q.z).collect();
    /// let mesh = TetMesh::from_tets(p, vec![[0, 1, 2, 3]]);
    /// let probe = Probe::new(&mesh, &f).unwrap();
    /// let s = probe.sample(DVec3::new(0.25, 0.25, 0.25));
    /// assert_eq!(s.value, 1.25);
    /// assert_eq!(s.gradient, DVec3::new(2.0, 0.0, -1.0));
    /// assert!(probe.sample(DVec3::splat(1.0)).value.is_nan());
    /// ```
    ///
    /// # Errors
    /// As [`Locator::new`], or [`ProbeError::ValueCount`].
    pub fn new(mesh: &'m TetMesh, values: &'m [f64]) -> Result<Self, ProbeError> {
        if values.len() != mesh.points.len() {
            return Err(ProbeError::ValueCount {
                vertices: mesh.points.len(),
                values: values.len(),
            });
        }
        Ok(Self {
            locator: Locator::new(mesh)?,
            values,
            vertex_gradients: None,
        })
    }

    /// Also interpolates vertex gradients (estimated by `estimator`, see `tetcloud-gradient`).
    ///
    /// # Errors
    /// When the gradients cannot be estimated.
    pub fn with_vertex_gradients(mut self, estimator: Estimator) -> Result<Self, ProbeError> {
        self.vertex_gradients = Some(vertex_gradients(self.locator.mesh, self.values, estimator)?);
        Ok(self)
    }

    /// The locator.
    #[must_use]
    pub fn locator(&self) -> &Locator<'m> {
        &self.locator
    }

    /// The field at `q` (see the [crate docs](crate)).
    #[must_use]
    pub fn sample(&self, q: DVec3) -> Sample {
        let location = self.locator.locate(q);
        let nan = DVec3::splat(f64::NAN);
        let Location::Inside { tet } = location else {
            return Sample {
                value: f64::NAN,
                gradient: nan,
                smooth_gradient: self.vertex_gradients.as_ref().map(|_| nan),
                location,
            };
        };
        let mesh = self.locator.mesh;
        let ids = mesh.tets[tet as usize];
        let p = ids.map(|v| mesh.points[v as usize]);
        let f = ids.map(|v| self.values[v as usize]);
        let gradient = tet_gradient(p, f).unwrap_or(nan);
        let k = (0..4)
            .min_by(|&i, &j| {
                p[i].distance_squared(q)
                    .total_cmp(&p[j].distance_squared(q))
            })
            .unwrap_or(0);
        let value = if p[k] == q {
            f[k]
        } else {
            f[k] + gradient.dot(q - p[k])
        };
        let smooth_gradient = self.vertex_gradients.as_ref().map(|g| {
            barycentric(p, q).map_or(nan, |l| {
                ids.iter()
                    .zip(l)
                    .map(|(&v, w)| g[v as usize] * w)
                    .sum::<DVec3>()
            })
        });
        Sample {
            value,
            gradient,
            smooth_gradient,
            location,
        }
    }
}
