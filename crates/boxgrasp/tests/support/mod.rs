//! Shared by the integration tests (and, through `#[path]`, the benchmarks).
#![allow(dead_code, unused_imports)]

pub mod exhaustive;
pub mod fuzz_budget;
pub mod pacman;
pub mod scratch;
pub mod shapes;
// `pacman.rs` holds `shared_data.rs` (benches include `pacman.rs` alone): one copy of it.
pub use pacman::shared_data;
