//! The prepared scene: what every trial of one object and hand shares.

use boxgrasp::math::Vec3;
use boxgrasp::simulation::{ClosingSetup, CompliantWristSetup, SuccessCriterion, WristMode};

use crate::config::SimulationConfig;
use crate::object_body::ObjectBody;

/// The hand model, the object's body and support, and the criteria to run.
#[derive(Clone)]
pub struct Scene {
    /// The hand's `[simulation]` table: its bodies, joints and the trial's settings.
    pub config: SimulationConfig,
    /// The object's rigid body.
    pub object: ObjectBody,
    /// The object's up direction (object frame).
    pub up: Vec3,
    /// The object frame's origin: the point of the support plane below the root box's centre
    /// (the authors' rule reads its speed; the table is placed under it).
    pub origin: Vec3,
    /// The criteria every trial on this scene judges, in order.
    pub criteria: Vec<SuccessCriterion>,
}

impl Scene {
    /// How the palm is held and the object weighed while the hand closes, for the results file.
    pub fn closing_setup(&self) -> ClosingSetup {
        let wrist = &self.config.wrist;
        ClosingSetup {
            wrist: wrist.mode,
            compliant_wrist: (wrist.mode == WristMode::Compliant).then_some(CompliantWristSetup {
                model: wrist.model,
                stiffness_n_m: wrist.stiffness_n_m,
                rotational_stiffness_n_m_rad: wrist.rotational_stiffness_n_m_rad,
                damping_ratio: wrist.damping_ratio,
            }),
            approach_m: wrist.approach_m,
            closing_gravity_m_s2: self.config.closing_gravity_m_s2,
        }
    }
}
