//! `tetcloud mesh`: load, tetrahedralize, validate, write.

use clap::Args;

/// Arguments of `tetcloud mesh`.
#[derive(Args, Debug)]
pub struct MeshArgs {
    /// Input point cloud (CSV).
    pub input: std::path::PathBuf,
}

/// Runs `tetcloud mesh`.
pub fn run(_args: &MeshArgs) -> anyhow::Result<()> {
    anyhow::bail!("not implemented yet")
}
