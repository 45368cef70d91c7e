//! Test scenes made in code: a mug-like cloud (open cylinder and a handle), two boxes, the
//! paper's SoftHand boxes, and poses above the mug.

#![allow(dead_code)] // each test binary uses a part

use boxgrasp::geometry::OrientedBox;
use boxgrasp::hand::HandModel;
use boxgrasp::math::{Mat3, Pose, Quat, Vec3};
use boxgrasp_render::{Scene, SceneBox, ScenePose};

/// A mug: radius 40 mm, height 100 mm, base at z = 0, handle on +x; `n` points in all.
pub fn mug_points(n: usize) -> (Vec<Vec3>, Vec<Vec3>) {
    let body_n = n * 4 / 5;
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let body = (0..body_n)
        .map(|i| {
            let a = i as f64 * golden;
            let z = 0.1 * (i as f64 + 0.5) / body_n as f64;
            Vec3::new(0.04 * a.cos(), 0.04 * a.sin(), z)
        })
        .collect();
    let handle = (0..n - body_n)
        .map(|i| {
            let t = (i as f64 + 0.5) / (n - body_n) as f64;
            let a = -std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * t;
            let s = i as f64 * golden;
            let r = 0.03 + 0.006 * s.cos();
            Vec3::new(0.04 + r * a.cos(), 0.006 * s.sin(), 0.05 + r * a.sin())
        })
        .collect();
    (body, handle)
}

/// The `softhand-paper` preset (the paper's open-hand collision boxes).
pub fn softhand_paper() -> HandModel {
    boxgrasp::hand::load_hand("softhand-paper").expect("the softhand-paper preset")
}

/// The mug with its body box (0, selected) and handle box (1), and `poses` hand poses from
/// above the body (palm facing down, x_t spread along the hand's x).
pub fn mug_scene(n_points: usize, poses: usize) -> Scene {
    let (body, handle) = mug_points(n_points);
    let body_box = OrientedBox::axis_aligned(&body).unwrap();
    let handle_box = OrientedBox::axis_aligned(&handle).unwrap();
    let hand = softhand_paper();
    // Hand x along world x, z (towards the object) down, y = z x x.
    let rotation = Mat3::from_cols(Vec3::X, Vec3::new(0.0, -1.0, 0.0), Vec3::new(0.0, 0.0, -1.0));
    let poses = (0..poses)
        .map(|i| {
            let x_t = -0.02 + 0.04 * i as f64 / poses.max(2).saturating_sub(1) as f64;
            let alpha = (i as f64 * 0.37).sin() * 0.6;
            let aligned = Pose::from_axes(rotation, Vec3::new(0.0, 0.0, 0.105));
            ScenePose {
                id: i,
                box_id: Some(0),
                object_from_hand: aligned
                    * Pose::from_translation(Vec3::new(x_t, 0.0, 0.0))
                    * Pose::from_rotation(Quat::from_rotation_x(alpha)),
                outcome: None,
                hand_boxes: None,
            }
        })
        .collect();
    let mut points = body;
    points.extend(handle);
    Scene {
        points,
        boxes: vec![
            SceneBox { id: 0, oriented_box: body_box, selected: true },
            SceneBox { id: 1, oriented_box: handle_box, selected: false },
        ],
        hand_name: hand.name.clone(),
        hand_boxes: hand.boxes,
        poses,
        ..Scene::empty("test mug")
    }
}

/// Decode a PNG: (width, height, RGB bytes).
pub fn decode_png(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let mut decoder = png::Decoder::new(bytes);
    decoder.set_transformations(png::Transformations::EXPAND); // palette to RGB
    let mut reader = decoder.read_info().expect("a valid PNG header");
    let mut rgb = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut rgb).expect("valid PNG data");
    assert_eq!(info.color_type, png::ColorType::Rgb);
    rgb.truncate(info.buffer_size());
    (info.width, info.height, rgb)
}

/// Pixels satisfying `pred` on (r, g, b).
pub fn count_pixels(rgb: &[u8], pred: impl Fn(u8, u8, u8) -> bool) -> usize {
    rgb.chunks_exact(3).filter(|p| pred(p[0], p[1], p[2])).count()
}
