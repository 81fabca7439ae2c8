//! The catalogue read: the four data files, from a directory, from bytes or as
//! embedded, through the readers of [`super::csv_files`] and [`super::system`] into a
//! [`Catalogue`].

use std::path::Path;

use super::catalogue::Catalogue;
use super::{
    csv_files, sha256_hex, system, DataError, Source, PARACHUTES_FILE, PRIMARY_MOTORS_FILE,
    SUSTAINER_MOTORS_FILE, SYSTEM_FILE,
};

const EMBEDDED: [(&str, &str); 4] = [
    (PARACHUTES_FILE, include_str!("../../data/parachutes.csv")),
    (
        PRIMARY_MOTORS_FILE,
        include_str!("../../data/primary-motors.csv"),
    ),
    (
        SUSTAINER_MOTORS_FILE,
        include_str!("../../data/sustainer-motors.csv"),
    ),
    (SYSTEM_FILE, include_str!("../../data/system.json")),
];

/// The embedded text of the catalogue file `name` (empty for another name).
pub(crate) fn embedded_text(name: &str) -> &'static str {
    EMBEDDED
        .iter()
        .find(|(n, _)| *n == name)
        .map_or("", |(_, t)| t)
}

impl Catalogue {
    /// The report's system, compiled into the binary from `data/`.
    ///
    /// # Errors
    /// Only if the embedded data were broken (a test guards against it).
    pub fn embedded() -> Result<Catalogue, DataError> {
        let files = EMBEDDED.map(|(name, text)| (name, text.as_bytes()));
        Catalogue::from_bytes(&files)
    }

    /// Reads the four data files from `dir`.
    ///
    /// # Errors
    /// [`DataError::Io`] naming a missing or unreadable file, or
    /// [`DataError::Invalid`] for bad content.
    pub fn load_dir(dir: &Path) -> Result<Catalogue, DataError> {
        let mut contents = Vec::with_capacity(EMBEDDED.len());
        for (name, _) in EMBEDDED {
            let path = dir.join(name);
            let bytes = crate::io::read_regular(&path).map_err(|source| DataError::Io {
                path: path.clone(),
                source,
            })?;
            contents.push((name, bytes));
        }
        let files: Vec<(&str, &[u8])> = contents.iter().map(|(n, b)| (*n, b.as_slice())).collect();
        Catalogue::from_bytes(&files)
    }

    /// Builds a catalogue from `(file name, bytes)` pairs; all four names must be present.
    ///
    /// # Errors
    /// [`DataError::Invalid`] for a missing file or bad content.
    pub fn from_bytes(files: &[(&str, &[u8])]) -> Result<Catalogue, DataError> {
        let get = |name: &str| {
            files
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, b)| *b)
                .ok_or_else(|| DataError::invalid(name, 1, "file", "missing"))
        };
        let parachutes = csv_files::parachutes(get(PARACHUTES_FILE)?)?;
        let primary_motors = csv_files::motors(PRIMARY_MOTORS_FILE, get(PRIMARY_MOTORS_FILE)?)?;
        let sustainer_motors =
            csv_files::motors(SUSTAINER_MOTORS_FILE, get(SUSTAINER_MOTORS_FILE)?)?;
        let (system, primary, sustainer) =
            system::read(get(SYSTEM_FILE)?, primary_motors, sustainer_motors)?;
        let sources = EMBEDDED
            .iter()
            .filter_map(|(name, _)| get(name).ok().map(|b| (name, b)))
            .map(|(name, bytes)| Source {
                file: name.to_string(),
                sha256: sha256_hex(bytes),
            })
            .collect();
        Ok(Catalogue {
            parachutes,
            primary,
            sustainer,
            system,
            sources,
        })
    }
}
