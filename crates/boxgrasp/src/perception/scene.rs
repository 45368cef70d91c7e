//! The scene pipeline: a sensor cloud in, the support plane, the clusters on it and the seen
//! space out; then, per chosen cluster, an object and a plan that stays in seen space.

use std::sync::Arc;

use crate::decomposition;
use crate::error::{Error, Result};
use crate::hand::HandModel;
use crate::input::Object;
use crate::math::{Pose, Vec3};
use crate::perception::{
    DepthImage, Plane, PlaneSearch, SensorCloud, SupportPlane, clean, euclidean_clusters,
    extend_away_from_camera, find_support_plane, sensor_cluster_search,
};
use crate::planning::{self, Plan, PlanParams, SeenSpace};

/// In a scene, a kept pose has a hand box within this of a seen point of its object, metres.
pub const MAX_GAP_TO_POINTS_M: f64 = 0.015;

/// How a scene is cleaned and split. Lengths in metres, in the cloud's frame.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneParams {
    /// Keep only the points in this axis-aligned box `(min, max)`.
    pub crop: Option<(Vec3, Vec3)>,
    /// Keep only the points at these depths (camera z).
    pub depth_range_m: Option<(f64, f64)>,
    /// Voxel side of the downsampling (0: none).
    pub voxel_m: f64,
    /// Statistical outlier removal: neighbours looked at, and standard deviations allowed.
    pub outlier_neighbours: usize,
    /// A point goes when its mean neighbour distance is more than this many standard
    /// deviations above the cloud's mean.
    pub outlier_std_ratio: f64,
    /// Distance within which points belong to the support plane.
    pub plane_threshold_m: f64,
    /// RANSAC hypotheses drawn for the support plane.
    pub plane_iterations: usize,
    /// The expected up direction; `None`: the world's +z when the world is known, else the
    /// camera's -y (an optical frame's y points down the image).
    pub up_hint: Option<Vec3>,
    /// The most the support may tilt from the expected up, radians.
    pub max_tilt_rad: f64,
    /// Points closer than this are in one cluster.
    pub cluster_tolerance_m: f64,
    /// Smaller clusters are noise.
    pub min_cluster_points: usize,
    /// Larger clusters (a wall, a shelf) are not objects to grasp.
    pub max_object_size_m: f64,
    /// A cluster whose lowest point is higher above the support does not stand on it.
    pub max_gap_to_support_m: f64,
    /// A hand box may reach this far behind the seen surface (depth noise).
    pub unseen_margin_m: f64,
    /// Seed of the RANSAC draws: the same seed, the same support and clusters.
    pub seed: u64,
}

impl Default for SceneParams {
    fn default() -> Self {
        Self {
            crop: None,
            depth_range_m: None,
            voxel_m: 0.005,
            outlier_neighbours: 8,
            outlier_std_ratio: 2.0,
            plane_threshold_m: 0.01,
            plane_iterations: 300,
            up_hint: None,
            max_tilt_rad: 45f64.to_radians(),
            cluster_tolerance_m: 0.025,
            min_cluster_points: 30,
            max_object_size_m: 0.5,
            max_gap_to_support_m: 0.05,
            unseen_margin_m: 0.01,
            seed: 0,
        }
    }
}

/// What a cluster is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum ClusterKind {
    /// An object standing on the support: planned on.
    Object,
    /// Larger than [`SceneParams::max_object_size_m`]: structure, not an object.
    TooLarge,
    /// Its lowest point is above [`SceneParams::max_gap_to_support_m`]: it does not stand on
    /// the support (a shelf above, a hanging cable).
    NotOnSupport,
}

/// A group of points standing on the support.
#[derive(Clone, Debug, PartialEq)]
pub struct Cluster {
    /// Its index in [`Scene::clusters`] (nearest to the camera first).
    pub id: usize,
    /// Its points, cloud frame, metres (downsampled and cleaned).
    pub points: Vec<Vec3>,
    /// Mean of its points, cloud frame, metres.
    pub centroid: Vec3,
    /// Axis-aligned extent in the cloud's frame, metres.
    pub size_m: Vec3,
    /// Height of its highest point above the support, metres.
    pub height_m: f64,
    /// From the camera to its centroid, metres.
    pub distance_m: f64,
    /// Whether it is planned on, and if not why.
    pub kind: ClusterKind,
}

/// How many points each step kept.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SceneCounts {
    /// In the cloud.
    pub points: usize,
    /// Finite.
    pub finite: usize,
    /// After the crop.
    pub cropped: usize,
    /// After downsampling.
    pub downsampled: usize,
    /// On the support plane.
    pub support_inliers: usize,
    /// Above it.
    pub above_support: usize,
    /// Removed as outliers.
    pub outliers_removed: usize,
}

/// A scene taken apart.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The cloud file as the user named it.
    pub source: String,
    /// How many points each step kept.
    pub counts: SceneCounts,
    /// The table (or shelf) the clusters stand on, cloud frame.
    pub support: SupportPlane,
    /// The downsampled points within the threshold of the support plane (for display).
    pub support_points: Vec<Vec3>,
    /// Nearest to the camera first.
    pub clusters: Vec<Cluster>,
    /// The space the camera saw free, which the planner keeps hand boxes in.
    pub seen_space: Arc<DepthImage>,
    /// Whether the seen space came from the organised image (else a projection of the points).
    pub seen_space_organised: bool,
    /// The camera (an optical frame: z forward, x right, y down) in the cloud's frame.
    pub cloud_from_camera: Pose,
    /// The world in the cloud's frame, when known (as [`SensorCloud::cloud_from_world`](crate::perception::SensorCloud)).
    pub cloud_from_world: Option<Pose>,
}

/// Which clusters to plan on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ObjectChoice {
    /// The object nearest the camera (the default: what a robot reaches first).
    Nearest,
    /// The object with the most points.
    Largest,
    /// Every object.
    All,
    /// The cluster with this id.
    Id(usize),
}

impl std::str::FromStr for ObjectChoice {
    type Err = String;

    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s.trim() {
            "nearest" => Ok(Self::Nearest),
            "largest" => Ok(Self::Largest),
            "all" => Ok(Self::All),
            n => n.parse().map(Self::Id).map_err(|_| {
                format!("`{s}` is not an object choice: use nearest, largest, all or a cluster id")
            }),
        }
    }
}

/// How the boxes of one-sided views are treated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum OneSided {
    /// Grown away from the camera ([`extend_away_from_camera`]).
    Extend,
    /// As fitted to the seen points (the default: in the physics trial on the true objects,
    /// grown boxes held no more often; BENCHMARKS.md, "Sensor scenes").
    #[default]
    AsSeen,
}

/// Clean `cloud`, find its support plane, cluster what stands on it and model its seen space.
///
/// # Errors
/// A crop that leaves nothing, no support plane near the expected up, nothing on the support,
/// no cluster of [`SceneParams::min_cluster_points`].
pub fn analyse_scene(cloud: &SensorCloud, params: &SceneParams) -> Result<Scene> {
    let fail = |message: String| Error::Scene { scene: cloud.source.clone(), message };
    check_params(params).map_err(fail)?;
    let mut counts = SceneCounts {
        points: cloud.points.len(),
        finite: cloud.finite_count(),
        ..SceneCounts::default()
    };
    // The seen space needs only the cloud as the camera returned it: it is built beside the
    // cleaning and splitting, in parallel. A crop that leaves nothing is reported first.
    let (seen_space, split) = rayon::join(
        || seen_space(cloud, params.unseen_margin_m),
        || {
            let cropped = crop(cloud, params, &mut counts).map_err(fail)?;
            Ok(support_and_clusters(&cropped, cloud, params, counts))
        },
    );
    let split = split?;
    let (seen_space, seen_space_organised) = seen_space?;
    let (support, support_points, clusters, counts) = split?;
    Ok(Scene {
        source: cloud.source.clone(),
        counts,
        support,
        support_points,
        clusters,
        seen_space: Arc::new(seen_space),
        seen_space_organised,
        cloud_from_camera: cloud.cloud_from_camera,
        cloud_from_world: cloud.cloud_from_world,
    })
}

/// The finite points in the crop box and depth range, or why none is left.
fn crop(
    cloud: &SensorCloud,
    params: &SceneParams,
    counts: &mut SceneCounts,
) -> std::result::Result<Vec<Vec3>, String> {
    let camera_from_cloud = cloud.cloud_from_camera.inverse();
    let cropped = clean::crop(&cloud.points, params.crop, params.depth_range_m, |p| {
        camera_from_cloud.transform_point(p).z
    });
    counts.cropped = cropped.len();
    if cropped.is_empty() {
        return Err(format!(
            "the crop leaves no point of the {} finite ones: check --crop (cloud frame, metres) \
             and --depth-range (camera z, metres)",
            counts.finite
        ));
    }
    Ok(cropped)
}

/// The space the camera saw free, from every point it returned (before any is dropped): the
/// organised image when the cloud is one, else a projection of the points; and which it was.
fn seen_space(cloud: &SensorCloud, margin_m: f64) -> Result<(DepthImage, bool)> {
    let (mut image, organised) = match cloud
        .organised
        .and_then(|size| DepthImage::from_organised(&cloud.points, size, &cloud.cloud_from_camera))
    {
        Some(image) => (image, true),
        None => (
            DepthImage::from_unorganised(&cloud.points, &cloud.cloud_from_camera, &cloud.source)?,
            false,
        ),
    };
    image.margin_m = margin_m;
    Ok((image, organised))
}

/// Downsample, find the support plane, and cluster what stands on it, counting what each step
/// kept.
fn support_and_clusters(
    cropped: &[Vec3],
    cloud: &SensorCloud,
    params: &SceneParams,
    mut counts: SceneCounts,
) -> Result<(SupportPlane, Vec<Vec3>, Vec<Cluster>, SceneCounts)> {
    let fail = |message: String| Error::Scene { scene: cloud.source.clone(), message };
    let eye = cloud.camera_center();
    let points = clean::voxel_downsample(cropped, params.voxel_m);
    counts.downsampled = points.len();
    let up_hint = params.up_hint.unwrap_or_else(|| match cloud.cloud_from_world {
        Some(cloud_from_world) => cloud_from_world.transform_vector(Vec3::Z),
        None => cloud.cloud_from_camera.transform_vector(Vec3::NEG_Y),
    });
    let search = PlaneSearch {
        threshold_m: params.plane_threshold_m,
        iterations: params.plane_iterations,
        up_hint,
        max_tilt_rad: params.max_tilt_rad,
        seed: params.seed,
    };
    let min_inliers = (points.len() / 10).max(50);
    let no_plane = || {
        fail(format!(
            "no support plane: no plane within {:.0} degrees of up ({:.2}, {:.2}, {:.2}, cloud \
             frame) holds {min_inliers} of the {} points; give the table's up direction with \
             --up X,Y,Z, or --crop to the table",
            params.max_tilt_rad.to_degrees(),
            up_hint.x,
            up_hint.y,
            up_hint.z,
            points.len()
        ))
    };
    let support = find_support_plane(&points, eye, &search).ok_or_else(no_plane)?;
    if support.inliers < min_inliers {
        return Err(no_plane());
    }
    counts.support_inliers = support.inliers;
    let plane = support.plane;
    let above: Vec<Vec3> =
        points.iter().copied().filter(|p| plane.height(*p) > params.plane_threshold_m).collect();
    counts.above_support = above.len();
    let support_points: Vec<Vec3> = points
        .iter()
        .copied()
        .filter(|p| plane.height(*p).abs() <= params.plane_threshold_m)
        .collect();
    if above.is_empty() {
        return Err(fail(format!(
            "nothing stands on the support plane: all {} points lie on or below it",
            points.len()
        )));
    }
    let kept = clean::remove_statistical_outliers(
        &above,
        params.outlier_neighbours,
        params.outlier_std_ratio,
        outlier_radius(params),
    );
    counts.outliers_removed = above.len() - kept.len();
    let groups = euclidean_clusters(&kept, params.cluster_tolerance_m, params.min_cluster_points);
    if groups.is_empty() {
        return Err(fail(format!(
            "no object on the support: the {} points on it form no cluster of {} points or more \
             (points closer than {} m joined); lower --min-cluster-points or check the crop",
            kept.len(),
            params.min_cluster_points,
            params.cluster_tolerance_m
        )));
    }
    let mut clusters: Vec<Cluster> = groups
        .iter()
        .map(|g| cluster(g.iter().map(|&i| kept[i as usize]).collect(), eye, &plane, params))
        .collect();
    clusters.sort_by(|a, b| a.distance_m.total_cmp(&b.distance_m));
    for (id, c) in clusters.iter_mut().enumerate() {
        c.id = id;
    }
    Ok((support, support_points, clusters, counts))
}

/// Neighbours for the outlier statistic are searched within two voxels (where a surface's
/// nearest 8 lie), or the cluster tolerance when there is no downsampling.
fn outlier_radius(params: &SceneParams) -> f64 {
    if params.voxel_m > 0.0 { 2.0 * params.voxel_m } else { params.cluster_tolerance_m }
}

fn check_params(p: &SceneParams) -> std::result::Result<(), String> {
    let positive = [
        ("plane threshold", p.plane_threshold_m),
        ("cluster tolerance", p.cluster_tolerance_m),
        ("largest object size", p.max_object_size_m),
    ];
    for (name, value) in positive {
        if !(value.is_finite() && value > 0.0) {
            return Err(format!("the {name} must be a positive length in metres, not {value}"));
        }
    }
    let length = |v: f64| v.is_finite() && v >= 0.0;
    if !(length(p.voxel_m) && length(p.unseen_margin_m)) {
        return Err("the voxel size and the unseen margin must be lengths >= 0 in metres".into());
    }
    if p.plane_iterations == 0 || p.plane_iterations > 1_000_000 {
        return Err(format!(
            "plane iterations must be within 1 to 1000000, not {}",
            p.plane_iterations
        ));
    }
    if let Some((lo, hi)) = p.crop
        && !(lo.is_finite() && hi.is_finite() && lo.cmple(hi).all())
    {
        return Err("the crop box needs finite corners with min <= max on every axis".into());
    }
    if let Some((near, far)) = p.depth_range_m
        && !(near.is_finite() && far.is_finite() && near <= far)
    {
        return Err("the depth range needs finite NEAR <= FAR".into());
    }
    Ok(())
}

fn cluster(points: Vec<Vec3>, eye: Vec3, plane: &Plane, params: &SceneParams) -> Cluster {
    let centroid = points.iter().copied().sum::<Vec3>() / points.len() as f64;
    let (lo, hi) =
        points.iter().fold((points[0], points[0]), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    let (low, high) = points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
        let z = plane.height(*p);
        (l.min(z), h.max(z))
    });
    let size_m = hi - lo;
    let kind = if size_m.max_element() > params.max_object_size_m {
        ClusterKind::TooLarge
    } else if low > params.max_gap_to_support_m {
        ClusterKind::NotOnSupport
    } else {
        ClusterKind::Object
    };
    Cluster {
        id: 0,
        points,
        centroid,
        size_m,
        height_m: high,
        distance_m: (centroid - eye).length(),
        kind,
    }
}

impl Scene {
    /// The ids of the clusters `choice` names.
    ///
    /// # Errors
    /// No cluster is an object; an id that is not a cluster's, or names one that is not an
    /// object.
    pub fn choose(&self, choice: ObjectChoice) -> Result<Vec<usize>> {
        let fail = |message: String| Error::Scene { scene: self.source.clone(), message };
        let objects: Vec<&Cluster> =
            self.clusters.iter().filter(|c| c.kind == ClusterKind::Object).collect();
        if objects.is_empty() && !matches!(choice, ObjectChoice::Id(_)) {
            return Err(fail(format!(
                "none of the {} clusters is an object to grasp (each is larger than the largest \
                 object size or does not stand on the support)",
                self.clusters.len()
            )));
        }
        Ok(match choice {
            ObjectChoice::Nearest => vec![objects[0].id],
            ObjectChoice::Largest => {
                vec![
                    objects
                        .iter()
                        .max_by_key(|c| (c.points.len(), std::cmp::Reverse(c.id)))
                        .map_or(0, |c| c.id),
                ]
            }
            ObjectChoice::All => objects.iter().map(|c| c.id).collect(),
            ObjectChoice::Id(id) => match self.clusters.get(id) {
                None => {
                    return Err(fail(format!(
                        "there is no cluster {id}: the scene has clusters 0 to {}",
                        self.clusters.len() - 1
                    )));
                }
                Some(c) if c.kind != ClusterKind::Object => {
                    return Err(fail(format!(
                        "cluster {id} is not an object to grasp ({:?})",
                        c.kind
                    )));
                }
                Some(_) => vec![id],
            },
        })
    }

    /// Cluster `id` as an object: its points, the support's normal as up and the support plane.
    pub fn object(&self, id: usize) -> Object {
        let plane = self.support.plane;
        Object {
            source: format!("{}#cluster{id}", self.source),
            points: self.clusters[id].points.clone(),
            mesh: None,
            up: plane.normal,
            support_height_m: plane.offset_m,
        }
    }

    /// Plan grasps of cluster `id`: decompose it (the min-volume fit with
    /// [`sensor_cluster_search`]), deepen its boxes as `one_sided` says, and keep
    /// only poses in seen space unless `allow_unseen`.
    ///
    /// # Errors
    /// As [`planning::plan`].
    pub fn plan(
        &self,
        id: usize,
        hand: &HandModel,
        params: &PlanParams,
        one_sided: OneSided,
        allow_unseen: bool,
    ) -> Result<(Object, Plan)> {
        let object = self.object(id);
        let mut boxes = decomposition::decompose_with_search(
            &object.points,
            &params.decompose,
            &sensor_cluster_search(),
        )?;
        if one_sided == OneSided::Extend {
            let eye = self.cloud_from_camera.translation;
            for leaf in &mut boxes.leaves {
                leaf.oriented_box =
                    extend_away_from_camera(&leaf.oriented_box, eye, &self.support.plane);
            }
        }
        let plan = if allow_unseen {
            planning::plan_on_decomposition(&object, hand, params, boxes)?
        } else {
            let seen: Arc<dyn SeenSpace> = self.seen_space.clone();
            planning::plan_in_seen_space(&object, hand, params, boxes, seen, MAX_GAP_TO_POINTS_M)?
        };
        Ok((object, plan))
    }
}
