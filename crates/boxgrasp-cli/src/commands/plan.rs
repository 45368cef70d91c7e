//! `boxgrasp plan`.

/// Options of `boxgrasp plan`.
#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`boxgrasp plan` is not built yet")
}
