//! Scene files that the `scene` fuzz target (`crates/hostile/src/scene.rs`) found failing,
//! kept as named tests. The property: a scene that `check`s and resolves is accepted by the
//! renderer as it is, so every mistake is reported with the scene's key names.

use tetcloud_cli::scene::{parse, DataSummary, Scene};
use tetcloud_geom::DVec3;

fn resolve(text: &str) -> anyhow::Result<Scene> {
    let file = parse(text)?;
    let values = [0.0, 0.7, 1.75];
    let resolved = file.resolve(&DataSummary {
        lo: DVec3::ZERO,
        hi: DVec3::ONE,
        values: &values,
    });
    // `check` and `resolve` agree on data-independent mistakes.
    assert_eq!(file.check().is_ok(), resolved.is_ok(), "{text}");
    resolved
}

/// The renderer accepts the resolved scene's surfaces.
fn renders(scene: &Scene) {
    tetcloud_cli::surfaces::surfaces(scene, [0.0, 1.75]).expect("the renderer takes them");
}

/// Two contours at 0.7 (the fuzzer's input, minimized by hand; found after 0.56 M executions): `check` and
/// `resolve` passed and the renderer then refused `DuplicateValue { first: 0, second: 1 }`
/// without naming a key. The scene now refuses it as `contour[1].value`.
#[test]
fn scene_two_contours_at_one_value() {
    let text = "# Fig\n[[contour]]\nvalue = 0.7\ncolor = [1.0, 0.6, 0.3]\nopacity = 0.2\n\
                [[contour]]\nvalue = 0.7\ncolor = [1.0, 0.6, 0.3]\nopacity = 0.45\nka =2\n";
    let e = format!("{:#}", resolve(text).expect_err("two contours at 0.7"));
    assert!(
        e.contains("contour[1].value") && e.contains("contour[0].value"),
        "{e}"
    );
    // 0.0 and -0.0 are one value to the renderer too.
    let zeros = "[[contour]]\nvalue = -0.0\ncolor = [1.0, 1.0, 1.0]\n\
                 [[contour]]\nvalue = 0.5\ncolor = [1.0, 1.0, 1.0]\n\
                 [[contour]]\nvalue = 0.0\ncolor = [1.0, 1.0, 1.0]\n";
    let e = format!("{:#}", resolve(zeros).expect_err("-0.0 and 0.0"));
    assert!(
        e.contains("contour[2].value") && e.contains("contour[0]"),
        "{e}"
    );
    // Distinct values, in any order, resolve and render.
    let ok = "[[contour]]\nvalue = 0.7\ncolor = [1.0, 1.0, 1.0]\n\
              [[contour]]\nvalue = 0.2\ncolor = [1.0, 1.0, 1.0]\n";
    renders(&resolve(ok).expect("distinct values"));
}

/// More clip planes than the renderer's `MAX_CLIPS` (the same class as the duplicate contour
/// values: the renderer's `TooManyClips` came after `check` and `resolve` had passed).
#[test]
fn scene_too_many_clip_planes() {
    let max = tetcloud_render::surfaces::MAX_CLIPS;
    let clip = "[[clip]]\npoint = [0.5, 0.5, 0.5]\nnormal = [1.0, 0.0, 0.0]\n";
    renders(&resolve(&clip.repeat(max)).expect("MAX_CLIPS planes"));
    let e = format!(
        "{:#}",
        resolve(&clip.repeat(max + 1)).expect_err("one too many")
    );
    assert!(e.contains("clip") && e.contains(&max.to_string()), "{e}");
}
