//! A model's identity by content: the hash every study result is keyed on.
//!
//! Two models with the same name are the same model only when their kernels compute the
//! same numbers from the same defaults. The content hash covers exactly that: the whole
//! kernel description as [`dump`] prints it (layout, mass-matrix sparsity, the cache, the
//! parameter programs and every function's schedule) and every parameter's default value
//! and every levelling unknown's start, to the bit. Notes and documentation are part of the
//! description too, so editing them changes the hash: a conservative choice (a result is
//! never reused for a model that might differ; at worst one is recomputed).

use std::fmt::Write as _;

use super::dump::dump;
use super::KernelDesc;

/// FNV-1a (64 bit) of `bytes`.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325_u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The content hash of a kernel description: 16 hex digits.
pub fn content_hash(d: &KernelDesc) -> String {
    let mut text = dump(d);
    text.push_str("\ndefaults:\n");
    for p in &d.layout.params {
        let bits = p.default.map(f64::to_bits);
        let _ = writeln!(text, "{} {:?}", p.name, bits);
    }
    for l in &d.layout.levels {
        let _ = writeln!(
            text,
            "level {} {:x} {:x}",
            l.param,
            l.start.to_bits(),
            l.scale.to_bits()
        );
    }
    format!("{:016x}", fnv1a(text.as_bytes()))
}
