//! What the trial commands share: the criteria and body flags, the pose of a grasps file, the
//! hand of a plan, a local thread pool and a progress bar (the trials run in
//! `boxgrasp_sim::run_trials`).

use std::io::IsTerminal;

use boxgrasp::simulation::{BodyKind, SuccessCriterion};
use boxgrasp_sim::TrialBatch;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// The success criteria of a comma-separated list (`authors`, `release`, `lift`, or `all`),
/// in the order given, each once. `paper` (the old name of `release`) and `both` (the old
/// default, `release,lift`) still work, with a warning.
///
/// # Errors
/// An unknown name.
pub fn parse_criteria(flag: &str, names: &[String]) -> anyhow::Result<Vec<SuccessCriterion>> {
    let mut criteria = Vec::new();
    for name in names.iter().flat_map(|n| n.split(',')) {
        let found = match name.trim() {
            "all" => SuccessCriterion::ALL.to_vec(),
            "both" => {
                eprintln!("warning: {flag} both is now release,lift (authors is a third)");
                vec![SuccessCriterion::Release, SuccessCriterion::Lift]
            }
            other => {
                let (criterion, alias) =
                    SuccessCriterion::parse(other).map_err(|e| anyhow::anyhow!("{flag}: {e}"))?;
                if alias {
                    eprintln!(
                        "warning: {flag} {other} is the old name of `release` (the authors' \
                         second script); their Table I rule is `authors`"
                    );
                }
                vec![criterion]
            }
        };
        for c in found {
            if !criteria.contains(&c) {
                criteria.push(c);
            }
        }
    }
    if criteria.is_empty() {
        anyhow::bail!("{flag}: no success criterion given (authors, release, lift or all)");
    }
    Ok(criteria)
}

/// The trial options of `simulate` and `batch`.
#[derive(clap::Args)]
pub struct TrialArgs {
    /// The object's body: `mesh` (default for meshes) or `hulls` (one convex hull per leaf box;
    /// the default, and the only body, of a point cloud).
    #[arg(long, value_enum)]
    pub body: Option<BodyArg>,
    /// Worker threads (default: one per core). Results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// The object's mass, kg (default: its volume at the hand file's density, 548 kg/m^3).
    #[arg(long = "mass")]
    pub mass_kg: Option<f64>,
}

/// `--body`: what the object's rigid body is made of.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum BodyArg {
    /// Convex parts of the mesh (needs a mesh).
    Mesh,
    /// One convex hull per leaf box of the decomposition (point clouds, open scans).
    Hulls,
}

impl BodyArg {
    pub fn kind(self) -> BodyKind {
        match self {
            BodyArg::Mesh => BodyKind::Mesh,
            BodyArg::Hulls => BodyKind::Hulls,
        }
    }
}

/// The hand of a grasps file: `--hand` when given, else the built-in the plan names. The name
/// in a file is never read as a path (a grasps file could name any file on the machine).
///
/// # Errors
/// The plan names a hand that is not built in, and no `--hand` was given.
pub fn hand_of_plan(
    hand_arg: Option<&str>,
    plan: &boxgrasp::output::PlanFile,
) -> anyhow::Result<boxgrasp::hand::HandModel> {
    if let Some(name_or_path) = hand_arg {
        return Ok(boxgrasp::hand::load_hand(name_or_path)?);
    }
    let name = &plan.hand.name;
    if boxgrasp::hand::preset_toml(name).is_none() {
        let shown: String = name.chars().take(80).flat_map(char::escape_default).collect();
        anyhow::bail!(
            "the grasps were planned with the hand `{shown}`, which is not built in ({}): pass \
             its hand file with --hand FILE",
            boxgrasp::hand::PRESET_NAMES.join(", ")
        );
    }
    Ok(boxgrasp::hand::load_hand(name)?)
}

/// A pool of `threads` workers (`None`: one per core).
pub fn pool(threads: Option<usize>) -> anyhow::Result<rayon::ThreadPool> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    if let Some(n) = threads
        && !(1..=4 * cores).contains(&n)
    {
        anyhow::bail!("--threads {n}: give 1 to {} (4 per core of this machine)", 4 * cores);
    }
    Ok(rayon::ThreadPoolBuilder::new().num_threads(threads.unwrap_or(0)).build()?)
}

/// Run `work` with a batch on `pool` whose progress shows in a bar on stderr (trials per
/// second and time left; hidden when stderr is not a terminal), cleared when it returns.
pub fn with_progress<T>(
    label: &str,
    pool: &rayon::ThreadPool,
    work: impl FnOnce(&TrialBatch<'_>) -> T,
) -> T {
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
    if !std::io::stderr().is_terminal() || !super::report::progress() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    let style =
        ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} trials, {per_sec}, {eta} left")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
    bar.set_style(style);
    bar.set_message(label.to_string());
    let progress = |done: usize, total: usize| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    };
    let result = work(&TrialBatch { pool: Some(pool), progress: Some(&progress), cancel: None });
    bar.finish_and_clear();
    result
}
