//! `wigbench aero` (not implemented yet).

/// Flags of `wigbench aero`.
#[derive(clap::Args)]
pub struct Args {}

/// Run `wigbench aero`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("wigbench aero is not implemented yet")
}
