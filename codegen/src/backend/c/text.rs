//! C source text: string literals, comments, array parameters.

/// A C string literal of `s`: quotes, backslashes and control characters escaped, every
/// byte outside printable ASCII written in octal (so the file is plain ASCII).
pub fn string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for b in s.bytes() {
        match b {
            b'"' => out.push_str("\\\""),
            b'\\' => out.push_str("\\\\"),
            // `??x` would be a trigraph in strict C99.
            b'?' => out.push_str("\\?"),
            0x20..=0x7e => out.push(b as char),
            _ => out.push_str(&format!("\\{b:03o}")),
        }
    }
    out.push('"');
    out
}

/// Text safe inside a `/* */` comment: no `*/`, ASCII only (`·` becomes `*`, `…` `...`,
/// anything else outside ASCII `?`).
pub fn comment(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '·' => out.push('*'),
            '…' => out.push_str("..."),
            '\n' => out.push('\n'),
            c if c.is_ascii() && !c.is_ascii_control() => out.push(c),
            _ => out.push('?'),
        }
    }
    out.replace("*/", "* /")
}

/// `double name[SIZE]` (or `const double`), or a pointer when the size is zero (C forbids
/// zero-length arrays).
pub fn array(constness: &str, name: &str, size: &str, n: usize) -> String {
    if n > 0 {
        format!("{constness}double {name}[{size}]")
    } else {
        format!("{constness}double *{name}")
    }
}

/// A `switch` over an index returning one string per case, `0` (null) out of range.
pub fn string_switch(signature: &str, values: &[&str]) -> String {
    let mut s = format!("{signature}\n{{\n    switch (i) {{\n");
    for (k, v) in values.iter().enumerate() {
        s.push_str(&format!("    case {k}: return {};\n", string(v)));
    }
    s.push_str("    default: return 0;\n    }\n}\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strings_and_comments_are_plain_ascii_c() {
        assert_eq!(string(r#"a "b" \ ??="#), r#""a \"b\" \\ \?\?=""#);
        assert_eq!(string("q̇"), "\"q\\314\\207\"");
        assert_eq!(comment("x */ y·z ö"), "x * / y*z ?");
        assert_eq!(array("const ", "u", "M_N_INPUT", 0), "const double *u");
        assert_eq!(array("", "y", "M_N_OUTPUT", 3), "double y[M_N_OUTPUT]");
    }
}
