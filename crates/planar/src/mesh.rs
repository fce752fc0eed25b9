//! [`PlanarMesh`]: the 2D Delaunay triangulation of the samples (spade), and the two
//! interpolants over it ([`Interpolation`]).
//!
//! spade (Stoeckl) triangulates with exact `orient2d` / `incircle` predicates (Shewchuk's, via
//! `robust`) and checks its input at the door (`InsertionError`: too small, too large, NaN);
//! this module keeps those guarantees and adds what the 3D path does: exact duplicates are
//! merged first (values averaged, in input order, so the result does not depend on spade's
//! handling of repeated positions), and too few or collinear points are typed errors.
//!
//! * [`Interpolation::Linear`]: barycentric interpolation in the triangle holding the point
//!   (paper §4's linear interpolant, in 2D): exact for a linear field, continuous, with kinks
//!   across edges.
//! * [`Interpolation::NaturalNeighbor`]: Sibson's natural-neighbour interpolant (spade's
//!   `NaturalNeighbor::interpolate`): also exact for a linear field, C¹ everywhere except at
//!   the data points, and local (only the natural neighbours of the query point contribute).
//!
//! Both are undefined outside the convex hull of the samples: [`Evaluator::value`] returns
//! `None` there.

use spade::{
    Barycentric, DelaunayTriangulation, FloatTriangulation as _, HasPosition, InsertionError,
    NaturalNeighbor, Point2, Triangulation as _,
};

/// How values are interpolated between samples.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Interpolation {
    /// Barycentric interpolation in the Delaunay triangle (C⁰, exact on linear fields).
    Linear,
    /// Sibson's natural-neighbour interpolation (C¹ away from the samples).
    #[default]
    NaturalNeighbor,
}

impl Interpolation {
    /// The name used on the command line (`linear`, `natural`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Linear => "linear",
            Self::NaturalNeighbor => "natural",
        }
    }
}

/// Why samples cannot be triangulated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlanarError {
    /// The sample and value counts differ.
    #[error("{points} points but {values} values")]
    LengthMismatch {
        /// Number of points.
        points: usize,
        /// Number of values.
        values: usize,
    },
    /// A coordinate or value is NaN or infinite.
    #[error("sample {index} is not finite: ({s}, {t}) with value {value}")]
    NonFinite {
        /// Index of the sample.
        index: usize,
        /// First coordinate.
        s: f64,
        /// Second coordinate.
        t: f64,
        /// Its value.
        value: f64,
    },
    /// Fewer than three distinct points.
    #[error("a triangulation needs at least 3 distinct points, but the input has {distinct}")]
    TooFewPoints {
        /// Distinct points.
        distinct: usize,
    },
    /// Every point lies on one line.
    #[error("all {count} points lie on one line, so they span no area")]
    AllCollinear {
        /// Distinct points.
        count: usize,
    },
    /// spade refused a coordinate (beyond its supported range, or too close to 0 without
    /// being 0).
    #[error("sample {index} at ({s}, {t}) is outside the range the 2D triangulation supports ({reason}); rescale the data")]
    OutOfRange {
        /// Index of the sample.
        index: usize,
        /// First coordinate.
        s: f64,
        /// Second coordinate.
        t: f64,
        /// spade's reason.
        reason: &'static str,
    },
}

/// One sample as spade stores it.
#[derive(Clone, Copy, Debug)]
struct Sample {
    position: Point2<f64>,
    value: f64,
}

impl HasPosition for Sample {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.position
    }
}

type Dt = DelaunayTriangulation<Sample>;

/// The Delaunay triangulation of planar samples with their values.
#[derive(Clone, Debug)]
pub struct PlanarMesh {
    dt: Dt,
    /// `input_index[v]`: the first input sample at vertex `v` (vertices are spade's handles).
    input_index: Vec<u32>,
    merged: usize,
}

impl PlanarMesh {
    /// Triangulates `points` with `values` (one per point). Exact duplicate points are merged
    /// into their first occurrence, their values averaged ([`PlanarMesh::merged_duplicates`]).
    ///
    /// ```
    /// use tetcloud_planar::{Interpolation, PlanarMesh};
    /// let pts = [[0.0, 0.0], [2.0, 0.0], [0.0, 2.0], [2.0, 2.0]];
    /// let mesh = PlanarMesh::new(&pts, &[0.0, 2.0, 4.0, 6.0]).unwrap(); // f = s + 2t
    /// assert_eq!(mesh.triangles().len(), 2);
    /// let eval = mesh.evaluator(Interpolation::Linear);
    /// assert_eq!(eval.value([0.5, 1.0]), Some(2.5));
    /// assert_eq!(eval.value([3.0, 1.0]), None); // outside the hull
    /// ```
    ///
    /// # Errors
    /// [`PlanarError`] for mismatched lengths, non-finite numbers, coordinates spade cannot
    /// take, fewer than 3 distinct points or collinear points.
    pub fn new(points: &[[f64; 2]], values: &[f64]) -> Result<Self, PlanarError> {
        if points.len() != values.len() {
            return Err(PlanarError::LengthMismatch {
                points: points.len(),
                values: values.len(),
            });
        }
        if let Some(index) = (0..points.len()).find(|&i| {
            !(points[i][0].is_finite() && points[i][1].is_finite() && values[i].is_finite())
        }) {
            let [s, t] = points[index];
            return Err(PlanarError::NonFinite {
                index,
                s,
                t,
                value: values[index],
            });
        }
        let (firsts, merged_values, merged) = merge_duplicates(points, values);
        if firsts.len() < 3 {
            return Err(PlanarError::TooFewPoints {
                distinct: firsts.len(),
            });
        }
        let samples: Vec<Sample> = firsts
            .iter()
            .zip(&merged_values)
            .map(|(&i, &value)| Sample {
                position: Point2::new(points[i as usize][0], points[i as usize][1]),
                value,
            })
            .collect();
        // spade checks coordinates at the door; do it here first to name the sample.
        for &i in &firsts {
            let [s, t] = points[i as usize];
            for c in [s, t] {
                if let Err(e) = spade::validate_coordinate(c) {
                    return Err(PlanarError::OutOfRange {
                        index: i as usize,
                        s,
                        t,
                        reason: match e {
                            InsertionError::TooSmall => "a non-zero coordinate below 2^-142",
                            InsertionError::TooLarge => "a coordinate above 2^201",
                            InsertionError::NAN => "not a number",
                        },
                    });
                }
            }
        }
        // The stable bulk load keeps the input order: vertex k is distinct sample k, and the
        // triangulation is reproducible.
        let dt = Dt::bulk_load_stable(samples).map_err(|_| PlanarError::OutOfRange {
            index: firsts[0] as usize,
            s: points[firsts[0] as usize][0],
            t: points[firsts[0] as usize][1],
            reason: "refused by the triangulation",
        })?;
        if dt.num_inner_faces() == 0 {
            return Err(PlanarError::AllCollinear {
                count: firsts.len(),
            });
        }
        Ok(Self {
            dt,
            input_index: firsts,
            merged,
        })
    }

    /// Number of (distinct) vertices.
    #[must_use]
    pub fn num_vertices(&self) -> usize {
        self.dt.num_vertices()
    }

    /// How many input samples were folded into an earlier one at the same position.
    #[must_use]
    pub fn merged_duplicates(&self) -> usize {
        self.merged
    }

    /// `input_index()[v]`: the (first) input sample at vertex `v`.
    #[must_use]
    pub fn input_index(&self) -> &[u32] {
        &self.input_index
    }

    /// Vertex positions, by vertex id.
    #[must_use]
    pub fn points(&self) -> Vec<[f64; 2]> {
        self.dt
            .vertices()
            .map(|v| [v.position().x, v.position().y])
            .collect()
    }

    /// Vertex values (duplicates averaged), by vertex id.
    #[must_use]
    pub fn values(&self) -> Vec<f64> {
        self.dt.vertices().map(|v| v.data().value).collect()
    }

    /// The triangles as vertex ids, counter-clockwise.
    #[must_use]
    pub fn triangles(&self) -> Vec<[u32; 3]> {
        self.dt
            .inner_faces()
            .map(|f| f.vertices().map(|v| v.fix().index() as u32))
            .collect()
    }

    /// The convex hull as a closed loop of vertex ids (counter-clockwise).
    #[must_use]
    pub fn hull(&self) -> Vec<u32> {
        // spade's convex hull edges run clockwise (the outer face on their left).
        let mut loop_: Vec<u32> = self
            .dt
            .convex_hull()
            .map(|e| e.from().fix().index() as u32)
            .collect();
        loop_.reverse();
        loop_
    }

    /// The bounding box of the samples, `(lo, hi)`.
    #[must_use]
    pub fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        for v in self.dt.vertices() {
            let p = v.position();
            lo = [lo[0].min(p.x), lo[1].min(p.y)];
            hi = [hi[0].max(p.x), hi[1].max(p.y)];
        }
        (lo, hi)
    }

    /// The smallest and largest sample value.
    #[must_use]
    pub fn value_range(&self) -> [f64; 2] {
        self.dt
            .vertices()
            .map(|v| v.data().value)
            .fold([f64::INFINITY, f64::NEG_INFINITY], |[a, b], x| {
                [a.min(x), b.max(x)]
            })
    }

    /// An evaluator for `method`. It holds scratch buffers (not `Sync`): make one per thread.
    #[must_use]
    pub fn evaluator(&self, method: Interpolation) -> Evaluator<'_> {
        Evaluator {
            method,
            kind: match method {
                Interpolation::Linear => Kind::Linear(self.dt.barycentric()),
                Interpolation::NaturalNeighbor => Kind::Natural(self.dt.natural_neighbor()),
            },
        }
    }
}

/// Evaluates one interpolant of a [`PlanarMesh`] (see [`PlanarMesh::evaluator`]).
pub struct Evaluator<'a> {
    method: Interpolation,
    kind: Kind<'a>,
}

enum Kind<'a> {
    Linear(Barycentric<'a, Dt>),
    Natural(NaturalNeighbor<'a, Dt>),
}

impl Evaluator<'_> {
    /// The interpolation method.
    #[must_use]
    pub fn method(&self) -> Interpolation {
        self.method
    }

    /// The interpolated value at `p`, `None` outside the convex hull (or for a non-finite
    /// `p`).
    #[must_use]
    pub fn value(&self, p: [f64; 2]) -> Option<f64> {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return None;
        }
        let q = Point2::new(p[0], p[1]);
        match &self.kind {
            Kind::Linear(b) => b.interpolate(|v| v.data().value, q),
            Kind::Natural(n) => n.interpolate(|v| v.data().value, q),
        }
    }
}

/// Input indices of the first occurrence of every distinct point (in input order), the mean
/// value at each, and the number of rows folded into an earlier one.
fn merge_duplicates(points: &[[f64; 2]], values: &[f64]) -> (Vec<u32>, Vec<f64>, usize) {
    // +0.0 for −0.0, so equal points have equal bits.
    let key = |i: usize| points[i].map(|c| (c + 0.0).to_bits());
    let mut by_position: Vec<u32> = (0..points.len() as u32).collect();
    by_position.sort_by_key(|&i| (key(i as usize), i));
    let mut first_of = vec![0u32; points.len()];
    let mut run = 0;
    while run < by_position.len() {
        let head = by_position[run];
        let mut end = run;
        while end < by_position.len() && key(by_position[end] as usize) == key(head as usize) {
            first_of[by_position[end] as usize] = head;
            end += 1;
        }
        run = end;
    }
    let mut slot = vec![u32::MAX; points.len()];
    let mut firsts = Vec::new();
    let mut sums: Vec<(f64, u32)> = Vec::new();
    for i in 0..points.len() {
        let f = first_of[i] as usize;
        if slot[f] == u32::MAX {
            slot[f] = firsts.len() as u32;
            firsts.push(f as u32);
            sums.push((0.0, 0));
        }
        let s = &mut sums[slot[f] as usize];
        s.0 += values[i];
        s.1 += 1;
    }
    let merged = points.len() - firsts.len();
    let means = sums.iter().map(|&(s, n)| s / f64::from(n)).collect();
    (firsts, means, merged)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duplicates_are_merged_in_input_order() {
        let pts = [[0.0, 0.0], [1.0, 0.0], [0.0, 0.0], [0.0, 1.0], [-0.0, 0.0]];
        let mesh = PlanarMesh::new(&pts, &[1.0, 5.0, 2.0, 7.0, 3.0]).unwrap();
        assert_eq!(mesh.merged_duplicates(), 2);
        assert_eq!(mesh.input_index(), [0, 1, 3]);
        assert_eq!(mesh.values(), [2.0, 5.0, 7.0]);
        assert_eq!(mesh.points(), [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]);
    }

    #[test]
    fn bad_inputs_are_typed_errors() {
        assert_eq!(
            PlanarMesh::new(&[[0.0, 0.0]], &[]).unwrap_err(),
            PlanarError::LengthMismatch {
                points: 1,
                values: 0
            }
        );
        assert!(matches!(
            PlanarMesh::new(&[[0.0, 0.0], [1.0, f64::NAN], [0.0, 1.0]], &[0.0; 3]),
            Err(PlanarError::NonFinite { index: 1, .. })
        ));
        assert!(matches!(
            PlanarMesh::new(
                &[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
                &[0.0, f64::INFINITY, 0.0]
            ),
            Err(PlanarError::NonFinite { index: 1, .. })
        ));
        assert_eq!(
            PlanarMesh::new(&[[0.0, 0.0], [1.0, 0.0], [1.0, 0.0]], &[0.0; 3]).unwrap_err(),
            PlanarError::TooFewPoints { distinct: 2 }
        );
        let line: Vec<[f64; 2]> = (0..6).map(|i| [f64::from(i), 2.0 * f64::from(i)]).collect();
        assert_eq!(
            PlanarMesh::new(&line, &[0.0; 6]).unwrap_err(),
            PlanarError::AllCollinear { count: 6 }
        );
        assert!(matches!(
            PlanarMesh::new(&[[0.0, 0.0], [1e300, 0.0], [0.0, 1.0]], &[0.0; 3]),
            Err(PlanarError::OutOfRange { index: 1, .. })
        ));
    }

    #[test]
    fn hull_is_counter_clockwise() {
        let pts = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
        let mesh = PlanarMesh::new(&pts, &[0.0; 5]).unwrap();
        let hull = mesh.hull();
        assert_eq!(hull.len(), 4);
        let p = mesh.points();
        let area: f64 = (0..hull.len())
            .map(|k| {
                let (a, b) = (p[hull[k] as usize], p[hull[(k + 1) % hull.len()] as usize]);
                a[0] * b[1] - b[0] * a[1]
            })
            .sum();
        assert_eq!(area, 2.0);
    }
}

#[cfg(test)]
mod orientation_tests {
    use super::*;

    #[test]
    fn triangles_are_counter_clockwise() {
        let pts = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.3, 0.6]];
        let mesh = PlanarMesh::new(&pts, &[0.0; 5]).unwrap();
        let p = mesh.points();
        for t in mesh.triangles() {
            let [a, b, c] = t.map(|v| p[v as usize]);
            let cross = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
            assert!(cross > 0.0, "{t:?} is clockwise");
        }
    }
}
