//! End-to-end test of `tetcloud probe`: a linear field comes back exactly, outside points are
//! NaN with a note, bad query points are usage errors.

#![allow(clippy::unwrap_used)]

mod common;
use common::{files_in, run_fails, run_ok, stderr, tetcloud};

#[test]
fn probe_returns_a_linear_field_and_nan_outside() {
    let dir = tempfile::tempdir().unwrap();
    let f = |x: f64, y: f64, z: f64| 2.0 + 0.5 * x - 3.0 * y + 1.25 * z;
    let mut data = String::from("x,y,z,temperature\n");
    let mut state = 12345u64;
    let mut next = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..500 {
        let (x, y, z) = (next(), next(), next());
        data += &format!("{x:?},{y:?},{z:?},{:?}\n", f(x, y, z));
    }
    let input = dir.path().join("field.csv");
    std::fs::write(&input, data).unwrap();
    let mut queries = String::from("id,X,Y,Z\n");
    for k in 0..50 {
        let t = f64::from(k) / 50.0;
        queries += &format!("{k},{},{},{}\n", 0.3 + 0.4 * t, 0.5, 0.7 - 0.4 * t);
    }
    queries += "50,2.0,2.0,2.0\n51,0.5,0.5,0.5\n";
    let qpath = dir.path().join("q.csv");
    std::fs::write(&qpath, queries).unwrap();
    let out = dir.path().join("out.csv");
    let run = run_ok(
        tetcloud()
            .arg("probe")
            .arg(&input)
            .arg("--points")
            .arg(&qpath)
            .arg("-o")
            .arg(&out),
    );
    assert!(
        stderr(&run).contains("1 of 52 query points are outside"),
        "{}",
        stderr(&run)
    );
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("x,y,z,temperature,grad_x,grad_y,grad_z,location")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 52);
    for (k, row) in rows.iter().enumerate() {
        let n: Vec<f64> = row[..7].iter().map(|c| c.parse().unwrap()).collect();
        if k == 50 {
            assert_eq!(row[7], "outside");
            assert!(n[3].is_nan() && n[4].is_nan());
            continue;
        }
        assert_eq!(row[7], "inside", "row {k}");
        let exact = f(n[0], n[1], n[2]);
        assert!(
            (n[3] - exact).abs() <= 1e-12 * 6.0,
            "row {k}: {} vs {exact}",
            n[3]
        );
        assert!(
            (n[4] - 0.5).abs() < 1e-6 && (n[5] + 3.0).abs() < 1e-6 && (n[6] - 1.25).abs() < 1e-6
        );
    }
    // Stdout without -o; --at repeated.
    let run =
        run_ok(
            tetcloud()
                .arg("probe")
                .arg(&input)
                .args(["--at", "0.5,0.5,0.5", "--at", "9,9,9"]),
        );
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert_eq!(stdout.lines().count(), 3, "{stdout}");
    assert!(stdout
        .lines()
        .nth(2)
        .unwrap()
        .ends_with("NaN,NaN,NaN,NaN,outside"));
}

#[test]
fn probe_reports_bad_queries() {
    let dir = tempfile::tempdir().unwrap();
    let input = common::data("torus.csv");
    let err = run_fails(tetcloud().arg("probe").arg(&input).args(["--at", "1,2"]), 2);
    assert!(err.contains("three finite numbers"), "{err}");
    let err = run_fails(tetcloud().arg("probe").arg(&input), 1);
    assert!(err.contains("no query points"), "{err}");
    let q = dir.path().join("q.csv");
    std::fs::write(&q, "x,y,z\n0,0,0\n1,one,2\n").unwrap();
    let err = run_fails(
        tetcloud()
            .arg("probe")
            .arg(&input)
            .arg("--points")
            .arg(&q)
            .arg("-o")
            .arg(dir.path().join("o.csv")),
        1,
    );
    assert!(err.contains("q.csv:3:2:"), "{err}");
    assert_eq!(files_in(dir.path()), ["q.csv"]);
}

/// A lattice (a CSV of complete lattice rows, as any lattice file) is probed on its boxes
/// split by the odd/even rule: a linear field comes back exactly, gradient included.
#[test]
fn a_lattice_is_probed_on_its_split_boxes() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("grid.csv");
    let mut text = String::from("x,y,z,f\n");
    for k in 0..3 {
        for j in 0..4 {
            for i in 0..3 {
                let (x, y, z) = (f64::from(i) * 0.5, f64::from(j), f64::from(k) * 2.0);
                text += &format!("{x},{y},{z},{}\n", x + 2.0 * y - 3.0 * z);
            }
        }
    }
    std::fs::write(&csv, text).unwrap();
    let o = run_ok(tetcloud().arg("probe").arg(&csv).args([
        "--at",
        "0.3,1.7,2.9",
        "--at",
        "0.9,2.2,0.4",
    ]));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("complete 3x4x3 lattice"), "{err}");
    let out = String::from_utf8_lossy(&o.stdout);
    let rows: Vec<Vec<f64>> = out
        .lines()
        .skip(1)
        .map(|l| l.split(',').take(7).map(|c| c.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 2);
    for r in rows {
        let f = r[0] + 2.0 * r[1] - 3.0 * r[2];
        assert!((r[3] - f).abs() <= 1e-12 * f.abs().max(1.0), "{r:?}");
        for (g, want) in r[4..7].iter().zip([1.0, 2.0, -3.0]) {
            assert!((g - want).abs() <= 1e-12, "{r:?}");
        }
    }
}
