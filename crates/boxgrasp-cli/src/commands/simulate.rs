//! `boxgrasp simulate`.

/// Options of `boxgrasp simulate`.
#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`boxgrasp simulate` is not built yet")
}
