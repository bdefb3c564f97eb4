//! `wigbench stability` (not implemented yet).

/// Flags of `wigbench stability`.
#[derive(clap::Args)]
pub struct Args {}

/// Run `wigbench stability`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("wigbench stability is not implemented yet")
}
