//! `tetcloud render`: owned by the rendering work (issue 4).

use clap::Args;

/// Arguments of `tetcloud render`.
#[derive(Args, Debug)]
pub struct RenderArgs {
    /// Input point cloud (CSV).
    pub input: std::path::PathBuf,
}

/// Runs `tetcloud render`.
pub fn run(_args: &RenderArgs) -> anyhow::Result<()> {
    anyhow::bail!("`tetcloud render` is not implemented yet; use `tetcloud mesh`")
}
