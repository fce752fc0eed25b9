//! Scenes shared by the demo example and the tests (included by path): a synthetic gradient
//! and a real render of the paper's torus field, both with their legend and axes.

// Each includer uses only some of these.
#![allow(dead_code)]

use image::{Rgba, RgbaImage};
use tetcloud_annotate::{Annotations, Axes, Legend, LegendBand, Scale};
use tetcloud_geom::DVec3;
use tetcloud_order::{PowerSort, SortDirection, View};
use tetcloud_render::{
    render, Background, Band, Camera, ColorMode, Projection, RenderOptions, TransferFunction,
};

/// The eye of both scenes (the paper scene's view, a little higher).
pub const EYE: DVec3 = DVec3::new(3.9, -5.6, 3.4);

/// A `size²` perspective camera at [`EYE`] looking at the origin, z up.
pub fn camera(size: u32) -> Camera {
    Camera::new(
        EYE,
        DVec3::ZERO,
        DVec3::Z,
        Projection::Perspective {
            fov_y_degrees: 32.0,
        },
        size,
        size,
    )
    .expect("valid camera")
}

/// The default-like palette of the command line: deep red → orange → pale yellow.
pub const PALETTE: [[f64; 3]; 5] = [
    [0.25, 0.02, 0.10],
    [0.75, 0.12, 0.10],
    [1.0, 0.45, 0.08],
    [1.0, 0.78, 0.30],
    [1.0, 0.97, 0.80],
];

/// Four mixture bands over `[lo, hi)` with density rising from 0 to 1.
pub fn transfer(lo: f64, hi: f64, density_scale: f64) -> TransferFunction {
    let n = PALETTE.len() - 1;
    let bands = (0..n)
        .map(|k| {
            let a = lo + (hi - lo) * k as f64 / n as f64;
            let b = lo + (hi - lo) * (k + 1) as f64 / n as f64;
            Band {
                range: [a, b],
                color: PALETTE[k],
                color_hi: Some(PALETTE[k + 1]),
                density: [k as f64 / n as f64, (k + 1) as f64 / n as f64],
                sigma: None,
            }
        })
        .collect();
    TransferFunction::new(bands, density_scale, ColorMode::Mixture).expect("valid bands")
}

/// A synthetic background: a dark blue-grey vertical gradient with a bright orange-to-white
/// glow off centre, reaching under where the legend and the axis labels go.
pub fn gradient(size: u32) -> RgbaImage {
    let s = f64::from(size.max(1));
    RgbaImage::from_fn(size, size, |i, j| {
        let (x, y) = ((f64::from(i) + 0.5) / s, (f64::from(j) + 0.5) / s);
        let glow = (-((x - 0.62).powi(2) + (y - 0.5).powi(2)) / 0.07).exp();
        let base = [0.02 + 0.03 * y, 0.025 + 0.03 * y, 0.05 + 0.05 * y];
        let hot = [1.0, 0.55 + 0.45 * glow, 0.15 + 0.8 * glow * glow];
        let c: Vec<u8> = (0..3)
            .map(|k| {
                let lin = base[k] * (1.0 - glow) + hot[k] * glow;
                (srgb(lin) * 255.0).round() as u8
            })
            .collect();
        Rgba([c[0], c[1], c[2], 255])
    })
}

fn srgb(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

/// The annotations of the gradient scene: a temperature legend (four mixture bands over
/// `[0.2, 1.0)` on a bar spanning `[0, 1]`, a contour at 0.6) and the `[-1, 1]³` box.
pub fn gradient_annotations() -> Annotations {
    let mut legend = Legend::new("temperature", Scale::Linear).with_range(0.0, 1.0);
    for k in 0..4 {
        let (a, b) = (0.2 + 0.2 * k as f64, 0.4 + 0.2 * k as f64);
        legend = legend.with_band(
            LegendBand::new(a, b, PALETTE[k])
                .with_color_hi(PALETTE[k + 1])
                .with_opacity(k as f64 / 4.0, (k + 1) as f64 / 4.0),
        );
    }
    let legend = legend.with_contour(0.6, [0.55, 0.8, 1.0]);
    let axes = Axes::new(DVec3::splat(-1.0), DVec3::splat(1.0));
    Annotations::new().with_legend(legend).with_axes(axes)
}

/// The paper's torus field.
pub fn torus(p: DVec3) -> f64 {
    let d2 = ((p.x * p.x + p.y * p.y).sqrt() - 0.5).powi(2) + p.z * p.z;
    (-d2 / 0.1).exp()
}

/// The torus field on a 17³ lattice over `[-1, 1]³`, rendered at `size²` over black with the
/// bands of [`transfer`] over `[0.1, 1.0)`; the sRGB image, as the PNG would hold it.
pub fn torus_frame(size: u32) -> RgbaImage {
    let n = 17;
    let g: Vec<f64> = (0..n)
        .map(|i| -1.0 + 2.0 * f64::from(i) / f64::from(n - 1))
        .collect();
    let mut pts = Vec::new();
    for &x in &g {
        for &y in &g {
            for &z in &g {
                pts.push(DVec3::new(x, y, z));
            }
        }
    }
    let mesh = tetcloud_delaunay::triangulate(pts)
        .expect("lattice triangulates")
        .mesh;
    let values: Vec<f64> = mesh.points.iter().map(|&p| torus(p)).collect();
    let order = PowerSort::new(&mesh)
        .expect("power sort")
        .order(
            &View::perspective(EYE).expect("view"),
            SortDirection::FrontToBack,
        )
        .expect("order")
        .cells;
    let cam = camera(size);
    let tf = transfer(0.1, 1.0 + 1e-9, 3.0);
    let out = render(&mesh, &values, &order, &cam, &tf, &RenderOptions::default()).expect("render");
    let rgb = out.image.to_srgb8(&Background::Color([0.0; 3]));
    RgbaImage::from_fn(size, size, |i, j| {
        let k = 3 * (j as usize * size as usize + i as usize);
        Rgba([rgb[k], rgb[k + 1], rgb[k + 2], 255])
    })
}

/// The annotations of the torus scene: the legend of its transfer function (bar over `[0, 1]`,
/// contour at 0.5) and the box with named axes.
pub fn torus_annotations() -> Annotations {
    let tf = transfer(0.1, 1.0 + 1e-9, 3.0);
    let legend = Legend::from_transfer("torus field", &tf, Scale::Linear)
        .with_range(0.0, 1.0)
        .with_contour(0.5, [0.6, 0.85, 1.0]);
    let axes = Axes::new(DVec3::splat(-1.0), DVec3::splat(1.0)).with_names("x_m", "y_m", "z_m");
    Annotations::new().with_legend(legend).with_axes(axes)
}
