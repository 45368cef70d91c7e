//! `boxgrasp evaluate`.

/// Options of `boxgrasp evaluate`.
#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`boxgrasp evaluate` is not built yet")
}
