//! `boxgrasp render`.

/// Options of `boxgrasp render`.
#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`boxgrasp render` is not built yet")
}
