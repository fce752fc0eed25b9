//! Non-convex meshes: MPVO with the camera's gap constraints draws a mesh with a slot, a
//! cavity or two separate pieces exactly as the full convex mesh drawn without the removed
//! cells (same bits), and MPVO alone, without them, does not.

use rand::Rng;
use tetcloud_geom::{CellMesh, DVec3, TetMesh};
use tetcloud_order::{BoundaryPolicy, Mpvo, SortDirection, View};
use tetcloud_render::{gap_constraints, render, Band, ColorMode, Image, RenderOptions};

use crate::support::{kuhn_mesh, orient_and_link, rng, tet_order, RefCamera, Viewpoint};

/// Bitwise equality of colour and transmittance, or the largest difference.
fn difference(a: &Image, b: &Image) -> f64 {
    let mut worst = 0.0f64;
    for j in 0..a.height() {
        for i in 0..a.width() {
            for (x, y) in a
                .color(i, j)
                .into_iter()
                .chain(a.transmittance(i, j))
                .zip(b.color(i, j).into_iter().chain(b.transmittance(i, j)))
            {
                if x.to_bits() != y.to_bits() {
                    worst = worst.max((x - y).abs()).max(f64::MIN_POSITIVE);
                }
            }
        }
    }
    worst
}

/// A name and which cell centroids are removed.
type Removed = (&'static str, fn(DVec3) -> bool);

fn view_of(cam: &RefCamera) -> (View, Viewpoint) {
    match cam.fov_y {
        Some(_) => (View::Perspective { eye: cam.eye }, Viewpoint::Eye(cam.eye)),
        None => {
            let d = cam.target - cam.eye;
            (View::Orthographic { direction: d }, Viewpoint::Direction(d))
        }
    }
}

#[test]
fn gap_constraints_make_non_convex_meshes_exact() {
    let full = kuhn_mesh(6, -1.0, 1.0, 0.0, 0);
    let values: Vec<f64> = full
        .points
        .iter()
        .map(|p| 0.6 + 0.3 * p.x * p.y - 0.25 * p.z + 0.1 * p.x)
        .collect();
    let tf = tetcloud_render::TransferFunction::new(
        vec![
            Band::new([0.0, 0.6], [1.0, 0.6, 0.2], [0.4, 1.0]),
            Band::new([0.6, 1.5], [0.2, 0.5, 1.0], [1.0, 0.6]),
        ],
        1.5,
        ColorMode::Constant,
    )
    .unwrap();
    let centroid = |t: usize| full.tet_points(t).iter().copied().sum::<DVec3>() * 0.25;
    let shapes: [Removed; 3] = [
        // A slot from the top through the whole y extent: two pillars on a base.
        ("slot", |c| c.x.abs() < 0.34 && c.z > -0.34),
        // A closed cavity in the middle.
        ("cavity", |c| c.abs().max_element() < 0.34),
        // Two separate blocks.
        ("pieces", |c| c.x.abs() < 0.34),
    ];
    let mut r = rng(17);
    let mut wrong_without = 0;
    for (name, removed) in &shapes {
        let kept: Vec<usize> = (0..full.num_tets())
            .filter(|&t| !removed(centroid(t)))
            .collect();
        let notched: TetMesh = orient_and_link(
            full.points.clone(),
            kept.iter().map(|&t| full.tets[t]).collect(),
        );
        let cells = CellMesh::from_tet_mesh(&notched).unwrap();
        let mpvo = Mpvo::new(&cells);
        assert!(!mpvo.boundary().is_convex(), "{name}: {}", mpvo.boundary());
        let mpvo = mpvo.with_policy(BoundaryPolicy::AllowNonConvex);
        let mut cams = vec![
            // Through the slot, the cavity and the gap, perspective and orthographic.
            RefCamera {
                eye: DVec3::new(4.0, 0.35, 0.3),
                target: DVec3::new(0.0, 0.1, 0.0),
                up: DVec3::Z,
                fov_y: Some(35.0),
                ortho_height: 0.0,
                width: 48,
                height: 40,
            },
            RefCamera {
                eye: DVec3::new(-3.0, -0.4, 0.2),
                target: DVec3::new(0.0, 0.0, 0.1),
                up: DVec3::Z,
                fov_y: None,
                ortho_height: 2.6,
                width: 40,
                height: 40,
            },
        ];
        for _ in 0..3 {
            let d = DVec3::new(
                r.gen_range(-1.0..1.0),
                r.gen_range(-1.0..1.0),
                r.gen_range(-1.0..1.0),
            )
            .normalize();
            cams.push(RefCamera {
                eye: d * 4.5,
                target: DVec3::ZERO,
                up: DVec3::new(0.1, 0.2, 1.0),
                fov_y: Some(40.0),
                ortho_height: 0.0,
                width: 40,
                height: 40,
            });
        }
        for cam in &cams {
            let camera = cam.camera();
            let (view, vp) = view_of(cam);
            // The reference: the full (convex) mesh in an exact order, without the removed
            // cells. A sub-order of a visibility order is one along every ray.
            let keep: Vec<bool> = {
                let mut k = vec![false; full.num_tets()];
                kept.iter().for_each(|&t| k[t] = true);
                k
            };
            let reference: Vec<u32> = tet_order(&full, vp)
                .into_iter()
                .filter(|&t| keep[t as usize])
                .collect();
            let opts = RenderOptions::default();
            let want = render(&full, &values, &reference, &camera, &tf, &opts)
                .unwrap()
                .image;
            let gaps = gap_constraints(&cells, &camera);
            let order = mpvo
                .order_with_constraints(&view, SortDirection::FrontToBack, &gaps.pairs)
                .unwrap_or_else(|e| panic!("{name} {cam:?}: {e}"));
            let got = render(&notched, &values, &order.cells, &camera, &tf, &opts)
                .unwrap()
                .image;
            let diff = difference(&want, &got);
            assert_eq!(diff, 0.0, "{name} {cam:?}: with gap constraints, {diff:e}");
            let alone = mpvo.order(&view, SortDirection::FrontToBack).unwrap();
            let bad = render(&notched, &values, &alone.cells, &camera, &tf, &opts)
                .unwrap()
                .image;
            if difference(&want, &bad) > 1e-6 {
                wrong_without += 1;
            }
        }
    }
    eprintln!("MPVO without gap constraints was wrong in {wrong_without} of 15 views");
    assert!(
        wrong_without >= 3,
        "the test views must need the constraints"
    );
}
