//! `boxgrasp decompose`: the object's boxes, as a short table or JSON.

use std::path::PathBuf;

use anyhow::Context;
use boxgrasp::decomposition::{Decomposition, decompose};
use boxgrasp::output::{self, DecomposeFile};

use super::decomposition_args::{BoxOrderArg, DecompositionArgs, parse_box_order};
use super::object::ObjectArgs;

/// Options of `boxgrasp decompose`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub object: ObjectArgs,
    #[command(flatten)]
    pub decomposition: DecompositionArgs,
    /// Which box first: outermost, largest, topmost, closest:X,Y,Z (metres, object frame), or
    /// box node ids first, e.g. `3,5`.
    #[arg(long, default_value = "outermost", value_parser = parse_box_order)]
    pub order: BoxOrderArg,
    /// Write the boxes as JSON to this file, or `-` for stdout (the table then goes to stderr).
    #[arg(long, value_name = "PATH|-")]
    pub json: Option<PathBuf>,
    /// Put each box's point indices in the JSON.
    #[arg(long)]
    pub indices: bool,
    /// Also write a 3D scene of the points and boxes (glTF binary, opens in any glTF viewer), or
    /// `-` for stdout (the table then goes to stderr).
    #[arg(long, value_name = "PATH.glb|-")]
    pub scene: Option<PathBuf>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let to_stdout = |p: &Option<PathBuf>| p.as_deref().is_some_and(output::is_stdout);
    if to_stdout(&args.json) && to_stdout(&args.scene) {
        anyhow::bail!("--json - and --scene - cannot both go to stdout: give one a file");
    }
    if let Some(path) = &args.scene {
        boxgrasp_render::check_scene_path(path)?;
        output::reserve(path)?;
    }
    if let Some(path) = &args.json {
        output::reserve(path)?;
    }
    // The table goes where the data does not.
    if to_stdout(&args.json) || to_stdout(&args.scene) {
        super::report::data_on_stdout();
    }
    let say = |text: &str| super::report::say(text);
    let loaded = args.object.load()?;
    let object = &loaded.object;
    let params = args.decomposition.params();
    let mut decomposition = decompose(&object.points, &params)
        .with_context(|| format!("decomposing {}", object.source))?;
    args.order.apply(&mut decomposition, object.center(), object.up)?;
    let table = table(&decomposition, object.points.len());
    if let Some(path) = &args.scene {
        let scene = boxgrasp_render::Scene::from_decomposition(object, &decomposition);
        boxgrasp_render::write_scene_glb(path, &scene)?;
        super::report::wrote(path)?;
    }
    super::report::set("boxes", decomposition.leaves.len());
    let Some(path) = &args.json else {
        say(&table)?;
        return Ok(());
    };
    let file = DecomposeFile::of(object, &decomposition, &params, args.indices);
    let json = output::to_json_pretty(path, &file)?;
    output::write_file_or_stdout(path, json.as_bytes())?;
    say(&table)?;
    super::report::wrote(path)?;
    Ok(())
}

/// One line per box: order, node, parent, depth, points, volume, sides and centre.
fn table(decomposition: &Decomposition, points: usize) -> String {
    let root = &decomposition.root;
    let sides =
        |h: boxgrasp::math::Vec3| format!("{:.1} x {:.1} x {:.1}", 2e3 * h.x, 2e3 * h.y, 2e3 * h.z);
    let mut text = format!(
        "{} boxes for {points} points (root {:.1} cm^3, {} mm)\n",
        decomposition.leaves.len(),
        root.volume() * 1e6,
        sides(root.half_extents)
    );
    text += "  id  node parent depth points  volume cm^3  sides mm                 centre m\n";
    for (id, leaf) in decomposition.leaves.iter().enumerate() {
        let b = &leaf.oriented_box;
        let c = b.center();
        text += &format!(
            "{id:>4} {:>5} {:>6} {:>5} {:>6} {:>12.2}  {:<24} [{:.4}, {:.4}, {:.4}]\n",
            leaf.node_id,
            leaf.parent.map_or("-".to_string(), |p| p.to_string()),
            leaf.depth,
            leaf.point_indices.len(),
            b.volume() * 1e6,
            sides(b.half_extents),
            c.x,
            c.y,
            c.z
        );
    }
    text
}
