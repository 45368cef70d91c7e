//! `boxgrasp decompose`.

/// Options of `boxgrasp decompose`.
#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`boxgrasp decompose` is not built yet")
}
