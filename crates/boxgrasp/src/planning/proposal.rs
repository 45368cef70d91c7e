//! Sampling biased toward success (the paper's Section V, issue 17): after a round of trials,
//! the next round's poses go to the boxes by how likely each is the best one (Thompson sampling
//! on each box's successes and failures), and each box's (x_t, alpha_t) are drawn from a kernel
//! density around its successes, mixed with the uniform draw of method.md section 6 so that no
//! part of the range is ever ruled out. Collision filtering is unchanged: a drawn pose is still
//! kept only when it is collision-free.

use std::collections::BTreeMap;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::Plan;
use super::variations::XRange;

/// The share of a refined round's draws that stay uniform over the box's range.
pub const UNIFORM_SHARE: f64 = 0.2;

/// Posterior draws that estimate how likely each box is the best.
const THOMPSON_DRAWS: usize = 4096;

/// The narrowest kernel, as a share of the range it draws in: 2 mm and 0.8 degrees on the
/// colander's 200 mm and 80 degrees, so that two successes on top of each other still draw around
/// them, not on them (within 1 mm and 0.5 degrees of a held pose, 96% of the colander's poses
/// hold too: BENCHMARKS.md, "Refined sampling").
const MIN_BANDWIDTH_SHARE: f64 = 0.01;
/// The widest kernel, as a share of the range: a success with no other near it.
const MAX_BANDWIDTH_SHARE: f64 = 0.25;

/// One trial of a pose on a box, as the proposal learns from it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxTrial {
    /// The box's decomposition node.
    pub node_id: usize,
    /// The pose's translation along the hand's x from the aligned pose, metres.
    pub x_t_m: f64,
    /// The pose's rotation about the hand's x from the aligned pose, radians.
    pub alpha_t_rad: f64,
    /// Whether the hand held the object.
    pub held: bool,
}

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
        let trials = plan.grasps.iter().zip(held).filter_map(|(grasp, &held)| {
            let node_id = plan.box_reports[grasp.box_id?].node_id;
            Some(BoxTrial { node_id, x_t_m: grasp.x_t_m, alpha_t_rad: grasp.alpha_t_rad, held })
        });
        self.add_trials(trials);
    }

    /// Add one round given as its trials (a grasps file read back, `plan --refine`).
    pub fn add_trials(&mut self, trials: impl IntoIterator<Item = BoxTrial>) {
        for trial in trials {
            let history = self.boxes.entry(trial.node_id).or_default();
            history.trials += 1;
            if trial.held {
                history.successes.push((trial.x_t_m, trial.alpha_t_rad));
            }
        }
        self.rounds += 1;
    }

    /// How many poses each box gets in the next round: `per_box` for each box with a
    /// collision-free range (`Some(node_id)`), shared by the chance that the box has the highest
    /// success rate, its rate drawn from Beta(1 + successes, 1 + failures) (Thompson sampling: a
    /// box tried little keeps a share, a box that failed every time loses it). Boxes without a
    /// range (`None`) get none. Seeded by `seed` and the round.
    pub(crate) fn allocation(
        &self,
        boxes: &[Option<usize>],
        per_box: usize,
        seed: u64,
    ) -> Vec<usize> {
        let live: Vec<(usize, f64, f64)> = boxes
            .iter()
            .enumerate()
            .filter_map(|(i, node_id)| {
                let (held, trials) =
                    self.boxes.get(&(*node_id)?).map_or((0, 0), |h| (h.successes.len(), h.trials));
                Some((i, 1.0 + held as f64, 1.0 + trials.saturating_sub(held) as f64))
            })
            .collect();
        let mut out = vec![0; boxes.len()];
        if live.is_empty() {
            return out;
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(u64::MAX - u64::from(self.rounds));
        let mut wins = vec![0usize; live.len()];
        for _ in 0..THOMPSON_DRAWS {
            let rates = live.iter().map(|&(_, a, b)| beta(a, b, &mut rng));
            let best = rates.enumerate().fold((0, f64::NEG_INFINITY), |best, (k, rate)| {
                if rate > best.1 { (k, rate) } else { best }
            });
            wins[best.0] += 1;
        }
        // Largest remainders: the shares add up to exactly per_box x the live boxes.
        let total = per_box * live.len();
        let exact: Vec<f64> =
            wins.iter().map(|&w| w as f64 * total as f64 / THOMPSON_DRAWS as f64).collect();
        let mut given: Vec<usize> = exact.iter().map(|e| e.floor() as usize).collect();
        let mut order: Vec<usize> = (0..live.len()).collect();
        order.sort_by(|&a, &b| {
            (exact[b] - exact[b].floor()).total_cmp(&(exact[a] - exact[a].floor()))
        });
        for &k in order.iter().cycle().take(total - given.iter().sum::<usize>()) {
            given[k] += 1;
        }
        for (&(i, _, _), n) in live.iter().zip(given) {
            out[i] = n;
        }
        out
    }

    /// The sampler of box `node_id` over `range` and `|alpha_t| <= max_alpha_rad`: uniform when
    /// the box has had no success.
    pub(crate) fn sampler(
        &self,
        node_id: usize,
        range: &XRange,
        max_alpha_rad: f64,
    ) -> Sampler<'_> {
        let bounds = Bounds::of(range, max_alpha_rad);
        match self.boxes.get(&node_id) {
            Some(history) if !history.successes.is_empty() => Sampler::Kernel {
                bounds,
                bandwidths: bandwidths(&history.successes, &bounds),
                centers: &history.successes,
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
    fn of(range: &XRange, max_alpha_rad: f64) -> Self {
        Self { x_m: (range.min_m, range.max_m), alpha_rad: max_alpha_rad }
    }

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
pub(crate) enum Sampler<'a> {
    Uniform(Bounds),
    /// A Gaussian kernel on each earlier success, mixed with the uniform draw
    /// ([`UNIFORM_SHARE`]), truncated to the bounds.
    Kernel {
        bounds: Bounds,
        /// Each centre's kernel width in (x_t, alpha_t).
        bandwidths: Vec<(f64, f64)>,
        centers: &'a [(f64, f64)],
    },
}

impl Sampler<'_> {
    pub(crate) fn uniform(range: &XRange, max_alpha_rad: f64) -> Sampler<'static> {
        Sampler::Uniform(Bounds::of(range, max_alpha_rad))
    }

    pub(crate) fn draw(&self, rng: &mut ChaCha8Rng) -> (f64, f64) {
        match self {
            Sampler::Uniform(bounds) => bounds.uniform(rng),
            Sampler::Kernel { bounds, bandwidths, centers } => {
                if rng.random::<f64>() < UNIFORM_SHARE {
                    return bounds.uniform(rng);
                }
                let i = rng.random_range(0..centers.len());
                let ((cx, ca), bandwidth) = (centers[i], bandwidths[i]);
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

/// Each success's own kernel width per axis (a sample-point adaptive kernel): the distance to the
/// nearest other success, both axes scaled to their ranges, kept within
/// [`MIN_BANDWIDTH_SHARE`]..[`MAX_BANDWIDTH_SHARE`] of the range. A success among others draws
/// close to them; a lone (perhaps lucky) one draws widely around it. One width for the whole box
/// (Scott's rule on the successes' spread) is wide wherever they lie in several places (38 mm of
/// the colander's 195 mm range), and drew almost as a uniform round does (BENCHMARKS.md,
/// "Refined sampling"). All pairs: a box has at most a few hundred successes.
fn bandwidths(successes: &[(f64, f64)], bounds: &Bounds) -> Vec<(f64, f64)> {
    let width = (bounds.x_m.1 - bounds.x_m.0, 2.0 * bounds.alpha_rad);
    let scaled = |s: &(f64, f64)| {
        (
            if width.0 > 0.0 { s.0 / width.0 } else { 0.0 },
            if width.1 > 0.0 { s.1 / width.1 } else { 0.0 },
        )
    };
    successes
        .iter()
        .enumerate()
        .map(|(i, a)| {
            let a = scaled(a);
            let nearest = (successes.iter().enumerate())
                .filter(|&(j, _)| j != i)
                .map(|(_, b)| {
                    let b = scaled(b);
                    (a.0 - b.0).hypot(a.1 - b.1)
                })
                .fold(MAX_BANDWIDTH_SHARE, f64::min);
            let share = nearest.max(MIN_BANDWIDTH_SHARE);
            (share * width.0, share * width.1)
        })
        .collect()
}

/// A draw of Beta(a, b), as X / (X + Y) of two Gamma draws.
fn beta(a: f64, b: f64, rng: &mut ChaCha8Rng) -> f64 {
    let x = gamma(a, rng);
    let y = gamma(b, rng);
    x / (x + y)
}

/// A draw of Gamma(shape, 1) for shape >= 1 (Marsaglia and Tsang, 2000).
fn gamma(shape: f64, rng: &mut ChaCha8Rng) -> f64 {
    let d = shape - 1.0 / 3.0;
    let c = 1.0 / (9.0 * d).sqrt();
    loop {
        let (x, _) = standard_normal_pair(rng);
        let v = (1.0 + c * x).powi(3);
        if v <= 0.0 {
            continue;
        }
        let u = 1.0 - rng.random::<f64>();
        if u.ln() < 0.5 * x * x + d - d * v + d * v.ln() {
            return d * v;
        }
    }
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
    fn poses_go_to_the_boxes_likely_to_be_best_and_add_up() {
        let mut proposal = Proposal { rounds: 1, ..Proposal::default() };
        let history = |held: usize| BoxHistory { successes: vec![(0.0, 0.0); held], trials: 40 };
        proposal.boxes.insert(10, history(36));
        proposal.boxes.insert(11, history(13));
        proposal.boxes.insert(12, history(0));
        // Box 13 was never tried: Beta(1, 1) keeps it a share.
        let boxes = [Some(10), Some(11), None, Some(12), Some(13)];
        let shares = proposal.allocation(&boxes, 40, 0);
        assert_eq!(shares.iter().sum::<usize>(), 4 * 40);
        assert_eq!(shares[2], 0, "no range, no poses");
        assert!(shares[0] > 100 && shares[1] < 5 && shares[3] == 0, "{shares:?}");
        assert!(shares[4] > 10, "{shares:?}");
        assert_eq!(shares, proposal.allocation(&boxes, 40, 0), "seeded");
    }

    #[test]
    fn beta_draws_have_the_beta_mean() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for (a, b) in [(1.0, 1.0), (37.0, 5.0), (2.0, 41.0)] {
            let mean = (0..20_000).map(|_| beta(a, b, &mut rng)).sum::<f64>() / 20_000.0;
            assert!((mean - a / (a + b)).abs() < 0.01, "Beta({a}, {b}): {mean}");
        }
    }

    /// Rounds of 200 poses on a box whose poses hold only within 3 mm of three places along
    /// x_t (9% of its 200 mm range, alpha_t anywhere), as the colander's do: round 3, drawn
    /// around the successes of rounds 1 and 2, holds several times as often as the uniform round
    /// 1. (One Scott's-rule width for the box, 38 mm there, drew almost uniformly.)
    #[test]
    fn rounds_drawn_around_narrow_successes_find_them() {
        let holds = |x: f64| [-0.09, -0.045, 0.09].iter().any(|c| (x - c).abs() < 0.003);
        let range = range(-0.1, 0.1);
        let mut proposal = Proposal::default();
        let mut rates = Vec::new();
        for round in 0..3 {
            let mut rng = ChaCha8Rng::seed_from_u64(round);
            let sampler = proposal.sampler(1, &range, 0.7);
            let draws: Vec<(f64, f64)> = (0..200).map(|_| sampler.draw(&mut rng)).collect();
            let trials: Vec<BoxTrial> = draws
                .iter()
                .map(|&(x_t_m, alpha_t_rad)| BoxTrial {
                    node_id: 1,
                    x_t_m,
                    alpha_t_rad,
                    held: holds(x_t_m),
                })
                .collect();
            rates.push(trials.iter().filter(|t| t.held).count() as f64 / 200.0);
            proposal.add_trials(trials);
        }
        assert!(rates[0] < 0.15, "round 1 is uniform: {rates:?}");
        assert!(rates[2] > 3.0 * rates[0], "{rates:?}");
    }

    #[test]
    fn a_success_among_others_draws_close_and_a_lone_one_widely() {
        let bounds = Bounds { x_m: (0.0, 0.1), alpha_rad: 0.5 };
        // Three successes 2 mm apart at one end, one alone at the other.
        let successes = [(0.010, 0.0), (0.012, 0.0), (0.014, 0.0), (0.09, 0.0)];
        let widths = bandwidths(&successes, &bounds);
        // 2 mm is 2% of the 100 mm range: 2% of the alpha range (1 rad) too.
        for &(hx, ha) in &widths[..3] {
            assert!((hx - 0.002).abs() < 1e-12 && (ha - 0.02).abs() < 1e-12, "{hx} {ha}");
        }
        // The lone one is 76 mm from the nearest: the widest kernel, a quarter of the range.
        assert_eq!(widths[3], (0.025, 0.25));
        // Two successes on the same pose still draw around it; a single one, widely.
        let same = bandwidths(&[(0.05, 0.1), (0.05, 0.1)], &bounds);
        assert!(
            same.iter().all(|&(hx, ha)| (hx - 0.001).abs() < 1e-12 && (ha - 0.01).abs() < 1e-12)
        );
        assert_eq!(bandwidths(&[(0.05, 0.0)], &bounds), vec![(0.025, 0.25)]);
    }
}
