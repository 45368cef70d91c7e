//! The `boxgrasp` command: parses flags once, then calls the library.

mod commands;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

/// Grasp planning for soft hands by bounding-box object decomposition.
#[derive(Parser)]
#[command(name = "boxgrasp", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Print only warnings and errors (no summary, no `wrote PATH` lines, no progress bar).
    #[arg(long, short = 'q', global = true, conflicts_with = "verbose")]
    quiet: bool,
    /// Also print what was read and chosen (object, hand, frames) and the run's time, on stderr.
    #[arg(long, short = 'v', global = true)]
    verbose: bool,
    /// Print one JSON object on one line instead of the summary, for scripts: the command, its
    /// exit code (and error), the outputs written and the command's counts.
    #[arg(long, global = true)]
    json_summary: bool,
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
    /// Print the shell completion script of bash, zsh or fish.
    Completions(commands::completions::Args),
    /// Print the man page (roff) of boxgrasp or of a subcommand, or write them all.
    Man(commands::man::Args),
}

/// Heap blocks of 1 MB and more (clouds, the decomposition's copies of a node's points) are
/// taken from and given back to the system directly. glibc's own threshold rises with every such
/// block freed, up to 32 MB, and then keeps the freed clouds in its heap: a 1M-point `decompose`
/// peaked at 3.7x its points' bytes in RSS for 2.6x in live heap (BENCHMARKS.md).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn release_large_blocks_to_the_system() {
    // SAFETY: mallopt sets one allocator parameter; no other thread exists yet.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 1 << 20);
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn release_large_blocks_to_the_system() {}

fn main() -> std::process::ExitCode {
    release_large_blocks_to_the_system();
    let args: Vec<std::ffi::OsString> = std::env::args_os().collect();
    commands::help::warn_renamed_flags(&args);
    let matches = commands::help::decorate(Cli::command()).get_matches_from(&args);
    let name = matches.subcommand_name().unwrap_or_default().to_string();
    let cli = Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit());
    commands::report::configure(cli.quiet, cli.verbose, cli.json_summary);
    let start = std::time::Instant::now();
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
        Command::Completions(args) => {
            commands::completions::run(args, commands::help::decorate(Cli::command()))
        }
        Command::Man(args) => commands::man::run(args, commands::help::decorate(Cli::command())),
        Command::Batch(args) => commands::batch::run(args),
        Command::Merge(args) => commands::merge::run(args),
    };
    commands::report::detail(&format!("{name}: {:.2} s", start.elapsed().as_secs_f64()));
    // Output files reserved before the work and not written (a failed run).
    boxgrasp::output::discard_reserved();
    match result {
        Ok(()) => {
            commands::report::finish(&name, 0, None);
            std::process::ExitCode::SUCCESS
        }
        Err(error) => {
            let message = format!("{error:#}");
            eprintln!("error: {message}");
            let code = error.downcast_ref::<commands::Exit>().map_or(1, |exit| exit.code);
            commands::report::finish(&name, code, Some(&message));
            std::process::ExitCode::from(code)
        }
    }
}
