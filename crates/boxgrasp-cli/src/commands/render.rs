//! `boxgrasp render`: draw an object, its boxes and hand poses as a figure (PNG, SVG) or a 3D
//! scene (glTF binary).

use std::path::PathBuf;

use anyhow::Context;
use boxgrasp::decomposition::decompose;
use boxgrasp::output::{self, PlanFile};
use boxgrasp_render::{
    ImageFormat, Outcome, OutputFormat, PoseOutcomes, Scene, SuccessSample, View,
};

use super::decomposition_args::{BoxOrderArg, DecompositionArgs, parse_box_order};
use super::object::ObjectArgs;
mod closed_poses;
mod figure_args;
mod pose_outcomes;

use figure_args::FigureArgs;
use pose_outcomes::read_pose_outcomes;

/// Options of `boxgrasp render`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub object: ObjectArgs,
    /// Grasps file written by `boxgrasp plan` (its boxes and hand poses). Without it the object
    /// is decomposed here with the decomposition options.
    #[arg(long, value_name = "GRASPS.json")]
    pub grasps: Option<PathBuf>,
    /// Results file written by `boxgrasp simulate`: poses drawn green (held) or red (failed).
    #[arg(long, value_name = "RESULTS.json", requires = "grasps")]
    pub results: Option<PathBuf>,
    /// With --results: which success criterion colours the poses (`authors`, `release`,
    /// `lift`); default: the first the results list.
    #[arg(long, value_name = "NAME", requires = "results")]
    pub success_criterion: Option<String>,
    /// With --results: draw the success map (x_t against alpha_t per box, the paper's Fig. 8)
    /// instead of the views.
    #[arg(long, requires = "results")]
    pub success_map: bool,
    /// Without --grasps: which box comes first (as `decompose --order`).
    #[arg(long, default_value = "outermost", value_parser = parse_box_order)]
    pub order: BoxOrderArg,
    /// The hand drawn at each pose (preset name or TOML file); default: the grasps file's hand.
    #[arg(long)]
    pub hand: Option<String>,
    /// Draw at most this many hand poses, evenly spread over the file (the first always).
    #[arg(long, value_name = "N")]
    pub max_poses: Option<usize>,
    /// Which views a figure shows: `all` is front, side and top side by side.
    #[arg(long, value_enum, default_value = "all")]
    pub view: ViewArg,
    #[command(flatten)]
    pub figure: FigureArgs,
    #[command(flatten)]
    pub decomposition: DecompositionArgs,
    /// Output file: FIGURE.png, FIGURE.svg or SCENE.glb, or `-` for stdout (with --out-format).
    #[arg(long, short = 'o', value_name = "FILE|-")]
    pub out: PathBuf,
    /// The output's format (default: by the --out extension; needed for `-o -`).
    #[arg(long, value_enum)]
    pub out_format: Option<OutFormatArg>,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum OutFormatArg {
    Png,
    Svg,
    Glb,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum ViewArg {
    Front,
    Side,
    Top,
    Iso,
    All,
}

impl ViewArg {
    fn views(self) -> Vec<View> {
        match self {
            ViewArg::Front => vec![View::Front],
            ViewArg::Side => vec![View::Side],
            ViewArg::Top => vec![View::Top],
            ViewArg::Iso => vec![View::Iso],
            ViewArg::All => View::STANDARD.to_vec(),
        }
    }
}

pub fn run(args: Args) -> anyhow::Result<()> {
    // Refuse a bad output name before any work.
    let format = match args.out_format {
        Some(OutFormatArg::Png) => OutputFormat::Png,
        Some(OutFormatArg::Svg) => OutputFormat::Svg,
        Some(OutFormatArg::Glb) => OutputFormat::Glb,
        None if output::is_stdout(&args.out) => {
            anyhow::bail!("-o -: give the format of stdout with --out-format png|svg|glb")
        }
        None => OutputFormat::from_path(&args.out)?,
    };
    let image_format = match format {
        OutputFormat::Png => ImageFormat::Png,
        _ => ImageFormat::Svg,
    };
    output::reserve(&args.out)?;
    if output::is_stdout(&args.out) {
        super::report::data_on_stdout();
    }
    if format == OutputFormat::Glb && args.figure.any_size() {
        anyhow::bail!(
            "{}: --width, --dpi and --font-scale size a figure: write it as .png or .svg",
            args.out.display()
        );
    }
    if args.success_map && format == OutputFormat::Glb {
        anyhow::bail!(
            "{}: a success map is a figure: write it as .png or .svg",
            args.out.display()
        );
    }
    let loaded = args.object.load()?;
    let object = &loaded.object;
    let mut plan_file = None;
    // The hand drawn as its links (closed poses can be drawn then).
    let mut links_of = None;
    let mut scene = match &args.grasps {
        Some(path) => {
            let plan: PlanFile = output::read_output_file(path)?;
            let hand = super::trials::hand_of_plan(args.hand.as_deref(), &plan)
                .with_context(|| format!("cannot draw the hand poses of {}", path.display()))?;
            let mut scene = Scene::from_plan_file(object, &plan, &hand)
                .with_context(|| path.display().to_string())?;
            let (boxes, links) = args.figure.hand_boxes(&hand)?;
            scene.hand_boxes = boxes;
            links_of = links.then_some(hand);
            plan_file = Some(plan);
            scene
        }
        None => {
            let mut decomposition = decompose(&object.points, &args.decomposition.params())?;
            args.order.apply(&mut decomposition, object.center(), object.up)?;
            Scene::from_decomposition(object, &decomposition)
        }
    };
    let mut outcomes = PoseOutcomes::new();
    if let Some(path) = &args.results {
        let results = read_pose_outcomes(path, object, args.success_criterion.as_deref())?;
        outcomes = results.outcomes;
        scene.apply_outcomes(&outcomes).with_context(|| path.display().to_string())?;
        if let Some(hand) = &links_of
            && !args.success_map
        {
            closed_poses::apply(&mut scene, hand, &results.closed_hands, results.hand.as_deref())
                .with_context(|| path.display().to_string())?;
        }
    }
    if let (true, Some(plan)) = (args.success_map, &plan_file) {
        let samples: Vec<SuccessSample> = plan
            .grasps
            .iter()
            .filter_map(|g| {
                let success = match outcomes.get(g.id)? {
                    Outcome::Success => true,
                    Outcome::Failure => false,
                    Outcome::Invalid => return None,
                };
                Some(SuccessSample {
                    box_id: g.box_id?,
                    x_t_m: g.x_t_m,
                    alpha_t_rad: g.alpha_t_rad,
                    success,
                    round: 0,
                })
            })
            .collect();
        let skipped = outcomes.len() - samples.len();
        let options = args.figure.options();
        let bytes = boxgrasp_render::render_success_map_with(
            &object.source,
            &samples,
            image_format,
            &options,
        )?;
        output::write_file_or_stdout(&args.out, &bytes)?;
        super::report::set("simulated_poses", samples.len());
        super::report::say_on_stderr(&format!(
            "wrote {} ({} simulated poses; {skipped} invalid or without a box left out)\n",
            args.out.display(),
            samples.len()
        ))?;
        super::report::set("outputs", [args.out.display().to_string()]);
        return Ok(());
    }
    if let Some(max) = args.max_poses {
        scene.thin_poses(max);
    }
    let bytes = match format {
        OutputFormat::Glb => boxgrasp_render::scene_glb_bytes(&scene)
            .with_context(|| args.out.display().to_string())?,
        OutputFormat::Png | OutputFormat::Svg => {
            let options = args.figure.options();
            boxgrasp_render::render_figure_with(&scene, &args.view.views(), image_format, &options)?
        }
    };
    output::write_file_or_stdout(&args.out, &bytes)?;
    super::report::say_on_stderr(&format!(
        "wrote {} ({} points, {} boxes, {} hand poses)\n",
        args.out.display(),
        scene.points.len(),
        scene.boxes.len(),
        scene.poses.len()
    ))?;
    super::report::set("hand_poses", scene.poses.len());
    super::report::set("boxes", scene.boxes.len());
    // Counted in the summary's outputs; the line above already told a person.
    if output::is_stdout(&args.out) {
        super::report::data_on_stdout();
    }
    super::report::set("outputs", [args.out.display().to_string()]);
    Ok(())
}
