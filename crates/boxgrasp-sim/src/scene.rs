//! The prepared scene: what every trial of one object and hand shares.

use boxgrasp::math::Vec3;
use boxgrasp::simulation::Criterion;

use crate::config::SimulationConfig;
use crate::object_body::ObjectBody;

/// The hand model, the object's body and support, and the criteria to run.
#[derive(Clone)]
pub struct Scene {
    pub config: SimulationConfig,
    pub object: ObjectBody,
    /// The object's up direction and support plane height (object frame).
    pub up: Vec3,
    pub support_height_m: f64,
    /// The object's centre (the table is placed under it).
    pub center: Vec3,
    pub criteria: Vec<Criterion>,
}
