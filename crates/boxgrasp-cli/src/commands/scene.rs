//! `boxgrasp scene`: grasps from a depth camera's cloud of objects on a table. Clean, find the
//! support plane, cluster what stands on it, then plan on the chosen objects with poses kept in
//! the space the camera saw.

use std::path::PathBuf;

use anyhow::Context;
use boxgrasp::hand::{self, HandModel};
use boxgrasp::input::{self, Limits, Units};
use boxgrasp::math::{Pose, Vec3};
use boxgrasp::output::{self, PlannedObject, SceneFile};
use boxgrasp::perception::{
    ObjectChoice, OneSided, Scene, SceneParams, SensorCloud, analyse_scene, parse_pose_xyz_qxyzw,
};
use boxgrasp::planning::{Plan, PlanParams, Rejection};

use super::decomposition_args::DecompositionArgs;
use super::object::UnitsArg;

/// Options of `boxgrasp scene`.
#[derive(clap::Args)]
pub struct Args {
    /// The sensor's cloud: .pcd (organised or not; its VIEWPOINT places the camera), .ply or .xyz.
    pub cloud: String,
    /// Length unit of the file (default: metres, as camera drivers write). Always obeyed.
    #[arg(long, value_enum)]
    pub units: Option<UnitsArg>,
    /// The camera's pose in the world, `x,y,z,qx,qy,qz,qw` (the cloud is then in the camera's
    /// frame); grasps are also written in the world frame. Default: the PCD's VIEWPOINT, else
    /// the cloud's own frame is the camera's (z forward, x right, y down).
    #[arg(long, value_parser = parse_pose_xyz_qxyzw, allow_hyphen_values = true)]
    pub camera_from_world: Option<Pose>,
    /// Keep only points in the box `xmin,ymin,zmin,xmax,ymax,zmax` (cloud frame, metres).
    #[arg(long, value_parser = parse_crop, allow_hyphen_values = true)]
    pub crop: Option<(Vec3, Vec3)>,
    /// Keep only points at camera depths `NEAR,FAR` (metres).
    #[arg(long, value_parser = parse_range)]
    pub depth_range: Option<(f64, f64)>,
    /// Voxel size of the downsampling, metres (0: none).
    #[arg(long, default_value_t = 0.005)]
    pub voxel: f64,
    /// The table's up direction `X,Y,Z` in the cloud's frame, when the default guess (world +z,
    /// else the camera's -y) is wrong, e.g. `0,0,-1` for a camera looking straight down.
    #[arg(long, value_parser = parse_vector, allow_hyphen_values = true)]
    pub up: Option<Vec3>,
    /// Which objects to plan on: `nearest` (to the camera), `largest`, `all`, or a cluster id.
    #[arg(long, default_value = "nearest")]
    pub object: ObjectChoice,
    /// Clusters of fewer points (after downsampling) are noise.
    #[arg(long, default_value_t = 30)]
    pub min_cluster_points: usize,
    /// Points closer than this join one cluster, metres (2.5 cm: a thin-walled pot's near and
    /// far walls, and its handle, stay one object).
    #[arg(long, default_value_t = 0.025)]
    pub cluster_tolerance: f64,
    /// Keep poses whose hand enters space the camera did not see (behind surfaces, out of view).
    #[arg(long)]
    pub allow_unseen: bool,
    /// Boxes of the one-sided view: `as-seen` (fitted to the seen points) or `extend` (grown
    /// away from the camera to their width, or down to the table).
    #[arg(long, value_enum, default_value = "as-seen")]
    pub one_sided: OneSidedArg,
    /// The frame name of the MoveIt grasps (the cloud's `header.frame_id`).
    #[arg(long, default_value = "camera", value_parser = super::moveit_args::parse_frame_name)]
    pub frame_id: String,
    /// The hand frame whose pose `grasp_pose` gives: the hand file's parent link (the default)
    /// or `palm` (the planner's palm frame).
    #[arg(long, value_name = "LINK", value_parser = super::moveit_args::parse_frame_name)]
    pub hand_frame: Option<String>,
    /// A built-in hand (softhand-paper, softhand-urdf, parallel-gripper) or a hand TOML file.
    #[arg(long, default_value = "softhand-paper")]
    pub hand: String,
    /// How many boxes, in order, get poses.
    #[arg(long, default_value_t = 5)]
    pub boxes: usize,
    /// Poses per box.
    #[arg(long = "per-box", default_value_t = 40)]
    pub per_box: usize,
    /// Seed of every random choice (RANSAC and pose draws).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Refuse a file holding more points than this, before decoding it.
    #[arg(long, value_name = "N", default_value_t = input::DEFAULT_MAX_POINTS)]
    pub max_points: u64,
    /// Write the JSON here (default, or `-`: to stdout, with the summary on stderr).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Also write a 3D scene (glTF binary): the first chosen object's points, boxes and poses,
    /// with the table's points and the other clusters around them.
    #[arg(long, value_name = "PATH.glb")]
    pub scene: Option<PathBuf>,
    /// Also draw the same as a figure (.png or .svg): front, side and top views of the first
    /// chosen object's points, boxes and poses over the table and the other clusters.
    #[arg(long, value_name = "PATH.png")]
    pub figure: Option<PathBuf>,
    #[command(flatten)]
    pub decomposition: DecompositionArgs,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum OneSidedArg {
    Extend,
    AsSeen,
}

fn numbers(text: &str, n: usize, what: &str) -> Result<Vec<f64>, String> {
    let values: Vec<f64> = text
        .split(',')
        .map(|v| v.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| format!("`{text}` is not {what}"))?;
    if values.len() != n || !values.iter().all(|v| v.is_finite()) {
        return Err(format!("`{text}` is not {what}"));
    }
    Ok(values)
}

fn parse_crop(text: &str) -> Result<(Vec3, Vec3), String> {
    let v = numbers(text, 6, "six numbers xmin,ymin,zmin,xmax,ymax,zmax")?;
    let (lo, hi) = (Vec3::new(v[0], v[1], v[2]), Vec3::new(v[3], v[4], v[5]));
    if !lo.cmple(hi).all() {
        return Err(format!("`{text}`: each min must be at most its max"));
    }
    Ok((lo, hi))
}

fn parse_range(text: &str) -> Result<(f64, f64), String> {
    let v = numbers(text, 2, "two depths NEAR,FAR in metres")?;
    if !(0.0..=v[1]).contains(&v[0]) {
        return Err(format!("`{text}`: give 0 <= NEAR <= FAR"));
    }
    Ok((v[0], v[1]))
}

fn parse_vector(text: &str) -> Result<Vec3, String> {
    let v = numbers(text, 3, "a vector X,Y,Z")?;
    let v = Vec3::new(v[0], v[1], v[2]);
    if v.length() < 1e-9 {
        return Err(format!("`{text}` is not a direction: give a non-zero vector"));
    }
    Ok(v.normalize())
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from("-"));
    // One output may go to stdout (`-`); a figure there is a PNG.
    let on_stdout = [Some(&out), args.scene.as_ref(), args.figure.as_ref()]
        .into_iter()
        .flatten()
        .filter(|p| output::is_stdout(p))
        .count();
    if on_stdout > 1 {
        anyhow::bail!(
            "only one of --out, --scene and --figure can go to stdout (`-`; --out is stdout \
             unless given): give the others files"
        );
    }
    if let Some(path) = &args.scene {
        boxgrasp_render::check_scene_path(path)?;
        output::reserve(path)?;
    }
    let figure_format = match &args.figure {
        Some(path) if output::is_stdout(path) => Some(boxgrasp_render::ImageFormat::Png),
        Some(path) => Some(boxgrasp_render::ImageFormat::from_path(path)?),
        None => None,
    };
    if let Some(path) = &args.figure {
        output::reserve(path)?;
    }
    if on_stdout > 0 {
        super::report::data_on_stdout();
    }
    output::reserve(&out)?;
    let hand = hand::load_hand(&args.hand)?;
    let frames = boxgrasp::output::MoveitFrames::new(
        &hand,
        &boxgrasp::output::MoveitOptions {
            frame_id: args.frame_id.clone(),
            hand_frame: args.hand_frame.clone(),
            ..Default::default()
        },
    )?;
    let units = args.units.map(Units::from);
    let limits = Limits { max_points: args.max_points, ..Limits::default() };
    let cloud = SensorCloud::read(&args.cloud, units, args.camera_from_world, &limits)?;
    let params = SceneParams {
        crop: args.crop,
        depth_range_m: args.depth_range,
        voxel_m: args.voxel,
        up_hint: args.up,
        cluster_tolerance_m: args.cluster_tolerance,
        min_cluster_points: args.min_cluster_points,
        seed: args.seed,
        ..SceneParams::default()
    };
    let scene = analyse_scene(&cloud, &params)?;
    let chosen = scene.choose(args.object)?;
    let plan_params = PlanParams {
        decompose: args.decomposition.params(),
        boxes: args.boxes,
        per_box: args.per_box,
        seed: args.seed,
        ..PlanParams::default()
    };
    let one_sided = match args.one_sided {
        OneSidedArg::Extend => OneSided::Extend,
        OneSidedArg::AsSeen => OneSided::AsSeen,
    };
    let mut planned = Vec::new();
    for &id in &chosen {
        let (object, plan) = scene
            .plan(id, &hand, &plan_params, one_sided, args.allow_unseen)
            .with_context(|| format!("planning grasps of cluster {id} of {}", args.cloud))?;
        planned.push((id, object, plan));
    }
    if let Some((_, object, plan)) = planned.first()
        && (args.scene.is_some() || args.figure.is_some())
    {
        let mut picture = boxgrasp_render::Scene::from_plan(object, plan, &hand);
        // The hand as its palm and phalanges, as `render` draws it (collision boxes for a hand
        // with no model of its links).
        if let Ok(links) = boxgrasp_sim::open_hand_links(&hand) {
            picture.hand_boxes = links;
        }
        picture.context.push(("support_plane".to_string(), scene.support_points.clone()));
        for c in scene.clusters.iter().filter(|c| !planned.iter().any(|(id, _, _)| *id == c.id)) {
            picture.context.push((format!("cluster_{}_{:?}", c.id, c.kind), c.points.clone()));
        }
        if let Some(path) = &args.scene {
            boxgrasp_render::write_scene_glb(path, &picture)?;
            super::report::wrote(path)?;
        }
        if let (Some(path), Some(format)) = (&args.figure, figure_format) {
            let bytes =
                boxgrasp_render::render_figure(&picture, &boxgrasp_render::View::STANDARD, format)?;
            output::write_file_or_stdout(path, &bytes)?;
            super::report::wrote(path)?;
        }
    }
    let records: Vec<PlannedObject> = planned
        .iter()
        .map(|(cluster, object, plan)| PlannedObject { cluster: *cluster, object, plan })
        .collect();
    let file = SceneFile::of(
        &scene,
        &records,
        &hand,
        &plan_params,
        &frames,
        (args.allow_unseen, one_sided),
    );
    let json = output::to_json_pretty(&out, &file)?;
    let summary = summary(&scene, &planned, &hand);
    output::write_file_or_stdout(&out, json.as_bytes())?;
    super::report::say(&summary)?;
    super::report::wrote(&out)?;
    super::report::set("clusters", scene.clusters.len());
    let kept: Vec<serde_json::Value> = planned
        .iter()
        .map(|(id, _, plan)| {
            serde_json::json!({ "cluster": id, "poses_kept": plan.grasps.len(), "poses_wanted": plan.poses_wanted })
        })
        .collect();
    super::report::set("objects", kept);
    if planned.iter().all(|(_, _, plan)| plan.grasps.is_empty()) {
        let message = "no pose was kept (the reasons are above; the file is written)".into();
        return Err(super::Exit { code: super::NO_GRASPS, message }.into());
    }
    Ok(())
}

/// The steps' counts, the clusters, and per object its poses and why not more.
fn summary(
    scene: &Scene,
    planned: &[(usize, boxgrasp::input::Object, Plan)],
    hand: &HandModel,
) -> String {
    let c = &scene.counts;
    let plane = scene.support.plane;
    let mut text = format!(
        "{} points ({} finite, {} after the crop, {} after downsampling)\nsupport plane: normal \
         ({:.3}, {:.3}, {:.3}), offset {:.3} m, {} points; {} above it, {} outliers removed\n\
         seen space: {}\n",
        c.points,
        c.finite,
        c.cropped,
        c.downsampled,
        plane.normal.x,
        plane.normal.y,
        plane.normal.z,
        plane.offset_m,
        c.support_inliers,
        c.above_support,
        c.outliers_removed,
        if scene.seen_space_organised {
            "the organised depth image"
        } else {
            "the points projected into a depth image"
        }
    );
    for cluster in &scene.clusters {
        text += &format!(
            "  cluster {}: {:?}, {} points, centroid ({:.3}, {:.3}, {:.3}) m, {:.0} x {:.0} x {:.0} mm, \
             {:.2} m from the camera\n",
            cluster.id,
            cluster.kind,
            cluster.points.len(),
            cluster.centroid.x,
            cluster.centroid.y,
            cluster.centroid.z,
            cluster.size_m.x * 1e3,
            cluster.size_m.y * 1e3,
            cluster.size_m.z * 1e3,
            cluster.distance_m
        );
    }
    for (id, _, plan) in planned {
        text += &format!(
            "cluster {id}: {} of {} poses kept (hand {})\n",
            plan.grasps.len(),
            plan.poses_wanted,
            hand.name
        );
        for r in Rejection::ALL.iter().filter(|r| plan.rejected(**r) > 0) {
            text += &format!("  {:>6} {}: {}\n", plan.rejected(*r), r.as_str(), r.describe());
        }
    }
    text
}
