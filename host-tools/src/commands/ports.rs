//! `wigbench ports` (not implemented yet).

/// Flags of `wigbench ports`.
#[derive(clap::Args)]
pub struct Args {}

/// Run `wigbench ports`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("wigbench ports is not implemented yet")
}
