//! The object options shared by every command that reads an object (OBJECT, --units, --up, ...).

use boxgrasp::input::{self, LoadOptions, Loaded};

/// Where the object comes from and how to read it.
#[derive(clap::Args, Clone, Debug)]
pub struct ObjectArgs {
    /// A point cloud or mesh file (.ply .pcd .stl .obj .xyz .shl) or `builtin:NAME`.
    pub object: String,
}

impl ObjectArgs {
    /// Read the object, printing the loader's warnings to stderr.
    #[allow(dead_code)] // used once the subcommands are built
    pub fn load(&self) -> anyhow::Result<Loaded> {
        let loaded = input::load(&self.object, &LoadOptions::default())?;
        for warning in &loaded.warnings {
            eprintln!("warning: {warning}");
        }
        Ok(loaded)
    }
}
