//! One module per subcommand.

pub mod bench;
pub mod bump;
pub mod check;
pub mod export;
pub mod models;
pub mod sensitivity;
pub mod simulate;
pub mod slurm;
pub mod study;
