//! The scene-file parser on arbitrary text ([`check`]): `parse`, `check` and `resolve` on a
//! small fixed data set, then a frame of that data with the resolved scene.

use std::sync::OnceLock;

use tetcloud_cli::scene::{self, DataSummary};
use tetcloud_geom::{DVec3, TetMesh};

use crate::frame::{checked_order, render_checked, view_of};

/// The data every scene is resolved against: the unit cube's corners and centre, `f = x +
/// y/2 + z/4`, tetrahedralized.
pub struct Data {
    /// The mesh.
    pub mesh: TetMesh,
    /// One value per mesh vertex.
    pub values: Vec<f64>,
}

/// The fixed data set (built once).
///
/// # Panics
/// Never: the points are fixed.
pub fn data() -> &'static Data {
    static DATA: OnceLock<Data> = OnceLock::new();
    DATA.get_or_init(|| {
        let mut points: Vec<DVec3> = (0..8)
            .map(|k| DVec3::new(f64::from(k & 1), f64::from((k >> 1) & 1), f64::from(k >> 2)))
            .collect();
        points.push(DVec3::splat(0.5));
        let tri = tetcloud_delaunay::triangulate(points).expect("the cube triangulates");
        let values = tri
            .mesh
            .points
            .iter()
            .map(|p| p.x + 0.5 * p.y + 0.25 * p.z)
            .collect();
        Data {
            mesh: tri.mesh,
            values,
        }
    })
}

/// The largest image the check renders (the scene's size is kept in the camera it resolves,
/// but the frame is drawn at most this many pixels each way).
pub const MAX_PIXELS: u32 = 8;

/// Parses `data` as scene text (lossy UTF-8) and checks: `check` fails exactly when the
/// data-independent part is invalid, so a scene `check` refuses never resolves and one that
/// resolves passes `check`; a resolved scene is accepted by the renderer as it is (every key
/// either takes effect or is an error) and renders a finite image.
///
/// # Panics
/// When a property fails: that is a bug.
pub fn check(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let Ok(file) = scene::parse(&text) else {
        return;
    };
    let checked = file.check();
    let d = self::data();
    let (lo, hi) = (DVec3::ZERO, DVec3::ONE);
    let resolved = file.resolve(&DataSummary {
        lo,
        hi,
        values: &d.values,
    });
    let scene = match (checked, resolved) {
        (Ok(()), Ok(scene)) => scene,
        (Err(_), Err(_)) => return,
        (Ok(()), Err(e)) => {
            // Only the data-dependent part (camera framing, default transfer) may fail here.
            let message = format!("{e:#}");
            assert!(
                message.contains("camera"),
                "check passed, resolve failed: {message}"
            );
            return;
        }
        (Err(e), Ok(_)) => panic!("check failed but resolve passed: {e:#}"),
    };
    assert!((1..=scene::MAX_SAMPLES).contains(&scene.samples));
    // Built by the command line's own code, so the check covers what `tetcloud render` does.
    let surfaces = tetcloud_cli::surfaces::surfaces(&scene, [0.0, 1.75])
        .expect("the scene's surfaces were checked");
    let cam = &scene.camera;
    let camera = cam
        .with_size(cam.width().min(MAX_PIXELS), cam.height().min(MAX_PIXELS))
        .expect("a smaller size is valid");
    let order = checked_order(&d.mesh, &view_of(&camera));
    let gradients = tetcloud_gradient::vertex_gradients(
        &d.mesh,
        &d.values,
        tetcloud_gradient::Estimator::default(),
    )
    .expect("the data's gradients");
    let samples = scene.samples.min(2);
    if let Err(e) = render_checked(
        &d.mesh,
        &d.values,
        &order,
        &camera,
        &scene.transfer,
        &surfaces,
        Some(&gradients),
        samples,
    ) {
        panic!("a resolved scene does not render: {e}");
    }
}
