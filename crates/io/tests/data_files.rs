//! The data sets shipped in `data/` load, and hold what `data/README.md` says they do.

use std::path::PathBuf;

use tetcloud_geom::DVec3;
use tetcloud_io::{load_csv, CsvOptions};

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../data")
        .join(name)
}

/// The field of `data/README.md`.
fn torus_field(p: DVec3) -> f64 {
    let d = (p.x.hypot(p.y) - 1.0).hypot(p.z);
    (-(d / 0.35).powi(2)).exp()
}

fn in_box(p: DVec3) -> bool {
    p.x.abs() <= 1.6 && p.y.abs() <= 1.6 && p.z.abs() <= 0.8
}

#[test]
fn torus_scattered_sample() {
    let cloud = load_csv(&data("torus.csv"), &CsvOptions::default()).expect("load torus.csv");
    assert_eq!(cloud.len(), 3000);
    assert_eq!(cloud.value_name, "f");
    assert_eq!((cloud.skipped_rows, cloud.merged_duplicates), (0, 0));
    for (p, v) in cloud.points.iter().zip(&cloud.values) {
        assert!(in_box(*p), "{p} outside the box");
        assert!((v - torus_field(*p)).abs() <= 1e-15, "f({p}) = {v}");
        // Coordinates are rounded to 6 decimals.
        for c in p.to_array() {
            assert!(((c * 1e6).round() / 1e6 - c).abs() <= 1e-15, "{c}");
        }
    }
    // Uniform in the box: roughly a share of the points sits near the ring.
    let near = cloud.values.iter().filter(|&&v| v > 0.5).count();
    assert!((150..600).contains(&near), "{near} points with f > 0.5");
}

#[test]
fn torus_lattice() {
    let cloud = load_csv(&data("torus_lattice.csv"), &CsvOptions::default())
        .expect("load torus_lattice.csv");
    assert_eq!(cloud.len(), 17 * 17 * 17);
    assert_eq!(cloud.merged_duplicates, 0);
    for (n, (p, v)) in cloud.points.iter().zip(&cloud.values).enumerate() {
        let (i, j, k) = (n % 17, (n / 17) % 17, n / 289);
        let want = DVec3::new(
            (i as f64 - 8.0) / 5.0,
            (j as f64 - 8.0) / 5.0,
            (k as f64 - 8.0) / 10.0,
        );
        assert_eq!(*p, want, "vertex {n}");
        assert!((v - torus_field(*p)).abs() <= 1e-15, "f({p}) = {v}");
    }
}

#[test]
fn thermal_probes_load_with_unit_suffixed_columns() {
    let cloud = load_csv(&data("thermal-probes/probes.csv"), &CsvOptions::default())
        .expect("load probes.csv");
    assert_eq!(cloud.value_name, "temperature_C");
    assert_eq!((cloud.len(), cloud.merged_duplicates), (245, 0));
    assert_eq!(cloud.skipped_rows, 0);
    // The first row: 339385.01,4264212.99,1680.6,150.0
    assert_eq!(
        cloud.points[0],
        DVec3::new(339_385.01, 4_264_212.99, 1680.6)
    );
    assert_eq!(cloud.values[0], 150.0);
    for (p, t) in cloud.points.iter().zip(&cloud.values) {
        assert!((330_000.0..344_000.0).contains(&p.x), "{p}");
        assert!((4_253_000.0..4_271_000.0).contains(&p.y), "{p}");
        assert!((-2_500.0..2_200.0).contains(&p.z), "{p}");
        assert!((10.0..=270.0).contains(t), "{t}");
    }
}

#[test]
fn thermal_probes_licence_files_are_shipped() {
    let provenance =
        std::fs::read_to_string(data("thermal-probes/PROVENANCE.md")).expect("PROVENANCE.md");
    assert!(provenance.contains("../_licenses/"));
    for licence in [
        "_licenses/pyvista-vtk-data.LICENSE.txt",
        "_licenses/pyvista-vtk-data.VTK-Copyright.txt",
    ] {
        assert!(data(licence).is_file(), "{licence} missing");
    }
}
