//! The object options shared by every command that reads an object (OBJECT, --units, --up, ...).

use boxgrasp::input::{self, LoadOptions, Loaded, Units, UpAxis};

/// Where the object comes from and how to read it.
#[derive(clap::Args, Clone, Debug)]
pub struct ObjectArgs {
    /// A point cloud or mesh file (.ply .pcd .stl .obj .xyz .shl), `-` for stdin, or
    /// `builtin:NAME` (`builtin:list` lists them).
    pub object: String,
    #[command(flatten)]
    pub read: ReadArgs,
}

/// How to read an object, whichever it is: shared by the commands of one object and `batch`.
#[derive(clap::Args, Clone, Debug)]
pub struct ReadArgs {
    /// The file's format (default: by its extension; for stdin, told by its content, which works
    /// for ply, pcd, stl and obj: xyz and shl on stdin need this flag).
    #[arg(long, value_enum)]
    pub format: Option<FormatArg>,
    /// Length unit of the file; default: guessed from its size (over 3 across: mm).
    #[arg(long, value_enum)]
    pub units: Option<UnitsArg>,
    /// The object's up direction in the file's frame: an axis (`-y`), a vector (`0,-0.92,0.40`),
    /// or `auto` (the pose it rests in).
    #[arg(long, default_value = "auto", value_parser = parse_up, allow_hyphen_values = true)]
    pub up: UpAxis,
    /// For a mesh: use this many area-weighted surface samples instead of its vertices.
    #[arg(long, value_name = "N")]
    pub sample: Option<usize>,
    /// Seed of the surface sampling.
    #[arg(long, default_value_t = 0)]
    pub sample_seed: u64,
    /// Refuse a file holding more points than this (PLY vertices, PCD points, STL triangles,
    /// lines of points), before decoding it.
    #[arg(long, value_name = "N", default_value_t = input::DEFAULT_MAX_POINTS)]
    pub max_points: u64,
}

/// `--units`.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum UnitsArg {
    Mm,
    M,
}

impl From<UnitsArg> for Units {
    fn from(units: UnitsArg) -> Units {
        match units {
            UnitsArg::Mm => Units::Millimetres,
            UnitsArg::M => Units::Metres,
        }
    }
}

/// `--format`.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum FormatArg {
    Ply,
    Pcd,
    Stl,
    Obj,
    Xyz,
    Shl,
}

impl FormatArg {
    fn format(self) -> input::Format {
        match self {
            FormatArg::Ply => input::Format::Ply,
            FormatArg::Pcd => input::Format::Pcd,
            FormatArg::Stl => input::Format::Stl,
            FormatArg::Obj => input::Format::Obj,
            FormatArg::Xyz => input::Format::Xyz,
            FormatArg::Shl => input::Format::Shl,
        }
    }
}

/// `--up`: `x`, `-z`, ..., or `auto`.
pub fn parse_up(text: &str) -> Result<UpAxis, String> {
    text.parse()
}

impl ReadArgs {
    /// The library's load options.
    pub fn options(&self) -> LoadOptions {
        LoadOptions {
            units: self.units.map(Units::from),
            up: self.up,
            sample_points: self.sample,
            seed: self.sample_seed,
            max_points: self.max_points,
            format: self.format.map(FormatArg::format),
        }
    }
}

impl ObjectArgs {
    /// The library's load options.
    pub fn options(&self) -> LoadOptions {
        self.read.options()
    }

    /// Read the object, printing the loader's warnings to stderr.
    pub fn load(&self) -> anyhow::Result<Loaded> {
        // The library's errors already name the file.
        let loaded = input::load(&self.object, &self.options())?;
        for warning in &loaded.warnings {
            eprintln!("warning: {}: {warning}", self.object);
        }
        let o = &loaded.object;
        super::report::detail(&format!(
            "read {}: {} points, up ({:.4}, {:.4}, {:.4})",
            o.source,
            o.points.len(),
            o.up.x,
            o.up.y,
            o.up.z
        ));
        Ok(loaded)
    }
}
