//! Splitting hexahedra, wedges and pyramids into tetrahedra so that neighbouring cells agree
//! on their shared faces (a conforming tetrahedral mesh, with no cracks or overlaps).
//!
//! A quadrilateral face shared by two cells must be cut along the same diagonal in both.
//!
//! * **Structured grids** ([`structured_tets`]): the paper's odd/even rule (§5). Every box
//!   of the grid is split into five tetrahedra, the central one on its corners of even global
//!   parity `i + j + k` ([`crate::cells::FIVE_TETS`]), so every face is cut along the diagonal
//!   joining its two even corners, seen the same from both sides.
//! * **Unstructured cells** ([`hexahedron_tets`], [`wedge_tets`], [`pyramid_tets`]): only the
//!   global vertex ids are shared, so every quad is cut along the diagonal through its
//!   *smallest* global id (Dompierre, Labbé, Vallet & Camarero 1999, *How to subdivide
//!   pyramids, prisms and hexahedra into tetrahedra*). The cell is then the cone from its own
//!   smallest vertex `v` over the triangles of the faces not containing `v`: for a convex cell
//!   that is a tetrahedralization, and the faces through `v` are fanned from `v`, which is
//!   exactly the smallest-id diagonal on each of them. So the rule needs no case tables: 6
//!   tetrahedra per hexahedron, 3 per wedge, 2 per pyramid, and neighbours always agree.
//!
//! Cells that are not convex (warped curvilinear cells, inverted or badly shaped cells in a
//! file) can give negatively oriented or flat tetrahedra. [`orient_tets`] reorients the
//! negative ones by exact `orient3d` and counts both kinds ([`SplitReport`]); the caller
//! reports the counts.

use glam::DVec3;

use crate::cells::five_tets;
use crate::{orient3d, Orientation};

/// Counts from [`orient_tets`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SplitReport {
    /// Tetrahedra that were negatively oriented and were reoriented (two vertices swapped).
    pub inverted: usize,
    /// Tetrahedra with exactly zero volume (kept: they cover nothing).
    pub flat: usize,
}

impl std::ops::AddAssign for SplitReport {
    fn add_assign(&mut self, other: SplitReport) {
        self.inverted += other.inverted;
        self.flat += other.flat;
    }
}

/// Makes every tetrahedron of `tets` positively oriented (swapping its last two vertices
/// where exact `orient3d` says it is negative) and counts what it changed.
///
/// ```
/// use tetcloud_geom::{split::orient_tets, DVec3};
/// let p = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
/// let mut tets = vec![[0, 1, 2, 3], [0, 2, 1, 3]];
/// let report = orient_tets(&p, &mut tets);
/// assert_eq!(report.inverted, 1);
/// assert_eq!(tets[1], [0, 2, 3, 1]);
/// ```
pub fn orient_tets(points: &[DVec3], tets: &mut [[u32; 4]]) -> SplitReport {
    let mut report = SplitReport::default();
    for t in tets {
        let p = t.map(|v| points[v as usize]);
        match orient3d(p[0], p[1], p[2], p[3]) {
            Orientation::Positive => {}
            Orientation::Negative => {
                t.swap(2, 3);
                report.inverted += 1;
            }
            Orientation::Zero => report.flat += 1,
        }
    }
    report
}

/// The tetrahedra of a structured grid with `dims` points along each axis (point `(i, j, k)`
/// is vertex `i + nx·(j + ny·k)`), five per hexahedron by the odd/even rule (module docs),
/// in cell order (cell `i + (nx−1)·(j + (ny−1)·k)` gives tetrahedra `5c..5c + 5`, the central
/// one first). Not oriented: pass them to [`orient_tets`].
///
/// ```
/// use tetcloud_geom::split::structured_tets;
/// assert_eq!(structured_tets([3, 2, 2]).len(), 10);
/// assert!(structured_tets([1, 5, 5]).is_empty());
/// ```
#[must_use]
pub fn structured_tets(dims: [usize; 3]) -> Vec<[u32; 4]> {
    let [nx, ny, nz] = dims;
    if nx < 2 || ny < 2 || nz < 2 {
        return Vec::new();
    }
    let v = |i: usize, j: usize, k: usize| (i + nx * (j + ny * k)) as u32;
    let mut tets = Vec::with_capacity(5 * (nx - 1) * (ny - 1) * (nz - 1));
    for k in 0..nz - 1 {
        for j in 0..ny - 1 {
            for i in 0..nx - 1 {
                let corners = [
                    v(i, j, k),
                    v(i + 1, j, k),
                    v(i + 1, j + 1, k),
                    v(i, j + 1, k),
                    v(i, j, k + 1),
                    v(i + 1, j, k + 1),
                    v(i + 1, j + 1, k + 1),
                    v(i, j + 1, k + 1),
                ];
                tets.extend(five_tets(corners, (i + j + k).is_multiple_of(2)));
            }
        }
    }
    tets
}

/// The cone from the smallest id of a cell over the triangles of its faces that do not
/// contain it, each quad cut along the diagonal through its own smallest id. `faces` are
/// the cell's faces as local slots, outward; each triangle `a, b, c` gives `[apex, a, b, c]`,
/// positive when the apex lies behind the face (always, for a convex cell; otherwise
/// [`orient_tets`] finds out).
fn cone_from_smallest(ids: &[u32], faces: &[&[usize]], out: &mut Vec<[u32; 4]>) {
    let apex_slot = (0..ids.len()).min_by_key(|&s| ids[s]).unwrap_or(0);
    let apex = ids[apex_slot];
    for face in faces {
        if face.contains(&apex_slot) {
            continue;
        }
        let f: Vec<u32> = face.iter().map(|&s| ids[s]).collect();
        match f.len() {
            3 => out.push([apex, f[0], f[1], f[2]]),
            4 => {
                // The diagonal through the smallest id of the quad.
                let m = (0..4).min_by_key(|&k| f[k]).unwrap_or(0);
                let (a, b, c, d) = (f[m], f[(m + 1) % 4], f[(m + 2) % 4], f[(m + 3) % 4]);
                out.push([apex, a, b, c]);
                out.push([apex, a, c, d]);
            }
            _ => {}
        }
    }
}

/// VTK hexahedron faces, outward (see [`crate::cells::HEX_FACES`]).
const HEX: &[&[usize]] = crate::cells::HEX_FACES;
/// VTK wedge faces, outward: triangles `0 1 2` (whose right-hand normal points towards
/// `3 4 5`, so it is listed reversed) and `3 4 5`, and the three quads.
const WEDGE: &[&[usize]] = &[
    &[0, 2, 1],
    &[3, 4, 5],
    &[0, 1, 4, 3],
    &[1, 2, 5, 4],
    &[2, 0, 3, 5],
];
/// VTK pyramid faces, outward: the base `0 1 2 3` (normal towards the apex, so reversed) and
/// four triangles to apex `4`.
const PYRAMID: &[&[usize]] = &[
    &[0, 3, 2, 1],
    &[0, 1, 4],
    &[1, 2, 4],
    &[2, 3, 4],
    &[3, 0, 4],
];

/// A VTK hexahedron (points in VTK order) as 6 tetrahedra by the smallest-id rule (module
/// docs); not oriented.
///
/// ```
/// use tetcloud_geom::split::hexahedron_tets;
/// let tets = hexahedron_tets([0, 1, 2, 3, 4, 5, 6, 7]);
/// assert_eq!(tets.len(), 6);
/// assert!(tets.iter().all(|t| t[0] == 0));
/// ```
#[must_use]
pub fn hexahedron_tets(ids: [u32; 8]) -> Vec<[u32; 4]> {
    let mut out = Vec::with_capacity(6);
    cone_from_smallest(&ids, HEX, &mut out);
    out
}

/// A VTK wedge (triangles `0 1 2` and `3 4 5`, point `i + 3` above `i`) as 3 tetrahedra by
/// the smallest-id rule; not oriented.
#[must_use]
pub fn wedge_tets(ids: [u32; 6]) -> Vec<[u32; 4]> {
    let mut out = Vec::with_capacity(3);
    cone_from_smallest(&ids, WEDGE, &mut out);
    out
}

/// A VTK pyramid (base `0 1 2 3`, apex `4`) as 2 tetrahedra by the smallest-id rule; not
/// oriented.
#[must_use]
pub fn pyramid_tets(ids: [u32; 5]) -> Vec<[u32; 4]> {
    let mut out = Vec::with_capacity(2);
    cone_from_smallest(&ids, PYRAMID, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use std::collections::HashMap;

    use super::*;
    use crate::simplex::signed_volume;

    fn cube(ids: [u32; 8]) -> Vec<DVec3> {
        // Point with id ids[s] at VTK corner s of the unit cube.
        let corner = [
            [0, 0, 0],
            [1, 0, 0],
            [1, 1, 0],
            [0, 1, 0],
            [0, 0, 1],
            [1, 0, 1],
            [1, 1, 1],
            [0, 1, 1],
        ];
        let mut p = vec![DVec3::ZERO; 8];
        for s in 0..8 {
            let c = corner[s];
            p[ids[s] as usize] = DVec3::new(f64::from(c[0]), f64::from(c[1]), f64::from(c[2]));
        }
        p
    }

    /// Every permutation of the ids of a cube's corners gives 6 tetrahedra filling it, each
    /// non-degenerate, and each face cut along the diagonal through its smallest id.
    #[test]
    fn hexahedron_rule_fills_the_cube_for_every_numbering() {
        let mut perm: Vec<u32> = (0..8).collect();
        let mut count = 0;
        permutations(&mut perm, 0, &mut |ids| {
            let ids: [u32; 8] = ids.try_into().expect("8");
            let p = cube(ids);
            let mut tets = hexahedron_tets(ids);
            let r = orient_tets(&p, &mut tets);
            assert_eq!(r.flat, 0, "{ids:?}");
            let vol: f64 = tets
                .iter()
                .map(|t| signed_volume(t.map(|v| p[v as usize])))
                .sum();
            assert!((vol - 1.0).abs() < 1e-15, "{ids:?}");
            // The boundary triangles: each quad face split along its smallest-id diagonal.
            for face in HEX {
                let q: Vec<u32> = face.iter().map(|&s| ids[s]).collect();
                let m = (0..4).min_by_key(|&k| q[k]).expect("4");
                let diag = [q[m], q[(m + 2) % 4]];
                let has_edge = tets
                    .iter()
                    .any(|t| t.contains(&diag[0]) && t.contains(&diag[1]));
                assert!(has_edge, "{ids:?} face {q:?}");
                let other = [q[(m + 1) % 4], q[(m + 3) % 4]];
                let crossing = tets
                    .iter()
                    .any(|t| t.contains(&other[0]) && t.contains(&other[1]));
                assert!(!crossing, "{ids:?} face {q:?}");
            }
            count += 1;
        });
        assert_eq!(count, 40320);
    }

    fn permutations(v: &mut Vec<u32>, k: usize, f: &mut impl FnMut(&[u32])) {
        if k == v.len() {
            f(v);
            return;
        }
        for i in k..v.len() {
            v.swap(k, i);
            permutations(v, k + 1, f);
            v.swap(k, i);
        }
    }

    #[test]
    fn wedges_and_pyramids_fill_their_cells() {
        let wedge = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::new(1.0, 0.0, 1.0),
            DVec3::new(0.0, 1.0, 1.0),
        ];
        let mut perm: Vec<u32> = (0..6).collect();
        permutations(&mut perm, 0, &mut |ids| {
            let ids: [u32; 6] = ids.try_into().expect("6");
            let mut p = vec![DVec3::ZERO; 6];
            for s in 0..6 {
                p[ids[s] as usize] = wedge[s];
            }
            let mut tets = wedge_tets(ids);
            assert_eq!(tets.len(), 3);
            assert_eq!(orient_tets(&p, &mut tets).flat, 0);
            let vol: f64 = tets
                .iter()
                .map(|t| signed_volume(t.map(|v| p[v as usize])))
                .sum();
            assert!((vol - 0.5).abs() < 1e-15, "{ids:?}");
        });
        let pyramid = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(0.5, 0.5, 1.0),
        ];
        let mut perm: Vec<u32> = (0..5).collect();
        permutations(&mut perm, 0, &mut |ids| {
            let ids: [u32; 5] = ids.try_into().expect("5");
            let mut p = vec![DVec3::ZERO; 5];
            for s in 0..5 {
                p[ids[s] as usize] = pyramid[s];
            }
            let mut tets = pyramid_tets(ids);
            assert_eq!(tets.len(), 2);
            assert_eq!(orient_tets(&p, &mut tets).flat, 0);
            let vol: f64 = tets
                .iter()
                .map(|t| signed_volume(t.map(|v| p[v as usize])))
                .sum();
            assert!((vol - 1.0 / 3.0).abs() < 1e-15, "{ids:?}");
        });
    }

    /// Two hexahedra sharing a face, numbered arbitrarily: the shared quad is cut along the
    /// same diagonal from both sides (every triangle of the split is either shared by two
    /// tetrahedra or on the outer boundary).
    #[test]
    fn neighbours_agree_on_shared_faces() {
        // 12 points of a 2×1×1 box pair; ids scrambled.
        let ids: [u32; 12] = [7, 3, 11, 0, 9, 5, 1, 10, 4, 2, 8, 6];
        let at = |i: usize, j: usize, k: usize| ids[i + 3 * (j + 2 * k)];
        let mut pts = vec![DVec3::ZERO; 12];
        for k in 0..2 {
            for j in 0..2 {
                for i in 0..3 {
                    pts[at(i, j, k) as usize] = DVec3::new(i as f64, j as f64, k as f64);
                }
            }
        }
        let hex = |i: usize| {
            [
                at(i, 0, 0),
                at(i + 1, 0, 0),
                at(i + 1, 1, 0),
                at(i, 1, 0),
                at(i, 0, 1),
                at(i + 1, 0, 1),
                at(i + 1, 1, 1),
                at(i, 1, 1),
            ]
        };
        let mut tets = hexahedron_tets(hex(0));
        tets.extend(hexahedron_tets(hex(1)));
        orient_tets(&pts, &mut tets);
        let mut faces: HashMap<[u32; 3], usize> = HashMap::new();
        for t in &tets {
            for f in crate::FACE_VERTICES {
                let mut k = f.map(|s| t[s]);
                k.sort_unstable();
                *faces.entry(k).or_default() += 1;
            }
        }
        let on_hull = |k: &[u32; 3]| {
            let p = k.map(|v| pts[v as usize]);
            (0..3).any(|a| {
                let c = p[0][a];
                p.iter().all(|q| q[a] == c) && (c == 0.0 || c == if a == 0 { 2.0 } else { 1.0 })
            })
        };
        for (k, n) in &faces {
            assert!(*n == 2 || (*n == 1 && on_hull(k)), "{k:?} used {n} times");
        }
    }

    #[test]
    fn structured_split_is_conforming_and_positive() {
        let dims = [4, 3, 3];
        let mut pts = Vec::new();
        for k in 0..3 {
            for j in 0..3 {
                for i in 0..4 {
                    // A gentle shear keeps every cell convex.
                    pts.push(DVec3::new(i as f64 + 0.1 * j as f64, j as f64, k as f64));
                }
            }
        }
        let mut tets = structured_tets(dims);
        let r = orient_tets(&pts, &mut tets);
        assert_eq!(r.flat, 0);
        let mesh = crate::TetMesh::from_tets(pts, tets);
        let vol: f64 = (0..mesh.num_tets()).map(|t| mesh.tet_volume(t)).sum();
        assert!((vol - 12.0).abs() < 1e-12);
        // Interior faces are shared: 5 tets per cell, (4·5·12 − hull faces)/2 interior faces.
        let hull = mesh
            .neighbors
            .iter()
            .flatten()
            .filter(|&&n| n == crate::NO_NEIGHBOR)
            .count();
        assert_eq!(hull, 2 * 2 * (3 * 2 + 3 * 2 + 2 * 2));
    }
}
