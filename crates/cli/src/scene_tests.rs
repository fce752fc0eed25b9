use super::*;

fn data(values: &[f64]) -> DataSummary<'_> {
    DataSummary {
        lo: DVec3::splat(-1.0),
        hi: DVec3::ONE,
        values,
    }
}

fn resolve(text: &str, values: &[f64]) -> anyhow::Result<Scene> {
    parse(text)?.resolve(&data(values))
}

/// The error text (whole chain) of a scene that must fail.
fn error(text: &str) -> String {
    match resolve(text, &[0.0, 1.0]) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => format!("{e:#}"),
    }
}

const BAND: &str =
    "[[cloud.band]]\nrange = [0.2, 0.6]\ncolor = [1.0, 0.5, 0.2]\ndensity = [0.0, 1.0]\n";

#[test]
fn design_example_parses() {
    let text = r#"
[camera]
eye = [3.0, 2.0, 2.5]
target = [0.0, 0.0, 0.0]
up = [0.0, 0.0, 1.0]
fov_y = 30.0
width = 500
height = 400
samples = 3

[cloud]
density_scale = 4.0
[[cloud.band]]
range = [0.2, 0.6]
color = [1.0, 0.5, 0.2]
density = [0.0, 1.0]
sigma = [1.0, 1.0, 1.0]

[[contour]]
value = 0.6
color = [0.9, 0.9, 1.0]
opacity = 0.5
ka = 0.1
kd = 0.7
ks = 0.4
shininess = 40.0

[[contour]]
value = 0.3
color = [1.0, 1.0, 1.0]
glass = 0.3

[[light]]
direction = [-1.0, -1.0, -2.0]
color = [1.0, 1.0, 1.0]

[[clip]]
point = [0.0, 0.0, 0.0]
normal = [0.0, -2.0, 0.0]
cap = true

[background]
color = [0.0, 0.0, 0.0]
"#;
    let s = resolve(text, &[0.0, 1.0]).unwrap();
    assert_eq!((s.camera.width(), s.camera.height()), (500, 400));
    assert_eq!(s.samples, 3);
    assert_eq!(s.transfer.bands().len(), 1);
    assert_eq!(s.transfer.density_scale(), 4.0);
    assert_eq!(s.transfer.mode(), ColorMode::Constant);
    assert_eq!(
        s.contours,
        [
            ContourSpec {
                value: 0.6,
                color: [0.9, 0.9, 1.0],
                surface: SurfaceKind::Opacity(0.5),
                ka: 0.1,
                kd: 0.7,
                ks: 0.4,
                shininess: 40.0,
            },
            ContourSpec {
                value: 0.3,
                color: [1.0; 3],
                surface: SurfaceKind::Glass(0.3),
                ka: ContourSpec::DEFAULT_KA,
                kd: ContourSpec::DEFAULT_KD,
                ks: ContourSpec::DEFAULT_KS,
                shininess: ContourSpec::DEFAULT_SHININESS,
            },
        ]
    );
    let l = s.lights[0];
    assert!((l.direction - DVec3::new(-1.0, -1.0, -2.0) / 6f64.sqrt()).length() < 1e-15);
    assert_eq!(l.color, [1.0; 3]);
    assert_eq!(
        s.clips,
        [ClipSpec {
            point: DVec3::ZERO,
            normal: DVec3::new(0.0, -1.0, 0.0),
            cap: true,
        }]
    );
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
}

#[test]
fn defaults_of_the_optional_keys() {
    let s = resolve(
        "[[contour]]\nvalue = 0.5\ncolor = [1, 0, 0]\n[[light]]\ndirection = [0, 0, -1]\n[[clip]]\npoint = [0, 0, 0]\nnormal = [1, 0, 0]\n",
        &[0.0, 1.0],
    )
    .unwrap();
    assert_eq!(s.contours[0].surface, SurfaceKind::Opacity(1.0));
    assert_eq!(s.lights[0].color, [1.0; 3]);
    assert!(!s.clips[0].cap);
    assert_eq!(s.samples, 1);
    let s = SceneFile::default().resolve(&data(&[0.0, 1.0])).unwrap();
    assert!(s.contours.is_empty() && s.lights.is_empty() && s.clips.is_empty());
    assert_eq!(
        (s.camera.width(), s.camera.height(), s.samples),
        (512, 512, 1)
    );
}

#[test]
fn errors_name_the_key_and_what_was_expected() {
    // (scene text, what the message must contain)
    let cases: Vec<(String, &str)> = vec![
        ("[camera]\nfov = 30.0\n".into(), "fov"),
        ("[camera]\nwidth = \"big\"\n".into(), "width"),
        ("[camera]\nfov_y = 30.0\northo_height = 2.0\n".into(), "fov_y"),
        ("[camera]\nsamples = 0\n".into(), "camera.samples: expected an integer from 1 to 16"),
        ("[camera]\nsamples = 17\n".into(), "camera.samples"),
        ("[camera]\nsamples = -2\n".into(), "found -2"),
        ("[camera]\nsamples = 2.5\n".into(), "samples"),
        ("[cloud]\nmode = \"blend\"\n".into(), "mode"),
        ("[cloud]\ndensity_scale = -1.0\n".into(), "cloud.density_scale: expected a finite number ≥ 0"),
        ("[cloud]\ndensity_scale = nan\n".into(), "cloud.density_scale"),
        ("[background]\nchecker = 0\n".into(), "background.checker"),
        ("[background]\ncolor = [1, -1, 0]\n".into(), "background.color: expected three finite non-negative"),
        (
            "[[cloud.band]]\nrange = [0.5, 0.2]\ncolor = [1.0, 1.0, 1.0]\ndensity = [1.0, 1.0]\n".into(),
            "cloud.band[0].range: expected [lo, hi] with lo < hi",
        ),
        (
            "[[cloud.band]]\nrange = [0.1, inf]\ncolor = [1.0, 1.0, 1.0]\ndensity = [1.0, 1.0]\n".into(),
            "cloud.band[0].range: expected two finite numbers",
        ),
        (
            "[[cloud.band]]\nrange = [-1e308, 1e308]\ncolor = [1.0, 1.0, 1.0]\ndensity = [1.0, 1.0]\n".into(),
            "cloud.band[0].range: [-1e308, 1e308) is wider than the largest finite number",
        ),
        (
            "[[cloud.band]]\nrange = [0.1, 0.5]\ncolor = [1.0, -0.5, 1.0]\ndensity = [1.0, 1.0]\n".into(),
            "cloud.band[0].color: expected three finite non-negative numbers, found [1.0, -0.5, 1.0]",
        ),
        (
            "[[cloud.band]]\nrange = [0.1, 0.5]\ncolor = [1.0, 1.0, 1.0]\ndensity = [1.0, -1.0]\n".into(),
            "cloud.band[0].density: expected a finite number ≥ 0, found -1.0",
        ),
        (
            "[[cloud.band]]\nrange = [0.1, 0.5]\ncolor = [1.0, 1.0, 1.0]\ndensity = [1.0, 1.0]\nsigma = [1, 1, -1]\n".into(),
            "cloud.band[0].sigma",
        ),
        (
            format!("{BAND}[[cloud.band]]\nrange = [0.5, 0.9]\ncolor = [1, 1, 1]\ndensity = [1, 1]\n"),
            "cloud.band[1].range: expected bands sorted and not overlapping",
        ),
        (
            format!("[cloud]\nmode = \"constant\"\n{BAND}color_hi = [1, 1, 1]\n"),
            "cloud.band[0].color_hi: a colour at f_hi needs mode = \"mixture\"",
        ),
        ("[[contour]]\ncolor = [1, 1, 1]\n".into(), "missing field `value`"),
        ("[[contour]]\nvalue = 0.5\n".into(), "missing field `color`"),
        ("[[contour]]\nvalue = 0.5\ncolor = [1, 1, 1]\nalpha = 0.5\n".into(), "unknown field `alpha`"),
        ("[[contour]]\nvalue = nan\ncolor = [1, 1, 1]\n".into(), "contour[0].value: expected a finite number"),
        ("[[contour]]\nvalue = 0.5\ncolor = [1, 1, 1]\nopacity = 1.5\n".into(), "contour[0].opacity: expected a number in [0, 1], found 1.5"),
        ("[[contour]]\nvalue = 0.5\ncolor = [1, 1, 1]\nopacity = nan\n".into(), "contour[0].opacity"),
        ("[[contour]]\nvalue = 0.5\ncolor = [1, 1, 1]\nopacity = 0.5\nglass = 0.2\n".into(), "contour[0]: give either opacity (constant) or glass"),
        ("[[contour]]\nvalue = 0.5\ncolor = [1, 1, 1]\nglass = -0.2\n".into(), "contour[0].glass: expected a finite number ≥ 0"),
        ("[[contour]]\nvalue = 0.5\ncolor = [1, 1, 1]\nglass = inf\n".into(), "contour[0].glass"),
        ("[[contour]]\nvalue = 0.5\ncolor = [1, 1, 1]\n[[contour]]\nvalue = 0.5\ncolor = [1, 1, 1]\nka = -0.1\n".into(), "contour[1].ka"),
        ("[[contour]]\nvalue = 0.5\ncolor = [1, 1, 1]\nkd = inf\n".into(), "contour[0].kd"),
        ("[[contour]]\nvalue = 0.5\ncolor = [1, 1, 1]\nks = -1\n".into(), "contour[0].ks"),
        ("[[contour]]\nvalue = 0.5\ncolor = [1, 1, 1]\nshininess = 0\n".into(), "contour[0].shininess: expected a finite number > 0"),
        ("[[contour]]\nvalue = 0.5\ncolor = [1, nan, 1]\n".into(), "contour[0].color"),
        ("[[light]]\ncolor = [1, 1, 1]\n".into(), "missing field `direction`"),
        ("[[light]]\ndirection = [0, 0, 0]\n".into(), "light[0].direction: expected a finite non-zero vector"),
        ("[[light]]\ndirection = [0, inf, 0]\n".into(), "light[0].direction"),
        ("[[light]]\ndirection = [0, 0, 1]\ncolor = [-1, 0, 0]\n".into(), "light[0].color"),
        ("[[light]]\ndirection = [0, 0, 1]\nposition = [1, 2, 3]\n".into(), "unknown field `position`"),
        ("[[clip]]\npoint = [0, 0, 0]\n".into(), "missing field `normal`"),
        ("[[clip]]\npoint = [0, 0, 0]\nnormal = [0, 0, 0]\n".into(), "clip[0].normal: expected a finite non-zero vector"),
        ("[[clip]]\npoint = [0, nan, 0]\nnormal = [0, 0, 1]\n".into(), "clip[0].point: expected three finite numbers"),
        ("[[clip]]\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\ncap = 1\n".into(), "cap"),
    ];
    for (text, want) in cases {
        let e = error(&text);
        assert!(e.contains(want), "{text}\nwanted {want:?} in: {e}");
    }
}

#[test]
fn check_finds_data_independent_mistakes_without_the_data() {
    for (text, want) in [
        (
            "[[cloud.band]]\nrange = [0.1, 0.5]\ncolor = [1, -1, 1]\ndensity = [1, 1]\n",
            "cloud.band[0].color",
        ),
        (
            "[[contour]]\nvalue = 0.5\ncolor = [1, 1, 1]\nopacity = 2\n",
            "contour[0].opacity",
        ),
        ("[[light]]\ndirection = [0, 0, 0]\n", "light[0].direction"),
        (
            "[[clip]]\npoint = [0, 0, 0]\nnormal = [0, 0, 0]\n",
            "clip[0].normal",
        ),
        ("[camera]\nsamples = 0\n", "camera.samples"),
        ("[background]\nchecker = 0\n", "background.checker"),
        (
            "[camera]\nwidth = 0\n",
            "camera.width, camera.height: expected 1 to 65536 pixels each, found 0x0",
        ),
        ("[camera]\nwidth = 100\nheight = 70000\n", "found 100x70000"),
        ("[cloud]\nlabel = \"  \"\n", "cloud.label must not be blank"),
        (
            "[cloud]\nlabel = \"two\\nlines\"\n",
            "cloud.label has a control character '\\n' at character 3",
        ),
    ] {
        let e = format!("{:#}", parse(text).unwrap().check().unwrap_err());
        assert!(e.contains(want), "{text}: {e}");
    }
    parse(BAND).unwrap().check().unwrap();
    SceneFile::default().check().unwrap();
}

#[test]
fn color_hi_implies_the_mixture_mode() {
    let s = resolve(&format!("{BAND}color_hi = [1, 1, 1]\n"), &[0.0, 1.0]).unwrap();
    assert_eq!(s.transfer.mode(), ColorMode::Mixture);
    let s = resolve(&format!("[cloud]\nmode = \"mixture\"\n{BAND}"), &[0.0, 1.0]).unwrap();
    assert_eq!(s.transfer.mode(), ColorMode::Mixture);
    let s = resolve(BAND, &[0.0, 1.0]).unwrap();
    assert_eq!(s.transfer.mode(), ColorMode::Constant);
}

#[test]
fn mode_without_bands_picks_the_default_colouring() {
    let values: Vec<f64> = (0..100).map(f64::from).collect();
    let constant = resolve("[cloud]\nmode = \"constant\"\n", &values).unwrap();
    let mixture = resolve("[cloud]\nmode = \"mixture\"\n", &values).unwrap();
    let default = resolve("", &values).unwrap();
    assert_eq!(constant.transfer.mode(), ColorMode::Constant);
    assert!(constant
        .transfer
        .bands()
        .iter()
        .all(|b| b.color_hi.is_none()));
    assert_eq!(mixture.transfer.mode(), ColorMode::Mixture);
    assert!(mixture
        .transfer
        .bands()
        .iter()
        .all(|b| b.color_hi.is_some()));
    assert_eq!(default.transfer.mode(), DEFAULT_COLOR_MODE);
    // The same range either way, with narrower bands in constant mode (each band the mean
    // of its ends' colours, so it costs no more per fragment than one band).
    let (c, m) = (constant.transfer.bands(), mixture.transfer.bands());
    // (0..99: the 99.5th percentile is the maximum, so no saturated band on top.)
    assert_eq!(c.len(), crate::defaults::CONSTANT_BANDS);
    assert_eq!(m.len(), crate::defaults::MIXTURE_BANDS);
    assert_eq!(c[0].range[0], m[0].range[0]);
    assert_eq!(c.last().map(|b| b.range[1]), m.last().map(|b| b.range[1]));
    // density_scale takes effect without bands too.
    let scaled = resolve("[cloud]\ndensity_scale = 2.5\n", &values).unwrap();
    assert_eq!(scaled.transfer.density_scale(), 2.5);
}

#[test]
fn values_near_the_float_limits_get_a_default_transfer_function() {
    for values in [
        vec![-1.7e308, -1e300, 0.0, 1e307, 1.7e308],
        vec![-1.7e308, -1.6e308, -1.5e308, 1.7e308],
        vec![1e308; 3],
        vec![-1.79e308; 3],
        vec![5e-324, 1e-320, 2e-320],
    ] {
        let s = resolve("", &values).unwrap_or_else(|e| panic!("{values:?}: {e:#}"));
        let tf = &s.transfer;
        let max = values.iter().copied().fold(f64::MIN, f64::max);
        assert!(
            tf.band_index(max).is_some(),
            "{values:?}: the maximum is in no band"
        );
        for b in tf.bands() {
            assert!(
                (b.range[1] - b.range[0]).is_finite() && b.range[0] < b.range[1],
                "{b:?}"
            );
        }
    }
    let e = match resolve("", &[0.0, f64::MAX]) {
        Ok(_) => panic!("f64::MAX accepted"),
        Err(e) => format!("{e:#}"),
    };
    assert!(e.contains("the largest finite number"), "{e}");
}

#[test]
fn contour_values_outside_the_data_are_warned_about() {
    let s = resolve(
        "[[contour]]\nvalue = 0.5\ncolor = [1, 1, 1]\n[[contour]]\nvalue = 3.0\ncolor = [1, 1, 1]\n",
        &[0.0, 1.0],
    )
    .unwrap();
    assert_eq!(s.warnings.len(), 1, "{:?}", s.warnings);
    assert!(
        s.warnings[0].starts_with("contour[1].value = 3.0 is outside the data's values [0.0, 1.0]")
    );
}

#[test]
fn image_size_and_samples_are_known_before_the_data() {
    let f = parse("[camera]\nwidth = 300\nsamples = 4\n").unwrap();
    assert_eq!(f.image_size(), (300, 300));
    assert_eq!(f.samples().unwrap(), 4);
    assert_eq!(
        SceneFile::default().image_size(),
        (DEFAULT_WIDTH, DEFAULT_WIDTH)
    );
    assert_eq!(check_samples(16), Ok(16));
    assert!(check_samples(0).is_err() && check_samples(i64::MAX).is_err());
}

#[test]
fn defaults_frame_the_data() {
    let values: Vec<f64> = (0..100).map(f64::from).collect();
    let s = SceneFile::default().resolve(&data(&values)).unwrap();
    // Every corner of the box projects inside the image, and one of them touches the
    // 6% margin (the framing is tight).
    let cam = &s.camera;
    let (mut inside, mut widest) = (true, 0.0f64);
    for k in 0..8 {
        let c = DVec3::new(
            if k & 1 == 0 { -1.0 } else { 1.0 },
            if k & 2 == 0 { -1.0 } else { 1.0 },
            if k & 4 == 0 { -1.0 } else { 1.0 },
        );
        let [x, y] = cam.camera_to_screen(cam.world_to_camera(c));
        let (nx, ny) = (
            (2.0 * x / f64::from(cam.width()) - 1.0).abs(),
            (2.0 * y / f64::from(cam.height()) - 1.0).abs(),
        );
        inside &= nx < 1.0 && ny < 1.0;
        widest = widest.max(nx).max(ny);
    }
    assert!(inside && (widest - 1.0 / 1.06).abs() < 1e-9, "{widest}");
    assert!(s.transfer.band_index(99.0).is_some());
    assert!(s.transfer.band_index(10.0).is_none());
    let constant = SceneFile::default().resolve(&data(&[2.0; 5])).unwrap();
    assert!(constant.transfer.band_index(2.0).is_some());
}

#[test]
fn a_log_map_maps_bands_and_the_default_ramp() {
    use crate::mapping::{MapName, ValueMap};
    let f = parse("[cloud]\nmap = \"log\"\n[[cloud.band]]\nrange = [10.0, 1000.0]\ncolor = [1, 1, 1]\ndensity = [0, 1]\n").unwrap();
    assert_eq!(f.map_name(), Some(MapName::Log));
    let values = [1.0, 10.0, 100.0, 1e4];
    let map = ValueMap::Log { floor: 0.1 };
    let s = f
        .resolve_with(
            &data(&values),
            &Defaults {
                map,
                ..Defaults::default()
            },
        )
        .unwrap();
    // The band's range is in log10 of the value, so its density is linear in the decade.
    assert_eq!(s.transfer.bands()[0].range, [1.0, 3.0]);
    // A band at or below the floor is empty under the log map: an error naming it.
    let f = parse("[[cloud.band]]\nrange = [-5.0, 0.0]\ncolor = [1, 1, 1]\ndensity = [0, 1]\n")
        .unwrap();
    let e = f
        .resolve_with(
            &data(&values),
            &Defaults {
                map,
                ..Defaults::default()
            },
        )
        .unwrap_err();
    assert!(e.to_string().contains("cloud.band[0].range"), "{e}");
    // Without bands, the default ramp is built in log10 of the values.
    let s = SceneFile::default()
        .resolve_with(
            &data(&values),
            &Defaults {
                map,
                ..Defaults::default()
            },
        )
        .unwrap();
    assert!(s.transfer.band_index(4.0).is_some(), "log10(1e4) is shown");
    assert!(s.transfer.band_index(1e4).is_none());
}

#[test]
fn label_names_the_legend_and_is_checked() {
    let scene = resolve(
        "[cloud]\nlabel = \"Electrostatic potential (kT/e)\"\n",
        &[0.0, 1.0],
    )
    .unwrap();
    assert_eq!(
        scene.label.as_deref(),
        Some("Electrostatic potential (kT/e)")
    );
    assert_eq!(resolve("", &[0.0, 1.0]).unwrap().label, None);
    let long = "x".repeat(MAX_LABEL_CHARS + 1);
    let e = error(&format!("[cloud]\nlabel = \"{long}\"\n"));
    assert!(
        e.contains(&format!(
            "cloud.label has {} characters, at most {MAX_LABEL_CHARS}",
            MAX_LABEL_CHARS + 1
        )),
        "{e}"
    );
    // Not a string: the TOML error names the key.
    let e = format!("{:#}", parse("[cloud]\nlabel = 3\n").unwrap_err());
    assert!(e.contains("label"), "{e}");
}
