//! The `boxgrasp` command: parses flags once, then calls the library.

mod commands;

use clap::{Parser, Subcommand};

/// Grasp planning for soft hands by bounding-box object decomposition.
#[derive(Parser)]
#[command(name = "boxgrasp", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print what was read from an object file: counts, bounds, units, up direction.
    Info(commands::info::Args),
    /// Decompose an object into minimum-volume boxes.
    Decompose(commands::decompose::Args),
    /// Plan collision-free hand poses on an object's boxes.
    Plan(commands::plan::Args),
    /// Simulate the hand closing at each planned pose.
    Simulate(commands::simulate::Args),
    /// Plan and simulate objects and print the paper's Table I.
    Evaluate(commands::evaluate::Args),
    /// Draw an object, its boxes and hand poses.
    Render(commands::render::Args),
    /// Grasps from a depth camera's cloud of objects on a table (support plane, clusters, seen space).
    Scene(commands::scene::Args),
    /// Plan and simulate every object of a manifest (or one shard of it), resumable.
    Batch(commands::batch::Args),
    /// Gather a batch folder into Table I, JSON Lines and NPZ.
    Merge(commands::merge::Args),
    /// Render a synthetic depth frame of an object on a table (an organised PCD), to try `scene` on.
    MakeScene(commands::make_scene::Args),
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    boxgrasp::output::remove_temporary_files_on_signal();
    let result = match cli.command {
        Command::Info(args) => commands::info::run(args),
        Command::Decompose(args) => commands::decompose::run(args),
        Command::Plan(args) => commands::plan::run(args),
        Command::Simulate(args) => commands::simulate::run(args),
        Command::Evaluate(args) => commands::evaluate::run(args),
        Command::Render(args) => commands::render::run(args),
        Command::Scene(args) => commands::scene::run(args),
        Command::MakeScene(args) => commands::make_scene::run(args),
        Command::Batch(args) => commands::batch::run(args),
        Command::Merge(args) => commands::merge::run(args),
    };
    // Output files reserved before the work and not written (a failed run).
    boxgrasp::output::discard_reserved();
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            match error.downcast_ref::<commands::Exit>() {
                Some(exit) => std::process::ExitCode::from(exit.code),
                None => std::process::ExitCode::FAILURE,
            }
        }
    }
}
