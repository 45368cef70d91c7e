//! Geometry: the oriented box type and the fits that produce it (principal axes and minimum
//! volume), with their 2D building blocks (convex hull, minimum-area rectangle), and the point
//! tree that answers box and nearest-neighbour queries on a cloud.

mod convex_hull;
mod convex_hull_2d;
mod min_area_rectangle;
mod min_volume_box;
mod oriented_box;
mod pca_box;
mod point_tree;
mod quickhull;
mod symmetric_eigen;

pub use convex_hull::{ConvexHull, convex_hull};
pub use convex_hull_2d::{check_convex_hull_2d, convex_hull_2d, orient2d};
pub use min_area_rectangle::{Rectangle, min_area_rectangle, min_area_rectangle_brute_force};
pub(crate) use min_volume_box::hull_candidate_points;
pub use min_volume_box::{
    MinVolumeSearch, min_volume_box, min_volume_box_bound, min_volume_box_with,
};
pub use oriented_box::OrientedBox;
pub use pca_box::{pca_box, principal_axes};
pub use point_tree::{BoxQuery, PointTree};
pub use symmetric_eigen::{SymmetricEigen, symmetric_eigen};
