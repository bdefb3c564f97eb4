//! `wigbench calib` (not implemented yet).

/// Flags of `wigbench calib`.
#[derive(clap::Args)]
pub struct Args {}

/// Run `wigbench calib`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("wigbench calib is not implemented yet")
}
