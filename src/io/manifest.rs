//! The manifest of a published set ([`MANIFEST`], each file's name and SHA-256), read
//! back and checked: a file is vouched for ([`vouch`]) when the manifest beside it
//! names its bytes.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::names::dir_of;
use super::read::read_regular;

/// The manifest of a file set, written last into its directory.
pub const MANIFEST: &str = "chart-set.json";

/// The manifest of a published set: each file's name and SHA-256, in the order
/// written. A manifest with no files vouches for nothing (a set is being replaced
/// where none was vouched for before).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Always `"retrorig file set"`.
    pub format: String,
    /// The files of the set.
    pub files: Vec<ManifestEntry>,
}

/// One file of a [`Manifest`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ManifestEntry {
    /// File name inside the set's directory.
    pub name: String,
    /// SHA-256 of its bytes, lower-case hex.
    pub sha256: String,
}

const MANIFEST_FORMAT: &str = "retrorig file set";

/// SHA-256 of `bytes` as lower-case hex: the hash of every file a manifest lists and
/// the provenance hash of a data file (`crate::data` re-exports it).
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

impl Manifest {
    pub(super) fn of(files: &[(&str, &[u8])]) -> Manifest {
        Manifest {
            format: MANIFEST_FORMAT.to_string(),
            files: files
                .iter()
                .map(|(name, bytes)| ManifestEntry {
                    name: (*name).to_string(),
                    sha256: sha256_hex(bytes),
                })
                .collect(),
        }
    }

    pub(super) fn bytes(&self) -> Vec<u8> {
        let mut b = serde_json::to_vec_pretty(self).unwrap_or_default();
        b.push(b'\n');
        b
    }

    /// The entry naming `name`.
    pub fn entry(&self, name: &str) -> Option<&ManifestEntry> {
        self.files.iter().find(|e| e.name == name)
    }
}

/// A set's manifest or file that a reader cannot trust.
#[derive(Debug, thiserror::Error)]
pub enum SetError {
    /// The manifest or a file could not be read.
    #[error("could not read {}: {source}", path.display())]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The manifest is not one this tool wrote.
    #[error("{} is not a file-set manifest: {message}", path.display())]
    BadManifest { path: PathBuf, message: String },
    /// The file is not the one the manifest names.
    #[error("{} is not the file {} names (edited since, or a run replacing the chart was interrupted or is under way): make the chart again, or use the chart the manifest names", path.display(), manifest.display())]
    NotVouched { path: PathBuf, manifest: PathBuf },
    /// No manifest beside the file vouches for it.
    #[error("{}: no {MANIFEST} beside it vouches for it (copy the chart's whole set, its {MANIFEST} with it, or make the chart again with `retrorig design`)", path.display())]
    NoManifest { path: PathBuf },
}

/// The manifest in `dir`, or `None` when there is none.
///
/// # Errors
/// [`SetError`] when it exists but cannot be read or is not a manifest.
pub fn read_manifest(dir: &Path) -> Result<Option<Manifest>, SetError> {
    let path = dir.join(MANIFEST);
    let text = match read_regular(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(source) => return Err(SetError::Read { path, source }),
    };
    let m: Manifest = serde_json::from_slice(&text).map_err(|e| SetError::BadManifest {
        path: path.clone(),
        message: e.to_string(),
    })?;
    if m.format != MANIFEST_FORMAT {
        return Err(SetError::BadManifest {
            path,
            message: format!("format is {:?}", m.format),
        });
    }
    Ok(Some(m))
}

/// Check that `bytes`, read from `path`, are the file the manifest beside it names.
///
/// # Errors
/// [`SetError::NoManifest`] when no manifest is beside the file (nothing vouches for
/// it), [`SetError::NotVouched`] when the manifest does not name these bytes,
/// [`SetError`] when the manifest cannot be read.
pub fn vouch(path: &Path, bytes: &[u8]) -> Result<(), SetError> {
    let dir = dir_of(path);
    let Some(m) = read_manifest(dir)? else {
        return Err(SetError::NoManifest {
            path: path.to_path_buf(),
        });
    };
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
    let sha = sha256_hex(bytes);
    match m.entry(name) {
        Some(e) if e.sha256 == sha => Ok(()),
        _ => Err(SetError::NotVouched {
            path: path.to_path_buf(),
            manifest: dir.join(MANIFEST),
        }),
    }
}
