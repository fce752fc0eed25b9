//! Draws the legend and axes over a synthetic gradient at 512² (or, with `--torus`, over a
//! real render of the paper's torus field) and writes the PNG.
//!
//! ```sh
//! cargo run -p tetcloud-annotate --example demo -- out.png
//! cargo run --release -p tetcloud-annotate --example demo -- --torus torus.png [SIZE]
//! ```

#[path = "../tests/support/scenes.rs"]
mod scenes;

use std::process::ExitCode;

fn main() -> ExitCode {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let torus = args.first().is_some_and(|a| a == "--torus");
    if torus {
        args.remove(0);
    }
    let Some(out) = args.first() else {
        eprintln!("usage: demo [--torus] OUT.png [SIZE]");
        return ExitCode::FAILURE;
    };
    let size: u32 = match args.get(1).map(|s| s.parse()) {
        None => 512,
        Some(Ok(s)) if (1..=8192).contains(&s) => s,
        Some(_) => {
            eprintln!("SIZE must be a whole number from 1 to 8192");
            return ExitCode::FAILURE;
        }
    };
    let (image, spec) = if torus {
        (scenes::torus_frame(size), scenes::torus_annotations())
    } else {
        (scenes::gradient(size), scenes::gradient_annotations())
    };
    // The best of 5 runs (the shared machine's load moves single timings a lot).
    let mut seconds = f64::INFINITY;
    let mut result = None;
    for _ in 0..5 {
        let mut annotated = image.clone();
        let start = std::time::Instant::now();
        let drawn = tetcloud_annotate::annotate(&mut annotated, &scenes::camera(size), &spec);
        seconds = seconds.min(start.elapsed().as_secs_f64());
        result = Some((annotated, drawn));
    }
    let Some((image, drawn)) = result else {
        return ExitCode::FAILURE;
    };
    if let Err(e) = image.save(out) {
        eprintln!("{out}: {e}");
        return ExitCode::FAILURE;
    }
    let texts: Vec<&str> = drawn.labels.iter().map(|l| l.text.as_str()).collect();
    println!(
        "{out}: {} labels in {:.1} ms (best of 5): {}",
        texts.len(),
        seconds * 1e3,
        texts.join(" ")
    );
    if std::env::var_os("DEMO_DEBUG").is_some() {
        for l in &drawn.labels {
            println!("{:?} {:?} {:?}", l.kind, l.text, l.rect);
        }
    }
    ExitCode::SUCCESS
}
