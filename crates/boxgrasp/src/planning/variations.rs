//! Pose variations on one box (method.md section 6): the collision-free x_t range from a 1 mm
//! sweep at alpha = 0, then seeded draws (uniform, or around earlier successes: `proposal.rs`) of (x_t, alpha_t) kept when collision-free.

use rand_chacha::ChaCha8Rng;

use super::alignment::varied_pose;
use super::collision::CollisionChecker;
use super::proposal::Sampler;
use super::rejection::Rejection;
use crate::math::Pose;

/// Step of the x_t sweep, metres (the authors' 1 mm).
pub const SWEEP_STEP_M: f64 = 0.001;

/// The x_t range of the sweep: from the first to the last collision-free step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct XRange {
    /// The first collision-free x_t, m (along the box's longest axis, from its centre).
    pub min_m: f64,
    /// The last collision-free x_t, m.
    pub max_m: f64,
    /// How many sweep positions were checked to find the range.
    pub checks: usize,
}

/// Sweep x over `[-half_length_m, half_length_m]` in 1 mm steps with alpha = 0 and return the
/// range from the first to the last collision-free position, or `None` (with the number of
/// checks) when none is. Scanning inwards from both ends gives that range exactly while
/// checking only the colliding ends and two free positions.
pub fn collision_free_x_range(
    checker: &CollisionChecker,
    aligned: &Pose,
    half_length_m: f64,
) -> Result<XRange, usize> {
    let steps = (2.0 * half_length_m / SWEEP_STEP_M + 1e-9).floor() as usize;
    let x_at = |k: usize| -half_length_m + k as f64 * SWEEP_STEP_M;
    let free = |k: usize| checker.check(&varied_pose(aligned, x_at(k), 0.0)).is_none();
    let mut checks = 0;
    let mut first = None;
    for k in 0..=steps {
        checks += 1;
        if free(k) {
            first = Some(k);
            break;
        }
    }
    let Some(first) = first else { return Err(checks) };
    let mut last = first;
    for k in (first + 1..=steps).rev() {
        checks += 1;
        if free(k) {
            last = k;
            break;
        }
    }
    Ok(XRange { min_m: x_at(first), max_m: x_at(last), checks })
}

/// The poses drawn on one box and what happened to the others.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BoxDraws {
    /// `(object_from_hand, x_t_m, alpha_t_rad)` of every kept pose, in draw order.
    pub poses: Vec<(Pose, f64, f64)>,
    /// Draws made, kept or not.
    pub tries: usize,
    /// Draws rejected for [`Rejection::ObjectContact`](crate::planning::Rejection).
    pub object_contact: u64,
    /// Draws rejected for [`Rejection::SupportPlane`](crate::planning::Rejection).
    pub support_plane: u64,
    /// Draws rejected for [`Rejection::UnseenSpace`](crate::planning::Rejection).
    pub unseen_space: u64,
    /// Draws rejected for [`Rejection::AwayFromPoints`](crate::planning::Rejection).
    pub away_from_points: u64,
}

/// Draw `x_t` uniformly in `range` and `alpha_t` uniformly in `[-max_alpha_rad, max_alpha_rad]`
/// until `wanted` poses are collision-free or `max_tries` draws were made.
pub fn draw_poses(
    checker: &CollisionChecker,
    aligned: &Pose,
    range: &XRange,
    max_alpha_rad: f64,
    wanted: usize,
    max_tries: usize,
    rng: &mut ChaCha8Rng,
) -> BoxDraws {
    let sampler = Sampler::uniform(range, max_alpha_rad);
    draw_poses_from(checker, aligned, &sampler, (wanted, max_tries), rng)
}

/// [`draw_poses`] with `(x_t, alpha_t)` drawn by `sampler`, `(wanted, max_tries)`.
pub(crate) fn draw_poses_from(
    checker: &CollisionChecker,
    aligned: &Pose,
    sampler: &Sampler,
    (wanted, max_tries): (usize, usize),
    rng: &mut ChaCha8Rng,
) -> BoxDraws {
    let mut draws = BoxDraws::default();
    while draws.poses.len() < wanted && draws.tries < max_tries {
        draws.tries += 1;
        let (x_t, alpha_t) = sampler.draw(rng);
        let pose = varied_pose(aligned, x_t, alpha_t);
        match checker.check(&pose) {
            None => draws.poses.push((pose, x_t, alpha_t)),
            Some(Rejection::SupportPlane) => draws.support_plane += 1,
            Some(Rejection::UnseenSpace) => draws.unseen_space += 1,
            Some(Rejection::AwayFromPoints) => draws.away_from_points += 1,
            Some(_) => draws.object_contact += 1,
        }
    }
    draws
}
