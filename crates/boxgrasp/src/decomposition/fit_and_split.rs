//! Fit-and-split (the paper's Algorithm 1, as method.md section 3 specifies it): fit a box, find
//! the cheapest cut of its points over all faces and axes, fit a box to each side, and keep the
//! split when it shrinks the volume enough; breadth-first, until no split is accepted.

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use super::best_cut::best_cut;
use super::{DecomposeParams, Fit, SplitCriterion};
use crate::error::{Error, Result};
use crate::geometry::{
    MinVolumeSearch, OrientedBox, min_volume_box_bound, min_volume_box_with, pca_box,
};
use crate::math::{Real, Vec3, lower_corner, upper_corner};

/// One leaf box of a decomposition.
#[derive(Clone, Debug, PartialEq)]
pub struct BoxNode {
    /// Index of the node in breadth-first order of the whole tree (root = 0).
    pub node_id: usize,
    /// The parent's `node_id` (`None` for the root).
    pub parent: Option<usize>,
    /// Splits from the root to this node (root = 0).
    pub depth: u32,
    /// The box fitted to this leaf's points, object frame.
    pub oriented_box: OrientedBox,
    /// Indices into the object's points held by this leaf, ascending.
    pub point_indices: Vec<u32>,
}

/// The leaves of a decomposition, in the requested order.
#[derive(Clone, Debug, PartialEq)]
pub struct Decomposition {
    /// The root box of all points.
    pub root: OrientedBox,
    /// Leaves in the chosen order; they partition the input points.
    pub leaves: Vec<BoxNode>,
}

/// The box of `points` by `fit`; `None` for no points.
pub fn fit_box(points: &[Vec3], fit: Fit) -> Option<OrientedBox> {
    fit_box_with(points, fit, &MinVolumeSearch::default())
}

/// [`fit_box`] with the min-volume fit's search settings (unused by the PCA fit).
fn fit_box_with(points: &[Vec3], fit: Fit, search: &MinVolumeSearch) -> Option<OrientedBox> {
    match fit {
        Fit::Pca => pca_box(points),
        Fit::MinVolume => min_volume_box_with(points, search),
    }
}

/// Decompose `points` into boxes; the leaves come in breadth-first order (use
/// [`order_boxes`](super::order_boxes) for another). Same input, same output.
///
/// # Errors
/// [`Error::Parameter`] for no points, a NaN or infinite coordinate, or invalid parameters.
///
/// ```
/// use boxgrasp::decomposition::{DecomposeParams, decompose};
/// use boxgrasp::math::Vec3;
/// // An L of two 30 x 5 x 5 cm bars of points: its first split separates the two bars.
/// let mut points = Vec::new();
/// for i in 0..=30 { for j in 0..=5 { for k in 0..=5 {
///     let (a, b, c) = (i as f64 * 0.01, j as f64 * 0.01, k as f64 * 0.01);
///     points.push(Vec3::new(a, b, c));
///     points.push(Vec3::new(b, a, c));
/// } } }
/// let d = decompose(&points, &DecomposeParams { max_depth: Some(1), ..Default::default() }).unwrap();
/// assert_eq!(d.leaves.len(), 2);
/// assert!(d.leaves.iter().all(|l| (l.oriented_box.volume() - 0.3 * 0.05 * 0.05).abs() < 2e-4));
/// assert_eq!(d.leaves.iter().map(|l| l.point_indices.len()).sum::<usize>(), points.len());
/// ```
pub fn decompose(points: &[Vec3], params: &DecomposeParams) -> Result<Decomposition> {
    decompose_with_search(points, params, &MinVolumeSearch::default())
}

/// [`decompose`] with the min-volume fit's search settings for every node: the scene pipeline
/// fits its noisy, one-sided clusters with a coarser search
/// ([`sensor_cluster_search`](crate::perception::sensor_cluster_search)). The default settings
/// give exactly [`decompose`].
///
/// # Errors
/// As [`decompose`].
pub fn decompose_with_search(
    points: &[Vec3],
    params: &DecomposeParams,
    search: &MinVolumeSearch,
) -> Result<Decomposition> {
    params.validate()?;
    if let Some(i) = points.iter().position(|p| !p.is_finite()) {
        return Err(Error::Parameter {
            name: "points",
            message: format!(
                "point {i} is {:?}: every coordinate must be finite (the readers drop such points)",
                points[i]
            ),
        });
    }
    let root = fit_box_with(points, params.fit, search).ok_or_else(|| Error::Parameter {
        name: "points",
        message: "no points to decompose: the object is empty".into(),
    })?;
    // Every node is split as its own task, as soon as its box is known (a level does not wait
    // for its slowest node); the tree is numbered breadth-first afterwards, so ids and leaves
    // come out the same whatever the threads.
    let grown = Mutex::new(Vec::new());
    let next_task = AtomicUsize::new(1);
    let first =
        Pending { depth: 0, oriented_box: root, indices: (0..points.len() as u32).collect() };
    rayon::scope(|scope| {
        grow(scope, Task { points, params, search, grown: &grown, next_task: &next_task }, 0, first)
    });
    let mut grown = grown.into_inner().unwrap_or_else(|e| e.into_inner());
    grown.sort_unstable_by_key(|(task, _)| *task);
    debug_assert!(grown.iter().enumerate().all(|(i, (task, _))| i == *task));
    let mut outcomes: Vec<Option<Outcome>> = grown.into_iter().map(|(_, o)| Some(o)).collect();
    // Breadth-first from the root: (task, node id, parent id).
    let mut queue = std::collections::VecDeque::from([(0, 0, None)]);
    let mut next_id = 1;
    let mut leaves = Vec::new();
    while let Some((task, node_id, parent)) = queue.pop_front() {
        match outcomes[task].take().expect("every task is reached once") {
            Outcome::Split { children } => {
                for child in children {
                    queue.push_back((child, next_id, Some(node_id)));
                    next_id += 1;
                }
            }
            Outcome::Leaf(node) => leaves.push(BoxNode {
                node_id,
                parent,
                depth: node.depth,
                oriented_box: node.oriented_box,
                point_indices: node.indices,
            }),
        }
    }
    Ok(Decomposition { root, leaves })
}

/// A side is checked against the minimum volume before its fit when its box in the parent's
/// frame is smaller than this many minimum volumes (the check is exact either way; this only
/// skips it where it cannot help).
const NEAR_MINIMUM_VOLUME: Real = 4.0;

/// A node waiting for its split decision.
struct Pending {
    depth: u32,
    oriented_box: OrientedBox,
    indices: Vec<u32>,
}

/// What became of the node of one task: a leaf, or split into the nodes of two other tasks.
enum Outcome {
    Leaf(Pending),
    Split { children: [usize; 2] },
}

/// What every task of one decomposition shares.
#[derive(Clone, Copy)]
struct Task<'a> {
    points: &'a [Vec3],
    params: &'a DecomposeParams,
    search: &'a MinVolumeSearch,
    /// The outcome of every task, by task number (in the order they finish).
    grown: &'a Mutex<Vec<(usize, Outcome)>>,
    next_task: &'a AtomicUsize,
}

/// Split the node of task `task` and start a task for each child.
fn grow<'s>(scope: &rayon::Scope<'s>, shared: Task<'s>, task: usize, node: Pending) {
    let outcome = match split(shared.points, &node, shared.params, shared.search) {
        Some(children) => {
            let ids = [0, 1].map(|_| shared.next_task.fetch_add(1, Ordering::Relaxed));
            for (&id, (oriented_box, indices)) in ids.iter().zip(children) {
                let child = Pending { depth: node.depth + 1, oriented_box, indices };
                scope.spawn(move |scope| grow(scope, shared, id, child));
            }
            Outcome::Split { children: ids }
        }
        None => Outcome::Leaf(node),
    };
    shared.grown.lock().unwrap_or_else(|e| e.into_inner()).push((task, outcome));
}

/// The two children of `node` when its best cut is accepted, `None` when it stays a leaf.
fn split(
    points: &[Vec3],
    node: &Pending,
    params: &DecomposeParams,
    search: &MinVolumeSearch,
) -> Option<[(OrientedBox, Vec<u32>); 2]> {
    if params.max_depth.is_some_and(|max| node.depth >= max) {
        return None;
    }
    let box_from_world = node.oriented_box.world_from_box.inverse();
    let local: Vec<Vec3> =
        node.indices.iter().map(|&i| box_from_world.transform_point(points[i as usize])).collect();
    let cut = best_cut(&local, params.min_points, params.cut_cost)?;
    if params.criterion == SplitCriterion::Area && cut.cost >= params.threshold * cut.face_area {
        return None;
    }
    let second_count = node.indices.len() - cut.first_count;
    let (mut first, mut second) =
        (Vec::with_capacity(cut.first_count), Vec::with_capacity(second_count));
    // Each side's box in the parent's frame, as (min, max) corners.
    let mut frame_bounds = [(Vec3::INFINITY, Vec3::NEG_INFINITY); 2];
    for (&i, p) in node.indices.iter().zip(&local) {
        let side = usize::from(p[cut.axis] > cut.value);
        if side == 0 {
            first.push(i)
        } else {
            second.push(i)
        }
        let (lo, hi) = &mut frame_bounds[side];
        (*lo, *hi) = (lower_corner(*lo, *p), upper_corner(*hi, *p));
    }
    drop(local);
    let gather =
        |indices: &[u32]| -> Vec<Vec3> { indices.iter().map(|&i| points[i as usize]).collect() };
    let (first_points, second_points) = (gather(&first), gather(&second));
    if params.fit == Fit::MinVolume && params.min_volume_m3 > 0.0 {
        // A min-volume fit never exceeds its bound, so a side whose bound is below the minimum
        // volume would be refused after its fit: refuse it now. The bound costs a PCA, so it is
        // only tried on sides whose box in the parent's frame is already near the minimum.
        let near_minimum = |(lo, hi): (Vec3, Vec3)| {
            (hi - lo).element_product() < NEAR_MINIMUM_VOLUME * params.min_volume_m3
        };
        let below_minimum = |side: &[Vec3]| {
            min_volume_box_bound(side).is_some_and(|bound| bound < params.min_volume_m3)
        };
        if (near_minimum(frame_bounds[0]) && below_minimum(&first_points))
            || (near_minimum(frame_bounds[1]) && below_minimum(&second_points))
        {
            return None;
        }
    }
    // The children are polished on the coarse grid: the fine one (for the root box's accuracy)
    // hulls up to 24k candidates, and two children at once beside the split's copies took a
    // 300k-point decomposition's peak heap from 1.6x to up to 3.6x its points.
    let search = &MinVolumeSearch { fine_grid_points: usize::MAX, ..*search };
    // The two fits are independent: run them side by side (same result whatever the threads).
    let (first_box, second_box) = rayon::join(
        || fit_box_with(&first_points, params.fit, search),
        || fit_box_with(&second_points, params.fit, search),
    );
    drop((first_points, second_points));
    let (first_box, second_box) = (first_box?, second_box?);
    let (v1, v2): (Real, Real) = (first_box.volume(), second_box.volume());
    if v1 < params.min_volume_m3 || v2 < params.min_volume_m3 {
        return None;
    }
    if params.criterion == SplitCriterion::Volume
        && v1 + v2 >= params.threshold * node.oriented_box.volume()
    {
        return None;
    }
    Some([(first_box, first), (second_box, second)])
}

/// Check that `decomposition` partitions the indices `0..point_count` and that every point lies
/// in its leaf's box grown by `tolerance`: the invariant tests and property tests share.
///
/// # Errors
/// A description of the first violation.
pub fn check_decomposition(
    points: &[Vec3],
    decomposition: &Decomposition,
    tolerance: Real,
) -> std::result::Result<(), String> {
    let mut seen = vec![false; points.len()];
    for leaf in &decomposition.leaves {
        for &i in &leaf.point_indices {
            let slot = seen
                .get_mut(i as usize)
                .ok_or(format!("leaf {} holds index {i} past the points", leaf.node_id))?;
            if *slot {
                return Err(format!("point {i} is in two leaves"));
            }
            *slot = true;
            if !leaf.oriented_box.contains(points[i as usize], tolerance) {
                return Err(format!("point {i} is outside leaf {}", leaf.node_id));
            }
        }
        let b = &leaf.oriented_box;
        if !(b.half_extents.is_finite()
            && b.center().is_finite()
            && b.half_extents.min_element() >= 0.0)
        {
            return Err(format!("leaf {} has an invalid box {b:?}", leaf.node_id));
        }
    }
    match seen.iter().position(|s| !s) {
        Some(i) => Err(format!("point {i} is in no leaf")),
        None => Ok(()),
    }
}
