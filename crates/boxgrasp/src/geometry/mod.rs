//! Geometry: the oriented box type and the fits that produce it.

mod convex_hull;
mod oriented_box;

pub use convex_hull::{ConvexHull, convex_hull};
pub use oriented_box::OrientedBox;
