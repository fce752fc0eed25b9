//! A warning instead of a silent black picture: when almost nothing was drawn, say so, with
//! the likely cause and the option that fixes it.
//!
//! "Almost nothing" is fewer than [`MIN_COVERED`] of the pixels reaching alpha `1/255` (one
//! step of an 8-bit PNG) in the rendered frame, before annotations. The causes are told apart
//! from the frame's counters and the camera, in this order:
//!
//! 1. **the camera looks away**: (nearly) every cell is outside the view;
//! 2. **the data is thinner than a pixel**: its bounding box projects to a sliver less than
//!    [`THIN_PIXELS`] pixels thick (the silhouette's area over its longest diagonal);
//! 3. **the transfer function makes (nearly) every cell transparent**, or the values have a
//!    heavy tail and were mapped linearly (the ramp then spends itself on the peaks);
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

/// The thickness and the length in pixels of the box `lo..hi` as projected (its silhouette's
/// area over its longest diagonal), if every corner is in front of the eye.
fn projected_extent(camera: &Camera, lo: DVec3, hi: DVec3) -> Option<[f64; 2]> {
    let mut pts = Vec::with_capacity(8);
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
        pts.push(camera.camera_to_screen(cam));
    }
    // Convex hull (monotone chain), then its area by the shoelace formula.
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut hull: Vec<[f64; 2]> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    let n = hull.len();
    let area = (0..n)
        .map(|i| {
            let (a, b) = (hull[i], hull[(i + 1) % n]);
            a[0] * b[1] - a[1] * b[0]
        })
        .sum::<f64>()
        .abs()
        / 2.0;
    let mut length = 0.0f64;
    for a in &pts {
        for b in &pts {
            length = length.max((a[0] - b[0]).hypot(a[1] - b[1]));
        }
    }
    Some([area / length.max(1e-12), length])
}

/// What the caller knows about how to fix a transparent frame.
pub struct Hints<'a> {
    /// The world box of the data.
    pub world_lo: DVec3,
    /// Upper corner.
    pub world_hi: DVec3,
    /// What would make the transfer function show more in general.
    pub transfer_fix: &'a str,
    /// A value mapping that would show more (the values have a heavy tail but were mapped
    /// linearly), if the caller sees one.
    pub mapping_fix: Option<&'a str>,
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
    } else if let Some(fix) = h.mapping_fix {
        format!(
            "Likely cause: the transfer function leaves almost every cell (nearly) transparent: {fix}."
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{DataSummary, Framing, SceneFile};

    #[test]
    fn a_tall_thin_box_projects_thinner_than_a_pixel() {
        let (lo, hi) = (
            DVec3::new(-89.0, 28.0, 0.0),
            DVec3::new(-86.7, 29.25, 1594.0),
        );
        let data = DataSummary {
            lo,
            hi,
            values: &[],
        };
        let cam = SceneFile::default()
            .resolve_camera(&data, &Framing::default())
            .unwrap();
        let e = projected_extent(&cam, lo, hi).unwrap();
        assert!(e[0] < THIN_PIXELS && e[1] > 400.0, "{e:?}");
        // With the legend's strip reserved the box leans, but it is just as thin.
        let framing = Framing {
            reserve_right: 0.3,
            ..Framing::default()
        };
        let cam = SceneFile::default()
            .resolve_camera(&data, &framing)
            .unwrap();
        let e = projected_extent(&cam, lo, hi).unwrap();
        assert!(e[0] < THIN_PIXELS && e[1] > 300.0, "{e:?}");
        // A cube is not thin.
        let (lo, hi) = (DVec3::ZERO, DVec3::ONE);
        let data = DataSummary {
            lo,
            hi,
            values: &[],
        };
        let cam = SceneFile::default()
            .resolve_camera(&data, &Framing::default())
            .unwrap();
        assert!(projected_extent(&cam, lo, hi).unwrap()[0] > 100.0);
    }
}
