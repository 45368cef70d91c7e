//! Figures of a scene and the success map, checked as real PNG and SVG files: sizes, the
//! colours drawn, the elements present, and that bad output paths leave nothing behind.

use crate::common;
use crate::scratch::scratch_dir;

use boxgrasp_render::{
    Error, ImageFormat, Outcome, PoseOutcomes, SuccessSample, View, render_figure,
    render_success_map, write_figure, write_success_map,
};
use common::{count_pixels, decode_png, mug_scene};

/// RGB of the first box (blue) and the second (orange) of the palette.
const BOX_0: (u8, u8, u8) = (31, 119, 180);
const BOX_1: (u8, u8, u8) = (255, 127, 14);

fn is_greenish(r: u8, g: u8, b: u8) -> bool {
    g as i32 > r as i32 + 40 && g as i32 > b as i32 + 40
}

fn is_reddish(r: u8, g: u8, b: u8) -> bool {
    r as i32 > g as i32 + 60 && r as i32 > b as i32 + 60
}

#[test]
fn three_view_png_has_the_expected_size_and_the_box_colours() {
    let mut scene = mug_scene(5000, 9);
    let outcomes: PoseOutcomes = (0..9).map(|i| (i, i % 3 != 0)).collect();
    scene.apply_outcomes(&outcomes).unwrap();
    let png = render_figure(&scene, &View::STANDARD, ImageFormat::Png).unwrap();
    let (width, height, rgb) = decode_png(&png);
    assert_eq!(width, 3 * 540);
    assert!((536 + 40..536 + 40 + 120).contains(&height), "height {height}");
    let exact =
        |(r0, g0, b0): (u8, u8, u8)| count_pixels(&rgb, |r, g, b| (r, g, b) == (r0, g0, b0));
    assert!(exact(BOX_0) > 1000, "selected box pixels: {}", exact(BOX_0));
    assert!(exact(BOX_1) > 100, "second box pixels: {}", exact(BOX_1));
    assert!(count_pixels(&rgb, is_greenish) > 200, "no successful poses drawn");
    assert!(count_pixels(&rgb, is_reddish) > 100, "no failed poses drawn");
    // Depth-shaded points: dark grey-blue pixels.
    assert!(count_pixels(&rgb, |r, g, b| r < 120 && g < 120 && b < 140 && b > r) > 1000);
}

#[test]
fn poses_without_results_are_purple_not_green_or_red() {
    let scene = mug_scene(2000, 6);
    let png = render_figure(&scene, &[View::Front], ImageFormat::Png).unwrap();
    let (width, _, rgb) = decode_png(&png);
    assert_eq!(width, 820);
    assert_eq!(count_pixels(&rgb, is_greenish), 0);
    assert!(
        count_pixels(&rgb, |r, g, b| b as i32 > g as i32 + 40 && r as i32 > g as i32 + 20) > 100
    );
}

/// The bounds of the pixels of `color` in the image's rows above `max_row`.
fn color_bounds(rgb: &[u8], width: u32, max_row: u32, color: (u8, u8, u8)) -> (u32, u32, u32, u32) {
    let (mut x0, mut y0, mut x1, mut y1) = (u32::MAX, u32::MAX, 0, 0);
    for (i, p) in rgb.chunks_exact(3).enumerate() {
        let (x, y) = (i as u32 % width, i as u32 / width);
        if (p[0], p[1], p[2]) == color && y < max_row {
            (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
        }
    }
    (x0, y0, x1, y1)
}

#[test]
fn one_millimetre_is_as_long_across_as_up_and_the_object_is_centred() {
    // The front view of a 100 x 100 mm (x-z) square shell: its box must be drawn square,
    // in the middle of the plot.
    let mut scene = boxgrasp_render::Scene::empty("square");
    scene.points = (0..400)
        .flat_map(|i| {
            let t = i as f64 / 400.0 * 0.1 - 0.05;
            [[t, 0.0, -0.05], [t, 0.0, 0.05], [-0.05, 0.0, t], [0.05, 0.0, t]]
        })
        .map(boxgrasp::math::Vec3::from_array)
        .map(|p| p + boxgrasp::math::Vec3::new(3.0, -2.0, 1.0)) // far from the origin
        .collect();
    let oriented_box = boxgrasp::geometry::OrientedBox::axis_aligned(&scene.points).unwrap();
    scene.boxes = vec![boxgrasp_render::SceneBox { id: 0, oriented_box, selected: true }];
    let png = render_figure(&scene, &[View::Front], ImageFormat::Png).unwrap();
    let (width, _, rgb) = decode_png(&png);
    // Above the legend (title 40 px, panel 816 px), which has a swatch of the same colour.
    let (x0, y0, x1, y1) = color_bounds(&rgb, width, 40 + 816, BOX_0);
    let (w, h) = (f64::from(x1 - x0), f64::from(y1 - y0));
    assert!((w - h).abs() <= 2.0, "box drawn {w} x {h} px");
    // Centred in the plot area: 64 px of labels and 8 px margin on the left, 18 px on the right.
    let plot_middle = (8.0 + 64.0 + (820.0 - 18.0)) / 2.0;
    let box_middle = f64::from(x0 + x1) / 2.0;
    assert!(
        (box_middle - plot_middle).abs() < 4.0,
        "box centre at {box_middle}, plot centre {plot_middle}"
    );
}

#[test]
fn svg_figure_is_xml_with_points_lines_and_labels() {
    let mut scene = mug_scene(3000, 4);
    scene.apply_outcomes(&[(0, true), (1, false)].into_iter().collect()).unwrap();
    let svg = String::from_utf8(render_figure(&scene, &View::STANDARD, ImageFormat::Svg).unwrap())
        .unwrap();
    let document = roxmltree::Document::parse(&svg).expect("well-formed SVG");
    let root = document.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    assert_eq!(root.attribute("width"), Some("1620"));
    let count = |tag: &str| root.descendants().filter(|n| n.tag_name().name() == tag).count();
    assert!(count("circle") > 200, "point splats: {}", count("circle"));
    assert!(count("polyline") + count("line") > 3 * 12 * 2, "wireframes");
    let texts: Vec<String> = root
        .descendants()
        .filter(|n| n.tag_name().name() == "text")
        .filter_map(|n| n.text().map(|t| t.trim().to_string()))
        .collect();
    for expected in [
        "front view (x-z plane)",
        "side view (y-z plane)",
        "top view (x-y plane)",
        "x (mm)",
        "box 0 (selected)",
        "success (1)",
        "failure (1)",
        "not simulated (2)",
    ] {
        assert!(texts.iter().any(|t| t == expected), "no text {expected:?} in {texts:?}");
    }
    assert!(
        texts.iter().any(|t| t.ends_with(" mm") && t.as_bytes()[0].is_ascii_digit()),
        "no scale bar label"
    );
    let strokes: Vec<&str> = root.descendants().filter_map(|n| n.attribute("stroke")).collect();
    assert!(
        strokes.iter().any(|s| s.eq_ignore_ascii_case("#1F77B4")),
        "no line in the first box colour"
    );
}

#[test]
fn legend_labels_never_overlap_even_with_many_boxes() {
    let mut scene = mug_scene(1000, 0);
    let template = scene.boxes[1].clone();
    for id in 2..20 {
        scene.boxes.push(boxgrasp_render::SceneBox { id, ..template.clone() });
    }
    let svg =
        String::from_utf8(render_figure(&scene, &[View::Top], ImageFormat::Svg).unwrap()).unwrap();
    let document = roxmltree::Document::parse(&svg).unwrap();
    let mut legend: Vec<(f64, f64, String)> = document
        .descendants()
        .filter(|n| n.tag_name().name() == "text")
        .filter_map(|n| {
            let text = n.text()?.trim().to_string();
            let legend_text = text.starts_with("box ")
                || text.contains("more boxes")
                || text.starts_with("object points");
            if !legend_text {
                return None;
            }
            Some((n.attribute("x")?.parse().ok()?, n.attribute("y")?.parse().ok()?, text))
        })
        .collect();
    assert_eq!(legend.len(), 1 + 8 + 1, "{legend:?}");
    // Same row: each label starts after the previous one's estimated end (8 px per character
    // at 15 px is more than DejaVu Sans needs).
    legend.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.total_cmp(&b.0)));
    for pair in legend.windows(2) {
        if pair[0].1 == pair[1].1 {
            let end = pair[0].0 + 7.0 * pair[0].2.chars().count() as f64;
            assert!(pair[1].0 > end, "legend labels overlap: {pair:?}");
        }
        assert!(pair[0].0 < 820.0 && pair[1].0 < 820.0);
    }
}

#[test]
fn success_map_of_rounds_has_a_row_per_box_and_a_column_per_round() {
    // Box 1 has no poses in round 3: its panel says so instead of shifting the grid.
    let samples: Vec<SuccessSample> = (0..60)
        .map(|i| SuccessSample {
            box_id: i % 2,
            x_t_m: (i as f64 * 0.7).sin() * 0.03,
            alpha_t_rad: 0.1,
            success: i % 3 == 0,
            round: (i / 20).min(if i % 2 == 1 { 1 } else { 2 }),
        })
        .collect();
    let svg =
        String::from_utf8(render_success_map("mug", &samples, ImageFormat::Svg).unwrap()).unwrap();
    let document = roxmltree::Document::parse(&svg).unwrap();
    let texts: Vec<&str> = document.descendants().filter_map(|n| n.text()).map(str::trim).collect();
    for title in ["box 0, round 1: ", "box 0, round 3: ", "box 1, round 2: "] {
        assert!(texts.iter().any(|t| t.starts_with(title)), "{title} in {texts:?}");
    }
    assert!(texts.contains(&"box 1, round 3: no poses"), "{texts:?}");
    let (width, _, _) = decode_png(&render_success_map("mug", &samples, ImageFormat::Png).unwrap());
    assert_eq!(width, 3 * 500);
}

#[test]
fn success_map_png_and_svg() {
    let samples: Vec<SuccessSample> = (0..60)
        .map(|i| {
            (i % 3, (i as f64 * 0.7).sin() * 0.03, (i as f64 * 1.3).cos() * 0.6, i % 4 != 0).into()
        })
        .collect();
    let png = render_success_map("mug", &samples, ImageFormat::Png).unwrap();
    let (width, height, rgb) = decode_png(&png);
    assert_eq!(width, 3 * 500);
    assert!(height >= 40 + 420);
    assert!(count_pixels(&rgb, |r, g, b| (r, g, b) == (44, 160, 44)) > 300);
    assert!(count_pixels(&rgb, |r, g, b| (r, g, b) == (214, 39, 40)) > 100);
    let svg =
        String::from_utf8(render_success_map("mug", &samples, ImageFormat::Svg).unwrap()).unwrap();
    let document = roxmltree::Document::parse(&svg).unwrap();
    let texts: Vec<&str> = document.descendants().filter_map(|n| n.text()).map(str::trim).collect();
    assert!(texts.contains(&"x_t (mm)") && texts.contains(&"α_t (deg)"), "{texts:?}");
    let held = samples.iter().filter(|s| s.success).count();
    assert!(texts.iter().any(|t| t.starts_with(&format!("mug: {held} of 60"))), "{texts:?}");
    assert!(texts.iter().any(|t| t.starts_with("box 2: ")));
    // One circle per held pose plus the legend's.
    let circles = document.descendants().filter(|n| n.tag_name().name() == "circle").count();
    assert_eq!(circles, held + 1);
}

#[test]
fn success_map_refuses_no_samples_and_non_finite_values() {
    assert!(matches!(render_success_map("x", &[], ImageFormat::Png), Err(Error::Input { .. })));
    let bad =
        [SuccessSample { box_id: 0, x_t_m: f64::NAN, alpha_t_rad: 0.0, success: true, round: 0 }];
    assert!(matches!(render_success_map("x", &bad, ImageFormat::Svg), Err(Error::Input { .. })));
}

#[test]
fn files_are_written_whole_and_bad_paths_leave_nothing() {
    let dir = scratch_dir("render-test");
    let scene = mug_scene(1000, 2);
    let png = dir.join("figure.png");
    write_figure(&png, &scene, &[View::Iso]).unwrap();
    assert_eq!(decode_png(&std::fs::read(&png).unwrap()).0, 820);
    let jpg = dir.join("figure.jpg");
    let error = write_figure(&jpg, &scene, &View::STANDARD).unwrap_err();
    assert!(matches!(error, Error::UnknownFormat { .. }));
    assert!(error.to_string().contains(".png or .svg"), "{error}");
    assert!(!jpg.exists());
    let missing = dir.join("no-such-dir").join("figure.svg");
    let error = write_figure(&missing, &scene, &View::STANDARD).unwrap_err();
    assert!(matches!(error, Error::Output(_)), "{error:?}");
    let samples =
        [SuccessSample { box_id: 0, x_t_m: 0.0, alpha_t_rad: 0.0, success: true, round: 0 }];
    assert!(write_success_map(&dir.join("map.gif"), "x", &samples).is_err());
    assert!(write_success_map(&missing, "x", &samples).is_err());
    let leftovers: Vec<_> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(leftovers, vec![std::ffi::OsString::from("figure.png")], "{leftovers:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn results_for_poses_that_are_not_in_the_scene_are_refused() {
    let mut scene = mug_scene(500, 3);
    let outcomes: PoseOutcomes = [(0, true), (7, false)].into_iter().collect();
    let error = scene.apply_outcomes(&outcomes).unwrap_err();
    assert!(error.to_string().contains("ids 7"), "{error}");
    assert!(scene.poses.iter().all(|p| p.outcome.is_none()), "scene changed by a refused call");
    let mut outcomes = PoseOutcomes::new();
    outcomes.insert(2, Outcome::Invalid);
    scene.apply_outcomes(&outcomes).unwrap();
    assert_eq!(scene.poses[2].outcome, Some(Outcome::Invalid));
}

#[test]
fn an_empty_scene_or_no_view_is_a_clear_error() {
    let scene = boxgrasp_render::Scene::empty("nothing");
    assert!(matches!(
        render_figure(&scene, &View::STANDARD, ImageFormat::Png),
        Err(Error::Input { .. })
    ));
    let scene = mug_scene(100, 0);
    assert!(matches!(render_figure(&scene, &[], ImageFormat::Png), Err(Error::Input { .. })));
}

#[test]
fn the_iso_view_has_no_millimetre_axes_but_a_scale_bar() {
    // Issue 16: an oblique view's screen axes are no object axes.
    let scene = mug_scene(1000, 2);
    let svg =
        String::from_utf8(render_figure(&scene, &[View::Iso], ImageFormat::Svg).unwrap()).unwrap();
    let document = roxmltree::Document::parse(&svg).expect("well-formed SVG");
    let texts: Vec<String> = document
        .descendants()
        .filter(|n| n.tag_name().name() == "text")
        .filter_map(|n| n.text().map(|t| t.trim().to_string()))
        .collect();
    assert!(!texts.iter().any(|t| t.ends_with("(mm)")), "{texts:?}");
    assert!(texts.iter().any(|t| t == "iso view"), "{texts:?}");
    assert!(
        texts.iter().any(|t| t.ends_with(" mm") && t.as_bytes()[0].is_ascii_digit()),
        "no scale bar label in {texts:?}"
    );
}
