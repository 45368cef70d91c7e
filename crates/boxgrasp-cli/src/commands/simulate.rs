//! `boxgrasp simulate`: the physics trial (method.md section 8) at every pose of a grasps file.

use std::path::PathBuf;

use anyhow::Context;
use boxgrasp::output::{self, PlanFile, ResultsFile, Summary, TrialSetup};
use boxgrasp::simulation::{PhysicsEngine, TrialSettings};
use boxgrasp_sim::RapierEngine;

use super::object::ObjectArgs;
use super::trials::{self, BodyArg, TrialArgs};

/// Options of `boxgrasp simulate`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub object: ObjectArgs,
    #[command(flatten)]
    pub wrist: super::wrist_args::WristArgs,
    /// The grasps of this object, as written by `boxgrasp plan`.
    #[arg(long)]
    pub grasps: PathBuf,
    /// Success criteria, comma-separated: `authors` (the authors' Table I rule, at the end of
    /// closing), `release` (2 s more without table or gravity), `lift` (2 s under gravity), `all`.
    /// (`--criterion`, its old name, is a hidden alias.)
    #[arg(
        long = "success-criterion",
        alias = "criterion",
        value_name = "LIST",
        default_value = "all"
    )]
    pub criterion: Vec<String>,
    #[command(flatten)]
    pub trial: TrialArgs,
    /// The hand to simulate (default: the one the grasps were planned with).
    #[arg(long)]
    pub hand: Option<String>,
    /// Write the results as JSON here, or `-` for stdout (the summary then goes to stderr;
    /// default: only the summary is printed).
    #[arg(long, value_name = "PATH|-")]
    pub out: Option<PathBuf>,
    /// Rewrite the grasps file with each pose's outcomes and measured quality (also as the
    /// `moveit_grasp`'s `grasp_quality`), best first, so that a robot tries the best poses first.
    #[arg(long)]
    pub update_grasps: bool,
    /// Also write a 3D scene of the points, boxes and poses coloured by the first criterion's
    /// outcome (glTF binary), or `-` for stdout.
    #[arg(long, value_name = "PATH.glb|-")]
    pub scene: Option<PathBuf>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let to_stdout = |p: &Option<PathBuf>| p.as_deref().is_some_and(output::is_stdout);
    if to_stdout(&args.out) && to_stdout(&args.scene) {
        anyhow::bail!("--out - and --scene - cannot both go to stdout: give one a file");
    }
    // The summary goes where the data does not.
    if to_stdout(&args.out) || to_stdout(&args.scene) {
        super::report::data_on_stdout();
    }
    macro_rules! say {
        ($($t:tt)*) => {
            super::report::say(&(format!($($t)*) + "\n"))?
        };
    }
    // Refused now, not after every trial; the files' temporary files made now.
    if let Some(path) = &args.scene {
        boxgrasp_render::check_scene_path(path)?;
        output::reserve(path)?;
    }
    if let Some(path) = &args.out {
        output::reserve(path)?;
    }
    let plan: PlanFile = output::read_output_file(&args.grasps)?;
    let loaded = args.object.load()?;
    let object = &loaded.object;
    plan.object.check_same_object(object, "the grasps file")?;
    let hand = trials::hand_of_plan(args.hand.as_deref(), &plan)?;
    let poses = plan
        .poses()
        .with_context(|| format!("{}: a pose of the grasps file", args.grasps.display()))?;
    let criteria = trials::parse_criteria("--success-criterion", &args.criterion)?;
    let settings = TrialSettings {
        criteria: criteria.clone(),
        object_mass_kg: args.trial.mass_kg,
        body: args.trial.body.map(BodyArg::kind),
        ..TrialSettings::default()
    };
    let settings = args.wrist.apply(settings)?;
    let engine = RapierEngine;
    let prepared = engine
        .prepare(object, &hand, &settings)
        .with_context(|| format!("preparing the physics trial of {}", object.source))?;
    for w in &prepared.warnings {
        eprintln!("warning: {w}");
    }
    let pool = trials::pool(args.trial.threads)?;
    let start = std::time::Instant::now();
    let results = trials::with_progress("simulating", &pool, |batch| {
        boxgrasp_sim::run_trials(&engine, &prepared.scene, &poses, batch)
    })?;
    let elapsed = start.elapsed().as_secs_f64();
    let summary = Summary::of(&results, &criteria);
    let body = &prepared.scene.object;
    say!(
        "{} trials of {} ({} poses, hand {}, object {:.0} g in {} convex parts of its {}) in \
         {elapsed:.1} s",
        results.len(),
        object.source,
        plan.method,
        hand.name,
        body.mass_kg * 1e3,
        body.parts,
        body.kind.name(),
    );
    for s in &summary {
        let ejected = if s.tally.ejected_successes > 0 {
            format!(" ({} of them ejected)", s.tally.ejected_successes)
        } else {
            String::new()
        };
        say!(
            "  {:<7} {:>4} of {:>4} held ({:.1}%){ejected}, {} invalid",
            s.criterion.name(),
            s.tally.successes,
            s.tally.poses,
            100.0 * s.success_rate,
            s.tally.invalid
        );
    }
    let ejected = results.iter().filter(|r| r.ejected()).count();
    say!("  {ejected} of {} objects ejected at the end of closing", results.len());
    super::report::set("trials", results.len());
    super::report::set("ejected", ejected);
    let rates: serde_json::Map<String, serde_json::Value> = summary
        .iter()
        .map(|s| {
            let tally = serde_json::json!({
                "successes": s.tally.successes,
                "poses": s.tally.poses,
                "invalid": s.tally.invalid,
                "success_rate": s.success_rate,
            });
            (s.criterion.name().to_string(), tally)
        })
        .collect();
    super::report::set("criteria", rates);
    if let (Some(path), Some(&criterion)) = (&args.scene, criteria.first()) {
        let mut scene = boxgrasp_render::Scene::from_plan_file(object, &plan, &hand)?;
        scene.apply_outcomes(&boxgrasp_render::PoseOutcomes::of_trials(
            &plan, &results, criterion,
        ))?;
        boxgrasp_render::write_scene_glb(path, &scene)?;
        super::report::wrote(path)?;
    }
    if args.update_grasps {
        let limits = prepared.scene.config.lift_limits();
        let mut updated = plan.clone();
        for (g, result) in updated.grasps.iter_mut().zip(&results) {
            let trial = output::GraspTrial::of(result, limits);
            g.moveit_grasp.grasp_quality = trial.quality;
            g.trial = Some(trial);
        }
        // Best first; equal qualities keep the planner's order.
        let quality = |g: &output::GraspRecord| g.trial.as_ref().map_or(0.0, |t| t.quality);
        updated.grasps.sort_by(|a, b| quality(b).total_cmp(&quality(a)));
        let json = output::to_json_pretty(&args.grasps, &updated)?;
        output::write_atomic(&args.grasps, json.as_bytes())?;
        say!("updated {} (best pose first)", args.grasps.display());
        super::report::set("updated_grasps", args.grasps.display().to_string());
    }
    if args.out.is_none() {
        say!("  the results were not written: pass --out PATH to keep them");
    }
    if let Some(path) = &args.out {
        let setup = TrialSetup {
            hand: &hand.name,
            body: body.kind,
            object_mass_kg: body.mass_kg,
            criteria: &criteria,
            closing: prepared.scene.closing_setup(),
        };
        let file = ResultsFile::of(object, &plan, &setup, &results);
        output::write_file_or_stdout(path, output::to_json_pretty(path, &file)?.as_bytes())?;
        super::report::wrote(path)?;
    }
    Ok(())
}
