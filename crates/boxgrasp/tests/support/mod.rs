//! Shared by the integration tests (and, through `#[path]`, the benchmarks).
#![allow(dead_code)]

pub mod exhaustive;
pub mod pacman;
pub mod shapes;
