//! The plain scene every figure and 3D file is drawn from: points, ordered boxes, the hand's
//! boxes and the hand poses, in the object frame (metres).

use std::collections::HashSet;

use boxgrasp::decomposition::{BoxNode, Decomposition};
use boxgrasp::geometry::OrientedBox;
use boxgrasp::hand::{HandBox, HandModel};
use boxgrasp::input::Object;
use boxgrasp::math::{Pose, Vec3};
use boxgrasp::output::{BoxRecord, GraspRecord, PlanFile};
use boxgrasp::planning::Plan;

use crate::error::{Error, Result};
use crate::outcomes::{Outcome, PoseOutcomes};

/// One box of the decomposition, in grasp order.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneBox {
    /// Position in the grasp order (0 = grasped first); picks the box's colour.
    pub id: usize,
    /// The box in the object frame.
    pub oriented_box: OrientedBox,
    /// Drawn highlighted: the boxes the planner put hand poses on (or the first box).
    pub selected: bool,
}

/// One hand pose.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenePose {
    /// The grasp id of the grasps file.
    pub id: usize,
    /// The box it was aligned to ([`SceneBox::id`]); `None` for a surface-baseline pose.
    pub box_id: Option<usize>,
    /// `p_in_object = object_from_hand * p_in_hand`.
    pub object_from_hand: Pose,
    /// The trial outcome, when results were given.
    pub outcome: Option<Outcome>,
    /// The boxes this pose draws instead of the scene's [`Scene::hand_boxes`], hand frame: the
    /// hand as a trial left it (closed), when the results say.
    pub hand_boxes: Option<Vec<HandBox>>,
}

/// Everything a figure or a scene file shows, in the object frame, metres.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Shown in figure titles and as the glTF scene name (usually the object source).
    pub title: String,
    /// The object's points, object frame, metres.
    pub points: Vec<Vec3>,
    /// Unit vector pointing up in the object frame; views keep it vertical.
    pub up: Vec3,
    /// The decomposition's boxes, in grasp order.
    pub boxes: Vec<SceneBox>,
    /// The hand's name, for the legend.
    pub hand_name: String,
    /// The open hand's boxes in the hand frame (collision boxes or links): what each pose
    /// draws unless it has its own.
    pub hand_boxes: Vec<HandBox>,
    /// The hand poses to draw, each as the hand's boxes placed at the pose.
    pub poses: Vec<ScenePose>,
    /// Named groups of points shown around the object, light and unshaded: a sensor scene's
    /// support plane first, then its other clusters. Under the object in figures, nodes in
    /// scene files.
    pub context: Vec<(String, Vec<Vec3>)>,
}

impl Scene {
    /// An empty scene (z up) titled `title`, to fill field by field.
    pub fn empty(title: &str) -> Self {
        Self {
            title: title.to_string(),
            points: Vec::new(),
            up: Vec3::Z,
            boxes: Vec::new(),
            hand_name: String::new(),
            hand_boxes: Vec::new(),
            poses: Vec::new(),
            context: Vec::new(),
        }
    }

    /// A scene of the object's points alone.
    pub fn of_object(object: &Object) -> Self {
        Self { points: object.points.clone(), up: object.up, ..Self::empty(&object.source) }
    }

    /// Add decomposition leaves in the given (grasp) order; the first `selected` are highlighted.
    pub fn with_box_nodes(mut self, leaves: &[BoxNode], selected: usize) -> Self {
        self.boxes = leaves
            .iter()
            .enumerate()
            .map(|(id, node)| SceneBox {
                id,
                oriented_box: node.oriented_box,
                selected: id < selected,
            })
            .collect();
        self
    }

    /// A scene of `object` and its decomposition (leaves in grasp order, the first selected).
    pub fn from_decomposition(object: &Object, decomposition: &Decomposition) -> Self {
        Self::of_object(object).with_box_nodes(&decomposition.leaves, 1)
    }

    /// A scene of a plan made in memory: its boxes (in order) and poses drawn as `hand`'s
    /// boxes; boxes that carry grasps are highlighted (the first box when there are none).
    pub fn from_plan(object: &Object, plan: &Plan, hand: &HandModel) -> Self {
        let mut scene = Self::from_decomposition(object, &plan.decomposition);
        scene.poses = plan
            .grasps
            .iter()
            .map(|g| ScenePose {
                id: g.id,
                box_id: g.box_id,
                object_from_hand: g.object_from_hand,
                outcome: None,
                hand_boxes: None,
            })
            .collect();
        scene.select_boxes_with_poses();
        scene.hand_name = hand.name.clone();
        scene.hand_boxes = hand.boxes.clone();
        scene
    }

    /// Highlight the boxes that carry poses, or the first box when none does.
    fn select_boxes_with_poses(&mut self) {
        let with_poses: HashSet<usize> = self.poses.iter().filter_map(|p| p.box_id).collect();
        for b in &mut self.boxes {
            b.selected = with_poses.contains(&b.id);
        }
        if !self.boxes.iter().any(|b| b.selected)
            && let Some(first) = self.boxes.first_mut()
        {
            first.selected = true;
        }
    }

    /// Keep at most `max` poses, evenly spread over the list (the first always kept), so that
    /// a crowded figure stays readable.
    pub fn thin_poses(&mut self, max: usize) {
        let n = self.poses.len();
        if n <= max {
            return;
        }
        let keep: Vec<usize> = (0..max).map(|i| i * n / max).collect();
        let mut index = 0;
        self.poses.retain(|_| {
            let kept = keep.binary_search(&index).is_ok();
            index += 1;
            kept
        });
    }

    /// A scene of `object` with the boxes and grasps of a plan file, poses drawn as `hand`'s
    /// boxes. Boxes that carry grasps are highlighted (the first box when there are none).
    ///
    /// # Errors
    /// The plan file was made from another object (fingerprint differs), a grasp names a box
    /// that is not in the file, or a rotation or quaternion in the file is not a rotation.
    pub fn from_plan_file(object: &Object, plan: &PlanFile, hand: &HandModel) -> Result<Self> {
        plan.object.check_same_object(object, "the grasps file")?;
        let boxes = plan.boxes.iter().map(scene_box).collect::<Result<Vec<_>>>()?;
        let box_ids: HashSet<usize> = boxes.iter().map(|b| b.id).collect();
        let mut poses = Vec::with_capacity(plan.grasps.len());
        for grasp in &plan.grasps {
            if let Some(box_id) = grasp.box_id
                && !box_ids.contains(&box_id)
            {
                return Err(Error::Input {
                    message: format!(
                        "grasp {} is on box {box_id}, which the grasps file does not list",
                        grasp.id
                    ),
                });
            }
            poses.push(scene_pose(grasp)?);
        }
        let mut scene = Self {
            boxes,
            hand_name: hand.name.clone(),
            hand_boxes: hand.boxes.clone(),
            poses,
            ..Self::of_object(object)
        };
        scene.select_boxes_with_poses();
        Ok(scene)
    }

    /// Colour the poses by trial outcome.
    ///
    /// # Errors
    /// An outcome names a pose id that is not among the scene's poses (the results belong to
    /// another grasps file); the scene is left unchanged.
    pub fn apply_outcomes(&mut self, outcomes: &PoseOutcomes) -> Result<()> {
        // A set of the pose ids, not a search of the poses per outcome: 200k results on 200k
        // poses took 45 s.
        let pose_ids: HashSet<usize> = self.poses.iter().map(|p| p.id).collect();
        let unknown: Vec<usize> =
            outcomes.by_pose_id.keys().copied().filter(|id| !pose_ids.contains(id)).collect();
        if !unknown.is_empty() {
            let shown: Vec<String> = unknown.iter().take(5).map(usize::to_string).collect();
            let more = if unknown.len() > 5 { ", ..." } else { "" };
            return Err(Error::Input {
                message: format!(
                    "the results name {} pose(s) that are not in the grasps file (ids {}{more}): \
                     give the grasps file the results were simulated from",
                    unknown.len(),
                    shown.join(", ")
                ),
            });
        }
        for pose in &mut self.poses {
            pose.outcome = outcomes.get(pose.id);
        }
        Ok(())
    }

    /// The boxes `pose` is drawn with: its own (a closed hand) or the scene's.
    pub fn pose_boxes<'a>(&'a self, pose: &'a ScenePose) -> &'a [HandBox] {
        pose.hand_boxes.as_deref().unwrap_or(&self.hand_boxes)
    }

    /// Centre of the points' axis-aligned bounds (the origin of every view); zero when empty.
    pub fn center(&self) -> Vec3 {
        let Some(first) = self.points.first() else { return Vec3::ZERO };
        let (lo, hi) =
            self.points.iter().fold((*first, *first), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
        (lo + hi) * 0.5
    }
}

/// A box of a plan file as a scene box.
fn scene_box(record: &BoxRecord) -> Result<SceneBox> {
    Ok(SceneBox { id: record.id, oriented_box: record.oriented_box()?, selected: false })
}

/// A grasp of a plan file as a pose.
fn scene_pose(record: &GraspRecord) -> Result<ScenePose> {
    Ok(ScenePose {
        id: record.id,
        box_id: record.box_id,
        object_from_hand: record.object_from_hand()?,
        outcome: None,
        hand_boxes: None,
    })
}
