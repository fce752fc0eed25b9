//! Ordering and rendering a mesh for a camera, with the exact checks: the visibility order
//! verified face by face, the image finite.

use tetcloud_geom::{DVec3, TetMesh};
use tetcloud_order::{check_order, PowerSort, SortDirection, View};
use tetcloud_render::{
    render_appearance, Appearance, Camera, Image, Projection, RenderError, RenderOptions, Surfaces,
    TransferFunction,
};

/// The view the visibility order needs for `camera`.
///
/// # Panics
/// When a valid camera gives an invalid view (a bug).
#[must_use]
pub fn view_of(camera: &Camera) -> View {
    match camera.projection() {
        Projection::Perspective { .. } => View::perspective(camera.eye()),
        Projection::Orthographic { .. } => View::orthographic(camera.forward()),
    }
    .expect("a valid camera gives a valid view")
}

/// The exact front-to-back order of a Delaunay `mesh` for `view`, checked face by face.
///
/// # Panics
/// When the power sort fails or its order violates a face (bugs).
#[must_use]
pub fn checked_order(mesh: &TetMesh, view: &View) -> Vec<u32> {
    let sorter = PowerSort::new(mesh).expect("a Delaunay mesh has a power sort");
    let order = sorter
        .order(view, SortDirection::FrontToBack)
        .expect("a Delaunay mesh has a visibility order for every valid view");
    check_order(mesh, view, &order.cells, SortDirection::FrontToBack)
        .expect("the power sort's order respects every face");
    order.cells
}

/// Renders and checks that every pixel is finite, alpha in `[0, 1]`, colour non-negative.
///
/// # Errors
/// The renderer's error, for the caller to judge.
///
/// # Panics
/// When the image is not finite (a bug).
#[allow(clippy::too_many_arguments)]
pub fn render_checked(
    mesh: &TetMesh,
    values: &[f64],
    order: &[u32],
    camera: &Camera,
    transfer: &TransferFunction,
    surfaces: &Surfaces,
    gradients: Option<&[DVec3]>,
    samples: u32,
) -> Result<Image, RenderError> {
    let look = Appearance {
        transfer,
        surfaces,
        gradients,
    };
    let options = RenderOptions {
        samples,
        ..RenderOptions::default()
    };
    let out = render_appearance(mesh, values, order, camera, &look, &options, None)?;
    check_image(&out.image);
    Ok(out.image)
}

/// Every pixel finite, alpha in `[0, 1]`, colour and transmittance non-negative.
///
/// # Panics
/// When a pixel is not.
pub fn check_image(image: &Image) {
    for j in 0..image.height() {
        for i in 0..image.width() {
            let c = image.color(i, j);
            let t = image.transmittance(i, j);
            let a = image.alpha(i, j);
            assert!(
                c.iter().all(|x| x.is_finite() && *x >= 0.0)
                    && t.iter().all(|x| (0.0..=1.0).contains(x)),
                "pixel ({i}, {j}): colour {c:?}, transmittance {t:?}"
            );
            assert!((0.0..=1.0).contains(&a), "pixel ({i}, {j}): alpha {a}");
        }
    }
}
