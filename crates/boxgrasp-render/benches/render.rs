//! Rendering a 100,000-point object (issue 6: under a second): the three-view PNG figure, the
//! SVG figure and the GLB scene, all into memory.

#[path = "../tests/common/mod.rs"]
mod common;

use boxgrasp_render::{ImageFormat, View, render_figure, scene_glb_bytes};
use criterion::{Criterion, criterion_group, criterion_main};

fn bench(c: &mut Criterion) {
    let mut scene = common::mug_scene(100_000, 200);
    scene.apply_outcomes(&(0..200).map(|i| (i, i % 3 != 0)).collect()).unwrap();
    // Checked once before timing: a PNG, an SVG and a GLB of the whole scene.
    let png = render_figure(&scene, &View::STANDARD, ImageFormat::Png).unwrap();
    assert!(png.starts_with(b"\x89PNG"), "not a PNG");
    let svg = render_figure(&scene, &View::STANDARD, ImageFormat::Svg).unwrap();
    assert!(String::from_utf8_lossy(&svg).contains("<svg"), "not an SVG");
    let glb = scene_glb_bytes(&scene).unwrap();
    assert!(glb.starts_with(b"glTF") && glb.len() > 100_000 * 12, "not the GLB of the points");
    let mut group = c.benchmark_group("render_100k_points_200_poses");
    group.sample_size(10);
    group.bench_function("figure_png_3_views", |b| {
        b.iter(|| render_figure(&scene, &View::STANDARD, ImageFormat::Png).unwrap())
    });
    group.bench_function("figure_svg_3_views", |b| {
        b.iter(|| render_figure(&scene, &View::STANDARD, ImageFormat::Svg).unwrap())
    });
    group.bench_function("scene_glb", |b| b.iter(|| scene_glb_bytes(&scene).unwrap()));
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
