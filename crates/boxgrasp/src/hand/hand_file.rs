//! The hand TOML format (documented in `docs/hand-format.md`): plain records parsed by serde,
//! then validated and converted into a [`HandModel`] in one place.

use serde::Deserialize;

use super::{HandBox, HandModel};
use crate::error::{Error, Result};
use crate::math::{Mat3, Pose, Quat, Vec3};

/// How far a given rotation matrix may be from orthonormal (entries of `R^T R - I`): the
/// six-digit numbers of published hand models are within 1e-5.
const ROTATION_TOLERANCE: f64 = 1e-4;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct HandRecord {
    name: String,
    frame: String,
    standoff_m: f64,
    finger_width_m: Option<f64>,
    boxes: Vec<HandBoxRecord>,
    thin_boxes: Option<ThinBoxRecord>,
    simulation: Option<toml::Table>,
    moveit: Option<super::moveit::MoveitRecord>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ThinBoxRecord {
    max_thickness_m: f64,
    outward_offset_m: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct HandBoxRecord {
    name: String,
    center_m: [f64; 3],
    size_m: [f64; 3],
    rotation_rows: Option<[[f64; 3]; 3]>,
    axis_angle: Option<AxisAngleRecord>,
    rpy_deg: Option<[f64; 3]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AxisAngleRecord {
    axis: [f64; 3],
    angle_deg: f64,
}

/// Parse and validate a hand TOML text; `origin` (a preset name or a path) names the hand in
/// error messages.
///
/// # Errors
/// [`Error::Hand`] for malformed TOML, a missing or unknown field, a non-finite number, a zero or
/// negative size, a negative standoff, duplicate box names, a rotation that is not one, or a
/// `[moveit]` field out of its range.
pub fn parse_hand_toml(text: &str, origin: &str) -> Result<HandModel> {
    let fail = |message: String| Error::Hand { hand: origin.to_string(), message };
    let record: HandRecord = toml::from_str(text).map_err(|e| {
        // The message and its line, not toml's snippet of the line (which can be any length).
        let line = e.span().map_or(String::new(), |span| {
            format!("line {}: ", text[..span.start.min(text.len())].matches('\n').count() + 1)
        });
        let message = crate::input::clip_message(e.message());
        fail(format!("{line}{message}; see docs/hand-format.md for the fields"))
    })?;
    if !(record.standoff_m.is_finite() && record.standoff_m >= 0.0) {
        return Err(fail(format!(
            "standoff_m = {} must be a distance >= 0 in metres (the paper uses 0.005)",
            record.standoff_m
        )));
    }
    if record.boxes.is_empty() {
        return Err(fail("the hand has no [[boxes]]: give at least one collision box".into()));
    }
    let mut boxes = Vec::with_capacity(record.boxes.len());
    // A set, not a search of the boxes before: a file of many boxes is read in linear time.
    let mut names = std::collections::HashSet::with_capacity(record.boxes.len());
    for b in &record.boxes {
        let shown = crate::input::quote(&b.name);
        if !names.insert(b.name.as_str()) {
            return Err(fail(format!("two boxes are named `{shown}`: give each box its own name")));
        }
        boxes.push(hand_box(b).map_err(|m| fail(format!("box `{shown}`: {m}")))?);
    }
    let smallest_side =
        boxes.iter().map(|b| 2.0 * b.half_extents.min_element()).fold(f64::MAX, f64::min);
    let finger_width_m = record.finger_width_m.unwrap_or(smallest_side);
    if !(finger_width_m.is_finite() && finger_width_m > 0.0) {
        return Err(fail(format!(
            "finger_width_m = {finger_width_m} must be a width > 0 in metres"
        )));
    }
    let thin_boxes = match record.thin_boxes {
        Some(t) => {
            if !(t.max_thickness_m.is_finite() && t.max_thickness_m > 0.0) {
                return Err(fail(format!(
                    "thin_boxes.max_thickness_m = {} must be a thickness > 0 in metres",
                    t.max_thickness_m
                )));
            }
            if !t.outward_offset_m.is_finite() {
                return Err(fail(format!(
                    "thin_boxes.outward_offset_m = {} must be a distance in metres",
                    t.outward_offset_m
                )));
            }
            Some(super::ThinBoxGrasp {
                max_thickness_m: t.max_thickness_m,
                outward_offset_m: t.outward_offset_m,
            })
        }
        None => None,
    };
    let moveit = record.moveit.unwrap_or_default().into_moveit().map_err(fail)?;
    Ok(HandModel {
        name: record.name,
        frame: record.frame,
        standoff_m: record.standoff_m,
        finger_width_m,
        boxes,
        thin_boxes,
        simulation: record
            .simulation
            .as_ref()
            .map(super::SimulationTable::of_table)
            .transpose()
            .map_err(|e| fail(e.to_string()))?,
        moveit,
    })
}

fn hand_box(record: &HandBoxRecord) -> std::result::Result<HandBox, String> {
    let center = Vec3::from_array(record.center_m);
    if !center.is_finite() {
        return Err(format!("center_m = {:?} must be finite metres", record.center_m));
    }
    let size = Vec3::from_array(record.size_m);
    if !(size.is_finite() && size.min_element() > 0.0) {
        return Err(format!(
            "size_m = {:?} must be three full side lengths > 0 in metres",
            record.size_m
        ));
    }
    let given =
        [record.rotation_rows.is_some(), record.axis_angle.is_some(), record.rpy_deg.is_some()];
    if given.iter().filter(|g| **g).count() > 1 {
        return Err("give at most one of rotation_rows, axis_angle and rpy_deg".into());
    }
    let rotation = if let Some(rows) = record.rotation_rows {
        rotation_from_rows(rows)?
    } else if let Some(aa) = &record.axis_angle {
        let axis = Vec3::from_array(aa.axis);
        if !(axis.is_finite() && aa.angle_deg.is_finite() && axis.length() > 1e-9) {
            return Err(format!(
                "axis_angle needs a non-zero finite axis and a finite angle_deg, got axis {:?} \
                 angle {}",
                aa.axis, aa.angle_deg
            ));
        }
        Quat::from_axis_angle(axis.normalize(), aa.angle_deg.to_radians())
    } else if let Some([roll, pitch, yaw]) = record.rpy_deg {
        if !(roll.is_finite() && pitch.is_finite() && yaw.is_finite()) {
            return Err(format!("rpy_deg = {:?} must be finite degrees", [roll, pitch, yaw]));
        }
        // URDF's convention: fixed axes x, then y, then z, so R = Rz(yaw) Ry(pitch) Rx(roll).
        Quat::from_rotation_z(yaw.to_radians())
            * Quat::from_rotation_y(pitch.to_radians())
            * Quat::from_rotation_x(roll.to_radians())
    } else {
        Quat::IDENTITY
    };
    Ok(HandBox {
        name: record.name.clone(),
        hand_from_box: Pose::new(rotation, center),
        half_extents: size * 0.5,
    })
}

/// The rotation whose matrix has these rows (its columns are the box axes in the hand frame),
/// refused unless it is orthonormal with determinant +1 within [`ROTATION_TOLERANCE`].
fn rotation_from_rows(rows: [[f64; 3]; 3]) -> std::result::Result<Quat, String> {
    let m = Mat3::from_cols_array_2d(&rows).transpose();
    if !m.is_finite() {
        return Err(format!("rotation_rows = {rows:?} must be finite"));
    }
    let gram = m.transpose() * m - Mat3::IDENTITY;
    let error = gram.to_cols_array().iter().fold(0.0f64, |e, v| e.max(v.abs()));
    if error > ROTATION_TOLERANCE || m.determinant() <= 0.0 {
        return Err(format!(
            "rotation_rows is not a rotation (rows must be unit length and mutually \
             perpendicular with determinant +1; largest error {error:.2e}, determinant {:.4}): \
             fix the rows, or give axis_angle or rpy_deg instead",
            m.determinant()
        ));
    }
    Ok(Quat::from_mat3(&m).normalize())
}
