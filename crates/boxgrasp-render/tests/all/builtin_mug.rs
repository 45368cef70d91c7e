//! Every output of the real pipeline on the built-in mug: decomposition and plan (with the
//! `softhand-paper` preset) drawn as PNG, SVG and GLB, and a plan round-tripped through its file.

use crate::common;

use boxgrasp::hand::load_hand;
use boxgrasp::input::{LoadOptions, load};
use boxgrasp::output::PlanFile;
use boxgrasp::planning::{PlanParams, plan};
use boxgrasp_render::{ImageFormat, Scene, View, render_figure, scene_glb_bytes};
use common::{count_pixels, decode_png};

#[test]
fn the_builtin_mug_plan_as_figures_and_scene() {
    let object = load("builtin:mug", &LoadOptions::default()).expect("builtin:mug").object;
    let hand = load_hand("softhand-paper").unwrap();
    let params = PlanParams::default();
    let planned = plan(&object, &hand, &params).expect("the mug can be planned");
    assert!(!planned.grasps.is_empty(), "no grasps on the mug");
    let scene = Scene::from_plan(&object, &planned, &hand);
    assert_eq!(scene.poses.len(), planned.grasps.len());
    assert!(scene.boxes.iter().any(|b| b.selected));

    // Drawing from the plan file gives the same scene.
    let file = PlanFile::of(&object, &hand, &params, &planned);
    let from_file = Scene::from_plan_file(&object, &file, &hand).unwrap();
    assert_eq!(from_file.boxes.len(), scene.boxes.len());
    assert_eq!(
        from_file.boxes.iter().map(|b| b.selected).collect::<Vec<_>>(),
        scene.boxes.iter().map(|b| b.selected).collect::<Vec<_>>()
    );

    let png = render_figure(&scene, &View::STANDARD, ImageFormat::Png).unwrap();
    let (width, height, rgb) = decode_png(&png);
    assert_eq!(width, 1620);
    assert!(height > 576);
    // Every box colour of the palette used by the mug's boxes is drawn.
    for b in scene.boxes.iter().filter(|b| b.id < 4) {
        let color = [(31, 119, 180), (255, 127, 14), (23, 190, 207), (140, 86, 75)][b.id % 4];
        assert!(count_pixels(&rgb, |r, g, bl| (r, g, bl) == color) > 50, "box {} not drawn", b.id);
    }
    let svg = render_figure(&scene, &[View::Iso], ImageFormat::Svg).unwrap();
    assert!(roxmltree::Document::parse(std::str::from_utf8(&svg).unwrap()).is_ok());
    let glb = scene_glb_bytes(&scene).unwrap();
    assert_eq!(&glb[0..4], b"glTF");
    assert_eq!(u32::from_le_bytes(glb[8..12].try_into().unwrap()) as usize, glb.len());
}
