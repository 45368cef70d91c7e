//! The simulator's integration tests in one test binary (one link instead of one a file).

mod lift_limits;
mod narrow_phase;
mod scene_trials;
mod trial;
