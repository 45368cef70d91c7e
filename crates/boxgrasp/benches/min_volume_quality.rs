//! Not a criterion benchmark: the tightness and time of the `min-volume` root box of 100,000
//! surface points of every PaCMan laser scan, against the exhaustive search of
//! `tests/support/exhaustive.rs` (its own 2D hull and rectangles, parry's 3D hull: none of the
//! code under test). Run: `cargo bench -p boxgrasp --bench min_volume_quality`.

#[path = "../tests/support/exhaustive.rs"]
mod exhaustive;
#[path = "../tests/support/pacman.rs"]
mod pacman;

use std::time::Instant;

use boxgrasp::geometry::{MinVolumeSearch, OrientedBox, min_volume_box_with, pca_box};

fn main() {
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    let samples: usize =
        std::env::var("EXHAUSTIVE_SAMPLES").ok().and_then(|s| s.parse().ok()).unwrap_or(4000);
    // MV_GRID, MV_BINS, MV_REFINED override the search settings, to explore the trade-off.
    let setting = |name: &str, default: usize| -> usize {
        std::env::var(name).ok().and_then(|s| s.parse().ok()).unwrap_or(default)
    };
    let defaults = MinVolumeSearch::default();
    let search = MinVolumeSearch {
        grid_columns: setting("MV_GRID", defaults.grid_columns),
        coarse_grid_columns: setting("MV_COARSE_GRID", defaults.coarse_grid_columns),
        direction_bins: setting("MV_BINS", defaults.direction_bins),
        refined_bins: setting("MV_REFINED", defaults.refined_bins),
        polish_starts: setting("MV_POLISH_STARTS", defaults.polish_starts),
        ..defaults
    };
    println!("settings: {search:?}");
    println!(
        "| object | fast (ms) | fast (cm^3) | exhaustive (cm^3) | fast / exhaustive | pca / exhaustive | aabb / exhaustive |"
    );
    println!("|---|---|---|---|---|---|---|");
    let mut worst: f64 = 0.0;
    let mut total_ms = 0.0;
    for (name, path) in pacman::laser_objects() {
        let mesh = pacman::read_scan(&path);
        let points = pacman::surface_sample(&mesh, 100_000, 1);
        let mut fast_ms = f64::INFINITY;
        let mut fast = None;
        for _ in 0..5 {
            let t = Instant::now();
            fast = min_volume_box_with(&points, &search);
            fast_ms = fast_ms.min(t.elapsed().as_secs_f64() * 1e3);
        }
        let fast = fast.unwrap().volume();
        // EXHAUSTIVE_CACHE=FILE keeps the slow reference volumes between runs.
        let cache = std::env::var("EXHAUSTIVE_CACHE").ok();
        let cached =
            cache.as_ref().and_then(|f| std::fs::read_to_string(f).ok()).and_then(|text| {
                text.lines().find_map(|l| {
                    l.strip_prefix(&format!("{name} ")).and_then(|v| v.parse::<f64>().ok())
                })
            });
        let reference = cached.unwrap_or_else(|| {
            let v = exhaustive::exhaustive_min_volume(&points, samples);
            if let Some(f) = &cache {
                let mut text = std::fs::read_to_string(f).unwrap_or_default();
                text += &format!("{name} {v}\n");
                std::fs::write(f, text).unwrap();
            }
            v
        });
        let pca = pca_box(&points).unwrap().volume();
        let aabb = OrientedBox::axis_aligned(&points).unwrap().volume();
        // Against the reference alone: below 1 means the reference missed a smaller box.
        worst = worst.max(fast / reference);
        total_ms += fast_ms;
        println!(
            "| {name} | {fast_ms:.1} | {:.3} | {:.3} | {:.4} | {:.3} | {:.3} |",
            fast * 1e6,
            reference * 1e6,
            fast / reference,
            pca / reference,
            aabb / reference
        );
    }
    println!("worst fast / exhaustive: {worst:.4}, total fast time {total_ms:.0} ms");
}
