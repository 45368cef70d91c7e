//! `boxgrasp evaluate`: plan and simulate objects with each method and print the paper's
//! Table I (share of simulated poses that held the object, per object and on average), under our
//! protocol or the authors' (`--protocol paper`).

use std::path::PathBuf;

use anyhow::Context;
use boxgrasp::evaluation::{
    Protocol, averages, paper_comparison, refinement_markdown, refinement_rows, rows_of,
    table_markdown,
};
use boxgrasp::hand;
use boxgrasp::input::UpAxis;
use boxgrasp::output::{self, TableFile};
use boxgrasp::planning::{Method, PlanParams};
use boxgrasp::simulation::{PhysicsEngine, TrialSettings};
use boxgrasp_sim::RapierEngine;

use super::decomposition_args::DecompositionArgs;
use super::object::{ObjectArgs, ReadArgs, UnitsArg, parse_up};
use super::trials::{self, BodyArg};

/// Options of `boxgrasp evaluate`.
#[derive(clap::Args)]
pub struct Args {
    /// Object files (meshes or point clouds) or `builtin:NAME` objects, each optionally named
    /// `NAME=PATH` (the table's row; `cup`, `plate`, `pot` and `colander` get the paper's numbers
    /// beside them under `--protocol paper`, and the colander 3 boxes).
    #[arg(required = true)]
    pub objects: Vec<String>,
    #[command(flatten)]
    pub wrist: super::wrist_args::WristArgs,
    /// `ours` (the defaults of plan: min-volume fit, 5 boxes x 40 poses) or `paper` (as the
    /// authors ran Table I: PCA fit, area criterion, t 0.9, min volume 1e-5, which override the
    /// decomposition flags; 20 poses on each of the first 2 boxes, 3 for the colander).
    #[arg(long, value_enum, default_value = "ours")]
    pub protocol: ProtocolArg,
    /// Which planners to compare: `mvbb` (the paper's), `surface` (its baseline) or both.
    #[arg(long, value_enum, default_value = "both")]
    pub method: MethodArg,
    /// Success criteria, comma-separated: authors, release, lift or all (`--criterion` is the
    /// decomposition's split criterion here).
    #[arg(long = "success-criterion", value_name = "LIST", default_value = "all")]
    pub success_criterion: Vec<String>,
    /// The objects' body: `mesh` (default for meshes) or `hulls` (one convex hull per leaf box;
    /// the default for point clouds).
    #[arg(long, value_enum)]
    pub body: Option<BodyArg>,
    /// Seed of the planners' random choices.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// A built-in hand or a hand TOML file with a `[simulation]` table.
    #[arg(long, default_value = "softhand-paper")]
    pub hand: String,
    /// Boxes (in order) that get poses (default 5; `--protocol paper`: 2, the colander 3).
    #[arg(long)]
    pub boxes: Option<usize>,
    /// Poses per box (default 40; `--protocol paper`: 20).
    #[arg(long = "per-box")]
    pub per_box: Option<usize>,
    /// Rounds of refined sampling (mvbb): round 1 is Table I's uniform draw; each later round
    /// shares its poses among the boxes by Thompson sampling and draws each box's around its
    /// successes, under the first `--success-criterion`, of the rounds before it. With more than 1, a second table compares each round with one
    /// uniform round of as many poses, and `--out` gets each object's success map of the rounds.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=20))]
    pub rounds: u32,
    /// Length unit of the files (default: guessed from their size).
    #[arg(long, value_enum)]
    pub units: Option<UnitsArg>,
    /// Up direction of the objects; `auto` finds the pose each rests in.
    #[arg(long, default_value = "auto", value_parser = parse_up, allow_hyphen_values = true)]
    pub up: UpAxis,
    /// Refuse an object file holding more points than this (PLY vertices, PCD points, STL
    /// triangles, lines of points), before decoding it.
    #[arg(long, value_name = "N", default_value_t = boxgrasp::input::DEFAULT_MAX_POINTS)]
    pub max_points: u64,
    /// Worker threads (default: one per core). Results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Write table.md and table.json in this folder (created if missing), or `-`: table.json to
    /// stdout (the table then goes to stderr).
    #[arg(long, value_name = "DIR|-")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub decomposition: DecompositionArgs,
}

/// `--protocol`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProtocolArg {
    Ours,
    Paper,
}

impl ProtocolArg {
    fn protocol(self) -> Protocol {
        match self {
            ProtocolArg::Ours => Protocol::Ours,
            ProtocolArg::Paper => Protocol::Paper,
        }
    }
}

/// A table row's name and the object's source: `NAME=PATH`, or the file stem / built-in name.
fn named_source(text: &str) -> (String, String) {
    if let Some((name, path)) = text.split_once('=')
        && !name.is_empty()
        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    {
        return (name.to_string(), path.to_string());
    }
    (object_name(text), text.to_string())
}

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum MethodArg {
    Mvbb,
    Surface,
    Both,
}

impl MethodArg {
    fn methods(self) -> Vec<Method> {
        match self {
            MethodArg::Mvbb => vec![Method::Mvbb],
            MethodArg::Surface => vec![Method::Surface],
            MethodArg::Both => vec![Method::Mvbb, Method::Surface],
        }
    }
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let start = std::time::Instant::now();
    let hand = hand::load_hand(&args.hand)?;
    let criteria = trials::parse_criteria("--success-criterion", &args.success_criterion)?;
    let methods = args.method.methods();
    let protocol = args.protocol.protocol();
    let decompose = protocol.decompose(&args.decomposition.params());
    let pool = trials::pool(args.threads)?;
    if let Some(dir) = args.out.as_deref().filter(|d| !output::is_stdout(d)) {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("{}: cannot create the output folder", dir.display()))?;
    }
    let engine = RapierEngine;
    let settings = TrialSettings {
        criteria: criteria.clone(),
        body: args.body.map(BodyArg::kind),
        decompose: decompose.clone(),
        ..TrialSettings::default()
    };
    let settings = args.wrist.apply(settings)?;
    // Every object read and prepared before the first trial: a bad file fails at once.
    let mut objects = Vec::new();
    for text in &args.objects {
        let (name, source) = named_source(text);
        let object_args = ObjectArgs {
            object: source.clone(),
            read: ReadArgs {
                units: args.units,
                up: args.up,
                sample: None,
                sample_seed: 0,
                max_points: args.max_points,
                format: None,
            },
        };
        let object = object_args.load()?.object;
        let prepared = engine
            .prepare(&object, &hand, &settings)
            .with_context(|| format!("preparing the physics trial of {source}"))?;
        for w in &prepared.warnings {
            eprintln!("warning: {w}");
        }
        objects.push((name, source, object, prepared.scene));
    }
    let mut rows = Vec::new();
    let mut refinement = Vec::new();
    for (name, source, object, scene) in &objects {
        let scenes = super::wrist_args::scenes_of_methods(scene, &methods);
        for (method, scene) in scenes {
            let params = PlanParams {
                method,
                decompose: decompose.clone(),
                boxes: args.boxes.unwrap_or(protocol.boxes(name)),
                per_box: args.per_box.unwrap_or(protocol.per_box()),
                seed: args.seed,
                ..PlanParams::default()
            };
            let label = format!("{name} {}", method.as_str());
            let new_rows = if method == Method::Mvbb && args.rounds > 1 {
                let refined = trials::with_progress(&label, &pool, |batch| {
                    let fit = (criteria[0], args.rounds as usize);
                    boxgrasp_sim::refine_method(object, &scene, &hand, &params, fit, batch)
                })
                .with_context(|| format!("refining mvbb grasps of {source}"))?;
                let wrist = scene.config.wrist.mode;
                let results: Vec<&[_]> = refined.rounds.iter().map(|(_, r)| &r[..]).collect();
                refinement.extend(refinement_rows(
                    (name, wrist),
                    &results,
                    &refined.one_round.1,
                    &criteria,
                ));
                if let Some(dir) = args.out.as_deref().filter(|d| !output::is_stdout(d)) {
                    let path = dir.join(format!("{name}-{}-rounds.png", wrist.name()));
                    write_rounds_map(&path, name, &refined, criteria[0])?;
                    super::report::wrote(&path)?;
                }
                let body = (scene.object.kind, scene.object.mass_kg);
                let mut rows = rows_of(name, source, body, method, results[0], &criteria);
                rows.iter_mut().for_each(|r| r.wrist = wrist);
                rows
            } else {
                trials::with_progress(&label, &pool, |batch| {
                    boxgrasp_sim::evaluate_method(
                        (name, source),
                        object,
                        &scene,
                        &hand,
                        &params,
                        &criteria,
                        batch,
                    )
                })
                .with_context(|| format!("planning {} grasps of {source}", method.as_str()))?
            };
            super::report::say_on_stderr(&format!(
                "{name} {}: {} poses simulated ({:.0} s so far)\n",
                method.as_str(),
                new_rows.first().map_or(0, |r| r.poses),
                start.elapsed().as_secs_f64()
            ))?;
            rows.extend(new_rows);
        }
    }
    let average = averages(&rows, &methods, &criteria);
    let mut markdown = table_markdown(&rows, &average, &methods, &criteria);
    if protocol == Protocol::Paper {
        markdown += &paper_comparison(&rows);
    }
    markdown += &refinement_markdown(&refinement);
    let seconds = start.elapsed().as_secs_f64();
    let to_stdout = args.out.as_deref().is_some_and(output::is_stdout);
    let text = format!("{markdown}{} objects in {seconds:.0} s\n", args.objects.len());
    if to_stdout {
        super::report::data_on_stdout();
    }
    super::report::say(&text)?;
    super::report::set("rows", rows.len());
    if let Some(dir) = &args.out {
        let mut file = TableFile::new(&hand.name, protocol, args.seed, (rows, average), seconds);
        file.refinement = refinement;
        if to_stdout {
            let json = output::to_json_pretty(dir, &file)?;
            return Ok(output::write_file_or_stdout(dir, json.as_bytes())?);
        }
        output::write_atomic(&dir.join("table.md"), markdown.as_bytes())?;
        let json = output::to_json_pretty(&dir.join("table.json"), &file)?;
        output::write_atomic(&dir.join("table.json"), json.as_bytes())?;
        super::report::wrote(&dir.join("table.md"))?;
        super::report::wrote(&dir.join("table.json"))?;
    }
    Ok(())
}

/// The success map of every round of `refined` (Fig. 8, a column per round), success under
/// `criterion`; invalid trials left out.
fn write_rounds_map(
    path: &std::path::Path,
    name: &str,
    refined: &boxgrasp_sim::Refinement,
    criterion: boxgrasp::simulation::SuccessCriterion,
) -> anyhow::Result<()> {
    let mut samples = Vec::new();
    for (round, (plan, results)) in refined.rounds.iter().enumerate() {
        for (grasp, result) in plan.grasps.iter().zip(results) {
            let (Some(box_id), Some(outcome)) = (grasp.box_id, result.get(criterion)) else {
                continue;
            };
            if outcome.outcome == boxgrasp::simulation::Outcome::Invalid {
                continue;
            }
            samples.push(boxgrasp_render::SuccessSample {
                box_id,
                x_t_m: grasp.x_t_m,
                alpha_t_rad: grasp.alpha_t_rad,
                success: outcome.success(),
                round,
            });
        }
    }
    let title = format!("{name}, {} criterion", criterion.name());
    Ok(boxgrasp_render::write_success_map(path, &title, &samples)?)
}

/// A short name for a table row: the file stem, or the built-in's name.
fn object_name(source: &str) -> String {
    if let Some(name) = source.strip_prefix("builtin:") {
        return name.to_string();
    }
    std::path::Path::new(source)
        .file_stem()
        .map_or_else(|| source.to_string(), |s| s.to_string_lossy().into_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn objects_may_be_named_for_the_table() {
        assert_eq!(named_source("cup=a/b.stl"), ("cup".into(), "a/b.stl".into()));
        assert_eq!(named_source("a/b.stl"), ("b".into(), "a/b.stl".into()));
        assert_eq!(named_source("builtin:mug"), ("mug".into(), "builtin:mug".into()));
        assert_eq!(named_source("dir=x/y/z.stl"), ("dir".into(), "x/y/z.stl".into()));
        assert_eq!(named_source("a/b=c.stl"), ("b=c".into(), "a/b=c.stl".into()));
    }
}
