//! One file per subcommand; `object` holds the options every command that reads an object shares.

pub mod batch;
pub mod completions;
pub mod decompose;
pub mod decomposition_args;
pub mod evaluate;
pub mod help;
pub mod info;
pub mod make_scene;
pub mod man;
pub mod merge;
pub mod moveit_args;
pub mod object;
pub mod plan;
pub mod refine_args;
pub mod render;
pub mod report;
pub mod scene;
pub mod simulate;
pub mod trials;
pub mod wrist_args;

/// A run that finished its work but must not exit 0: `main` prints the message and exits with
/// the code (documented in the README).
#[derive(Debug)]
pub struct Exit {
    pub code: u8,
    pub message: String,
}

impl std::fmt::Display for Exit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Exit {}

/// Exit code of a plan that kept no pose (its file is written all the same).
pub const NO_GRASPS: u8 = 3;

/// Write `text`; a reader that went away (`| head`) is not an error.
pub fn emit(to: &mut impl std::io::Write, text: &str) -> anyhow::Result<()> {
    match to.write_all(text.as_bytes()).and_then(|()| to.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e.into()),
        _ => Ok(()),
    }
}
