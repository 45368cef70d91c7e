//! boxgrasp: grasp planning for soft, underactuated hands by minimum-volume bounding-box
//! decomposition (Bonilla, Resasco, Gabiccini, Bicchi).
//!
//! The pipeline, one module per stage: [`input`] reads an object ([`perception`] takes one out
//! of a depth camera's scene), [`geometry`] fits boxes,
//! [`decomposition`] splits the object into boxes and orders them, [`hand`] describes the hand,
//! [`planning`] proposes collision-free hand poses, [`simulation`] defines the physics-trial
//! interface that `boxgrasp-sim` implements, and [`output`] writes the results.
//!
//! ```
//! use boxgrasp::{hand, input, planning};
//! let mug = input::load("builtin:mug", &input::LoadOptions::default())?.object;
//! let softhand = hand::load_hand("softhand-paper")?;
//! let plan = planning::plan(&mug, &softhand, &planning::PlanParams::default())?;
//! // The mug is a handle, a body and three slabs of the body's wall: 40 collision-free poses
//! // on each.
//! assert_eq!(plan.decomposition.leaves.len(), 5);
//! assert_eq!(plan.grasps.len(), 200);
//! # Ok::<(), boxgrasp::Error>(())
//! ```

pub mod decomposition;
pub mod error;
pub mod geometry;
pub mod hand;
pub mod input;
pub mod math;
pub mod output;
pub mod perception;
pub mod planning;
pub mod simulation;

pub use error::{Error, Result};
pub use math::{Pose, Real, Vec3};
