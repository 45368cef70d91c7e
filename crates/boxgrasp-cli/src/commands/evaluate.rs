//! `boxgrasp evaluate`: plan and simulate objects with each method and print the paper's
//! Table I (share of simulated poses that held the object, per object and on average), under our
//! protocol or the authors' (`--protocol paper`).

use std::path::PathBuf;

use anyhow::Context;
use boxgrasp::decomposition::DecomposeParams;
use boxgrasp::hand;
use boxgrasp::input::UpAxis;
use boxgrasp::output;
use boxgrasp::planning::{self, Method, PlanParams};
use boxgrasp::simulation::{BodyKind, Criterion, PhysicsEngine, Tally, TrialSettings};
use boxgrasp_sim::RapierEngine;
use serde::Serialize;

use super::decomposition_args::DecompositionArgs;
use super::object::{ObjectArgs, UnitsArg, parse_up};
use super::trials::{self, BodyArg};

/// Options of `boxgrasp evaluate`.
#[derive(clap::Args)]
pub struct Args {
    /// Object files (meshes or point clouds) or `builtin:NAME` objects, each optionally named
    /// `NAME=PATH` (the table's row; `cup`, `plate`, `pot` and `colander` get the paper's numbers
    /// beside them under `--protocol paper`, and the colander 3 boxes).
    #[arg(required = true)]
    pub objects: Vec<String>,
    /// `ours` (the defaults of plan: min-volume fit, 5 boxes x 40 poses) or `paper` (as the
    /// authors ran Table I: PCA fit, area criterion, t 0.9, min volume 1e-5, which override the
    /// decomposition flags; 20 poses on each of the first 2 boxes, 3 for the colander).
    #[arg(long, value_enum, default_value = "ours")]
    pub protocol: Protocol,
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

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Protocol {
    Ours,
    Paper,
}

/// The paper's Table I (authors' rule): box method and earlier method, percent.
const PAPER_TABLE_I: [(&str, f64, f64); 4] =
    [("colander", 61.66, 5.25), ("cup", 52.5, 7.5), ("plate", 80.0, 28.0), ("pot", 97.5, 34.5)];
const PAPER_AVERAGE: (f64, f64) = (77.61, 18.81);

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

/// One row of Table I.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    pub object: String,
    /// Where the object was read from.
    pub source: String,
    /// The object's body in the trial (`mesh` or `hulls`) and its mass.
    pub body: BodyKind,
    pub object_mass_kg: f64,
    pub method: &'static str,
    pub criterion: Criterion,
    pub poses: usize,
    pub successes: usize,
    pub invalid: usize,
    /// Successes whose object had been knocked away (no link touching it, still moving) at the
    /// end of closing: only the authors' rule counts those.
    pub ejected_successes: usize,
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
    protocol: Protocol,
    seed: u64,
    rows: &'a [Row],
    average: &'a [Average],
    seconds: f64,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let start = std::time::Instant::now();
    let hand = hand::load_hand(&args.hand)?;
    let criteria = trials::parse_criteria("--success-criterion", &args.success_criterion)?;
    let methods = args.method.methods();
    let paper = args.protocol == Protocol::Paper;
    let decompose = if paper { DecomposeParams::paper() } else { args.decomposition.params() };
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
    // Every object read and prepared before the first trial: a bad file fails at once.
    let mut objects = Vec::new();
    for text in &args.objects {
        let (name, source) = named_source(text);
        let object_args = ObjectArgs {
            object: source.clone(),
            units: args.units,
            up: args.up,
            sample: None,
            sample_seed: 0,
            max_points: args.max_points,
            format: None,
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
    for (name, source, object, scene) in &objects {
        let paper_boxes = if name == "colander" { 3 } else { 2 };
        let boxes = args.boxes.unwrap_or(if paper { paper_boxes } else { 5 });
        let per_box = args.per_box.unwrap_or(if paper { 20 } else { 40 });
        for &method in &methods {
            let params = PlanParams {
                method,
                decompose: decompose.clone(),
                boxes,
                per_box,
                seed: args.seed,
                ..PlanParams::default()
            };
            let plan = planning::plan(object, &hand, &params)
                .with_context(|| format!("planning {} grasps of {source}", method.as_str()))?;
            let poses: Vec<_> = plan.grasps.iter().map(|g| g.object_from_hand).collect();
            let bar = trials::progress(poses.len(), &format!("{name} {}", method.as_str()));
            let results = trials::run_all(&engine, scene, &poses, &pool, &bar);
            for &criterion in &criteria {
                let tally = Tally::of(&results, criterion);
                rows.push(Row {
                    object: name.clone(),
                    source: source.clone(),
                    body: scene.object.kind,
                    object_mass_kg: scene.object.mass_kg,
                    method: method.as_str(),
                    criterion,
                    poses: tally.poses,
                    successes: tally.successes,
                    invalid: tally.invalid,
                    ejected_successes: tally.ejected_successes,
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
    let mut markdown = table_markdown(&rows, &average, &methods, &criteria);
    if paper {
        markdown += &paper_comparison(&rows);
    }
    let seconds = start.elapsed().as_secs_f64();
    let to_stdout = args.out.as_deref().is_some_and(output::is_stdout);
    let text = format!("{markdown}{} objects in {seconds:.0} s\n", args.objects.len());
    if to_stdout {
        eprint!("{text}")
    } else {
        print!("{text}")
    }
    if let Some(dir) = &args.out {
        let file = TableFile {
            boxgrasp_version: env!("CARGO_PKG_VERSION"),
            hand: &hand.name,
            protocol: args.protocol,
            seed: args.seed,
            rows: &rows,
            average: &average,
            seconds,
        };
        if to_stdout {
            let json = output::to_json_pretty(dir, &file)?;
            return Ok(output::write_file_or_stdout(dir, json.as_bytes())?);
        }
        output::write_atomic(&dir.join("table.md"), markdown.as_bytes())?;
        let json = output::to_json_pretty(&dir.join("table.json"), &file)?;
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

/// Our `authors` rows beside the paper's Table I, for the rows named as the paper's objects.
fn paper_comparison(rows: &[Row]) -> String {
    let rate = |object: &str, method: &str| {
        rows.iter()
            .find(|r| r.object == object && r.method == method && r.criterion == Criterion::Authors)
            .map(|r| 100.0 * r.success_rate)
    };
    let cell = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.2}%"));
    let mut text = String::from(
        "\nUnder the authors' rule, beside the paper's Table I:\n\n| object | mvbb | paper's \
         box method | surface | paper's earlier method |\n|---|---|---|---|---|\n",
    );
    let mut ours = (Vec::new(), Vec::new());
    for (object, box_method, earlier) in PAPER_TABLE_I {
        let (m, s) = (rate(object, "mvbb"), rate(object, "surface"));
        if m.is_none() && s.is_none() {
            continue;
        }
        ours.0.extend(m);
        ours.1.extend(s);
        text += &format!(
            "| {object} | {} | {box_method:.2}% | {} | {earlier:.2}% |\n",
            cell(m),
            cell(s)
        );
    }
    let mean = |v: &Vec<f64>| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    text += &format!(
        "| **average** | {} | {:.2}% | {} | {:.2}% |\n",
        cell(mean(&ours.0)),
        PAPER_AVERAGE.0,
        cell(mean(&ours.1)),
        PAPER_AVERAGE.1
    );
    text
}

/// Table I: one line per object, one column per method and criterion (the authors' rule with
/// the ejected successes beside it), then the average.
pub fn table_markdown(
    rows: &[Row],
    average: &[Average],
    methods: &[Method],
    criteria: &[Criterion],
) -> String {
    // After each `authors` column, its ejected successes in a column of their own.
    let columns: Vec<(&str, Criterion, bool)> = methods
        .iter()
        .flat_map(|&m| {
            criteria.iter().flat_map(move |&c| {
                let ejected = (c == Criterion::Authors).then_some((m.as_str(), c, true));
                std::iter::once((m.as_str(), c, false)).chain(ejected)
            })
        })
        .collect();
    let mut text = String::from("| object |");
    for (m, c, ejected) in &columns {
        text += &if *ejected { format!(" {m} ({c}): ejected |") } else { format!(" {m} ({c}) |") };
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
        for (m, c, ejected) in &columns {
            match rows.iter().find(|r| r.object == object && r.method == *m && r.criterion == *c) {
                Some(r) if r.poses == 0 => text += " no poses |",
                Some(r) if *ejected => {
                    text += &format!(" {} of {} |", r.ejected_successes, r.successes);
                }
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
    for (m, c, ejected) in &columns {
        match average.iter().find(|a| a.method == *m && a.criterion == *c) {
            Some(_) if *ejected => text += " |",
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
            source: format!("{object}.stl"),
            body: BodyKind::Mesh,
            object_mass_kg: 0.1,
            method,
            criterion: Criterion::Release,
            poses,
            successes,
            invalid: 1,
            ejected_successes: 0,
            success_rate: successes as f64 / poses as f64,
        }
    }

    #[test]
    fn the_average_is_the_mean_of_the_objects_rates() {
        let rows =
            [row("cup", "mvbb", 1, 2), row("pot", "mvbb", 3, 4), row("cup", "surface", 0, 5)];
        let avg = averages(&rows, &[Method::Mvbb, Method::Surface], &[Criterion::Release]);
        assert!((avg[0].success_rate - 0.625).abs() < 1e-12);
        assert_eq!(avg[0].objects, 2);
        assert_eq!(avg[1].success_rate, 0.0);
        let md =
            table_markdown(&rows, &avg, &[Method::Mvbb, Method::Surface], &[Criterion::Release]);
        assert!(md.contains("| cup | 50.00% (1/2, 1 invalid) | 0.00% (0/5, 1 invalid) |"), "{md}");
        assert!(md.contains("| pot | 75.00% (3/4, 1 invalid) | - |"), "{md}");
        assert!(md.contains("**62.50%**"), "{md}");
    }

    #[test]
    fn authors_rows_get_an_ejected_column_and_the_papers_numbers() {
        let mut cup = row("cup", "mvbb", 21, 40);
        cup.criterion = Criterion::Authors;
        cup.ejected_successes = 5;
        let rows = [cup];
        let avg = averages(&rows, &[Method::Mvbb], &[Criterion::Authors]);
        let md = table_markdown(&rows, &avg, &[Method::Mvbb], &[Criterion::Authors]);
        assert!(md.contains("| object | mvbb (authors) | mvbb (authors): ejected |"), "{md}");
        assert!(md.contains("| cup | 52.50% (21/40, 1 invalid) | 5 of 21 |"), "{md}");
        let paper = paper_comparison(&rows);
        assert!(paper.contains("| cup | 52.50% | 52.50% | - | 7.50% |"), "{paper}");
        assert!(paper.contains("| **average** | 52.50% | 77.61% | - | 18.81% |"), "{paper}");
    }

    #[test]
    fn objects_may_be_named_for_the_table() {
        assert_eq!(named_source("cup=a/b.stl"), ("cup".into(), "a/b.stl".into()));
        assert_eq!(named_source("a/b.stl"), ("b".into(), "a/b.stl".into()));
        assert_eq!(named_source("builtin:mug"), ("mug".into(), "builtin:mug".into()));
        assert_eq!(named_source("dir=x/y/z.stl"), ("dir".into(), "x/y/z.stl".into()));
        assert_eq!(named_source("a/b=c.stl"), ("b=c".into(), "a/b=c.stl".into()));
    }
}
