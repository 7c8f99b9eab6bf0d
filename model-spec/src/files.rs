//! Reading spec files safely: regular files only (never a FIFO, a device or a directory, which
//! could block or never end), at most [`MAX_FILE_BYTES`] each, valid UTF-8.

use std::fmt;
use std::io::Read;
use std::path::Path;

use crate::limits::MAX_FILE_BYTES;

/// Why a spec file cannot be read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ReadError {
    /// It cannot be opened or read, or is not a regular file.
    Unreadable(String),
    /// It is larger than [`MAX_FILE_BYTES`]; `text` is its beginning, up to the limit.
    TooLarge {
        /// The first [`MAX_FILE_BYTES`] bytes (invalid UTF-8 replaced by U+FFFD).
        text: String,
    },
    /// It is not UTF-8: the first invalid byte is at `offset`; `text` is the file with invalid
    /// bytes replaced (the same up to `offset`), to show where.
    NotUtf8 {
        /// Byte offset of the first invalid byte.
        offset: usize,
        /// The text, invalid bytes replaced by U+FFFD.
        text: String,
    },
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReadError::Unreadable(why) => f.write_str(why),
            ReadError::TooLarge { .. } => f.write_str(&too_big()),
            ReadError::NotUtf8 { offset, text } => {
                let before = &text[..*offset];
                let line = before.matches('\n').count() + 1;
                let col = before[before.rfind('\n').map_or(0, |i| i + 1)..]
                    .chars()
                    .count()
                    + 1;
                write!(
                    f,
                    "it is not UTF-8 text (invalid byte at line {line}, column {col})"
                )
            }
        }
    }
}

/// Reads a spec file, or says why it cannot be read (the caller names the file).
pub fn read_spec_file(path: &Path) -> Result<String, ReadError> {
    let io = |e: std::io::Error| ReadError::Unreadable(e.to_string());
    // Check before opening: opening a FIFO for reading blocks until a writer appears.
    let meta = std::fs::metadata(path).map_err(io)?;
    regular(&meta).map_err(ReadError::Unreadable)?;
    let file = std::fs::File::open(path).map_err(io)?;
    // The path may have been replaced between the two calls; check what was opened.
    regular(&file.metadata().map_err(io)?).map_err(ReadError::Unreadable)?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        bytes.truncate(MAX_FILE_BYTES as usize);
        return Err(ReadError::TooLarge {
            text: String::from_utf8_lossy(&bytes).into_owned(),
        });
    }
    String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        ReadError::NotUtf8 {
            offset,
            text: String::from_utf8_lossy(e.as_bytes()).into_owned(),
        }
    })
}

fn regular(meta: &std::fs::Metadata) -> Result<(), String> {
    if !meta.is_file() {
        let kind = if meta.is_dir() {
            "a directory"
        } else {
            "not a regular file (a FIFO, socket or device)"
        };
        return Err(format!("it is {kind}; a spec file must be a regular file"));
    }
    Ok(())
}

fn too_big() -> String {
    format!(
        "it is larger than {} KiB, the limit for one spec file",
        MAX_FILE_BYTES / 1024
    )
}

/// The error for a spec text given as a string that is over the file limit, if it is.
pub(crate) fn check_text_size(text: &str) -> Result<(), String> {
    if text.len() as u64 > MAX_FILE_BYTES {
        Err(too_big())
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_what_is_not_a_regular_file() {
        let dir = std::env::temp_dir();
        let e = read_spec_file(&dir).unwrap_err().to_string();
        assert!(e.contains("a directory"), "{e}");
        #[cfg(unix)]
        {
            let e = read_spec_file(Path::new("/dev/zero"))
                .unwrap_err()
                .to_string();
            assert!(e.contains("not a regular file"), "{e}");
        }
    }
}
