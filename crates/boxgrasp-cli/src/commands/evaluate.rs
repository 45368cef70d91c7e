//! `boxgrasp evaluate`: plan and simulate objects with each method and print the paper's
//! Table I (share of simulated poses that held the object, per object and on average).

use std::path::PathBuf;

use anyhow::Context;
use boxgrasp::hand;
use boxgrasp::input::UpAxis;
use boxgrasp::output;
use boxgrasp::planning::{self, Method, PlanParams};
use boxgrasp::simulation::{Criterion, PhysicsEngine, Tally, TrialSettings};
use boxgrasp_sim::RapierEngine;
use serde::Serialize;

use super::decomposition_args::DecompositionArgs;
use super::object::{ObjectArgs, UnitsArg, parse_up};
use super::trials::{self, CriterionArg};

/// Options of `boxgrasp evaluate`.
#[derive(clap::Args)]
pub struct Args {
    /// Mesh files (.ply with faces, .stl, .obj) or `builtin:NAME` objects.
    #[arg(required = true)]
    pub objects: Vec<String>,
    /// Which planners to compare: `mvbb` (the paper's), `surface` (its baseline) or both.
    #[arg(long, value_enum, default_value = "both")]
    pub method: MethodArg,
    /// Which success criteria to run (`--criterion` is the decomposition's split criterion).
    #[arg(long = "success-criterion", value_enum, default_value = "both")]
    pub success_criterion: CriterionArg,
    /// Seed of the planners' random choices.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// A built-in hand or a hand TOML file with a `[simulation]` table.
    #[arg(long, default_value = "softhand-paper")]
    pub hand: String,
    /// Boxes (in order) that get poses, and poses per box (the paper: 5 x 40).
    #[arg(long, default_value_t = 5)]
    pub boxes: usize,
    #[arg(long = "per-box", default_value_t = 40)]
    pub per_box: usize,
    /// Length unit of the files (default: guessed from their size).
    #[arg(long, value_enum)]
    pub units: Option<UnitsArg>,
    /// Up direction of the objects; `auto` finds the pose each rests in.
    #[arg(long, default_value = "auto", value_parser = parse_up)]
    pub up: UpAxis,
    /// Worker threads (default: one per core). Results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Write table.md and table.json in this folder (created if missing).
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub decomposition: DecompositionArgs,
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

/// One row of Table I.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    pub object: String,
    pub method: &'static str,
    pub criterion: Criterion,
    pub poses: usize,
    pub successes: usize,
    pub invalid: usize,
    pub success_rate: f64,
}

/// The mean over objects of the per-object success rates (as the paper averages).
#[derive(Clone, Debug, Serialize)]
pub struct Average {
    pub method: &'static str,
    pub criterion: Criterion,
    pub objects: usize,
    pub success_rate: f64,
}

#[derive(Serialize)]
struct TableFile<'a> {
    boxgrasp_version: &'static str,
    hand: &'a str,
    seed: u64,
    rows: &'a [Row],
    average: &'a [Average],
    seconds: f64,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let start = std::time::Instant::now();
    let hand = hand::load_hand(&args.hand)?;
    let criteria = args.success_criterion.criteria();
    let methods = args.method.methods();
    let pool = trials::pool(args.threads)?;
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("{}: cannot create the output folder", dir.display()))?;
    }
    let engine = RapierEngine;
    let settings = TrialSettings { criteria: criteria.clone(), object_mass_kg: None };
    let mut rows = Vec::new();
    for source in &args.objects {
        let object_args = ObjectArgs {
            object: source.clone(),
            units: args.units,
            up: args.up,
            sample: None,
            sample_seed: 0,
        };
        let loaded = object_args.load()?;
        let object = &loaded.object;
        let prepared = engine
            .prepare(object, &hand, &settings)
            .with_context(|| format!("preparing the physics trial of {source}"))?;
        for w in &prepared.warnings {
            eprintln!("warning: {w}");
        }
        let name = object_name(source);
        for &method in &methods {
            let params = PlanParams {
                method,
                decompose: args.decomposition.params(),
                boxes: args.boxes,
                per_box: args.per_box,
                seed: args.seed,
                ..PlanParams::default()
            };
            let plan = planning::plan(object, &hand, &params)
                .with_context(|| format!("planning {} grasps of {source}", method.as_str()))?;
            let poses: Vec<_> = plan.grasps.iter().map(|g| g.object_from_hand).collect();
            let bar = trials::progress(poses.len(), &format!("{name} {}", method.as_str()));
            let results = trials::run_all(&engine, &prepared.scene, &poses, &pool, &bar);
            for &criterion in &criteria {
                let tally = Tally::of(&results, criterion);
                rows.push(Row {
                    object: name.clone(),
                    method: method.as_str(),
                    criterion,
                    poses: tally.poses,
                    successes: tally.successes,
                    invalid: tally.invalid,
                    success_rate: tally.success_rate(),
                });
            }
            eprintln!(
                "{name} {}: {} poses simulated ({:.0} s so far)",
                method.as_str(),
                poses.len(),
                start.elapsed().as_secs_f64()
            );
        }
    }
    let average = averages(&rows, &methods, &criteria);
    let markdown = table_markdown(&rows, &average, &methods, &criteria);
    print!("{markdown}");
    let seconds = start.elapsed().as_secs_f64();
    println!("{} objects in {seconds:.0} s", args.objects.len());
    if let Some(dir) = &args.out {
        let file = TableFile {
            boxgrasp_version: env!("CARGO_PKG_VERSION"),
            hand: &hand.name,
            seed: args.seed,
            rows: &rows,
            average: &average,
            seconds,
        };
        output::write_atomic(&dir.join("table.md"), markdown.as_bytes())?;
        let json = serde_json::to_string_pretty(&file)? + "\n";
        output::write_atomic(&dir.join("table.json"), json.as_bytes())?;
        println!(
            "wrote {} and {}",
            dir.join("table.md").display(),
            dir.join("table.json").display()
        );
    }
    Ok(())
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

/// Mean over objects of each method and criterion's success rate.
pub fn averages(rows: &[Row], methods: &[Method], criteria: &[Criterion]) -> Vec<Average> {
    let mut out = Vec::new();
    for &method in methods {
        for &criterion in criteria {
            let rates: Vec<f64> = rows
                .iter()
                .filter(|r| r.method == method.as_str() && r.criterion == criterion)
                .map(|r| r.success_rate)
                .collect();
            let mean =
                if rates.is_empty() { 0.0 } else { rates.iter().sum::<f64>() / rates.len() as f64 };
            out.push(Average {
                method: method.as_str(),
                criterion,
                objects: rates.len(),
                success_rate: mean,
            });
        }
    }
    out
}

/// Table I: one line per object, one column per method and criterion, then the average.
pub fn table_markdown(
    rows: &[Row],
    average: &[Average],
    methods: &[Method],
    criteria: &[Criterion],
) -> String {
    let columns: Vec<(&str, Criterion)> =
        methods.iter().flat_map(|&m| criteria.iter().map(move |&c| (m.as_str(), c))).collect();
    let mut text = String::from("| object |");
    for (m, c) in &columns {
        text += &format!(" {m} ({c}) |");
    }
    text += "\n|---|";
    text += &"---|".repeat(columns.len());
    text += "\n";
    let mut objects: Vec<&str> = Vec::new();
    for r in rows {
        if !objects.contains(&r.object.as_str()) {
            objects.push(&r.object);
        }
    }
    for object in objects {
        text += &format!("| {object} |");
        for (m, c) in &columns {
            match rows.iter().find(|r| r.object == object && r.method == *m && r.criterion == *c) {
                Some(r) => {
                    let invalid = if r.invalid > 0 {
                        format!(", {} invalid", r.invalid)
                    } else {
                        String::new()
                    };
                    text += &format!(
                        " {:.2}% ({}/{}{invalid}) |",
                        100.0 * r.success_rate,
                        r.successes,
                        r.poses
                    );
                }
                None => text += " - |",
            }
        }
        text += "\n";
    }
    text += "| **average** |";
    for (m, c) in &columns {
        match average.iter().find(|a| a.method == *m && a.criterion == *c) {
            Some(a) => text += &format!(" **{:.2}%** |", 100.0 * a.success_rate),
            None => text += " - |",
        }
    }
    text + "\n"
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(object: &str, method: &'static str, successes: usize, poses: usize) -> Row {
        Row {
            object: object.into(),
            method,
            criterion: Criterion::Paper,
            poses,
            successes,
            invalid: 1,
            success_rate: successes as f64 / poses as f64,
        }
    }

    #[test]
    fn the_average_is_the_mean_of_the_objects_rates() {
        let rows =
            [row("cup", "mvbb", 1, 2), row("pot", "mvbb", 3, 4), row("cup", "surface", 0, 5)];
        let avg = averages(&rows, &[Method::Mvbb, Method::Surface], &[Criterion::Paper]);
        assert!((avg[0].success_rate - 0.625).abs() < 1e-12);
        assert_eq!(avg[0].objects, 2);
        assert_eq!(avg[1].success_rate, 0.0);
        let md = table_markdown(&rows, &avg, &[Method::Mvbb, Method::Surface], &[Criterion::Paper]);
        assert!(md.contains("| cup | 50.00% (1/2, 1 invalid) | 0.00% (0/5, 1 invalid) |"), "{md}");
        assert!(md.contains("| pot | 75.00% (3/4, 1 invalid) | - |"), "{md}");
        assert!(md.contains("**62.50%**"), "{md}");
    }
}
