//! The power sort (paper §7): key each tetrahedron by the power distance of the eye to its
//! circumsphere, sort, then *check exactly every face the keys cannot vouch for, and repair*.
//!
//! # Keys
//!
//! With `O` the centre of the mesh's bounding box, `C' = C − O` and `V' = V − O`,
//! `g(V, A) = |V'|² − 2 V'·C' + p_A` with `p_A = |C'|² − r²`, the power of `O`. The view-free
//! part `(C', p_A)` is computed once in [`PowerSort::new`]; a view only costs
//! `k_A = p_A − 2 V'·C'` per tet (the constant `|V'|²` is dropped). `p_A` is evaluated as
//! `2 a'·C' − |a'|²` from a vertex `a' = a − O`, which has no `|C|² − r²` cancellation for the
//! huge spheres of hull slivers. For an orthographic view along `d` the eye is `−t·d`,
//! `t → ∞`: `g = t² + 2t d·C' + p_A + …`, so the key is `d·C'` and the next term, `p_A`, breaks
//! its ties.
//!
//! Exactly equal keys (all tets of one lattice cube share a sphere) are then ordered by a
//! secondary key: `p_A` and then `d·centroid` for orthographic views, the squared distance from
//! the eye to the centroid for perspective ones, and finally the tet index.
//!
//! # Sorting
//!
//! Keys are quantized monotonically to 32 bits (linearly between the 0.1% and 99.9% quantiles
//! of a fixed sample of the keys, saturating outside, so hull slivers' enormous keys do not
//! squeeze the bulk together), packed with the tet index into one `u64` and radix sorted
//! (module `radix`); runs of equal quantized keys are then re-sorted by the full comparison
//! (primary key bits, secondary key, index). The result is exactly the order of that
//! comparison, whatever the quantization, the algorithm or the number of threads.
//!
//! # Which faces are checked
//!
//! [`PowerSort::new`] certifies, with exact `orient3d` and `insphere`, that a face's neighbour
//! lies on the far side and its far vertex is not strictly inside the tet's circumsphere. For
//! such a face `g(V, A) − g(V, B)` is a non-negative multiple of `orient3d(face, V)`
//! (Edelsbrunner's lemma, §7): the cell on the eye's side has the smaller *exact* key, with
//! equality for every eye only when the two spheres coincide, and on the face's plane. Every
//! key also carries a rigorous bound `B` on its rounding error, circumcentre included
//! (module `key`). So when the intervals `k̂_A ± B_A` and `k̂_B ± B_B` are disjoint, the exact
//! keys differ in the same order as the computed ones, the sort followed it, and the face is
//! right without an exact test. All other faces — uncertified ones, cospherical ties, eyes on
//! or within rounding of the face's plane — get the exact side test below. The intervals are
//! kept as outward-rounded `f32` pairs (8 bytes per tet): on a random 1M-tet mesh about 100 of
//! a generic view's 2M interior faces then need the exact test.
//!
//! # Why the result is exact anyway
//!
//! Keys are rounded and can tie; the contract is about exact plane sides. So after sorting,
//! every interior face `(A, B)` that the fast path above cannot vouch for is tested with the
//! exact [`View::side_of`]. A face whose front cell sorted after its back cell is a
//! *violation*. For each violation the positions
//! `[pos(B), pos(A)]` form an interval; overlapping intervals are merged. Each merged interval
//! is re-ordered by Kahn's algorithm on the exact face constraints among its own cells, with
//! the sort position as priority (so nothing moves that need not). Every constraint between a
//! cell inside an interval and one outside it, or between two intervals, already held in the
//! sorted order and still holds, because cells only move within their interval; and a
//! constraint path leaving and re-entering an interval cannot exist (it would need a position
//! both above and below the interval). So the repaired order satisfies *every* exact face
//! constraint, whatever the rounding did, as long as the constraint graph has no cycle. On a
//! Delaunay (or any regular) tetrahedralization it has none (Edelsbrunner 1989, the lemma in
//! §7); on other meshes a cycle is reported as [`OrderError::Cycle`], never rendered wrongly.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use rayon::prelude::*;
use tetcloud_geom::{insphere, orient3d, DVec3, Orientation, SphereSide, TetMesh, NO_NEIGHBOR};

mod clusters;

use crate::cycle::find_cycle;
use crate::key::{centroid_key, tet_key, KeyBound};
use crate::radix::{item, key_bits, sort_items, SortAlgorithm};
use crate::spatial::morton_order;
use crate::{Cycle, OrderError, SortDirection, View};
use clusters::Clusters;

/// Tets per parallel work item in the key and check passes.
const CHUNK: usize = 4096;

/// A tetrahedral mesh prepared for repeated visibility sorts: circumspheres and adjacency are
/// checked and cached once, each [`PowerSort::order`] then costs a key pass, a sort and an
/// exact check of every interior face.
///
/// ```
/// use tetcloud_geom::{DVec3, TetMesh, NO_NEIGHBOR};
/// use tetcloud_order::{PowerSort, SortDirection, View};
/// // Two tets sharing the face (1, 2, 3).
/// let mesh = TetMesh {
///     points: vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z, DVec3::splat(1.0)],
///     tets: vec![[0, 1, 2, 3], [4, 3, 2, 1]],
///     neighbors: vec![[1, NO_NEIGHBOR, NO_NEIGHBOR, NO_NEIGHBOR], [0, NO_NEIGHBOR, NO_NEIGHBOR, NO_NEIGHBOR]],
/// };
/// let sorter = PowerSort::new(&mesh).unwrap();
/// let view = View::perspective(DVec3::splat(-5.0)).unwrap();
/// let order = sorter.order(&view, SortDirection::FrontToBack).unwrap();
/// assert_eq!(order.cells, vec![0, 1]);
/// ```
#[derive(Clone, Debug)]
pub struct PowerSort<'m> {
    mesh: &'m TetMesh,
    /// Tets sharing a circumsphere exactly, sorted as one item and ordered directly (module
    /// `clusters`); `None` when no two tets share a sphere.
    clusters: Option<Clusters>,
    origin: DVec3,
    /// Tets in a spatially coherent order (Morton order of their centroids), so that the face
    /// check's accesses to a neighbour's data mostly hit the cache. All per-tet arrays below
    /// are indexed by *slot* in this order; `order[slot]` is the tet, `rank[tet]` its slot.
    order: Vec<u32>,
    rank: Vec<u32>,
    /// Neighbour slots per slot, face `i` as in the mesh; a hull face names the sentinel slot
    /// `num_tets`, whose key interval is separated from every finite one.
    neighbors: Vec<[u32; 4]>,
    /// `C − origin` per tet.
    centers: Vec<DVec3>,
    /// Power of `origin` with respect to each circumsphere.
    powers: Vec<f64>,
    /// Rigorous bound on `‖centers[t] − (C − origin)‖∞` ([`crate::key`]).
    center_errors: Vec<f64>,
    /// Bit `i` of `exact_faces[slot]`: face `i` (towards a neighbour in a higher slot) is not
    /// certified by the lemma and is always tested exactly.
    exact_faces: Vec<u8>,
    /// `centroid − origin` per slot, rounded to `f32`: only the secondary key of exact ties
    /// uses it, and any deterministic tie-break is correct (violations are repaired), so 12
    /// bytes and one load beat recomputing it from four vertices in every comparison.
    centroids: Vec<[f32; 3]>,
    /// `≥ ‖a − origin‖₁` for every vertex `a`.
    h1: f64,
    algorithm: SortAlgorithm,
}

/// A visibility order and what it took to make it exact.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct VisibilityOrder {
    /// Cell (tet) indices in the requested [`SortDirection`].
    pub cells: Vec<u32>,
    /// Counters from the exact check and repair.
    pub stats: OrderStats,
}

/// What the exact check found after the key sort.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OrderStats {
    /// Interior faces whose exact constraint the key order got wrong.
    pub violations: usize,
    /// Merged intervals that were re-ordered.
    pub intervals: usize,
    /// Cells inside those intervals.
    pub repaired_cells: usize,
    /// Interior faces decided by the exact side test: those whose keys were too close (or
    /// whose face is not certified locally Delaunay) to skip it, and the faces inside
    /// cospherical clusters, which are ordered by it directly.
    pub exact_tests: usize,
}

/// How a view turns a tet's `(C', p)` into its primary key. The key pass and [`Keys::cmp`]
/// both call [`KeyFn::eval`], so they see bit-identical keys.
#[derive(Clone, Copy, Debug)]
struct KeyFn {
    /// `2(V − O)` for a perspective view.
    v2: DVec3,
    /// The direction of an orthographic view.
    ortho: Option<DVec3>,
}

impl KeyFn {
    #[inline]
    fn eval(&self, center: DVec3, power: f64) -> f64 {
        match self.ortho {
            Some(d) => d.dot(center),
            None => power - self.v2.dot(center),
        }
    }
}

/// Per-view keys. `intervals[t]` is an `f32` interval, scaled by a power of two and rounded
/// outward, that contains both the computed key `k̂` of tet `t` and the exact key (`k̂ ± B`,
/// module `key`). Eight bytes per tet keep the face check's random accesses cache-friendly;
/// the `f64` key itself is recomputed where the sort's comparison needs it.
struct Keys<'a> {
    intervals: Vec<[f32; 2]>,
    key_fn: KeyFn,
    sorter: &'a PowerSort<'a>,
    view: View,
}

impl Keys<'_> {
    /// The computed primary key of the tet in `slot`.
    #[inline]
    fn key(&self, slot: usize) -> f64 {
        self.key_fn
            .eval(self.sorter.centers[slot], self.sorter.powers[slot])
    }

    /// Secondary key for exact primary ties (see the module docs), of the tet in `slot`.
    #[inline]
    fn secondary(&self, slot: usize) -> (f64, f64) {
        let s = self.sorter;
        let [x, y, z] = s.centroids[slot];
        let centroid = DVec3::new(f64::from(x), f64::from(y), f64::from(z));
        match self.view {
            View::Perspective { eye } => ((eye - s.origin - centroid).length_squared(), 0.0),
            View::Orthographic { direction } => (s.powers[slot], direction.dot(centroid)),
        }
    }

    /// The tuple that [`Keys::cmp`] compares lexicographically, for tet `x`.
    fn sort_key(&self, x: u32) -> (u64, f64, f64, u32) {
        let xi = self.sorter.rank[x as usize] as usize;
        let (s0, s1) = self.secondary(xi);
        (key_bits(self.key(xi)), s0, s1, x)
    }

    /// The total order the sort produces on tets `x` and `y`: primary bits, secondary key,
    /// tet index.
    fn cmp(&self, x: u32, y: u32) -> Ordering {
        let rank = &self.sorter.rank;
        let (xi, yi) = (rank[x as usize] as usize, rank[y as usize] as usize);
        key_bits(self.key(xi))
            .cmp(&key_bits(self.key(yi)))
            .then_with(|| {
                let (sx, sy) = (self.secondary(xi), self.secondary(yi));
                sx.0.total_cmp(&sy.0)
                    .then(sx.1.total_cmp(&sy.1))
                    .then(x.cmp(&y))
            })
    }
}

/// An `f32` strictly below `x`: `x` rounded to nearest, then one `f32` step down. It is
/// below the `f64` `x` by at least half an `f32` ulp, so also below any real number that `x`
/// approximates to within an `f64` ulp. (Unconditional, so branch-free; `NaN` stays `NaN`.)
#[inline]
fn f32_below(x: f64) -> f32 {
    (x as f32).next_down()
}

/// Mirror of [`f32_below`].
#[inline]
fn f32_above(x: f64) -> f32 {
    (x as f32).next_up()
}

impl<'m> PowerSort<'m> {
    /// Prepares `mesh`: checks vertex ids, finiteness, non-flat tets and symmetric adjacency,
    /// computes every circumsphere with its error bound, and certifies with exact predicates
    /// which interior faces satisfy Edelsbrunner's lemma (see the module docs).
    pub fn new(mesh: &'m TetMesh) -> Result<Self, OrderError> {
        crate::check::check_tet_mesh(mesh)?;
        let (lo, hi) = mesh.points.iter().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        let origin = if mesh.points.is_empty() {
            DVec3::ZERO
        } else {
            (lo + hi) * 0.5
        };
        // ‖a − O‖₁ ≤ Σᵢ max(|loᵢ − Oᵢ|, |hiᵢ − Oᵢ|); the margin covers the roundings here
        // and in fl(a − O).
        let h1 = if mesh.points.is_empty() {
            0.0
        } else {
            (lo - origin).abs().max((hi - origin).abs()).element_sum() * (1.0 + 1e-12)
        };
        let nt = mesh.num_tets();
        let order = morton_order(nt, lo, hi, |t| {
            mesh.tet_points(t).iter().copied().sum::<DVec3>() * 0.25
        });
        let mut rank = vec![0u32; nt];
        for (slot, &t) in order.iter().enumerate() {
            rank[t as usize] = slot as u32;
        }
        let mut neighbors = vec![[NO_NEIGHBOR; 4]; nt];
        let mut centers = vec![DVec3::ZERO; nt];
        let mut powers = vec![0.0; nt];
        let mut center_errors = vec![0.0; nt];
        let mut exact_faces = vec![0u8; nt];
        let mut cospherical = vec![0u8; nt];
        let mut centroids = vec![[0.0f32; 3]; nt];
        centroids
            .par_chunks_mut(CHUNK)
            .enumerate()
            .for_each(|(ci, out)| {
                for (k, c) in out.iter_mut().enumerate() {
                    let t = order[ci * CHUNK + k] as usize;
                    let g = mesh.tet_points(t).iter().copied().sum::<DVec3>() * 0.25 - origin;
                    *c = [g.x as f32, g.y as f32, g.z as f32];
                }
            });
        centers
            .par_chunks_mut(CHUNK)
            .zip(powers.par_chunks_mut(CHUNK))
            .zip(center_errors.par_chunks_mut(CHUNK))
            .zip(exact_faces.par_chunks_mut(CHUNK))
            .zip(neighbors.par_chunks_mut(CHUNK))
            .zip(cospherical.par_chunks_mut(CHUNK))
            .enumerate()
            .try_for_each(|(ci, (((((cs, ps), es), fs), ns), sph))| {
                for k in 0..cs.len() {
                    let slot = ci * CHUNK + k;
                    let t = order[slot] as usize;
                    let p = mesh.tet_points(t);
                    // A nearly flat cell whose float circumsphere fails still has a key, if it
                    // is not exactly flat: a guess whose faces are all tested exactly.
                    let key = tet_key(p, origin)
                        .or_else(|| {
                            (orient3d(p[0], p[1], p[2], p[3]) != Orientation::Zero)
                                .then(|| centroid_key(p, origin))
                                .flatten()
                        })
                        .ok_or(OrderError::FlatTet { tet: t as u32 })?;
                    cs[k] = key.center;
                    ps[k] = key.power;
                    es[k] = key.center_error;
                    ns[k] = mesh.neighbors[t].map(|n| {
                        if n == NO_NEIGHBOR {
                            nt as u32
                        } else {
                            rank[n as usize]
                        }
                    });
                    (fs[k], sph[k]) =
                        uncertified_faces(mesh, t, |n| rank[n as usize] as usize > slot);
                }
                Ok(())
            })?;
        let clusters = Clusters::find(mesh, &neighbors, &cospherical, &order);
        drop(cospherical);
        Ok(PowerSort {
            mesh,
            clusters,
            origin,
            order,
            rank,
            neighbors,
            centers,
            powers,
            center_errors,
            exact_faces,
            centroids,
            h1,
            algorithm: SortAlgorithm::default(),
        })
    }

    /// Uses `algorithm` for the key sort (the result is the same; only the speed differs).
    #[must_use]
    pub fn with_algorithm(mut self, algorithm: SortAlgorithm) -> Self {
        self.algorithm = algorithm;
        self
    }

    /// The mesh this sorter was prepared for.
    #[must_use]
    pub fn mesh(&self) -> &'m TetMesh {
        self.mesh
    }

    /// Interior faces that [`PowerSort::new`] could not certify for the lemma (not locally
    /// Delaunay, or folded); they are tested exactly in every view.
    #[must_use]
    pub fn uncertified_faces(&self) -> usize {
        self.exact_faces
            .par_iter()
            .map(|m| m.count_ones() as usize)
            .sum()
    }

    /// A visibility order for `view`, exact with respect to every interior face (see the
    /// module docs). Errors on an invalid view, or with the cycle when the face constraints
    /// of a non-Delaunay mesh are cyclic.
    pub fn order(
        &self,
        view: &View,
        direction: SortDirection,
    ) -> Result<VisibilityOrder, OrderError> {
        view.validate()?;
        let (keys, mut items) = self.keys(view);
        let mut cells = self.sorted(&keys, &mut items);
        drop(items);
        let mut cluster_tests = 0;
        if let Some(cl) = &self.clusters {
            (cells, cluster_tests) = self.expand_clusters(cl, &cells, view)?;
        }
        let (mut violations, exact_tests) = self.violations(&keys, view);
        let mut stats = OrderStats {
            violations: violations.len(),
            exact_tests: exact_tests + cluster_tests,
            ..OrderStats::default()
        };
        if !violations.is_empty() {
            let (intervals, repaired) = self.repair(&mut cells, &mut violations, view)?;
            stats.intervals = intervals;
            stats.repaired_cells = repaired;
        }
        if direction == SortDirection::BackToFront {
            cells.reverse();
        }
        Ok(VisibilityOrder { cells, stats })
    }

    /// Keys and their bounds, and the quantized `(key, index)` items to sort.
    fn keys<'a>(&'a self, view: &View) -> (Keys<'a>, Vec<u64>) {
        let n = self.centers.len();
        let (key_fn, bound) = match *view {
            View::Perspective { eye } => {
                let v2 = 2.0 * (eye - self.origin);
                let f = KeyFn { v2, ortho: None };
                (f, KeyBound::perspective(v2, self.h1))
            }
            View::Orthographic { direction } => {
                let f = KeyFn {
                    v2: DVec3::ZERO,
                    ortho: Some(direction),
                };
                (f, KeyBound::orthographic(direction))
            }
        };
        let quantize = Quantizer::from_sample(n, |t| key_fn.eval(self.centers[t], self.powers[t]));
        // Scaling by a power of two is exact (for normal results), so it only moves the keys
        // into f32's range.
        let scale = quantize.f32_scale();
        let mut intervals = vec![[0.0f32; 2]; n + 1];
        // The hull sentinel: above every finite interval, so hull faces are skipped by the
        // separation test (and explicitly in the slow path).
        intervals[n] = [f32::INFINITY, f32::INFINITY];
        let slot_key = |slot: usize| -> ([f32; 2], u64) {
            let (c, p, e) = (
                self.centers[slot],
                self.powers[slot],
                self.center_errors[slot],
            );
            let key = key_fn.eval(c, p);
            let b = bound.bound(e, c, key);
            (
                [f32_below((key - b) * scale), f32_above((key + b) * scale)],
                item(quantize.apply(key), self.order[slot]),
            )
        };
        let items = if let Some(cl) = &self.clusters {
            // One item per cluster, keyed by its first member; every member gets that key's
            // interval, which holds all their (equal) exact keys.
            let per_cluster: Vec<([f32; 2], u64)> = (0..cl.len())
                .into_par_iter()
                .with_min_len(CHUNK)
                .map(|c| slot_key(cl.members(c)[0] as usize))
                .collect();
            intervals[..n]
                .par_chunks_mut(CHUNK)
                .enumerate()
                .for_each(|(ci, out)| {
                    for (k, o) in out.iter_mut().enumerate() {
                        *o = per_cluster[cl.of_slot[ci * CHUNK + k] as usize].0;
                    }
                });
            per_cluster.into_iter().map(|(_, it)| it).collect()
        } else {
            let mut items = vec![0u64; n];
            intervals[..n]
                .par_chunks_mut(CHUNK)
                .zip(items.par_chunks_mut(CHUNK))
                .enumerate()
                .for_each(|(ci, (out, its))| {
                    for (k, (o, it)) in out.iter_mut().zip(its.iter_mut()).enumerate() {
                        (*o, *it) = slot_key(ci * CHUNK + k);
                    }
                });
            items
        };
        (
            Keys {
                intervals,
                key_fn,
                sorter: self,
                view: *view,
            },
            items,
        )
    }

    /// Sorts by the quantized key, then re-sorts runs of equal quantized keys by
    /// [`Keys::cmp`]. The quantization is monotone, so this is exactly the order of
    /// [`Keys::cmp`].
    fn sorted(&self, keys: &Keys<'_>, items: &mut Vec<u64>) -> Vec<u32> {
        let mut scratch = Vec::new();
        sort_items(items, &mut scratch, self.algorithm);
        drop(scratch);
        let mut cells: Vec<u32> = items.par_iter().map(|&x| x as u32).collect();
        let mut start = 0;
        let mut run: Vec<(u64, f64, f64, u32)> = Vec::new();
        while start < items.len() {
            let q = items[start] >> 32;
            let mut end = start + 1;
            while end < items.len() && items[end] >> 32 == q {
                end += 1;
            }
            if end - start > 1 {
                // Keys::cmp's order, with each cell's key bits and secondary key computed
                // once (not per comparison: lattice runs are long and mostly exact ties).
                run.clear();
                run.extend(cells[start..end].iter().map(|&c| keys.sort_key(c)));
                run.sort_unstable_by(|a, b| {
                    a.0.cmp(&b.0)
                        .then(a.1.total_cmp(&b.1))
                        .then(a.2.total_cmp(&b.2))
                        .then(a.3.cmp(&b.3))
                });
                for (dst, k) in cells[start..end].iter_mut().zip(&run) {
                    *dst = k.3;
                }
            }
            start = end;
        }
        cells
    }

    /// The sorted cluster representatives expanded into their members, each cluster in its
    /// own exact topological order for `view` (module `clusters`), in parallel over runs of
    /// clusters.
    fn expand_clusters(
        &self,
        cl: &Clusters,
        reps: &[u32],
        view: &View,
    ) -> Result<(Vec<u32>, usize), OrderError> {
        let cluster_of = |rep: u32| cl.of_slot[self.rank[rep as usize] as usize] as usize;
        // First each cluster's own order, cluster by cluster: clusters are numbered in slot
        // order, so this walks the mesh's arrays in memory order (in the sorted order it
        // would jump across the whole mesh for every cluster's faces and points).
        let mut ordered = vec![0u32; self.centers.len()];
        let mut jobs: Vec<(std::ops::Range<usize>, &mut [u32])> = Vec::new();
        let mut rest: &mut [u32] = &mut ordered;
        for first in (0..cl.len()).step_by(CHUNK) {
            let clusters = first..(first + CHUNK).min(cl.len());
            let size = (cl.start[clusters.end] - cl.start[clusters.start]) as usize;
            let (head, tail) = rest.split_at_mut(size);
            jobs.push((clusters, head));
            rest = tail;
        }
        let tested = jobs
            .into_par_iter()
            .map(|(clusters, out)| {
                let (mut at, mut tested) = (0, 0);
                for c in clusters {
                    let len = cl.members(c).len();
                    tested += self.order_cluster(cl, c, view, &mut out[at..at + len])?;
                    at += len;
                }
                Ok::<usize, OrderError>(tested)
            })
            .try_reduce(|| 0, |a, b| Ok(a + b))?;
        // Then the clusters in the sorted order of their representatives.
        let mut cells = vec![0u32; self.centers.len()];
        let mut jobs: Vec<(&[u32], &mut [u32])> = Vec::new();
        let mut rest: &mut [u32] = &mut cells;
        for run in reps.chunks(CHUNK) {
            let size: usize = run.iter().map(|&r| cl.members(cluster_of(r)).len()).sum();
            let (head, tail) = rest.split_at_mut(size);
            jobs.push((run, head));
            rest = tail;
        }
        jobs.into_par_iter().for_each(|(run, out)| {
            let mut at = 0;
            for &rep in run {
                let c = cluster_of(rep);
                let own = &ordered[cl.start[c] as usize..cl.start[c + 1] as usize];
                out[at..at + own.len()].copy_from_slice(own);
                at += own.len();
            }
        });
        Ok((cells, tested))
    }

    /// Every interior face whose exact constraint the order of [`Keys::cmp`] breaks, as
    /// `(front, back)`, and the number of faces that needed the exact test. A face is skipped
    /// when it is certified ([`PowerSort::new`]) and its key intervals are disjoint: then
    /// the lemma says the exact keys are in the exact side test's order, and the sort followed
    /// them.
    fn violations(&self, keys: &Keys<'_>, view: &View) -> (Vec<(u32, u32)>, usize) {
        let mesh = self.mesh;
        let hull = self.centers.len() as u32;
        let per_chunk: Vec<(Vec<(u32, u32)>, usize)> = self
            .neighbors
            .par_chunks(CHUNK)
            .enumerate()
            .map(|(ci, rows)| {
                let mut found = Vec::new();
                let mut tested = 0;
                for (k, row) in rows.iter().enumerate() {
                    let slot = (ci * CHUNK + k) as u32;
                    // Branch-free over the four faces: which need the exact test? Disjoint
                    // intervals mean the exact keys differ, and so do the computed keys, in
                    // the same order (each interval holds both), so the sort got the pair in
                    // the exact keys' order. `NaN` intervals are never disjoint.
                    let [xl, xh] = keys.intervals[slot as usize];
                    let mut need = self.exact_faces[slot as usize];
                    for (i, &ns) in row.iter().enumerate() {
                        let [yl, yh] = keys.intervals[ns as usize];
                        let separated = (xh < yl) | (yh < xl);
                        need |= u8::from((ns > slot) & !separated) << i;
                    }
                    // Faces inside a cluster hold by construction (module `clusters`).
                    if let Some(cl) = &self.clusters {
                        need &= !cl.internal[slot as usize];
                    }
                    if need == 0 {
                        continue;
                    }
                    for (i, &ns) in row.iter().enumerate() {
                        if need & (1 << i) == 0 || ns == hull {
                            continue;
                        }
                        tested += 1;
                        let (t, n) = (self.order[slot as usize], self.order[ns as usize]);
                        let [a, b, c] = mesh.face_vertices(t as usize, i);
                        let p = &mesh.points;
                        let (front, back) =
                            match view.side_of(p[a as usize], p[b as usize], p[c as usize]) {
                                Orientation::Negative => (t, n),
                                Orientation::Positive => (n, t),
                                Orientation::Zero => continue,
                            };
                        // Across clusters, the sorted order is that of the representatives.
                        let (f, b) = match &self.clusters {
                            Some(cl) => {
                                (cl.rep_of_tet[front as usize], cl.rep_of_tet[back as usize])
                            }
                            None => (front, back),
                        };
                        if keys.cmp(f, b) == Ordering::Greater {
                            found.push((front, back));
                        }
                    }
                }
                (found, tested)
            })
            .collect();
        let tested = per_chunk.iter().map(|c| c.1).sum();
        let found = per_chunk.into_iter().flat_map(|c| c.0).collect();
        (found, tested)
    }

    /// Re-orders the merged intervals spanned by `violations` (see the module docs).
    /// Returns the number of intervals and of cells in them.
    fn repair(
        &self,
        cells: &mut [u32],
        violations: &mut [(u32, u32)],
        view: &View,
    ) -> Result<(usize, usize), OrderError> {
        let mut position = vec![0u32; cells.len()];
        for (i, &c) in cells.iter().enumerate() {
            position[c as usize] = i as u32;
        }
        let mut spans: Vec<(u32, u32)> = violations
            .iter()
            .map(|&(front, back)| (position[back as usize], position[front as usize]))
            .collect();
        spans.sort_unstable();
        let mut merged: Vec<(u32, u32)> = Vec::new();
        for (lo, hi) in spans {
            match merged.last_mut() {
                Some(last) if lo <= last.1 => last.1 = last.1.max(hi),
                _ => merged.push((lo, hi)),
            }
        }
        let mut repaired = 0;
        // One set of buffers for all intervals: lattices have thousands of tiny ones, where
        // allocating per interval cost more than the reordering.
        let mut scratch = RepairScratch::default();
        for &(lo, hi) in &merged {
            let range = lo as usize..hi as usize + 1;
            repaired += range.len();
            self.reorder_interval(&cells[range.clone()], lo, &position, view, &mut scratch)?;
            cells[range].copy_from_slice(&scratch.out);
        }
        Ok((merged.len(), repaired))
    }

    /// Kahn's algorithm on the exact constraints among `cells` (the positions `lo..`), with the
    /// position as priority; the new order is left in `scratch.out`.
    fn reorder_interval(
        &self,
        cells: &[u32],
        lo: u32,
        position: &[u32],
        view: &View,
        scratch: &mut RepairScratch,
    ) -> Result<(), OrderError> {
        let mesh = self.mesh;
        let m = cells.len();
        let RepairScratch {
            successors,
            indegree,
            heap,
            out,
        } = scratch;
        successors.clear();
        successors.resize(m, [u32::MAX; 4]);
        indegree.clear();
        indegree.resize(m, 0);
        heap.clear();
        out.clear();
        let local = |c: u32| -> Option<usize> {
            let p = position[c as usize];
            (p >= lo && ((p - lo) as usize) < m).then(|| (p - lo) as usize)
        };
        // successors[k]: local ids of the cells that local cell k must precede.
        for (k, &c) in cells.iter().enumerate() {
            for (i, &n) in mesh.neighbors[c as usize].iter().enumerate() {
                if n == NO_NEIGHBOR {
                    continue;
                }
                let Some(kn) = local(n) else { continue };
                let [a, b, cc] = mesh.face_vertices(c as usize, i);
                let p = &mesh.points;
                if view.side_of(p[a as usize], p[b as usize], p[cc as usize])
                    == Orientation::Negative
                {
                    successors[k][i] = kn as u32;
                    indegree[kn] += 1;
                }
            }
        }
        heap.extend(
            (0..m as u32)
                .filter(|&k| indegree[k as usize] == 0)
                .map(std::cmp::Reverse),
        );
        while let Some(std::cmp::Reverse(k)) = heap.pop() {
            out.push(cells[k as usize]);
            for &s in &successors[k as usize] {
                if s != u32::MAX {
                    indegree[s as usize] -= 1;
                    if indegree[s as usize] == 0 {
                        heap.push(std::cmp::Reverse(s));
                    }
                }
            }
        }
        if out.len() < m {
            let remaining: Vec<usize> = (0..m).filter(|&k| indegree[k] > 0).collect();
            let cycle = find_cycle(&remaining, |k, push| {
                // Predecessors of local cell k: cells whose successor list names k.
                let c = cells[k] as usize;
                for &n in &mesh.neighbors[c] {
                    if let Some(kn) = (n != NO_NEIGHBOR).then(|| local(n)).flatten() {
                        if indegree[kn] > 0 && successors[kn].contains(&(k as u32)) {
                            push(kn);
                        }
                    }
                }
            });
            let cells_in_cycle: Vec<u32> = cycle.iter().map(|&k| cells[k]).collect();
            return Err(OrderError::Cycle(Cycle::new(
                cells_in_cycle,
                |t| mesh.tet_points(t as usize).iter().copied().sum::<DVec3>() * 0.25,
                m - out.len(),
            )));
        }
        Ok(())
    }
}

/// Buffers of [`PowerSort::reorder_interval`], reused across intervals.
#[derive(Default)]
struct RepairScratch {
    successors: Vec<[u32; 4]>,
    indegree: Vec<u32>,
    heap: BinaryHeap<std::cmp::Reverse<u32>>,
    out: Vec<u32>,
}

/// A monotone map from keys to `u32`: finite keys spread linearly from `lo`, saturating at
/// both ends, the non-finite ones to whichever end [`key_bits`] puts them. `x ≤ y` in [`key_bits`] order implies
/// `apply(x) ≤ apply(y)` (rounding is monotone and `as u32` saturates).
struct Quantizer {
    lo: f64,
    scale: f64,
    /// Largest magnitude of the bulk of the keys.
    magnitude: f64,
}

impl Quantizer {
    /// Spreads the bulk of the keys (between the 0.1% and 99.9% quantiles of a fixed,
    /// evenly spaced sample of `key_of(0..n)`) over the `u32` range; the outliers (hull
    /// slivers have enormous keys) clamp to the ends, where they are few enough for the
    /// comparison re-sort of equal quantized keys.
    fn from_sample(n: usize, key_of: impl Fn(usize) -> f64) -> Self {
        const SAMPLE: usize = 1 << 14;
        let stride = n.div_ceil(SAMPLE).max(1);
        let mut sample: Vec<f64> = (0..n)
            .step_by(stride)
            .map(key_of)
            .filter(|k| k.is_finite())
            .collect();
        sample.sort_unstable_by(f64::total_cmp);
        let Some((&first, &last)) = sample.first().zip(sample.last()) else {
            return Quantizer::new(0.0, 0.0);
        };
        let cut = sample.len() / 1024;
        let (lo, hi) = (sample[cut], sample[sample.len() - 1 - cut]);
        if lo < hi {
            Quantizer::new(lo, hi)
        } else {
            Quantizer::new(first, last)
        }
    }

    fn new(lo: f64, hi: f64) -> Self {
        let span = hi - lo;
        let scale = if span > 0.0 && span.is_finite() {
            // Slightly under 2³² / span, so hi maps below 2³².
            4_294_967_040.0 / span
        } else {
            0.0
        };
        Quantizer {
            lo,
            scale,
            magnitude: lo.abs().max(hi.abs()),
        }
    }

    /// A power of two that brings the bulk of the keys near 1 (so their `f32` intervals
    /// neither overflow nor underflow).
    fn f32_scale(&self) -> f64 {
        if self.magnitude > 0.0 && self.magnitude.is_finite() {
            let e = ((self.magnitude.to_bits() >> 52) & 0x7ff) as i32 - 1023;
            let e = e.clamp(-1000, 1000);
            f64::from_bits(((1023 - e) as u64) << 52)
        } else {
            1.0
        }
    }

    #[inline]
    fn apply(&self, key: f64) -> u32 {
        if key.is_finite() {
            // Saturating: below `lo` gives 0 (and −0.0 ↦ 0), far above gives u32::MAX.
            ((key - self.lo) * self.scale) as u32
        } else if key_bits(key) < key_bits(self.lo) {
            0
        } else {
            u32::MAX
        }
    }
}

/// Bit mask of the faces `i` of `t` towards a neighbour `n` with `visit(n)` for which the
/// lemma is *not* certified. Certified means, exactly: the neighbour contains the face's three
/// vertices, its fourth vertex `d` lies strictly on the outer side of the face (as `t` orients
/// it), and `d` is not strictly inside `t`'s circumsphere. Then `g(V, t) − g(V, n)` is an
/// affine function of `V` that vanishes on the face's plane and is `≥ 0` at `d`, so it is
/// `λ·orient3d(face, V)` with `λ ≥ 0`: the eye strictly on `t`'s side gives `g(V, t) ≤
/// g(V, n)`, with equality for every `V` only when the two spheres coincide (then the keys tie
/// exactly, are never separated, and the face is tested anyway).
///
/// The second mask has the faces whose neighbour shares `t`'s circumsphere exactly (its far
/// vertex is on it): the cospherical clusters are built from them.
fn uncertified_faces(mesh: &TetMesh, t: usize, visit: impl Fn(u32) -> bool) -> (u8, u8) {
    let p = mesh.tet_points(t);
    let orientation = orient3d(p[0], p[1], p[2], p[3]);
    let mut mask = 0u8;
    let mut same_sphere = 0u8;
    for (i, &n) in mesh.neighbors[t].iter().enumerate() {
        if n == NO_NEIGHBOR || !visit(n) {
            continue;
        }
        let face = mesh.face_vertices(t, i);
        let other = mesh.tets[n as usize];
        let mut far = None;
        let mut shared = 0;
        for v in other {
            if face.contains(&v) {
                shared += 1;
            } else {
                far = Some(v);
            }
        }
        let certified = shared == 3
            && far.is_some_and(|d| {
                let d = mesh.points[d as usize];
                let [a, b, c] = face.map(|v| mesh.points[v as usize]);
                let side = insphere(p[0], p[1], p[2], p[3], d);
                if side == SphereSide::On && orientation != Orientation::Zero {
                    same_sphere |= 1 << i;
                }
                let inside = matches!(
                    (orientation, side),
                    (Orientation::Positive, SphereSide::Inside)
                        | (Orientation::Negative, SphereSide::Outside)
                        | (Orientation::Zero, _)
                );
                !inside && orient3d(a, b, c, d) == Orientation::Positive
            });
        if !certified {
            mask |= 1 << i;
        }
    }
    (mask, same_sphere)
}
