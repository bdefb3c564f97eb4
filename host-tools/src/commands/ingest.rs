//! `wigbench ingest` (not implemented yet).

/// Flags of `wigbench ingest`.
#[derive(clap::Args)]
pub struct Args {}

/// Run `wigbench ingest`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("wigbench ingest is not implemented yet")
}
