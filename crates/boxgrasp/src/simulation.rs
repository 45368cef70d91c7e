//! The physics-trial interface: a pose and an object in, a trial result out. `boxgrasp-sim`
//! implements it on rapier3d; another engine can implement it too.
//!
//! A trial follows method.md section 8: the hand opens at the candidate pose, a pose that touches
//! the object within the first 10 ms fails, the hand closes for 3 s with the object on its
//! support ([`SuccessCriterion::Authors`] is judged then), then the support is removed and each of the
//! other requested criteria runs on for 2 s: [`SuccessCriterion::Release`] (no gravity, the object must
//! come to rest, still touched) and [`SuccessCriterion::Lift`] (gravity along `-up`, the object must
//! stay in place in the palm frame).

use serde::{Deserialize, Serialize};

use crate::decomposition::DecomposeParams;
use crate::error::Result;
use crate::hand::HandModel;
use crate::input::Object;
use crate::math::Pose;

/// A success criterion of the physics trial.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize, Default,
)]
#[serde(rename_all = "lowercase")]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub enum SuccessCriterion {
    /// How the authors scored Table I: at the end of closing, table still there, the speed of
    /// the object frame's origin (the centre of its support face) is above 0 and below
    /// 0.05 m/s. No contact check: a slow object the hand knocked away counts (see
    /// [`ClosingState::ejected`]); an object never touched (speed exactly 0) does not.
    #[default]
    Authors,
    /// The authors' second script: table removed, 2 s more without gravity, the object slower
    /// than 0.05 m/s and still touched by the hand. Named `paper` before 0.2 (still read).
    #[serde(alias = "paper")]
    Release,
    /// Gravity on for 2 s: the object stays within 2 cm and 15 degrees of its place in the palm
    /// frame, touched by at least two hand links.
    Lift,
}

impl SuccessCriterion {
    /// Every criterion, in the order results and tables list them.
    pub const ALL: [SuccessCriterion; 3] =
        [SuccessCriterion::Authors, SuccessCriterion::Release, SuccessCriterion::Lift];

    /// The name files and the CLI's `--criteria` use: `authors`, `release`, `lift`.
    pub fn name(self) -> &'static str {
        match self {
            SuccessCriterion::Authors => "authors",
            SuccessCriterion::Release => "release",
            SuccessCriterion::Lift => "lift",
        }
    }

    /// A criterion by name; `paper` is the old name of `release` (the second value says that
    /// an alias was used, so the caller can warn).
    ///
    /// # Errors
    /// An unknown name, with the known ones listed.
    pub fn parse(name: &str) -> Result<(SuccessCriterion, bool)> {
        let criterion = match name.trim() {
            "authors" => SuccessCriterion::Authors,
            "release" => SuccessCriterion::Release,
            "lift" => SuccessCriterion::Lift,
            "paper" => return Ok((SuccessCriterion::Release, true)),
            other => {
                return Err(crate::Error::Parameter {
                    name: "criterion",
                    message: format!(
                        "unknown success criterion `{other}`: use authors, release or lift \
                         (or a comma-separated list of them)"
                    ),
                });
            }
        };
        Ok((criterion, false))
    }

    /// Whether the criterion needs the 2 s after closing (each such criterion runs its own).
    pub fn needs_hold(self) -> bool {
        self != SuccessCriterion::Authors
    }
}

impl std::fmt::Display for SuccessCriterion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// What the object's rigid body is made of.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub enum BodyKind {
    /// Convex parts of the object's triangle mesh (VHACD), weighed from the closed mesh.
    Mesh,
    /// One convex hull per leaf box of the decomposition (of that leaf's points), weighed from
    /// the hulls' volume: the body of a point cloud, or of an open scan.
    Hulls,
}

impl BodyKind {
    /// The name files and the CLI's `--body` use: `mesh`, `hulls`.
    pub fn name(self) -> &'static str {
        match self {
            BodyKind::Mesh => "mesh",
            BodyKind::Hulls => "hulls",
        }
    }
}

/// How the palm is held during a trial (method.md section 8 holds it fixed; issue 17 lets it
/// yield).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub enum WristMode {
    /// The palm fixed in space at the pose, as in the authors' ADAMS model.
    #[default]
    Fixed,
    /// The palm held at the pose by a 6-DoF spring-damper to the wrist, like an arm under
    /// impedance control: contact forces move the hand a little.
    Compliant,
}

impl WristMode {
    /// The name files and the CLI's `--wrist` use: `fixed`, `compliant`.
    pub fn name(self) -> &'static str {
        match self {
            WristMode::Fixed => "fixed",
            WristMode::Compliant => "compliant",
        }
    }
}

/// How a compliant wrist's spring-damper is simulated (the same impedance either way).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub enum WristModel {
    /// In the physics engine's solver: the palm a dynamic body on a 6-DoF joint to the wrist,
    /// each finger rooted at a body welded to it.
    Coupled,
    /// As an arm under admittance control does it: the hand's rigid-body dynamics under the
    /// measured contact wrench give the palm's pose; the fingers keep the fixed palm's roots.
    #[default]
    Admittance,
}

/// The compliant wrist a run of trials used: its model and impedance, from the hand file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct CompliantWristSetup {
    /// How the spring-damper was simulated.
    pub model: WristModel,
    /// Translational stiffness, N/m.
    pub stiffness_n_m: f64,
    /// Rotational stiffness, N m/rad.
    pub rotational_stiffness_n_m_rad: f64,
    /// The damping's share of critical damping (1: critical).
    pub damping_ratio: f64,
}

/// How the hand met the object in a run of trials (issue 17), what a results file records beside
/// the hand's name so that a moving palm or a weighted object is told from the ADAMS model. A
/// file written before it reads as that model: fixed palm, no approach, no weight in closing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ClosingSetup {
    /// How the palm was held.
    pub wrist: WristMode,
    /// The compliant wrist's model and impedance (only with `wrist` compliant: a hand file's
    /// copy with other values keeps the hand's name).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub compliant_wrist: Option<CompliantWristSetup>,
    /// How far behind its pose the hand started, moving in while it closed, m (0: at the pose).
    pub approach_m: f64,
    /// The object's weight on the table while the hand closed, as gravity on the object, m/s^2
    /// (0: none, as in ADAMS).
    pub closing_gravity_m_s2: f64,
}

/// What a trial is asked to do, beyond the engine's own model settings.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialSettings {
    /// Criteria to judge (each but `authors` costs its own 2 s of simulated time).
    pub criteria: Vec<SuccessCriterion>,
    /// The object's mass, kg; `None`: from its volume and the engine's density.
    pub object_mass_kg: Option<f64>,
    /// The object's body; `None`: its mesh when it has one, else the leaf hulls.
    pub body: Option<BodyKind>,
    /// The decomposition whose root box gives the object frame's origin and whose leaves give
    /// the hulls body.
    pub decompose: DecomposeParams,
    /// How the palm is held; `None`: as the hand file says (fixed unless it says otherwise).
    pub wrist: Option<WristMode>,
    /// Approach, then close: the hand starts this far behind its pose along its approach axis
    /// (m) and moves in at the hand file's speed while the fingers close; `None`: the hand
    /// file's distance (0: the hand starts at the pose).
    pub approach_m: Option<f64>,
    /// The object's weight on the table while the hand closes, as gravity on the object alone
    /// (m/s^2): 0 is the ADAMS model (no gravity in closing), 9.81 a real table; `None`: the
    /// hand file's (0).
    pub closing_gravity_m_s2: Option<f64>,
}

impl Default for TrialSettings {
    fn default() -> Self {
        Self {
            criteria: SuccessCriterion::ALL.to_vec(),
            object_mass_kg: None,
            body: None,
            decompose: DecomposeParams::default(),
            wrist: None,
            approach_m: None,
            closing_gravity_m_s2: None,
        }
    }
}

/// How one criterion of a trial ended: the one outcome type of the trial, its files and its
/// figures (ordered success first, so a figure draws failures over successes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub enum Outcome {
    /// The hand held the object.
    Success,
    /// The object slipped or was pushed away.
    Failure,
    /// The simulation itself went wrong (NaN, a body too fast, deep penetration): neither a
    /// success nor a failure, and counted apart.
    Invalid,
}

/// Serde of a measurement a diverged simulation leaves NaN or infinite.
mod measured {
    /// Not written: JSON would hold `null`.
    pub fn absent(value: &f64) -> bool {
        !value.is_finite()
    }

    /// What an absent measurement reads back as.
    pub fn nan() -> f64 {
        f64::NAN
    }
}

/// The result of one criterion of one trial.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct CriterionResult {
    /// The criterion this entry judges.
    pub criterion: SuccessCriterion,
    /// Whether the hand held the object by this criterion.
    pub outcome: Outcome,
    /// Object displacement in the palm frame from the end of closing to the end, metres. This
    /// and the next two are NaN when the simulation diverged (an invalid outcome), and absent
    /// from the JSON then (JSON has no NaN; read back absent, they are NaN).
    #[serde(default = "measured::nan", skip_serializing_if = "measured::absent")]
    pub displacement_m: f64,
    /// Object rotation in the palm frame over the same interval, radians.
    #[serde(default = "measured::nan", skip_serializing_if = "measured::absent")]
    pub rotation_rad: f64,
    /// Object speed at the end, m/s, relative to the palm when the palm moves.
    #[serde(default = "measured::nan", skip_serializing_if = "measured::absent")]
    pub speed_m_s: f64,
    /// Hand links touching the object at the end.
    pub links_in_contact: usize,
    /// Why the outcome is a failure or invalid (`None` for a success).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

impl CriterionResult {
    /// Whether the outcome is [`Outcome::Success`].
    pub fn success(&self) -> bool {
        self.outcome == Outcome::Success
    }
}

/// The object at the end of closing (t = 3 s), what separates the criteria.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ClosingState {
    /// Speed of the object frame's origin (the centre of its support face) relative to the
    /// palm, m/s: what the authors' rule reads (the world speed while the palm is fixed).
    pub origin_speed_m_s: f64,
    /// Speed of the object's centre of mass in the world, m/s.
    pub com_speed_m_s: f64,
    /// The hand links touching the object, by name (e.g. `index_distal`).
    pub links_touching: Vec<String>,
    /// No link touches the object and its centre of mass moves faster than 0.01 m/s: the hand
    /// knocked it away.
    pub ejected: bool,
}

/// How far the palm moved from where the wrist holds it (a compliant wrist yields to contact)
/// during closing: the palm frame's offset from the wrist's commanded pose.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct PalmMotion {
    /// Largest distance of the palm frame's origin from its commanded place, m.
    pub max_translation_m: f64,
    /// The same at the end of closing (or when the trial ended before), m.
    pub final_translation_m: f64,
    /// Largest rotation of the palm from its commanded orientation, rad.
    pub max_rotation_rad: f64,
    /// The same at the end of closing, rad.
    pub final_rotation_rad: f64,
}

impl PalmMotion {
    /// Take in one more sample of the palm's offset.
    pub fn record(&mut self, translation_m: f64, rotation_rad: f64) {
        self.max_translation_m = self.max_translation_m.max(translation_m);
        self.max_rotation_rad = self.max_rotation_rad.max(rotation_rad);
        self.final_translation_m = translation_m;
        self.final_rotation_rad = rotation_rad;
    }
}

/// The hand as the trial left it at the end of closing (when the authors' rule is judged):
/// enough to redraw every link by forward kinematics from the hand file's `[simulation]` table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ClosedHand {
    /// The palm frame in the frame of the pose tried (x, y, z in m, then qx, qy, qz, qw), when
    /// the palm can move (a compliant wrist, an approach); absent: the palm is at the pose.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub palm_pose: Option<[f64; 7]>,
    /// Where each finger's chain is rooted, as `palm_pose`, when that is not exactly the palm:
    /// a compliant wrist welds the fingers to the palm by joints that give a little (up to
    /// about 2 mm). Empty: every chain starts at the palm.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub finger_roots: Vec<[f64; 7]>,
    /// The object's pose at that moment, as `palm_pose` (it started at the inverse of the pose
    /// tried; closing pushes it): a figure draws the hand around the object where it got to.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub object_pose: Option<[f64; 7]>,
    /// Each finger's joint angles, rad, fingers in the hand file's order, each finger's joints
    /// in its chain's order: the abduction joint when it has one, then both axes of each
    /// rolling joint, proximal first.
    pub joint_angles_rad: Vec<Vec<f64>>,
}

impl ClosedHand {
    /// The palm's pose in the frame of the pose tried (the identity when absent).
    pub fn hand_from_palm(&self) -> Pose {
        self.palm_pose.as_ref().map_or(Pose::IDENTITY, pose_of)
    }

    /// The object's pose in the frame of the pose tried, when recorded.
    pub fn hand_from_object(&self) -> Option<Pose> {
        self.object_pose.as_ref().map(pose_of)
    }

    /// The root of finger `index`'s chain in the frame of the pose tried.
    pub fn hand_from_finger_root(&self, index: usize) -> Pose {
        self.finger_roots.get(index).map_or_else(|| self.hand_from_palm(), pose_of)
    }
}

/// A pose written (x, y, z, qx, qy, qz, qw).
fn pose_of(&[x, y, z, qx, qy, qz, qw]: &[f64; 7]) -> Pose {
    Pose::new(
        crate::math::Quat::from_xyzw(qx, qy, qz, qw).normalize(),
        crate::math::Vec3::new(x, y, z),
    )
}

/// The result of one trial: one entry per requested criterion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct TrialResult {
    /// The hand touched the object within the first 10 ms (the trial fails).
    pub early_contact: bool,
    /// The object at the end of closing; `None` when the trial ended before (early contact, or
    /// an invalid closing).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub after_closing: Option<ClosingState>,
    /// Set when the closing phase itself was invalid (every criterion is then invalid).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub invalid_reason: Option<String>,
    /// One result per requested criterion, in the order requested.
    pub criteria: Vec<CriterionResult>,
    /// Simulated time, s (all phases and criteria).
    pub simulated_s: f64,
    /// The time step of the run reported, s (an engine may rerun an invalid trial finer).
    pub time_step_s: f64,
    /// The solver iterations per step of the run reported (0: not reported).
    #[serde(default)]
    pub solver_iterations: usize,
    /// How far the palm moved during closing; only for a trial whose palm can move (a
    /// compliant wrist or an approach), absent for the fixed palm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub palm_motion: Option<PalmMotion>,
    /// The hand at the end of closing; absent when the trial ended before (early contact, an
    /// invalid closing), or from an engine that does not report it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub closed_hand: Option<ClosedHand>,
}

impl TrialResult {
    /// The result for `criterion`, when it was run.
    pub fn get(&self, criterion: SuccessCriterion) -> Option<&CriterionResult> {
        self.criteria.iter().find(|c| c.criterion == criterion)
    }

    /// Whether the object was knocked away by the end of closing.
    pub fn ejected(&self) -> bool {
        self.after_closing.as_ref().is_some_and(|c| c.ejected)
    }
}

/// A physics engine that can run the grasp trial.
///
/// Preparing (convex decomposition of the object, hand model from the hand file) is done once per
/// object and hand; trials then run on the prepared scene, in parallel if the caller wishes.
/// Trials must be deterministic: the same scene and pose give the same result on any thread.
pub trait PhysicsEngine: Send + Sync {
    /// Everything a trial needs that does not depend on the pose.
    type Scene: Send + Sync;

    /// Build the scene for `object` held by `hand`.
    ///
    /// # Errors
    /// An object without a mesh, a hand without a simulation model, invalid settings.
    fn prepare(
        &self,
        object: &Object,
        hand: &HandModel,
        settings: &TrialSettings,
    ) -> Result<Prepared<Self::Scene>>;

    /// Run one trial with the hand at `object_from_hand`.
    fn run(&self, scene: &Self::Scene, object_from_hand: &Pose) -> TrialResult;
}

/// A prepared scene and what the user should know about how it was built.
pub struct Prepared<S> {
    /// The engine's scene, ready for [`PhysicsEngine::run`].
    pub scene: S,
    /// For example: the mesh is not closed and the mass comes from its convex hull.
    pub warnings: Vec<String>,
}

/// Counts of one criterion over many trials.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Tally {
    /// Trials that ran this criterion.
    pub poses: usize,
    /// Trials of this criterion that held the object.
    pub successes: usize,
    /// Trials of this criterion the simulation could not judge (diverged): not failures.
    pub invalid: usize,
    /// Successes whose object was ejected at the end of closing (only the authors' rule, which
    /// has no contact check, can count those).
    pub ejected_successes: usize,
}

impl Tally {
    /// Count `criterion` over `results` (trials without that criterion are skipped).
    pub fn of<'a>(
        results: impl IntoIterator<Item = &'a TrialResult>,
        criterion: SuccessCriterion,
    ) -> Self {
        let mut tally = Tally::default();
        for result in results {
            if let Some(c) = result.get(criterion) {
                tally.poses += 1;
                match c.outcome {
                    Outcome::Success => {
                        tally.successes += 1;
                        tally.ejected_successes += usize::from(result.ejected());
                    }
                    Outcome::Invalid => tally.invalid += 1,
                    Outcome::Failure => {}
                }
            }
        }
        tally
    }

    /// Successes over all poses (invalid trials included in the denominator, so that they are
    /// never hidden), 0 when there are no poses.
    pub fn success_rate(&self) -> f64 {
        if self.poses == 0 { 0.0 } else { self.successes as f64 / self.poses as f64 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trial(outcome: Outcome) -> TrialResult {
        TrialResult {
            early_contact: false,
            after_closing: None,
            time_step_s: 0.005,
            solver_iterations: 4,
            invalid_reason: None,
            criteria: vec![CriterionResult {
                criterion: SuccessCriterion::Lift,
                outcome,
                displacement_m: 0.0,
                rotation_rad: 0.0,
                speed_m_s: 0.0,
                links_in_contact: 0,
                reason: None,
            }],
            simulated_s: 5.0,
            palm_motion: None,
            closed_hand: None,
        }
    }

    #[test]
    fn tally_counts_each_outcome() {
        let results = [
            trial(Outcome::Success),
            trial(Outcome::Failure),
            trial(Outcome::Invalid),
            trial(Outcome::Success),
        ];
        let t = Tally::of(&results, SuccessCriterion::Lift);
        assert_eq!(t, Tally { poses: 4, successes: 2, invalid: 1, ejected_successes: 0 });
        assert!((t.success_rate() - 0.5).abs() < 1e-12);
        assert_eq!(Tally::of(&results, SuccessCriterion::Authors).poses, 0);
        assert_eq!(Tally::default().success_rate(), 0.0);
    }

    #[test]
    fn result_json_names_the_criterion() {
        let json = serde_json::to_string(&trial(Outcome::Invalid)).unwrap();
        assert!(json.contains("\"criterion\":\"lift\""), "{json}");
        assert!(json.contains("\"outcome\":\"invalid\""), "{json}");
    }

    /// Results written before the closed hand was recorded still read (without one); a
    /// closed hand reads back as written, and a fixed palm writes no palm pose.
    #[test]
    fn the_closed_hand_is_optional_on_read_and_round_trips() {
        let older = serde_json::to_string(&trial(Outcome::Success)).unwrap();
        assert!(!older.contains("closed_hand"), "{older}");
        let back: TrialResult = serde_json::from_str(&older).unwrap();
        assert_eq!(back.closed_hand, None);
        let mut closed = trial(Outcome::Success);
        closed.closed_hand = Some(ClosedHand {
            palm_pose: None,
            finger_roots: Vec::new(),
            object_pose: Some([0.0, 0.01, 0.1, 0.0, 0.0, 0.0, 1.0]),
            joint_angles_rad: vec![vec![0.1, 0.5, 0.5], vec![0.25]],
        });
        let json = serde_json::to_string(&closed).unwrap();
        assert!(!json.contains("palm_pose") && !json.contains("finger_roots"), "{json}");
        let back: TrialResult = serde_json::from_str(&json).unwrap();
        assert_eq!(back, closed);
        let hand = back.closed_hand.unwrap();
        assert_eq!(hand.hand_from_palm(), Pose::IDENTITY);
        assert_eq!(hand.hand_from_finger_root(1), Pose::IDENTITY);
        assert!((hand.hand_from_object().unwrap().translation.z - 0.1).abs() < 1e-12);
    }

    #[test]
    fn a_diverged_trials_measurements_are_absent_not_null() {
        let mut diverged = trial(Outcome::Invalid);
        diverged.criteria[0].displacement_m = f64::NAN;
        diverged.criteria[0].speed_m_s = f64::INFINITY;
        crate::output::check_finite(&diverged).unwrap();
        let json = serde_json::to_string(&diverged).unwrap();
        assert!(!json.contains("null"), "{json}");
        assert!(!json.contains("displacement_m") && json.contains("rotation_rad"), "{json}");
        let back: TrialResult = serde_json::from_str(&json).unwrap();
        assert!(back.criteria[0].displacement_m.is_nan());
        assert!(back.criteria[0].speed_m_s.is_nan());
    }

    #[test]
    fn criteria_parse_by_name_and_paper_is_the_old_name_of_release() {
        assert_eq!(SuccessCriterion::parse("authors").unwrap(), (SuccessCriterion::Authors, false));
        assert_eq!(SuccessCriterion::parse("paper").unwrap(), (SuccessCriterion::Release, true));
        let e = SuccessCriterion::parse("grip").unwrap_err().to_string();
        assert!(e.contains("grip") && e.contains("authors, release or lift"), "{e}");
        let old: SuccessCriterion = serde_json::from_str("\"paper\"").unwrap();
        assert_eq!(old, SuccessCriterion::Release);
        assert_eq!(serde_json::to_string(&SuccessCriterion::Release).unwrap(), "\"release\"");
    }
}
