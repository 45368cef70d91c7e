//! boxgrasp: grasp planning for soft, underactuated hands by minimum-volume bounding-box
//! decomposition (Bonilla, Resasco, Gabiccini, Bicchi).
//!
//! The pipeline, one module per stage: [`input`] reads an object ([`perception`] takes one out
//! of a depth camera's scene), [`geometry`] fits boxes,
//! [`decomposition`] splits the object into boxes and orders them, [`hand`] describes the hand,
//! [`planning`] proposes collision-free hand poses, [`simulation`] defines the physics-trial
//! interface that `boxgrasp-sim` implements, [`evaluation`] tabulates trials as the paper's
//! Table I, [`output`] writes the results, and [`dataset`] runs and merges them over many
//! objects.
//!
//! From points in memory (any `Vec` of points, metres; here a 12 x 8 x 5 cm block of 702
//! points), the whole pipeline is at the crate root:
//!
//! ```
//! use boxgrasp::{DecomposeParams, LoadOptions, Object, PlanParams, Vec3};
//! let points: Vec<Vec3> = (0..702).map(|i| Vec3::new((i % 13) as f64, (i / 13 % 9) as f64, (i / 117) as f64) * 0.01).collect();
//! let object = Object::from_points(points, &LoadOptions::default())?.object;
//! let boxes = boxgrasp::decompose(&object.points, &DecomposeParams::default())?;
//! let plan = boxgrasp::plan(&object, &boxgrasp::load_hand("softhand-paper")?, &PlanParams::default())?;
//! // One box (the block), 40 collision-free poses on it, from above.
//! assert_eq!((boxes.leaves.len(), plan.grasps.len()), (1, 40));
//! # Ok::<(), boxgrasp::Error>(())
//! ```
//!
//! From a file or a built-in object:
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

#![warn(missing_docs)]

pub mod dataset;
pub mod decomposition;
pub mod error;
pub mod evaluation;
pub mod geometry;
pub mod hand;
pub mod input;
pub mod math;
pub mod output;
pub mod perception;
pub mod planning;
pub mod simulation;

pub use decomposition::{DecomposeParams, Decomposition, decompose};
pub use error::{Error, Result};
pub use hand::{HandModel, load_hand};
pub use input::{LoadOptions, Loaded, Object, TriMesh, Units, UpAxis, load};
pub use math::{Pose, Quat, Real, Vec3};
pub use planning::{Grasp, Method, Plan, PlanParams, plan};

/// The unit tests' scratch folders, shared with the integration tests.
#[cfg(test)]
mod test_scratch {
    include!(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/support/scratch.rs"));
}
