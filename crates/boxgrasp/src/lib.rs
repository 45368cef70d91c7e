//! boxgrasp: grasp planning for soft, underactuated hands by minimum-volume bounding-box
//! decomposition (Bonilla, Resasco, Gabiccini, Bicchi).
//!
//! The pipeline, one module per stage: [`input`] reads an object, [`geometry`] fits boxes,
//! [`decomposition`] splits the object into boxes and orders them, [`hand`] describes the hand,
//! [`planning`] proposes collision-free hand poses, [`simulation`] defines the physics-trial
//! interface that `boxgrasp-sim` implements, and [`output`] writes the results.

pub mod decomposition;
pub mod error;
pub mod geometry;
pub mod hand;
pub mod input;
pub mod math;
pub mod output;
pub mod planning;
pub mod simulation;

pub use error::{Error, Result};
pub use math::{Pose, Real, Vec3};
