//! Seeded fuzzing, on stable Rust, of the three text files a user hands `boxgrasp` besides the
//! object (issue 15 part 4): the hand TOML, the grasps file of `plan` and the results file of
//! `simulate`. The corpus is what the project itself writes (`shared/data/formats` holds only
//! object files): the shipped hand files, a grasps file from `boxgrasp plan` and a results file
//! from `boxgrasp simulate` (both made here, on the built-in mug), and the plain results list.
//! Each case mutates one of them (bytes changed, inserted, deleted, repeated, swapped; numbers
//! made huge, negative, NaN or out of range; brackets and quotes dropped in):
//! - the hand TOML through `parse_hand_toml` and the simulator's `[simulation]` check, in
//!   process: an error, or a hand whose boxes and poses are finite and positive;
//! - the grasps file through its serde type, the scene built from it and its GLB, in process,
//!   and one case in 8 through `boxgrasp render --grasps` as a process;
//! - the results file through `boxgrasp render --grasps --results` as a process (its reader is
//!   the CLI's).
//!
//! A process must exit 0 or 1 (a panic exits 101) within 60 s. The default run takes seconds;
//! the long runs, one per file kind:
//! `FUZZ_SECONDS=600 cargo test -p boxgrasp-cli --release --test all -- fuzz_files:: --ignored --nocapture --test-threads 1`.
//! `FUZZ_SEED=i` runs case `i` alone.

use crate::fuzz_budget;
use crate::scratch::scratch_dir;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use boxgrasp::hand::{load_hand, parse_hand_toml, preset_toml};
use boxgrasp::input::{LoadOptions, Object, load};
use boxgrasp::output::PlanFile;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn boxgrasp(args: &[&std::ffi::OsStr]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_boxgrasp")).args(args).output().expect("boxgrasp runs")
}

/// A folder of its own for this test binary.
fn work_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| scratch_dir("fuzz-files"))
}

/// The corpus: (name, text), made once.
struct Corpus {
    hands: Vec<(String, String)>,
    grasps: String,
    results: Vec<String>,
}

fn corpus() -> &'static Corpus {
    static CORPUS: OnceLock<Corpus> = OnceLock::new();
    CORPUS.get_or_init(|| {
        let hands_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../boxgrasp/hands");
        let mut hands: Vec<(String, String)> = std::fs::read_dir(&hands_dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .map(|p| (p.display().to_string(), std::fs::read_to_string(&p).unwrap()))
            .collect();
        hands.sort();
        assert!(hands.len() >= 3, "the shipped hand files");
        let dir = work_dir();
        let (grasps, results) = (dir.join("seed-grasps.json"), dir.join("seed-results.json"));
        let out = boxgrasp(&[
            "plan".as_ref(),
            "builtin:mug".as_ref(),
            "--boxes".as_ref(),
            "2".as_ref(),
            "--per-box".as_ref(),
            "2".as_ref(),
            "--out".as_ref(),
            grasps.as_os_str(),
        ]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        // One trial is enough for the file's shape (each costs about a second).
        let mut plan: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&grasps).unwrap()).unwrap();
        plan["grasps"].as_array_mut().unwrap().truncate(1);
        let one = dir.join("seed-one-grasp.json");
        std::fs::write(&one, serde_json::to_string_pretty(&plan).unwrap()).unwrap();
        let out = boxgrasp(&[
            "simulate".as_ref(),
            "builtin:mug".as_ref(),
            "--grasps".as_ref(),
            one.as_os_str(),
            "--criterion".as_ref(),
            "all".as_ref(),
            "--out".as_ref(),
            results.as_os_str(),
        ]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        Corpus {
            hands,
            grasps: std::fs::read_to_string(&grasps).unwrap(),
            results: vec![
                std::fs::read_to_string(&results).unwrap(),
                r#"[{"grasp_id": 0, "success": true}, {"grasp_id": 1, "success": false}]"#.into(),
            ],
        }
    })
}

/// One random mutation of a text file (as bytes: the result need not be UTF-8).
fn mutate(rng: &mut ChaCha8Rng, bytes: &mut Vec<u8>) {
    let n = bytes.len().max(1);
    let at = rng.random_range(0..n).min(bytes.len());
    match rng.random_range(0..8) {
        0 if !bytes.is_empty() => {
            let last = bytes.len() - 1;
            bytes[at.min(last)] = rng.random();
        }
        1 => {
            let chunk: Vec<u8> = (0..rng.random_range(1..9)).map(|_| rng.random()).collect();
            bytes.splice(at..at, chunk);
        }
        2 => {
            let end = (at + rng.random_range(1..64)).min(bytes.len());
            bytes.drain(at..end);
        }
        3 => {
            let end = (at + rng.random_range(1..512)).min(bytes.len());
            let chunk = bytes[at..end].to_vec();
            bytes.splice(at..at, chunk);
        }
        4 | 5 => {
            // A number or a value replaced where a number starts (most fields are numbers).
            let starts: Vec<usize> = (0..bytes.len())
                .filter(|&i| {
                    (bytes[i].is_ascii_digit() || bytes[i] == b'-')
                        && (i == 0 || !bytes[i - 1].is_ascii_alphanumeric() && bytes[i - 1] != b'.')
                })
                .collect();
            if starts.is_empty() {
                return;
            }
            let from = starts[rng.random_range(0..starts.len())];
            let to = (from..bytes.len())
                .find(|&i| !(bytes[i].is_ascii_alphanumeric() || b"+-.".contains(&bytes[i])))
                .unwrap_or(bytes.len());
            let tokens: [&[u8]; 16] = [
                b"0",
                b"-1",
                b"-0",
                b"1e308",
                b"-1e308",
                b"1e-320",
                b"1e999",
                b"nan",
                b"inf",
                b"-inf",
                b"NaN",
                b"4294967296",
                b"18446744073709551616",
                b"99999999999999999999",
                b"null",
                b"\"x\"",
            ];
            let token = tokens[rng.random_range(0..tokens.len())];
            bytes.splice(from..to, token.iter().copied());
        }
        6 => {
            let token: &[u8] =
                [&b"{"[..], b"}", b"[", b"]", b"\"", b",", b"=", b"\n[[boxes]]\n", b":"]
                    [rng.random_range(0..9)];
            bytes.splice(at..at, token.iter().copied());
        }
        _ => bytes.truncate(at),
    }
}

fn mutated(rng: &mut ChaCha8Rng, seed_file: &str) -> Vec<u8> {
    let mut bytes = seed_file.as_bytes().to_vec();
    for _ in 0..rng.random_range(1..5) {
        mutate(rng, &mut bytes);
    }
    bytes
}

/// Keep the input of a failing case where it can be found, and say where.
fn keep(name: &str, seed: u64, bytes: &[u8]) -> String {
    let path = std::env::temp_dir().join(format!("boxgrasp-fuzz-crash-{name}-{seed}"));
    std::fs::write(&path, bytes).unwrap();
    path.display().to_string()
}

fn hand_case(seed: u64) {
    let corpus = corpus();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (origin, text) = &corpus.hands[rng.random_range(0..corpus.hands.len())];
    let bytes = mutated(&mut rng, text);
    let Ok(text) = String::from_utf8(bytes.clone()) else { return };
    let checked = std::panic::catch_unwind(|| {
        let Ok(hand) = parse_hand_toml(&text, origin) else { return };
        assert!(!hand.boxes.is_empty());
        assert!(hand.standoff_m.is_finite() && hand.standoff_m >= 0.0);
        for b in &hand.boxes {
            assert!(b.half_extents.is_finite() && b.half_extents.min_element() > 0.0, "{b:?}");
            assert!(
                b.hand_from_box.rotation.is_finite() && b.hand_from_box.translation.is_finite()
            );
            assert!((b.hand_from_box.rotation.length() - 1.0).abs() < 1e-6, "{b:?}");
        }
        // The simulator's half of the file: an error or a checked table.
        let _ = boxgrasp_sim::SimulationConfig::of_hand(&hand);
    });
    if checked.is_err() {
        panic!("hand TOML case {seed}: the input is in {}", keep("hand", seed, &bytes));
    }
}

fn mug() -> &'static Object {
    static MUG: OnceLock<Object> = OnceLock::new();
    MUG.get_or_init(|| load("builtin:mug", &LoadOptions::default()).unwrap().object)
}

/// Run `render` on the mug with these files; it must exit 0 or 1.
fn render(name: &str, seed: u64, grasps: &Path, results: Option<&Path>, input: &[u8]) {
    let out_file = work_dir().join(format!("{name}-out.svg"));
    let mut args: Vec<&std::ffi::OsStr> =
        vec!["render".as_ref(), "builtin:mug".as_ref(), "--grasps".as_ref(), grasps.as_os_str()];
    if let Some(results) = results {
        args.extend(["--results".as_ref(), results.as_os_str()]);
    }
    args.extend(["-o".as_ref(), out_file.as_os_str()]);
    let out = boxgrasp(&args);
    let code = out.status.code();
    if !matches!(code, Some(0 | 1)) || String::from_utf8_lossy(&out.stderr).contains("panicked") {
        panic!(
            "{name} case {seed}: render exited {code:?}: {}; the input is in {}",
            String::from_utf8_lossy(&out.stderr),
            keep(name, seed, input)
        );
    }
}

fn grasps_case(seed: u64) {
    let corpus = corpus();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let bytes = mutated(&mut rng, &corpus.grasps);
    let checked = std::panic::catch_unwind(|| {
        let Ok(plan) = serde_json::from_slice::<PlanFile>(&bytes) else { return };
        // The hand as `simulate` and `render` take it: a preset name, never a path.
        if preset_toml(&plan.hand.name).is_none() {
            return;
        }
        let hand = load_hand(&plan.hand.name).unwrap();
        if let Ok(scene) = boxgrasp_render::Scene::from_plan_file(mug(), &plan, &hand) {
            let _ = boxgrasp_render::scene_glb_bytes(&scene);
        }
    });
    if checked.is_err() {
        panic!("grasps case {seed}: the input is in {}", keep("grasps", seed, &bytes));
    }
    if seed.is_multiple_of(8) {
        let path = work_dir().join("grasps.json");
        std::fs::write(&path, &bytes).unwrap();
        render("grasps", seed, &path, None, &bytes);
    }
}

fn results_case(seed: u64) {
    let corpus = corpus();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let seed_file = &corpus.results[usize::from(rng.random_range(0..4) == 0)];
    let bytes = mutated(&mut rng, seed_file);
    let (grasps, results) =
        (work_dir().join("results-grasps.json"), work_dir().join("results.json"));
    if !grasps.exists() {
        std::fs::write(&grasps, &corpus.grasps).unwrap();
    }
    std::fs::write(&results, &bytes).unwrap();
    render("results", seed, &grasps, Some(&results), &bytes);
}

#[test]
fn the_unmutated_corpus_reads() {
    let corpus = corpus();
    for (origin, text) in &corpus.hands {
        parse_hand_toml(text, origin).unwrap();
    }
    let plan: PlanFile = serde_json::from_str(&corpus.grasps).unwrap();
    let hand = load_hand(&plan.hand.name).unwrap();
    boxgrasp_render::Scene::from_plan_file(mug(), &plan, &hand).unwrap();
    let (grasps, results) = (work_dir().join("ok-grasps.json"), work_dir().join("ok-results.json"));
    std::fs::write(&grasps, &corpus.grasps).unwrap();
    for text in &corpus.results {
        std::fs::write(&results, text).unwrap();
        let out_file = work_dir().join("ok.svg");
        let out = boxgrasp(&[
            "render".as_ref(),
            "builtin:mug".as_ref(),
            "--grasps".as_ref(),
            grasps.as_os_str(),
            "--results".as_ref(),
            results.as_os_str(),
            "-o".as_ref(),
            out_file.as_os_str(),
        ]);
        assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    }
}

#[test]
fn mutated_hand_files_give_an_error_or_a_valid_hand() {
    fuzz_budget::run_cases("hand TOML", 3000, false, hand_case);
}

#[test]
fn mutated_grasps_files_give_an_error_or_a_valid_scene() {
    fuzz_budget::run_cases("grasps JSON", 400, false, grasps_case);
}

#[test]
fn mutated_results_files_give_an_error_or_a_figure() {
    fuzz_budget::run_cases("results JSON", 40, false, results_case);
}

#[test]
#[ignore]
fn hand_files_long_run() {
    fuzz_budget::run_cases("hand TOML", 0, true, hand_case);
}

#[test]
#[ignore]
fn grasps_files_long_run() {
    fuzz_budget::run_cases("grasps JSON", 0, true, grasps_case);
}

#[test]
#[ignore]
fn results_files_long_run() {
    fuzz_budget::run_cases("results JSON", 0, true, results_case);
}
