//! The Rust side of `python/benchmarks/plan_points.py`: `Object::from_points` plus `plan` on
//! the built-in mug sampled to N points (default 100 000), median of 7 runs.
//!
//! `cargo run --release -p boxgrasp --example plan_points [N]`

use boxgrasp::{LoadOptions, Object, PlanParams, Units, UpAxis, Vec3};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n = std::env::args().nth(1).map_or(Ok(100_000), |a| a.parse())?;
    let sampled = LoadOptions { sample_points: Some(n), ..LoadOptions::default() };
    let points: Vec<Vec3> = boxgrasp::load("builtin:mug", &sampled)?.object.points;
    let hand = boxgrasp::load_hand("softhand-paper")?;
    let options = LoadOptions {
        units: Some(Units::Metres),
        up: UpAxis::Given(Vec3::Z),
        ..LoadOptions::default()
    };
    let mut seconds = Vec::new();
    let mut grasps = 0;
    for _ in 0..7 {
        let start = std::time::Instant::now();
        let object = Object::from_points(points.iter().copied(), &options)?.object;
        grasps = boxgrasp::plan(&object, &hand, &PlanParams::default())?.grasps.len();
        seconds.push(start.elapsed().as_secs_f64());
    }
    seconds.sort_by(f64::total_cmp);
    println!(
        "rust: from_points + plan on {n} points: median {:.1} ms ({grasps} poses)",
        seconds[3] * 1e3
    );
    Ok(())
}
