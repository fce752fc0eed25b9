//! Isolines (level lines) of the interpolated field, as line segments in `(s, t)`.
//!
//! * [`isolines_linear`]: the linear interpolant's level lines, exactly: in each triangle
//!   whose vertex values straddle the level (a vertex counts as above when `f ≥ level`), the
//!   segment between the two edge points `a + λ(b − a)`, `λ = (level − f_a)/(f_b − f_a)`.
//!   Every edge is evaluated from its lower vertex id, so the two triangles sharing it get the
//!   same point, bit for bit: the polylines are watertight.
//! * [`isolines_on_grid`]: any interpolant's level lines (natural neighbours have no closed
//!   form) by marching squares on a grid of samples — the image's pixel centres — with every
//!   crossing point refined *onto the level* along its grid edge by the Illinois variant of
//!   regula falsi on the interpolant itself; a saddle cell is split by the value at its
//!   centre. The lines are then as accurate as the interpolant's evaluation, and as fine as
//!   the grid in where they turn.

use crate::mesh::PlanarMesh;

/// The level lines of one value.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Isoline {
    /// The level.
    pub level: f64,
    /// Line segments `[start, end]` in `(s, t)`.
    pub segments: Vec<[[f64; 2]; 2]>,
}

/// The linear interpolant's level lines at each of `levels` (see the [module docs](self)).
///
/// ```
/// use tetcloud_planar::{isolines_linear, PlanarMesh};
/// let pts = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];
/// let mesh = PlanarMesh::new(&pts, &[0.0, 1.0, 0.0, 1.0]).unwrap(); // f = s
/// let lines = isolines_linear(&mesh, &[0.5]);
/// for seg in &lines[0].segments {
///     assert!(seg.iter().all(|p| p[0] == 0.5));
/// }
/// ```
#[must_use]
pub fn isolines_linear(mesh: &PlanarMesh, levels: &[f64]) -> Vec<Isoline> {
    let points = mesh.points();
    let values = mesh.values();
    let triangles = mesh.triangles();
    levels
        .iter()
        .map(|&level| {
            let mut segments = Vec::new();
            for tri in &triangles {
                let mut ends = [[0.0; 2]; 2];
                let mut n = 0;
                for k in 0..3 {
                    let (a, b) = (tri[k], tri[(k + 1) % 3]);
                    let (a, b) = (a.min(b) as usize, a.max(b) as usize);
                    let (fa, fb) = (values[a], values[b]);
                    if (fa >= level) == (fb >= level) || n == 2 {
                        continue;
                    }
                    let lambda = (level - fa) / (fb - fa);
                    let (pa, pb) = (points[a], points[b]);
                    ends[n] = [
                        pa[0] + lambda * (pb[0] - pa[0]),
                        pa[1] + lambda * (pb[1] - pa[1]),
                    ];
                    n += 1;
                }
                if n == 2 && ends[0] != ends[1] {
                    segments.push(ends);
                }
            }
            Isoline { level, segments }
        })
        .collect()
}

/// A regular grid of sample positions: node `(i, j)` is `origin + (i·step[0], j·step[1])`,
/// `i < nx`, `j < ny`; node values are stored `i` fastest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// Position of node `(0, 0)`.
    pub origin: [f64; 2],
    /// Spacing along each axis (may be negative: image rows run down).
    pub step: [f64; 2],
    /// Nodes along `s`.
    pub nx: usize,
    /// Nodes along `t`.
    pub ny: usize,
}

impl Grid {
    /// The position of node `(i, j)`.
    #[must_use]
    #[inline]
    pub fn node(&self, i: usize, j: usize) -> [f64; 2] {
        [
            self.origin[0] + i as f64 * self.step[0],
            self.origin[1] + j as f64 * self.step[1],
        ]
    }
}

/// Level lines of the function `f` by marching squares on `grid`, whose node values `values`
/// (`None` outside the domain) were sampled from `f`; crossing points are refined onto the
/// level with `f` (see the [module docs](self)). Cells with a corner outside the domain are
/// skipped.
///
/// # Panics
/// If `values.len() != grid.nx * grid.ny`.
#[must_use]
pub fn isolines_on_grid(
    grid: &Grid,
    values: &[Option<f64>],
    levels: &[f64],
    f: &dyn Fn([f64; 2]) -> Option<f64>,
) -> Vec<Isoline> {
    assert_eq!(values.len(), grid.nx * grid.ny, "one value per grid node");
    levels
        .iter()
        .map(|&level| Isoline {
            level,
            segments: march(grid, values, level, f),
        })
        .collect()
}

fn march(
    grid: &Grid,
    values: &[Option<f64>],
    level: f64,
    f: &dyn Fn([f64; 2]) -> Option<f64>,
) -> Vec<[[f64; 2]; 2]> {
    let mut segments = Vec::new();
    if grid.nx < 2 || grid.ny < 2 {
        return segments;
    }
    for j in 0..grid.ny - 1 {
        for i in 0..grid.nx - 1 {
            // Corners counter-clockwise in (i, j); edge k runs from corner k to corner k + 1.
            let nodes = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let Some(fs) = nodes
                .iter()
                .map(|&(a, b)| values[a + grid.nx * b])
                .collect::<Option<Vec<f64>>>()
            else {
                continue;
            };
            let above: [bool; 4] = std::array::from_fn(|k| fs[k] >= level);
            let crossing: Vec<usize> = (0..4).filter(|&k| above[k] != above[(k + 1) % 4]).collect();
            let point = |k: usize| {
                let (a, b) = (nodes[k], nodes[(k + 1) % 4]);
                let (fa, fb) = (fs[k], fs[(k + 1) % 4]);
                // From the lower node (in memory order), so neighbours share the bits.
                if a.1 < b.1 || (a.1 == b.1 && a.0 < b.0) {
                    refine(grid.node(a.0, a.1), grid.node(b.0, b.1), fa, fb, level, f)
                } else {
                    refine(grid.node(b.0, b.1), grid.node(a.0, a.1), fb, fa, level, f)
                }
            };
            match crossing.len() {
                2 => segments.push([point(crossing[0]), point(crossing[1])]),
                4 => {
                    let centre = [
                        grid.origin[0] + (i as f64 + 0.5) * grid.step[0],
                        grid.origin[1] + (j as f64 + 0.5) * grid.step[1],
                    ];
                    let fc = f(centre).unwrap_or((fs[0] + fs[1] + fs[2] + fs[3]) / 4.0);
                    // Cut off the corners on the other side from the centre: corner k lies
                    // between edges k − 1 and k.
                    for k in (0..4).filter(|&k| above[k] != (fc >= level)) {
                        segments.push([point((k + 3) % 4), point(k)]);
                    }
                }
                _ => {}
            }
        }
    }
    segments
}

/// The point between `a` (value `fa`) and `b` (`fb`), on opposite sides of `level`, where `f`
/// meets the level: Illinois regula falsi, at most 64 steps, the bracket end nearer the level
/// when it stops. (`f` is continuous along the edge; where it is not evaluable, the linear
/// estimate is kept.)
fn refine(
    a: [f64; 2],
    b: [f64; 2],
    fa: f64,
    fb: f64,
    level: f64,
    f: &dyn Fn([f64; 2]) -> Option<f64>,
) -> [f64; 2] {
    let at = |t: f64| [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let (mut g0, mut g1) = (fa - level, fb - level);
    let mut side = 0i8;
    let mut best = if g0.abs() <= g1.abs() {
        (t0, g0)
    } else {
        (t1, g1)
    };
    for _ in 0..64 {
        if best.1 == 0.0 {
            break;
        }
        let mut t = (t0 * g1 - t1 * g0) / (g1 - g0);
        if !(t > t0 && t < t1) {
            t = 0.5 * (t0 + t1);
            if !(t > t0 && t < t1) {
                break; // the bracket is one ulp wide
            }
        }
        let Some(ft) = f(at(t)) else {
            break;
        };
        let g = ft - level;
        if g.abs() < best.1.abs() {
            best = (t, g);
        }
        if (g >= 0.0) == (g1 >= 0.0) {
            t1 = t;
            g1 = g;
            if side == 1 {
                g0 *= 0.5;
            }
            side = 1;
        } else {
            t0 = t;
            g0 = g;
            if side == -1 {
                g1 *= 0.5;
            }
            side = -1;
        }
    }
    at(best.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_isolines_of_a_circle_lie_on_it() {
        let grid = Grid {
            origin: [-1.0, -1.0],
            step: [0.1, 0.1],
            nx: 21,
            ny: 21,
        };
        let f = |p: [f64; 2]| Some(p[0] * p[0] + p[1] * p[1]);
        let values: Vec<Option<f64>> = (0..21 * 21).map(|k| f(grid.node(k % 21, k / 21))).collect();
        let lines = isolines_on_grid(&grid, &values, &[0.49], &f);
        assert!(lines[0].segments.len() > 20);
        for seg in &lines[0].segments {
            for p in seg {
                assert!((f(*p).unwrap() - 0.49).abs() < 1e-14, "{p:?}");
            }
        }
    }

    #[test]
    fn a_saddle_is_split_by_its_centre() {
        let grid = Grid {
            origin: [-1.0, -1.0],
            step: [2.0, 2.0],
            nx: 2,
            ny: 2,
        };
        // f = s·t + c: corners alternate in sign; the centre is c.
        for (c, cut_off_above) in [(0.5, false), (-0.5, true)] {
            let f = move |p: [f64; 2]| Some(p[0] * p[1] + c);
            let values: Vec<Option<f64>> = (0..4).map(|k| f(grid.node(k % 2, k / 2))).collect();
            let lines = isolines_on_grid(&grid, &values, &[0.0], &f);
            assert_eq!(lines[0].segments.len(), 2);
            // Each segment isolates one corner on the side away from the centre: that
            // corner's quadrant holds the segment's midpoint.
            for seg in &lines[0].segments {
                let mid = [(seg[0][0] + seg[1][0]) / 2.0, (seg[0][1] + seg[1][1]) / 2.0];
                let corner_above = mid[0] * mid[1] > 0.0;
                assert_eq!(corner_above, cut_off_above);
            }
        }
    }
}
