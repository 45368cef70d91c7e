//! `boxgrasp completions SHELL`: the shell's completion script on stdout (clap_complete).

/// Options of `boxgrasp completions`.
#[derive(clap::Args)]
pub struct Args {
    /// The shell to complete in.
    #[arg(value_enum)]
    pub shell: ShellArg,
}

/// The shells.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum ShellArg {
    Bash,
    Zsh,
    Fish,
}

/// Write the script of `args.shell` for `command` (the whole command line) to stdout.
pub fn run(args: Args, mut command: clap::Command) -> anyhow::Result<()> {
    let shell = match args.shell {
        ShellArg::Bash => clap_complete::Shell::Bash,
        ShellArg::Zsh => clap_complete::Shell::Zsh,
        ShellArg::Fish => clap_complete::Shell::Fish,
    };
    let mut script = Vec::new();
    clap_complete::generate(shell, &mut command, "boxgrasp", &mut script);
    super::report::data_on_stdout();
    super::emit(&mut std::io::stdout(), &String::from_utf8(script)?)
}
