//! Deterministic pixel checks: the bar's colours, contour marks, the triad's place, labels
//! inside the image and apart, the halo, reproducibility.

use image::{Rgba, RgbaImage};
use tetcloud_annotate::{
    annotate, Annotations, Axes, Corner, Drawn, LabelKind, Legend, LegendBand, Outline, Rect,
    Scale, Style,
};
use tetcloud_geom::DVec3;
use tetcloud_render::output::srgb_encode;
use tetcloud_render::{Camera, Projection};

fn filled(w: u32, h: u32, v: u8) -> RgbaImage {
    RgbaImage::from_pixel(w, h, Rgba([v, v, v, 255]))
}

fn camera(eye: DVec3, w: u32, h: u32) -> Camera {
    Camera::new(
        eye,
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

fn default_camera() -> Camera {
    camera(DVec3::new(4.0, -5.5, 3.3), 512, 512)
}

/// The renderer's sRGB encoding of a linear colour (an implementation independent of the
/// annotation crate's).
fn srgb8(c: [f64; 3]) -> [u8; 3] {
    c.map(|x| (srgb_encode(x) * 255.0).round() as u8)
}

fn close(p: &Rgba<u8>, want: [u8; 3], tol: u8) -> bool {
    (0..3).all(|k| p[k].abs_diff(want[k]) <= tol)
}

/// Three opaque bands, one half-transparent, a gap, and a contour.
fn test_legend() -> Legend {
    Legend::new("value", Scale::Linear)
        .with_range(0.0, 3.0)
        .with_band(LegendBand::new(0.0, 1.0, [0.8, 0.1, 0.1]))
        .with_band(LegendBand::new(1.0, 2.0, [0.0, 0.5, 0.0]).with_color_hi([0.0, 0.0, 1.0]))
        .with_band(LegendBand::new(2.0, 2.5, [1.0, 1.0, 0.0]).with_opacity(0.5, 0.5))
        .with_contour(1.5, [0.2, 0.9, 1.0])
}

fn legend_only(img: &mut RgbaImage, legend: Legend) -> Drawn {
    annotate(
        img,
        &default_camera(),
        &Annotations::new().with_legend(legend),
    )
}

#[test]
fn bar_rows_show_the_band_colours() {
    let mut img = filled(512, 512, 0);
    let drawn = legend_only(&mut img, test_legend());
    let bar = drawn.legend_bar.unwrap();
    let r = bar.rect;
    // Pixel-aligned, at the right, vertically centred-ish, not over the middle.
    assert_eq!((r.x0.fract(), r.y0.fract()), (0.0, 0.0));
    assert!(r.x0 > 0.8 * 512.0 && r.x1 < 512.0, "{r:?}");
    assert!(r.y0 > 100.0 && r.y1 < 412.0 && r.height() > 200.0, "{r:?}");
    let (left, right) = (r.x0 as u32 + 2, r.x1 as u32 - 2);
    let row = |v: f64| bar.y_of(v).floor() as u32;
    // Opaque constant band: the colour on both halves.
    for x in [left, right] {
        let p = img.get_pixel(x, row(0.5));
        assert!(close(p, srgb8([0.8, 0.1, 0.1]), 1), "{p:?}");
    }
    // Mixture band, a quarter of the way: linear interpolation in linear light.
    let v = 1.25;
    let want = srgb8([0.0, 0.5 * 0.75, 0.25]);
    for x in [left, right] {
        let p = img.get_pixel(x, row(v));
        assert!(close(p, want, 2), "{p:?} vs {want:?}");
    }
    // Half-transparent band: full colour on the left, half over the checker on the right.
    let p = img.get_pixel(left, row(2.25));
    assert!(close(p, srgb8([1.0, 1.0, 0.0]), 1), "{p:?}");
    let p = img.get_pixel(right, row(2.25));
    let checkers = [96u8, 52].map(|g| {
        let lin = srgb_decode(g);
        srgb8([0.5 * lin + 0.5, 0.5 * lin + 0.5, 0.5 * lin])
    });
    assert!(
        checkers.iter().any(|&c| close(p, c, 1)),
        "{p:?} vs {checkers:?}"
    );
    // The gap above 2.5: the bare checkerboard, on both halves.
    for x in [left, right] {
        let p = img.get_pixel(x, row(2.75));
        assert!(
            p[0] == p[1] && p[1] == p[2] && [96, 52].contains(&p[0]),
            "{p:?}"
        );
    }
}

fn srgb_decode(v: u8) -> f64 {
    let x = f64::from(v) / 255.0;
    if x <= 0.040_45 {
        x / 12.92
    } else {
        ((x + 0.055) / 1.055).powf(2.4)
    }
}

#[test]
fn log_bar_interpolates_in_decades() {
    let legend = Legend::new("n", Scale::Log)
        .with_band(LegendBand::new(1.0, 1e4, [0.0, 0.0, 1.0]).with_color_hi([1.0, 0.0, 0.0]));
    let mut img = filled(512, 512, 0);
    let drawn = legend_only(&mut img, legend);
    let bar = drawn.legend_bar.unwrap();
    // 100 is half-way up the bar and half-way in colour.
    assert!((bar.y_of(100.0) - (bar.rect.y0 + bar.rect.y1) / 2.0).abs() < 1e-9);
    let p = img.get_pixel(bar.rect.x0 as u32 + 2, bar.y_of(100.0).floor() as u32);
    assert!(close(p, srgb8([0.5, 0.0, 0.5]), 2), "{p:?}");
    assert_eq!(
        drawn.texts(LabelKind::LegendTick),
        ["1", "10", "100", "1e3", "1e4"]
    );
}

#[test]
fn contour_marks_cross_the_bar_in_their_colour() {
    let mut img = filled(512, 512, 0);
    let drawn = legend_only(&mut img, test_legend());
    let bar = drawn.legend_bar.unwrap();
    let y = bar.y_of(1.5).floor() as u32;
    let x = ((bar.rect.x0 + bar.rect.x1) / 2.0) as u32;
    let p = img.get_pixel(x, y);
    assert!(close(p, srgb8([0.2, 0.9, 1.0]), 1), "{p:?}");
    assert_eq!(drawn.texts(LabelKind::ContourValue), ["1.5"]);
    let label = drawn
        .labels
        .iter()
        .find(|l| l.kind == LabelKind::ContourValue)
        .unwrap();
    // Left of the bar, centred on the mark's row.
    assert!(label.rect.x1 < bar.rect.x0);
    assert!((label.rect.y0 + label.rect.y1) / 2.0 - (f64::from(y) + 0.5) < 1.5);
}

#[test]
fn the_legend_draws_only_inside_its_panel() {
    let base = filled(512, 384, 40);
    let mut img = base.clone();
    let drawn = legend_only(&mut img, test_legend());
    let panel = drawn.legend_panel.unwrap();
    assert!(panel.is_inside(&Rect {
        x0: 0.0,
        y0: 0.0,
        x1: 512.0,
        y1: 384.0
    }));
    let mut changed = 0;
    for (x, y, p) in img.enumerate_pixels() {
        if p != base.get_pixel(x, y) {
            changed += 1;
            // The panel's anti-aliased rim reaches half a pixel beyond it.
            let (fx, fy) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
            let rim = panel.grown(0.5);
            assert!(
                fx > rim.x0 && fx < rim.x1 && fy > rim.y0 && fy < rim.y1,
                "({x}, {y}) outside {panel:?}"
            );
        }
    }
    assert!(changed > 5000);
    for l in &drawn.labels {
        assert!(l.rect.is_inside(&panel), "{l:?}");
    }
}

/// The box behind the camera draws nothing; the triad alone must stay in its corner.
#[test]
fn the_triad_stays_in_its_corner() {
    let eye = DVec3::new(0.0, -5.0, 0.0);
    let cam = Camera::new(
        eye,
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::Z,
        Projection::Perspective {
            fov_y_degrees: 30.0,
        },
        400,
        300,
    )
    .unwrap();
    let behind = Axes::new(DVec3::new(-1.0, -9.0, -1.0), DVec3::new(1.0, -8.0, 1.0));
    for corner in [
        Corner::BottomLeft,
        Corner::BottomRight,
        Corner::TopLeft,
        Corner::TopRight,
    ] {
        let base = filled(400, 300, 0);
        let mut img = base.clone();
        let spec = Annotations::new().with_axes(behind.clone().with_triad(Some(corner)));
        let drawn = annotate(&mut img, &cam, &spec);
        let sq = drawn.triad.unwrap();
        let (cx, cy) = ((sq.x0 + sq.x1) / 2.0, (sq.y0 + sq.y1) / 2.0);
        match corner {
            Corner::BottomLeft => assert!(cx < 100.0 && cy > 200.0),
            Corner::BottomRight => assert!(cx > 300.0 && cy > 200.0),
            Corner::TopLeft => assert!(cx < 100.0 && cy < 100.0),
            Corner::TopRight => assert!(cx > 300.0 && cy < 100.0),
        }
        let (mut red, mut blue) = ([0.0f64; 2], [0.0f64; 2]);
        let (mut nr, mut nb) = (0.0, 0.0);
        for (x, y, p) in img.enumerate_pixels() {
            if p == base.get_pixel(x, y) {
                continue;
            }
            let (fx, fy) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
            assert!(
                fx > sq.x0 && fx < sq.x1 && fy > sq.y0 && fy < sq.y1,
                "{corner:?}: ({x}, {y}) outside {sq:?}"
            );
            let (r, b) = (i32::from(p[0]), i32::from(p[2]));
            let g = i32::from(p[1]);
            if r > g + 80 && r > b + 80 {
                red = [red[0] + fx, red[1] + fy];
                nr += 1.0;
            }
            if b > r + 80 && b > g + 40 {
                blue = [blue[0] + fx, blue[1] + fy];
                nb += 1.0;
            }
        }
        // Looking along +y with z up: x (red) points right, z (blue) up.
        assert!(nr > 10.0 && nb > 10.0);
        assert!(red[0] / nr > cx + 5.0 && (red[1] / nr - cy).abs() < 6.0);
        assert!(blue[1] / nb < cy - 5.0 && (blue[0] / nb - cx).abs() < 6.0);
        let letters = drawn.texts(LabelKind::TriadAxis(tetcloud_annotate::Axis::X));
        assert_eq!(letters, ["x"]);
    }
}

fn assert_labels_inside_and_apart(what: &str, drawn: &Drawn, w: u32, h: u32) {
    let image = Rect {
        x0: 0.0,
        y0: 0.0,
        x1: f64::from(w),
        y1: f64::from(h),
    };
    for (i, a) in drawn.labels.iter().enumerate() {
        assert!(a.rect.is_inside(&image), "{what}: {a:?} outside {w}x{h}");
        for b in &drawn.labels[i + 1..] {
            assert!(!a.rect.overlaps(&b.rect), "{what}: {a:?} overlaps {b:?}");
        }
    }
    if let Some(bar) = drawn.legend_bar {
        assert!(bar.rect.is_inside(&image), "{what}: {bar:?}");
    }
}

#[test]
fn labels_stay_inside_the_image_and_never_overlap() {
    let legend = test_legend();
    let axes = Axes::from_data(
        DVec3::new(-250.0, 1e4, 0.0),
        DVec3::new(250.0, 3e4, 0.002),
        DVec3::new(0.004, 1e-4, 1000.0),
    )
    .with_names("easting_m", "northing_m", "depth_km");
    let centre = (axes.world_min + axes.world_max) / 2.0;
    let views = [
        DVec3::new(4.0, -5.5, 3.3),
        DVec3::new(-6.0, 2.0, 1.0),
        DVec3::new(0.3, -0.2, 9.0),
        DVec3::new(0.1, 0.2, 0.05), // inside the box
        DVec3::new(40.0, -55.0, 33.0),
        DVec3::new(1.2, -1.6, 0.9), // close: edges leave the image
    ];
    for (w, h) in [(512, 512), (300, 200), (1024, 600), (128, 128), (200, 700)] {
        for (k, off) in views.iter().enumerate() {
            let cam = Camera::new(
                centre + *off,
                centre,
                DVec3::Z,
                Projection::Perspective {
                    fov_y_degrees: 35.0,
                },
                w,
                h,
            )
            .unwrap();
            let mut img = filled(w, h, 0);
            let spec = Annotations::new()
                .with_legend(legend.clone())
                .with_axes(axes.clone());
            let drawn = annotate(&mut img, &cam, &spec);
            assert_labels_inside_and_apart(&format!("{w}x{h} view {k}"), &drawn, w, h);
            if w >= 300 && h >= 300 && k == 0 {
                assert!(drawn.legend_bar.is_some());
                assert!(drawn.labels.len() > 15, "{w}x{h}: {:?}", drawn.labels);
            }
        }
    }
    // Orthographic, and a camera of another size than the image (positions are scaled).
    let ortho = Camera::new(
        centre + DVec3::new(3.0, -4.0, 2.0),
        centre,
        DVec3::Z,
        Projection::Orthographic { height: 3.0 },
        100,
        80,
    )
    .unwrap();
    let mut img = filled(500, 400, 0);
    let spec = Annotations::new().with_legend(legend).with_axes(axes);
    let drawn = annotate(&mut img, &ortho, &spec);
    assert_labels_inside_and_apart("orthographic, scaled", &drawn, 500, 400);
    assert!(!drawn
        .texts(LabelKind::AxisTick(tetcloud_annotate::Axis::Z))
        .is_empty());
}

/// Relative luminance (WCAG) of an sRGB grey code value.
fn luminance(v: u8) -> f64 {
    srgb_decode(v)
}

/// Light labels on a white image: the halo around them gives the WCAG "AA" contrast for small
/// text (4.5:1) between the text and its darkest surroundings; without it there is almost none.
#[test]
fn the_halo_keeps_labels_legible_over_white() {
    let contrast = |outline: Outline| {
        let mut img = filled(512, 512, 255);
        let spec = Annotations::new()
            .with_axes(Axes::new(DVec3::splat(-1.0), DVec3::splat(1.0)))
            .with_style(Style {
                outline,
                ..Style::default()
            });
        let drawn = annotate(&mut img, &default_camera(), &spec);
        let mut worst = f64::INFINITY;
        for l in drawn
            .labels
            .iter()
            .filter(|l| matches!(l.kind, LabelKind::AxisTick(_)))
        {
            let r = l.rect.grown(2.0);
            let (mut lo, mut hi) = (255u8, 0u8);
            for y in r.y0 as u32..r.y1 as u32 {
                for x in r.x0 as u32..r.x1 as u32 {
                    let g = img.get_pixel(x, y)[1];
                    lo = lo.min(g);
                    hi = hi.max(g);
                }
            }
            worst = worst.min((luminance(hi) + 0.05) / (luminance(lo) + 0.05));
        }
        worst
    };
    let halo = contrast(Outline::Halo);
    assert!(halo >= 4.5, "{halo}");
    let plain = contrast(Outline::None);
    assert!(plain < 1.2, "{plain}");
}

#[test]
fn annotating_is_deterministic() {
    let spec = Annotations::new()
        .with_legend(test_legend())
        .with_axes(Axes::new(DVec3::splat(-1.0), DVec3::splat(1.0)));
    let run = || {
        let mut img = filled(512, 512, 20);
        let d = annotate(&mut img, &default_camera(), &spec);
        (img, d)
    };
    let (a, da) = run();
    let (b, db) = run();
    assert_eq!(a.as_raw(), b.as_raw());
    assert_eq!(da, db);
}

#[test]
fn default_sizes_scale_with_the_image() {
    let spec = Annotations::new().with_legend(test_legend());
    let height_of = |size: u32| {
        let mut img = filled(size, size, 0);
        let cam = camera(DVec3::new(4.0, -5.5, 3.3), size, size);
        let d = annotate(&mut img, &cam, &spec);
        let l = d
            .labels
            .iter()
            .find(|l| l.kind == LabelKind::LegendTick && l.text == "1")
            .unwrap()
            .clone();
        l.rect.height()
    };
    // Digits about 10-11 px tall at 512², twice that at 1024².
    let h512 = height_of(512);
    assert!((9.0..=12.0).contains(&h512), "{h512}");
    let h1024 = height_of(1024);
    assert!((h1024 / h512 - 2.0).abs() < 0.15, "{h512} {h1024}");
}
