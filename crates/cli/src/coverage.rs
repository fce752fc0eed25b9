//! A warning instead of a silent black picture: when almost nothing was drawn, say so, with
//! the likely cause and the option that fixes it.
//!
//! "Almost nothing" is fewer than [`MIN_COVERED`] of the pixels reaching alpha `1/255` (one
//! step of an 8-bit PNG) in the rendered frame, before annotations. The causes are told apart
//! from the frame's counters and the camera, in this order:
//!
//! 1. **the camera looks away**: (nearly) every cell is outside the view;
//! 2. **the data is thinner than a pixel**: its bounding box projects to less than
//!    [`THIN_PIXELS`] pixels across in one direction;
//! 3. **the transfer function makes (nearly) every cell transparent**;
//! 4. otherwise **the cloud is too faint** for its density scale.

use tetcloud_geom::DVec3;
use tetcloud_render::{Camera, Image, RenderStats};

/// The share of pixels below which a frame counts as empty.
pub const MIN_COVERED: f64 = 0.005;
/// A box that projects to fewer pixels than this across is "thinner than a pixel" (a few
/// pixels' worth of cells is as good as nothing).
pub const THIN_PIXELS: f64 = 3.0;

/// The share of pixels with alpha ≥ 1/255.
#[must_use]
pub fn covered_share(image: &Image) -> f64 {
    let (w, h) = (image.width(), image.height());
    let mut n = 0u64;
    for j in 0..h {
        for i in 0..w {
            if image.alpha(i, j) >= 1.0 / 255.0 {
                n += 1;
            }
        }
    }
    n as f64 / (f64::from(w) * f64::from(h)).max(1.0)
}

/// The projected extent `[width, height]` in pixels of the box `lo..hi`, if every corner is
/// in front of the eye.
fn projected_extent(camera: &Camera, lo: DVec3, hi: DVec3) -> Option<[f64; 2]> {
    let (mut a, mut b) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for k in 0..8 {
        let c = DVec3::new(
            if k & 1 == 0 { lo.x } else { hi.x },
            if k & 2 == 0 { lo.y } else { hi.y },
            if k & 4 == 0 { lo.z } else { hi.z },
        );
        let cam = camera.world_to_camera(c);
        if camera.is_perspective() && cam.z <= 0.0 {
            return None;
        }
        let s = camera.camera_to_screen(cam);
        for d in 0..2 {
            a[d] = a[d].min(s[d]);
            b[d] = b[d].max(s[d]);
        }
    }
    Some([b[0] - a[0], b[1] - a[1]])
}

/// What the caller knows about how to fix a transparent frame.
pub struct Hints<'a> {
    /// The world box of the data.
    pub world_lo: DVec3,
    /// Upper corner.
    pub world_hi: DVec3,
    /// An option that would make the transfer function show more (say a log mapping), if
    /// the caller sees one.
    pub transfer_fix: &'a str,
    /// The density scale.
    pub density_scale: f64,
}

/// The warning for a frame with almost nothing drawn, or `None`.
#[must_use]
pub fn check(image: &Image, stats: &RenderStats, camera: &Camera, h: &Hints<'_>) -> Option<String> {
    let share = covered_share(image);
    if share >= MIN_COVERED {
        return None;
    }
    let head = format!(
        "almost nothing was drawn: {:.2}% of the pixels reach alpha 1/255 (fewer than {}%).",
        share * 100.0,
        MIN_COVERED * 100.0
    );
    let cells = stats.cells.max(1) as f64;
    let cause = if stats.culled_outside as f64 >= 0.99 * cells {
        format!(
            "Likely cause: the camera is looking away from the data ({} of {} cells are outside the view); aim [camera] target at the data (its box is {} to {}) or leave eye and target out of the scene for the default view.",
            stats.culled_outside, stats.cells, fmt(h.world_lo), fmt(h.world_hi)
        )
    } else if let Some(e) =
        projected_extent(camera, h.world_lo, h.world_hi).filter(|e| e[0].min(e[1]) < THIN_PIXELS)
    {
        format!(
            "Likely cause: the data is thinner than a pixel in this view (its box projects to {:.1} x {:.1} pixels); --scale SX,SY,SZ stretches the thin axis (or --geo for longitude/latitude degrees).",
            e[0], e[1]
        )
    } else if stats.culled_transparent as f64 >= 0.9 * cells {
        format!(
            "Likely cause: the transfer function makes almost every cell transparent ({} of {} cells); {}.",
            stats.culled_transparent, stats.cells, h.transfer_fix
        )
    } else {
        format!(
            "Likely cause: the cloud is too faint at [cloud] density_scale = {:.3e} per world unit; raise it in a scene file.",
            h.density_scale
        )
    };
    Some(format!("{head} {cause}"))
}

fn fmt(p: DVec3) -> String {
    format!(
        "({}, {}, {})",
        crate::mapping::short(p.x),
        crate::mapping::short(p.y),
        crate::mapping::short(p.z)
    )
}
