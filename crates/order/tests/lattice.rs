//! The lattice sweep ([`lattice_order`]) against the exact face-by-face checker, on
//! rectilinear lattices with uneven spacing and flipped axes, from eyes everywhere: outside,
//! inside, exactly on lattice planes and edges, far away, and orthographic directions with
//! zero components.

mod common;

use common::*;
use proptest::prelude::*;
use rand::Rng;
use tetcloud_geom::{CellMesh, DVec3};
use tetcloud_order::{check_cell_order, lattice_order, Mpvo, OrderError, SortDirection, View};

/// Strictly increasing coordinates with uneven gaps, reversed when `flip`.
fn axis(r: &mut impl Rng, n: usize, flip: bool) -> Vec<f64> {
    let mut c = vec![r.gen_range(-5.0..5.0)];
    for _ in 1..n {
        let last = c[c.len() - 1];
        c.push(last + r.gen_range(0.01..2.0));
    }
    if flip {
        c.reverse();
    }
    c
}

fn lattice(seed: u64, dims: [usize; 3], flips: u8) -> CellMesh {
    let mut r = rng(seed);
    let axes = [0, 1, 2].map(|a| axis(&mut r, dims[a], flips & (1 << a) != 0));
    CellMesh::lattice(axes).expect("a valid lattice")
}

/// Eyes: random inside and outside, and eyes whose coordinates are exactly lattice
/// coordinates (on face planes, edges and vertices).
fn eyes(mesh: &CellMesh, seed: u64) -> Vec<DVec3> {
    let l = mesh.lattice_cells().expect("lattice");
    let axes = l.axes();
    let lo = DVec3::new(
        axes[0].iter().copied().fold(f64::INFINITY, f64::min),
        axes[1].iter().copied().fold(f64::INFINITY, f64::min),
        axes[2].iter().copied().fold(f64::INFINITY, f64::min),
    );
    let hi = DVec3::new(
        axes[0].iter().copied().fold(f64::NEG_INFINITY, f64::max),
        axes[1].iter().copied().fold(f64::NEG_INFINITY, f64::max),
        axes[2].iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    let mut r = rng(seed ^ 0x5eed);
    let mut out = Vec::new();
    let size = (hi - lo).length();
    for scale in [0.3, 1.0, 3.0, 1e4] {
        for _ in 0..4 {
            let u = DVec3::new(r.gen(), r.gen(), r.gen());
            let c = (lo + hi) * 0.5;
            out.push(c + (u - DVec3::splat(0.5)) * size * scale);
        }
    }
    for _ in 0..8 {
        let pick =
            |r: &mut rand_chacha::ChaCha8Rng, a: usize| axes[a][r.gen_range(0..axes[a].len())];
        let on_vertex = DVec3::new(pick(&mut r, 0), pick(&mut r, 1), pick(&mut r, 2));
        out.push(on_vertex);
        let mut on_plane = on_vertex;
        on_plane.y = r.gen_range(lo.y - 1.0..hi.y + 1.0);
        on_plane.z = r.gen_range(lo.z - 1.0..hi.z + 1.0);
        out.push(on_plane);
        let mut on_edge = on_vertex;
        on_edge.z = r.gen_range(lo.z - 3.0..hi.z + 3.0);
        out.push(on_edge);
    }
    out
}

fn views(mesh: &CellMesh, seed: u64) -> Vec<View> {
    let mut v: Vec<View> = eyes(mesh, seed)
        .into_iter()
        .map(|eye| View::Perspective { eye })
        .collect();
    v.extend(
        directions(seed)
            .into_iter()
            .chain([
                DVec3::X,
                -DVec3::Y,
                DVec3::new(0.0, 1.0, -1.0),
                DVec3::new(0.3, 0.0, 0.0),
            ])
            .map(|direction| View::Orthographic { direction }),
    );
    v
}

#[test]
fn sweep_respects_every_face_with_uneven_spacing_and_flips() {
    for flips in 0..8u8 {
        let mesh = lattice(u64::from(flips), [6, 4, 5], flips);
        for view in views(&mesh, u64::from(flips)) {
            for dir in [SortDirection::FrontToBack, SortDirection::BackToFront] {
                let l = mesh.lattice_cells().expect("lattice");
                let order = lattice_order(l, &view, dir).expect("valid view");
                check_cell_order(&mesh, &view, &order, dir)
                    .unwrap_or_else(|e| panic!("flips {flips:03b} {view:?} {dir:?}: {e}"));
            }
        }
    }
}

#[test]
fn sweep_and_mpvo_agree_on_validity() {
    let mesh = lattice(7, [5, 5, 5], 0b010);
    let mpvo = Mpvo::new(&mesh);
    assert!(mpvo.boundary().is_convex(), "{}", mpvo.boundary());
    for view in views(&mesh, 7) {
        let m = mpvo
            .order(&view, SortDirection::FrontToBack)
            .expect("a box lattice is acyclic");
        check_cell_order(&mesh, &view, &m.cells, SortDirection::FrontToBack).expect("mpvo");
        let l = mesh.lattice_cells().expect("lattice");
        let s = lattice_order(l, &view, SortDirection::FrontToBack).expect("sweep");
        check_cell_order(&mesh, &view, &s, SortDirection::FrontToBack).expect("sweep");
    }
}

#[test]
fn bad_views_are_errors() {
    let mesh = lattice(1, [2, 2, 2], 0);
    let l = mesh.lattice_cells().expect("lattice");
    let nan = View::Perspective {
        eye: DVec3::new(f64::NAN, 0.0, 0.0),
    };
    assert!(matches!(
        lattice_order(l, &nan, SortDirection::FrontToBack),
        Err(OrderError::NonFiniteEye { .. })
    ));
    let zero = View::Orthographic {
        direction: DVec3::ZERO,
    };
    assert!(lattice_order(l, &zero, SortDirection::FrontToBack).is_err());
}

proptest! {
    #![proptest_config(tetcloud_testkit::proptest_config(128, 0x1a77_1ce5))]

    #[test]
    fn sweep_is_exact_on_random_lattices(
        seed in any::<u64>(),
        nx in 2usize..7,
        ny in 2usize..7,
        nz in 2usize..7,
        flips in 0u8..8,
        scale_exp in -20i32..20,
    ) {
        let s = 2f64.powi(scale_exp);
        let base = lattice(seed, [nx, ny, nz], flips);
        let l = base.lattice_cells().expect("lattice");
        let axes = l.axes().map(|a| a.iter().map(|c| c * s).collect::<Vec<f64>>());
        let mesh = CellMesh::lattice(axes).expect("scaled lattice");
        let l = mesh.lattice_cells().expect("lattice");
        for view in views(&mesh, seed) {
            let order = lattice_order(l, &view, SortDirection::FrontToBack).expect("view");
            prop_assert!(check_cell_order(&mesh, &view, &order, SortDirection::FrontToBack).is_ok());
        }
    }
}
