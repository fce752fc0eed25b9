//! The fused kernel ([`crate::runs`]) against the general path: the same bits.

use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tetcloud_geom::{CellMesh, DVec3};
use tetcloud_order::{lattice_order, PowerSort, SortDirection, View};

use crate::cells::ConvexCells;

use crate::surfaces::{Contour, Surfaces, Transparency};
use crate::tile::FUSED_OFF;
use crate::{
    render_appearance, Appearance, Band, Camera, ColorMode, Image, Projection, RenderOptions,
    TransferFunction,
};

/// Serializes the tests that flip [`FUSED_OFF`] (other tests only see correct images either
/// way, since both paths must agree).
static LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn images_equal(a: &Image, b: &Image) -> Result<(), String> {
    for j in 0..a.height() {
        for i in 0..a.width() {
            let (ca, cb) = (a.color(i, j), b.color(i, j));
            let (ta, tb) = (a.transmittance(i, j), b.transmittance(i, j));
            for k in 0..3 {
                if ca[k].to_bits() != cb[k].to_bits() || ta[k].to_bits() != tb[k].to_bits() {
                    return Err(format!(
                        "pixel ({i}, {j}) channel {k}: fused {:?}/{:?}, general {:?}/{:?}",
                        ca, ta, cb, tb
                    ));
                }
            }
        }
    }
    Ok(())
}

/// One band, two contiguous bands (a break with a band on both sides, where the cut at a
/// band's lower end must not apply), or two bands with a gap; colours that change across each
/// band for the mixture option.
fn transfer(layout: u8, mode: ColorMode) -> TransferFunction {
    let mut low = Band::new([0.3, 0.8], [1.0, 0.6, 0.25], [0.0, 1.5]);
    low.color_hi = Some([0.4, 0.9, 0.1]);
    let mut bands = vec![low];
    let upper = match layout {
        1 => Some([0.8, 1.2]),
        2 => Some([0.85, 1.2]),
        _ => None,
    };
    if let Some(range) = upper {
        let mut high = Band::new(range, [0.2, 0.5, 1.0], [1.5, 0.5]);
        high.color_hi = Some([0.9, 0.9, 0.9]);
        bands.push(high);
    }
    TransferFunction::new(bands, 3.0, mode).unwrap()
}

/// Renders one case both ways and compares the bits (the property below, and the shrunk
/// cases it found, as named tests).
fn fused_equals_general(seed: u64, on_breaks: bool, case: &Case) -> Result<(), String> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let points: Vec<DVec3> = (0..300)
        .map(|_| {
            DVec3::new(
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
            )
        })
        .collect();
    let mesh = tetcloud_delaunay::triangulate(points).unwrap().mesh;
    let values = field(&mesh.points, on_breaks);
    compare(&mesh, &values, case, &mut rng, |view| {
        PowerSort::new(&mesh)
            .unwrap()
            .order(view, SortDirection::FrontToBack)
            .unwrap()
            .cells
    })
}

/// The field of the property tests. Values on a 0.05 grid (`on_breaks`) put vertices exactly
/// on the breaks, where rounding along a ray can dip below a band's lower end inside a cell
/// that does not.
fn field(points: &[DVec3], on_breaks: bool) -> Vec<f64> {
    points
        .iter()
        .map(|p| 1.2 * (-p.length_squared()).exp())
        .map(|v| {
            if on_breaks {
                (v * 20.0).round() / 20.0
            } else {
                v
            }
        })
        .collect()
}

/// The same as [`fused_equals_general`] on a rectilinear lattice of boxes (trilinear field)
/// with random, uneven spacing along each axis, some axes running backwards, in the lattice's
/// own order.
fn fused_equals_general_lattice(seed: u64, on_breaks: bool, case: &Case) -> Result<(), String> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let axes: [Vec<f64>; 3] = std::array::from_fn(|_| {
        let n = rng.gen_range(3..9);
        let mut c: Vec<f64> = (0..n).map(|_| rng.gen_range(-1.0..1.0)).collect();
        // Ends near ±1, so that an eye inside (at 0.3 from the centre) is inside the lattice
        // and sees cells (a soak found random spans that left it outside, looking away).
        c.push(rng.gen_range(-1.0..-0.8));
        c.push(rng.gen_range(0.8..1.0));
        c.sort_by(f64::total_cmp);
        c.dedup();
        if rng.gen_bool(0.3) {
            c.reverse();
        }
        c
    });
    let mesh = CellMesh::lattice(axes).map_err(|e| e.to_string())?;
    let values = field(mesh.points(), on_breaks);
    compare(&mesh, &values, case, &mut rng, |view| {
        lattice_order(
            mesh.lattice_cells().unwrap(),
            view,
            SortDirection::FrontToBack,
        )
        .unwrap()
    })
}

/// What a property case draws besides the mesh.
#[derive(Clone, Copy, Debug)]
struct Case {
    layout: u8,
    mixture: bool,
    ortho: bool,
    inside: bool,
    termination: f64,
    /// 0: none; 1: one translucent contour; 2: one glass contour; 3: two contours.
    contours: u8,
}

prop_compose! {
    /// Every [`Case`]: one band or two (contiguous or with a gap), constant colours or the
    /// mixture option, perspective or orthographic, the eye inside or outside, three
    /// termination thresholds, no contours or one of three kinds.
    fn any_case()(
        layout in 0u8..3,
        mixture in any::<bool>(),
        ortho in any::<bool>(),
        inside in any::<bool>(),
        termination in prop_oneof![Just(0.0), Just(1e-4), Just(0.3)],
        contours in 0u8..4,
    ) -> Case {
        Case { layout, mixture, ortho, inside, termination, contours }
    }
}

/// The contour surfaces of [`Case::contours`], at values inside the first band.
fn contours(kind: u8) -> Surfaces {
    let translucent = Contour::new(0.55, [0.9, 0.8, 0.3], Transparency::Opacity(0.6));
    let glass = Contour::new(0.65, [0.3, 0.8, 0.9], Transparency::Glass(2.0));
    let list = match kind {
        1 => vec![translucent],
        2 => vec![glass],
        3 => vec![translucent, glass],
        _ => return Surfaces::none(),
    };
    Surfaces::new(list, vec![], vec![], [0.0, 1.2]).unwrap()
}

/// Renders `mesh` for a random view of `case` with the fused kernels and without, and
/// compares the bits (within 1e-12 with contours: see the end).
fn compare<M: ConvexCells>(
    mesh: &M,
    values: &[f64],
    case: &Case,
    rng: &mut ChaCha8Rng,
    order_for: impl Fn(&View) -> Vec<u32>,
) -> Result<(), String> {
    let Case {
        layout,
        mixture,
        ortho,
        inside,
        termination,
        contours: contour_kind,
    } = *case;
    let dir = DVec3::new(
        rng.gen_range(-1.0..1.0),
        rng.gen_range(-1.0..1.0),
        rng.gen_range(-1.0..1.0),
    )
    .normalize_or(DVec3::X);
    let eye = if inside && !ortho {
        dir * 0.3
    } else {
        dir * 4.0
    };
    let projection = if ortho {
        Projection::Orthographic { height: 2.5 }
    } else {
        Projection::Perspective {
            fov_y_degrees: if inside { 90.0 } else { 40.0 },
        }
    };
    let target = if inside && !ortho {
        eye - dir
    } else {
        DVec3::ZERO
    };
    let cam = Camera::new(eye, target, DVec3::Z, projection, 70, 50).unwrap();
    let view = if ortho {
        View::orthographic(cam.forward())
    } else {
        View::perspective(eye)
    }
    .unwrap();
    let order = order_for(&view);
    let mode = if mixture {
        ColorMode::Mixture
    } else {
        ColorMode::Constant
    };
    let tf = transfer(layout, mode);
    let options = RenderOptions {
        termination,
        tile_size: 16,
        ..RenderOptions::default()
    };
    let _guard = LOCK
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let surfaces = contours(contour_kind);
    // The field's own gradient at the vertices: 1.2·exp(−|p|²) has gradient −2p·f.
    let gradients: Vec<DVec3> = mesh
        .points()
        .iter()
        .map(|&p| -2.0 * p * 1.2 * (-p.length_squared()).exp())
        .collect();
    let look = Appearance {
        transfer: &tf,
        surfaces: &surfaces,
        gradients: Some(&gradients),
    };
    let draw = || render_appearance(mesh, values, &order, &cam, &look, &options, None);
    FUSED_OFF.store(false, std::sync::atomic::Ordering::Relaxed);
    let fused = draw().unwrap();
    FUSED_OFF.store(true, std::sync::atomic::Ordering::Relaxed);
    let general = draw();
    FUSED_OFF.store(false, std::sync::atomic::Ordering::Relaxed);
    let general = general.unwrap();
    if fused.stats.fragments == 0 {
        return Err("no fragments".into());
    }
    if fused.stats.fragments != general.stats.fragments {
        return Err(format!(
            "fragments {} vs {}",
            fused.stats.fragments, general.stats.fragments
        ));
    }
    if contour_kind == 0 {
        images_equal(&fused.image, &general.image)
    } else {
        // With contours the general path composites each layered cell's pixel as one segment,
        // while the fused route adds its depth to the pixel's run: the same integral, rounded
        // in another order.
        images_close(&fused.image, &general.image, 1e-12)
    }
}

fn images_close(a: &Image, b: &Image, tol: f64) -> Result<(), String> {
    for j in 0..a.height() {
        for i in 0..a.width() {
            let (ca, cb) = (a.color(i, j), b.color(i, j));
            let (ta, tb) = (a.transmittance(i, j), b.transmittance(i, j));
            for k in 0..3 {
                if (ca[k] - cb[k]).abs() > tol || (ta[k] - tb[k]).abs() > tol {
                    return Err(format!(
                        "pixel ({i}, {j}) channel {k}: fused {:?}/{:?}, general {:?}/{:?}",
                        ca, ta, cb, tb
                    ));
                }
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(tetcloud_testkit::proptest_config(48, 0x5eed_f00d))]

    /// Random Delaunay meshes and views (outside and inside the hull, perspective and
    /// orthographic), one band or two (contiguous or with a gap), constant colours (depth
    /// runs) or the mixture option (direct compositing), with cells inside, across the lower
    /// boundary of, between and above the bands: the fused image is bitwise the general one.
    #[test]
    fn fused_kernel_matches_general_path(
        seed in any::<u64>(),
        on_breaks in any::<bool>(),
        case in any_case(),
    ) {
        fused_equals_general(seed, on_breaks, &case).map_err(TestCaseError::fail)?;
    }

    /// The same on lattices of boxes: the box lane kernels ([`crate::rays::SmallBox`]) give
    /// the general path's bits, and boxes holding contours, split into five tetrahedra, take
    /// the tetrahedra's fused route.
    #[test]
    fn fused_box_kernel_matches_general_path(
        seed in any::<u64>(),
        on_breaks in any::<bool>(),
        case in any_case(),
    ) {
        fused_equals_general_lattice(seed, on_breaks, &case).map_err(TestCaseError::fail)?;
    }
}

/// Found by a 600-case soak (seeds 7 and 99): with the mixture option, a piece of the lower
/// of two contiguous bands that reaches the break exactly is integrated by `integrate_band`
/// on the general path (it is sliced, into one piece), not by the band kernel.
#[test]
fn two_bands_mixture_piece_touching_the_break() {
    for (seed, ortho, inside) in [
        (11_001_119_887_353_482_356, false, true),
        (2_473_795_752_540_114_040, true, false),
    ] {
        let case = Case {
            layout: 1,
            mixture: true,
            ortho,
            inside,
            termination: 0.0,
            contours: 0,
        };
        fused_equals_general(seed, true, &case).unwrap();
    }
}

/// Found by a sweep of lattice cases with vertex values on the isovalue: a split box's
/// tetrahedron whose corners all lie at or above the level (one face on it) saw `f` from its
/// own field round to just below the level at that face and drew a second layer there (the
/// general path; the fused route, and the same tetrahedra as a tet mesh, drew one). Cells
/// now slice at their own levels only: translucent (seed 29) and glass (seed 16).
#[test]
fn split_box_face_on_the_isovalue_is_one_layer() {
    for (seed, ortho, contours) in [(29, false, 1), (16, true, 2), (17, false, 3)] {
        let case = Case {
            layout: 0,
            mixture: false,
            ortho,
            inside: false,
            termination: 0.0,
            contours,
        };
        fused_equals_general_lattice(seed, true, &case).unwrap();
    }
}
