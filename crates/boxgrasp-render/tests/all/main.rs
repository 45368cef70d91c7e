//! The figures' integration tests in one test binary (one link instead of one a file).

#[path = "../common/mod.rs"]
mod common;
#[path = "../../../boxgrasp/tests/support/scratch.rs"]
mod scratch;

mod builtin_mug;
mod figure_size;
mod figures;
mod scene_glb;
