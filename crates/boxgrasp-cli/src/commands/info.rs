//! `boxgrasp info`: what was read from an object, as text or one JSON object.

use boxgrasp::input::{BUILTINS, Loaded};

use crate::commands::object::ObjectArgs;

/// Options of `boxgrasp info`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub object: ObjectArgs,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// What `info` reports, also its JSON form.
#[derive(serde::Serialize)]
pub struct Info {
    pub source: String,
    /// What the object was read as: `ply`, `pcd`, `stl`, `obj`, `xyz`, `shl` or `builtin`.
    pub format: &'static str,
    pub points: usize,
    pub triangles: usize,
    pub mesh_closed: bool,
    pub bounds_min: [f64; 3],
    pub bounds_max: [f64; 3],
    pub size_m: [f64; 3],
    pub units_assumed: boxgrasp::input::Units,
    pub units_guessed: bool,
    pub up: [f64; 3],
    pub support_height_m: f64,
    pub dropped_non_finite: usize,
    /// The box of all points by each fit (`None` for no points).
    pub root_box_pca: Option<RootBox>,
    pub root_box_min_volume: Option<RootBox>,
    pub warnings: Vec<String>,
}

/// A root box in `info`: its volume and full side lengths (longest first).
#[derive(serde::Serialize)]
pub struct RootBox {
    pub volume_m3: f64,
    pub extents_m: [f64; 3],
}

impl RootBox {
    fn of(b: Option<boxgrasp::geometry::OrientedBox>) -> Option<Self> {
        b.map(|b| RootBox { volume_m3: b.volume(), extents_m: (b.half_extents * 2.0).to_array() })
    }

    fn text(b: &Option<Self>) -> String {
        match b {
            Some(b) => format!(
                "{:.1} cm^3, {:.1} x {:.1} x {:.1} mm",
                b.volume_m3 * 1e6,
                b.extents_m[0] * 1e3,
                b.extents_m[1] * 1e3,
                b.extents_m[2] * 1e3
            ),
            None => "none (no points)".to_string(),
        }
    }
}

impl Info {
    pub fn new(loaded: &Loaded) -> Self {
        let object = &loaded.object;
        let (lo, hi) = object.bounds();
        Info {
            source: object.source.clone(),
            format: loaded.read_from.name(),
            points: object.points.len(),
            triangles: object.mesh.as_ref().map_or(0, |m| m.triangles.len()),
            mesh_closed: object.mesh.as_ref().is_some_and(|m| m.is_closed()),
            bounds_min: lo.to_array(),
            bounds_max: hi.to_array(),
            size_m: (hi - lo).to_array(),
            units_assumed: loaded.units_assumed,
            units_guessed: loaded.units_guessed,
            up: object.up.to_array(),
            support_height_m: object.support_height_m,
            dropped_non_finite: loaded.dropped_non_finite,
            root_box_pca: RootBox::of(boxgrasp::geometry::pca_box(&object.points)),
            root_box_min_volume: RootBox::of(boxgrasp::geometry::min_volume_box(&object.points)),
            warnings: loaded.warnings.clone(),
        }
    }

    /// The text form, one fact per line.
    pub fn text(&self) -> String {
        let v = |a: [f64; 3]| format!("[{:.4}, {:.4}, {:.4}]", a[0], a[1], a[2]);
        let mesh = match (self.triangles, self.mesh_closed) {
            (0, _) => "none (point cloud)".to_string(),
            (n, true) => format!("{n} triangles, closed"),
            (n, false) => format!("{n} triangles, open"),
        };
        format!(
            "object      {}\nformat      {}\npoints      {}\nmesh        {mesh}\nbounds min  {} m\nbounds max  {} m\n\
             size        {:.4} x {:.4} x {:.4} m\nunits       {}{}\nup          {}\n\
             support     {:.4} m along up\ndropped     {} non-finite points\n\
             box pca     {}\nbox min-vol {}\n",
            self.source,
            self.format,
            self.points,
            v(self.bounds_min),
            v(self.bounds_max),
            self.size_m[0],
            self.size_m[1],
            self.size_m[2],
            self.units_assumed.name(),
            if self.units_guessed { " (guessed from size)" } else { "" },
            v(self.up),
            self.support_height_m,
            self.dropped_non_finite,
            RootBox::text(&self.root_box_pca),
            RootBox::text(&self.root_box_min_volume),
        )
    }
}

pub fn run(args: Args) -> anyhow::Result<()> {
    if args.object.object == "builtin:list" {
        for (name, description) in BUILTINS {
            println!("builtin:{name:<8} {description}");
        }
        return Ok(());
    }
    let loaded = args.object.load()?;
    let info = Info::new(&loaded);
    if args.json {
        boxgrasp::output::check_finite(&info)
            .map_err(|field| anyhow::anyhow!("{field} is not a finite number: no JSON printed"))?;
        println!("{}", serde_json::to_string(&info)?);
    } else {
        print!("{}", info.text());
    }
    Ok(())
}
