//! Value checks shared by every setting: positive, non-negative, no duplicates. The lowest
//! layer of the crate's settings: it knows values, not studies.

use std::collections::HashSet;

use crate::error::ConfigError;

/// `Ok(v)` when `v` is finite and positive.
pub fn positive(what: &'static str, value: f64) -> Result<f64, ConfigError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ConfigError::NotPositive { what, value })
    }
}

/// `Ok(v)` when `v` is finite and not negative.
pub fn non_negative(what: &'static str, value: f64) -> Result<f64, ConfigError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ConfigError::Negative { what, value })
    }
}

/// `Ok(())` when no two of `items` print the same (linear time, so a list of a million seeds
/// is checked in milliseconds).
pub fn no_duplicates<T: std::fmt::Display>(
    what: &'static str,
    items: &[T],
) -> Result<(), ConfigError> {
    let mut seen = HashSet::with_capacity(items.len());
    for a in items {
        let text = a.to_string();
        if seen.contains(&text) {
            return Err(ConfigError::Duplicate { what, value: text });
        }
        seen.insert(text);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duplicates_are_named() {
        assert!(no_duplicates("seed", &[1, 2, 3]).is_ok());
        let e = no_duplicates("speed", &[40.0, 60.0, 40.0]).unwrap_err();
        assert_eq!(e.to_string(), "speed `40` is listed twice");
    }
}
