//! Hostile inputs to the readers, each a named regression test: files built to exhaust memory
//! or to be read forever must be refused with a typed error that names the file.

use std::io::Write;
use std::path::Path;

use tetcloud_io::{parse_any, LoadOptions, Problem, ReadError};

fn parse(name: &str, content: &[u8]) -> Result<tetcloud_io::Dataset, ReadError> {
    parse_any(content, Path::new(name), &LoadOptions::default())
}

/// A detached NRRD header naming a device as its data file (`/dev/zero` never ends) is
/// refused before reading it.
#[cfg(unix)]
#[test]
fn nrrd_data_file_that_is_a_device_is_refused() {
    let header =
        b"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: /dev/zero\n";
    let e = parse("/tmp/device.nhdr", header).expect_err("a device");
    assert!(
        matches!(e.problem(), Some(Problem::Unsupported { .. })),
        "{e:?}"
    );
    let message = e.to_string();
    assert!(
        message.starts_with("/tmp/device.nhdr:6: NRRD: "),
        "{message}"
    );
    assert!(message.contains("not a regular file"), "{message}");
}

/// A gzip NRRD whose data inflates to far more than its 8 samples (10 MB of zeros in 10 KB)
/// is refused after inflating just past the 8 bytes it needs.
#[test]
fn nrrd_gzip_bomb_is_not_inflated_past_the_data() {
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
    gz.write_all(&vec![0u8; 10_000_000]).expect("in memory");
    let bomb = gz.finish().expect("in memory");
    assert!(bomb.len() < 20_000, "{}", bomb.len());
    let mut file =
        b"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: gzip\n\n".to_vec();
    // The compressed data starts right after the header's blank line.
    let start = file.len();
    file.extend_from_slice(&bomb);
    let e = parse("bomb.nrrd", &file).expect_err("too much data");
    let message = e.to_string();
    assert!(
        message.contains(&format!(
            "bomb.nrrd: NRRD, byte {start}: expected 8 bytes of the data"
        )),
        "{message}"
    );
    assert!(
        message.contains("after decompression, found more"),
        "{message}"
    );
}

/// An appended-data offset past the end of the file: the error names the byte where the
/// appended data starts (which is too short), not the offset beyond the end of the file
/// (found by the `readers` proptest equivalent on a mutated `post100_binary.vtu`).
#[test]
fn vtu_appended_offset_past_the_end_names_a_byte_in_the_file() {
    let file = br#"<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64">
<UnstructuredGrid><Piece NumberOfPoints="4" NumberOfCells="1">
<PointData Scalars="f"><DataArray type="Float64" Name="f" format="ascii">0 1 2 3</DataArray></PointData>
<Points><DataArray type="Float64" NumberOfComponents="3" format="appended" offset="1000"/></Points>
<Cells>
<DataArray type="Int64" Name="connectivity" format="ascii">0 1 2 3</DataArray>
<DataArray type="Int64" Name="offsets" format="ascii">4</DataArray>
<DataArray type="UInt8" Name="types" format="ascii">10</DataArray>
</Cells>
</Piece></UnstructuredGrid>
<AppendedData encoding="raw">_0123456789</AppendedData></VTKFile>
"#;
    let e = parse("offset.vtu", file).expect_err("offset past the end");
    let start = file
        .windows(2)
        .position(|w| w == b">_")
        .expect("appended data") as u64
        + 2;
    assert!(
        matches!(e, ReadError::Format { at: tetcloud_io::Location::Byte(b), .. } if b == start),
        "{e}"
    );
    assert!(e.to_string().contains("needs 1000 bytes"), "{e}");
}

/// A legacy VTK file that ends on its title line, without a line end: the end of the file is
/// on line 2, not on a line 3 that does not exist (found by the `readers` proptest
/// equivalent).
#[test]
fn legacy_vtk_ending_without_a_line_end_names_the_last_line() {
    let e = parse("short.vtk", b"# vtk DataFile Version 3.0\ntitle").expect_err("no mode");
    assert_eq!(
        e.to_string(),
        "short.vtk:2: legacy VTK: expected ASCII or BINARY, found the end of the file."
    );
    let e = parse("short.vtk", b"# vtk DataFile Version 3.0\ntitle\n").expect_err("no mode");
    assert!(e.to_string().starts_with("short.vtk:3: "), "{e}");
}
