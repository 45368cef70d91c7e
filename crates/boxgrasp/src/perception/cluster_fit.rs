//! The min-volume search a sensor cluster's boxes are fitted with. A cluster is a few thousand
//! noisy points (1-2 mm of depth noise, 5 mm voxels) of one side of an object; polishing its box
//! direction from three starts buys little its noise does not undo, and it was most of a
//! frame's decomposition.

use crate::geometry::MinVolumeSearch;

/// The defaults with one polish start instead of three. On the 665 clusters and half-clusters
/// of the built-ins' scenes from 8 cameras at 320x240, the root boxes came out 0.011% larger on
/// average than with the defaults, at worst 0.85%, in half the time; the decompositions of the
/// 95 object clusters kept their leaf count in 87 (BENCHMARKS.md, "Sensor scenes").
pub fn sensor_cluster_search() -> MinVolumeSearch {
    MinVolumeSearch { polish_starts: 1, ..MinVolumeSearch::default() }
}
