//! The triangulation data structure during construction: flat vertex and neighbour arrays
//! (16 + 16 bytes per tetrahedron, as in geogram), with an *infinite vertex* so that the
//! outside of the hull is made of tetrahedra too (as in CGAL and geogram) and every face has
//! a neighbour. Topology only: positions live in the caller's point array.

/// The infinite vertex.
pub(crate) const INFINITE: u32 = u32::MAX;

/// A set of tetrahedron ids as a bit vector: 1 bit per tetrahedron instead of a byte.
#[derive(Default)]
pub(crate) struct BitSet {
    words: Vec<u64>,
}

impl BitSet {
    #[inline]
    pub(crate) fn contains(&self, i: u32) -> bool {
        self.words
            .get((i >> 6) as usize)
            .is_some_and(|w| w & (1 << (i & 63)) != 0)
    }

    #[inline]
    pub(crate) fn insert(&mut self, i: u32) {
        let w = (i >> 6) as usize;
        if w >= self.words.len() {
            self.words.resize((w + 1).next_power_of_two(), 0);
        }
        self.words[w] |= 1 << (i & 63);
    }

    /// The 64 membership bits of block `b` (zero beyond the end).
    #[inline]
    pub(crate) fn word(&self, b: usize) -> u64 {
        self.words.get(b).copied().unwrap_or(0)
    }

    #[inline]
    pub(crate) fn remove(&mut self, i: u32) {
        if let Some(w) = self.words.get_mut((i >> 6) as usize) {
            *w &= !(1 << (i & 63));
        }
    }
}

/// One tetrahedron: vertices and the neighbours across the faces opposite them, side by side
/// in 32 bytes, so that visiting a cell touches one place in memory instead of two. (Not
/// over-aligned: a larger alignment would make every reallocation a copy.)
#[derive(Clone, Copy, Debug)]
#[repr(C)]
pub(crate) struct Cell {
    pub(crate) v: [u32; 4],
    pub(crate) n: [u32; 4],
}

impl Cell {
    /// A free slot: all-infinite cells are dropped by compaction.
    pub(crate) const DEAD: Cell = Cell {
        v: [INFINITE; 4],
        n: [INFINITE; 4],
    };
}

/// Tetrahedra with their neighbours. Face `i` is opposite vertex slot `i`; every
/// tetrahedron is positively oriented, the infinite ones as if the infinite vertex were a
/// point far outside their finite face.
#[derive(Default)]
pub(crate) struct Tds {
    pub(crate) cells: Vec<Cell>,
}

impl Tds {
    /// Slot of the infinite vertex in tetrahedron `t`, if it has one.
    #[inline]
    pub(crate) fn infinite_slot(&self, t: u32) -> Option<usize> {
        self.cells[t as usize].v.iter().position(|&v| v == INFINITE)
    }

    /// The face of `n` that it shares with `t`.
    #[inline]
    pub(crate) fn back_face(&self, n: u32, t: u32) -> usize {
        let nb = self.cells[n as usize].n;
        // Every stored adjacency is symmetric, so one of the four matches.
        (0..3).find(|&j| nb[j] == t).unwrap_or(3)
    }
}
