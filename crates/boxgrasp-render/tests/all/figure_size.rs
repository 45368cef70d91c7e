//! Issue 16: a figure's width, resolution and text size, and text that stays inside a narrow
//! figure.

use crate::common;

use boxgrasp_render::{Error, FigureOptions, ImageFormat, View, render_figure, render_figure_with};
use common::{decode_png, mug_scene};

/// The pHYs chunk's data (x and y pixels per unit, unit byte), if the PNG has one.
fn phys(png: &[u8]) -> Option<(u32, u32, u8)> {
    let at = png.windows(4).position(|w| w == b"pHYs")? + 4;
    let word = |i: usize| u32::from_be_bytes(png[at + i..at + i + 4].try_into().unwrap());
    Some((word(0), word(4), png[at + 8]))
}

#[test]
fn dpi_is_written_as_phys_and_scales_the_default_width() {
    let scene = mug_scene(1500, 3);
    let default = render_figure(&scene, &[View::Front], ImageFormat::Png).unwrap();
    assert_eq!(phys(&default), None, "the default figure says no resolution");
    let options = FigureOptions { dpi: Some(300.0), ..Default::default() };
    let png = render_figure_with(&scene, &[View::Front], ImageFormat::Png, &options).unwrap();
    // 300 / 0.0254 = 11811.02 pixels per metre; unit 1 = the metre.
    assert_eq!(phys(&png), Some((11811, 11811, 1)));
    let (width, height, _) = decode_png(&png);
    assert_eq!(width, 2563, "820 px at 96 dpi is 2562.5 px at 300 dpi");
    let (_, default_height, _) = decode_png(&default);
    let ratio = f64::from(height) / f64::from(default_height);
    assert!((ratio - 300.0 / 96.0).abs() < 0.05, "height {height} vs {default_height}");
}

#[test]
fn the_default_options_draw_the_default_figure_byte_for_byte() {
    let scene = mug_scene(1500, 3);
    for format in [ImageFormat::Png, ImageFormat::Svg] {
        let plain = render_figure(&scene, &View::STANDARD, format).unwrap();
        let options = FigureOptions::default();
        let with = render_figure_with(&scene, &View::STANDARD, format, &options).unwrap();
        assert!(plain == with, "{format:?}");
    }
}

#[test]
fn width_sets_the_image_width_and_too_narrow_is_refused() {
    let scene = mug_scene(1500, 3);
    for (views, width) in [(&View::STANDARD[..], 1000), (&[View::Top][..], 333)] {
        let options = FigureOptions { width_px: Some(width), ..Default::default() };
        let png = render_figure_with(&scene, views, ImageFormat::Png, &options).unwrap();
        assert_eq!(decode_png(&png).0, width);
    }
    let narrow = FigureOptions { width_px: Some(400), ..Default::default() };
    let e = render_figure_with(&scene, &View::STANDARD, ImageFormat::Png, &narrow).unwrap_err();
    assert!(matches!(e, Error::Input { .. }) && e.to_string().contains("at least"), "{e}");
    for bad in [
        FigureOptions { width_px: Some(0), ..Default::default() },
        FigureOptions { width_px: Some(20_001), ..Default::default() },
        FigureOptions { dpi: Some(f64::NAN), ..Default::default() },
        FigureOptions { font_scale: f64::INFINITY, ..Default::default() },
    ] {
        let e = render_figure_with(&scene, &[View::Top], ImageFormat::Png, &bad).unwrap_err();
        assert!(matches!(e, Error::Input { .. }), "{bad:?}: {e}");
    }
}

#[test]
fn svg_with_dpi_has_its_size_in_millimetres_and_its_view_box_in_pixels() {
    let scene = mug_scene(1000, 2);
    let options = FigureOptions { width_px: Some(1200), dpi: Some(254.0), ..Default::default() };
    let svg = render_figure_with(&scene, &[View::Side], ImageFormat::Svg, &options).unwrap();
    let svg = String::from_utf8(svg).unwrap();
    let document = roxmltree::Document::parse(&svg).unwrap();
    let root = document.root_element();
    // 1200 px at 254 dpi: 120 mm.
    assert_eq!(root.attribute("width"), Some("120.00mm"));
    assert!(root.attribute("viewBox").unwrap().starts_with("0 0 1200 "));
}

/// Whether every pixel of the image's `columns` leftmost and rightmost columns is white.
fn edges_are_white(png: &[u8], columns: u32) -> bool {
    let (width, _, rgb) = decode_png(png);
    let first = rgb.chunks_exact(3).enumerate().find(|(i, p)| {
        let x = *i as u32 % width;
        !(columns..width - columns).contains(&x) && *p != [255, 255, 255]
    });
    if let Some((i, p)) = first {
        eprintln!("not white at x {} y {}: {p:?}", i as u32 % width, i as u32 / width);
    }
    first.is_none()
}

#[test]
fn legend_and_title_stay_inside_a_narrow_or_large_text_figure() {
    let mut scene = mug_scene(1000, 4);
    let template = scene.boxes[1].clone();
    for id in 2..12 {
        scene.boxes.push(boxgrasp_render::SceneBox { id, ..template.clone() });
    }
    scene.title = "a long object name that is wider than a narrow figure.ply".into();
    let wide_default = render_figure(&scene, &[View::Top], ImageFormat::Png).unwrap();
    assert!(edges_are_white(&wide_default, 4));
    for options in [
        FigureOptions { width_px: Some(330), ..Default::default() },
        FigureOptions { width_px: Some(900), font_scale: 2.5, ..Default::default() },
        FigureOptions { width_px: Some(1100), dpi: Some(300.0), ..Default::default() },
    ] {
        let png = render_figure_with(&scene, &[View::Top], ImageFormat::Png, &options).unwrap();
        assert!(edges_are_white(&png, 4), "text runs past an edge with {options:?}");
        let (_, height, _) = decode_png(&png);
        let plain = FigureOptions { width_px: options.width_px, ..Default::default() };
        if options == plain {
            // The legend took more rows than at the default width.
            let (_, default_height, _) = decode_png(&wide_default);
            assert!(height > 330 + (default_height - 816), "{height}");
        }
    }
    // In the SVG too, every legend label starts inside the figure.
    let options = FigureOptions { width_px: Some(330), ..Default::default() };
    let svg = render_figure_with(&scene, &[View::Top], ImageFormat::Svg, &options).unwrap();
    let svg = String::from_utf8(svg).unwrap();
    let document = roxmltree::Document::parse(&svg).unwrap();
    let legend_x: Vec<f64> = document
        .descendants()
        .filter(|n| n.tag_name().name() == "text")
        .filter(|n| n.text().is_some_and(|t| t.trim().starts_with("box ")))
        .filter_map(|n| n.attribute("x")?.parse().ok())
        .collect();
    assert_eq!(legend_x.len(), 8);
    assert!(legend_x.iter().all(|x| (10.0..330.0 - 40.0).contains(x)), "{legend_x:?}");
}

fn success_samples() -> Vec<boxgrasp_render::SuccessSample> {
    (0..30)
        .map(|i| {
            let t = f64::from(i);
            ((i % 2) as usize, (t - 15.0) * 1e-3, (t * 0.7).sin() * 0.6, i % 3 != 0).into()
        })
        .collect()
}

#[test]
fn the_success_map_takes_width_dpi_and_font_scale_like_the_figures() {
    use boxgrasp_render::{render_success_map, render_success_map_with};
    let samples = success_samples();
    let default = render_success_map("mug", &samples, ImageFormat::Png).unwrap();
    let same = render_success_map_with("mug", &samples, ImageFormat::Png, &Default::default());
    assert!(same.unwrap() == default, "default options: the default map, byte for byte");
    assert_eq!(phys(&default), None);
    let (default_w, default_h, _) = decode_png(&default);
    assert_eq!(default_w, 1000, "two boxes, 500 px each");
    // 300 dpi: pHYs, and the default width and height grow by 300 / 96.
    let options = FigureOptions { dpi: Some(300.0), ..Default::default() };
    let png = render_success_map_with("mug", &samples, ImageFormat::Png, &options).unwrap();
    assert_eq!(phys(&png), Some((11811, 11811, 1)));
    let (w, h, _) = decode_png(&png);
    assert_eq!(w, 3125);
    assert!((f64::from(h) / f64::from(default_h) - 300.0 / 96.0).abs() < 0.05, "{h}");
    assert!(edges_are_white(&png, 4));
    // --width: exact, the panels keep their shape; large text stays inside.
    for options in [
        FigureOptions { width_px: Some(1600), ..Default::default() },
        FigureOptions { width_px: Some(700), font_scale: 2.0, ..Default::default() },
    ] {
        let png = render_success_map_with("mug", &samples, ImageFormat::Png, &options).unwrap();
        assert_eq!(decode_png(&png).0, options.width_px.unwrap());
        assert!(edges_are_white(&png, 4), "text runs past an edge with {options:?}");
    }
    let (_, h, _) = decode_png(
        &render_success_map_with(
            "mug",
            &samples,
            ImageFormat::Png,
            &FigureOptions { width_px: Some(2000), ..Default::default() },
        )
        .unwrap(),
    );
    assert!(h > default_h + 300, "twice as wide, taller panels: {h} vs {default_h}");
    // Every text of the SVG starts inside the map, at a large text scale too.
    let options = FigureOptions { width_px: Some(800), font_scale: 2.5, ..Default::default() };
    let svg = render_success_map_with("mug", &samples, ImageFormat::Svg, &options).unwrap();
    let svg = String::from_utf8(svg).unwrap();
    let document = roxmltree::Document::parse(&svg).unwrap();
    let xs: Vec<f64> = document
        .descendants()
        .filter(|n| n.tag_name().name() == "text")
        .filter_map(|n| n.attribute("x")?.parse().ok())
        .collect();
    assert!(xs.len() > 10 && xs.iter().all(|x| (0.0..800.0).contains(x)), "{xs:?}");
    // Too narrow to plot two panels side by side: a clear error naming the width needed.
    let narrow = FigureOptions { width_px: Some(300), ..Default::default() };
    let e = render_success_map_with("mug", &samples, ImageFormat::Png, &narrow).unwrap_err();
    assert!(e.to_string().contains("at least"), "{e}");
    let bad = FigureOptions { dpi: Some(0.0), ..Default::default() };
    assert!(render_success_map_with("mug", &samples, ImageFormat::Png, &bad).is_err());
}
