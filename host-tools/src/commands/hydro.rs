//! `wigbench hydro` (not implemented yet).

/// Flags of `wigbench hydro`.
#[derive(clap::Args)]
pub struct Args {}

/// Run `wigbench hydro`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("wigbench hydro is not implemented yet")
}
