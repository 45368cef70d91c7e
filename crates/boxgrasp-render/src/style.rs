//! Colours and line widths shared by every figure, chosen to stay apart: boxes never use the
//! green and red of trial outcomes, nor the purple of untried hand poses.

use plotters::style::{RGBAColor, RGBColor};

use crate::outcomes::Outcome;

/// Box colours by grasp order (repeating after eight).
const BOX_PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),  // blue
    RGBColor(255, 127, 14),  // orange
    RGBColor(23, 190, 207),  // cyan
    RGBColor(140, 86, 75),   // brown
    RGBColor(188, 189, 34),  // olive
    RGBColor(227, 119, 194), // pink
    RGBColor(57, 59, 121),   // navy
    RGBColor(231, 186, 82),  // gold
];

/// The colour of the box at position `order` in the grasp order.
pub fn box_color(order: usize) -> RGBColor {
    BOX_PALETTE[order % BOX_PALETTE.len()]
}

/// How many boxes get a colour of their own before the palette repeats.
pub const DISTINCT_BOX_COLORS: usize = BOX_PALETTE.len();

/// Hand poses without a trial outcome.
pub const HAND_UNTRIED: RGBColor = RGBColor(123, 63, 160);
pub const SUCCESS: RGBColor = RGBColor(44, 160, 44);
pub const FAILURE: RGBColor = RGBColor(214, 39, 40);
pub const INVALID: RGBColor = RGBColor(127, 127, 127);

/// The colour of a hand pose with this outcome.
pub fn outcome_color(outcome: Option<Outcome>) -> RGBColor {
    match outcome {
        None => HAND_UNTRIED,
        Some(Outcome::Success) => SUCCESS,
        Some(Outcome::Failure) => FAILURE,
        Some(Outcome::Invalid) => INVALID,
    }
}

/// Points far from the viewer (light) and near (dark): depth shading of the cloud.
pub const POINT_FAR: RGBColor = RGBColor(208, 212, 219);
pub const POINT_NEAR: RGBColor = RGBColor(64, 72, 86);

/// The points around the object (a sensor scene's support plane and other clusters): light
/// and flat, so that the object's shaded points stand out on them.
pub const CONTEXT_SUPPORT: RGBColor = RGBColor(226, 212, 180);
pub const CONTEXT_OTHER: RGBColor = RGBColor(184, 206, 228);

/// The colour of context group `index`: the first (the support) and the others.
pub fn context_color(index: usize) -> RGBColor {
    if index == 0 { CONTEXT_SUPPORT } else { CONTEXT_OTHER }
}

/// Linear blend from `far` (t = 0) to `near` (t = 1).
pub fn blend(far: RGBColor, near: RGBColor, t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let mix = |a: u8, b: u8| (f64::from(a) + (f64::from(b) - f64::from(a)) * t).round() as u8;
    RGBColor(mix(far.0, near.0), mix(far.1, near.1), mix(far.2, near.2))
}

/// Hand wireframes are drawn see-through so that crowded poses stay readable.
pub fn hand_line(color: RGBColor) -> RGBAColor {
    RGBAColor(color.0, color.1, color.2, 0.4)
}

pub const SELECTED_BOX_WIDTH_PX: u32 = 3;
pub const OTHER_BOX_WIDTH_PX: u32 = 1;
/// Grid lines of the axes.
pub const GRID: RGBColor = RGBColor(228, 228, 228);
