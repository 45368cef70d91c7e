//! Geometry: the oriented box type and the fits that produce it.

mod oriented_box;

pub use oriented_box::OrientedBox;
