//! `boxgrasp batch MANIFEST --out DIR`: plan and simulate every object of a manifest (or a
//! glob), or one shard of it, each into `DIR/objects/ID/`, resumable (the work is
//! `boxgrasp_sim::run_batch`).

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use boxgrasp::dataset::{BatchConfig, Manifest, Shard};
use boxgrasp::hand;
use boxgrasp_sim::dataset::{BatchProgress, ObjectEvent, ObjectOutcome};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::object::ReadArgs;
use super::plan::PlanningArgs;
use super::trials::{self, BodyArg, TrialArgs};

/// Options of `boxgrasp batch`.
#[derive(clap::Args)]
pub struct Args {
    /// A manifest: a text file, one object a line (a path relative to the manifest, or
    /// `builtin:NAME`), optionally followed by `--units mm|m`, `--up AXIS`, `--mass KG`; `#`
    /// starts a comment. Or a glob in quotes, `'scans/**/*.ply'`.
    pub manifest: String,
    /// The dataset folder: `objects/ID/` per object, `batch.json` (created if missing; a rerun
    /// skips the complete objects).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    #[command(flatten)]
    pub planning: PlanningArgs,
    /// Success criteria, comma-separated: authors, release, lift or all.
    #[arg(long = "success-criterion", value_name = "LIST", default_value = "all")]
    pub success_criterion: Vec<String>,
    #[command(flatten)]
    pub trial: TrialArgs,
    #[command(flatten)]
    pub read: ReadArgs,
    /// This job's shard, from 0 (default: $SLURM_ARRAY_TASK_ID or $JOB_COMPLETION_INDEX, else
    /// the whole manifest).
    #[arg(long, value_name = "I")]
    pub shard_index: Option<u64>,
    /// How many shards (default: $SLURM_ARRAY_TASK_COUNT; needed with $JOB_COMPLETION_INDEX).
    #[arg(long, value_name = "N")]
    pub shard_count: Option<u64>,
    /// Redo complete objects too, and accept a folder written with other parameters.
    #[arg(long)]
    pub force: bool,
    /// `bar` (objects done, trials per second and time left, on a terminal), `json` (one JSON
    /// line per finished object on stdout, for log collectors) or `none`.
    #[arg(long, value_enum, default_value = "bar")]
    pub progress: ProgressArg,
    /// Only these objects (IDs, comma-separated or repeated), of this shard.
    #[arg(long = "object", value_name = "ID", value_delimiter = ',')]
    pub only: Vec<String>,
    /// Begin the run (check and write DIR/batch.json), print this shard's object IDs, one a
    /// line, and run no object (how `boxgrasp.ray` maps objects to tasks).
    #[arg(long)]
    pub list_objects: bool,
}

/// `--progress`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProgressArg {
    Bar,
    Json,
    None,
}

/// Exit code of a run in which some objects failed (recorded; the others are written), and of
/// a merge that left some out.
pub const SOME_FAILED: u8 = 4;

pub fn run(args: Args) -> anyhow::Result<()> {
    let start = Instant::now();
    let criteria = trials::parse_criteria("--success-criterion", &args.success_criterion)?;
    let shard =
        Shard::resolve(args.shard_index, args.shard_count, |name| std::env::var(name).ok())?;
    let manifest = Manifest::open(&args.manifest)?;
    let hand = hand::load_hand(&args.planning.hand)?;
    let config = BatchConfig {
        hand: args.planning.hand.clone(),
        plan: args.planning.params(),
        criteria,
        body: args.trial.body.map(BodyArg::kind),
        mass_kg: args.trial.mass_kg,
        load: args.read.options(),
    };
    let pool = trials::pool(args.trial.threads)?;
    let run = boxgrasp_sim::BatchRun {
        dir: &args.out,
        manifest: &manifest,
        config: &config,
        shard,
        only: (!args.only.is_empty()).then_some(args.only.as_slice()),
        force: args.force,
    };
    if args.list_objects {
        let (mine, _, _) = boxgrasp_sim::dataset::begin(&run)?;
        let ids: String = mine.iter().map(|e| format!("{}\n", e.id)).collect();
        return super::emit(&mut std::io::stdout(), &ids);
    }
    let reporter = Reporter::new(args.progress);
    let report = boxgrasp_sim::run_batch(
        &run,
        &hand,
        &pool,
        BatchProgress {
            start: &|n| reporter.start(n),
            trial: &|| reporter.trial(),
            object: &|e| reporter.object(e),
        },
    )?;
    reporter.finish();
    let seconds = start.elapsed().as_secs_f64();
    let text = format!(
        "shard {} of {}: {} objects: {} done, {} already complete, {} failed; {} trials in \
         {seconds:.1} s ({:.2} trials/s)\n",
        shard.index,
        shard.count,
        report.objects,
        report.done,
        report.skipped,
        report.failed,
        report.trials,
        report.trials as f64 / seconds.max(1e-9),
    );
    let then = format!("run `boxgrasp merge {}` to gather them\n", args.out.display());
    if args.progress == ProgressArg::Json {
        eprint!("{text}{then}");
    } else {
        print!("{text}{then}");
    }
    if report.failed > 0 {
        let message = format!(
            "{} objects failed (each in {}/objects/ID/error.json; the others are written): fix \
             them and run the same command again",
            report.failed,
            args.out.display()
        );
        return Err(super::Exit { code: SOME_FAILED, message }.into());
    }
    Ok(())
}

/// Progress on stderr (a bar, on a terminal) or stdout (JSON lines).
struct Reporter {
    mode: ProgressArg,
    bar: ProgressBar,
    started: Instant,
    trials: AtomicUsize,
    objects: AtomicUsize,
    total: AtomicUsize,
    /// One JSON line at a time.
    out: Mutex<()>,
}

impl Reporter {
    fn new(mode: ProgressArg) -> Self {
        let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
        if mode != ProgressArg::Bar || !std::io::stderr().is_terminal() {
            bar.set_draw_target(ProgressDrawTarget::hidden());
        }
        let style =
            ProgressStyle::with_template("[{bar:30}] {pos}/{len} objects, {msg}, {eta} left")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> ");
        bar.set_style(style);
        Self {
            mode,
            bar,
            started: Instant::now(),
            trials: AtomicUsize::new(0),
            objects: AtomicUsize::new(0),
            total: AtomicUsize::new(0),
            out: Mutex::new(()),
        }
    }

    fn start(&self, objects: usize) {
        self.total.store(objects, Ordering::Relaxed);
        self.bar.set_length(objects as u64);
    }

    fn trials_per_s(&self) -> f64 {
        self.trials.load(Ordering::Relaxed) as f64 / self.started.elapsed().as_secs_f64().max(1e-9)
    }

    fn trial(&self) {
        let n = self.trials.fetch_add(1, Ordering::Relaxed) + 1;
        self.bar.set_message(format!("{n} trials, {:.1} trials/s", self.trials_per_s()));
    }

    fn object(&self, event: &ObjectEvent) {
        let done = self.objects.fetch_add(1, Ordering::Relaxed) + 1;
        let total = self.total.load(Ordering::Relaxed);
        self.bar.inc(1);
        let note = |text: String| {
            if self.bar.is_hidden() {
                eprintln!("{text}");
            } else {
                self.bar.println(text);
            }
        };
        if let Some(why) = &event.redone_because {
            note(format!("{}: redone: {why}", event.id));
        }
        if self.mode == ProgressArg::Json {
            let elapsed = self.started.elapsed().as_secs_f64();
            let eta_s = elapsed / done as f64 * (total - done.min(total)) as f64;
            let mut line = serde_json::json!({
                "event": "object",
                "id": event.id,
                "done": done,
                "total": total,
                "seconds": event.seconds,
                "trials_per_s": self.trials_per_s(),
                "eta_s": eta_s,
            });
            match &event.outcome {
                ObjectOutcome::Done(summary) => {
                    line["status"] = "done".into();
                    line["poses"] = summary.poses.into();
                    let rates: serde_json::Map<String, serde_json::Value> = summary
                        .summary
                        .iter()
                        .map(|s| (s.criterion.name().to_string(), s.success_rate.into()))
                        .collect();
                    line["success_rate"] = rates.into();
                }
                ObjectOutcome::Skipped => line["status"] = "skipped".into(),
                ObjectOutcome::Failed(message) => {
                    line["status"] = "failed".into();
                    line["error"] = message.clone().into();
                }
            }
            let _guard = self.out.lock();
            let _ = super::emit(&mut std::io::stdout(), &format!("{line}\n"));
        } else if let ObjectOutcome::Failed(message) = &event.outcome {
            note(format!("failed: {}: {message}", event.id));
        }
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
