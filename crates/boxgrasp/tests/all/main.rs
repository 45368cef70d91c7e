//! The core library's integration tests, one module per subject, in one test binary: one link
//! and one pool of test threads instead of a binary each (most of CI's build time). Filter a
//! subject with `cargo test -p boxgrasp --release --test all -- SUBJECT::`. The memory tests
//! count the whole process's heap, so they keep a binary of their own (`tests/memory.rs`).

#[path = "../support/mod.rs"]
mod support;

mod bad_input;
mod decomposition;
mod format_features;
mod fuzz_decomposition;
mod fuzz_readers;
mod geometry;
mod issue_15_bounded_input;
mod issue_15_min_volume_on_exact_input;
mod issue_15_min_volume_on_pacman;
mod issue_15_quoted_content;
mod mutated_input;
mod pacman_plans;
mod readers;
mod scenes;
