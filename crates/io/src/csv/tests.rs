//! Unit and property tests of the CSV loader: every error kind with its location, the
//! delimiters, comments, quotes, column rules and duplicate merging.

use std::path::Path;

use proptest::prelude::*;
use proptest::test_runner::Config as ProptestConfig;
use tetcloud_geom::DVec3;

use super::records::Splitter;
use super::*;

const PATH: &str = "test.csv";

fn parse(text: &str) -> Result<PointCloud, LoadError> {
    parse_opts(text, &CsvOptions::default())
}

fn parse_opts(text: &str, opts: &CsvOptions) -> Result<PointCloud, LoadError> {
    let fast = parse_with(text.as_bytes(), Path::new(PATH), opts, Splitter::Auto);
    // The csv-crate path must agree with the fast path wherever both apply.
    let slow = parse_with(text.as_bytes(), Path::new(PATH), opts, Splitter::CsvCrate);
    assert_eq!(
        format!("{fast:?}"),
        format!("{slow:?}"),
        "fast path and csv crate disagree on {text:?}"
    );
    fast
}

fn ok(text: &str) -> PointCloud {
    match parse(text) {
        Ok(cloud) => cloud,
        Err(e) => panic!("{text:?} should load, but: {e}"),
    }
}

fn err(text: &str) -> LoadError {
    err_opts(text, &CsvOptions::default())
}

fn err_opts(text: &str, opts: &CsvOptions) -> LoadError {
    match parse_opts(text, opts) {
        Ok(cloud) => panic!("{text:?} should fail, but loaded {cloud:?}"),
        Err(e) => e,
    }
}

fn p(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

fn named(x: &str, y: &str, z: &str) -> CsvOptions {
    CsvOptions {
        x: Some(x.into()),
        y: Some(y.into()),
        z: Some(z.into()),
        ..CsvOptions::default()
    }
}

// ---------------------------------------------------------------- basic loading

#[test]
fn loads_points_values_and_name_in_file_order() {
    let c = ok("x,y,z,f\n1,2,3,4\n-1.5,2e3,.5,-0\n");
    assert_eq!(c.points, [p(1.0, 2.0, 3.0), p(-1.5, 2000.0, 0.5)]);
    assert_eq!(c.values, [4.0, -0.0]);
    assert_eq!(c.value_name, "f");
    assert_eq!((c.skipped_rows, c.merged_duplicates), (0, 0));
    assert!(c.skipped_messages.is_empty());
    assert_eq!(c.path, Path::new(PATH));
    assert_eq!(c.len(), 2);
}

#[test]
fn seventeen_digit_numbers_are_exact() {
    let x = 0.123_456_789_012_345_68_f64;
    let c = ok(&format!(
        "x,y,z,v\n{x:?},{:?},{:?},{:?}\n",
        -x,
        x * 1e-300,
        x * 1e300
    ));
    assert_eq!(c.points[0].x.to_bits(), x.to_bits());
    assert_eq!(c.points[0].y.to_bits(), (-x).to_bits());
    assert_eq!(c.points[0].z.to_bits(), (x * 1e-300).to_bits());
    assert_eq!(c.values[0].to_bits(), (x * 1e300).to_bits());
}

#[test]
fn load_csv_reads_a_file_and_reports_io_errors() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("a.csv");
    std::fs::write(&path, "x,y,z,v\n0,0,0,1\n").expect("write");
    let c = load_csv(&path, &CsvOptions::default()).expect("load");
    assert_eq!(c.path, path);
    assert_eq!(c.values, [1.0]);

    let missing = dir.path().join("missing.csv");
    let e = load_csv(&missing, &CsvOptions::default()).expect_err("missing file");
    assert!(matches!(e, LoadError::Io { .. }), "{e:?}");
    assert_eq!(e.path(), missing);
    assert!(e.to_string().starts_with("could not read "), "{e}");
    assert!(e.to_string().contains("missing.csv"), "{e}");
}

// ---------------------------------------------------------------- delimiters

#[test]
fn delimiters_are_sniffed_from_the_header() {
    let expected = [p(1.0, 2.0, 3.0), p(5.0, 6.0, 7.0)];
    for text in [
        "x,y,z,v\n1,2,3,4\n5,6,7,8\n",
        "x;y;z;v\n1;2;3;4\n5;6;7;8\n",
        "x\ty\tz\tv\n1\t2\t3\t4\n5\t6\t7\t8\n",
        "x y z v\n1 2 3 4\n5 6 7 8\n",
        "  x   y  z  v  \n 1  2   3 4\n5 6 7 8   \n",
        "x , y , z , v\n 1 , 2 , 3 , 4 \n5,6,7,8\n",
    ] {
        let c = ok(text);
        assert_eq!(c.points, expected, "{text:?}");
        assert_eq!(c.values, [4.0, 8.0], "{text:?}");
        assert_eq!(c.value_name, "v", "{text:?}");
    }
}

#[test]
fn sniffing_prefers_comma_then_semicolon_then_tab() {
    use super::columns::sniff_delimiter;
    assert_eq!(sniff_delimiter(b"x;y,z"), Delimiter::Comma);
    assert_eq!(sniff_delimiter(b"x\ty;z"), Delimiter::Semicolon);
    assert_eq!(sniff_delimiter(b"x\ty z"), Delimiter::Tab);
    assert_eq!(sniff_delimiter(b"x y  z"), Delimiter::Whitespace);
    assert_eq!(sniff_delimiter(b"\"a,b\";y;z"), Delimiter::Semicolon);
}

#[test]
fn explicit_delimiter_overrides_the_sniffed_one() {
    // A tab in the header makes it tab-separated; runs of blanks must then be asked for.
    let text = "x  y\tz v\n1 2\t3 4\n";
    assert!(matches!(err(text), LoadError::MissingColumn { .. }));
    let opts = CsvOptions {
        delimiter: Some(Delimiter::Whitespace),
        ..CsvOptions::default()
    };
    assert_eq!(parse_opts(text, &opts).expect("load").values, [4.0]);

    // The header "x;y;z;v,w" would be sniffed as comma-separated.
    let opts = CsvOptions {
        delimiter: Some(Delimiter::Semicolon),
        ..CsvOptions::default()
    };
    let c = parse_opts("x;y;z;v,w\n1;2;3;4,5\n", &opts);
    let e = c.expect_err("4,5 is not a number");
    assert!(
        matches!(e, LoadError::NotANumber { ref text, .. } if text == "4,5"),
        "{e:?}"
    );
}

#[test]
fn crlf_bom_and_missing_final_newline_are_accepted() {
    let c = ok("\u{feff}x,y,z,v\r\n1,2,3,4\r\n5,6,7,8");
    assert_eq!(c.points, [p(1.0, 2.0, 3.0), p(5.0, 6.0, 7.0)]);
    assert_eq!(c.value_name, "v");
    let c = ok("x y z v\r\n1 2 3 4\r\n");
    assert_eq!(c.values, [4.0]);
}

// ---------------------------------------------------------------- comments, blank lines

#[test]
fn comments_and_blank_lines_are_skipped_and_counted_in_line_numbers() {
    let text = "# generated\n\n# x,y,z\nx,y,z,v\n# one\n1,2,3,4\n\n   \n  # indented\n5,6,7,oops\n";
    let e = err(text);
    assert_eq!(e.line(), Some(10), "{e}");
    assert_eq!(e.column(), Some(4), "{e}");
    let c = ok(&text.replace("oops", "8"));
    assert_eq!(c.values, [4.0, 8.0]);
    let c = ok(&text.replace("oops", "8").replace(',', " "));
    assert_eq!(c.values, [4.0, 8.0]);
}

#[test]
fn a_comment_line_may_hold_quotes_and_delimiters() {
    let c = ok("x,y,z,v\n# a \"quoted, note\n1,2,3,\"4\"\n");
    assert_eq!(c.values, [4.0]);
}

// ---------------------------------------------------------------- quotes

#[test]
fn quoted_fields_are_accepted() {
    let c = ok("\"x\",\"y\",\"z\",\"temp, C\",label\n\"1\",2,3,\" 4.5 \",\"a \"\"b\"\", c\"\n");
    assert_eq!(c.points, [p(1.0, 2.0, 3.0)]);
    assert_eq!(c.values, [4.5]);
    assert_eq!(c.value_name, "temp, C");
}

#[test]
fn quoted_fields_may_span_lines_in_delimited_files() {
    // The note's line break moves the following rows down one physical line.
    let text = "x,y,z,v,note\n1,2,3,4,\"two\nlines\"\n5,6,7,x,n\n";
    let e = err(text);
    assert_eq!(e.line(), Some(4), "{e}");
}

#[test]
fn quoted_fields_in_whitespace_separated_files() {
    let c = ok("x y z \"temp C\" note\n1 2 3 \"4\" \"a \"\"quoted\"\" note\"\n");
    assert_eq!(c.value_name, "temp C");
    assert_eq!(c.values, [4.0]);
    let e = err("x y z v\n1 2 3 \"4\n");
    assert!(matches!(e, LoadError::Malformed { line: 2, .. }), "{e:?}");
    assert!(e.to_string().contains("not closed"), "{e}");
    let e = err("x y z v\n1 2 3 \"4\"5\n");
    assert!(matches!(e, LoadError::Malformed { line: 2, .. }), "{e:?}");
}

// ---------------------------------------------------------------- column rules

#[test]
fn coordinate_names_are_case_insensitive() {
    let c = ok("X,Y,Z,V\n1,2,3,4\n");
    assert_eq!(c.points, [p(1.0, 2.0, 3.0)]);
}

#[test]
fn columns_may_come_in_any_order() {
    let c = ok("v,z,id,x,y\n4,3,9,1,2\n");
    assert_eq!(c.points, [p(1.0, 2.0, 3.0)]);
    assert_eq!(c.value_name, "v");
}

#[test]
fn the_default_value_is_the_first_non_coordinate_column() {
    let c = ok("x,y,z,density,temperature\n1,2,3,4,5\n");
    assert_eq!((c.value_name.as_str(), c.values[0]), ("density", 4.0));
    let c = ok("id,x,y,z,t\n7,1,2,3,4\n");
    assert_eq!((c.value_name.as_str(), c.values[0]), ("id", 7.0));
}

#[test]
fn the_value_column_can_be_chosen_by_name() {
    let text = "x,y,z,density,Temperature,label\n1,2,3,4,5,a\n";
    for name in ["Temperature", "temperature"] {
        let opts = CsvOptions {
            value: Some(name.into()),
            ..CsvOptions::default()
        };
        let c = parse_opts(text, &opts).expect("load");
        assert_eq!((c.value_name.as_str(), c.values[0]), ("Temperature", 5.0));
    }
    // A coordinate may serve as the value.
    let opts = CsvOptions {
        value: Some("z".into()),
        ..CsvOptions::default()
    };
    let c = parse_opts(text, &opts).expect("load");
    assert_eq!((c.value_name.as_str(), c.values[0]), ("z", 3.0));
}

#[test]
fn unit_suffixed_coordinate_names_are_recognised() {
    for header in [
        "x_m,y_m,z_m,temperature_C",
        "X (m),Y (m),Z (m),t",
        "x[km],y[km],z[km],t",
        "x_m,y,z_ft,t",
    ] {
        let c = ok(&format!("{header}\n1,2,3,4\n"));
        assert_eq!(c.points, [p(1.0, 2.0, 3.0)], "{header}");
        assert_eq!(c.values, [4.0], "{header}");
    }
    // A plain name wins over a suffixed one.
    let c = ok("x_m,x,y,z,v\n9,1,2,3,4\n");
    assert_eq!(c.points, [p(1.0, 2.0, 3.0)]);
    assert_eq!((c.value_name.as_str(), c.values[0]), ("x_m", 9.0));
    // But "xylophone" is no x coordinate.
    let e = err("xylophone,y,z,v\n1,2,3,4\n");
    assert!(
        matches!(
            e,
            LoadError::MissingColumn {
                role: ColumnRole::X,
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn coordinate_columns_can_be_named_explicitly() {
    let opts = named("east", "north", "Up");
    let c = parse_opts("east,north,up,t\n1,2,3,4\n", &opts).expect("load");
    assert_eq!(c.points, [p(1.0, 2.0, 3.0)]);
    assert_eq!(c.value_name, "t");
    // An exact match wins over a case-insensitive one.
    let opts = named("A", "b", "c");
    let c = parse_opts("a,A,b,c,v\n9,1,2,3,4\n", &opts).expect("load");
    assert_eq!(c.points, [p(1.0, 2.0, 3.0)]);
    assert_eq!(c.value_name, "a");
}

#[test]
fn missing_columns_are_reported_with_the_available_ones() {
    let e = err("x,y,depth,v\n1,2,3,4\n");
    match &e {
        LoadError::MissingColumn {
            line,
            role,
            available,
            ..
        } => {
            assert_eq!((*line, *role), (1, ColumnRole::Z));
            assert_eq!(available, &["x", "y", "depth", "v"]);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        e.to_string(),
        "test.csv:1: no column named \"z\" or \"z_<unit>\" for the z coordinate; the columns \
         are: \"x\", \"y\", \"depth\", \"v\"."
    );

    let opts = CsvOptions {
        value: Some("pressure".into()),
        ..CsvOptions::default()
    };
    let e = err_opts("# c\nx,y,z,v\n1,2,3,4\n", &opts);
    assert!(
        matches!(
            e,
            LoadError::MissingColumn {
                line: 2,
                role: ColumnRole::Value,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("named \"pressure\""), "{e}");

    let e = err("x,y,z\n1,2,3\n");
    assert!(
        matches!(
            e,
            LoadError::MissingColumn {
                role: ColumnRole::Value,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("besides the coordinates"), "{e}");
}

#[test]
fn ambiguous_columns_are_reported() {
    let e = err("x_m,x_ft,y,z,v\n1,2,3,4,5\n");
    match &e {
        LoadError::AmbiguousColumn {
            role, candidates, ..
        } => {
            assert_eq!(*role, ColumnRole::X);
            assert_eq!(candidates, &["x_m", "x_ft"]);
        }
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("name the one to use"), "{e}");
    let e = err("X,x,y,z,v\n1,2,3,4,5\n");
    assert!(matches!(e, LoadError::AmbiguousColumn { .. }), "{e:?}");
    let opts = CsvOptions {
        value: Some("t".into()),
        ..CsvOptions::default()
    };
    let e = err_opts("x,y,z,T,t2,T\n1,2,3,4,5,6\n", &opts);
    assert!(
        matches!(
            e,
            LoadError::AmbiguousColumn {
                role: ColumnRole::Value,
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn one_column_cannot_be_two_coordinates() {
    let e = err_opts("a,b,c,v\n1,2,3,4\n", &named("a", "a", "c"));
    assert!(matches!(e, LoadError::InvalidOption { .. }), "{e:?}");
    assert!(e.to_string().contains("\"a\""), "{e}");
}

// ---------------------------------------------------------------- cell errors

#[test]
fn a_non_numeric_cell_is_located_exactly() {
    let e = err("x,y,z,temp\n1,2,3,4\n1,2,abc,4\n");
    match &e {
        LoadError::NotANumber { path, at, text } => {
            assert_eq!(path, Path::new(PATH));
            assert_eq!(
                at,
                &CellLocation {
                    line: 3,
                    column: 3,
                    column_name: "z".into()
                }
            );
            assert_eq!(text, "abc");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        e.to_string(),
        "test.csv:3:3: the cell \"abc\" in column 3 (\"z\") is not a number."
    );
    assert_eq!((e.line(), e.column()), (Some(3), Some(3)));
}

#[test]
fn the_leftmost_bad_cell_is_reported() {
    let e = err("v,x,y,z\nbad,1,zz,3\n");
    assert_eq!(e.column(), Some(1), "{e}");
    let e = err("x,y,z,v\n1,zz,3,bad\n");
    assert_eq!(e.column(), Some(2), "{e}");
}

#[test]
fn only_used_columns_must_be_numbers() {
    let c = ok("x,y,z,v,label\n1,2,3,4,hello\n");
    assert_eq!(c.values, [4.0]);
}

#[test]
fn an_empty_cell_is_an_error() {
    let e = err("x,y,z,v\n1,,3,4\n");
    assert!(
        matches!(&e, LoadError::EmptyCell { at, .. } if at.line == 2 && at.column == 2 && at.column_name == "y"),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        "test.csv:2:2: the cell in column 2 (\"y\") is empty; expected a number."
    );
    let e = err("x,y,z,v\n1,2,3,\"  \"\n");
    assert!(matches!(e, LoadError::EmptyCell { .. }), "{e:?}");
}

#[test]
fn nan_and_infinities_are_errors() {
    for bad in ["NaN", "nan", "inf", "-inf", "+Infinity", "1e400", "-1e309"] {
        let e = err(&format!("x,y,z,v\n0,0,0,1\n1,2,3,{bad}\n"));
        match &e {
            LoadError::NonFinite { at, text, .. } => {
                assert_eq!((at.line, at.column, at.column_name.as_str()), (3, 4, "v"));
                assert_eq!(text, bad);
            }
            other => panic!("{bad}: {other:?}"),
        }
        assert!(e.to_string().contains("not a finite number"), "{e}");
        assert!(e.to_string().starts_with("test.csv:3:4: "), "{e}");
    }
}

#[test]
fn odd_but_valid_numbers_are_accepted() {
    let c = ok("x,y,z,v\n+1,1.,.5,1E-3\n-0,0e0,2E+2,1e-320\n");
    assert_eq!(c.points, [p(1.0, 1.0, 0.5), p(-0.0, 0.0, 200.0)]);
    assert_eq!(c.values, [1e-3, 1e-320]);
}

#[test]
fn bad_bytes_are_reported_not_panicked_on() {
    let data = b"x,y,z,v\n1,2,3,\xff\xfe\n";
    let e = parse_with(
        data,
        Path::new(PATH),
        &CsvOptions::default(),
        Splitter::Auto,
    )
    .expect_err("invalid UTF-8");
    assert!(matches!(e, LoadError::NotANumber { .. }), "{e:?}");
    assert_eq!(e.line(), Some(2));
}

#[test]
fn long_cells_are_shortened_in_messages() {
    let long = "a".repeat(500);
    let e = err(&format!("x,y,z,v\n1,2,3,{long}\n"));
    let LoadError::NotANumber { text, .. } = &e else {
        panic!("{e:?}")
    };
    assert_eq!(text.chars().count(), MAX_QUOTED_CHARS + 1);
    assert!(text.ends_with('…'));
}

// ---------------------------------------------------------------- ragged rows

#[test]
fn a_short_row_names_the_missing_column() {
    let e = err("x,y,z,value\n1,2,3,4\n1,2,3\n");
    match &e {
        LoadError::Ragged {
            line,
            column,
            column_name,
            expected,
            found,
            text,
            ..
        } => {
            assert_eq!((*line, *column, *expected, *found), (3, 4, 4, 3));
            assert_eq!(column_name.as_deref(), Some("value"));
            assert_eq!(text, "1,2,3");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        e.to_string(),
        "test.csv:3:4: the row has 3 fields but the header has 4 (column 4, \"value\", is \
         missing); the row is \"1,2,3\"."
    );
}

#[test]
fn a_long_row_names_the_extra_column() {
    let e = err("x y z v\n1 2 3 4 5\n");
    assert!(
        matches!(&e, LoadError::Ragged { line: 2, column: 5, column_name: None, expected: 4, found: 5, text, .. } if text == "1 2 3 4 5"),
        "{e:?}"
    );
    assert!(e.to_string().contains("(column 5 is extra)"), "{e}");
}

// ---------------------------------------------------------------- whole-file errors

#[test]
fn an_empty_file_is_an_error() {
    for text in ["", "\n\n", "# only a comment\n", "  \n# c\n\t\n"] {
        let e = err(text);
        assert!(matches!(e, LoadError::Empty { .. }), "{text:?}: {e:?}");
        assert!(
            e.to_string().starts_with("test.csv: the file is empty"),
            "{e}"
        );
    }
}

#[test]
fn a_header_without_rows_is_an_error() {
    let e = err("# c\nx,y,z,v\n# nothing\n\n");
    assert!(matches!(e, LoadError::NoDataRows { line: 2, .. }), "{e:?}");
    assert_eq!(
        e.to_string(),
        "test.csv:2: the header row is not followed by any data rows."
    );
}

#[test]
fn a_missing_header_is_an_error() {
    let e = err("\n1,2,3,4\n5,6,7,8\n");
    assert!(
        matches!(&e, LoadError::MissingHeader { line: 2, column: 1, text, .. } if text == "1"),
        "{e:?}"
    );
    assert!(e.to_string().contains("should be a header"), "{e}");
}

#[test]
fn a_bad_tolerance_is_an_error() {
    for tol in [-1.0, f64::NAN, f64::INFINITY] {
        let opts = CsvOptions {
            merge_tolerance: Some(tol),
            ..CsvOptions::default()
        };
        let e = err_opts("x,y,z,v\n1,2,3,4\n", &opts);
        assert!(matches!(e, LoadError::InvalidOption { .. }), "{e:?}");
    }
}

// ---------------------------------------------------------------- skipping invalid rows

#[test]
fn invalid_rows_are_skipped_only_when_asked() {
    let text = "x,y,z,v\n1,2,3,4\n1,2,x,4\n1,2\n5,6,7,nan\n5,6,7,8\n";
    let e = err(text);
    assert_eq!(e.line(), Some(3));
    let opts = CsvOptions {
        skip_invalid: true,
        ..CsvOptions::default()
    };
    let c = parse_opts(text, &opts).expect("skipping");
    assert_eq!(c.points, [p(1.0, 2.0, 3.0), p(5.0, 6.0, 7.0)]);
    assert_eq!(c.skipped_rows, 3);
    assert_eq!(c.skipped_messages.len(), 3);
    assert!(
        c.skipped_messages[0].starts_with("test.csv:3:3: "),
        "{:?}",
        c.skipped_messages
    );
    assert!(
        c.skipped_messages[1].starts_with("test.csv:4:3: "),
        "{:?}",
        c.skipped_messages
    );
    assert!(
        c.skipped_messages[2].starts_with("test.csv:5:4: "),
        "{:?}",
        c.skipped_messages
    );
}

#[test]
fn only_the_first_skipped_messages_are_kept() {
    let mut text = String::from("x,y,z,v\n");
    for i in 0..25 {
        text.push_str(&format!("{i},0,0,bad\n{i},1,0,1\n"));
    }
    let opts = CsvOptions {
        skip_invalid: true,
        ..CsvOptions::default()
    };
    let c = parse_opts(&text, &opts).expect("skipping");
    assert_eq!((c.len(), c.skipped_rows), (25, 25));
    assert_eq!(c.skipped_messages.len(), MAX_SKIPPED_MESSAGES);
}

#[test]
fn skipping_does_not_hide_header_problems() {
    let opts = CsvOptions {
        skip_invalid: true,
        ..CsvOptions::default()
    };
    let e = err_opts("a,b,c\n1,2,3\n", &opts);
    assert!(matches!(e, LoadError::MissingColumn { .. }), "{e:?}");
    let e = err_opts("x,y,z,v\nq,2,3,4\n1,2\n", &opts);
    match &e {
        LoadError::AllRowsInvalid { skipped, first, .. } => {
            assert_eq!(*skipped, 2);
            assert!(first.starts_with("test.csv:2:1: "), "{first}");
        }
        other => panic!("{other:?}"),
    }
}

// ---------------------------------------------------------------- duplicates

#[test]
fn exact_duplicates_are_merged_with_averaged_values() {
    let c = ok("x,y,z,v\n0,0,0,1\n1,0,0,5\n0,0,0,2\n0.0,0e0,-0,6\n1,0,0,5\n");
    assert_eq!(c.points, [p(0.0, 0.0, 0.0), p(1.0, 0.0, 0.0)]);
    assert_eq!(c.values, [3.0, 5.0]);
    assert_eq!(c.merged_duplicates, 3);
}

#[test]
fn merging_keeps_the_first_position_and_equal_values_exactly() {
    // -0.0 and 0.0 are one point; the first spelling stays.
    let c = ok("x,y,z,v\n-0,0,0,0.1\n0,0,0,0.1\n0,-0,0,0.1\n");
    assert_eq!(c.len(), 1);
    assert!(c.points[0].x.is_sign_negative());
    assert_eq!(c.values[0].to_bits(), 0.1_f64.to_bits());
    assert_eq!(c.merged_duplicates, 2);
}

#[test]
fn close_points_merge_only_with_a_tolerance() {
    let text = "x,y,z,v\n0,0,0,1\n0.001,0,0,3\n1,0,0,5\n";
    assert_eq!(ok(text).len(), 3);
    let opts = CsvOptions {
        merge_tolerance: Some(0.01),
        ..CsvOptions::default()
    };
    let c = parse_opts(text, &opts).expect("load");
    assert_eq!(c.points, [p(0.0, 0.0, 0.0), p(1.0, 0.0, 0.0)]);
    assert_eq!(c.values, [2.0, 5.0]);
    assert_eq!(c.merged_duplicates, 1);
}

#[test]
fn tolerance_is_strict_and_zero_means_exact() {
    let text = "x,y,z,v\n0,0,0,1\n0.5,0,0,3\n0,0,0,5\n";
    let with = |tol| CsvOptions {
        merge_tolerance: Some(tol),
        ..CsvOptions::default()
    };
    assert_eq!(parse_opts(text, &with(0.5)).expect("load").len(), 2);
    assert_eq!(parse_opts(text, &with(0.0)).expect("load").len(), 2);
    let c = parse_opts(text, &with(0.500_000_1)).expect("load");
    assert_eq!((c.len(), c.values[0]), (1, 3.0));
}

#[test]
fn tolerance_merging_is_not_transitive() {
    // Each point is 0.9 from the next: 1 joins 0, 2 is 1.8 from 0 and stays, 3 joins 2.
    let c = parse_opts(
        "x,y,z,v\n0,0,0,0\n0.9,0,0,1\n1.8,0,0,2\n2.7,0,0,3\n",
        &CsvOptions {
            merge_tolerance: Some(1.0),
            ..CsvOptions::default()
        },
    )
    .expect("load");
    assert_eq!(c.points, [p(0.0, 0.0, 0.0), p(1.8, 0.0, 0.0)]);
    assert_eq!(c.values, [0.5, 2.5]);
    assert_eq!(c.merged_duplicates, 2);
}

#[test]
fn a_point_joins_the_nearest_earlier_representative() {
    let c = parse_opts(
        "x,y,z,v\n0,0,0,0\n1.5,0,0,10\n0.8,0,0,4\n",
        &CsvOptions {
            merge_tolerance: Some(1.0),
            ..CsvOptions::default()
        },
    )
    .expect("load");
    assert_eq!(c.points, [p(0.0, 0.0, 0.0), p(1.5, 0.0, 0.0)]);
    assert_eq!(c.values, [0.0, 7.0]);
}

// ---------------------------------------------------------------- cases found by the properties

#[test]
fn a_carriage_return_inside_a_line_is_not_a_line_break() {
    // The csv crate's default would end the record at the `\r`; the fast path does not.
    let e = err("x;y;z;v\n1;4\r;x;2\n");
    assert!(
        matches!(e, LoadError::NotANumber { ref text, .. } if text == "x"),
        "{e:?}"
    );
    assert_eq!((e.line(), e.column()), (Some(2), Some(3)));
}

#[test]
fn a_line_of_blank_cells_is_a_blank_line() {
    let e = err("x\ty\tz\tv\n\t\n");
    assert!(matches!(e, LoadError::NoDataRows { line: 1, .. }), "{e:?}");
    let c = ok("x,y,z,v\n1,2,3,4\n,,,\n , ,\t, \n");
    assert_eq!(c.len(), 1);
}

#[test]
fn quoted_files_count_comment_lines_before_a_record() {
    // The csv crate reports a record's position before the comments it skipped.
    let e = err("\"x\",y,z,v\n# a\n# b\n1,oops,3,4\n");
    assert_eq!((e.line(), e.column()), (Some(4), Some(2)), "{e}");
}

#[test]
fn an_exact_duplicate_follows_its_first_occurrence_into_a_near_merge() {
    // (2.1,3,1.1) joins (2.1,2,0) within 1.5; its exact repeat goes with it, although
    // (0.7,3,1.1) would be nearer to the repeat.
    let c = parse_opts(
        "x,y,z,v\n2.1,2,0,0\n2.1,3,1.1,0\n0.7,3,1.1,0\n2.1,3,1.1,3\n",
        &CsvOptions {
            merge_tolerance: Some(1.5),
            ..CsvOptions::default()
        },
    )
    .expect("load");
    assert_eq!(c.points, [p(2.1, 2.0, 0.0), p(0.7, 3.0, 1.1)]);
    assert_eq!(c.values, [1.0, 0.0]);
}

// ---------------------------------------------------------------- properties

/// The reference for merging: the rule of `merge.rs`, by brute force. Exact duplicates are
/// grouped first; then each distinct point, in first-occurrence order, joins the nearest
/// earlier representative closer than `tol` (ties: the earliest) or becomes one.
fn brute_force_merge(points: &[DVec3], values: &[f64], tol: f64) -> (Vec<DVec3>, Vec<f64>) {
    let mut distinct: Vec<(DVec3, Vec<f64>)> = Vec::new();
    for (&q, &v) in points.iter().zip(values) {
        match distinct.iter_mut().find(|(d, _)| *d == q) {
            Some((_, vs)) => vs.push(v),
            None => distinct.push((q, vec![v])),
        }
    }
    let mut reps: Vec<(DVec3, Vec<f64>)> = Vec::new();
    for (q, vs) in distinct {
        let near = reps
            .iter()
            .enumerate()
            .map(|(k, (r, _))| ((*r - q).length_squared(), k))
            .filter(|&(d2, _)| d2 < tol * tol)
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        match near {
            Some((_, k)) => reps[k].1.extend(vs),
            None => reps.push((q, vs)),
        }
    }
    let means = reps
        .iter()
        .map(|(_, m)| m.iter().sum::<f64>() / m.len() as f64)
        .collect();
    (reps.into_iter().map(|(r, _)| r).collect(), means)
}

fn csv_text(rows: &[(DVec3, f64)]) -> String {
    let mut text = String::from("x,y,z,v\n");
    for (q, v) in rows {
        text.push_str(&format!("{:?},{:?},{:?},{v:?}\n", q.x, q.y, q.z));
    }
    text
}

fn config(cases: u32, seed: u64) -> ProptestConfig {
    tetcloud_testkit::proptest_config(cases, seed)
}

/// Finite doubles of every magnitude, including subnormals and signed zeros.
fn any_finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL | proptest::num::f64::ZERO,
        -10.0..10.0,
    ]
}

proptest! {
    #![proptest_config(config(500, 0x7e7c_10ad))]

    #[test]
    fn written_numbers_load_bit_exactly(
        rows in prop::collection::vec((any_finite(), any_finite(), any_finite(), any_finite()), 1..40),
        delimiter in prop::sample::select(vec![",", ";", "\t", " ", "  \t "]),
    ) {
        let mut text = ["x", "y", "z", "value"].join(delimiter);
        text.push('\n');
        for (x, y, z, v) in &rows {
            text.push_str(&[x, y, z, v].map(|c| format!("{c:?}")).join(delimiter));
            text.push('\n');
        }
        let c = parse(&text).map_err(|e| TestCaseError::fail(e.to_string()))?;
        // Compare with exact merging done by brute force (random doubles rarely repeat).
        let points: Vec<DVec3> = rows.iter().map(|r| DVec3::new(r.0, r.1, r.2)).collect();
        let values: Vec<f64> = rows.iter().map(|r| r.3).collect();
        let (ref_points, _) = brute_force_merge(&points, &values, 0.0);
        prop_assert_eq!(c.len(), ref_points.len());
        for (got, want) in c.points.iter().zip(&ref_points) {
            prop_assert_eq!(got.to_array().map(f64::to_bits), want.to_array().map(f64::to_bits));
        }
        if c.merged_duplicates == 0 {
            for (got, want) in c.values.iter().zip(&values) {
                prop_assert_eq!(got.to_bits(), want.to_bits());
            }
        }
    }

    #[test]
    fn merging_matches_brute_force(
        cells in prop::collection::vec((0u8..4, 0u8..4, 0u8..3, -5i32..5), 1..120),
        tol in prop::sample::select(vec![0.0, 0.3, 1.0, 1.5, 2.5]),
    ) {
        // Coarse coordinates make exact and near duplicates common.
        let rows: Vec<(DVec3, f64)> = cells
            .iter()
            .map(|&(x, y, z, v)| {
                (DVec3::new(f64::from(x) * 0.7, f64::from(y), f64::from(z) * 1.1), f64::from(v))
            })
            .collect();
        let opts = CsvOptions { merge_tolerance: Some(tol), ..CsvOptions::default() };
        let c = parse_opts(&csv_text(&rows), &opts).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let points: Vec<DVec3> = rows.iter().map(|r| r.0).collect();
        let values: Vec<f64> = rows.iter().map(|r| r.1).collect();
        let (ref_points, ref_values) = brute_force_merge(&points, &values, tol);
        prop_assert_eq!(&c.points, &ref_points);
        prop_assert_eq!(c.merged_duplicates, rows.len() - ref_points.len());
        for (got, want) in c.values.iter().zip(&ref_values) {
            prop_assert!((got - want).abs() <= 1e-12 * want.abs().max(1.0), "{} vs {}", got, want);
        }
    }

    #[test]
    fn errors_name_the_physical_line_and_column(
        rows in prop::collection::vec(prop::sample::select(vec!["1,2,3,4", "# c", "", "  ", "5,6,7,8"]), 0..30),
        bad_column in 0usize..4,
        tail in prop::collection::vec(prop::sample::select(vec!["1,2,3,4", "# c", ""]), 0..5),
        crlf in any::<bool>(),
    ) {
        let mut lines = vec!["x,y,z,v".to_owned()];
        lines.extend(rows.iter().map(|s| (*s).to_owned()));
        let mut bad = ["1", "2", "3", "4"];
        bad[bad_column] = "oops";
        lines.push(bad.join(","));
        let bad_line = lines.len() as u64;
        lines.extend(tail.iter().map(|s| (*s).to_owned()));
        let text = lines.join(if crlf { "\r\n" } else { "\n" });
        let e = parse(&text).expect_err("a bad cell");
        prop_assert_eq!(e.line(), Some(bad_line));
        prop_assert_eq!(e.column(), Some(bad_column + 1));
        let is_not_a_number = matches!(&e, LoadError::NotANumber { text, .. } if text == "oops");
        prop_assert!(is_not_a_number, "{:?}", e);
    }

    #[test]
    fn fast_path_and_csv_crate_agree_on_messy_text(
        lines in prop::collection::vec(
            prop::collection::vec(prop::sample::select(vec![
                "1", "-2.5", "x", "", " 3 ", "nan", "#", "1e999", "\t", "4\r", "0",
            ]), 0..6),
            0..12,
        ),
        delimiter in prop::sample::select(vec![",", ";", "\t"]),
        skip_invalid in any::<bool>(),
    ) {
        let mut text = ["x", "y", "z", "v"].join(delimiter);
        for cells in &lines {
            text.push('\n');
            text.push_str(&cells.join(delimiter));
        }
        // `parse_opts` asserts that both splitters give the same result or the same error.
        let opts = CsvOptions { skip_invalid, ..CsvOptions::default() };
        let _ = parse_opts(&text, &opts);
    }
}

#[test]
fn planar_files_load_with_z_zero_only_when_allowed() {
    let text = "lon,x_km,y_km,temp\n9,0,0,1.5\n9,1,0,2\n9,0,2,3\n";
    // Required (the default): the missing z is named.
    let e = err(text);
    assert!(
        matches!(
            e,
            LoadError::MissingColumn {
                role: ColumnRole::Z,
                ..
            }
        ),
        "{e}"
    );
    let planar = CsvOptions {
        z_column: ZColumn::Optional,
        ..CsvOptions::default()
    };
    let cloud = parse_opts(text, &planar).unwrap();
    assert_eq!(
        cloud.points,
        [p(0.0, 0.0, 0.0), p(1.0, 0.0, 0.0), p(0.0, 2.0, 0.0)]
    );
    assert_eq!(cloud.value_name, "lon");
    assert_eq!(
        cloud.coordinate_names,
        [Some("x_km".to_owned()), Some("y_km".to_owned()), None]
    );
    // A 3D file under Optional still reads its z, and names it.
    let cloud = parse_opts("x,y,z,f\n0,0,5,1\n", &planar).unwrap();
    assert_eq!(cloud.points, [p(0.0, 0.0, 5.0)]);
    assert_eq!(cloud.coordinate_names[2].as_deref(), Some("z"));
    // An explicitly named z must exist, and an ambiguous one is still an error.
    let named_z = CsvOptions {
        z: Some("depth".into()),
        ..planar.clone()
    };
    assert!(matches!(
        err_opts(text, &named_z),
        LoadError::MissingColumn {
            role: ColumnRole::Z,
            ..
        }
    ));
    assert!(matches!(
        err_opts("x,y,z_a,z_b,f\n0,0,0,0,1\n", &planar),
        LoadError::AmbiguousColumn {
            role: ColumnRole::Z,
            ..
        }
    ));
    // Bad cells of planar rows are still reported at their column.
    let e = err_opts("x,y,f\n0,0,1\n1,zero,2\n", &planar);
    assert!(
        e.to_string().contains(":3:2:"),
        "the bad cell is line 3, column 2: {e}"
    );
}
