//! The hand closing in air, with no object: how fast and how far its fingers close (the check of
//! the hand model against the ADAMS run, method.md section 8).

use crate::config::SimulationConfig;
use crate::hand_body::{HandHandFriction, actuate, build_hand, rolling_angles_rad};

/// The rolling joints' angles per axis (radians; by finger in the hand file's order, proximal
/// first) at each of `times_s` (ascending) of a free closing at the configured time step.
pub fn free_closing(config: &SimulationConfig, times_s: &[f64]) -> Vec<Vec<Vec<f64>>> {
    let mut world = crate::trial::hand_world(config, config.time_step_s, config.solver_iterations);
    let hand = build_hand(&mut world, config);
    let hooks = HandHandFriction { friction: config.hand_hand_friction };
    let mut t_s = 0.0;
    let mut samples = Vec::with_capacity(times_s.len());
    for &until in times_s {
        while t_s + 0.5 * config.time_step_s < until {
            actuate(&mut world, &hand, t_s);
            world.step_with_events(&hooks, &());
            t_s += config.time_step_s;
        }
        samples.push(rolling_angles_rad(&world, &hand));
    }
    samples
}

/// How far the palm moves in a free closing of `until_s` seconds with the wrist of `config`
/// (`None`: a fixed palm). With nothing to touch, only the fingers' stops on the palm act, and
/// those are the hand's own forces: a compliant wrist must not yield to them.
pub fn free_closing_palm_motion(
    config: &SimulationConfig,
    until_s: f64,
) -> Option<boxgrasp::simulation::PalmMotion> {
    let mut world = crate::trial::hand_world(config, config.time_step_s, config.solver_iterations);
    let hand = build_hand(&mut world, config);
    let mut mount = crate::wrist::mount_palm(&mut world, &hand, config)?;
    let hooks = HandHandFriction { friction: config.hand_hand_friction };
    let mut t_s = 0.0;
    while t_s + 0.5 * config.time_step_s < until_s {
        actuate(&mut world, &hand, t_s);
        mount.before_step(&mut world, &hand, t_s, config.time_step_s);
        world.step_with_events(&hooks, &());
        mount.after_step(&mut world, &hand, None);
        t_s += config.time_step_s;
    }
    Some(mount.motion)
}
