//! The built-in hands, embedded from `crates/boxgrasp/hands/*.toml` so they are the same files a
//! user can copy and edit.

/// The built-in hand presets: `softhand-paper`, `softhand-urdf`, `parallel-gripper`.
pub const PRESET_NAMES: [&str; 3] = ["softhand-paper", "softhand-urdf", "parallel-gripper"];

const PRESET_FILES: [&str; 3] = [
    include_str!("../../hands/softhand-paper.toml"),
    include_str!("../../hands/softhand-urdf.toml"),
    include_str!("../../hands/parallel-gripper.toml"),
];

/// The TOML text of a built-in hand, `None` for any other name.
pub fn preset_toml(name: &str) -> Option<&'static str> {
    PRESET_NAMES.iter().position(|n| *n == name).map(|i| PRESET_FILES[i])
}
