//! `boxgrasp man`: the man page (roff, clap_mangen) of boxgrasp or of one subcommand on stdout,
//! or every page into a folder.

use std::path::PathBuf;

/// Options of `boxgrasp man`.
#[derive(clap::Args)]
pub struct Args {
    /// The subcommand whose page to print (default: boxgrasp's own, which lists them all).
    pub subcommand: Option<String>,
    /// Write every page (boxgrasp.1, boxgrasp-plan.1, ...) into this folder instead.
    #[arg(long, value_name = "DIR", conflicts_with = "subcommand")]
    pub out: Option<PathBuf>,
}

/// The roff page of `command`.
fn page(command: clap::Command) -> anyhow::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    clap_mangen::Man::new(command).render(&mut bytes)?;
    Ok(bytes)
}

/// Print or write the pages of `command` (the whole command line).
pub fn run(args: Args, command: clap::Command) -> anyhow::Result<()> {
    let command = command.name("boxgrasp");
    // Subcommand pages are named boxgrasp-NAME and show `boxgrasp NAME` in their synopsis.
    // (clap takes a page name as a `&'static str`: the few are leaked, once per run.)
    let sub_page = |sub: &clap::Command| {
        let name: &'static str = Box::leak(format!("boxgrasp-{}", sub.get_name()).into_boxed_str());
        sub.clone()
            .name(name)
            .bin_name(format!("boxgrasp {}", sub.get_name()))
            .version(env!("CARGO_PKG_VERSION"))
    };
    if let Some(dir) = &args.out {
        if !dir.is_dir() {
            anyhow::bail!(
                "{}: no such folder: give an existing folder for the pages",
                dir.display()
            );
        }
        let mut pages = vec![("boxgrasp".to_string(), page(command.clone())?)];
        for sub in command.get_subcommands().filter(|s| s.get_name() != "help") {
            pages.push((format!("boxgrasp-{}", sub.get_name()), page(sub_page(sub))?));
        }
        for (name, bytes) in &pages {
            let path = dir.join(format!("{name}.1"));
            boxgrasp::output::write_atomic(&path, bytes)?;
            super::report::wrote(&path)?;
        }
        return Ok(());
    }
    let bytes = match &args.subcommand {
        None => page(command)?,
        Some(name) => {
            let Some(sub) = command.find_subcommand(name) else {
                let names: Vec<&str> = command
                    .get_subcommands()
                    .map(|s| s.get_name())
                    .filter(|n| *n != "help")
                    .collect();
                anyhow::bail!("no subcommand `{name}`: give one of {}", names.join(", "));
            };
            page(sub_page(sub))?
        }
    };
    super::report::data_on_stdout();
    super::emit(&mut std::io::stdout(), &String::from_utf8(bytes)?)
}
