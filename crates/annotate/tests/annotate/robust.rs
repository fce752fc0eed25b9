//! Inputs that must not panic: empty and tiny images, NaN and infinite numbers, empty or
//! degenerate descriptions, extreme ranges, odd cameras and sizes.

use image::{Rgba, RgbaImage};
use tetcloud_annotate::{
    annotate, Annotations, Axes, LabelKind, Legend, LegendBand, LegendContour, Scale, Style,
};
use tetcloud_geom::DVec3;
use tetcloud_render::{Camera, Projection};

fn camera(w: u32, h: u32) -> Camera {
    Camera::new(
        DVec3::new(4.0, -5.5, 3.3),
        DVec3::ZERO,
        DVec3::Z,
        Projection::Perspective {
            fov_y_degrees: 30.0,
        },
        w,
        h,
    )
    .unwrap()
}

fn full_spec() -> Annotations {
    Annotations::new()
        .with_legend(
            Legend::new("value", Scale::Linear)
                .with_band(LegendBand::new(0.0, 1.0, [1.0, 0.5, 0.2]))
                .with_contour(0.5, [1.0; 3]),
        )
        .with_axes(Axes::new(DVec3::splat(-1.0), DVec3::splat(1.0)))
}

#[test]
fn empty_and_tiny_images() {
    for (w, h) in [(0, 0), (0, 7), (7, 0)] {
        let mut img = RgbaImage::new(w, h);
        let drawn = annotate(&mut img, &camera(16, 16), &full_spec());
        assert!(drawn.labels.is_empty() && drawn.legend_bar.is_none());
    }
    for (w, h) in [(1, 1), (3, 7), (40, 40), (64, 16), (16, 300), (2000, 3)] {
        let mut img = RgbaImage::from_pixel(w, h, Rgba([0, 0, 0, 255]));
        let drawn = annotate(&mut img, &camera(w, h), &full_spec());
        for l in &drawn.labels {
            assert!(
                l.rect.x0 >= 0.0 && l.rect.x1 <= f64::from(w),
                "{w}x{h}: {l:?}"
            );
            assert!(
                l.rect.y0 >= 0.0 && l.rect.y1 <= f64::from(h),
                "{w}x{h}: {l:?}"
            );
        }
        if w < 100 || h < 100 {
            assert!(drawn.legend_bar.is_none(), "{w}x{h}: no room for a legend");
        }
    }
}

#[test]
fn nan_and_infinite_legends() {
    let bad = [
        Legend::new("nan range", Scale::Linear).with_range(f64::NAN, 1.0),
        Legend::new("no bands", Scale::Log),
        Legend::new("", Scale::Linear).with_range(0.0, 1.0),
        Legend::new("nan bands", Scale::Linear).with_band(LegendBand {
            lo: f64::NAN,
            hi: f64::INFINITY,
            color_lo: [f64::NAN; 3],
            color_hi: [f64::INFINITY; 3],
            opacity_lo: f64::NAN,
            opacity_hi: -3.0,
        }),
        Legend::new("nan colours", Scale::Linear).with_band(LegendBand {
            lo: 0.0,
            hi: 1.0,
            color_lo: [f64::NAN, -1.0, 7.0],
            color_hi: [f64::NEG_INFINITY; 3],
            opacity_lo: f64::NAN,
            opacity_hi: f64::INFINITY,
        }),
        Legend::new("contours only", Scale::Linear)
            .with_contour(f64::NAN, [1.0; 3])
            .with_contour(2.0, [f64::NAN; 3]),
        Legend::new("one value", Scale::Linear).with_band(LegendBand::new(5.0, 5.0, [1.0; 3])),
        Legend::new("huge", Scale::Linear)
            .with_band(LegendBand::new(-f64::MAX, f64::MAX, [1.0; 3]))
            .with_contour(1e307, [1.0; 3]),
        Legend::new("tiny", Scale::Linear).with_band(LegendBand::new(
            1.0,
            1.0 + 4.0 * f64::EPSILON,
            [1.0; 3],
        )),
        Legend::new("subnormal", Scale::Log).with_band(LegendBand::new(0.0, 1e-310, [1.0; 3])),
        Legend::new("log of negatives", Scale::Log)
            .with_band(LegendBand::new(-5.0, -1.0, [1.0; 3])),
        Legend::new(
            "symlog nan",
            Scale::SymLog {
                linthresh: f64::NAN,
            },
        )
        .with_band(LegendBand::new(-1e6, 1e6, [1.0; 3])),
        Legend::new("symlog tiny threshold", Scale::SymLog { linthresh: 1e-300 })
            .with_band(LegendBand::new(-1e300, 1e300, [1.0; 3])),
        Legend {
            title: "a very long title that cannot possibly fit beside the bar of the legend".into(),
            scale: Scale::Linear,
            range: Some([f64::INFINITY, 0.0]),
            bands: vec![LegendBand::new(0.0, 1.0, [1.0; 3])],
            contours: vec![LegendContour {
                value: 0.5,
                color: [1.0; 3],
            }],
        },
    ];
    for legend in bad {
        let what = legend.title.clone();
        let mut img = RgbaImage::from_pixel(512, 512, Rgba([0, 0, 0, 255]));
        let drawn = annotate(
            &mut img,
            &camera(512, 512),
            &Annotations::new().with_legend(legend),
        );
        for l in &drawn.labels {
            assert!(
                l.rect.x0.is_finite() && l.rect.y1.is_finite(),
                "{what}: {l:?}"
            );
            assert!(
                !l.text.contains("NaN") && !l.text.contains("inf"),
                "{what}: {l:?}"
            );
        }
        let ticks = drawn.texts(LabelKind::LegendTick);
        assert!(ticks.len() <= 11, "{what}: {ticks:?}");
        match what.as_str() {
            "nan range" | "no bands" | "nan bands" => assert!(drawn.legend_bar.is_none(), "{what}"),
            "one value" => assert!(drawn.legend_bar.is_none(), "{what}: an empty band"),
            "contours only" => assert_eq!(ticks, ["2"], "{what}"),
            "tiny" => assert_eq!(ticks.len(), 1, "{what}: {ticks:?}"),
            _ => assert!(drawn.legend_bar.is_some(), "{what}"),
        }
    }
}

#[test]
fn degenerate_axes_and_views() {
    let boxes = [
        Axes::new(DVec3::splat(f64::NAN), DVec3::ONE),
        Axes::new(DVec3::splat(-1.0), DVec3::splat(f64::INFINITY)),
        Axes::new(DVec3::new(-1.0, -1.0, 0.0), DVec3::new(1.0, 1.0, 0.0)), // flat
        Axes::new(DVec3::ZERO, DVec3::ZERO),                               // a point
        Axes::new(DVec3::splat(1.0), DVec3::splat(-1.0)),                  // reversed
        Axes::new(DVec3::splat(-1e12), DVec3::splat(1e12)),                // around the eye
        Axes::new(DVec3::splat(-1e-9), DVec3::splat(1e-9)),                // sub-pixel
        Axes::new(DVec3::splat(-1e300), DVec3::splat(1e300)),
        Axes {
            scale: DVec3::new(0.0, f64::NAN, f64::INFINITY),
            ..Axes::new(DVec3::splat(-1.0), DVec3::splat(1.0))
        },
        Axes {
            scale: DVec3::new(1e-300, -1e300, -1.0),
            ..Axes::new(DVec3::splat(-1.0), DVec3::splat(1.0))
        },
        Axes::new(DVec3::splat(-1.0), DVec3::splat(1.0)).with_names("", " ", "ζ"),
    ];
    let cams = [
        camera(256, 256),
        Camera::new(
            DVec3::new(0.0, 0.0, 10.0),
            DVec3::ZERO,
            DVec3::Y,
            Projection::Orthographic { height: 3.0 },
            256,
            256,
        )
        .unwrap(),
        Camera::new(
            DVec3::new(0.2, 0.1, -0.3), // inside the unit box
            DVec3::new(1.0, 0.5, 0.0),
            DVec3::Z,
            Projection::Perspective {
                fov_y_degrees: 170.0,
            },
            256,
            256,
        )
        .unwrap(),
        camera(3, 900), // another size than the image
    ];
    for (i, axes) in boxes.iter().enumerate() {
        for (j, cam) in cams.iter().enumerate() {
            let mut img = RgbaImage::from_pixel(256, 256, Rgba([0, 0, 0, 255]));
            let spec = Annotations::new().with_axes(axes.clone());
            let drawn = annotate(&mut img, cam, &spec);
            for l in &drawn.labels {
                assert!(
                    l.rect.x0 >= 0.0
                        && l.rect.x1 <= 256.0
                        && l.rect.y0 >= 0.0
                        && l.rect.y1 <= 256.0,
                    "box {i}, camera {j}: {l:?}"
                );
                assert!(!l.text.contains("NaN") && !l.text.contains("inf"), "{l:?}");
            }
        }
    }
}

#[test]
fn extreme_label_sizes() {
    for px in [0.0, -3.0, f32::NAN, f32::INFINITY, 4.0, 1e6, 60.0] {
        let mut img = RgbaImage::from_pixel(300, 300, Rgba([0, 0, 0, 255]));
        let spec = full_spec().with_style(Style {
            label_px: Some(px),
            ..Style::default()
        });
        let drawn = annotate(&mut img, &camera(300, 300), &spec);
        for l in &drawn.labels {
            assert!(l.rect.x0 >= 0.0 && l.rect.x1 <= 300.0, "{px}: {l:?}");
        }
    }
}

#[test]
fn a_transparent_image_gets_opaque_labels() {
    // Annotating an RGBA image with alpha 0 (say, a cloud rendered without background).
    let mut img = RgbaImage::new(512, 512);
    let drawn = annotate(&mut img, &camera(512, 512), &full_spec());
    let l = &drawn.labels[0];
    let centre = img.get_pixel(
        ((l.rect.x0 + l.rect.x1) / 2.0) as u32,
        ((l.rect.y0 + l.rect.y1) / 2.0) as u32,
    );
    assert!(centre[3] > 0);
    assert!(img.pixels().any(|p| p[3] == 255));
    assert_eq!(img.get_pixel(0, 0)[3], 0);
}
