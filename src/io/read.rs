//! Inputs read safely: a regular file only (a FIFO, socket or device is refused, not
//! opened), as bytes or as UTF-8 text.

use std::path::Path;

/// The bytes of the regular file at `path` (a symbolic link followed). A FIFO, socket or
/// device is refused, not opened: reading one would block for ever or never end.
///
/// # Errors
/// The operating system's error, or `InvalidInput` "not a regular file".
pub fn read_regular(path: &Path) -> std::io::Result<Vec<u8>> {
    let m = std::fs::metadata(path)?;
    if m.is_dir() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::IsADirectory,
            "a directory, not a file",
        ));
    }
    if !m.is_file() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file (a FIFO, socket or device)",
        ));
    }
    std::fs::read(path)
}

/// [`read_regular`] as UTF-8 text.
///
/// # Errors
/// As [`read_regular`], or `InvalidData` when the bytes are not UTF-8.
pub fn read_regular_text(path: &Path) -> std::io::Result<String> {
    String::from_utf8(read_regular(path)?)
        .map_err(|_| std::io::Error::new(std::io::ErrorKind::InvalidData, "not UTF-8 text"))
}
