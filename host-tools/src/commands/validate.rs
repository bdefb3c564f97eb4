//! `wigbench validate` (not implemented yet).

/// Flags of `wigbench validate`.
#[derive(clap::Args)]
pub struct Args {}

/// Run `wigbench validate`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("wigbench validate is not implemented yet")
}
