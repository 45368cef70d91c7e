//! Hand models: the hand frame, the open-hand collision boxes, the standoff, and the simulator's
//! section, read from a TOML file or a built-in preset (format: `docs/hand-format.md`).

mod hand_file;
mod moveit;
mod presets;

pub use hand_file::parse_hand_toml;
pub use moveit::{MoveitHand, PALM_FRAME, check_frame_name};
pub use presets::{PRESET_NAMES, preset_toml};

use crate::error::{Error, Result};
use crate::math::{Pose, Vec3};

/// One collision box of the open hand, in the hand frame.
#[derive(Clone, Debug, PartialEq)]
pub struct HandBox {
    /// The part it covers, as the hand file names it (`palm`, `thumb`, `jaw_left`...).
    pub name: String,
    /// The box's centre and axes in the hand frame.
    pub hand_from_box: Pose,
    /// Half the side lengths along the box's axes, metres.
    pub half_extents: Vec3,
}

/// A hand as the planner sees it.
///
/// The hand frame (method.md section 5): origin on the palm surface, z = palm normal pointing at
/// the object, y along the fingers, x across the palm (thumb on +x).
#[derive(Clone, Debug, PartialEq)]
pub struct HandModel {
    /// The hand's name from its file (`softhand-paper`), written into output files.
    pub name: String,
    /// The frame convention in words, written into output files.
    pub frame: String,
    /// Distance from the box face to the palm surface along the approach, metres.
    pub standoff_m: f64,
    /// The narrowest finger, metres: an object smaller than this cannot be grasped.
    pub finger_width_m: f64,
    /// Open-hand collision boxes.
    pub boxes: Vec<HandBox>,
    /// How the hand takes a thin box standing on edge (`None`: like any other box).
    pub thin_boxes: Option<ThinBoxGrasp>,
    /// The `[simulation]` table of the hand file, read by the physics crate (`None` when absent).
    pub simulation: Option<SimulationTable>,
    /// The `[moveit]` table: what a `moveit_msgs/Grasp` needs of the hand (defaults when absent).
    pub moveit: MoveitHand,
}

/// The `[simulation]` table of a hand file, kept as TOML text: the core does not read it (the
/// physics crate does), and its public API names no `toml` type, so that the two crates need
/// not agree on a `toml` version.
#[derive(Clone, Debug, PartialEq)]
pub struct SimulationTable {
    toml: String,
}

impl SimulationTable {
    /// A table from its TOML text (the table's content, without the `[simulation]` header).
    ///
    /// ```
    /// use boxgrasp::hand::SimulationTable;
    /// let table = SimulationTable::from_toml("time_step_s = 0.005")?;
    /// assert!(table.as_toml().contains("time_step_s"));
    /// assert!(SimulationTable::from_toml("time_step_s = ").is_err());
    /// # Ok::<(), boxgrasp::Error>(())
    /// ```
    ///
    /// # Errors
    /// The text is not a TOML table.
    pub fn from_toml(text: &str) -> Result<Self> {
        let table: toml::Table = toml::from_str(text).map_err(|e| Error::Hand {
            hand: "[simulation]".into(),
            message: format!("not a TOML table: {}", e.message()),
        })?;
        Self::of_table(&table)
    }

    /// The table's TOML text, for the physics crate to parse into its own records.
    pub fn as_toml(&self) -> &str {
        &self.toml
    }

    pub(crate) fn of_table(table: &toml::Table) -> Result<Self> {
        let toml = toml::to_string(table).map_err(|e| Error::Hand {
            hand: "[simulation]".into(),
            message: format!("cannot keep the table: {e}"),
        })?;
        Ok(Self { toml })
    }
}

/// A thin box standing on edge (a slice of a cup's wall, a rim) is taken over its free edge,
/// palm down, fingers toward the object's inside (method.md section 5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThinBoxGrasp {
    /// A box whose shortest side is at most this is thin, metres.
    pub max_thickness_m: f64,
    /// The palm is moved this far outward from above the edge, so that the edge lies under the
    /// fingers' first segments, metres.
    pub outward_offset_m: f64,
}

/// A hand by preset name, or from a TOML file path.
///
/// ```
/// let hand = boxgrasp::hand::load_hand("softhand-paper").unwrap();
/// assert_eq!(hand.boxes.len(), 6);
/// assert_eq!(hand.standoff_m, 0.005);
/// ```
///
/// # Errors
/// An unknown name (the message lists the presets), an unreadable file, or a file with a missing
/// field, a zero or negative size, or a rotation that is not a rotation.
pub fn load_hand(name_or_path: &str) -> Result<HandModel> {
    if let Some(text) = preset_toml(name_or_path) {
        return parse_hand_toml(text, name_or_path);
    }
    let path = std::path::Path::new(name_or_path);
    if path.exists() {
        // Bounded as object files are: a folder, device or FIFO is refused, never read.
        let hand_error = |message: String| Error::Hand { hand: name_or_path.into(), message };
        let bytes = crate::input::read_file(path).map_err(|e| match e {
            Error::Io { message, .. } => hand_error(message),
            other => other,
        })?;
        let text = String::from_utf8(bytes)
            .map_err(|e| hand_error(format!("cannot read the hand file: not UTF-8 text ({e})")))?;
        return parse_hand_toml(&text, name_or_path);
    }
    let presets = PRESET_NAMES.join(", ");
    let looks_like_path = name_or_path.contains(['/', '\\']) || name_or_path.ends_with(".toml");
    let message = if looks_like_path {
        format!("no such file; give an existing hand TOML file or a built-in hand ({presets})")
    } else {
        format!(
            "unknown hand; the built-in hands are {presets}, or give the path of a hand TOML \
             file (docs/hand-format.md)"
        )
    };
    Err(Error::Hand { hand: name_or_path.into(), message })
}

#[cfg(test)]
mod tests;
