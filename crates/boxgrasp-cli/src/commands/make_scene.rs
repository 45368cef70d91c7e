//! `boxgrasp make-scene`: a synthetic depth frame of an object standing on a table, with a
//! clutter box and a wall, as a depth camera driver writes it (an organised PCD with NaN holes
//! and the camera in its VIEWPOINT). For trying `boxgrasp scene` without a camera.

use std::path::PathBuf;

use boxgrasp::output;
use boxgrasp::perception::synthetic::{Camera, SceneSpec, eye_around_table, render_scene};

use super::object::ObjectArgs;

/// Options of `boxgrasp make-scene`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub object: ObjectArgs,
    /// Camera position `K` of 8 around the table (0: on the world's +x side).
    #[arg(long, default_value_t = 0)]
    pub view: usize,
    /// Camera distance from the object, horizontally, and height above the table, metres.
    #[arg(long, default_value_t = 0.75)]
    pub distance: f64,
    #[arg(long, default_value_t = 0.45)]
    pub height: f64,
    /// Image size `WIDTHxHEIGHT` (a Kinect-like 62-degree view at any size).
    #[arg(long, default_value = "640x480", value_parser = parse_size)]
    pub size: (usize, usize),
    /// A perfect sensor: no depth noise, flying pixels or dropouts.
    #[arg(long)]
    pub clean: bool,
    /// No clutter box and no wall.
    #[arg(long)]
    pub alone: bool,
    /// Seed of the sensor's noise.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// The PCD to write (`-`: stdout).
    #[arg(long)]
    pub out: PathBuf,
}

fn parse_size(text: &str) -> Result<(usize, usize), String> {
    let parse = |v: &str| v.trim().parse::<usize>().ok().filter(|n| (16..=4096).contains(n));
    match text.split_once('x').map(|(w, h)| (parse(w), parse(h))) {
        Some((Some(w), Some(h))) => Ok((w, h)),
        _ => Err(format!("`{text}` is not a size WIDTHxHEIGHT with sides of 16 to 4096 pixels")),
    }
}

pub fn run(args: Args) -> anyhow::Result<()> {
    if !(args.distance.is_finite() && args.distance > 0.1 && args.height.is_finite()) {
        anyhow::bail!("--distance must be over 0.1 m and --height finite");
    }
    output::reserve(&args.out)?;
    let loaded = args.object.load()?;
    let Some(mesh) = loaded.object.mesh.clone() else {
        anyhow::bail!(
            "{} is a point cloud: make-scene renders meshes (.ply with faces, .stl, .obj, builtin:NAME)",
            args.object.object
        );
    };
    // The object's up becomes the world's +z.
    let rotation =
        boxgrasp::math::Quat::from_rotation_arc(loaded.object.up, boxgrasp::math::Vec3::Z);
    let mesh = boxgrasp::input::TriMesh {
        vertices: mesh.vertices.iter().map(|v| rotation * *v).collect(),
        triangles: mesh.triangles,
    };
    let (width, height) = args.size;
    let rendered = render_scene(&SceneSpec {
        object: mesh,
        eye: eye_around_table(args.view, 8, args.distance, args.height),
        camera: Camera::kinect(width, height),
        sensor_faults: !args.clean,
        clutter: !args.alone,
        seed: args.seed,
    });
    let bytes = output::pcd::organised_pcd_bytes(
        &rendered.cloud.points,
        width,
        height,
        &rendered.world_from_camera,
    );
    output::write_file_or_stdout(&args.out, &bytes)?;
    if output::is_stdout(&args.out) {
        super::report::data_on_stdout();
    }
    super::report::set("outputs", [args.out.display().to_string()]);
    super::report::say_on_stderr(&format!(
        "wrote {} ({width}x{height}, {} of {} pixels with a return; world frame, table top z = 0, camera in VIEWPOINT)\n",
        if output::is_stdout(&args.out) {
            "the PCD to stdout".to_string()
        } else {
            args.out.display().to_string()
        },
        rendered.cloud.finite_count(),
        width * height
    ))?;
    Ok(())
}
