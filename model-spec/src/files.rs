//! Reading spec files safely: regular files only (never a FIFO, a device or a directory, which
//! could block or never end), at most [`MAX_FILE_BYTES`] each, valid UTF-8.

use std::io::Read;
use std::path::Path;

use crate::limits::MAX_FILE_BYTES;

/// Reads a spec file, or says why it cannot be read (the caller names the file).
pub fn read_spec_file(path: &Path) -> Result<String, String> {
    // Check before opening: opening a FIFO for reading blocks until a writer appears.
    let meta = std::fs::metadata(path).map_err(|e| e.to_string())?;
    regular(&meta)?;
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    // The path may have been replaced between the two calls; check what was opened.
    regular(&file.metadata().map_err(|e| e.to_string())?)?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| e.to_string())?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(too_big());
    }
    String::from_utf8(bytes).map_err(|e| {
        format!(
            "it is not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        )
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
    if meta.len() > MAX_FILE_BYTES {
        return Err(too_big());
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
        let e = read_spec_file(&dir).unwrap_err();
        assert!(e.contains("a directory"), "{e}");
        #[cfg(unix)]
        {
            let e = read_spec_file(Path::new("/dev/zero")).unwrap_err();
            assert!(e.contains("not a regular file"), "{e}");
        }
    }
}
