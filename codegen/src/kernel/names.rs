//! Identifiers for generated code: spec names made legal, and unique where they share a
//! namespace.
//!
//! Every identifier the kernel description hands to a backend is legal in Rust and in C:
//! ASCII, not a keyword of either language, not starting with `_` (which Rust forbids alone
//! and C reserves), and unique among the names of its namespace (the fields of the values
//! struct, the locals of a function). A clash is resolved by a numeric suffix.

use std::collections::HashSet;

/// Keywords of Rust (strict, reserved and weak) and C99/C11, the object-like macros of
/// `<math.h>`, and names the generated code itself uses in the same scope.
const RESERVED: &[&str] = &[
    // Rust
    "as",
    "async",
    "await",
    "break",
    "const",
    "continue",
    "crate",
    "dyn",
    "else",
    "enum",
    "extern",
    "false",
    "fn",
    "for",
    "if",
    "impl",
    "in",
    "let",
    "loop",
    "match",
    "mod",
    "move",
    "mut",
    "pub",
    "ref",
    "return",
    "self",
    "Self",
    "static",
    "struct",
    "super",
    "trait",
    "true",
    "type",
    "unsafe",
    "use",
    "where",
    "while",
    "abstract",
    "become",
    "box",
    "do",
    "final",
    "gen",
    "macro",
    "override",
    "priv",
    "try",
    "typeof",
    "unsized",
    "virtual",
    "yield",
    "union",
    "macro_rules",
    // C
    "auto",
    "case",
    "char",
    "default",
    "double",
    "float",
    "goto",
    "inline",
    "int",
    "long",
    "register",
    "restrict",
    "short",
    "signed",
    "sizeof",
    "switch",
    "typedef",
    "unsigned",
    "void",
    "volatile",
    "bool",
    "NULL",
    "NAN",
    "INFINITY",
    "errno",
    "main",
    // Object-like macros of <math.h> (C99 and POSIX), which the C backend includes.
    "HUGE_VAL",
    "HUGE_VALF",
    "HUGE_VALL",
    "FP_NAN",
    "FP_INFINITE",
    "FP_ZERO",
    "FP_SUBNORMAL",
    "FP_NORMAL",
    "FP_ILOGB0",
    "FP_ILOGBNAN",
    "MATH_ERRNO",
    "MATH_ERREXCEPT",
    "math_errhandling",
    "M_E",
    "M_LOG2E",
    "M_LOG10E",
    "M_LN2",
    "M_LN10",
    "M_PI",
    "M_PI_2",
    "M_PI_4",
    "M_1_PI",
    "M_2_PI",
    "M_2_SQRTPI",
    "M_SQRT2",
    "M_SQRT1_2",
];

/// A spec name as identifier text (`trailer.pitch` → `trailer_pitch`): ASCII letters,
/// digits and `_`, never starting with a digit, never empty.
pub fn sanitize(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        format!("_{s}")
    } else {
        s
    }
}

/// True when `s` may be used as an identifier in every backend's language.
pub fn is_legal(s: &str) -> bool {
    s.starts_with(|c: char| c.is_ascii_alphabetic())
        && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !RESERVED.contains(&s)
}

/// A set of identifiers sharing one scope.
#[derive(Clone, Debug, Default)]
pub struct Namespace {
    used: HashSet<String>,
}

impl Namespace {
    /// An empty namespace.
    pub fn new() -> Self {
        Self::default()
    }

    /// A legal identifier close to `name`, not yet used in this namespace; it is now used.
    pub fn claim(&mut self, name: &str) -> String {
        let mut base = sanitize(name);
        if !base.starts_with(|c: char| c.is_ascii_alphabetic()) {
            base.insert(0, 'n');
        }
        if RESERVED.contains(&base.as_str()) {
            base.push('_');
        }
        let mut candidate = base.clone();
        let mut k = 2;
        while self.used.contains(&candidate) {
            candidate = format!("{base}_{k}");
            k += 1;
        }
        self.used.insert(candidate.clone());
        candidate
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn claimed_names_are_legal_and_unique() {
        let mut ns = Namespace::new();
        assert_eq!(ns.claim("ms"), "ms");
        assert_eq!(ns.claim("ms"), "ms_2");
        assert_eq!(ns.claim("ms"), "ms_3");
        assert_eq!(ns.claim("_"), "n_");
        assert_eq!(ns.claim("type"), "type_");
        assert_eq!(ns.claim("int"), "int_");
        assert_eq!(ns.claim("4L"), "n_4L");
        assert_eq!(ns.claim("a.b"), "a_b");
        assert_eq!(ns.claim("a_b"), "a_b_2");
        assert_eq!(ns.claim("M_PI"), "M_PI_");
        for s in ["n_", "type_", "int_", "n_4L", "ms_2"] {
            assert!(is_legal(s), "{s}");
        }
    }

    #[test]
    fn sanitized_names_are_identifiers() {
        assert_eq!(sanitize("trailer.pitch"), "trailer_pitch");
        assert_eq!(sanitize("4L"), "_4L");
        assert_eq!(sanitize(""), "_");
        assert_eq!(sanitize("ä-b"), "__b");
    }
}
