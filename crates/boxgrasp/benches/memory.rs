//! Not a criterion benchmark: the peak heap a decomposition adds, against the size of its input
//! points, on the PaCMan kettle (8041 vertices, 100k and 1M surface samples), by a counting
//! allocator. Run: `cargo bench -p boxgrasp --bench memory`.

#[path = "../tests/support/counting_allocator.rs"]
mod counting_allocator;
#[path = "../tests/support/pacman.rs"]
mod pacman;

use boxgrasp::decomposition::{DecomposeParams, decompose};
use counting_allocator::peak_extra_heap;

fn main() {
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    let Some((_, path)) = pacman::laser_objects().into_iter().find(|(n, _)| n == "kettle") else {
        return;
    };
    let mesh = pacman::read_scan(&path);
    println!("| points | settings | peak extra heap | x the input points (best / worst of 5) |");
    println!("|---|---|---|---|");
    for n in [8041, 100_000, 1_000_000] {
        let points =
            if n == 8041 { mesh.vertices.clone() } else { pacman::surface_sample(&mesh, n, 1) };
        let input = std::mem::size_of_val(points.as_slice()) as f64;
        for (label, params) in
            [("min-volume", DecomposeParams::default()), ("paper", DecomposeParams::paper())]
        {
            let peaks: Vec<f64> = (0..5)
                .map(|_| peak_extra_heap(|| decompose(&points, &params).unwrap()).0 as f64)
                .collect();
            let (low, high) =
                peaks.iter().fold((f64::MAX, 0.0f64), |(l, h), &p| (l.min(p), h.max(p)));
            println!(
                "| {n} | {label} | {:.1}-{:.1} MB | {:.2} / {:.2} |",
                low / 1e6,
                high / 1e6,
                low / input,
                high / input
            );
        }
    }
}
