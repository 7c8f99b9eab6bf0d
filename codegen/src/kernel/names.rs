//! Identifiers for generated code: spec names made legal, and unique where they share a
//! namespace.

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sanitized_names_are_identifiers() {
        assert_eq!(sanitize("trailer.pitch"), "trailer_pitch");
        assert_eq!(sanitize("4L"), "_4L");
        assert_eq!(sanitize(""), "_");
        assert_eq!(sanitize("ä-b"), "__b");
    }
}
