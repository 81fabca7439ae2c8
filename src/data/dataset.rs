//! One data set: the catalogue (parachutes, motors, system) and the variable
//! distributions, from the embedded defaults or a directory, with the hash of every file
//! for provenance.
//!
//! The data set is where each design setting gets its one value: the scenario's probe
//! length and delay are the system's, its burn times the motor catalogues'
//! ([`crate::data::Pack::aggregate_burn_time_s`]), each with the spread `variables.json`
//! gives it.

use std::path::Path;

use super::variables::{DesignSettings, EMBEDDED_VARIABLES};
use super::{
    sha256_hex, Catalogue, DataError, Source, Variables, PRIMARY_MOTORS_FILE,
    SUSTAINER_MOTORS_FILE, VARIABLES_FILE,
};
use crate::montecarlo::sampling::Scenario;

/// Everything the tool reads from `data/`.
#[derive(Debug, Clone)]
pub struct Dataset {
    /// Catalogues and system settings.
    pub catalogue: Catalogue,
    /// The report's standard case: the 15 variables' distributions (the weighing error exact), the design
    /// settings about their values in the catalogue.
    pub scenario: Scenario,
    /// Every file read, with its SHA-256.
    pub sources: Vec<Source>,
}

impl Dataset {
    /// The embedded report system.
    ///
    /// # Errors
    /// Only if the embedded data were broken (tests guard against it).
    pub fn embedded() -> Result<Dataset, DataError> {
        let catalogue = Catalogue::embedded()?;
        let variables = Variables::embedded()?;
        Dataset::assemble(catalogue, &variables, EMBEDDED_VARIABLES.as_bytes())
    }

    /// Read `dir`: the catalogue files are required; `variables.json` is optional and
    /// falls back to the embedded report defaults.
    ///
    /// # Errors
    /// A one-line message naming the file (and line and field where it applies).
    pub fn load_dir(dir: &Path) -> Result<Dataset, DataError> {
        Dataset::from_files(&DataFiles::read_dir(dir)?)
    }

    /// The data set of `files` (as [`DataFiles`] holds them: the catalogue's four and
    /// `variables.json`).
    ///
    /// # Errors
    /// A one-line message naming the file (and line and field where it applies).
    pub fn from_files(files: &DataFiles) -> Result<Dataset, DataError> {
        let pairs: Vec<(&str, &[u8])> = files.iter().collect();
        let catalogue = Catalogue::from_bytes(&pairs)?;
        let bytes = files
            .get(VARIABLES_FILE)
            .unwrap_or(EMBEDDED_VARIABLES.as_bytes());
        let name = &files.variables_name;
        let text = super::json_text(name, bytes)?;
        let variables = Variables::from_json(text, name)?;
        Dataset::assemble(catalogue, &variables, bytes)
    }

    /// Load `dir` if given, else the embedded data.
    ///
    /// # Errors
    /// As [`Dataset::load_dir`].
    pub fn load(dir: Option<&Path>) -> Result<Dataset, DataError> {
        dir.map_or_else(Dataset::embedded, Dataset::load_dir)
    }

    fn assemble(
        catalogue: Catalogue,
        variables: &Variables,
        variables_bytes: &[u8],
    ) -> Result<Dataset, DataError> {
        let scenario = variables.checked_scenario(&design_settings(&catalogue)?)?;
        let mut sources = catalogue.sources().to_vec();
        sources.push(Source {
            file: VARIABLES_FILE.to_string(),
            sha256: sha256_hex(variables_bytes),
        });
        Ok(Dataset {
            catalogue,
            scenario,
            sources,
        })
    }
}

/// The bytes of a data set's five files, by file name: what a data set is read from,
/// and what a catalogue change edits ([`crate::suggest`], with [`crate::data::edit`]) before reading it
/// again with [`Dataset::from_files`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DataFiles {
    files: Vec<(&'static str, Vec<u8>)>,
    /// What messages call `variables.json`: its path when a directory held one.
    variables_name: String,
}

/// The data files, in the order a data set lists them.
pub const DATA_FILE_NAMES: [&str; 5] = [
    super::PARACHUTES_FILE,
    PRIMARY_MOTORS_FILE,
    SUSTAINER_MOTORS_FILE,
    super::SYSTEM_FILE,
    VARIABLES_FILE,
];

impl DataFiles {
    /// The embedded report system's files.
    pub fn embedded() -> DataFiles {
        let text = |name: &str| match name {
            VARIABLES_FILE => EMBEDDED_VARIABLES,
            _ => super::load::embedded_text(name),
        };
        DataFiles {
            files: DATA_FILE_NAMES
                .iter()
                .map(|&n| (n, text(n).as_bytes().to_vec()))
                .collect(),
            variables_name: VARIABLES_FILE.to_string(),
        }
    }

    /// The files of `dir`; a `variables.json` it lacks is the embedded one.
    ///
    /// # Errors
    /// [`DataError::Io`] naming a file that is missing or unreadable.
    pub fn read_dir(dir: &Path) -> Result<DataFiles, DataError> {
        let mut files = Vec::with_capacity(DATA_FILE_NAMES.len());
        let mut variables_name = VARIABLES_FILE.to_string();
        for name in DATA_FILE_NAMES {
            let path = dir.join(name);
            let bytes = match crate::io::read_regular(&path) {
                Ok(b) => {
                    if name == VARIABLES_FILE {
                        variables_name = path.display().to_string();
                    }
                    b
                }
                Err(e) if e.kind() == std::io::ErrorKind::NotFound && name == VARIABLES_FILE => {
                    EMBEDDED_VARIABLES.as_bytes().to_vec()
                }
                Err(source) => return Err(DataError::Io { path, source }),
            };
            files.push((name, bytes));
        }
        Ok(DataFiles {
            files,
            variables_name,
        })
    }

    /// The files of `dir` if given, else the embedded ones.
    ///
    /// # Errors
    /// As [`DataFiles::read_dir`].
    pub fn load(dir: Option<&Path>) -> Result<DataFiles, DataError> {
        dir.map_or_else(|| Ok(DataFiles::embedded()), DataFiles::read_dir)
    }

    /// The bytes of `name`.
    pub fn get(&self, name: &str) -> Option<&[u8]> {
        self.files
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, b)| b.as_slice())
    }

    /// Replace the bytes of `name` (one of [`DATA_FILE_NAMES`]; another name is ignored).
    pub fn set(&mut self, name: &str, bytes: Vec<u8>) {
        if let Some(f) = self.files.iter_mut().find(|(n, _)| *n == name) {
            f.1 = bytes;
        }
    }

    /// (name, bytes) of every file, in [`DATA_FILE_NAMES`] order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, &[u8])> {
        self.files.iter().map(|(n, b)| (*n, b.as_slice()))
    }
}

/// The design settings from their one source each.
fn design_settings(cat: &Catalogue) -> Result<DesignSettings, DataError> {
    // The motor readers refuse a file without rows, so both packs have motors.
    let burn = |pack: &super::Pack, file: &str| {
        pack.aggregate_burn_time_s()
            .ok_or_else(|| DataError::invalid(file, 1, "rows", "no data rows under the header"))
    };
    let system = cat.system();
    Ok(DesignSettings {
        probe_length_m: system.probe_length_m,
        delay_s: system.delay_s,
        primary_burn_time_s: burn(cat.primary(), PRIMARY_MOTORS_FILE)?,
        sustainer_burn_time_s: burn(cat.sustainer(), SUSTAINER_MOTORS_FILE)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::montecarlo::sampling::Var;

    #[test]
    fn the_embedded_files_read_as_the_embedded_data_set() {
        let from_files = Dataset::from_files(&DataFiles::embedded()).unwrap();
        let embedded = Dataset::embedded().unwrap();
        assert_eq!(from_files.catalogue, embedded.catalogue);
        assert_eq!(from_files.sources, embedded.sources);
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
        let read = DataFiles::read_dir(&dir).unwrap();
        assert!(read.iter().eq(DataFiles::embedded().iter()));
    }

    #[test]
    fn embedded_dataset_loads_and_hashes_five_files() {
        let d = Dataset::embedded().unwrap();
        assert_eq!(d.sources.len(), 5);
        assert!(d.sources.iter().all(|s| s.sha256.len() == 64));
    }

    #[test]
    fn the_scenario_takes_each_design_setting_from_the_catalogue() {
        let d = Dataset::embedded().unwrap();
        let sys = d.catalogue.system();
        let s = &d.scenario;
        assert_eq!(s.dist(Var::ProbeLength).mean(), sys.probe_length_m);
        assert_eq!(s.dist(Var::Delay).mean(), sys.delay_s);
        let motors =
            |p: &super::super::Pack| p.motors.iter().map(|m| m.burn_time_s).collect::<Vec<_>>();
        assert!(motors(d.catalogue.primary())
            .iter()
            .all(|&t| t == s.dist(Var::PrimaryBurnTime).mean()));
        assert!(motors(d.catalogue.sustainer())
            .iter()
            .all(|&t| t == s.dist(Var::SustainerBurnTime).mean()));
        // The report's standard case: L 3.42 m σ 0.029, td 0.15 s σ 0.008,
        // tpn 0.26 s and tsn 1.1 s with σ 0.018 of the value.
        assert_eq!(
            s.dist(Var::ProbeLength),
            crate::montecarlo::sampling::Dist::Normal {
                mean: 3.42,
                sd: 0.029
            }
        );
        assert!((s.dist(Var::PrimaryBurnTime).sd() - 0.018 * 0.26).abs() < 1e-15);
        assert!((s.dist(Var::SustainerBurnTime).sd() - 0.018 * 1.1).abs() < 1e-15);
        assert_eq!(s.dist(Var::Delay).sd(), 0.008);
    }

    #[test]
    fn envelope_of_the_system_matches_the_report_variables() {
        // variables.json (aggregate mode) and system.json (chart validation) describe
        // the same drop-zone envelope: guard against the two drifting apart.
        let d = Dataset::embedded().unwrap();
        let mut s = d.scenario.clone();
        crate::verdict::validate::apply_environment(&mut s, &d.catalogue.system().environment);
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
