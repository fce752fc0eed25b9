//! The power sort (paper §7): key each tetrahedron by the power distance of the eye to its
//! circumsphere, sort, then *check every interior face exactly and repair*.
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
//! # Why the result is exact anyway
//!
//! Keys are rounded and can tie; the contract is about exact plane sides. So after sorting,
//! every interior face `(A, B)` is tested with the exact [`View::side_of`]. A face whose front
//! cell sorted after its back cell is a *violation*. For each violation the positions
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
use tetcloud_geom::{simplex::circumsphere, DVec3, Orientation, TetMesh, NO_NEIGHBOR};

use crate::cycle::find_cycle;
use crate::radix::{key_bits, sort_pairs, SortAlgorithm};
use crate::{Cycle, OrderError, SortDirection, View};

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
    origin: DVec3,
    /// `C − origin` per tet.
    centers: Vec<DVec3>,
    /// Power of `origin` with respect to each circumsphere.
    powers: Vec<f64>,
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
}

/// Per-view keys: `bits[t]` is the primary key of tet `t`.
struct Keys<'a> {
    bits: Vec<u64>,
    sorter: &'a PowerSort<'a>,
    view: View,
}

impl Keys<'_> {
    /// Secondary key for exact primary ties (see the module docs).
    fn secondary(&self, t: usize) -> (f64, f64) {
        let s = self.sorter;
        let centroid = s.mesh.tet_points(t).iter().copied().sum::<DVec3>() * 0.25 - s.origin;
        match self.view {
            View::Perspective { eye } => ((eye - s.origin - centroid).length_squared(), 0.0),
            View::Orthographic { direction } => (s.powers[t], direction.dot(centroid)),
        }
    }

    /// The total order the sort produces: primary bits, secondary key, index.
    fn cmp(&self, x: u32, y: u32) -> Ordering {
        let (xi, yi) = (x as usize, y as usize);
        self.bits[xi].cmp(&self.bits[yi]).then_with(|| {
            let (sx, sy) = (self.secondary(xi), self.secondary(yi));
            sx.0.total_cmp(&sy.0)
                .then(sx.1.total_cmp(&sy.1))
                .then(x.cmp(&y))
        })
    }
}

impl<'m> PowerSort<'m> {
    /// Prepares `mesh`: checks vertex ids, finiteness, non-flat tets and symmetric adjacency,
    /// and computes every circumsphere.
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
        let spheres: Result<Vec<(DVec3, f64)>, OrderError> = (0..mesh.num_tets())
            .into_par_iter()
            .map(|t| {
                let p = mesh.tet_points(t);
                let s = circumsphere(p).ok_or(OrderError::FlatTet { tet: t as u32 })?;
                let c = s.center - origin;
                let a = p[0] - origin;
                let power = 2.0 * a.dot(c) - a.length_squared();
                if !c.is_finite() || !power.is_finite() {
                    return Err(OrderError::FlatTet { tet: t as u32 });
                }
                Ok((c, power))
            })
            .collect();
        let (centers, powers) = spheres?.into_iter().unzip();
        Ok(PowerSort {
            mesh,
            origin,
            centers,
            powers,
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

    /// A visibility order for `view`, exact with respect to every interior face (see the
    /// module docs). Errors on an invalid view, or with the cycle when the face constraints
    /// of a non-Delaunay mesh are cyclic.
    pub fn order(
        &self,
        view: &View,
        direction: SortDirection,
    ) -> Result<VisibilityOrder, OrderError> {
        view.validate()?;
        let keys = self.keys(view);
        let mut cells = self.sorted(&keys);
        let mut violations = self.violations(&keys, view);
        let mut stats = OrderStats {
            violations: violations.len(),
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

    fn keys<'a>(&'a self, view: &View) -> Keys<'a> {
        let mut bits = vec![0u64; self.centers.len()];
        match *view {
            View::Perspective { eye } => {
                let v2 = 2.0 * (eye - self.origin);
                bits.par_chunks_mut(CHUNK)
                    .enumerate()
                    .for_each(|(ci, out)| {
                        let base = ci * CHUNK;
                        let cs = &self.centers[base..base + out.len()];
                        let ps = &self.powers[base..base + out.len()];
                        for ((o, c), &p) in out.iter_mut().zip(cs).zip(ps) {
                            *o = key_bits(p - v2.dot(*c));
                        }
                    });
            }
            View::Orthographic { direction } => {
                bits.par_chunks_mut(CHUNK)
                    .enumerate()
                    .for_each(|(ci, out)| {
                        let base = ci * CHUNK;
                        let cs = &self.centers[base..base + out.len()];
                        for (o, c) in out.iter_mut().zip(cs) {
                            *o = key_bits(direction.dot(*c));
                        }
                    });
            }
        }
        Keys {
            bits,
            sorter: self,
            view: *view,
        }
    }

    /// Sorts by the primary key, then re-sorts runs of equal primary keys by the rest of
    /// [`Keys::cmp`].
    fn sorted(&self, keys: &Keys<'_>) -> Vec<u32> {
        let mut pairs: Vec<(u64, u32)> = keys
            .bits
            .par_iter()
            .enumerate()
            .map(|(i, &b)| (b, i as u32))
            .collect();
        let mut scratch = Vec::new();
        sort_pairs(&mut pairs, &mut scratch, self.algorithm);
        let mut cells: Vec<u32> = pairs.par_iter().map(|&(_, t)| t).collect();
        let mut start = 0;
        while start < pairs.len() {
            let mut end = start + 1;
            while end < pairs.len() && pairs[end].0 == pairs[start].0 {
                end += 1;
            }
            if end - start > 1 {
                cells[start..end].sort_unstable_by(|&x, &y| keys.cmp(x, y));
            }
            start = end;
        }
        cells
    }

    /// Every interior face whose exact constraint the order of [`Keys::cmp`] breaks, as
    /// `(front, back)`.
    fn violations(&self, keys: &Keys<'_>, view: &View) -> Vec<(u32, u32)> {
        let mesh = self.mesh;
        mesh.neighbors
            .par_chunks(CHUNK)
            .enumerate()
            .flat_map_iter(|(ci, rows)| {
                let mut found = Vec::new();
                for (k, row) in rows.iter().enumerate() {
                    let t = (ci * CHUNK + k) as u32;
                    for (i, &n) in row.iter().enumerate() {
                        if n == NO_NEIGHBOR || n < t {
                            continue;
                        }
                        let [a, b, c] = mesh.face_vertices(t as usize, i);
                        let p = &mesh.points;
                        let (front, back) =
                            match view.side_of(p[a as usize], p[b as usize], p[c as usize]) {
                                Orientation::Negative => (t, n),
                                Orientation::Positive => (n, t),
                                Orientation::Zero => continue,
                            };
                        if keys.cmp(front, back) == Ordering::Greater {
                            found.push((front, back));
                        }
                    }
                }
                found
            })
            .collect()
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
        for &(lo, hi) in &merged {
            let range = lo as usize..hi as usize + 1;
            repaired += range.len();
            let new = self.reorder_interval(&cells[range.clone()], lo, &position, view)?;
            cells[range].copy_from_slice(&new);
        }
        Ok((merged.len(), repaired))
    }

    /// Kahn's algorithm on the exact constraints among `cells` (the positions `lo..`), with the
    /// position as priority.
    fn reorder_interval(
        &self,
        cells: &[u32],
        lo: u32,
        position: &[u32],
        view: &View,
    ) -> Result<Vec<u32>, OrderError> {
        let mesh = self.mesh;
        let m = cells.len();
        let local = |c: u32| -> Option<usize> {
            let p = position[c as usize];
            (p >= lo && ((p - lo) as usize) < m).then(|| (p - lo) as usize)
        };
        // successors[k]: local ids of the cells that local cell k must precede.
        let mut successors: Vec<[u32; 4]> = vec![[u32::MAX; 4]; m];
        let mut indegree = vec![0u32; m];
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
        let mut heap: BinaryHeap<std::cmp::Reverse<u32>> = (0..m as u32)
            .filter(|&k| indegree[k as usize] == 0)
            .map(std::cmp::Reverse)
            .collect();
        let mut out = Vec::with_capacity(m);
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
        Ok(out)
    }
}
