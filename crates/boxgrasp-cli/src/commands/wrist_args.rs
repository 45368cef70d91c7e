//! `--wrist`, `--approach-m` and `--closing-gravity`, shared by `simulate` and `evaluate`: how
//! the palm is held while the hand closes, and what holds the object (issue 17).

use boxgrasp::planning::Method;
use boxgrasp::simulation::{TrialSettings, WristMode};
use boxgrasp_sim::Scene;

/// How the palm is held, whether the hand approaches before it closes, and whether the object
/// weighs on the table meanwhile.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct WristArgs {
    /// `fixed` (the authors' model: the palm fixed at the pose) or `compliant` (a 6-DoF
    /// spring-damper to the wrist, like an arm under impedance control; stiffness, damping and
    /// `model`, admittance or coupled, in the hand file's `[simulation.wrist]`). Default: the
    /// hand file's, fixed. `evaluate` runs the box method both ways, its compliant rows beside
    /// its fixed-palm rows.
    #[arg(long, value_enum)]
    pub wrist: Option<WristArg>,
    /// Approach, then close: the hand starts this far behind its pose along its approach axis
    /// (m) and moves in at the hand file's speed (0.05 m/s) while the fingers close.
    #[arg(long = "approach-m", value_name = "M", allow_negative_numbers = true)]
    pub approach_m: Option<f64>,
    /// The object's weight on the table while the hand closes, as gravity on the object alone
    /// (m/s^2; 9.81: a real table, the arm carrying the hand). Default: the hand file's, 0, as
    /// in the authors' ADAMS model, where nothing but the fingers moves the object.
    #[arg(long = "closing-gravity", value_name = "M_S2", allow_negative_numbers = true)]
    pub closing_gravity_m_s2: Option<f64>,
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
        if let Some(g) = self.closing_gravity_m_s2
            && !(g.is_finite() && (0.0..=100.0).contains(&g))
        {
            anyhow::bail!("--closing-gravity {g}: give 0 to 100 m/s^2 (9.81: Earth's)");
        }
        Ok(TrialSettings {
            wrist: self.wrist.map(|w| match w {
                WristArg::Fixed => WristMode::Fixed,
                WristArg::Compliant => WristMode::Compliant,
            }),
            approach_m: self.approach_m,
            closing_gravity_m_s2: self.closing_gravity_m_s2,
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
