//! Reporting a cycle of the "in front of" relation: which cells, and where.

use std::collections::HashMap;
use std::fmt;

use tetcloud_geom::DVec3;

/// A cycle of cells, each in front of the next across a shared face (and the last in front of
/// the first), so no visibility order exists for this view.
#[derive(Clone, Debug, PartialEq)]
pub struct Cycle {
    /// The cells of one cycle, front to back: `cells[i]` is in front of `cells[i + 1]`, and the
    /// last is in front of the first.
    pub cells: Vec<u32>,
    /// Mean of the cycle's cell centroids: where to look.
    pub location: DVec3,
    /// How many cells could not be ordered at all (the cycle's cells and everything behind
    /// a cycle).
    pub unordered: usize,
}

impl Cycle {
    /// A report for `cells`, located by the mean of `centroid` over them.
    pub(crate) fn new(cells: Vec<u32>, centroid: impl Fn(u32) -> DVec3, unordered: usize) -> Self {
        let location = if cells.is_empty() {
            DVec3::ZERO
        } else {
            cells.iter().map(|&c| centroid(c)).sum::<DVec3>() / cells.len() as f64
        };
        Cycle {
            cells,
            location,
            unordered,
        }
    }
}

impl fmt::Display for Cycle {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "cells ")?;
        for c in &self.cells {
            write!(f, "{c} → ")?;
        }
        match self.cells.first() {
            Some(c) => write!(f, "{c}")?,
            None => write!(f, "(none)")?,
        }
        write!(
            f,
            " are each in front of the next, a visibility cycle near ({:.6}, {:.6}, {:.6}); \
             {} cells could not be ordered",
            self.location.x, self.location.y, self.location.z, self.unordered
        )
    }
}

/// One cycle among `remaining` nodes, each of which has at least one remaining predecessor
/// reported by `predecessors(node, push)`. Returned front to back (each node a predecessor of
/// the next).
pub(crate) fn find_cycle(
    remaining: &[usize],
    predecessors: impl Fn(usize, &mut dyn FnMut(usize)),
) -> Vec<usize> {
    let Some(&start) = remaining.first() else {
        return Vec::new();
    };
    let mut step_of: HashMap<usize, usize> = HashMap::new();
    let mut path = vec![start];
    step_of.insert(start, 0);
    loop {
        let Some(&here) = path.last() else {
            return Vec::new();
        };
        let mut next = None;
        predecessors(here, &mut |p| {
            if next.is_none() {
                next = Some(p);
            }
        });
        let Some(p) = next else {
            // Not a cycle after all (inconsistent input): report the path walked.
            path.reverse();
            return path;
        };
        if let Some(&s) = step_of.get(&p) {
            let mut cycle = path.split_off(s);
            // path order: each element's predecessor follows it; reverse for front to back.
            cycle.reverse();
            return cycle;
        }
        step_of.insert(p, path.len());
        path.push(p);
    }
}
