//! Bowyer–Watson insertion (Bowyer 1981, Watson 1981) on exact predicates:
//!
//! 1. **locate**: a visibility walk from the last created tetrahedron (randomized face order,
//!    so it cannot cycle) to a tetrahedron that contains the point or an infinite one whose
//!    finite face sees it;
//! 2. **conflict zone**: breadth-first over neighbours with exact `insphere` under Simulation
//!    of Simplicity, an explicit stack, and bit sets to mark visited cells;
//! 3. **cavity fill**: one new tetrahedron per cavity boundary face, reusing the freed slots,
//!    outer adjacency patched from the recorded back faces, inner adjacency by matching the
//!    new faces' edges in a small open-addressing table.
//!
//! An infinite tetrahedron `(a, b, c, ∞)` conflicts with `p` when `p` is strictly beyond its
//! finite face; when `p` lies exactly in that face's plane it conflicts exactly when the
//! finite tetrahedron across the face does. That finite test reduces to `p` against the
//! face's circumcircle (perturbed consistently), so the rule is the limit of the sphere
//! through `a, b, c` and a point moving off to infinity, and no flat tetrahedron is made.

use tetcloud_geom::DVec3;
use tetcloud_geom::{orient3d, InsphereFilter, Orientation, SphereSide};

use crate::sort::SplitMix64;
use crate::tds::{BitSet, Cell, Tds, INFINITE};

/// A cavity boundary face: face `face` of cavity cell `cell`, seen from the outer cell
/// `outer` through its face `outer_face`.
#[derive(Clone, Copy)]
struct BoundaryFace {
    /// The new cell's vertices: the cavity cell's with `face`'s opposite vertex replaced
    /// by the new point.
    verts: [u32; 4],
    face: u8,
    outer: u32,
    outer_face: u8,
}

/// Where the walk ended.
pub(crate) enum Located {
    /// A cell in conflict with the point.
    Conflict(u32),
    /// The walk did not end within its step budget (only with predicates that are not exact,
    /// which the input checks exclude: a bug).
    Lost,
    /// The point coincides with this vertex.
    Duplicate(u32),
}

const EMPTY_KEY: u64 = u64::MAX;

/// Incremental Delaunay construction over points in insertion order.
pub(crate) struct Builder<'a> {
    pts: &'a [DVec3],
    pub(crate) tds: Tds,
    /// Static `insphere` filter for the points' bounding box.
    filter: InsphereFilter,
    in_cavity: BitSet,
    stack: Vec<u32>,
    cavity: Vec<u32>,
    boundary: Vec<BoundaryFace>,
    new_cells: Vec<u32>,
    edge_table: Vec<(u64, u32)>,
    edge_used: Vec<u32>,
    rng: SplitMix64,
    hint: u32,
}

impl<'a> Builder<'a> {
    /// Starts from the non-flat tetrahedron of vertices 0..4 and its four infinite
    /// neighbours. The caller guarantees that vertices 0..4 are not coplanar.
    pub(crate) fn new(pts: &'a [DVec3], extent: f64, expected_cells: usize) -> Self {
        let mut first = [0u32, 1, 2, 3];
        if orient3d(pts[0], pts[1], pts[2], pts[3]) == Orientation::Negative {
            first.swap(0, 1);
        }
        let mut tds = Tds {
            cells: Vec::with_capacity(expected_cells),
        };
        tds.cells.push(Cell {
            v: first,
            n: [INFINITE; 4],
        });
        for i in 0..4 {
            // Replacing vertex i by a point beyond face i flips the orientation; swapping
            // two other slots flips it back.
            let mut v = first;
            v[i] = INFINITE;
            v.swap((i + 1) & 3, (i + 2) & 3);
            tds.cells.push(Cell {
                v,
                n: [INFINITE; 4],
            });
        }
        link_by_faces(&mut tds);
        Builder {
            pts,
            tds,
            filter: InsphereFilter::for_extent(extent),
            in_cavity: BitSet::default(),
            stack: Vec::new(),
            cavity: Vec::new(),
            boundary: Vec::new(),
            new_cells: Vec::new(),
            edge_table: vec![(EMPTY_KEY, 0); 256],
            edge_used: Vec::new(),
            rng: SplitMix64(0x5eed),
            hint: 0,
        }
    }

    /// Inserts vertex `v`. Returns the vertex it coincides with, if any (then nothing
    /// changes); `Err(())` when the point location walk did not end (see [`Located::Lost`]).
    pub(crate) fn insert(&mut self, v: u32) -> Result<Option<u32>, ()> {
        let p = self.pts[v as usize];
        match self.locate(p) {
            Located::Lost => Err(()),
            Located::Duplicate(w) => Ok(Some(w)),
            Located::Conflict(t) => {
                self.find_cavity(t, v);
                self.fill_cavity();
                Ok(None)
            }
        }
    }

    #[inline]
    fn point(&self, v: u32) -> DVec3 {
        self.pts[v as usize]
    }

    fn locate(&mut self, p: DVec3) -> Located {
        let mut t = self.hint;
        if let Some(k) = self.tds.infinite_slot(t) {
            t = self.tds.cells[t as usize].n[k];
        }
        let mut prev = INFINITE;
        // Bounded work: with exact predicates the stochastic walk ends with probability 1,
        // typically within tens of steps; a walk longer than a pass over every cell (plus
        // slack) is reported instead of looping (it took a subnormal coordinate, now refused,
        // to make one cycle).
        let mut budget = 4 * self.tds.cells.len() + 1024;
        loop {
            if budget == 0 {
                return Located::Lost;
            }
            budget -= 1;
            let tv = self.tds.cells[t as usize].v;
            if tv.contains(&INFINITE) {
                // Entered through its finite face, which p is strictly beyond.
                return Located::Conflict(t);
            }
            let q = tv.map(|v| self.point(v));
            let start = (self.rng.next_u64() >> 62) as usize;
            let mut next = INFINITE;
            for j in 0..4 {
                let i = (start + j) & 3;
                let n = self.tds.cells[t as usize].n[i];
                if n == prev {
                    continue;
                }
                let mut r = q;
                r[i] = p;
                if orient3d(r[0], r[1], r[2], r[3]) == Orientation::Negative {
                    next = n;
                    break;
                }
            }
            if next == INFINITE {
                if let Some(k) = q.iter().position(|&c| c == p) {
                    return Located::Duplicate(tv[k]);
                }
                return Located::Conflict(t);
            }
            prev = t;
            t = next;
        }
    }

    /// Whether `p` is in conflict with cell `t`.
    #[inline]
    fn in_conflict(&self, t: u32, p: DVec3) -> bool {
        let tv = self.tds.cells[t as usize].v;
        match tv.iter().position(|&w| w == INFINITE) {
            None => self.finite_conflict(t, p),
            Some(k) => {
                let mut q = [p; 4];
                for s in 0..4 {
                    if s != k {
                        q[s] = self.point(tv[s]);
                    }
                }
                match orient3d(q[0], q[1], q[2], q[3]) {
                    Orientation::Positive => true,
                    Orientation::Negative => false,
                    Orientation::Zero => self.finite_conflict(self.tds.cells[t as usize].n[k], p),
                }
            }
        }
    }

    #[inline]
    fn finite_conflict(&self, t: u32, p: DVec3) -> bool {
        let tv = self.tds.cells[t as usize].v;
        let q = tv.map(|w| self.point(w));
        match self.filter.insphere(q[0], q[1], q[2], q[3], p) {
            SphereSide::Inside => true,
            SphereSide::Outside => false,
            // Simulation of Simplicity with insertion order as rank: the point being inserted
            // has the highest rank, so its lifted coordinate carries the most significant
            // perturbation, upwards, and the perturbed answer is always "outside"
            // (`insphere_sos` with `p` ranked last; its deciding cofactor is the cell's own
            // positive orientation). No determinant needs evaluating.
            SphereSide::On => false,
        }
    }

    fn find_cavity(&mut self, t0: u32, v: u32) {
        let p = self.point(v);
        self.cavity.clear();
        self.boundary.clear();
        self.stack.clear();
        self.in_cavity.insert(t0);
        self.cavity.push(t0);
        self.stack.push(t0);
        while let Some(c) = self.stack.pop() {
            for i in 0..4 {
                let n = self.tds.cells[c as usize].n[i];
                if self.in_cavity.contains(n) {
                    continue;
                }
                // A cell outside the cavity may be tested once per cavity face it touches:
                // cheaper than remembering it (the answer is the same every time).
                if self.in_conflict(n, p) {
                    self.in_cavity.insert(n);
                    self.cavity.push(n);
                    self.stack.push(n);
                    continue;
                }
                let outer_face = self.tds.back_face(n, c) as u8;
                let mut verts = self.tds.cells[c as usize].v;
                verts[i] = v;
                self.boundary.push(BoundaryFace {
                    verts,
                    face: i as u8,
                    outer: n,
                    outer_face,
                });
            }
        }
    }

    fn fill_cavity(&mut self) {
        // New cells take the cavity's slots first (a cavity always has more boundary faces
        // than cells), then fresh ones.
        for &c in &self.cavity {
            self.in_cavity.remove(c);
        }
        self.new_cells.clear();
        self.new_cells.extend_from_slice(&self.cavity);
        for _ in self.cavity.len()..self.boundary.len() {
            self.tds.cells.push(Cell::DEAD);
            self.new_cells.push((self.tds.cells.len() - 1) as u32);
        }
        // Never taken for a Delaunay cavity; kept so that a slot can never be left dangling.
        for &dead in self.cavity.iter().skip(self.boundary.len()) {
            self.tds.cells[dead as usize].v = [INFINITE; 4];
        }
        self.prepare_edge_table(self.boundary.len() * 3);
        for k in 0..self.boundary.len() {
            let b = self.boundary[k];
            let id = self.new_cells[k];
            let tv = b.verts;
            self.tds.cells[id as usize].v = tv;
            self.tds.cells[id as usize].n[b.face as usize] = b.outer;
            self.tds.cells[b.outer as usize].n[b.outer_face as usize] = id;
            let i = b.face as usize;
            for (s, &(x, y)) in OTHER_TWO[i].iter().enumerate() {
                if s == i {
                    continue;
                }
                // Face s of the new cell holds v and the edge of the two remaining slots.
                let (a, bb) = (tv[x & 3], tv[y & 3]);
                let key = (u64::from(a.min(bb)) << 32) | u64::from(a.max(bb));
                if let Some(code) = self.edge_match(key, (id << 2) | s as u32) {
                    let (t2, s2) = (code >> 2, (code & 3) as usize);
                    self.tds.cells[id as usize].n[s] = t2;
                    self.tds.cells[t2 as usize].n[s2] = id;
                }
            }
        }
        for &slot in &self.edge_used {
            self.edge_table[slot as usize].0 = EMPTY_KEY;
        }
        self.edge_used.clear();
        self.hint = self.new_cells[0];
    }

    fn prepare_edge_table(&mut self, entries: usize) {
        let want = (entries * 2).next_power_of_two().max(256);
        if self.edge_table.len() < want {
            self.edge_table = vec![(EMPTY_KEY, 0); want];
        }
    }

    /// Returns the code stored under `key`, or stores `code` there and returns `None`.
    /// Each edge key occurs exactly twice per cavity, so nothing is ever removed.
    #[inline]
    fn edge_match(&mut self, key: u64, code: u32) -> Option<u32> {
        let mask = self.edge_table.len() - 1;
        let mut slot = (key.wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 40) as usize & mask;
        loop {
            let (k, c) = self.edge_table[slot];
            if k == key {
                return Some(c);
            }
            if k == EMPTY_KEY {
                self.edge_table[slot] = (key, code);
                self.edge_used.push(slot as u32);
                return None;
            }
            slot = (slot + 1) & mask;
        }
    }
}

/// `OTHER_TWO[i][s]`: the two slots of `0..4` other than `i` and `s` (for `i ≠ s`).
const OTHER_TWO: [[(usize, usize); 4]; 4] = {
    let mut table = [[(0, 0); 4]; 4];
    let mut i = 0;
    while i < 4 {
        let mut s = 0;
        while s < 4 {
            let mut found = [0usize; 2];
            let mut n = 0;
            let mut k = 0;
            while k < 4 {
                if k != i && k != s && n < 2 {
                    found[n] = k;
                    n += 1;
                }
                k += 1;
            }
            table[i][s] = (found[0], found[1]);
            s += 1;
        }
        i += 1;
    }
    table
};

/// Links the faces of a handful of cells by comparing vertex sets (start-up only).
fn link_by_faces(tds: &mut Tds) {
    let n = tds.cells.len();
    let face = |v: [u32; 4], i: usize| {
        let mut f: Vec<u32> = (0..4).filter(|&k| k != i).map(|k| v[k]).collect();
        f.sort_unstable();
        f
    };
    for a in 0..n {
        for i in 0..4 {
            let fa = face(tds.cells[a].v, i);
            for b in 0..n {
                if b == a {
                    continue;
                }
                if (0..4).any(|j| face(tds.cells[b].v, j) == fa) {
                    tds.cells[a].n[i] = b as u32;
                }
            }
        }
    }
}
