//! Why a pose was not kept, by name, so that "0 grasps" always comes with a reason.

/// The reasons a pose is rejected or could not be made, counted in [`super::Plan::rejections`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Rejection {
    /// An object point lies inside a hand box.
    ObjectContact,
    /// A hand box reaches below the support plane.
    SupportPlane,
    /// A hand box enters space the camera could not see (behind a surface, out of view): only
    /// in sensor scenes.
    UnseenSpace,
    /// No hand box comes within the scene's reach of an object point: the pose grasps air
    /// beside a box grown into unseen space (only in sensor scenes).
    AwayFromPoints,
    /// The box's x_t sweep found no collision-free position: its poses were never drawn.
    NoCollisionFreeRange,
    /// The box's collision-free positions all enter unseen space: its poses were never drawn.
    NoSeenRange,
    /// The bounded number of tries ran out before the box got all its poses.
    TriesExhausted,
    /// The decomposition has fewer boxes than asked for.
    TooFewBoxes,
}

impl Rejection {
    /// The key in the output's `rejections` map.
    pub fn as_str(self) -> &'static str {
        match self {
            Rejection::ObjectContact => "object_contact",
            Rejection::SupportPlane => "support_plane",
            Rejection::UnseenSpace => "unseen_space",
            Rejection::AwayFromPoints => "away_from_points",
            Rejection::NoCollisionFreeRange => "no_collision_free_range",
            Rejection::NoSeenRange => "no_seen_range",
            Rejection::TriesExhausted => "tries_exhausted",
            Rejection::TooFewBoxes => "too_few_boxes",
        }
    }

    /// What the count means, for the human summary.
    pub fn describe(self) -> &'static str {
        match self {
            Rejection::ObjectContact => "drawn poses where the hand hits the object",
            Rejection::SupportPlane => "drawn poses where the hand goes below the support plane",
            Rejection::UnseenSpace => {
                "drawn poses where the hand enters space the camera did not see"
            }
            Rejection::AwayFromPoints => {
                "drawn poses where the hand comes near no seen point of the object"
            }
            Rejection::NoCollisionFreeRange => {
                "poses not drawn: their box has no collision-free position along its length"
            }
            Rejection::NoSeenRange => {
                "poses not drawn: every collision-free position of their box enters unseen space"
            }
            Rejection::TriesExhausted => "poses missing: the box ran out of tries",
            Rejection::TooFewBoxes => "poses missing: the decomposition has fewer boxes than asked",
        }
    }

    /// Every reason, in the order files and the CLI's summary list them.
    pub const ALL: [Rejection; 8] = [
        Rejection::ObjectContact,
        Rejection::SupportPlane,
        Rejection::UnseenSpace,
        Rejection::AwayFromPoints,
        Rejection::NoCollisionFreeRange,
        Rejection::NoSeenRange,
        Rejection::TriesExhausted,
        Rejection::TooFewBoxes,
    ];
}
