//! `boxgrasp merge DIR`: a dataset folder of `boxgrasp batch` gathered into Table I and one
//! dataset file per format (the work is `boxgrasp::dataset::merge`).

use std::path::PathBuf;

/// Options of `boxgrasp merge`.
#[derive(clap::Args)]
pub struct Args {
    /// The folder `boxgrasp batch --out DIR` wrote (every shard's, when they share it).
    pub dir: PathBuf,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let merged = boxgrasp::dataset::merge(&args.dir)?;
    let names: Vec<String> = merged
        .written
        .iter()
        .map(|p| p.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned()))
        .collect();
    let mut text = merged.markdown.clone();
    text += &format!(
        "{} objects, {} grasps merged into {}: {}\n",
        merged.objects,
        merged.grasps,
        args.dir.display(),
        names.join(", ")
    );
    for error in merged.failed.iter().take(10) {
        text += &format!("  failed: {}: {}\n", error.id, error.message);
    }
    if merged.failed.len() > 10 {
        text += &format!("  ... and {} more (objects/ID/error.json)\n", merged.failed.len() - 10);
    }
    super::emit(&mut std::io::stdout(), &text)?;
    let mut left_out = Vec::new();
    if !merged.failed.is_empty() {
        left_out.push(format!("{} objects failed", merged.failed.len()));
    }
    if let Some(first) = merged.pending.first() {
        left_out.push(format!("{} are not done yet (first: {first})", merged.pending.len()));
    }
    if !left_out.is_empty() {
        let message = format!(
            "{}: they are not in the merged files; run `boxgrasp batch` again, then merge",
            left_out.join(" and ")
        );
        return Err(super::Exit { code: super::batch::SOME_FAILED, message }.into());
    }
    Ok(())
}
