//! The scene's contours, lights and clip planes as the renderer takes them (shared by
//! `tetcloud render` and the Python package, so both draw the same surfaces).

use tetcloud_render::{ClipPlane, Contour, Light, Surfaces, Transparency};

use crate::scene::{self, SurfaceKind};

/// The renderer's surfaces for a resolved scene; `range` is the data's value range (the
/// caps' colour map).
///
/// # Errors
/// When the renderer refuses them (two contours at one value, too many clip planes).
pub fn surfaces(scene: &scene::Scene, range: [f64; 2]) -> anyhow::Result<Surfaces> {
    let contours = scene
        .contours
        .iter()
        .map(|c| Contour {
            value: c.value,
            color: c.color,
            transparency: match c.surface {
                SurfaceKind::Opacity(a) => Transparency::Opacity(a),
                SurfaceKind::Glass(k) => Transparency::Glass(k),
            },
            ka: c.ka,
            kd: c.kd,
            ks: c.ks,
            shininess: c.shininess,
        })
        .collect();
    let lights = scene
        .lights
        .iter()
        .map(|l| Light {
            direction: l.direction,
            color: l.color,
        })
        .collect();
    let clips = scene
        .clips
        .iter()
        .map(|c| ClipPlane {
            point: c.point,
            normal: c.normal,
            cap: c.cap,
        })
        .collect();
    let cap_range = if range[0] < range[1] {
        range
    } else if range[0].is_finite() {
        [range[0] - 0.5, range[0] + 0.5]
    } else {
        [0.0, 1.0]
    };
    Ok(Surfaces::new(contours, lights, clips, cap_range)?)
}
