//! The collision check of method.md section 7: a pose is rejected when any object point lies
//! inside any hand box, or any hand box corner lies below the support plane; in a sensor scene
//! also when a hand box enters space the camera did not see.

use std::sync::Arc;

use super::rejection::Rejection;
use crate::geometry::{BoxQuery, PointTree};
use crate::hand::HandModel;
use crate::input::Object;
use crate::math::{Pose, Vec3};

/// The space a sensor saw to be free. Object points only say where the surface is; from one
/// viewpoint the space behind it is unknown, and a hand placed there may hit what was not seen.
pub trait SeenSpace: std::fmt::Debug + Send + Sync {
    /// Whether every point of the closed box lies in space seen to be free (or on the seen
    /// surface, within the model's tolerance).
    fn contains_box(&self, query: &BoxQuery) -> bool;
}

/// Checks hand poses against one object: its points indexed once, its support plane, and the
/// hand's boxes.
#[derive(Clone, Debug)]
pub struct CollisionChecker {
    tree: PointTree,
    up: Vec3,
    support_height_m: f64,
    /// `hand_from_box` and half extents of every hand box.
    boxes: Vec<(Pose, Vec3)>,
    seen_space: Option<Arc<dyn SeenSpace>>,
    /// In a scene: some hand box, grown by this much, must hold an object point.
    reach_m: Option<f64>,
}

impl CollisionChecker {
    /// Index `points` (O(n log n)) for checks of `hand` above the plane
    /// `p.dot(up) = support_height_m`.
    pub fn new(points: &[Vec3], up: Vec3, support_height_m: f64, hand: &HandModel) -> Self {
        Self {
            tree: PointTree::new(points),
            up,
            support_height_m,
            boxes: hand.boxes.iter().map(|b| (b.hand_from_box, b.half_extents)).collect(),
            seen_space: None,
            reach_m: None,
        }
    }

    /// Also reject poses whose hand boxes leave `seen_space` ([`Rejection::UnseenSpace`]), and
    /// poses with no object point within `reach_m` of a hand box ([`Rejection::AwayFromPoints`]).
    pub fn with_seen_space(mut self, seen_space: Arc<dyn SeenSpace>, reach_m: f64) -> Self {
        self.seen_space = Some(seen_space);
        self.reach_m = Some(reach_m);
        self
    }

    /// The same checker without the seen-space test: what the object and the table alone allow.
    pub(crate) fn without_seen_space(&self) -> Self {
        Self { seen_space: None, reach_m: None, ..self.clone() }
    }

    pub(crate) fn has_seen_space(&self) -> bool {
        self.seen_space.is_some()
    }

    /// The checker for an object's points and support plane.
    pub fn for_object(object: &Object, hand: &HandModel) -> Self {
        Self::new(&object.points, object.up, object.support_height_m, hand)
    }

    /// The point index, shared with normal estimation.
    pub fn tree(&self) -> &PointTree {
        &self.tree
    }

    /// `None` when the hand at `object_from_hand` is collision-free, else why not. The support
    /// plane is tested first (it is cheap), the seen space last (it is the dearest).
    pub fn check(&self, object_from_hand: &Pose) -> Option<Rejection> {
        let hand_axes = object_from_hand.rotation_matrix();
        let queries = self.boxes.iter().map(|(hand_from_box, half)| {
            let r = hand_axes * hand_from_box.rotation_matrix();
            let center = object_from_hand.transform_point(hand_from_box.translation);
            BoxQuery::new(center, [r.x_axis, r.y_axis, r.z_axis], *half)
        });
        let queries: Vec<BoxQuery> = queries.collect();
        for q in &queries {
            let reach = q.axes[0].dot(self.up).abs() * q.half_extents.x
                + q.axes[1].dot(self.up).abs() * q.half_extents.y
                + q.axes[2].dot(self.up).abs() * q.half_extents.z;
            if q.center.dot(self.up) - reach < self.support_height_m {
                return Some(Rejection::SupportPlane);
            }
        }
        if queries.iter().any(|q| self.tree.any_inside(q)) {
            return Some(Rejection::ObjectContact);
        }
        // The distance itself: a box grown by the reach also holds points up to sqrt(3) times
        // as far at its corners, and let poses 19 mm from every point through.
        if let Some(reach) = self.reach_m
            && !queries.iter().any(|q| self.tree.any_within(q, reach))
        {
            return Some(Rejection::AwayFromPoints);
        }
        if let Some(seen) = &self.seen_space
            && !queries.iter().all(|q| seen.contains_box(q))
        {
            return Some(Rejection::UnseenSpace);
        }
        None
    }
}

/// The same check as [`CollisionChecker::check`] done the slow, obvious way: every point taken
/// into every box's frame, every box's eight corners tested against the plane. For tests.
pub fn brute_force_check(
    points: &[Vec3],
    up: Vec3,
    support_height_m: f64,
    hand: &HandModel,
    object_from_hand: &Pose,
) -> Option<Rejection> {
    let mut contact = false;
    for b in &hand.boxes {
        let object_from_box = *object_from_hand * b.hand_from_box;
        for corner in 0..8 {
            let sign = |bit: i32| if corner & bit == 0 { -1.0 } else { 1.0 };
            let local = b.half_extents * Vec3::new(sign(1), sign(2), sign(4));
            if object_from_box.transform_point(local).dot(up) < support_height_m {
                return Some(Rejection::SupportPlane);
            }
        }
        let box_from_object = object_from_box.inverse();
        contact |= points.iter().any(|p| {
            let local = box_from_object.transform_point(*p).abs();
            local.x <= b.half_extents.x
                && local.y <= b.half_extents.y
                && local.z <= b.half_extents.z
        });
    }
    contact.then_some(Rejection::ObjectContact)
}
