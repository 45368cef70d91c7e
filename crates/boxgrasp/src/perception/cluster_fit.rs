//! The min-volume search a sensor cluster's boxes are fitted with. A cluster is a few thousand
//! noisy points (1-2 mm of depth noise, 5 mm voxels) of one side of an object; polishing its box
//! direction from several starts buys little its noise does not undo, and it was most of a
//! frame's decomposition.

use crate::geometry::MinVolumeSearch;

/// The defaults with one polish start instead of three, and a small hull's spread directions
/// (most nodes of a cluster's decomposition have hulls of 20-60 vertices) tried in the coarse
/// search instead of polished from: one polish a node instead of four. On the 665 clusters and
/// half-clusters of the built-ins' scenes from 8 cameras at 320x240, the root boxes came out
/// 0.05% larger on average than with the defaults, at worst 1.9%, in a quarter of the time; the
/// decompositions of the 95 object clusters took a third of the time of one start alone and
/// kept its leaf count in 82 (BENCHMARKS.md, "Sensor scenes").
pub fn sensor_cluster_search() -> MinVolumeSearch {
    MinVolumeSearch { polish_starts: 1, small_hull_starts: 0, ..MinVolumeSearch::default() }
}
