//! How much a run says (`--quiet`, `--verbose`) and its one JSON summary line for scripts
//! (`--json-summary`), set once by `main` and consulted by the commands.
//!
//! The human summary goes where the data does not (stdout when every output is a file, stderr
//! when data goes to stdout); `--json-summary` replaces it with one JSON object on one line, in
//! the same place, written as the run ends (also after an error, with its exit code and message).

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU8, Ordering};

const QUIET: u8 = 0;
const NORMAL: u8 = 1;
const VERBOSE: u8 = 2;

static LEVEL: AtomicU8 = AtomicU8::new(NORMAL);
static JSON_SUMMARY: AtomicBool = AtomicBool::new(false);
static DATA_ON_STDOUT: AtomicBool = AtomicBool::new(false);
static FIELDS: Mutex<Vec<(String, serde_json::Value)>> = Mutex::new(Vec::new());

/// Set how much the run says.
pub fn configure(quiet: bool, verbose: bool, json_summary: bool) {
    let level = if quiet {
        QUIET
    } else if verbose {
        VERBOSE
    } else {
        NORMAL
    };
    LEVEL.store(level, Ordering::Relaxed);
    JSON_SUMMARY.store(json_summary, Ordering::Relaxed);
}

/// Whether the human summary and `wrote PATH` lines are printed: not with `--quiet` or
/// `--json-summary`. Warnings and errors are printed always.
pub fn human() -> bool {
    LEVEL.load(Ordering::Relaxed) != QUIET && !JSON_SUMMARY.load(Ordering::Relaxed)
}

/// Whether progress bars may show (on a terminal): as [`human`].
pub fn progress() -> bool {
    human()
}

/// Whether `--verbose` was given.
pub fn verbose() -> bool {
    LEVEL.load(Ordering::Relaxed) == VERBOSE
}

/// Print `text` (its own lines) on stderr with `--verbose`.
pub fn detail(text: &str) {
    if verbose() {
        eprintln!("{text}");
    }
}

/// Print the human summary `text` on stdout, or on stderr when data went to stdout; nothing
/// with `--quiet` or `--json-summary`.
pub fn say(text: &str) -> anyhow::Result<()> {
    if !human() {
        return Ok(());
    }
    if DATA_ON_STDOUT.load(Ordering::Relaxed) {
        super::emit(&mut std::io::stderr(), text)
    } else {
        super::emit(&mut std::io::stdout(), text)
    }
}

/// Print the human summary `text` on stderr (for commands whose stdout carries data).
pub fn say_on_stderr(text: &str) -> anyhow::Result<()> {
    if human() { super::emit(&mut std::io::stderr(), text) } else { Ok(()) }
}

/// Tell the report that this run writes data on stdout: summaries then go to stderr.
pub fn data_on_stdout() {
    DATA_ON_STDOUT.store(true, Ordering::Relaxed);
}

/// Record `key: value` in the JSON summary (a later value of a key replaces the earlier).
pub fn set(key: &str, value: impl serde::Serialize) {
    let value = serde_json::to_value(value).unwrap_or(serde_json::Value::Null);
    let mut fields = FIELDS.lock().unwrap_or_else(|e| e.into_inner());
    match fields.iter_mut().find(|(k, _)| k == key) {
        Some(slot) => slot.1 = value,
        None => fields.push((key.to_string(), value)),
    }
}

/// Record a file written (`-`: stdout) in the summary's `outputs`, and say `wrote PATH` to a
/// person.
pub fn wrote(path: &std::path::Path) -> anyhow::Result<()> {
    let shown = path.display().to_string();
    {
        let mut fields = FIELDS.lock().unwrap_or_else(|e| e.into_inner());
        match fields.iter_mut().find(|(k, _)| k == "outputs") {
            Some((_, serde_json::Value::Array(list))) => list.push(shown.clone().into()),
            _ => fields.push(("outputs".into(), serde_json::json!([shown.clone()]))),
        }
    }
    if boxgrasp::output::is_stdout(path) { Ok(()) } else { say(&format!("wrote {shown}\n")) }
}

/// The JSON summary line of a run of `command` that ends with `exit_code` (and `error`, its
/// message, when it failed): `{"command": ..., "exit_code": ..., ...the recorded fields}`.
pub fn summary_line(command: &str, exit_code: u8, error: Option<&str>) -> String {
    let mut object = serde_json::Map::new();
    object.insert("command".into(), command.into());
    object.insert("exit_code".into(), exit_code.into());
    if let Some(e) = error {
        object.insert("error".into(), e.into());
    }
    let fields = FIELDS.lock().unwrap_or_else(|e| e.into_inner());
    for (k, v) in fields.iter() {
        object.insert(k.clone(), v.clone());
    }
    serde_json::Value::Object(object).to_string()
}

/// With `--json-summary`, print the summary line where the human summary would have gone.
pub fn finish(command: &str, exit_code: u8, error: Option<&str>) {
    if !JSON_SUMMARY.load(Ordering::Relaxed) {
        return;
    }
    let line = summary_line(command, exit_code, error) + "\n";
    let _ = if DATA_ON_STDOUT.load(Ordering::Relaxed) {
        super::emit(&mut std::io::stderr(), &line)
    } else {
        super::emit(&mut std::io::stdout(), &line)
    };
}
