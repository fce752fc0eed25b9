//! Prints what `load_any` reads from each file given: the detected format, the data set's
//! shape, and the value's name, type and range.
//!
//! `cargo run -p tetcloud-io --example inspect -- data/ironprot-hipip/ironProt.vtk [--value NAME]`

use std::path::PathBuf;

use tetcloud_io::{detect_format, load_any, Dataset, LoadOptions};

fn main() {
    let mut args = std::env::args().skip(1);
    let mut files = Vec::new();
    let mut options = LoadOptions::default();
    while let Some(a) = args.next() {
        if a == "--value" {
            options.value = args.next();
        } else {
            files.push(PathBuf::from(a));
        }
    }
    let mut failed = false;
    for path in files {
        let head = std::fs::read(&path).unwrap_or_default();
        let format = detect_format(&path, &head[..head.len().min(4096)]);
        match load_any(&path, &options) {
            Ok(d) => {
                let v = d.values();
                let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let extra = match &d {
                    Dataset::Lattice(l) => format!(
                        ", origin {}, spacing {}, {} ({:?})",
                        l.origin,
                        l.spacing,
                        l.sample_type.name(),
                        l.value_location
                    ),
                    Dataset::Curvilinear(g) => {
                        format!(", {} ({:?})", g.sample_type.name(), g.value_location)
                    }
                    Dataset::Mesh(m) => {
                        format!(", {} ({:?})", m.sample_type.name(), m.value_location)
                    }
                    Dataset::Points(_) => String::new(),
                };
                println!(
                    "{}: {format}: {}; value {:?} in [{lo}, {hi}]{extra}",
                    path.display(),
                    d.describe(),
                    d.value_name()
                );
            }
            Err(e) => {
                failed = true;
                eprintln!("{e}");
            }
        }
    }
    if failed {
        std::process::exit(1);
    }
}
