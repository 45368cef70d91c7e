//! `boxgrasp info`.

/// Options of `boxgrasp info`.
#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`boxgrasp info` is not built yet")
}
