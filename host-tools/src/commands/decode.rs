//! `wigbench decode` (not implemented yet).

/// Flags of `wigbench decode`.
#[derive(clap::Args)]
pub struct Args {}

/// Run `wigbench decode`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("wigbench decode is not implemented yet")
}
