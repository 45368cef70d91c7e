//! Sensor scenes: what a depth camera sees of objects on a table, turned into objects the
//! planner can take. The steps, one file each: read the cloud and the camera pose
//! ([`SensorCloud`]), clean it ([`clean`]), find the support plane ([`find_support_plane`]),
//! cluster what stands on it ([`euclidean_clusters`]), model the space the camera saw free
//! ([`DepthImage`]), and deepen the one-sided boxes ([`extend_away_from_camera`]). [`synthetic`]
//! renders such scenes from meshes, for tests and benchmarks.

mod cell_grid;
pub mod clean;
mod cluster_fit;
mod clusters;
mod one_sided;
mod scene;
mod seen_space;
mod sensor_cloud;
mod support_plane;
pub mod synthetic;

pub use cluster_fit::sensor_cluster_search;
pub use clusters::euclidean_clusters;
pub use one_sided::extend_away_from_camera;
pub use scene::{
    Cluster, ClusterKind, ObjectChoice, OneSided, Scene, SceneCounts, SceneParams, analyse_scene,
};
pub use seen_space::DepthImage;
pub use sensor_cloud::{MAX_SCENE_EXTENT_M, SensorCloud, parse_pose_xyz_qxyzw};
pub use support_plane::{Plane, PlaneSearch, SupportPlane, find_support_plane};
