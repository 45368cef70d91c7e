//! The `[simulation]` table of a hand file: the hand's bodies, joints, actuation and the trial
//! protocol's numbers (method.md section 8), parsed with serde.

use serde::Deserialize;

use boxgrasp::error::{Error, Result};
use boxgrasp::hand::HandModel;

/// The softhand's table, used when a softhand preset comes without one.
pub const SOFTHAND_TOML: &str = include_str!("../hands/softhand-simulation.toml");

/// Most reruns of an invalid trial, each at half the previous step.
const MAX_INVALID_RERUNS: u32 = 4;

/// The whole `[simulation]` table.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationConfig {
    /// Fixed physics step, s (rapier; the authors' ADAMS used a variable step).
    pub time_step_s: f64,
    /// Most reruns of an invalid trial, first with twice the solver iterations, then also at
    /// half the step.
    pub invalid_reruns: u32,
    /// rapier solver iterations per step (doubled on a rerun).
    pub solver_iterations: usize,
    /// Closing time with the object on the table, s (the authors': 3 s).
    pub closing_s: f64,
    /// The object's weight on the table while the hand closes, as gravity along `-up` on the
    /// object alone (the arm carries the hand), m/s^2. 0 is the ADAMS model (method.md
    /// section 8: no gravity in closing, so nothing but the fingers moves the object); 9.81 is
    /// an object resting on a real table (issue 17). Absent from a hand file: 0.
    #[serde(default)]
    pub closing_gravity_m_s2: f64,
    /// Time each post-closing criterion (`release`, `lift`) runs without the table, s.
    pub hold_s: f64,
    /// A hand-object contact starting before this time fails the pose, s (the authors': 10 ms).
    pub early_contact_s: f64,
    /// A contact point this close counts as early contact, m; 0: only a real overlap.
    pub early_contact_distance_m: f64,
    /// Coulomb friction coefficient between hand and object (ADAMS' dynamic one).
    pub hand_object_friction: f64,
    /// Coulomb friction coefficient between hand parts.
    pub hand_hand_friction: f64,
    /// Coulomb friction coefficient between object and table.
    pub object_table_friction: f64,
    /// The table top sits this far below the object's support plane, m.
    pub table_gap_m: f64,
    /// Density that weighs the object from its volume, kg/m^3 (unless a mass is given).
    pub object_density_kg_m3: f64,
    /// Contact stiffness as the natural frequency of rapier's soft contacts, Hz (rapier's 30 Hz
    /// default lets a phalanx sink centimetres into the object).
    pub contact_natural_frequency_hz: f64,
    /// The same for contacts with a fixed body (the palm, the table), Hz.
    pub fixed_contact_natural_frequency_hz: f64,
    /// A body faster than this makes the trial invalid (a numerical failure), m/s.
    pub max_speed_m_s: f64,
    /// A contact deeper than this makes the trial invalid, m.
    pub max_penetration_m: f64,
    /// A link touches the object when a contact point is closer than this, m.
    pub contact_distance_m: f64,
    /// The authors' Table I rule: at the end of closing the object frame's origin moves slower
    /// than this (exactly 0, an object never touched, fails), m/s.
    pub authors_max_speed_m_s: f64,
    /// An object no link touches and faster than this at the end of closing was ejected, m/s.
    pub ejected_min_speed_m_s: f64,
    /// The `release` criterion: the object slower than this at the end (and still touched), m/s.
    pub release_max_speed_m_s: f64,
    /// The `lift` criterion's gravity along `-up`, m/s^2.
    pub lift_gravity_m_s2: f64,
    /// The `lift` criterion: the most the object may move in the palm frame, m.
    pub lift_max_displacement_m: f64,
    /// The `lift` criterion: the most the object may turn in the palm frame, degrees.
    pub lift_max_rotation_deg: f64,
    /// The `lift` criterion: the fewest hand links that must still touch the object.
    pub lift_min_links: usize,
    /// Mass of the tiny link between the twin axes of a rolling joint, kg (no collision shape).
    pub rolling_link_mass_kg: f64,
    /// Gear the twin axes of each rolling joint 1:1, as ADAMS does (false: they move apart).
    pub couple_twin_axes: bool,
    /// Collide the hand's parts with each other as the ADAMS model does (distals against palm
    /// and neighbours).
    pub hand_self_contacts: bool,
    /// VHACD voxel resolution for the object's convex parts.
    pub vhacd_resolution: u32,
    /// VHACD's largest concavity kept in a part (parry's `VHACDParameters::concavity`).
    pub vhacd_concavity: f64,
    /// Most convex parts VHACD keeps.
    pub vhacd_max_parts: usize,
    /// The synergy actuation and return spring of the flexion joints (`[simulation.flexion]`).
    pub flexion: Flexion,
    /// The palm's collision box (`[simulation.palm]`).
    pub palm: Palm,
    /// The fingers, each a chain of phalanxes and joints (`[[simulation.fingers]]`).
    pub fingers: Vec<Finger>,
    /// How the palm is held (absent from a hand file: the fixed palm of the ADAMS model).
    #[serde(default)]
    pub wrist: Wrist,
}

/// The `[simulation.wrist]` table: how the palm is held, and the approach before closing
/// (issue 17). Every field has a default, so a hand file without the table keeps the ADAMS
/// model's fixed palm.
///
/// The compliant wrist is an arm under Cartesian impedance control: a 6-DoF spring-damper about
/// the hand's centre of mass between the palm and the wrist's commanded pose, its damping
/// critical for the hand's own mass and inertia by default: `c = 2 zeta sqrt(k m)` along each
/// axis and `c_i = 2 zeta sqrt(k_rot I_i)` about each principal axis, `zeta = damping_ratio`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Wrist {
    /// `fixed` (default) or `compliant`.
    pub mode: boxgrasp::simulation::WristMode,
    /// How the compliant wrist is simulated: `admittance` (default) or `coupled`.
    pub model: WristModel,
    /// Translational stiffness, N/m (impedance-controlled arms: 300-1000).
    pub stiffness_n_m: f64,
    /// Rotational stiffness, N m/rad (impedance-controlled arms: 10-30).
    pub rotational_stiffness_n_m_rad: f64,
    /// 1: critically damped.
    pub damping_ratio: f64,
    /// The whole hand's mass, kg (the SoftHand: about 0.5 kg).
    pub hand_mass_kg: f64,
    /// The hand's principal moments of inertia about its centre of mass (the palm box's
    /// centre), along the hand axes x, y, z, kg m^2.
    pub hand_inertia_kg_m2: [f64; 3],
    /// Approach, then close: the hand starts this far behind its pose along its approach axis
    /// (-z of the hand frame), m; 0: it starts at the pose.
    pub approach_m: f64,
    /// The speed of the approach, m/s.
    pub approach_speed_m_s: f64,
}

/// `coupled` is built in `wrist.rs`; `admittance` in `admittance.rs` and `moving_frame.rs`.
pub use boxgrasp::simulation::WristModel;

impl Default for Wrist {
    fn default() -> Self {
        Self {
            mode: boxgrasp::simulation::WristMode::Fixed,
            model: WristModel::Admittance,
            stiffness_n_m: 500.0,
            rotational_stiffness_n_m_rad: 20.0,
            damping_ratio: 1.0,
            hand_mass_kg: 0.5,
            // A solid 110 x 180 x 30 mm box of 0.5 kg (the open hand: palm and fingers).
            hand_inertia_kg_m2: [1.39e-3, 5.42e-4, 1.85e-3],
            approach_m: 0.0,
            approach_speed_m_s: 0.05,
        }
    }
}

impl Wrist {
    /// Translational damping, N s/m: `2 zeta sqrt(k m)`.
    pub fn damping_n_s_m(&self) -> f64 {
        2.0 * self.damping_ratio * (self.stiffness_n_m * self.hand_mass_kg).sqrt()
    }

    /// Rotational damping about each principal axis, N m s/rad: `2 zeta sqrt(k_rot I_i)`.
    pub fn rotational_damping_n_m_s_rad(&self) -> [f64; 3] {
        self.hand_inertia_kg_m2
            .map(|i| 2.0 * self.damping_ratio * (self.rotational_stiffness_n_m_rad * i).sqrt())
    }

    /// Whether the palm moves at all in a trial (else the fixed-palm model runs unchanged).
    pub fn palm_moves(&self) -> bool {
        self.mode == boxgrasp::simulation::WristMode::Compliant || self.approach_m > 0.0
    }

    fn check(&self) -> std::result::Result<(), String> {
        let positive = [
            ("wrist.stiffness_n_m", self.stiffness_n_m),
            ("wrist.rotational_stiffness_n_m_rad", self.rotational_stiffness_n_m_rad),
            ("wrist.hand_mass_kg", self.hand_mass_kg),
            ("wrist.approach_speed_m_s", self.approach_speed_m_s),
            (
                "wrist.hand_inertia_kg_m2",
                self.hand_inertia_kg_m2.into_iter().fold(f64::MAX, f64::min),
            ),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} must be a positive number, got {v}"));
            }
        }
        if !(self.damping_ratio.is_finite() && (0.0..=10.0).contains(&self.damping_ratio)) {
            return Err(format!(
                "wrist.damping_ratio must be within [0, 10], got {}",
                self.damping_ratio
            ));
        }
        if !(self.approach_m.is_finite() && (0.0..=0.5).contains(&self.approach_m)) {
            return Err(format!(
                "wrist.approach_m must be within [0, 0.5] m, got {}",
                self.approach_m
            ));
        }
        Ok(())
    }
}

/// The synergy actuation and return spring of every flexion rolling joint (the damping is per
/// finger and joint).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Flexion {
    pub torque_max_n_m: f64,
    pub time_constant_s: f64,
    pub spring_n_m_rad: f64,
    /// A constant torque added to the synergy torque (negative: opening), N m.
    pub preload_n_m: f64,
    /// A guard limit per axis, past what self-contact allows (ADAMS has no limits).
    pub limit_deg: f64,
}

/// The palm's collision box in the hand frame.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Palm {
    pub center_mm: [f64; 3],
    pub size_mm: [f64; 3],
}

/// An abduction joint between a finger's proximal phalanx and the palm.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Abduction {
    pub axis: [f64; 3],
    pub torque_max_n_m: f64,
    pub time_constant_s: f64,
    pub spring_n_m_rad: f64,
    pub damping_n_m_s_rad: f64,
    /// `[opening, closing]` limits, degrees (closing positive).
    pub limit_deg: [f64; 2],
    /// Where the finger's tip moves when the joint closes.
    pub closing_direction: [f64; 3],
}

/// One phalanx: a box `width x length x thickness` and its mass.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Phalanx {
    pub name: String,
    pub length_mm: f64,
    pub width_mm: f64,
    pub thickness_mm: f64,
    pub mass_kg: f64,
}

/// One finger (or the thumb).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Finger {
    pub name: String,
    pub palm_joint_mm: [f64; 3],
    /// `None`: the proximal phalanx is welded to the palm (the middle finger).
    #[serde(default)]
    pub abduction: Option<Abduction>,
    pub flexion_axis: [f64; 3],
    /// Damping of each rolling joint, proximal first, N m s/rad.
    pub flexion_damping_n_m_s_rad: Vec<f64>,
    /// Rolling-joint axes, two per flexion joint, proximal first.
    pub axes_mm: Vec<[f64; 3]>,
    /// Proximal first; one more than the rolling joints.
    pub phalanges: Vec<Phalanx>,
}

impl SimulationConfig {
    /// The table of `hand`, or the built-in softhand table for a softhand preset without one.
    ///
    /// # Errors
    /// No table for a non-softhand hand, or a malformed table.
    pub fn of_hand(hand: &HandModel) -> Result<Self> {
        match &hand.simulation {
            Some(table) => {
                let table: toml::Table =
                    toml::from_str(table.as_toml()).map_err(|e| Error::Hand {
                        hand: hand.name.clone(),
                        message: format!("[simulation] table: {e}"),
                    })?;
                Self::from_table(&hand.name, table)
            }
            None if hand.name.starts_with("softhand") => Self::softhand(),
            None => Err(Error::Hand {
                hand: hand.name.clone(),
                message: "has no [simulation] table: the physics trial needs the hand's bodies, \
                          joints and actuation there (see boxgrasp-sim's \
                          hands/softhand-simulation.toml)"
                    .into(),
            }),
        }
    }

    /// The built-in softhand model.
    ///
    /// # Errors
    /// Never for the shipped file (a test checks it).
    pub fn softhand() -> Result<Self> {
        let doc: toml::Table = toml::from_str(SOFTHAND_TOML).map_err(|e| Error::Hand {
            hand: "softhand".into(),
            message: format!("built-in simulation table: {e}"),
        })?;
        let table = match doc.get("simulation") {
            Some(toml::Value::Table(t)) => t.clone(),
            _ => toml::Table::new(),
        };
        Self::from_table("softhand", table)
    }

    /// Parse and check a `[simulation]` table.
    ///
    /// # Errors
    /// A missing or unknown field, a value of the wrong type or out of range.
    pub fn from_table(hand: &str, table: toml::Table) -> Result<Self> {
        let bad = |message: String| Error::Hand { hand: hand.to_string(), message };
        let config: SimulationConfig = toml::Value::Table(table)
            .try_into()
            .map_err(|e| bad(format!("[simulation] table: {e}")))?;
        config.check().map_err(|m| bad(format!("[simulation] table: {m}")))?;
        Ok(config)
    }

    fn check(&self) -> std::result::Result<(), String> {
        // time_step_s has its range below, with the other bounded values.
        let positive = [
            ("closing_s", self.closing_s),
            ("hold_s", self.hold_s),
            ("object_density_kg_m3", self.object_density_kg_m3),
            ("max_speed_m_s", self.max_speed_m_s),
            ("max_penetration_m", self.max_penetration_m),
            ("authors_max_speed_m_s", self.authors_max_speed_m_s),
            ("ejected_min_speed_m_s", self.ejected_min_speed_m_s),
            ("release_max_speed_m_s", self.release_max_speed_m_s),
            ("lift_max_displacement_m", self.lift_max_displacement_m),
            ("lift_max_rotation_deg", self.lift_max_rotation_deg),
            ("rolling_link_mass_kg", self.rolling_link_mass_kg),
            ("flexion.torque_max_n_m", self.flexion.torque_max_n_m),
            ("flexion.time_constant_s", self.flexion.time_constant_s),
            ("flexion.spring_n_m_rad", self.flexion.spring_n_m_rad),
            ("flexion.limit_deg", self.flexion.limit_deg),
            ("contact_natural_frequency_hz", self.contact_natural_frequency_hz),
            ("fixed_contact_natural_frequency_hz", self.fixed_contact_natural_frequency_hz),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} must be a positive number, got {v}"));
            }
        }
        let non_negative = [
            ("hand_object_friction", self.hand_object_friction),
            ("hand_hand_friction", self.hand_hand_friction),
            ("object_table_friction", self.object_table_friction),
            ("table_gap_m", self.table_gap_m),
        ];
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name} must be zero or more, got {v}"));
            }
        }
        if !self.flexion.preload_n_m.is_finite() {
            return Err(format!(
                "flexion.preload_n_m must be a number, got {}",
                self.flexion.preload_n_m
            ));
        }
        // Ranges that keep one trial bounded in time and memory (and parry's VHACD from
        // panicking on huge voxel grids): a value outside is a typo, not a setting.
        let bounded = [
            ("time_step_s", self.time_step_s, 1e-4, 0.05),
            ("closing_s", self.closing_s, 0.0, 60.0),
            ("hold_s", self.hold_s, 0.0, 60.0),
            ("early_contact_s", self.early_contact_s, 0.0, 60.0),
            ("solver_iterations", self.solver_iterations as f64, 1.0, 64.0),
            ("vhacd_resolution", f64::from(self.vhacd_resolution), 8.0, 256.0),
            ("vhacd_max_parts", self.vhacd_max_parts as f64, 1.0, 1024.0),
            ("vhacd_concavity", self.vhacd_concavity, 0.0, 1.0),
            ("contact_distance_m", self.contact_distance_m, 0.0, 0.05),
            ("lift_gravity_m_s2", self.lift_gravity_m_s2, 0.0, 100.0),
            ("closing_gravity_m_s2", self.closing_gravity_m_s2, 0.0, 100.0),
            ("lift_min_links", self.lift_min_links as f64, 0.0, 100.0),
        ];
        for (name, v, lo, hi) in bounded {
            if !(v.is_finite() && (lo..=hi).contains(&v)) {
                return Err(format!("{name} must be within [{lo}, {hi}], got {v}"));
            }
        }
        if !(self.early_contact_distance_m.is_finite() && self.early_contact_distance_m >= 0.0) {
            return Err(format!(
                "early_contact_distance_m must be zero or more, got {}",
                self.early_contact_distance_m
            ));
        }
        // Each rerun doubles the steps: beyond a few, one invalid trial would run for hours.
        if self.invalid_reruns > MAX_INVALID_RERUNS {
            return Err(format!(
                "invalid_reruns {} is too many (at most {MAX_INVALID_RERUNS})",
                self.invalid_reruns
            ));
        }
        self.wrist.check()?;
        if self.palm.size_mm.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
            return Err("palm.size_mm must be positive".into());
        }
        if self.fingers.is_empty() {
            return Err("needs at least one [[simulation.fingers]]".into());
        }
        for f in &self.fingers {
            if f.axes_mm.len() % 2 != 0 {
                return Err(format!(
                    "finger {}: axes_mm holds {} axes, expected pairs (two per rolling joint)",
                    f.name,
                    f.axes_mm.len()
                ));
            }
            if f.phalanges.len() != f.axes_mm.len() / 2 + 1 {
                return Err(format!(
                    "finger {}: {} phalanges for {} rolling joints (expected one more)",
                    f.name,
                    f.phalanges.len(),
                    f.axes_mm.len() / 2
                ));
            }
            for p in &f.phalanges {
                let dims = [p.length_mm, p.width_mm, p.thickness_mm, p.mass_kg];
                if dims.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
                    return Err(format!(
                        "finger {} phalanx {}: sizes and mass must be positive",
                        f.name, p.name
                    ));
                }
            }
            if f.flexion_damping_n_m_s_rad.len() != f.axes_mm.len() / 2 {
                return Err(format!(
                    "finger {}: flexion_damping_n_m_s_rad holds {} values for {} rolling joints",
                    f.name,
                    f.flexion_damping_n_m_s_rad.len(),
                    f.axes_mm.len() / 2
                ));
            }
            if let Some(c) =
                f.flexion_damping_n_m_s_rad.iter().find(|c| !(c.is_finite() && **c > 0.0))
            {
                return Err(format!(
                    "finger {}: flexion_damping_n_m_s_rad must be positive, got {c}",
                    f.name
                ));
            }
            if let Some(a) = &f.abduction {
                // A torque of zero is the ADAMS model's own (the little finger's abduction).
                let fields = [
                    ("torque_max_n_m", a.torque_max_n_m, a.torque_max_n_m >= 0.0),
                    ("time_constant_s", a.time_constant_s, a.time_constant_s > 0.0),
                    ("spring_n_m_rad", a.spring_n_m_rad, a.spring_n_m_rad > 0.0),
                    ("damping_n_m_s_rad", a.damping_n_m_s_rad, a.damping_n_m_s_rad > 0.0),
                ];
                for (name, v, ok) in fields {
                    if !(v.is_finite() && ok) {
                        return Err(format!(
                            "finger {}: abduction {name} out of range, got {v}",
                            f.name
                        ));
                    }
                }
                if a.limit_deg[0] > a.limit_deg[1] || a.limit_deg.iter().any(|v| !v.is_finite()) {
                    return Err(format!(
                        "finger {}: abduction limit_deg must be [low, high]",
                        f.name
                    ));
                }
            }
        }
        Ok(())
    }

    /// The `lift` criterion's limits: displacement (m) and rotation (rad) in the palm.
    pub fn lift_limits(&self) -> (f64, f64) {
        (self.lift_max_displacement_m, self.lift_max_rotation_deg.to_radians())
    }

    /// The synergy torque at time `t_s`, N m (the preload not included).
    pub fn flexion_torque_n_m(&self, t_s: f64) -> f64 {
        self.flexion.torque_max_n_m * (1.0 - (-t_s / self.flexion.time_constant_s).exp())
    }

    /// The synergy torque integrated from 0 to `t_s`, N m s: over a damping `c`, the angle a
    /// free rolling joint has turned by when its spring and inertia are negligible.
    pub fn flexion_torque_integral_n_m_s(&self, t_s: f64) -> f64 {
        let tau = self.flexion.time_constant_s;
        self.flexion.torque_max_n_m * (t_s - tau * (1.0 - (-t_s / tau).exp()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_softhand_table_parses() {
        let c = SimulationConfig::softhand().unwrap();
        assert_eq!(c.fingers.len(), 5);
        let phalanges: usize = c.fingers.iter().map(|f| f.phalanges.len()).sum();
        assert_eq!(phalanges, 19, "the ADAMS model has 19 phalanges");
        // 0.40 N m at 3 s (method.md section 8).
        assert!((c.flexion_torque_n_m(3.0) - 0.398).abs() < 0.002);
    }

    #[test]
    fn contact_and_rerun_settings_are_checked() {
        let doc: toml::Table = toml::from_str(SOFTHAND_TOML).unwrap();
        let base = doc["simulation"].as_table().unwrap().clone();
        for (field, value) in [
            ("contact_natural_frequency_hz", toml::Value::Float(0.0)),
            ("fixed_contact_natural_frequency_hz", toml::Value::Float(-240.0)),
            ("early_contact_distance_m", toml::Value::Float(-0.001)),
            ("invalid_reruns", toml::Value::Integer(40)),
            ("vhacd_resolution", toml::Value::Integer(4_000_000_000)),
            ("vhacd_resolution", toml::Value::Integer(2000)),
            ("solver_iterations", toml::Value::Integer(0)),
            ("time_step_s", toml::Value::Float(1e-9)),
            ("closing_s", toml::Value::Float(f64::INFINITY)),
            ("hold_s", toml::Value::Float(1e6)),
            ("closing_gravity_m_s2", toml::Value::Float(-9.81)),
            ("hand_object_friction", toml::Value::Float(f64::NAN)),
            ("object_table_friction", toml::Value::Float(f64::INFINITY)),
        ] {
            let mut table = base.clone();
            table.insert(field.into(), value);
            let e = SimulationConfig::from_table("h", table).unwrap_err().to_string();
            assert!(e.contains(field), "{e}");
        }
    }

    #[test]
    fn malformed_tables_are_refused_with_the_field_named() {
        let doc: toml::Table = toml::from_str(SOFTHAND_TOML).unwrap();
        let mut table = doc["simulation"].as_table().unwrap().clone();
        table.insert("time_step_s".into(), toml::Value::Float(-1.0));
        let e = SimulationConfig::from_table("h", table.clone()).unwrap_err().to_string();
        assert!(e.contains("time_step_s"), "{e}");
        table.remove("time_step_s");
        let e = SimulationConfig::from_table("h", table).unwrap_err().to_string();
        assert!(e.contains("time_step_s"), "{e}");
    }
}
