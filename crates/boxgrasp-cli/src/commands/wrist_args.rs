//! `--wrist` and `--approach-m`, shared by `simulate` and `evaluate`: how the palm is held during
//! the trial (issue 17).

use boxgrasp::planning::Method;
use boxgrasp::simulation::{TrialSettings, WristMode};
use boxgrasp_sim::Scene;

/// How the palm is held, and whether the hand approaches before it closes.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct WristArgs {
    /// `fixed` (the authors' model: the palm fixed at the pose) or `compliant` (a 6-DoF
    /// spring-damper to the wrist, like an arm under impedance control; stiffness and damping
    /// in the hand file's `[simulation.wrist]`). Default: the hand file's, fixed. `evaluate`
    /// runs the box method both ways, its compliant rows beside its fixed-palm rows.
    #[arg(long, value_enum)]
    pub wrist: Option<WristArg>,
    /// Approach, then close: the hand starts this far behind its pose along its approach axis
    /// (m) and moves in at the hand file's speed (0.05 m/s) while the fingers close.
    #[arg(long = "approach-m", value_name = "M")]
    pub approach_m: Option<f64>,
}

/// `--wrist`.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum WristArg {
    Fixed,
    Compliant,
}

impl WristArgs {
    /// `settings` with the palm held as asked.
    ///
    /// # Errors
    /// An approach distance that is not 0 to 0.5 m.
    pub fn apply(&self, settings: TrialSettings) -> anyhow::Result<TrialSettings> {
        if let Some(d) = self.approach_m
            && !(d.is_finite() && (0.0..=0.5).contains(&d))
        {
            anyhow::bail!("--approach-m {d}: give a distance from 0 to 0.5 m");
        }
        Ok(TrialSettings {
            wrist: self.wrist.map(|w| match w {
                WristArg::Fixed => WristMode::Fixed,
                WristArg::Compliant => WristMode::Compliant,
            }),
            approach_m: self.approach_m,
            ..settings
        })
    }
}

/// The scenes each method of `evaluate` runs on: `scene` itself, and when its wrist is
/// compliant the box method also on a fixed-palm copy, first (Table I's fixed rows beside the
/// compliant ones); the baseline keeps the fixed palm.
pub fn scenes_of_methods(scene: &Scene, methods: &[Method]) -> Vec<(Method, Scene)> {
    let fixed = || {
        let mut s = scene.clone();
        s.config.wrist.mode = WristMode::Fixed;
        s
    };
    let compliant = scene.config.wrist.mode == WristMode::Compliant;
    let mut out = Vec::new();
    for &method in methods {
        out.push((method, fixed()));
        if compliant && method == Method::Mvbb {
            out.push((method, scene.clone()));
        }
    }
    out
}
