//! Hand models: the hand frame, the open-hand collision boxes, the standoff, and the simulator's
//! section, read from a TOML file or a built-in preset.

use crate::math::{Pose, Vec3};

/// One collision box of the open hand, in the hand frame.
#[derive(Clone, Debug, PartialEq)]
pub struct HandBox {
    pub name: String,
    pub hand_from_box: Pose,
    pub half_extents: Vec3,
}

/// A hand as the planner sees it.
///
/// The hand frame (method.md section 5): origin on the palm surface, z = palm normal pointing at
/// the object, y along the fingers, x across the palm (thumb on +x).
#[derive(Clone, Debug, PartialEq)]
pub struct HandModel {
    pub name: String,
    /// The frame convention in words, written into output files.
    pub frame: String,
    /// Distance from the box face to the palm surface along the approach, metres.
    pub standoff_m: f64,
    /// Open-hand collision boxes.
    pub boxes: Vec<HandBox>,
    /// The `[simulation]` table of the hand file, read by the physics crate (`None` when absent).
    pub simulation: Option<toml::Table>,
}

/// The built-in hand presets: `softhand-paper`, `softhand-urdf`, `parallel-gripper`.
pub const PRESET_NAMES: [&str; 3] = ["softhand-paper", "softhand-urdf", "parallel-gripper"];

/// A hand by preset name, or from a TOML file path.
///
/// PLACEHOLDER (issue 4 replaces the body).
///
/// # Errors
/// An unknown name, an unreadable file, a missing field or a negative size.
pub fn load_hand(name_or_path: &str) -> crate::Result<HandModel> {
    Err(crate::Error::Hand {
        hand: name_or_path.into(),
        message: "hand models are not built yet".into(),
    })
}
