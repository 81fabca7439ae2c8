//! One data set: the catalogue (parachutes, motors, system) and the variable
//! distributions, from the embedded defaults or a directory, with the hash of every file
//! for provenance.

use std::path::Path;

use crate::catalogue::{sha256_hex, Catalogue, CatalogueError, Source};
use crate::sampling::{Scenario, EMBEDDED_VARIABLES};

/// File name of the variable distributions inside a data directory.
pub const VARIABLES_FILE: &str = "variables.json";

/// Everything the tool reads from `data/`.
#[derive(Debug, Clone)]
pub struct Dataset {
    /// Catalogues and system settings.
    pub catalogue: Catalogue,
    /// The report's standard case: the 14 variables' distributions.
    pub scenario: Scenario,
    /// Every file read, with its SHA-256.
    pub sources: Vec<Source>,
}

/// Error loading a data set: one line naming the file.
#[derive(Debug, thiserror::Error)]
pub enum DatasetError {
    /// A catalogue file is wrong or unreadable.
    #[error(transparent)]
    Catalogue(#[from] CatalogueError),
    /// The variables file is wrong or unreadable.
    #[error("{0}")]
    Variables(String),
}

impl Dataset {
    /// The embedded report system.
    ///
    /// # Errors
    /// Only if the embedded data were broken (tests guard against it).
    pub fn embedded() -> Result<Dataset, DatasetError> {
        let catalogue = Catalogue::embedded()?;
        let scenario = Scenario::from_json(EMBEDDED_VARIABLES, VARIABLES_FILE)
            .map_err(|e| DatasetError::Variables(e.0))?;
        Ok(Dataset::assemble(
            catalogue,
            scenario,
            EMBEDDED_VARIABLES.as_bytes(),
        ))
    }

    /// Read `dir`: the catalogue files are required; `variables.json` is optional and
    /// falls back to the embedded report defaults.
    ///
    /// # Errors
    /// A one-line message naming the file (and line and field where it applies).
    pub fn load_dir(dir: &Path) -> Result<Dataset, DatasetError> {
        let catalogue = Catalogue::load_dir(dir)?;
        let path = dir.join(VARIABLES_FILE);
        let (text, name) = match std::fs::read_to_string(&path) {
            Ok(t) => (t, path.display().to_string()),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                (EMBEDDED_VARIABLES.to_string(), VARIABLES_FILE.to_string())
            }
            Err(e) => {
                return Err(DatasetError::Variables(format!(
                    "could not read {}: {e}",
                    path.display()
                )))
            }
        };
        let scenario =
            Scenario::from_json(&text, &name).map_err(|e| DatasetError::Variables(e.0))?;
        Ok(Dataset::assemble(catalogue, scenario, text.as_bytes()))
    }

    /// Load `dir` if given, else the embedded data.
    ///
    /// # Errors
    /// As [`Dataset::load_dir`].
    pub fn load(dir: Option<&Path>) -> Result<Dataset, DatasetError> {
        dir.map_or_else(Dataset::embedded, Dataset::load_dir)
    }

    fn assemble(catalogue: Catalogue, scenario: Scenario, variables: &[u8]) -> Dataset {
        let mut sources = catalogue.sources().to_vec();
        sources.push(Source {
            file: VARIABLES_FILE.to_string(),
            sha256: sha256_hex(variables),
        });
        Dataset {
            catalogue,
            scenario,
            sources,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_dataset_loads_and_hashes_five_files() {
        let d = Dataset::embedded().unwrap();
        assert_eq!(d.sources.len(), 5);
        assert!(d.sources.iter().all(|s| s.sha256.len() == 64));
    }

    #[test]
    fn envelope_of_the_system_matches_the_report_variables() {
        // variables.json (aggregate mode) and system.json (chart validation) describe
        // the same drop-zone envelope: guard against the two drifting apart.
        let d = Dataset::embedded().unwrap();
        let mut s = d.scenario.clone();
        crate::validate::apply_environment(&mut s, &d.catalogue.system().environment);
        use crate::sampling::Var;
        for v in [
            Var::AltitudeFactor,
            Var::HorizontalVelocity,
            Var::Slope,
            Var::Swing,
        ] {
            let (a, b) = (d.scenario.dist(v), s.dist(v));
            // The report prints σ rounded to 0.01 (2.86° for 10°/3.5 = 2.857°).
            assert!(
                (a.mean() - b.mean()).abs() < 1e-3 && (a.sd() - b.sd()).abs() <= 0.005,
                "{v:?}: {a:?} vs {b:?}"
            );
        }
    }
}
