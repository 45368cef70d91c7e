//! One file per subcommand; `object` holds the options every command that reads an object shares.

pub mod decompose;
pub mod decomposition_args;
pub mod evaluate;
pub mod info;
pub mod object;
pub mod plan;
pub mod render;
pub mod simulate;
pub mod trials;
