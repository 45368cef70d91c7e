//! `boxgrasp plan`: collision-free hand poses on an object's boxes (or the surface baseline),
//! written as JSON with a ROS `moveit_msgs/Grasp` per pose.

use std::path::PathBuf;

use anyhow::Context;
use boxgrasp::decomposition::BoxOrder;
use boxgrasp::hand::{self, HandModel};
use boxgrasp::output;
use boxgrasp::planning::{self, Method, Plan, PlanParams, Rejection};

use super::decomposition_args::{BoxOrderArg, DecompositionArgs, parse_box_order};
use super::moveit_args::MoveitArgs;
use super::object::ObjectArgs;
use super::refine_args::{RefineArgs, check_same_boxes};

/// Options of `boxgrasp plan`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub object: ObjectArgs,
    #[command(flatten)]
    pub planning: PlanningArgs,
    /// Write the JSON here, or `-` for stdout (the default, with the summary on stderr).
    #[arg(long, value_name = "PATH|-")]
    pub out: Option<PathBuf>,
    /// Also write a 3D scene of the points, boxes and hand poses (glTF binary), or `-` for
    /// stdout (then --out FILE is needed for the JSON).
    #[arg(long, value_name = "PATH.glb|-")]
    pub scene: Option<PathBuf>,
    #[command(flatten)]
    pub moveit: MoveitArgs,
    #[command(flatten)]
    pub refine: RefineArgs,
}

/// The planning options, shared by `plan` and `batch`.
#[derive(clap::Args)]
pub struct PlanningArgs {
    /// A built-in hand (softhand-paper, softhand-urdf, parallel-gripper) or a hand TOML file.
    #[arg(long, default_value = "softhand-paper")]
    pub hand: String,
    /// `mvbb`: the hand aligned to the object's boxes, collision filtered (the paper's method);
    /// `surface`: the paper's baseline, unfiltered poses along surface normals.
    #[arg(long, value_enum, default_value = "mvbb")]
    pub method: MethodArg,
    /// How many boxes, in order, get poses.
    #[arg(long, default_value_t = 5)]
    pub boxes: usize,
    /// Poses per box.
    #[arg(long = "per-box", default_value_t = 40)]
    pub per_box: usize,
    /// Which boxes first: outermost, largest, topmost, closest:X,Y,Z (metres, object frame), or
    /// a list of box node ids (as `boxgrasp decompose` prints them), e.g. `3,5`.
    #[arg(long, default_value = "outermost", value_parser = parse_box_order)]
    pub order: BoxOrderArg,
    /// Seed of every random choice.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Palm distance from the box face, metres (default: the hand's, 0.005 for the SoftHand).
    #[arg(long)]
    pub standoff: Option<f64>,
    #[command(flatten)]
    pub decomposition: DecompositionArgs,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum MethodArg {
    Mvbb,
    Surface,
}

impl PlanningArgs {
    /// The library's plan parameters.
    pub fn params(&self) -> PlanParams {
        let (order, box_selection) = match &self.order {
            BoxOrderArg::Criterion(order) => (*order, None),
            BoxOrderArg::Nodes(ids) => (BoxOrder::Outermost, Some(ids.clone())),
        };
        PlanParams {
            method: match self.method {
                MethodArg::Mvbb => Method::Mvbb,
                MethodArg::Surface => Method::Surface,
            },
            decompose: self.decomposition.params(),
            order,
            boxes: self.boxes,
            per_box: self.per_box,
            standoff_m: self.standoff,
            seed: self.seed,
            box_selection,
            ..PlanParams::default()
        }
    }
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from("-"));
    let scene_to_stdout = args.scene.as_deref().is_some_and(output::is_stdout);
    if scene_to_stdout && output::is_stdout(&out) {
        anyhow::bail!("--scene - and the JSON cannot both go to stdout: give --out FILE");
    }
    if let Some(path) = &args.scene {
        boxgrasp_render::check_scene_path(path)?;
        output::reserve(path)?;
    }
    output::reserve(&out)?;
    let hand = hand::load_hand(&args.planning.hand)?;
    let frames = args.moveit.frames(&hand)?;
    super::report::detail(&format!(
        "hand {}: grasp poses of `{}`, stamped `{}`",
        hand.name, frames.link, frames.frame_id
    ));
    let loaded = args.object.load()?;
    let object = &loaded.object;
    let rounds = args.refine.read(object)?;
    let params = PlanParams { proposal: args.refine.proposal(&rounds)?, ..args.planning.params() };
    let plan = planning::plan(object, &hand, &params)
        .with_context(|| format!("planning grasps of {}", object.source))?;
    let file = boxgrasp::output::PlanFile::with_moveit(object, &hand, &params, &plan, &frames);
    check_same_boxes(&rounds, &file)?;
    if let Some(path) = &args.scene {
        let scene = boxgrasp_render::Scene::from_plan(object, &plan, &hand);
        boxgrasp_render::write_scene_glb(path, &scene)?;
        super::report::wrote(path)?;
    }
    let json = output::to_json_pretty(&out, &file)?;
    let summary = summary(&plan, &hand);
    output::write_file_or_stdout(&out, json.as_bytes())?;
    if output::is_stdout(&out) || scene_to_stdout {
        super::report::data_on_stdout();
    }
    super::report::say(&summary)?;
    super::report::wrote(&out)?;
    super::report::set("poses_kept", plan.grasps.len());
    super::report::set("poses_wanted", plan.poses_wanted);
    super::report::set("rejections", &plan.rejections);
    if plan.grasps.is_empty() {
        let message = "no pose was kept (the reasons are above; the file is written)".into();
        return Err(super::Exit { code: super::NO_GRASPS, message }.into());
    }
    Ok(())
}

/// What a person wants to know: how many poses, from which boxes, and why not more.
fn summary(plan: &Plan, hand: &HandModel) -> String {
    let mut text = format!(
        "{} of {} poses kept ({}, hand {})\n",
        plan.grasps.len(),
        plan.poses_wanted,
        match plan.method {
            Method::Mvbb => "boxes aligned, collision filtered",
            Method::Surface => "surface baseline, not collision filtered",
        },
        hand.name
    );
    for r in &plan.box_reports {
        let range = match r.x_range_m {
            Some((lo, hi)) => format!("x_t in [{:.1}, {:.1}] mm", lo * 1e3, hi * 1e3),
            None => "no collision-free x_t".to_string(),
        };
        let approach = match (r.alignment.over_edge, r.alignment.upright) {
            (true, _) => "over its edge",
            (false, true) => "from the side",
            (false, false) => "from above",
        };
        text += &format!(
            "  box {} (node {}): {} poses in {} tries, {range}, {approach}\n",
            r.box_id, r.node_id, r.kept, r.tries
        );
    }
    let reasons: Vec<String> = Rejection::ALL
        .iter()
        .filter(|r| plan.rejected(**r) > 0)
        .map(|r| format!("  {:>6} {}: {}", plan.rejected(*r), r.as_str(), r.describe()))
        .collect();
    if !reasons.is_empty() {
        text += "rejected or missing:\n";
        text += &(reasons.join("\n") + "\n");
    }
    if plan.grasps.is_empty() {
        text += "0 grasps: ";
        text += &if reasons.is_empty() {
            "the object gave no box to grasp".to_string()
        } else {
            "see the reasons above (try another --order, more --boxes, or --up)".to_string()
        };
        text += "\n";
    }
    text
}
