//! The scene's contours, lights and clip planes as the renderer takes them (shared by
//! `tetcloud render` and the Python package, so both draw the same surfaces).

use tetcloud_render::{ClipPlane, Contour, Light, Surfaces, Transparency};

use crate::mapping::ValueMap;
use crate::scene::{self, SurfaceKind};

/// The renderer's surfaces for a resolved scene; `range` is the data's value range (the
/// caps' colour map).
///
/// # Errors
/// When the renderer refuses them (two contours at one value, too many clip planes).
pub fn surfaces(scene: &scene::Scene, range: [f64; 2]) -> anyhow::Result<Surfaces> {
    build(scene, range, &|v| v)
}

/// [`surfaces`] for a renderer that draws values mapped by `map` (`--scale-values log`, …):
/// each contour's value is mapped too, and the caps' colour map spans the `mapped` values.
///
/// # Errors
/// As [`surfaces`].
pub fn surfaces_mapped(
    scene: &scene::Scene,
    map: &ValueMap,
    mapped: &[f64],
) -> anyhow::Result<Surfaces> {
    let range = mapped
        .iter()
        .fold([f64::INFINITY, f64::NEG_INFINITY], |[a, b], &v| {
            [a.min(v), b.max(v)]
        });
    build(scene, range, &|v| map.forward(v))
}

/// The surfaces with contour values through `forward`; a degenerate `range` (empty, or one
/// value) gets a unit-wide cap colour map.
fn build(
    scene: &scene::Scene,
    range: [f64; 2],
    forward: &dyn Fn(f64) -> f64,
) -> anyhow::Result<Surfaces> {
    let contours = scene
        .contours
        .iter()
        .map(|c| Contour {
            value: forward(c.value),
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
