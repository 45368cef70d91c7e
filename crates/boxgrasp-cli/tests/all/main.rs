//! The command line's integration tests, one module per command or subject, in one test binary
//! (one link and one pool of test threads instead of a binary each: most of CI's build time).
//! Filter one with `cargo test -p boxgrasp-cli --release --test all -- SUBJECT::`.

#[path = "../../../boxgrasp/tests/support/fuzz_budget.rs"]
mod fuzz_budget;
#[path = "../../../boxgrasp/tests/support/scratch.rs"]
mod scratch;
#[path = "../../../boxgrasp/tests/support/shared_data.rs"]
mod shared_data;

mod batch;
mod cli_conventions;
mod decompose;
mod evaluate;
mod fuzz_files;
mod info;
mod json_schema;
mod plan_command;
mod render;
mod scene;
mod scene_flag;
mod schemas;
mod simulate;
mod stdio;
