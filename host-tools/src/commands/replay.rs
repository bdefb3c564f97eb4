//! `wigbench replay` (not implemented yet).

/// Flags of `wigbench replay`.
#[derive(clap::Args)]
pub struct Args {}

/// Run `wigbench replay`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("wigbench replay is not implemented yet")
}
