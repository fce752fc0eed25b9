//! MPVO, the meshed polyhedra visibility order of paper §7, for any mesh of convex cells.
//!
//! 1. For every interior face, the exact side of the eye against the face's plane
//!    ([`View::side_of`] on its fan triangles) gives an edge "front cell → back cell", or
//!    none when the plane contains the eye (or is parallel to an orthographic direction).
//!    Faces are independent, so this pass runs in parallel.
//! 2. Knuth's topological sort: count each cell's incoming edges, queue the cells with none,
//!    and output the queue in order, decrementing the counts behind each output cell. The
//!    output vector *is* the FIFO queue. `O(cells + faces)`. Cells are numbered internally in
//!    Morton order of their centroids ([`Mpvo::new`]), so the wavefront's random accesses
//!    mostly hit the cache; the initial queue and ties follow that internal order, so the
//!    result is deterministic (and the same on any number of threads). One parallel pass
//!    resolves each cell's face slots into successors and an in-degree first, so the
//!    sequential loop touches nothing else.
//! 3. If the queue runs dry early, the cells left all have a remaining predecessor, so walking
//!    predecessors must revisit a cell: that closed walk is reported as a [`Cycle`].
//!
//! MPVO is only a visibility order when the boundary is convex: see [`crate::boundary`].
//! [`Mpvo::new`] checks this once; with [`BoundaryPolicy::RequireConvex`] (the default) a
//! non-convex mesh is refused instead of being ordered silently wrong.

use rayon::prelude::*;
use tetcloud_geom::{DVec3, Orientation};

use crate::boundary::{boundary_report, BoundaryReport};
use crate::cells::face_side;
use crate::cycle::find_cycle;
use crate::spatial::morton_order;
use crate::NO_CELL;
use crate::{CellMesh, Cycle, OrderError, SortDirection, View};

/// What to do with a mesh whose boundary is not convex.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum BoundaryPolicy {
    /// Refuse to order it ([`OrderError::NonConvexBoundary`]).
    #[default]
    RequireConvex,
    /// Order adjacent cells anyway. The result respects every shared face but may be wrong
    /// where the mesh hides itself across a gap.
    AllowNonConvex,
}

/// Direction of the edge across one face.
const NONE: u8 = 0;
const OWNER_FIRST: u8 = 1;
const NEIGHBOR_FIRST: u8 = 2;

/// Cells per parallel work item when resolving slots.
const CELL_BLOCK: usize = 4096;

/// Set in a [`Mpvo`] slot when the slot's cell owns the face.
const OWNER_BIT: u32 = 1 << 31;

/// A cell mesh prepared for MPVO (boundary checked once).
#[derive(Clone, Debug)]
pub struct Mpvo<'m> {
    mesh: &'m CellMesh,
    boundary: BoundaryReport,
    policy: BoundaryPolicy,
    /// Cells in a spatially coherent order (Morton order of their centroids), so that the
    /// queue loop's accesses to neighbours mostly hit the cache: internal id `k` is cell
    /// `order[k]`. The slots below use internal ids throughout.
    order: Vec<u32>,
    /// The inverse of `order`: the internal id of each cell.
    rank: Vec<u32>,
    /// Per internal cell, CSR like [`CellMesh::cell_faces`]: `(face, other internal cell |
    /// OWNER_BIT if this cell owns the face)`, so the sort never looks up `face_cells`.
    slots: Vec<(u32, u32)>,
    offsets: Vec<u32>,
}

/// An MPVO result.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MpvoOrder {
    /// Cells in the requested direction.
    pub cells: Vec<u32>,
    /// Interior faces whose fan triangles put the eye on different sides (warped faces seen
    /// nearly edge-on); their order follows the first non-degenerate triangle.
    pub warped_faces: usize,
}

impl<'m> Mpvo<'m> {
    /// Prepares `mesh`, checking its boundary ([`boundary_report`]).
    #[must_use]
    pub fn new(mesh: &'m CellMesh) -> Self {
        let nc = mesh.num_cells();
        let (lo, hi) = mesh.points().iter().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        let order = morton_order(nc, lo, hi, |c| mesh.cell_centroid(c));
        let mut rank = vec![0u32; nc];
        for (k, &c) in order.iter().enumerate() {
            rank[c as usize] = k as u32;
        }
        let mut offsets = Vec::with_capacity(nc + 1);
        offsets.push(0u32);
        let mut slots = Vec::new();
        for &c in &order {
            let c = c as usize;
            for &f in mesh.cell_faces(c) {
                let [o, n] = mesh.face_cells(f as usize);
                if n == NO_CELL {
                    continue;
                }
                let entry = if o as usize == c {
                    rank[n as usize] | OWNER_BIT
                } else {
                    rank[o as usize]
                };
                slots.push((f, entry));
            }
            offsets.push(slots.len() as u32);
        }
        Mpvo {
            mesh,
            boundary: boundary_report(mesh),
            policy: BoundaryPolicy::default(),
            order,
            rank,
            slots,
            offsets,
        }
    }

    /// Interior-face slots of internal cell `c`.
    #[inline]
    fn slots(&self, c: usize) -> &[(u32, u32)] {
        &self.slots[self.offsets[c] as usize..self.offsets[c + 1] as usize]
    }

    /// Extra constraints as a CSR of successors by internal id (empty for none).
    fn extra_successors(&self, extra: &[[u32; 2]]) -> (Vec<u32>, Vec<u32>) {
        if extra.is_empty() {
            return (Vec::new(), Vec::new());
        }
        let nc = self.mesh.num_cells();
        let mut offsets = vec![0u32; nc + 1];
        for &[a, _] in extra {
            offsets[self.rank[a as usize] as usize + 1] += 1;
        }
        for c in 0..nc {
            offsets[c + 1] += offsets[c];
        }
        let mut fill = offsets.clone();
        let mut succ = vec![0u32; extra.len()];
        for &[a, b] in extra {
            let ra = self.rank[a as usize] as usize;
            succ[fill[ra] as usize] = self.rank[b as usize];
            fill[ra] += 1;
        }
        (offsets, succ)
    }

    /// Sets the policy for non-convex boundaries.
    #[must_use]
    pub fn with_policy(mut self, policy: BoundaryPolicy) -> Self {
        self.policy = policy;
        self
    }

    /// The boundary check's findings.
    #[must_use]
    pub fn boundary(&self) -> &BoundaryReport {
        &self.boundary
    }

    /// A visibility order for `view`: every interior face's front cell precedes its back cell
    /// (front to back). Errors with the cycle if there is none, or on a non-convex boundary
    /// under [`BoundaryPolicy::RequireConvex`].
    ///
    /// ```
    /// use tetcloud_geom::DVec3;
    /// use tetcloud_order::{CellMesh, Mpvo, SortDirection, View};
    /// let pts: Vec<DVec3> = (0..27)
    ///     .map(|n| DVec3::new((n % 3) as f64, ((n / 3) % 3) as f64, (n / 9) as f64))
    ///     .collect();
    /// let grid = CellMesh::hex_grid([3, 3, 3], pts).unwrap();
    /// let view = View::perspective(DVec3::new(-1.0, 0.5, 0.5)).unwrap();
    /// let order = Mpvo::new(&grid).order(&view, SortDirection::FrontToBack).unwrap();
    /// // Cell (0, 0, 0) is nearest the eye, cell (1, 1, 1) farthest.
    /// assert_eq!(order.cells.first(), Some(&0));
    /// assert_eq!(order.cells.last(), Some(&7));
    /// ```
    pub fn order(&self, view: &View, direction: SortDirection) -> Result<MpvoOrder, OrderError> {
        view.validate()?;
        if self.policy == BoundaryPolicy::RequireConvex && !self.boundary.is_convex() {
            return Err(OrderError::NonConvexBoundary(self.boundary.clone()));
        }
        self.order_unchecked(view, direction, &[])
    }

    /// [`Mpvo::order`] with extra constraints `[front, back]` (cell ids: `front` precedes
    /// `back` front to back) between cells that need not share a face, whatever the boundary.
    ///
    /// This is how a non-convex mesh is ordered correctly (XMPVO-style, Silva, Mitchell &
    /// Williams 1998): where a ray leaves the mesh through a boundary face and enters it again
    /// farther on, the caller adds "the cell it left precedes the cell it entered" for the
    /// rays it will draw (the renderer's `gap_constraints` does this for a camera's pixel
    /// rays). Together with the face constraints, every such ray then meets its cells in order.
    /// A cycle through extra constraints is reported like any other ([`OrderError::Cycle`]).
    ///
    /// # Errors
    ///
    /// [`OrderError::BadConstraint`] for a constraint naming a cell that does not exist, an invalid
    /// view, or a cycle.
    pub fn order_with_constraints(
        &self,
        view: &View,
        direction: SortDirection,
        extra: &[[u32; 2]],
    ) -> Result<MpvoOrder, OrderError> {
        view.validate()?;
        let nc = self.mesh.num_cells();
        if let Some(&[a, b]) = extra
            .iter()
            .find(|&&[a, b]| a as usize >= nc || b as usize >= nc)
        {
            return Err(OrderError::BadConstraint {
                front: a,
                back: b,
                cells: nc,
            });
        }
        self.order_unchecked(view, direction, extra)
    }

    fn order_unchecked(
        &self,
        view: &View,
        direction: SortDirection,
        extra: &[[u32; 2]],
    ) -> Result<MpvoOrder, OrderError> {
        let mesh = self.mesh;
        let nf = mesh.num_faces();
        let nc = mesh.num_cells();
        let mut dirs = vec![NONE; nf];
        let warped: usize = dirs
            .par_chunks_mut(4096)
            .enumerate()
            .map(|(ci, out)| {
                let mut warped = 0;
                for (k, d) in out.iter_mut().enumerate() {
                    let f = ci * 4096 + k;
                    if mesh.face_cells(f)[1] == NO_CELL {
                        continue;
                    }
                    let (side, w) = face_side(mesh, f, view);
                    warped += usize::from(w);
                    *d = match side {
                        Orientation::Negative => OWNER_FIRST,
                        Orientation::Positive => NEIGHBOR_FIRST,
                        Orientation::Zero => NONE,
                    };
                }
                warped
            })
            .sum();
        // For a slot `(f, entry)` of some cell: the other cell, and whether the slot's cell
        // comes first (Some(true)), second (Some(false)) or is unordered (None) across f.
        let relation = |(f, entry): (u32, u32)| -> (u32, Option<bool>) {
            let other = entry & !OWNER_BIT;
            let owner = entry & OWNER_BIT != 0;
            let rel = match dirs[f as usize] {
                OWNER_FIRST => Some(owner),
                NEIGHBOR_FIRST => Some(!owner),
                _ => None,
            };
            (other, rel)
        };
        // One parallel pass over cells resolves every slot: `succ[slot]` is the other cell
        // when the slot's cell comes first across the face (else `NO_CELL`), and the cell's
        // in-degree counts the slots where it comes second. The sequential queue loop then
        // reads only `succ` and `indegree`, never `dirs` or the faces.
        let mut succ = vec![NO_CELL; self.slots.len()];
        let mut indegree = vec![0u32; nc];
        {
            // Split `succ` at cell-block boundaries, so each block writes its own slots.
            let mut blocks: Vec<(usize, &mut [u32], &mut [u32])> = Vec::new();
            let (mut rest_s, mut rest_d) = (&mut succ[..], &mut indegree[..]);
            let mut c0 = 0;
            while c0 < nc {
                let c1 = (c0 + CELL_BLOCK).min(nc);
                let len = (self.offsets[c1] - self.offsets[c0]) as usize;
                let (s_here, s_next) = std::mem::take(&mut rest_s).split_at_mut(len);
                let (d_here, d_next) = std::mem::take(&mut rest_d).split_at_mut(c1 - c0);
                blocks.push((c0, s_here, d_here));
                (rest_s, rest_d) = (s_next, d_next);
                c0 = c1;
            }
            blocks.into_par_iter().for_each(|(c0, succ, indegree)| {
                let base = self.offsets[c0] as usize;
                for (k, d) in indegree.iter_mut().enumerate() {
                    let c = c0 + k;
                    let range = self.offsets[c] as usize..self.offsets[c + 1] as usize;
                    let mut count = 0;
                    for (out, &slot) in succ[range.start - base..range.end - base]
                        .iter_mut()
                        .zip(&self.slots[range])
                    {
                        match relation(slot) {
                            (other, Some(true)) => *out = other,
                            (_, Some(false)) => count += 1,
                            _ => {}
                        }
                    }
                    *d = count;
                }
            });
        }
        // Extra constraints, in internal ids: a CSR of successors, counted in the in-degrees.
        let (extra_offsets, extra_succ) = self.extra_successors(extra);
        for &b in &extra_succ {
            indegree[b as usize] += 1;
        }
        let mut queue: Vec<u32> = Vec::with_capacity(nc);
        queue.extend((0..nc as u32).filter(|&c| indegree[c as usize] == 0));
        let mut head = 0;
        while head < queue.len() {
            let c = queue[head] as usize;
            head += 1;
            let range = self.offsets[c] as usize..self.offsets[c + 1] as usize;
            for &b in &succ[range] {
                if b != NO_CELL {
                    let d = &mut indegree[b as usize];
                    *d -= 1;
                    if *d == 0 {
                        queue.push(b);
                    }
                }
            }
            if !extra_succ.is_empty() {
                let range = extra_offsets[c] as usize..extra_offsets[c + 1] as usize;
                for &b in &extra_succ[range] {
                    let d = &mut indegree[b as usize];
                    *d -= 1;
                    if *d == 0 {
                        queue.push(b);
                    }
                }
            }
        }
        if queue.len() < nc {
            let remaining: Vec<usize> = (0..nc).filter(|&c| indegree[c] > 0).collect();
            // Predecessors through extra constraints, by internal id.
            let mut extra_pred: Vec<Vec<u32>> = vec![Vec::new(); nc];
            for &[a, b] in extra {
                extra_pred[self.rank[b as usize] as usize].push(self.rank[a as usize]);
            }
            let cycle = find_cycle(&remaining, |c, push| {
                for &s in self.slots(c) {
                    if let (front, Some(false)) = relation(s) {
                        if indegree[front as usize] > 0 {
                            push(front as usize);
                        }
                    }
                }
                for &front in &extra_pred[c] {
                    if indegree[front as usize] > 0 {
                        push(front as usize);
                    }
                }
            });
            let cells = cycle.into_iter().map(|c| self.order[c]).collect();
            return Err(OrderError::Cycle(Cycle::new(
                cells,
                |c| mesh.cell_centroid(c as usize),
                nc - queue.len(),
            )));
        }
        let mut cells: Vec<u32> = queue.par_iter().map(|&k| self.order[k as usize]).collect();
        if direction == SortDirection::BackToFront {
            cells.reverse();
        }
        Ok(MpvoOrder {
            cells,
            warped_faces: warped,
        })
    }
}

/// Checks with exact predicates that `cells` lists every cell of `mesh` once and respects
/// every interior face (the fan-triangle side of [`MpvoOrder`]), in `direction`.
pub fn check_cell_order(
    mesh: &CellMesh,
    view: &View,
    cells: &[u32],
    direction: SortDirection,
) -> Result<(), crate::OrderCheckError> {
    let n = mesh.num_cells();
    let position = crate::check::front_to_back_positions(cells, n, direction)?;
    (0..mesh.num_faces()).into_par_iter().try_for_each(|f| {
        let [o, nb] = mesh.face_cells(f);
        if nb == NO_CELL {
            return Ok(());
        }
        let (front, back) = match face_side(mesh, f, view).0 {
            Orientation::Negative => (o, nb),
            Orientation::Positive => (nb, o),
            Orientation::Zero => return Ok(()),
        };
        if position[front as usize] > position[back as usize] {
            return Err(crate::OrderCheckError::Violated {
                front,
                back,
                face: f as u32,
            });
        }
        Ok(())
    })
}
