//! Sampling biased toward success (the paper's Section V, issue 17): after a round of trials,
//! each box's next poses are drawn from a kernel density around that box's successes in
//! (x_t, alpha_t), mixed with the uniform draw of method.md section 6 so that no part of the range
//! is ever ruled out. Collision filtering is unchanged: a drawn pose is still kept only when it is
//! collision-free.

use std::collections::BTreeMap;

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use super::Plan;
use super::variations::XRange;

/// The share of a refined round's draws that stay uniform over the box's range.
pub const UNIFORM_SHARE: f64 = 0.2;

/// The narrowest kernel, as a share of the range it draws in: a box with one success still
/// draws around it, not on it.
const MIN_BANDWIDTH_SHARE: f64 = 0.05;
/// The widest kernel, as a share of the range.
const MAX_BANDWIDTH_SHARE: f64 = 0.25;

/// What earlier rounds found on one box.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BoxHistory {
    /// `(x_t_m, alpha_t_rad)` of every pose that held.
    pub successes: Vec<(f64, f64)>,
    /// Trials run on the box.
    pub trials: usize,
}

/// The proposal of the next round: per box (by the decomposition's `node_id`, which does not
/// depend on the box order), the successes of every earlier round.
///
/// A round's trials never fit the proposal its own poses were drawn from, so each round's success
/// share is measured on held-out draws.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Proposal {
    /// How many rounds of trials it was fitted on; also the next round's random stream, so that
    /// each round draws new poses.
    pub rounds: u32,
    /// Each box's successes so far, by the box's `node_id`.
    pub boxes: BTreeMap<usize, BoxHistory>,
}

impl Proposal {
    /// Add one round: `plan`'s grasps and, in the same order, whether each held.
    ///
    /// # Panics
    /// When `held` and the plan's grasps differ in length (a caller's bug).
    pub fn add_round(&mut self, plan: &Plan, held: &[bool]) {
        assert_eq!(plan.grasps.len(), held.len(), "one outcome per grasp");
        for (grasp, &held) in plan.grasps.iter().zip(held) {
            let Some(node_id) = grasp.box_id.map(|b| plan.box_reports[b].node_id) else {
                continue;
            };
            let history = self.boxes.entry(node_id).or_default();
            history.trials += 1;
            if held {
                history.successes.push((grasp.x_t_m, grasp.alpha_t_rad));
            }
        }
        self.rounds += 1;
    }

    /// The sampler of box `node_id` over `range` and `|alpha_t| <= max_alpha_rad`: uniform when
    /// the box has had no success.
    pub(crate) fn sampler(&self, node_id: usize, range: &XRange, max_alpha_rad: f64) -> Sampler {
        let bounds = Bounds { x_m: (range.min_m, range.max_m), alpha_rad: max_alpha_rad };
        match self.boxes.get(&node_id) {
            Some(history) if !history.successes.is_empty() => Sampler::Kernel {
                bounds,
                bandwidth: bandwidth(&history.successes, &bounds),
                centers: history.successes.clone(),
            },
            _ => Sampler::Uniform(bounds),
        }
    }
}

/// Where a box's variations may be.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Bounds {
    x_m: (f64, f64),
    alpha_rad: f64,
}

impl Bounds {
    fn contains(&self, (x, alpha): (f64, f64)) -> bool {
        (self.x_m.0..=self.x_m.1).contains(&x) && alpha.abs() <= self.alpha_rad
    }

    /// The uniform draw of method.md section 6 (x_t first, then alpha_t).
    fn uniform(&self, rng: &mut ChaCha8Rng) -> (f64, f64) {
        let (lo, hi) = self.x_m;
        let x_t = if hi > lo { rng.random_range(lo..=hi) } else { lo };
        let alpha_t = if self.alpha_rad > 0.0 {
            rng.random_range(-self.alpha_rad..=self.alpha_rad)
        } else {
            0.0
        };
        (x_t, alpha_t)
    }
}

/// How one box's `(x_t_m, alpha_t_rad)` are drawn.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Sampler {
    Uniform(Bounds),
    /// A Gaussian kernel on each earlier success, mixed with the uniform draw
    /// ([`UNIFORM_SHARE`]), truncated to the bounds.
    Kernel {
        bounds: Bounds,
        bandwidth: (f64, f64),
        centers: Vec<(f64, f64)>,
    },
}

impl Sampler {
    pub(crate) fn uniform(range: &XRange, max_alpha_rad: f64) -> Sampler {
        Sampler::Uniform(Bounds { x_m: (range.min_m, range.max_m), alpha_rad: max_alpha_rad })
    }

    pub(crate) fn draw(&self, rng: &mut ChaCha8Rng) -> (f64, f64) {
        match self {
            Sampler::Uniform(bounds) => bounds.uniform(rng),
            Sampler::Kernel { bounds, bandwidth, centers } => {
                if rng.random::<f64>() < UNIFORM_SHARE {
                    return bounds.uniform(rng);
                }
                let (cx, ca) = centers[rng.random_range(0..centers.len())];
                // Truncated: redraw outside the bounds (the centres are inside, so a kernel at
                // most a quarter of the range wide lands inside often).
                for _ in 0..32 {
                    let (nx, na) = standard_normal_pair(rng);
                    let drawn = (cx + bandwidth.0 * nx, ca + bandwidth.1 * na);
                    if bounds.contains(drawn) {
                        return drawn;
                    }
                }
                (cx, ca)
            }
        }
    }
}

/// Scott's rule in 2-D (`sigma * n^(-1/6)`) per axis, kept within 5-25% of the range: a box with
/// few successes neither collapses onto them nor spreads over the whole range.
fn bandwidth(successes: &[(f64, f64)], bounds: &Bounds) -> (f64, f64) {
    let n = successes.len() as f64;
    let spread = |values: &mut dyn Iterator<Item = f64>| {
        let v: Vec<f64> = values.collect();
        let mean = v.iter().sum::<f64>() / n;
        (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt()
    };
    let sigma_x = spread(&mut successes.iter().map(|s| s.0));
    let sigma_a = spread(&mut successes.iter().map(|s| s.1));
    let scott = n.powf(-1.0 / 6.0);
    let within = |sigma: f64, width: f64| {
        (sigma * scott).clamp(MIN_BANDWIDTH_SHARE * width, MAX_BANDWIDTH_SHARE * width)
    };
    (within(sigma_x, bounds.x_m.1 - bounds.x_m.0), within(sigma_a, 2.0 * bounds.alpha_rad))
}

/// Two independent standard normal numbers (Box-Muller).
fn standard_normal_pair(rng: &mut ChaCha8Rng) -> (f64, f64) {
    // 1 - u is in (0, 1]: the logarithm is finite.
    let r = (-2.0 * (1.0 - rng.random::<f64>()).ln()).sqrt();
    let theta = std::f64::consts::TAU * rng.random::<f64>();
    (r * theta.cos(), r * theta.sin())
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;

    use super::*;

    fn range(min_m: f64, max_m: f64) -> XRange {
        XRange { min_m, max_m, checks: 0 }
    }

    #[test]
    fn a_box_without_success_draws_uniformly() {
        let proposal = Proposal::default();
        assert_eq!(
            proposal.sampler(3, &range(-0.05, 0.05), 0.7),
            Sampler::uniform(&range(-0.05, 0.05), 0.7)
        );
    }

    #[test]
    fn kernel_draws_gather_near_the_successes_and_stay_in_bounds() {
        let mut proposal = Proposal::default();
        proposal.boxes.insert(
            3,
            BoxHistory { successes: vec![(0.04, 0.5), (0.041, 0.52), (0.039, 0.49)], trials: 40 },
        );
        let sampler = proposal.sampler(3, &range(-0.05, 0.05), 0.7);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let draws: Vec<(f64, f64)> = (0..2000).map(|_| sampler.draw(&mut rng)).collect();
        assert!(draws.iter().all(|&(x, a)| (-0.05..=0.05).contains(&x) && a.abs() <= 0.7));
        // Within 1 cm and 0.2 rad of the successes: a uniform draw lands there 1.4% of the time.
        let near = draws.iter().filter(|(x, a)| (x - 0.04).abs() < 0.01 && (a - 0.5).abs() < 0.2);
        let share = near.count() as f64 / draws.len() as f64;
        assert!(share > 0.6, "{share}");
        // The uniform share still reaches the far end of the range.
        assert!(draws.iter().any(|&(x, _)| x < -0.03));
    }

    #[test]
    fn bandwidth_stays_within_its_share_of_the_range() {
        let bounds = Bounds { x_m: (0.0, 0.1), alpha_rad: 0.5 };
        let (hx, ha) = bandwidth(&[(0.05, 0.0)], &bounds);
        assert!((hx - 0.005).abs() < 1e-12 && (ha - 0.05).abs() < 1e-12);
        let (hx, _) = bandwidth(&[(0.0, 0.0), (0.1, 0.0)], &bounds);
        assert!((hx - 0.025).abs() < 1e-12);
    }
}
