//! MPVO on convex cell meshes: hexahedral grids (straight and curvilinear), tets, non-Delaunay
//! tet meshes (where it must agree with the power sort about cycles), a hand-built cycle of
//! three interlocking sticks, and the boundary convexity check.

mod common;

use common::*;
use proptest::prelude::*;
use proptest::test_runner::Config;
use rand::Rng;
use tetcloud_geom::{orient3d, DVec3, Orientation, TetMesh};
use tetcloud_order::{
    boundary_report, check_cell_order, check_order, BoundaryPolicy, CellMesh, CellMeshBuilder,
    Cycle, Mpvo, OrderError, PowerSort, SortDirection, View, NO_CELL,
};

fn grid_points(dims: [usize; 3], f: impl Fn(DVec3) -> DVec3) -> Vec<DVec3> {
    let mut pts = Vec::new();
    for k in 0..dims[2] {
        for j in 0..dims[1] {
            for i in 0..dims[0] {
                pts.push(f(DVec3::new(i as f64, j as f64, k as f64)));
            }
        }
    }
    pts
}

fn views(seed: u64, center: DVec3, size: f64) -> Vec<View> {
    let mut r = rng(seed);
    let mut out = Vec::new();
    for scale in [0.2, 1.5, 1e5] {
        for _ in 0..3 {
            let d = DVec3::new(
                r.gen_range(-1.0..1.0),
                r.gen_range(-1.0..1.0),
                r.gen_range(-1.0..1.0),
            );
            out.push(View::Perspective {
                eye: center + d * size * scale,
            });
        }
    }
    out.extend(
        directions(seed)
            .into_iter()
            .map(|direction| View::Orthographic { direction }),
    );
    out
}

/// Checks that a reported cycle is real: consecutive cells share a face across which the first
/// is exactly in front, closing back to the start.
fn check_tet_cycle(mesh: &TetMesh, view: &View, cycle: &Cycle) {
    assert!(cycle.cells.len() >= 3, "a cycle needs three cells: {cycle}");
    for k in 0..cycle.cells.len() {
        let (a, b) = (
            cycle.cells[k] as usize,
            cycle.cells[(k + 1) % cycle.cells.len()],
        );
        let i = mesh.neighbors[a]
            .iter()
            .position(|&n| n == b)
            .unwrap_or_else(|| panic!("{a} and {b} are not adjacent"));
        let [p, q, r] = mesh.face_vertices(a, i).map(|v| mesh.points[v as usize]);
        assert_eq!(view.side_of(p, q, r), Orientation::Negative, "{cycle}");
    }
}

#[test]
fn hex_grids_straight_and_curvilinear() {
    let dims = [7, 5, 6];
    let straight = grid_points(dims, |p| p * DVec3::new(0.1, 0.2, 0.3));
    let curved = grid_points(dims, |p| {
        // A smooth bend: faces become warped quads.
        let (r, a) = (1.0 + 0.3 * p.x, 0.2 * p.y);
        DVec3::new(r * a.cos(), r * a.sin(), 0.25 * p.z + 0.02 * p.x * p.y)
    });
    let mirrored = grid_points(dims, |p| DVec3::new(-p.x, p.y, p.z));
    for (name, pts) in [
        ("straight", straight),
        ("curved", curved),
        ("mirrored", mirrored),
    ] {
        let grid = CellMesh::hex_grid(dims, pts).expect("grid");
        assert_eq!(grid.num_cells(), 6 * 4 * 5);
        let mpvo = Mpvo::new(&grid);
        assert!(mpvo.boundary().is_convex() || name == "curved", "{name}");
        let mpvo = mpvo.with_policy(BoundaryPolicy::AllowNonConvex);
        let c = grid.points().iter().copied().sum::<DVec3>() / grid.points().len() as f64;
        let mut warped = 0;
        for view in views(3, c, 2.0) {
            for dir in [SortDirection::FrontToBack, SortDirection::BackToFront] {
                let o = mpvo.order(&view, dir).expect("grids are acyclic");
                warped += o.warped_faces;
                if name != "curved" {
                    check_cell_order(&grid, &view, &o.cells, dir)
                        .unwrap_or_else(|e| panic!("{name} {view:?}: {e}"));
                } else {
                    // Warped faces: the order follows each face's first fan triangle.
                    check_cell_order(&grid, &view, &o.cells, dir).expect("fan rule");
                }
            }
        }
        if name != "curved" {
            assert_eq!(warped, 0);
        }
    }
}

#[test]
fn mpvo_on_delaunay_tets_respects_every_face() {
    for seed in 0..3 {
        let mesh = tetcloud_delaunay::triangulate(random_points(seed, 2000, 1.0, DVec3::ZERO))
            .expect("mesh")
            .mesh;
        let cells = CellMesh::from_tet_mesh(&mesh).expect("cells");
        let mpvo = Mpvo::new(&cells);
        assert!(mpvo.boundary().is_convex(), "{}", mpvo.boundary());
        for view in views(seed, DVec3::ZERO, 2.0).into_iter().chain(
            eyes(&mesh, seed)
                .into_iter()
                .map(|eye| View::Perspective { eye }),
        ) {
            let o = mpvo
                .order(&view, SortDirection::FrontToBack)
                .expect("acyclic");
            check_order(&mesh, &view, &o.cells, SortDirection::FrontToBack)
                .unwrap_or_else(|e| panic!("{view:?}: {e}"));
        }
    }
}

/// A Kuhn lattice with its interior vertices moved: a valid tet mesh that is not Delaunay.
fn jittered_kuhn(n: usize, amount: f64, seed: u64) -> TetMesh {
    let mut mesh = kuhn_lattice([n, n, n], DVec3::ONE, DVec3::ZERO);
    let mut r = rng(seed);
    let original = mesh.points.clone();
    for p in mesh.points.iter_mut() {
        let interior = [p.x, p.y, p.z].iter().all(|&c| c > 0.0 && c < n as f64);
        if interior {
            *p += DVec3::new(
                r.gen_range(-amount..amount),
                r.gen_range(-amount..amount),
                r.gen_range(-amount..amount),
            );
        }
    }
    let positive = mesh.tets.iter().all(|t| {
        let q = t.map(|v| mesh.points[v as usize]);
        orient3d(q[0], q[1], q[2], q[3]) == Orientation::Positive
    });
    if !positive {
        mesh.points = original;
    }
    mesh
}

#[test]
fn non_delaunay_meshes_power_sort_and_mpvo_agree() {
    let mut cycles = 0;
    let mut orders = 0;
    let mut repaired = 0;
    for seed in 0..6 {
        let mesh = jittered_kuhn(5, 0.2, seed);
        let power = PowerSort::new(&mesh).expect("valid");
        let cells = CellMesh::from_tet_mesh(&mesh).expect("cells");
        let mpvo = Mpvo::new(&cells);
        assert!(mpvo.boundary().is_convex());
        let mut vs = views(seed, DVec3::splat(2.5), 5.0);
        vs.extend(
            eyes(&mesh, seed)
                .into_iter()
                .map(|eye| View::Perspective { eye }),
        );
        for view in vs {
            let p = power.order(&view, SortDirection::FrontToBack);
            let m = mpvo.order(&view, SortDirection::FrontToBack);
            match (p, m) {
                (Ok(p), Ok(m)) => {
                    check_order(&mesh, &view, &p.cells, SortDirection::FrontToBack)
                        .expect("power sort exact");
                    check_order(&mesh, &view, &m.cells, SortDirection::FrontToBack)
                        .expect("mpvo exact");
                    orders += 1;
                    repaired += p.stats.violations;
                }
                (Err(OrderError::Cycle(a)), Err(OrderError::Cycle(b))) => {
                    check_tet_cycle(&mesh, &view, &a);
                    check_tet_cycle(&mesh, &view, &b);
                    cycles += 1;
                }
                (p, m) => panic!("disagree on {view:?}: {p:?} vs {m:?}"),
            }
        }
    }
    eprintln!("non-Delaunay: {orders} orders ({repaired} violations repaired), {cycles} cycles");
    assert!(orders > 0);
    // The keys are wrong for these meshes, so the repair path really runs.
    assert!(repaired > 0);
}

/// Three sticks woven into a triangle, each resting on the next: seen from above, A is on B,
/// B on C and C on A. The contact faces lie on three planes `Q0`, `Q1`, `Q2`; stick A lies
/// between `Q1` (below) and `Q0` (above), B between `Q2` and `Q1`, C between `Q0` and `Q2`.
fn three_sticks() -> (CellMesh, [u32; 3]) {
    // Triangle corners and barycentric planes: Q0 = 0, Q1 = h(3λ2 − 1), Q2 = h(3λ0 + 3λ2 − 2).
    let corner = |k: usize| {
        let a = std::f64::consts::FRAC_PI_2 + k as f64 * 2.0 * std::f64::consts::PI / 3.0;
        DVec3::new(a.cos(), a.sin(), 0.0)
    };
    let (p0, p1, p2) = (corner(0), corner(1), corner(2));
    let h = 0.2;
    let planes = [
        |_l: [f64; 3]| 0.0,
        |l: [f64; 3]| 0.2 * (3.0 * l[2] - 1.0),
        |l: [f64; 3]| 0.2 * (3.0 * l[0] + 3.0 * l[2] - 2.0),
    ];
    let _ = h;
    let w = 0.1;
    let mut pts = Vec::new();
    // Contact k is at corner k between the sticks that meet there, on plane Q_k:
    // corner P1 (A over B) on Q1, corner P2 (B over C) on Q2, corner P0 (C over A) on Q0.
    // The overlap of two strips near a corner is the parallelogram where both barycentric
    // coordinates that vanish on the two sides are within ±w.
    let mut quad = |corner_k: usize, plane: usize| -> [u32; 4] {
        // Sides through corner k have λ_(k+1) = 0 and λ_(k+2) = 0 (indices mod 3).
        let (s1, s2) = ((corner_k + 1) % 3, (corner_k + 2) % 3);
        let mut ids = [0u32; 4];
        for (n, (a, b)) in [(-w, -w), (w, -w), (w, w), (-w, w)].into_iter().enumerate() {
            let mut l = [0.0; 3];
            l[s1] = a;
            l[s2] = b;
            l[corner_k] = 1.0 - a - b;
            let xy = p0 * l[0] + p1 * l[1] + p2 * l[2];
            ids[n] = pts.len() as u32;
            pts.push(DVec3::new(xy.x, xy.y, planes[plane](l)));
        }
        ids
    };
    let at_p1 = quad(1, 1);
    let at_p2 = quad(2, 2);
    let at_p0 = quad(0, 0);
    let (a, b, c) = (0u32, 1u32, 2u32);
    let mut builder = CellMeshBuilder::new(pts.clone(), 3);
    // Orient each contact loop so its normal points up (+z): out of the lower cell.
    let mut up = |mut q: [u32; 4], lower: u32, upper: u32| {
        let n = (pts[q[1] as usize] - pts[q[0] as usize])
            .cross(pts[q[2] as usize] - pts[q[0] as usize]);
        if n.z < 0.0 {
            q.reverse();
        }
        builder.add_face(&q, lower, upper);
    };
    up(at_p1, b, a); // A over B
    up(at_p2, c, b); // B over C
    up(at_p0, a, c); // C over A
    (builder.build().expect("valid"), [a, b, c])
}

#[test]
fn three_interlocking_sticks_are_a_reported_cycle() {
    let (mesh, [a, b, c]) = three_sticks();
    let mpvo = Mpvo::new(&mesh);
    for eye in [DVec3::new(0.0, 0.0, 10.0), DVec3::new(0.1, -0.2, 50.0)] {
        let view = View::Perspective { eye };
        match mpvo.order(&view, SortDirection::FrontToBack) {
            Err(OrderError::Cycle(cycle)) => {
                let mut cells = cycle.cells.clone();
                let start = cells.iter().position(|&x| x == a).expect("A in cycle");
                cells.rotate_left(start);
                assert_eq!(cells, vec![a, b, c], "A over B over C over A: {cycle}");
                assert_eq!(cycle.unordered, 3);
                assert!(cycle.location.length() < 1.0);
                let msg = OrderError::Cycle(cycle).to_string();
                assert!(msg.contains("cycle"), "{msg}");
            }
            other => panic!("expected a cycle, got {other:?}"),
        }
    }
    // From below the weave is still a cycle, in the other direction.
    let view = View::Orthographic {
        direction: DVec3::Z,
    };
    match mpvo.order(&view, SortDirection::FrontToBack) {
        Err(OrderError::Cycle(cycle)) => {
            let mut cells = cycle.cells.clone();
            let start = cells.iter().position(|&x| x == a).expect("A");
            cells.rotate_left(start);
            assert_eq!(cells, vec![a, c, b]);
        }
        other => panic!("expected a cycle, got {other:?}"),
    }
}

#[test]
fn boundary_report_finds_notches_cavities_and_pieces() {
    let dims = [4, 4, 4];
    let pts = grid_points(dims, |p| p);
    // Full lattice: convex.
    let full = CellMesh::hex_grid(dims, pts.clone()).expect("grid");
    let r = boundary_report(&full);
    assert!(r.is_convex(), "{r}");
    assert_eq!(r.components, 1);
    // Remove a corner cube (a notch) or the centre cube (a cavity): rebuild from the tets of
    // a Kuhn lattice without those cubes.
    let kuhn = kuhn_lattice([3, 3, 3], DVec3::ONE, DVec3::ZERO);
    let cube_of = |t: usize| {
        let c = kuhn.tet_points(t).iter().copied().sum::<DVec3>() * 0.25;
        c.floor()
    };
    for (name, removed, reflex, components) in [
        ("notch", DVec3::ZERO, true, 1),
        ("cavity", DVec3::ONE, true, 2),
    ] {
        let tets: Vec<[u32; 4]> = (0..kuhn.num_tets())
            .filter(|&t| cube_of(t) != removed)
            .map(|t| kuhn.tets[t])
            .collect();
        let mesh = with_adjacency(kuhn.points.clone(), tets);
        let cells = CellMesh::from_tet_mesh(&mesh).expect("cells");
        let r = boundary_report(&cells);
        assert_eq!(r.num_reflex_edges > 0, reflex, "{name}: {r}");
        assert_eq!(r.components, components, "{name}: {r}");
        assert!(!r.is_convex());
        let err = Mpvo::new(&cells)
            .order(
                &View::Perspective {
                    eye: DVec3::splat(-1.0),
                },
                SortDirection::FrontToBack,
            )
            .expect_err("non-convex refused");
        assert!(matches!(err, OrderError::NonConvexBoundary(_)), "{err}");
        // Allowed explicitly, it still respects every shared face.
        let view = View::Perspective {
            eye: DVec3::new(-1.0, 0.5, 7.0),
        };
        let o = Mpvo::new(&cells)
            .with_policy(BoundaryPolicy::AllowNonConvex)
            .order(&view, SortDirection::FrontToBack)
            .expect("acyclic");
        check_order(&mesh, &view, &o.cells, SortDirection::FrontToBack).expect("faces");
    }
    // Two separate cubes: two components.
    let mut b = CellMeshBuilder::new(
        (0..16)
            .map(|i| {
                let c = DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64);
                c + DVec3::X * (3.0 * (i >> 3) as f64)
            })
            .collect(),
        2,
    );
    for cell in 0..2u32 {
        let o = cell * 8;
        for f in [
            [0, 4, 6, 2],
            [1, 3, 7, 5],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 2, 3, 1],
            [4, 5, 7, 6],
        ] {
            b.add_face(&f.map(|v| v + o), cell, NO_CELL);
        }
    }
    let two = b.build().expect("valid");
    let r = boundary_report(&two);
    assert_eq!(r.components, 2, "{r}");
    assert_eq!(r.num_reflex_edges, 0, "{r}");
    assert!(!r.is_convex());
}

#[test]
fn bad_cell_meshes_are_errors() {
    let pts = vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
    let mut b = CellMeshBuilder::new(pts.clone(), 1);
    b.add_face(&[0, 1], 0, NO_CELL);
    assert!(b.build().is_err());
    let mut b = CellMeshBuilder::new(pts.clone(), 1);
    b.add_face(&[0, 1, 9], 0, NO_CELL);
    assert!(b.build().is_err());
    let mut b = CellMeshBuilder::new(pts.clone(), 1);
    b.add_face(&[0, 1, 2], 0, 0);
    assert!(b.build().is_err());
    let mut b = CellMeshBuilder::new(pts.clone(), 1);
    b.add_face(&[0, 1, 2], 3, NO_CELL);
    assert!(b.build().is_err());
    let mut nan = pts;
    nan[1].y = f64::NAN;
    assert!(CellMeshBuilder::new(nan, 0).build().is_err());
    assert!(CellMesh::hex_grid([2, 2, 2], vec![DVec3::ZERO; 7]).is_err());
}

fn config(cases: u32) -> Config {
    tetcloud_testkit::proptest_config(cases, 0x3a70_1990)
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn mpvo_orders_grids_and_jittered_meshes(
        seed in any::<u64>(),
        n in 2usize..6,
        jitter in 0.0f64..0.25,
        scale_exp in -30i32..30,
    ) {
        let s = 2f64.powi(scale_exp);
        let mut mesh = jittered_kuhn(n, jitter, seed);
        for p in mesh.points.iter_mut() {
            *p = *p * s + DVec3::splat(1000.0 * s);
        }
        let cells = CellMesh::from_tet_mesh(&mesh).expect("cells");
        let mpvo = Mpvo::new(&cells);
        let power = PowerSort::new(&mesh).expect("valid");
        let c = DVec3::splat((1000.0 + n as f64 / 2.0) * s);
        for view in views(seed, c, n as f64 * s) {
            let m = mpvo.order(&view, SortDirection::BackToFront);
            let p = power.order(&view, SortDirection::BackToFront);
            match (m, p) {
                (Ok(m), Ok(p)) => {
                    check_order(&mesh, &view, &m.cells, SortDirection::BackToFront).expect("mpvo");
                    check_order(&mesh, &view, &p.cells, SortDirection::BackToFront).expect("power");
                }
                (Err(OrderError::Cycle(a)), Err(OrderError::Cycle(b))) => {
                    check_tet_cycle(&mesh, &view, &a);
                    check_tet_cycle(&mesh, &view, &b);
                }
                (m, p) => panic!("disagree: {m:?} / {p:?}"),
            }
        }
    }
}

#[test]
fn mpvo_result_is_identical_on_one_and_several_threads() {
    let mesh = tetcloud_delaunay::triangulate(random_points(31, 20_000, 1.0, DVec3::ZERO))
        .expect("triangulable")
        .mesh;
    let cells = CellMesh::from_tet_mesh(&mesh).expect("cells");
    let view = View::Perspective {
        eye: DVec3::new(0.1, -0.2, 0.05),
    };
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool")
            .install(|| {
                Mpvo::new(&cells)
                    .order(&view, SortDirection::FrontToBack)
                    .expect("acyclic")
                    .cells
            })
    };
    let one = run(1);
    check_cell_order(&cells, &view, &one, SortDirection::FrontToBack).expect("valid");
    assert_eq!(one, run(2));
    assert_eq!(one, run(3));
}
