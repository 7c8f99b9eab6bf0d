//! Integration tests live in tests/tests; this library holds what several of them share.

pub mod embed;
