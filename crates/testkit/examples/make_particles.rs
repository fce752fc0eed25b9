//! Writes the synthetic clustered particle set (`tetcloud_testkit::clustered_particles`,
//! seed 2000, 10,000 points) as a CSV of coordinates only, for the README's DTFE picture.
//!
//! ```sh
//! cargo run -p tetcloud-testkit --example make_particles -- data/particles/clustered.csv
//! ```

use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    let Some(out) = std::env::args().nth(1) else {
        eprintln!("usage: make_particles OUT.csv");
        return ExitCode::FAILURE;
    };
    let points = tetcloud_testkit::clustered_particles(2000, 10_000);
    let mut text = String::from(
        "# Synthetic clustered particles: 15% uniform, 85% in 24 Plummer spheres (see\n# tetcloud_testkit::clustered_particles, seed 2000). No value column: tetcloud renders\n# their DTFE density.\nx,y,z\n",
    );
    for p in &points {
        text.push_str(&format!("{:.6},{:.6},{:.6}\n", p.x, p.y, p.z));
    }
    let write = std::fs::File::create(&out).and_then(|mut f| f.write_all(text.as_bytes()));
    if let Err(e) = write {
        eprintln!("{out}: {e}");
        return ExitCode::FAILURE;
    }
    println!("{out}: {} points", points.len());
    ExitCode::SUCCESS
}
