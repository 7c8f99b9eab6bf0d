//! Support for the workspace-level tests (which live in `tests/tests`): a generator of random
//! specs ([`specgen`]) and the runner that states what every spec must end in ([`pipeline`]),
//! shared by the never-panics test and the fuzz targets in `fuzz/`; the embedding test
//! support ([`embed`]: the C compiler, the FMPy virtual environment).

pub mod embed;
pub mod pipeline;
pub mod specgen;
