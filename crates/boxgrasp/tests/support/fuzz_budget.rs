// How long a seeded fuzz harness runs: a fixed count of cases in the default test run (seconds
// of CI), or `FUZZ_SECONDS` of wall time in the `--ignored` long run. Case `i` is made from seed
// `i` alone, so a failing case is named by its seed and made again by `FUZZ_SEED=i`. Included
// with `#[path]` by the fuzz tests of several crates (so plain comments, no inner attributes).

use std::time::{Duration, Instant};

/// Run `case(seed)` for seeds 0, 1, 2, ...: `FUZZ_SEED=i` runs that one case; under
/// `long = true` as many as fit in `FUZZ_SECONDS` (default 600), else `cases`. Returns how many
/// ran, and prints it with the wall time (shown by `--nocapture`).
#[allow(dead_code)]
pub fn run_cases(name: &str, cases: u64, long: bool, mut case: impl FnMut(u64)) -> u64 {
    if let Some(seed) = std::env::var("FUZZ_SEED").ok().and_then(|s| s.parse().ok()) {
        case(seed);
        return 1;
    }
    let seconds: u64 =
        std::env::var("FUZZ_SECONDS").ok().and_then(|s| s.parse().ok()).unwrap_or(600);
    let start = Instant::now();
    let mut seed = 0;
    while if long { start.elapsed() < Duration::from_secs(seconds) } else { seed < cases } {
        let ran = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| case(seed)));
        if ran.is_err() {
            panic!("{name}: case {seed} failed (run it alone with FUZZ_SEED={seed})");
        }
        seed += 1;
    }
    println!(
        "{name}: {seed} cases in {:.1} s, no crash (FUZZ_SEED=i runs case i alone)",
        start.elapsed().as_secs_f64()
    );
    seed
}
