//! The planner: parameters, the plan it returns, and the two methods (boxes aligned and
//! collision filtered; the surface-normal baseline).

use std::collections::BTreeMap;
use std::sync::Arc;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::proposal::Sampler;
use super::variations::draw_poses_from;
use super::{
    Alignment, CollisionChecker, Proposal, Rejection, SeenSpace, XRange, align_hand,
    align_over_edges, collision_free_x_range, surface_poses,
};
use crate::decomposition::{self, BoxOrder, DecomposeParams, Decomposition};
use crate::error::{Error, Result};
use crate::geometry::OrientedBox;
use crate::hand::HandModel;
use crate::input::Object;
use crate::math::Pose;

/// One hand pose proposed for an object.
#[derive(Clone, Debug, PartialEq)]
pub struct Grasp {
    /// Index in the plan's list of grasps.
    pub id: usize,
    /// Index into the plan's list of boxes (`None` for the surface baseline).
    pub box_id: Option<usize>,
    /// The hand pose: `p_in_object = object_from_hand * p_in_hand`.
    pub object_from_hand: Pose,
    /// Translation along the hand's x from the aligned pose, metres.
    pub x_t_m: f64,
    /// Rotation about the hand's x from the aligned pose, radians.
    pub alpha_t_rad: f64,
}

/// How poses are proposed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub enum Method {
    /// Hand aligned to the decomposition's boxes, collision filtered (the paper's method).
    #[default]
    Mvbb,
    /// The paper's baseline: palm along the normal at random surface points, unfiltered.
    Surface,
}

impl Method {
    /// The name used on the command line and in output files.
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Mvbb => "mvbb",
            Method::Surface => "surface",
        }
    }
}

/// Parameters of [`plan`].
#[derive(Clone, Debug, PartialEq)]
pub struct PlanParams {
    /// The paper's box-aligned poses (`Mvbb`) or its surface-normal baseline.
    pub method: Method,
    /// How the object is split into the boxes the hand is aligned to.
    pub decompose: DecomposeParams,
    /// Which boxes come first (the first `boxes` of them get poses).
    pub order: BoxOrder,
    /// How many boxes (in order) get poses.
    pub boxes: usize,
    /// Poses wanted per box.
    pub per_box: usize,
    /// Overrides the hand's standoff, metres.
    pub standoff_m: Option<f64>,
    /// Seed of every random draw (x_t, alpha_t, surface points): the same seed, the same plan.
    pub seed: u64,
    /// Grasp exactly these boxes, by `node_id`, in this order (overrides `order` and `boxes`).
    pub box_selection: Option<Vec<usize>>,
    /// Largest |alpha_t|, radians (the authors': 40 degrees).
    pub max_alpha_rad: f64,
    /// Draws allowed per wanted pose before a box gives up (`tries_exhausted`).
    pub tries_per_pose: usize,
    /// Surface baseline: how many surface points (paper: 100).
    pub surface_points: usize,
    /// Surface baseline: rotations about the palm normal at each point (paper: 8, 45 degrees).
    pub surface_rotations: usize,
    /// Share the poses among the boxes, and draw each box's variations, by the successes of
    /// earlier rounds (mvbb only; [`Proposal`]); `None`: `per_box` each, uniformly, as the paper.
    pub proposal: Option<Arc<Proposal>>,
}

impl Default for PlanParams {
    fn default() -> Self {
        Self {
            method: Method::Mvbb,
            decompose: DecomposeParams::default(),
            order: BoxOrder::Outermost,
            boxes: 5,
            per_box: 40,
            standoff_m: None,
            seed: 0,
            box_selection: None,
            max_alpha_rad: 40f64.to_radians(),
            tries_per_pose: 25,
            surface_points: 100,
            surface_rotations: 8,
            proposal: None,
        }
    }
}

/// What happened on one box of the plan.
#[derive(Clone, Debug, PartialEq)]
pub struct BoxReport {
    /// Index into the plan's boxes (`decomposition.leaves`).
    pub box_id: usize,
    /// The box's node in the decomposition tree ([`BoxNode::node_id`](crate::decomposition::BoxNode)).
    pub node_id: usize,
    /// The hand pose aligned to the box, before variations.
    pub alignment: Alignment,
    /// Whether the hand was turned half a turn (hand x = -a1) for a longer x_t range.
    pub flipped: bool,
    /// The collision-free x_t range, `None` when the sweep found none.
    pub x_range_m: Option<(f64, f64)>,
    /// Sweep positions checked (both hand x signs).
    pub sweep_checks: usize,
    /// Poses drawn and poses kept.
    pub tries: usize,
    /// Drawn poses that passed every check and are in the plan's grasps.
    pub kept: usize,
}

/// The result of planning: the boxes (in order), the kept poses and why others were rejected.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// The method the poses were planned with.
    pub method: Method,
    /// The object's boxes, in the order they were given poses (`box_id` indexes its leaves).
    pub decomposition: Decomposition,
    /// The kept poses, box by box, in the order drawn.
    pub grasps: Vec<Grasp>,
    /// How many poses were asked for (`boxes * per_box`, or the baseline's points x rotations).
    pub poses_wanted: usize,
    /// One report per box that was given poses to find (mvbb only).
    pub box_reports: Vec<BoxReport>,
    /// Rejected or missing poses by reason ([`Rejection::as_str`]), every reason present:
    /// `object_contact`, `support_plane`, `unseen_space` and `away_from_points` count drawn poses
    /// that were rejected;
    /// `no_collision_free_range`, `no_seen_range`, `tries_exhausted` and `too_few_boxes` count
    /// wanted poses that were never made, so for mvbb `grasps + those four = poses_wanted`.
    pub rejections: BTreeMap<String, u64>,
}

impl Plan {
    /// The count of one reason.
    pub fn rejected(&self, reason: Rejection) -> u64 {
        self.rejections.get(reason.as_str()).copied().unwrap_or(0)
    }
}

/// Plan grasps of `object` with `hand`.
///
/// mvbb (the paper's method): decompose, order the boxes, align the hand to each of the first
/// `boxes` (hand x along +a1 or -a1, whichever has the longer collision-free x_t range: the box
/// fit's axis signs are arbitrary, the thumb's side is not), sweep x_t for that range and draw
/// `per_box` collision-free variations, each box with its own seeded random stream (shared
/// among the boxes and drawn around earlier successes when `params.proposal` is given).
/// surface (the baseline): unfiltered poses along the normals of random surface points, with
/// `x_t_m = alpha_t_rad = 0` and no box.
///
/// ```
/// use boxgrasp::input::{LoadOptions, UpAxis, load};
/// use boxgrasp::planning::{PlanParams, plan};
/// let mug = load("builtin:mug", &LoadOptions { up: UpAxis::Auto, ..LoadOptions::default() })
///     .unwrap()
///     .object;
/// let hand = boxgrasp::hand::load_hand("softhand-paper").unwrap();
/// let plan = plan(&mug, &hand, &PlanParams::default()).unwrap();
/// assert_eq!(plan.poses_wanted, 200);
/// assert!(!plan.grasps.is_empty());
/// ```
///
/// # Errors
/// Invalid parameters, an object smaller than the hand's finger width, a box selection naming a
/// box the decomposition does not have, or a decomposition error.
pub fn plan(object: &Object, hand: &HandModel, params: &PlanParams) -> Result<Plan> {
    validate(object, hand, params)?;
    match params.method {
        Method::Mvbb => {
            // The point index does not depend on the boxes: build it while they are found.
            let (decomposition, checker) = rayon::join(
                || decomposition::decompose(&object.points, &params.decompose),
                || CollisionChecker::for_object(object, hand),
            );
            let standoff_m = params.standoff_m.unwrap_or(hand.standoff_m);
            plan_on_boxes(object, hand, params, standoff_m, decomposition?, checker)
        }
        Method::Surface => {
            let standoff_m = params.standoff_m.unwrap_or(hand.standoff_m);
            Ok(plan_on_surface(object, params, standoff_m))
        }
    }
}

/// [`plan`]'s mvbb method on a decomposition of `object.points` made beforehand (so that
/// `simulate`, `evaluate` and benchmarks can reuse one); `params.decompose` and `params.method`
/// are not looked at. The leaves are reordered by `params.order`.
///
/// # Errors
/// As [`plan`].
pub fn plan_on_decomposition(
    object: &Object,
    hand: &HandModel,
    params: &PlanParams,
    decomposition: Decomposition,
) -> Result<Plan> {
    validate(object, hand, params)?;
    let standoff_m = params.standoff_m.unwrap_or(hand.standoff_m);
    let checker = CollisionChecker::for_object(object, hand);
    plan_on_boxes(object, hand, params, standoff_m, decomposition, checker)
}

/// [`plan_on_decomposition`] for an object seen by a sensor: poses whose hand boxes leave
/// `seen_space` are rejected as [`Rejection::UnseenSpace`]; a box whose collision-free positions
/// all leave it gets none ([`Rejection::NoSeenRange`]); a pose none of whose hand boxes comes
/// within `reach_m` of an object point is rejected as [`Rejection::AwayFromPoints`] (boxes of
/// one-sided views are grown past the points, and a hand beside the grown part holds nothing).
///
/// # Errors
/// As [`plan`].
pub fn plan_in_seen_space(
    object: &Object,
    hand: &HandModel,
    params: &PlanParams,
    decomposition: Decomposition,
    seen_space: Arc<dyn SeenSpace>,
    reach_m: f64,
) -> Result<Plan> {
    validate(object, hand, params)?;
    let standoff_m = params.standoff_m.unwrap_or(hand.standoff_m);
    let checker = CollisionChecker::for_object(object, hand).with_seen_space(seen_space, reach_m);
    plan_on_boxes(object, hand, params, standoff_m, decomposition, checker)
}

/// The most boxes, and poses per box, a plan takes (both well past any real use).
pub const MAX_BOXES: usize = 10_000;
/// See [`MAX_BOXES`]; also the most surface points of the baseline.
pub const MAX_PER_BOX: usize = 100_000;
/// The largest object planned on, metres.
pub const MAX_OBJECT_SIZE_M: f64 = 100.0;

fn validate(object: &Object, hand: &HandModel, params: &PlanParams) -> Result<()> {
    let parameter = |name, message: String| Err(Error::Parameter { name, message });
    if !(1..=MAX_BOXES).contains(&params.boxes) {
        return parameter("boxes", format!("{} must be within 1 to {MAX_BOXES}", params.boxes));
    }
    if !(1..=MAX_PER_BOX).contains(&params.per_box) {
        return parameter(
            "per_box",
            format!("{} must be within 1 to {MAX_PER_BOX}", params.per_box),
        );
    }
    if let Some(d) = params.standoff_m
        && !(d.is_finite() && d >= 0.0)
    {
        return parameter("standoff", format!("{d} must be a distance >= 0 in metres"));
    }
    if !(params.max_alpha_rad.is_finite() && params.max_alpha_rad >= 0.0) {
        return parameter("max_alpha_rad", format!("{} must be >= 0", params.max_alpha_rad));
    }
    if params.tries_per_pose == 0 {
        return parameter("tries_per_pose", "must be at least 1".into());
    }
    if !(1..=MAX_PER_BOX).contains(&params.surface_points)
        || !(1..=360).contains(&params.surface_rotations)
    {
        return parameter(
            "surface_points",
            format!("points must be within 1 to {MAX_PER_BOX} and rotations within 1 to 360"),
        );
    }
    if object.points.is_empty() {
        return Err(Error::Object {
            object: object.source.clone(),
            message: "has no points".into(),
        });
    }
    let (lo, hi) = object.bounds();
    let size_m = (hi - lo).max_element();
    // The x_t sweep goes in 1 mm steps along a box: past this, it would not end.
    if size_m > MAX_OBJECT_SIZE_M {
        return Err(Error::Planning {
            message: format!(
                "{} is {size_m:.3e} m across, larger than any object a hand grasps (at most \
                 {MAX_OBJECT_SIZE_M} m): check the object's units (--units)",
                object.source
            ),
        });
    }
    if size_m < hand.finger_width_m {
        return Err(Error::Planning {
            message: format!(
                "{} is {:.1} mm across, smaller than the finger width of {} ({:.1} mm): check \
                 the object's units (--units), or use a smaller hand",
                object.source,
                size_m * 1e3,
                hand.name,
                hand.finger_width_m * 1e3
            ),
        });
    }
    Ok(())
}

fn empty_rejections() -> BTreeMap<String, u64> {
    Rejection::ALL.iter().map(|r| (r.as_str().to_string(), 0)).collect()
}

fn plan_on_boxes(
    object: &Object,
    hand: &HandModel,
    params: &PlanParams,
    standoff_m: f64,
    mut decomposition: Decomposition,
    checker: CollisionChecker,
) -> Result<Plan> {
    let center = object.center();
    let box_count = decomposition::select_boxes(
        &mut decomposition,
        params.order,
        params.box_selection.as_deref(),
        params.boxes,
        (center, object.up),
    )?;
    let mut rejections = empty_rejections();
    let mut count = |reason: Rejection, n: u64| *rejections.get_mut(reason.as_str()).unwrap() += n;
    let mut grasps = Vec::new();
    let mut box_reports = Vec::new();
    let per_box = params.per_box;
    let checks = |r: &std::result::Result<XRange, usize>| match r {
        Ok(r) => r.checks,
        Err(checks) => *checks,
    };
    // First every box's alignment and collision-free range, then its draws.
    let mut swept = Vec::new();
    for (box_id, leaf) in decomposition.leaves.iter().enumerate().take(box_count) {
        // A thin box on edge: over the first edge, nearest to up, that has room for the hand.
        let mut sweep_checks = 0;
        let mut over_edge = None;
        if let Some(thin) = &hand.thin_boxes {
            for alignment in
                align_over_edges(&leaf.oriented_box, object.up, center, standoff_m, thin)
            {
                let range = collision_free_x_range(
                    &checker,
                    &alignment.object_from_hand,
                    alignment.half_length_m,
                );
                sweep_checks += checks(&range);
                if range.is_ok() {
                    over_edge = Some((alignment, range));
                    break;
                }
            }
        }
        // Otherwise hand x = a1 or -a1 (the thumb on one side of the box or the other): the one
        // with the longer collision-free x_t range, a1 on a tie.
        let (alignment, range, flipped) = match over_edge {
            Some((alignment, range)) => (alignment, range, false),
            None => {
                let a1 = align_hand(&leaf.oriented_box, object.up, center, standoff_m);
                let candidates = [a1, a1.flipped()].map(|alignment| {
                    let range = collision_free_x_range(
                        &checker,
                        &alignment.object_from_hand,
                        a1.half_length_m,
                    );
                    (alignment, range)
                });
                let length = |r: &std::result::Result<XRange, usize>| {
                    r.as_ref().map_or(-1.0, |r| r.max_m - r.min_m)
                };
                let flipped = length(&candidates[1].1) > length(&candidates[0].1);
                sweep_checks += candidates.iter().map(|(_, r)| checks(r)).sum::<usize>();
                let [(alignment, range), _] =
                    if flipped { [candidates[1], candidates[0]] } else { candidates };
                (alignment, range, flipped)
            }
        };
        let aligned = alignment.object_from_hand;
        let report = BoxReport {
            box_id,
            node_id: leaf.node_id,
            alignment,
            flipped,
            x_range_m: None,
            sweep_checks,
            tries: 0,
            kept: 0,
        };
        // In a scene, say whether the sweep failed on the object and table or only on what the
        // camera did not see.
        let unseen_only = range.is_err()
            && checker.has_seen_space()
            && collision_free_x_range(
                &checker.without_seen_space(),
                &aligned,
                alignment.half_length_m,
            )
            .is_ok();
        swept.push((report, aligned, range, unseen_only));
    }
    // How many poses each box gets: `per_box` each, or, refined, the boxes with a range share
    // their poses by how likely each is the best (Thompson sampling on earlier rounds' counts).
    let node_ids: Vec<Option<usize>> =
        swept.iter().map(|(report, _, range, _)| range.is_ok().then_some(report.node_id)).collect();
    let wanted = match &params.proposal {
        Some(p) => p.allocation(&node_ids, per_box, params.seed),
        None => vec![per_box; node_ids.len()],
    };
    for ((mut report, aligned, range, unseen_only), wanted) in swept.into_iter().zip(wanted) {
        let box_id = report.box_id;
        match range {
            Err(_) if unseen_only => count(Rejection::NoSeenRange, per_box as u64),
            Err(_) => count(Rejection::NoCollisionFreeRange, per_box as u64),
            Ok(range) => {
                report.x_range_m = Some((range.min_m, range.max_m));
                // One stream per box and round: a box's poses do not depend on how many tries
                // others took, and each refined round draws new ones.
                let round = params.proposal.as_ref().map_or(0, |p| p.rounds);
                let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
                rng.set_stream(box_id as u64 | (u64::from(round) << 32));
                let sampler = match &params.proposal {
                    Some(p) => p.sampler(report.node_id, &range, params.max_alpha_rad),
                    None => Sampler::uniform(&range, params.max_alpha_rad),
                };
                let max_tries = wanted.saturating_mul(params.tries_per_pose);
                let draws =
                    draw_poses_from(&checker, &aligned, &sampler, (wanted, max_tries), &mut rng);
                count(Rejection::ObjectContact, draws.object_contact);
                count(Rejection::SupportPlane, draws.support_plane);
                count(Rejection::UnseenSpace, draws.unseen_space);
                count(Rejection::AwayFromPoints, draws.away_from_points);
                count(Rejection::TriesExhausted, (wanted - draws.poses.len()) as u64);
                report.tries = draws.tries;
                report.kept = draws.poses.len();
                for (object_from_hand, x_t_m, alpha_t_rad) in draws.poses {
                    let id = grasps.len();
                    grasps.push(Grasp {
                        id,
                        box_id: Some(box_id),
                        object_from_hand,
                        x_t_m,
                        alpha_t_rad,
                    });
                }
            }
        }
        box_reports.push(report);
    }
    let missing_boxes = box_count.saturating_sub(decomposition.leaves.len());
    count(Rejection::TooFewBoxes, (missing_boxes * per_box) as u64);
    Ok(Plan {
        method: Method::Mvbb,
        decomposition,
        grasps,
        poses_wanted: box_count * per_box,
        box_reports,
        rejections,
    })
}

/// The baseline looks at no hand box: it does no collision filtering.
fn plan_on_surface(object: &Object, params: &PlanParams, standoff_m: f64) -> Plan {
    let poses = surface_poses(
        object,
        params.surface_points,
        params.surface_rotations,
        standoff_m,
        params.seed,
    );
    let root = OrientedBox::axis_aligned(&object.points).expect("validated: the object has points");
    Plan {
        method: Method::Surface,
        decomposition: Decomposition { root, leaves: Vec::new() },
        grasps: poses
            .into_iter()
            .enumerate()
            .map(|(id, object_from_hand)| Grasp {
                id,
                box_id: None,
                object_from_hand,
                x_t_m: 0.0,
                alpha_t_rad: 0.0,
            })
            .collect(),
        poses_wanted: params.surface_points * params.surface_rotations,
        box_reports: Vec::new(),
        rejections: empty_rejections(),
    }
}
