//! Broken versions of the real files in `data/` give typed errors that name the file, the
//! place and the format — never a panic.

use std::path::{Path, PathBuf};

use tetcloud_io::{
    load_any, parse_any, Dataset, Format, LoadOptions, Location, Problem, ReadError,
};

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../data")
        .join(name)
}

fn bytes(name: &str) -> Vec<u8> {
    std::fs::read(data(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn text(name: &str) -> String {
    String::from_utf8(bytes(name)).expect("text")
}

/// Parses `content` as if it were the file `name` (extension and directory matter).
fn parse(name: &str, content: &[u8]) -> Result<Dataset, ReadError> {
    parse_any(content, &data(name), &LoadOptions::default())
}

fn problem(e: &ReadError) -> &Problem {
    e.problem()
        .unwrap_or_else(|| panic!("not a content error: {e}"))
}

/// Replaces the first occurrence of `from` (which must exist).
fn replace_once(s: &str, from: &str, to: &str) -> String {
    assert!(s.contains(from), "{from:?} not found");
    s.replacen(from, to, 1)
}

#[test]
fn truncated_binary_structured_points() {
    let full = bytes("ironprot-hipip/ironProt.vtk");
    let e = parse("ironprot-hipip/ironProt.vtk", &full[..10_000]).expect_err("truncated");
    assert_eq!(e.format(), Some(Format::LegacyVtk));
    assert!(
        matches!(
            e,
            ReadError::Format {
                at: Location::Byte(209),
                problem: Problem::Truncated {
                    needed: 314_432,
                    available: 9791,
                    ..
                },
                ..
            }
        ),
        "{e:?}"
    );
    let message = e.to_string();
    assert!(
        message.contains("ironProt.vtk: legacy VTK, byte 209: "),
        "{message}"
    );
    assert!(
        message.contains("needs 314432 bytes, but only 9791 are left"),
        "{message}"
    );
}

#[test]
fn a_zero_size_lattice() {
    let mut file = bytes("ironprot-hipip/ironProt.vtk");
    let at = file
        .windows(19)
        .position(|w| w == b"DIMENSIONS 68 68 68")
        .expect("dims");
    file[at + 11..at + 13].copy_from_slice(b" 0");
    let e = parse("ironprot-hipip/ironProt.vtk", &file).expect_err("zero");
    assert!(
        matches!(problem(&e), Problem::EmptyGrid { dims, .. } if dims == &[0, 68, 68]),
        "{e}"
    );
    let nhdr = replace_once(
        &text("bucky/Bucky.nhdr"),
        "sizes: 32 32 32",
        "sizes: 32 0 32",
    );
    let e = parse("bucky/Bucky.nhdr", nhdr.as_bytes()).expect_err("zero");
    assert!(matches!(problem(&e), Problem::EmptyGrid { .. }), "{e}");
    assert!(
        e.to_string()
            .contains("Bucky.nhdr:6: NRRD: the grid has dimensions 32 × 0 × 32"),
        "{e}"
    );
}

#[test]
fn wrong_counts_in_legacy_files() {
    let ascii = text("post-tets/post_ascii.vtk");
    let e = parse(
        "post-tets/post_ascii.vtk",
        replace_once(&ascii, "POINT_DATA 2288", "POINT_DATA 2287").as_bytes(),
    )
    .expect_err("count");
    assert!(
        matches!(
            problem(&e),
            Problem::CountMismatch {
                expected: 2288,
                found: 2287,
                ..
            }
        ),
        "{e}"
    );
    assert!(
        e.to_string().starts_with(&format!(
            "{}:19796: legacy VTK: ",
            data("post-tets/post_ascii.vtk").display()
        )),
        "{e}"
    );
    let e = parse(
        "post-tets/post_ascii.vtk",
        replace_once(&ascii, "CELLS 8750 43750", "CELLS 8750 43749").as_bytes(),
    )
    .expect_err("cell list size");
    assert!(
        matches!(
            problem(&e),
            Problem::CountMismatch { .. } | Problem::Unexpected { .. }
        ),
        "{e}"
    );
    let e = parse(
        "post-tets/post_ascii.vtk",
        replace_once(&ascii, "CELL_TYPES 8750", "CELL_TYPES 8749").as_bytes(),
    )
    .expect_err("types");
    assert!(
        matches!(
            problem(&e),
            Problem::Unexpected { .. } | Problem::CountMismatch { .. }
        ),
        "{e}"
    );
    // Too few points for the structured grid's dimensions.
    let office = text("office-flow/office_ascii.vtk");
    let e = parse(
        "office-flow/office_ascii.vtk",
        replace_once(&office, "DIMENSIONS 21 20 20", "DIMENSIONS 21 20 21").as_bytes(),
    )
    .expect_err("dims");
    assert!(
        matches!(problem(&e), Problem::CountMismatch { expected: 8820, .. }),
        "{e}"
    );
}

#[test]
fn a_bad_keyword_is_named_with_its_line() {
    let ascii = text("post-tets/post_ascii.vtk");
    let e = parse(
        "post-tets/post_ascii.vtk",
        replace_once(&ascii, "SCALARS Pressure", "SCALARZ Pressure").as_bytes(),
    )
    .expect_err("keyword");
    assert!(
        matches!(&e, ReadError::Format { at: Location::Line(19797), problem: Problem::Unexpected { found, .. }, .. } if found == "\"SCALARZ\""),
        "{e:?}"
    );
    let e = parse(
        "post-tets/post_ascii.vtk",
        replace_once(&ascii, "DATASET UNSTRUCTURED_GRID", "DATASET POLYDATA").as_bytes(),
    )
    .expect_err("polydata");
    assert!(matches!(problem(&e), Problem::Unsupported { .. }), "{e}");
    let e = parse(
        "post-tets/post_ascii.vtk",
        replace_once(&ascii, "POINTS 2288 float", "POINTS 2288 bit").as_bytes(),
    )
    .expect_err("bit");
    assert!(
        e.to_string()
            .contains("the array type \"bit\" is not supported"),
        "{e}"
    );
}

#[test]
fn a_cell_index_out_of_range() {
    let ascii = text("post-tets/post_ascii.vtk");
    // The first cell of the file is "4 12 1 287 0".
    let broken = replace_once(&ascii, "\n4 12 1 287 0\n", "\n4 12 1 287 2288\n");
    let e = parse("post-tets/post_ascii.vtk", broken.as_bytes()).expect_err("index");
    assert!(
        matches!(
            problem(&e),
            Problem::PointIndexOutOfRange {
                cell: 0,
                index: 2288,
                points: 2288
            }
        ),
        "{e}"
    );
    let vtu = text("post-tets/post100_ascii.vtu");
    let at = vtu.find("Name=\"connectivity\"").expect("connectivity");
    let start = at + vtu[at..].find('>').expect("tag end") + 1;
    let first = vtu[start..]
        .split_whitespace()
        .next()
        .expect("first id")
        .to_owned();
    let broken = format!(
        "{}{}",
        &vtu[..start],
        vtu[start..].replacen(&first, "-3", 1)
    );
    let e = parse("post-tets/post100_ascii.vtu", broken.as_bytes()).expect_err("negative");
    assert!(
        matches!(problem(&e), Problem::PointIndexOutOfRange { index: -3, .. }),
        "{e}"
    );
    assert_eq!(e.format(), Some(Format::Vtu));
}

#[test]
fn an_unsupported_cell_type_is_named_with_its_cell() {
    let ascii = text("post-tets/post_ascii.vtk");
    let at = ascii.find("CELL_TYPES 8750\n").expect("types") + "CELL_TYPES 8750\n".len();
    // Cell 3 becomes a triangle.
    let mut lines: Vec<String> = ascii[at..].lines().map(str::to_owned).collect();
    lines[3] = "5".to_owned();
    let broken = format!("{}{}\n", &ascii[..at], lines.join("\n"));
    let e = parse("post-tets/post_ascii.vtk", broken.as_bytes()).expect_err("triangle");
    assert!(
        matches!(
            problem(&e),
            Problem::UnsupportedCellType {
                cell: 3,
                cell_type: 5
            }
        ),
        "{e}"
    );
    assert!(
        e.to_string()
            .contains("cell 3 has VTK cell type 5 (VTK_TRIANGLE)"),
        "{e}"
    );
}

#[test]
fn nan_coordinates_and_values() {
    let ascii = text("post-tets/post_ascii.vtk");
    let e = parse(
        "post-tets/post_ascii.vtk",
        replace_once(&ascii, "\n0.5 0.0 0.0\n", "\nnan 0.0 0.0\n").as_bytes(),
    )
    .expect_err("nan");
    assert!(
        matches!(
            problem(&e),
            Problem::NonFinite {
                what: "point",
                index: 0,
                ..
            }
        ),
        "{e}"
    );
    let office = text("office-flow/office_ascii.vtk");
    let at = office.find("LOOKUP_TABLE default\n").expect("scalars") + 21;
    let first = office[at..]
        .split_whitespace()
        .next()
        .expect("value")
        .to_owned();
    let broken = format!(
        "{}{}",
        &office[..at],
        office[at..].replacen(&first, "inf", 1)
    );
    let e = parse("office-flow/office_ascii.vtk", broken.as_bytes()).expect_err("inf");
    assert!(
        matches!(
            problem(&e),
            Problem::NonFinite {
                what: "value",
                index: 0,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn a_missing_value_name_lists_the_arrays() {
    let e = load_any(
        &data("post-tets/post.vtk"),
        &LoadOptions::default().with_value("pressure"),
    )
    .expect_err("case matters");
    assert!(
        matches!(problem(&e), Problem::MissingArray { available, .. } if available == &["Pressure"]),
        "{e}"
    );
    let e = load_any(
        &data("post-tets/post_default.vtu"),
        &LoadOptions::default().with_value("T"),
    )
    .expect_err("vtu");
    assert!(
        e.to_string().contains(
            "VTU: there is no data array named \"T\"; the file has the arrays \"Pressure\""
        ),
        "{e}"
    );
}

#[test]
fn broken_nrrd_data() {
    let dir = tempfile::tempdir().expect("tempdir");
    let raw = bytes("bucky/Bucky.raw");
    std::fs::write(dir.path().join("Bucky.raw"), &raw[..30_000]).expect("write");
    let header = dir.path().join("Bucky.nhdr");
    std::fs::write(&header, bytes("bucky/Bucky.nhdr")).expect("write");
    let e = load_any(&header, &LoadOptions::default()).expect_err("short");
    assert!(
        matches!(
            problem(&e),
            Problem::Truncated {
                needed: 32_768,
                available: 30_000,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.path().ends_with("Bucky.raw"), "{}", e.path().display());
    // One byte too many: the sizes or the type must be wrong.
    let mut long = raw.clone();
    long.push(0);
    std::fs::write(dir.path().join("Bucky.raw"), &long).expect("write");
    let e = load_any(&header, &LoadOptions::default()).expect_err("long");
    assert!(
        matches!(
            problem(&e),
            Problem::CountMismatch {
                expected: 32_768,
                found: 32_769,
                ..
            }
        ),
        "{e}"
    );
    std::fs::remove_file(dir.path().join("Bucky.raw")).expect("rm");
    let e = load_any(&header, &LoadOptions::default()).expect_err("missing");
    assert!(matches!(e, ReadError::Io { .. }), "{e:?}");
    assert!(e.to_string().contains("Bucky.raw"), "{e}");
    // A bad header line, an unsupported encoding, a missing field.
    let nhdr = text("bucky/Bucky.nhdr");
    for (from, to, needle) in [
        (
            "encoding: raw",
            "encoding: bzip2",
            "the encoding \"bzip2\" is not supported",
        ),
        (
            "dimension: 3",
            "dimension: 2",
            "NRRD: the number of sizes (dimension): expected 2, found 3",
        ),
        ("sizes: 32 32 32", "sizes: 32 32", "expected 3, found 2"),
        (
            "type: uchar",
            "type: int64",
            "the type \"int64\" is not supported",
        ),
        (
            "type: uchar",
            "type: short",
            "an \"endian\" field for 2-byte int16 data",
        ),
        (
            "spacings: 1 1 1",
            "spacings 1 1 1",
            "a \"field: value\" line",
        ),
        ("encoding: raw\n", "", "a \"encoding\" field"),
    ] {
        let e =
            parse("bucky/Bucky.nhdr", replace_once(&nhdr, from, to).as_bytes()).expect_err(needle);
        assert!(e.to_string().contains(needle), "{e}");
        assert_eq!(e.format(), Some(Format::Nrrd));
    }
}

#[test]
fn broken_vtu_data() {
    let file = bytes("post-tets/post_raw_zlib64.vtu");
    let name = "post-tets/post_raw_zlib64.vtu";
    // Wrong endianness: the block headers become absurd sizes.
    let swapped = String::from_utf8_lossy(&file).contains("LittleEndian");
    assert!(swapped);
    let pos = file
        .windows(12)
        .position(|w| w == b"LittleEndian")
        .expect("byte order");
    let mut big = file.clone();
    big.splice(pos..pos + 12, b"BigEndian".iter().copied());
    let e = parse(name, &big).expect_err("big endian");
    assert!(matches!(problem(&e), Problem::Truncated { .. }), "{e}");
    // Truncated appended data.
    let e = parse(name, &file[..file.len() - 5000]).expect_err("truncated");
    assert!(matches!(problem(&e), Problem::Truncated { .. }), "{e}");
    // A corrupt zlib stream (the first compressed block of the first array).
    let start = file.windows(2).rposition(|w| w == b" _").expect("appended") + 2;
    let mut bad = file.clone();
    for b in &mut bad[start + 40..start + 60] {
        *b ^= 0x5a;
    }
    let e = parse(name, &bad).expect_err("zlib");
    assert!(
        matches!(
            problem(&e),
            Problem::Decode { .. } | Problem::CountMismatch { .. }
        ),
        "{e}"
    );
    // Refused features.
    let text = String::from_utf8_lossy(&file).into_owned();
    for (from, to, needle) in [
        (
            "vtkZLibDataCompressor",
            "vtkLZ4DataCompressor",
            "the compressor \"vtkLZ4DataCompressor\" is not supported",
        ),
        (
            "type=\"UnstructuredGrid\"",
            "type=\"ImageData\"",
            "the VTK XML data set type \"ImageData\" is not supported",
        ),
        ("</Points>", "</Pointz>", "well-formed XML"),
    ] {
        let pos = text.find(from).expect(from);
        let mut broken = file[..pos].to_vec();
        broken.extend_from_slice(to.as_bytes());
        broken.extend_from_slice(&file[pos + from.len()..]);
        let e = parse(name, &broken).expect_err(needle);
        assert!(e.to_string().contains(needle), "{e}");
    }
}

#[test]
fn detection_by_content_with_the_extension_as_tie_breaker() {
    // A legacy file named .csv is still read as VTK.
    let post = bytes("post-tets/post.vtk");
    assert!(matches!(
        parse_any(&post, Path::new("post.csv"), &LoadOptions::default()),
        Ok(Dataset::Mesh(_))
    ));
    let nhdr = bytes("bucky/Bucky.nhdr");
    assert!(matches!(
        parse("bucky/Bucky.txt", &nhdr),
        Ok(Dataset::Lattice(_))
    ));
    let vtu = bytes("post-tets/post100_base64.vtu");
    assert!(matches!(
        parse_any(&vtu, Path::new("x.xml"), &LoadOptions::default()),
        Ok(Dataset::Mesh(_))
    ));
    // Content that matches nothing: the extension decides what the error says.
    let csv = b"x,y,z,f\n0,0,0,1\n";
    let e = parse_any(csv, Path::new("m.vtk"), &LoadOptions::default()).expect_err("not vtk");
    assert!(e.to_string().contains("m.vtk:1: legacy VTK: expected the first line \"# vtk DataFile Version x.y\", found \"x,y,z,f\""), "{e}");
    let e = parse_any(csv, Path::new("m.nrrd"), &LoadOptions::default()).expect_err("not nrrd");
    assert!(
        e.to_string().contains("NRRD: expected the magic line"),
        "{e}"
    );
    let e = parse_any(csv, Path::new("m.vtu"), &LoadOptions::default()).expect_err("not vtu");
    assert_eq!(e.format(), Some(Format::Vtu));
    // ironProt.vtk as a CSV (what `tetcloud render` did before): now a lattice.
    assert!(matches!(
        load_any(
            &data("ironprot-hipip/ironProt.vtk"),
            &LoadOptions::default()
        ),
        Ok(Dataset::Lattice(_))
    ));
}
