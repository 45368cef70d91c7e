//! Physics trial of the Pisa/IIT SoftHand closing on an object, on rapier3d (issue 5).
//!
//! [`RapierEngine`] implements [`boxgrasp::simulation::PhysicsEngine`]: the hand's model comes
//! from the `[simulation]` table of its hand file ([`SimulationConfig`]), the object is split
//! into convex parts by VHACD and weighed from its closed mesh, and each trial follows the
//! protocol of method.md section 8.

mod config;
#[doc(hidden)]
pub mod fixtures;
mod hand_body;
mod object_body;
mod scene;
mod trial;

pub use config::{SOFTHAND_TOML, SimulationConfig};
pub use object_body::ObjectBody;
pub use object_body::{is_closed, signed_volume};
pub use scene::Scene;

use boxgrasp::error::{Error, Result};
use boxgrasp::hand::HandModel;
use boxgrasp::input::Object;
use boxgrasp::math::Pose;
use boxgrasp::simulation::{PhysicsEngine, Prepared, TrialResult, TrialSettings};

/// The rapier3d engine (stateless: everything lives in the [`Scene`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct RapierEngine;

impl PhysicsEngine for RapierEngine {
    type Scene = Scene;

    fn prepare(
        &self,
        object: &Object,
        hand: &HandModel,
        settings: &TrialSettings,
    ) -> Result<Prepared<Scene>> {
        let config = SimulationConfig::of_hand(hand)?;
        if settings.criteria.is_empty() {
            return Err(Error::Parameter {
                name: "criteria",
                message: "no success criterion to run: ask for paper, lift or both".into(),
            });
        }
        let mut warnings = Vec::new();
        let body =
            object_body::ObjectBody::new(object, &config, settings.object_mass_kg, &mut warnings)?;
        let up = object.up.normalize_or_zero();
        if up == boxgrasp::math::Vec3::ZERO || !up.is_finite() {
            return Err(Error::Object {
                object: object.source.clone(),
                message: "has no up direction: the table and gravity need one".into(),
            });
        }
        let mut criteria = settings.criteria.clone();
        criteria.sort();
        criteria.dedup();
        Ok(Prepared {
            scene: Scene {
                config,
                object: body,
                up,
                support_height_m: object.support_height_m,
                center: object.center(),
                criteria,
            },
            warnings,
        })
    }

    fn run(&self, scene: &Scene, object_from_hand: &Pose) -> TrialResult {
        trial::run(scene, object_from_hand)
    }
}
