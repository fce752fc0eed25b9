//! 3D Delaunay tetrahedralization of scattered points.
//!
//! Bowyer–Watson insertion on the exact, filtered predicates of `tetcloud-geom`, with
//! Simulation of Simplicity by insertion rank, so that cospherical and coplanar inputs —
//! lattices above all, the main case of Max, Hanrahan & Crawfis (1990) — get a valid
//! Delaunay tetrahedralization. Ranking by insertion makes the point being inserted the most
//! perturbed one, which settles every exact cospherical tie without evaluating anything; the
//! insertion order is seeded, so the output is reproducible. (In general position the output
//! does not depend on the order at all.) Points are
//! inserted in a BRIO order with Hilbert-sorted rounds ([`sort`]). The output is exactly the
//! tetrahedralization of the convex hull: no super-tetrahedron, no flat cells; hull faces are
//! marked with [`NO_NEIGHBOR`].
//!
//! ```
//! use tetcloud_delaunay::{triangulate, check_delaunay, check_topology};
//! use tetcloud_geom::DVec3;
//! // A 3×3×3 lattice: every cube's 8 corners are cospherical.
//! let pts: Vec<DVec3> = (0..27)
//!     .map(|i| DVec3::new((i % 3) as f64, ((i / 3) % 3) as f64, (i / 9) as f64))
//!     .collect();
//! let tri = triangulate(pts).unwrap();
//! check_topology(&tri.mesh).unwrap();
//! check_delaunay(&tri.mesh).unwrap();
//! assert!((tri.mesh.tets.len() as f64) >= 8.0 * 5.0);
//! ```

mod insert;
pub mod sort;
mod tds;
mod validate;

use std::time::{Duration, Instant};

use tetcloud_geom::{collinear, orient3d, DVec3, Orientation, TetMesh, NO_NEIGHBOR};

use crate::tds::{BitSet, INFINITE};
pub use validate::{check_delaunay, check_topology, ValidationError};

/// Largest supported coordinate magnitude: the degree-5 `insphere` determinant of
/// differences must not overflow.
pub const MAX_COORDINATE: f64 = 1e30;
/// Smallest supported bounding-box side: below it the predicates' products (and the rounding
/// errors the exact stages track) could underflow.
pub const MIN_EXTENT: f64 = 1e-30;
/// Smallest supported magnitude of a nonzero coordinate. Every bit of a coordinate at least
/// this large is worth at least `2^-186`, so every exact product of up to five coordinate
/// differences (the degree of `insphere`) is a multiple of `2^-930`, which floating point
/// holds exactly even among subnormals: nothing underflows, and the exact stages stay exact.
/// Below it they need not: a 2×4×4 lattice whose x coordinates are −40 and 2.4e-306 came out
/// with a flat tetrahedron, and points whose x coordinates all lie near −2e-307 made the
/// point location walk cycle (both found by the hostile-input tests). Zero is fine.
pub const MIN_COORDINATE: f64 = 1e-40;

/// Seed of the BRIO shuffle: the insertion order, and so the output, is reproducible.
const BRIO_SEED: u64 = 0x7e7c_1044;

/// Why a point set has no tetrahedralization.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DelaunayError {
    /// Fewer than four distinct points.
    #[error("a tetrahedralization needs at least 4 distinct points, but the input has {distinct}")]
    TooFewPoints {
        /// How many distinct points there are (or a lower bound when counting stopped early).
        distinct: usize,
    },
    /// All points lie on one line.
    #[error("all {count} points lie on one line, so they span no volume")]
    AllCollinear {
        /// Number of input points.
        count: usize,
    },
    /// All points lie in one plane.
    #[error("all {count} points lie in one plane, so they span no volume (planar data needs a 2D triangulation)")]
    AllCoplanar {
        /// Number of input points.
        count: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("point {index} has a non-finite coordinate ({x}, {y}, {z})")]
    NonFinite {
        /// Index of the point in the input.
        index: usize,
        /// Its coordinates.
        x: f64,
        /// y
        y: f64,
        /// z
        z: f64,
    },
    /// The points span so little space that the predicates' products would underflow.
    #[error("the points span only {extent:e} (largest bounding-box side); at least {MIN_EXTENT:e} is supported (rescale the data)")]
    TooSmall {
        /// The largest side of the bounding box.
        extent: f64,
    },
    /// A coordinate is too large for the exact predicates.
    #[error("point {index} has coordinate {value:e}, beyond the supported magnitude {MAX_COORDINATE:e} (rescale the data)")]
    OutOfRange {
        /// Index of the point in the input.
        index: usize,
        /// The offending coordinate.
        value: f64,
    },
    /// A nonzero coordinate too small for the exact predicates.
    #[error("point {index} has coordinate {value:e}, nonzero but smaller than the supported {MIN_COORDINATE:e}: the exact predicates' products would underflow (round it to 0, or rescale the data)")]
    TooTiny {
        /// Index of the point in the input.
        index: usize,
        /// The offending coordinate.
        value: f64,
    },
    /// The point location walk for a point did not end within its step budget (a bug, since
    /// the input checks leave only exact predicates: please report the input).
    #[error("locating point {index} did not end within its step budget (a bug: please report the input)")]
    LocationDidNotEnd {
        /// Index of the point in the input.
        index: usize,
    },
    /// More points than 32-bit vertex ids can address.
    #[error("{count} points exceed the supported maximum of {max}")]
    TooManyPoints {
        /// Number of input points.
        count: usize,
        /// The maximum.
        max: usize,
    },
}

/// A Delaunay tetrahedralization and how it was made.
#[derive(Debug, Clone)]
pub struct Triangulation {
    /// The mesh. Its vertices are the distinct input points in insertion (spatially sorted)
    /// order, which keeps neighbouring vertices close in memory.
    pub mesh: TetMesh,
    /// `input_index[v]`: the input index of mesh vertex `v`.
    pub input_index: Vec<u32>,
    /// `(dropped, kept)` input indices of points that coincide exactly with an earlier one.
    pub duplicates: Vec<(u32, u32)>,
    /// Time spent in the spatial sort.
    pub sort_time: Duration,
    /// Time spent inserting points and compacting the mesh.
    pub insert_time: Duration,
}

/// Progress callback: `(points inserted, total points)`, called every few thousand points.
pub type Progress<'a> = &'a mut dyn FnMut(usize, usize);

/// Tetrahedralizes `points` (3D Delaunay).
///
/// # Errors
/// [`DelaunayError`] for non-finite coordinates, coordinates beyond [`MAX_COORDINATE`] or
/// nonzero ones below [`MIN_COORDINATE`], a
/// bounding box smaller than [`MIN_EXTENT`], fewer than four distinct points, or inputs that
/// are all collinear or all coplanar.
pub fn triangulate(points: Vec<DVec3>) -> Result<Triangulation, DelaunayError> {
    triangulate_with_progress(points, &mut |_, _| {})
}

/// [`triangulate`] with a progress callback.
///
/// # Errors
/// As [`triangulate`].
pub fn triangulate_with_progress(
    points: Vec<DVec3>,
    progress: Progress<'_>,
) -> Result<Triangulation, DelaunayError> {
    let n = points.len();
    if n >= INFINITE as usize / 8 {
        return Err(DelaunayError::TooManyPoints {
            count: n,
            max: INFINITE as usize / 8 - 1,
        });
    }
    if let Some(index) = points.iter().position(|p| !p.is_finite()) {
        let p = points[index];
        return Err(DelaunayError::NonFinite {
            index,
            x: p.x,
            y: p.y,
            z: p.z,
        });
    }
    if let Some((index, value)) = points
        .iter()
        .enumerate()
        .flat_map(|(i, p)| p.to_array().map(|c| (i, c)))
        .find(|&(_, c)| c.abs() > MAX_COORDINATE)
    {
        return Err(DelaunayError::OutOfRange { index, value });
    }
    let extent = match points.first() {
        Some(&first) => {
            let (lo, hi) = points
                .iter()
                .fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p)));
            (hi - lo).max_element()
        }
        None => 0.0,
    };
    if extent > 0.0 && extent < MIN_EXTENT {
        return Err(DelaunayError::TooSmall { extent });
    }
    if let Some((index, value)) = points
        .iter()
        .enumerate()
        .flat_map(|(i, p)| p.to_array().map(|c| (i, c)))
        .find(|&(_, c)| c != 0.0 && c.abs() < MIN_COORDINATE)
    {
        return Err(DelaunayError::TooTiny { index, value });
    }
    if n < 4 {
        return Err(DelaunayError::TooFewPoints { distinct: n });
    }
    let t0 = Instant::now();
    let mut order = sort::brio_order(&points, BRIO_SEED);
    initial_simplex_first(&points, &mut order)?;
    let sorted: Vec<DVec3> = order.iter().map(|&i| points[i as usize]).collect();
    drop(points);
    let sort_time = t0.elapsed();

    let t1 = Instant::now();
    // About 6.75 tetrahedra per point for uniform data, plus the hull's infinite cells; the
    // reserve is virtual memory until used.
    let mut builder = insert::Builder::new(&sorted, extent, n * 7 + 64);
    let mut dup_of: Vec<(u32, u32)> = Vec::new();
    // The vertex the previous point is, or coincides with. Equal points have equal Hilbert
    // keys, so each BRIO round puts copies of a point next to each other: comparing with the
    // previous point finds almost every duplicate without a point-location walk, whose
    // orientation tests are all exactly zero around a copy (the predicates' slow exact path;
    // a million copies on a line took over 10 s under the fuzzer).
    let mut last = 3u32;
    for v in 4..n as u32 {
        if sorted[v as usize] == sorted[v as usize - 1] {
            dup_of.push((v, last));
        } else {
            match builder.insert(v) {
                Ok(Some(w)) => {
                    dup_of.push((v, w));
                    last = w;
                }
                Ok(None) => last = v,
                Err(()) => {
                    return Err(DelaunayError::LocationDidNotEnd {
                        index: order[v as usize] as usize,
                    })
                }
            }
        }
        if v % 16384 == 0 {
            progress(v as usize, n);
        }
    }
    progress(n, n);
    let tds = std::mem::take(&mut builder.tds);
    drop(builder);
    let duplicates = dup_of
        .iter()
        .map(|&(v, w)| (order[v as usize], order[w as usize]))
        .collect();
    let (mesh, input_index) = compact(tds, sorted, order, &dup_of);
    Ok(Triangulation {
        mesh,
        input_index,
        duplicates,
        sort_time,
        insert_time: t1.elapsed(),
    })
}

/// Moves four affinely independent points to the front of `order` (they seed the
/// construction), or reports why none exist.
fn initial_simplex_first(points: &[DVec3], order: &mut [u32]) -> Result<(), DelaunayError> {
    let n = order.len();
    let at = |order: &[u32], k: usize| points[order[k] as usize];
    let a = at(order, 0);
    let i1 = (1..n)
        .find(|&k| at(order, k) != a)
        .ok_or(DelaunayError::TooFewPoints { distinct: 1 })?;
    order.swap(1, i1);
    let b = at(order, 1);
    let i2 = (2..n)
        .find(|&k| !collinear(a, b, at(order, k)))
        .ok_or(DelaunayError::AllCollinear { count: n })?;
    order.swap(2, i2);
    let c = at(order, 2);
    let i3 = (3..n)
        .find(|&k| orient3d(a, b, c, at(order, k)) != Orientation::Zero)
        .ok_or(DelaunayError::AllCoplanar { count: n })?;
    order.swap(3, i3);
    Ok(())
}

/// Drops the infinite (and dead) cells and the duplicate vertices, renumbering in place, so
/// that peak memory stays at the construction's.
fn compact(
    tds: tds::Tds,
    mut points: Vec<DVec3>,
    mut order: Vec<u32>,
    dup_of: &[(u32, u32)],
) -> (TetMesh, Vec<u32>) {
    let mut cells = tds.cells;
    let nt = cells.len();
    let mut dead = BitSet::default();
    for (t, c) in cells.iter().enumerate() {
        if c.v.contains(&INFINITE) {
            dead.insert(t as u32);
        }
    }
    let cell_id = PrefixRank::new(&dead, nt);
    let dead_count: usize = (0..nt.div_ceil(64))
        .map(|b| dead.word(b).count_ones() as usize)
        .sum();
    let kept = nt - dead_count;
    let mut removed_vertices = BitSet::default();
    for &(v, _) in dup_of {
        removed_vertices.insert(v);
    }
    let vertex_id = PrefixRank::new(&removed_vertices, points.len());
    // Zeroed allocations are not resident until written; filling them from the back while
    // releasing the cells' tail keeps the peak near the construction's own.
    let mut tets = vec![[0u32; 4]; kept];
    let mut neighbors = vec![[0u32; 4]; kept];
    const CHUNK: usize = 1 << 12;
    while !cells.is_empty() {
        let start = cells.len().saturating_sub(CHUNK);
        for (t, c) in cells.iter().enumerate().skip(start) {
            if dead.contains(t as u32) {
                continue;
            }
            let id = cell_id.rank(t as u32) as usize;
            tets[id] = if dup_of.is_empty() {
                c.v
            } else {
                c.v.map(|w| vertex_id.rank(w))
            };
            neighbors[id] = c.n.map(|n| {
                if dead.contains(n) {
                    NO_NEIGHBOR
                } else {
                    cell_id.rank(n)
                }
            });
        }
        cells.truncate(start);
        cells.shrink_to_fit();
    }
    if !dup_of.is_empty() {
        let mut w = 0;
        for v in 0..points.len() {
            if !removed_vertices.contains(v as u32) {
                points[w] = points[v];
                order[w] = order[v];
                w += 1;
            }
        }
        points.truncate(w);
        order.truncate(w);
    }
    (
        TetMesh {
            points,
            tets,
            neighbors,
        },
        order,
    )
}

/// New id of an item after dropping the items in a bit set: its index minus the number of
/// dropped items before it, from per-64-block prefix counts.
struct PrefixRank<'a> {
    dropped: &'a BitSet,
    before_block: Vec<u32>,
}

impl<'a> PrefixRank<'a> {
    fn new(dropped: &'a BitSet, n: usize) -> Self {
        let blocks = n.div_ceil(64);
        let mut before_block = Vec::with_capacity(blocks);
        let mut count = 0u32;
        for b in 0..blocks {
            before_block.push(count);
            count += dropped.word(b).count_ones();
        }
        PrefixRank {
            dropped,
            before_block,
        }
    }

    #[inline]
    fn rank(&self, i: u32) -> u32 {
        let b = (i >> 6) as usize;
        let below = self.dropped.word(b) & ((1u64 << (i & 63)) - 1);
        i - self.before_block[b] - below.count_ones()
    }
}
