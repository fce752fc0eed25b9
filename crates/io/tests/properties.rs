//! Property tests: `parse_any` never panics on mutated or truncated versions of small real
//! files, and `detect_lattice` finds exactly the complete, equally spaced lattices.

use std::path::{Path, PathBuf};

use proptest::prelude::*;
use tetcloud_geom::DVec3;
use tetcloud_io::{detect_lattice, load_csv, parse_any, CsvOptions, LoadOptions};

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../data")
        .join(name)
}

fn bytes(name: &str) -> Vec<u8> {
    std::fs::read(data(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The fuzzed inputs: small real files, each with the name it is parsed under. Bucky becomes
/// an attached NRRD (raw and gzip) so no second file is involved.
fn corpus() -> Vec<(&'static str, Vec<u8>)> {
    let header = String::from_utf8(bytes("bucky/Bucky.nhdr")).expect("text");
    let header: String = header
        .lines()
        .filter(|l| !l.starts_with("data file"))
        .map(|l| format!("{l}\n"))
        .collect();
    let raw = bytes("bucky/Bucky.raw");
    let mut attached = format!("{header}\n").into_bytes();
    attached.extend(&raw);
    let mut gz = format!("{}\n", header.replace("encoding: raw", "encoding: gzip")).into_bytes();
    {
        use std::io::Write;
        let mut enc = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
        enc.write_all(&raw).expect("gzip");
        gz.extend(enc.finish().expect("gzip"));
    }
    vec![
        ("bucky.nrrd", attached),
        ("bucky_gz.nrrd", gz),
        ("post100_ascii.vtu", bytes("post-tets/post100_ascii.vtu")),
        ("post100_binary.vtu", bytes("post-tets/post100_binary.vtu")),
        ("post100_base64.vtu", bytes("post-tets/post100_base64.vtu")),
        (
            "post_raw_zlib64.vtu",
            bytes("post-tets/post_raw_zlib64.vtu"),
        ),
        ("post.vtk", bytes("post-tets/post.vtk")),
        ("office.binary.vtk", bytes("office-flow/office.binary.vtk")),
        ("ironProt.vtk", bytes("ironprot-hipip/ironProt.vtk")),
        // The header and first rows of the ASCII files.
        (
            "post_ascii.vtk",
            bytes("post-tets/post_ascii.vtk")[..6000].to_vec(),
        ),
        (
            "disk.vtk",
            bytes("disk-out-ref/disk_out_ref_hex.vtk")[..6000].to_vec(),
        ),
    ]
}

/// One edit of a file: truncation, byte flips in the first kilobytes (where the headers and
/// the small arrays are), a run of random bytes written over, a range deleted, or a digit
/// changed (counts and sizes).
#[derive(Clone, Debug)]
enum Edit {
    Truncate(f64),
    Flip(Vec<(f64, u8)>),
    Overwrite(f64, Vec<u8>),
    Delete(f64, usize),
    Digit(f64, u8),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (0.0..1.0f64).prop_map(Edit::Truncate),
        prop::collection::vec((0.0..1.0f64, 1u8..=255), 1..6).prop_map(Edit::Flip),
        (0.0..1.0f64, prop::collection::vec(any::<u8>(), 1..12))
            .prop_map(|(at, b)| Edit::Overwrite(at, b)),
        (0.0..1.0f64, 1usize..64).prop_map(|(at, n)| Edit::Delete(at, n)),
        (0.0..1.0f64, b'0'..=b'9').prop_map(|(at, d)| Edit::Digit(at, d)),
    ]
}

fn apply(file: &[u8], edits: &[Edit]) -> Vec<u8> {
    let mut f = file.to_vec();
    for e in edits {
        // Positions favour the first 4 KiB, where a small change matters most.
        let pos = |at: f64, len: usize| {
            let span = if at < 0.7 { len.min(4096) } else { len };
            ((at * span as f64) as usize).min(len.saturating_sub(1))
        };
        match e {
            Edit::Truncate(at) => f.truncate((at * f.len() as f64) as usize),
            Edit::Flip(flips) => {
                for &(at, x) in flips {
                    if !f.is_empty() {
                        let p = pos(at, f.len());
                        f[p] ^= x;
                    }
                }
            }
            Edit::Overwrite(at, b) => {
                let p = pos(*at, f.len());
                for (k, &v) in b.iter().enumerate() {
                    if let Some(slot) = f.get_mut(p + k) {
                        *slot = v;
                    }
                }
            }
            Edit::Delete(at, n) => {
                let p = pos(*at, f.len());
                let end = (p + n).min(f.len());
                f.drain(p..end);
            }
            Edit::Digit(at, d) => {
                let p = pos(*at, f.len());
                if let Some(k) = f[p..].iter().position(u8::is_ascii_digit) {
                    f[p + k] = *d;
                }
            }
        }
    }
    f
}

proptest! {
    #![proptest_config(tetcloud_testkit::proptest_config(200, 0x6c6f_6164))]

    #[test]
    fn parse_any_never_panics_on_broken_real_files(
        which in 0usize..11,
        edits in prop::collection::vec(edit(), 1..4),
        value in prop::option::of("[A-Za-z]{1,8}"),
    ) {
        let corpus = corpus();
        let (name, file) = &corpus[which % corpus.len()];
        let broken = apply(file, &edits);
        let opts = LoadOptions { value, ..LoadOptions::default() };
        // Ok or a typed error; a panic fails the test. Every error names the file.
        if let Err(e) = parse_any(&broken, Path::new(name), &opts) {
            let message = e.to_string();
            prop_assert!(message.contains(name), "{}", message);
            prop_assert!(message.ends_with('.'), "{}", message);
        }
    }

    #[test]
    fn lattices_are_found_in_any_row_order(
        dims in [2usize..6, 2usize..6, 2usize..6],
        origin in [-5i32..5, -5i32..5, -5i32..5],
        step in [1u32..40, 1u32..40, 1u32..40],
        seed in any::<u64>(),
    ) {
        // Coordinates as decimals, as a CSV file holds them: origin/10 + i·step/100.
        let coord = |axis: usize, i: usize| -> f64 {
            let text = format!("{}", f64::from(origin[axis]) / 10.0 + i as f64 * f64::from(step[axis]) / 100.0);
            text.parse().expect("number")
        };
        let mut rows = Vec::new();
        for k in 0..dims[2] {
            for j in 0..dims[1] {
                for i in 0..dims[0] {
                    rows.push((DVec3::new(coord(0, i), coord(1, j), coord(2, k)), (i + 10 * j + 100 * k) as f64));
                }
            }
        }
        // A seeded shuffle.
        let mut r = tetcloud_testkit::rng(seed);
        for n in (1..rows.len()).rev() {
            let m = rand::Rng::gen_range(&mut r, 0..=n);
            rows.swap(n, m);
        }
        let (points, values): (Vec<DVec3>, Vec<f64>) = rows.iter().copied().unzip();
        let l = detect_lattice(&points, &values).expect("a lattice");
        prop_assert_eq!(l.dims, dims);
        for k in 0..dims[2] {
            for j in 0..dims[1] {
                for i in 0..dims[0] {
                    prop_assert_eq!(l.values[l.index(i, j, k)], (i + 10 * j + 100 * k) as f64);
                }
            }
        }
        // One point missing, one point moved off its plane by a thousandth of the step.
        prop_assert!(detect_lattice(&points[1..], &values[1..]).is_none());
        let mut moved = points.clone();
        moved[0].y += f64::from(step[1]) / 100.0 * 1e-3;
        prop_assert!(detect_lattice(&moved, &values).is_none());
    }
}

fn torus_lattice() -> (Vec<DVec3>, Vec<f64>) {
    let cloud = load_csv(&data("torus_lattice.csv"), &CsvOptions::default()).expect("csv");
    (cloud.points, cloud.values)
}

#[test]
fn torus_lattice_and_its_near_misses() {
    let (points, values) = torus_lattice();
    let l = detect_lattice(&points, &values).expect("17³");
    assert_eq!(l.dims, [17, 17, 17]);
    // One point missing.
    let mut p = points.clone();
    let mut v = values.clone();
    p.remove(2000);
    v.remove(2000);
    assert!(detect_lattice(&p, &v).is_none());
    // One point replaced by a duplicate of another: the count is right, a combination is not.
    let mut p = points.clone();
    p[2000] = p[2001];
    assert!(detect_lattice(&p, &values).is_none());
    // One point moved by 1e-9 (its coordinate becomes an 18th distinct x).
    let mut p = points.clone();
    p[2000].x += 1e-9;
    assert!(detect_lattice(&p, &values).is_none());
    // Unequal spacing: every point of the plane z = 0.8 moved to z = 0.81.
    let p: Vec<DVec3> = points
        .iter()
        .map(|&q| {
            if q.z == 0.8 {
                DVec3::new(q.x, q.y, 0.81)
            } else {
                q
            }
        })
        .collect();
    assert!(detect_lattice(&p, &values).is_none());
    // A whole plane moved by far less than the spacing but more than rounding: 1e-12.
    let p: Vec<DVec3> = points
        .iter()
        .map(|&q| {
            if q.z == 0.0 {
                DVec3::new(q.x, q.y, 1e-12)
            } else {
                q
            }
        })
        .collect();
    assert!(detect_lattice(&p, &values).is_none());
}
