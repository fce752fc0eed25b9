//! Per-tetrahedron and per-vertex gradients of a piecewise-linear scalar field, and shading
//! normals from them (Max, Hanrahan & Crawfis 1990, §4 and §6).
//!
//! # Per tetrahedron (§4)
//!
//! Inside a tetrahedron the field is the linear interpolant `g = a·x + b·y + c·z + d` of its
//! four vertex values; its gradient `(a, b, c)` solves `e_i · ∇g = f_i − f_0` for the edges
//! `e_i = p_i − p_0`, i.e. `∇g = (Δf₁ e₂×e₃ + Δf₂ e₃×e₁ + Δf₃ e₁×e₂) / (e₁·e₂×e₃)`
//! ([`tet_gradient`]). Computed relative to `p_0`, so translated coordinates lose nothing.
//! A flat tetrahedron (zero or non-finite determinant) has no gradient: [`tet_gradients`]
//! gives it `DVec3::ZERO` and the averages give it weight zero.
//!
//! # Per vertex (§6) — [`Estimator`]
//!
//! * [`Estimator::Average`]: the paper's method, the plain mean of the gradients of the
//!   tetrahedra meeting at the vertex.
//! * [`Estimator::VolumeWeighted`]: the same mean weighted by tetrahedron volume, so slivers,
//!   whose interpolant gradients are ill-conditioned, count for little.
//! * [`Estimator::LeastSquares`]: the gradient `G` minimizing
//!   `Σ_edges m_ij ((p_j − p_i)·G − (f_j − f_i))² / |p_j − p_i|²` over the edges at the vertex,
//!   `m_ij` being the number of tetrahedra sharing the edge (each tetrahedron adds its six
//!   edges). Using unit edge directions keeps the 3×3 normal matrix well conditioned. It never
//!   divides by a tetrahedron volume, so slivers cannot blow it up. A vertex whose edges do not
//!   span space falls back to the volume-weighted mean.
//!
//! All three reproduce a linear field exactly (up to rounding). A vertex in no tetrahedron
//! gets `DVec3::ZERO`.
//!
//! Measured convergence on the torus field `f = exp(−(d/0.35)²)`, `d` the distance to the unit
//! circle in `z = 0` (the paper's §8 test data): RMS error of the vertex gradient over interior
//! vertices with `ρ = √(x²+y²) > 0.25` on `[−1.6, 1.6]² × [−0.8, 0.8]`, spacing
//! `h = 0.2, 0.1, 0.05` (test `convergence_orders` prints this table):
//!
//! | mesh | estimator | RMS error at h = 0.2, 0.1, 0.05 | observed orders |
//! |---|---|---|---|
//! | Kuhn lattice | Average | 3.05e-1, 8.22e-2, 2.07e-2 | 1.89, 1.99 |
//! | Kuhn lattice | VolumeWeighted | 3.05e-1, 8.22e-2, 2.07e-2 | 1.89, 1.99 |
//! | Kuhn lattice | LeastSquares | 2.78e-1, 7.37e-2, 1.84e-2 | 1.92, 2.00 |
//! | Delaunay, lattice jittered ±0.3h | Average | 2.86e-1, 3.53e-1, 1.00 | −0.30, −1.50 |
//! | Delaunay, lattice jittered ±0.3h | VolumeWeighted | 2.63e-1, 1.14e-1, 9.74e-2 | 1.21, 0.22 |
//! | Delaunay, lattice jittered ±0.3h | LeastSquares | 2.51e-1, 1.01e-1, 4.50e-2 | 1.31, 1.17 |
//!
//! Symmetric lattice stencils cancel the first-order error (second order); on irregular
//! Delaunay meshes least squares is first order. The tet-gradient averages inherit the error
//! of slivers, whose interpolant gradient is off by `O(h²·|f''| / thickness)`: the plain mean
//! does not converge at all on random Delaunay meshes (finer meshes have worse slivers), and
//! volume weighting damps but does not remove it. On a lattice jittered by `10⁻⁶·h`
//! (Delaunay full of near-flat tets, test `slivers_do_not_blow_up`, `|∇f| ≤ 4.3`) the worst
//! vertex error is 5.3e7 (Average), 98 (VolumeWeighted) and 0.91 (LeastSquares). Hence
//! [`Estimator::LeastSquares`] is the default; `Average` is kept because it is the paper's.
//!
//! **Contour normals** (test `normals`, which prints this table): the angle between the
//! shading normal — vertex gradients interpolated barycentrically at points of the contour
//! `|p| = 0.5` of the sphere field, as the renderer does — and the true sphere normal:
//!
//! | points | estimator | mean angle | 95th percentile | max |
//! |---|---|---|---|---|
//! | 4000 uniform | Average | 1.94° | 4.17° | 18.9° |
//! | 4000 uniform | VolumeWeighted | 3.06° | 6.47° | 11.9° |
//! | 4000 uniform | LeastSquares | 2.63° | 5.66° | 9.2° |
//! | 32000 uniform | Average | 1.01° | 2.18° | 5.6° |
//! | 32000 uniform | VolumeWeighted | 1.55° | 3.33° | 6.2° |
//! | 32000 uniform | LeastSquares | 1.32° | 2.81° | 6.3° |
//! | 21³ lattice jittered 1e-6 | Average | 93.2° | 137.9° | 180° |
//! | 21³ lattice jittered 1e-6 | VolumeWeighted | 1.26° | 2.70° | 4.1° |
//! | 21³ lattice jittered 1e-6 | LeastSquares | 1.84° | 3.99° | 5.9° |
//!
//! No estimator wins everywhere: the plain average is the best on uniform random points and
//! useless next to slivers; volume weighting is the reverse. Least squares has the best worst
//! case, which is why it is the default (the test asserts that it is).
//!
//! Exactness on linear fields (tests, every estimator, random Delaunay meshes and lattices,
//! scaled by `2^±30` and translated): relative error below `1e-12` when the values are the
//! correctly rounded field values. The limit is the data, not the arithmetic: a value error
//! `δf` moves a tet gradient by `δf / altitude`, so values computed with cancellation (e.g.
//! `c·p + d` with `|c·p| ≫ |f|`) on slivers can exceed that for the averages.
//!
//! # On lattices
//!
//! [`lattice_gradients`] estimates vertex gradients on a rectilinear lattice by finite
//! differences, as the paper does for rectangular lattices (§6): three-point central
//! differences inside (second order, also on uneven spacing), one-sided at the border. See
//! the `lattice` module.
//!
//! # Normals
//!
//! A shading normal is the normalized *negative* gradient ([`normal_from_gradient`]): it points
//! towards decreasing values. A zero, subnormal-only or non-finite gradient has no direction:
//! the caller's fallback vector is returned instead, so no NaN ever reaches the shader.
//! Gradients are scaled by their largest component before normalizing, so huge and tiny
//! magnitudes normalize correctly.
//!
//! # Performance
//!
//! `cargo bench -p tetcloud-gradient`, 998k tets (55³ Kuhn lattice), measured on the shared
//! 2-core machine under a load average of ~4.8 (other builds running, so roughly 2× slower
//! than an idle machine): `tet_gradients` 47 ms, `Average` 39 ms, `VolumeWeighted` 34 ms,
//! `LeastSquares` 120 ms.
//!
//! # Parallelism
//!
//! Work is split into a fixed number of chunks of tetrahedra, each accumulating into its own
//! per-vertex buffer, summed in chunk order: results are bit-identical at any thread count.
//!
//! [`vertex_gradients_at`] estimates only some vertices (an isosurface needs the ends of its
//! crossed edges): the same chunks and the same additions in the same order, into buffers for
//! those vertices alone, skipping tetrahedra that touch none of them, so each gradient is
//! bit-identical to [`vertex_gradients`]'s.

use rayon::prelude::*;
use tetcloud_geom::{DVec3, TetMesh};

mod lattice;
pub use lattice::lattice_gradients;

/// Chunks of tetrahedra accumulated separately (fixed, so results do not depend on the
/// number of threads).
const ACC_CHUNKS: usize = 4;

/// How vertex gradients are estimated from the mesh (see the crate docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Estimator {
    /// Plain mean of the incident tetrahedra's gradients (paper §6).
    Average,
    /// Volume-weighted mean of the incident tetrahedra's gradients.
    VolumeWeighted,
    /// Least-squares fit over the vertex's edges: the default, the only one of the three that
    /// slivers cannot blow up.
    #[default]
    LeastSquares,
}

/// Why gradients could not be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GradientError {
    /// One value per vertex is needed.
    #[error("the mesh has {expected} vertices but {got} values were given")]
    ValueCount {
        /// Number of vertices.
        expected: usize,
        /// Number of values.
        got: usize,
    },
    /// A value is NaN or infinite.
    #[error("the value at vertex {vertex} is not finite")]
    NonFiniteValue {
        /// The vertex.
        vertex: usize,
    },
    /// A vertex position is NaN or infinite.
    #[error("vertex {vertex} has a non-finite position")]
    NonFinitePoint {
        /// The vertex.
        vertex: usize,
    },
    /// A vertex asked for does not exist.
    #[error("vertex {vertex} was asked for, but the mesh has {num_vertices} vertices")]
    VertexOutOfRange {
        /// The vertex id.
        vertex: u32,
        /// Number of vertices.
        num_vertices: usize,
    },
    /// A lattice axis whose coordinates are not finite and strictly monotone.
    #[error("lattice axis {axis}: coordinate {index} is not finite or breaks strict monotony")]
    BadAxis {
        /// The axis (0 = x).
        axis: usize,
        /// The first offending coordinate.
        index: usize,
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
}

/// The per-tetrahedron gradient (owned by `tetcloud-geom`, re-exported here).
pub use tetcloud_geom::simplex::tet_gradient;

fn check(mesh: &TetMesh, values: &[f64]) -> Result<(), GradientError> {
    let nv = mesh.points.len();
    if values.len() != nv {
        return Err(GradientError::ValueCount {
            expected: nv,
            got: values.len(),
        });
    }
    if let Some(v) = values.iter().position(|f| !f.is_finite()) {
        return Err(GradientError::NonFiniteValue { vertex: v });
    }
    if let Some(v) = mesh.points.iter().position(|p| !p.is_finite()) {
        return Err(GradientError::NonFinitePoint { vertex: v });
    }
    mesh.tets.par_iter().enumerate().try_for_each(|(t, tet)| {
        match tet.iter().find(|&&v| v as usize >= nv) {
            Some(&vertex) => Err(GradientError::BadVertex {
                tet: t,
                vertex,
                num_vertices: nv,
            }),
            None => Ok(()),
        }
    })
}

#[inline]
fn tet_values(values: &[f64], tet: &[u32; 4]) -> [f64; 4] {
    tet.map(|v| values[v as usize])
}

/// The gradient of every tetrahedron (`DVec3::ZERO` for flat ones).
///
/// ```
/// use tetcloud_geom::{DVec3, TetMesh, NO_NEIGHBOR};
/// use tetcloud_gradient::tet_gradients;
/// let mesh = TetMesh {
///     points: vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
///     tets: vec![[0, 1, 2, 3]],
///     neighbors: vec![[NO_NEIGHBOR; 4]],
/// };
/// let g = tet_gradients(&mesh, &[1.0, 2.0, 3.0, 4.0]).unwrap();
/// assert_eq!(g, vec![DVec3::new(1.0, 2.0, 3.0)]);
/// ```
pub fn tet_gradients(mesh: &TetMesh, values: &[f64]) -> Result<Vec<DVec3>, GradientError> {
    check(mesh, values)?;
    Ok(mesh
        .tets
        .par_iter()
        .map(|tet| {
            tet_gradient(
                tet.map(|v| mesh.points[v as usize]),
                tet_values(values, tet),
            )
            .unwrap_or(DVec3::ZERO)
        })
        .collect())
}

/// Which vertices are estimated: all, or a subset numbered by slots.
#[derive(Clone, Copy)]
enum Targets<'a> {
    /// Every vertex, slot = vertex id.
    All,
    /// `slots[v]` is vertex `v`'s slot, or `u32::MAX` if it is not estimated; `count` slots.
    Some { slots: &'a [u32], count: usize },
}

impl Targets<'_> {
    fn count(self, mesh: &TetMesh) -> usize {
        match self {
            Targets::All => mesh.points.len(),
            Targets::Some { count, .. } => count,
        }
    }

    /// The slot of vertex `v`, if it is estimated.
    #[inline]
    fn slot(self, v: u32) -> Option<usize> {
        match self {
            Targets::All => Some(v as usize),
            Targets::Some { slots, .. } => {
                let s = slots[v as usize];
                (s != u32::MAX).then_some(s as usize)
            }
        }
    }

    /// Whether tetrahedron `tet` touches an estimated vertex.
    #[inline]
    fn touches(self, tet: &[u32; 4]) -> bool {
        match self {
            Targets::All => true,
            Targets::Some { slots, .. } => tet.iter().any(|&v| slots[v as usize] != u32::MAX),
        }
    }
}

/// A per-slot accumulator of `[f64; K]`.
struct Acc<'a, const K: usize> {
    data: Vec<[f64; K]>,
    targets: Targets<'a>,
}

impl<const K: usize> Acc<'_, K> {
    /// Adds `x` to vertex `v`'s sums, if it is estimated.
    #[inline]
    fn add(&mut self, v: u32, x: [f64; K]) {
        if let Some(s) = self.targets.slot(v) {
            for (a, x) in self.data[s].iter_mut().zip(x) {
                *a += x;
            }
        }
    }
}

/// Runs `per_tet(t, accumulator)` over all tetrahedra (that touch a target) in [`ACC_CHUNKS`]
/// fixed chunks, each with its own per-slot accumulator of `[f64; K]`, and sums the chunks in
/// order.
fn accumulate<const K: usize>(
    mesh: &TetMesh,
    targets: Targets<'_>,
    per_tet: impl Fn(usize, &mut Acc<'_, K>) + Sync,
) -> Vec<[f64; K]> {
    let n = targets.count(mesh);
    let nt = mesh.tets.len();
    let chunk = nt.div_ceil(ACC_CHUNKS).max(1);
    let parts: Vec<Vec<[f64; K]>> = (0..ACC_CHUNKS)
        .into_par_iter()
        .map(|c| {
            let mut acc = Acc {
                data: vec![[0.0; K]; n],
                targets,
            };
            for t in (c * chunk).min(nt)..((c + 1) * chunk).min(nt) {
                if targets.touches(&mesh.tets[t]) {
                    per_tet(t, &mut acc);
                }
            }
            acc.data
        })
        .collect();
    let mut out = vec![[0.0; K]; n];
    out.par_iter_mut().enumerate().for_each(|(v, o)| {
        for part in &parts {
            for k in 0..K {
                o[k] += part[v][k];
            }
        }
    });
    out
}

/// Gradient estimates at every vertex with `estimator` (see the crate docs).
///
/// ```
/// use tetcloud_geom::{DVec3, TetMesh, NO_NEIGHBOR};
/// use tetcloud_gradient::{vertex_gradients, Estimator};
/// let mesh = TetMesh {
///     points: vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z, DVec3::splat(1.0)],
///     tets: vec![[0, 1, 2, 3], [4, 3, 2, 1]],
///     neighbors: vec![[1, NO_NEIGHBOR, NO_NEIGHBOR, NO_NEIGHBOR], [0, NO_NEIGHBOR, NO_NEIGHBOR, NO_NEIGHBOR]],
/// };
/// let f: Vec<f64> = mesh.points.iter().map(|p| 3.0 * p.x - p.z).collect();
/// for e in [Estimator::Average, Estimator::VolumeWeighted, Estimator::LeastSquares] {
///     let g = vertex_gradients(&mesh, &f, e).unwrap();
///     assert!(g.iter().all(|g| (*g - DVec3::new(3.0, 0.0, -1.0)).length() < 1e-14));
/// }
/// ```
pub fn vertex_gradients(
    mesh: &TetMesh,
    values: &[f64],
    estimator: Estimator,
) -> Result<Vec<DVec3>, GradientError> {
    check(mesh, values)?;
    Ok(estimate(mesh, values, estimator, Targets::All))
}

fn estimate(
    mesh: &TetMesh,
    values: &[f64],
    estimator: Estimator,
    targets: Targets<'_>,
) -> Vec<DVec3> {
    match estimator {
        Estimator::Average => averaged(mesh, values, false, targets),
        Estimator::VolumeWeighted => averaged(mesh, values, true, targets),
        Estimator::LeastSquares => least_squares(mesh, values, targets),
    }
}

/// The gradient estimates of [`vertex_gradients`] at `vertices` only, in their order
/// (repeats allowed), bit for bit the same; a pass over the mesh that skips tetrahedra
/// touching none of them.
///
/// # Errors
///
/// As [`vertex_gradients`], and [`GradientError::VertexOutOfRange`].
///
/// ```
/// use tetcloud_geom::{DVec3, TetMesh};
/// use tetcloud_gradient::{vertex_gradients, vertex_gradients_at, Estimator};
/// let p = vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE];
/// let mesh = TetMesh::from_tets(p, vec![[0, 1, 2, 3], [1, 4, 2, 3]]);
/// let f: Vec<f64> = mesh.points.iter().map(|p| p.x * p.x + p.y).collect();
/// let all = vertex_gradients(&mesh, &f, Estimator::LeastSquares).unwrap();
/// let some = vertex_gradients_at(&mesh, &f, Estimator::LeastSquares, &[4, 1, 4]).unwrap();
/// assert_eq!(some, vec![all[4], all[1], all[4]]);
/// ```
pub fn vertex_gradients_at(
    mesh: &TetMesh,
    values: &[f64],
    estimator: Estimator,
    vertices: &[u32],
) -> Result<Vec<DVec3>, GradientError> {
    check(mesh, values)?;
    let nv = mesh.points.len();
    let mut slots = vec![u32::MAX; nv];
    let mut count = 0u32;
    for &v in vertices {
        let slot = slots
            .get_mut(v as usize)
            .ok_or(GradientError::VertexOutOfRange {
                vertex: v,
                num_vertices: nv,
            })?;
        if *slot == u32::MAX {
            *slot = count;
            count += 1;
        }
    }
    let targets = Targets::Some {
        slots: &slots,
        count: count as usize,
    };
    let g = estimate(mesh, values, estimator, targets);
    Ok(vertices
        .iter()
        .map(|&v| g[slots[v as usize] as usize])
        .collect())
}

/// Weighted mean of incident tet gradients; weight 1 or the tet's |volume|, 0 if flat.
fn averaged(mesh: &TetMesh, values: &[f64], by_volume: bool, targets: Targets<'_>) -> Vec<DVec3> {
    let acc = accumulate::<4>(mesh, targets, |t, acc| {
        let tet = &mesh.tets[t];
        let p = tet.map(|v| mesh.points[v as usize]);
        let Some(g) = tet_gradient(p, tet_values(values, tet)) else {
            return;
        };
        let w = if by_volume {
            ((p[1] - p[0]).dot((p[2] - p[0]).cross(p[3] - p[0])) / 6.0).abs()
        } else {
            1.0
        };
        for &v in tet {
            acc.add(v, [w * g.x, w * g.y, w * g.z, w]);
        }
    });
    acc.par_iter()
        .map(|a| {
            if a[3] > 0.0 {
                DVec3::new(a[0], a[1], a[2]) / a[3]
            } else {
                DVec3::ZERO
            }
        })
        .collect()
}

/// Least squares over edges (see the crate docs): accumulates the normal matrix (6 entries),
/// the right-hand side (3) per vertex, then solves.
fn least_squares(mesh: &TetMesh, values: &[f64], targets: Targets<'_>) -> Vec<DVec3> {
    const EDGES: [(usize, usize); 6] = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)];
    let acc = accumulate::<9>(mesh, targets, |t, acc| {
        let tet = &mesh.tets[t];
        for (i, j) in EDGES {
            let (vi, vj) = (tet[i] as usize, tet[j] as usize);
            let d = mesh.points[vj] - mesh.points[vi];
            let l2 = d.length_squared();
            if l2 == 0.0 || !l2.is_finite() {
                continue;
            }
            let inv = 1.0 / l2;
            let df = values[vj] - values[vi];
            let m = [
                d.x * d.x * inv,
                d.x * d.y * inv,
                d.x * d.z * inv,
                d.y * d.y * inv,
                d.y * d.z * inv,
                d.z * d.z * inv,
                d.x * df * inv,
                d.y * df * inv,
                d.z * df * inv,
            ];
            // The edge seen from either end gives the same terms (both signs flip).
            for v in [vi, vj] {
                acc.add(v as u32, m);
            }
        }
    });
    let fallback = || averaged(mesh, values, true, targets);
    let mut fallback_cache: Option<Vec<DVec3>> = None;
    let solved: Vec<Option<DVec3>> = acc.par_iter().map(solve_sym3).collect();
    solved
        .into_iter()
        .enumerate()
        .map(|(v, g)| match g {
            Some(g) => g,
            None if acc[v][0] + acc[v][3] + acc[v][5] == 0.0 => DVec3::ZERO,
            None => fallback_cache.get_or_insert_with(fallback)[v],
        })
        .collect()
}

/// Solves the symmetric system `[a00 a01 a02; a01 a11 a12; a02 a12 a22] x = b` by Cholesky;
/// `None` unless the matrix is positive definite with a pivot ratio above `1e-12`.
fn solve_sym3(a: &[f64; 9]) -> Option<DVec3> {
    let [a00, a01, a02, a11, a12, a22, b0, b1, b2] = *a;
    let scale = a00.max(a11).max(a22);
    let tol = scale * 1e-12;
    if scale.is_nan() || scale <= 0.0 || !scale.is_finite() || a00 <= tol {
        return None;
    }
    let l00 = a00.sqrt();
    let l10 = a01 / l00;
    let l20 = a02 / l00;
    let d1 = a11 - l10 * l10;
    if d1 <= tol {
        return None;
    }
    let l11 = d1.sqrt();
    let l21 = (a12 - l20 * l10) / l11;
    let d2 = a22 - l20 * l20 - l21 * l21;
    if d2 <= tol {
        return None;
    }
    let l22 = d2.sqrt();
    let y0 = b0 / l00;
    let y1 = (b1 - l10 * y0) / l11;
    let y2 = (b2 - l20 * y0 - l21 * y1) / l22;
    let x2 = y2 / l22;
    let x1 = (y1 - l21 * x2) / l11;
    let x0 = (y0 - l10 * x1 - l20 * x2) / l00;
    let x = DVec3::new(x0, x1, x2);
    x.is_finite().then_some(x)
}

/// The shading normal for gradient `g`: `−g / |g|`, or `fallback` when `g` has no direction
/// (zero, or not finite). Never NaN for a finite `fallback`.
///
/// ```
/// use tetcloud_geom::DVec3;
/// use tetcloud_gradient::normal_from_gradient;
/// assert_eq!(normal_from_gradient(DVec3::new(0.0, 0.0, 2.0), DVec3::X), -DVec3::Z);
/// assert_eq!(normal_from_gradient(DVec3::ZERO, DVec3::X), DVec3::X);
/// assert_eq!(normal_from_gradient(DVec3::splat(f64::NAN), DVec3::X), DVec3::X);
/// // Huge and tiny gradients still normalize.
/// assert!((normal_from_gradient(DVec3::splat(1e300), DVec3::X).length() - 1.0).abs() < 1e-15);
/// assert!((normal_from_gradient(DVec3::new(0.0, 4e-320, 0.0), DVec3::X) + DVec3::Y).length() < 1e-15);
/// ```
#[must_use]
#[inline]
pub fn normal_from_gradient(g: DVec3, fallback: DVec3) -> DVec3 {
    let m = g.abs().max_element();
    if m.is_nan() || m <= 0.0 || !m.is_finite() {
        return fallback;
    }
    // Scaling by a power of two near 1/m is exact and keeps |g/m| in [1, √3·2].
    let s = if m < f64::MIN_POSITIVE * 4.0 {
        2f64.powi(1000)
    } else {
        1.0 / m
    };
    (-(g * s)).try_normalize().unwrap_or(fallback)
}

/// Shading normals at every vertex: [`vertex_gradients`] then [`normal_from_gradient`] with
/// `fallback` for vertices whose gradient vanishes.
pub fn vertex_normals(
    mesh: &TetMesh,
    values: &[f64],
    estimator: Estimator,
    fallback: DVec3,
) -> Result<Vec<DVec3>, GradientError> {
    let g = vertex_gradients(mesh, values, estimator)?;
    Ok(g.par_iter()
        .map(|&g| normal_from_gradient(g, fallback))
        .collect())
}
