//! Physics trial of the Pisa/IIT SoftHand closing on an object, on rapier3d (issue 5).
//!
//! [`RapierEngine`] implements [`boxgrasp::simulation::PhysicsEngine`]: the hand's model comes
//! from the `[simulation]` table of its hand file ([`SimulationConfig`]), the object is split
//! into convex parts by VHACD and weighed from its closed mesh, and each trial follows the
//! protocol of method.md section 8.

#![warn(missing_docs)]

mod admittance;
mod closed_hand;
mod config;
mod contact_wrench;
pub mod dataset;
pub mod evaluation;
#[doc(hidden)]
pub mod fixtures;
mod free_closing;
mod hand_body;
mod limit_guard;
mod moving_frame;
mod object_body;
mod open_hand;
mod scene;
mod trial;
mod trials;
mod wrist;

pub use closed_hand::{closed_hand_links, closed_links};
pub use config::{SOFTHAND_TOML, SimulationConfig, Wrist, WristModel};
pub use dataset::{BatchReport, BatchRun, label_object, run_batch};
pub use evaluation::{Refinement, Simulation, evaluate_method, refine_method, simulate};
pub use free_closing::{free_closing, free_closing_palm_motion};
pub use object_body::ObjectBody;
pub use open_hand::{open_hand_links, open_links};
pub use scene::Scene;
pub use trials::{TrialBatch, run_trials};

use boxgrasp::decomposition::{decompose, fit_box};
use boxgrasp::error::{Error, Result};
use boxgrasp::hand::HandModel;
use boxgrasp::input::Object;
use boxgrasp::math::Pose;
use boxgrasp::simulation::{BodyKind, PhysicsEngine, Prepared, TrialResult, TrialSettings};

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
        let mut config = SimulationConfig::of_hand(hand)?;
        if let Some(mode) = settings.wrist {
            config.wrist.mode = mode;
        }
        if let Some(d) = settings.approach_m {
            if !(d.is_finite() && (0.0..=0.5).contains(&d)) {
                return Err(Error::Parameter {
                    name: "approach_m",
                    message: format!("approach distance {d} m: give 0 to 0.5 m"),
                });
            }
            config.wrist.approach_m = d;
        }
        if let Some(g) = settings.closing_gravity_m_s2 {
            if !(g.is_finite() && (0.0..=100.0).contains(&g)) {
                return Err(Error::Parameter {
                    name: "closing_gravity_m_s2",
                    message: format!("closing gravity {g} m/s^2: give 0 to 100 (9.81: Earth)"),
                });
            }
            config.closing_gravity_m_s2 = g;
        }
        if settings.criteria.is_empty() {
            return Err(Error::Parameter {
                name: "criteria",
                message: "no success criterion to run: ask for authors, release or lift".into(),
            });
        }
        let up = object.up.normalize_or_zero();
        if up == boxgrasp::math::Vec3::ZERO || !up.is_finite() {
            return Err(Error::Object {
                object: object.source.clone(),
                message: "has no up direction: the table and gravity need one".into(),
            });
        }
        let mut warnings = Vec::new();
        if config.closing_gravity_m_s2 > 0.0
            && settings.criteria.contains(&boxgrasp::simulation::SuccessCriterion::Authors)
        {
            warnings.push(
                "the object weighs on the table while the hand closes: the authors' rule then \
                 counts an object the hand nudged and left at rest as held; read `release` or \
                 `lift`"
                    .into(),
            );
        }
        let mass = settings.object_mass_kg;
        let kind = settings.body.unwrap_or(match object.mesh {
            Some(_) => BodyKind::Mesh,
            None => BodyKind::Hulls,
        });
        let (body, root) = match kind {
            BodyKind::Mesh => {
                let body = ObjectBody::new(object, &config, mass, &mut warnings)?;
                (body, fit_box(&object.points, settings.decompose.fit))
            }
            BodyKind::Hulls => {
                let decomposition = decompose(&object.points, &settings.decompose)?;
                let body = ObjectBody::from_leaf_hulls(object, &decomposition, &config, mass)?;
                (body, Some(decomposition.root))
            }
        };
        let root = root.ok_or_else(|| Error::Object {
            object: object.source.clone(),
            message: "has no points to fit its root box to".into(),
        })?;
        // The point of the support plane below the root box's centre.
        let c = root.center();
        let origin = c - up * (c.dot(up) - object.support_height_m);
        let mut criteria = settings.criteria.clone();
        criteria.sort();
        criteria.dedup();
        Ok(Prepared { scene: Scene { config, object: body, up, origin, criteria }, warnings })
    }

    fn run(&self, scene: &Scene, object_from_hand: &Pose) -> TrialResult {
        trial::run(scene, object_from_hand)
    }
}
