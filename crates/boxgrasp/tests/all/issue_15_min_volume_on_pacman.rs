//! Issue 15's tightness goal on the PaCMan data: the min-volume root box within 0.1% of the
//! exhaustive search (`support/exhaustive.rs`: its own 2D hull and rectangles, parry's 3D hull,
//! none of the code under test) on every PaCMan laser scan (its vertices; in the default run
//! when the shared data is there) and on 100k and 1M surface samples of every scan's mesh (an
//! `--ignored` test, minutes:
//! `cargo test -p boxgrasp --release --test all -- issue_15_min_volume_on_pacman:: --ignored --nocapture`).
//! Each prints its worst ratio, which BENCHMARKS.md records.

use crate::support;

use boxgrasp::geometry::min_volume_box;
use boxgrasp::math::{Real, Vec3};
use rayon::prelude::*;
use support::exhaustive::exhaustive_min_volume;
use support::pacman;

/// The largest fast / exhaustive ratio the goal allows.
const GOAL: Real = 1.001;

/// (name, fast / exhaustive) for every cloud `clouds` makes of each scan, worst first printed.
fn ratios(
    label: &str,
    samples: usize,
    clouds: impl Fn(&pacman::Mesh) -> Vec<Vec3> + Sync,
) -> Vec<(String, Real)> {
    let objects = pacman::laser_objects();
    let mut ratios: Vec<(String, Real)> = objects
        .par_iter()
        .map(|(name, path)| {
            let points = clouds(&pacman::read_scan(path));
            let fast = min_volume_box(&points).unwrap().volume();
            let best = exhaustive_min_volume(&points, samples);
            (name.clone(), fast / best)
        })
        .collect();
    ratios.sort_by(|a, b| b.1.total_cmp(&a.1));
    if let Some((name, worst)) = ratios.first() {
        println!("{label}: {} scans, worst fast / exhaustive {worst:.5} ({name})", ratios.len());
        for (name, r) in &ratios {
            println!("  {name} {r:.5}");
        }
    }
    ratios
}

fn assert_goal(label: &str, ratios: &[(String, Real)]) {
    let over: Vec<String> = ratios
        .iter()
        .filter(|(_, r)| *r > GOAL)
        .map(|(name, r)| format!("{name} {r:.5}"))
        .collect();
    assert!(over.is_empty(), "{label}: above 0.1% of the exhaustive box: {}", over.join(", "));
}

#[test]
fn min_volume_is_within_a_thousandth_of_the_exhaustive_box_on_every_scan() {
    let ratios = ratios("scan vertices", 1000, |mesh| mesh.vertices.clone());
    if ratios.is_empty() {
        return; // no shared data: counted as skipped by the resolver
    }
    assert_eq!(ratios.len(), 29, "every PaCMan laser scan");
    assert_goal("scan vertices", &ratios);
}

#[test]
#[ignore]
fn min_volume_is_within_a_thousandth_of_the_exhaustive_box_on_100k_and_1m_samples() {
    // SAMPLES=1000000 runs one size alone.
    let sizes: Vec<usize> = match std::env::var("SAMPLES").ok().and_then(|s| s.parse().ok()) {
        Some(n) => vec![n],
        None => vec![100_000, 1_000_000],
    };
    let all: Vec<(String, Vec<(String, Real)>)> = sizes
        .iter()
        .map(|&n| {
            let label = format!("{n} samples");
            let ratios = ratios(&label, 2000, |mesh| pacman::surface_sample(mesh, n, 1));
            (label, ratios)
        })
        .collect();
    for (label, ratios) in &all {
        assert_eq!(ratios.len(), 29, "{label}: every PaCMan laser scan");
        assert_goal(label, ratios);
    }
}
