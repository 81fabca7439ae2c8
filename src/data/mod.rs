//! The data layer: the files of `data/` read, checked and turned into domain types.
//!
//! | file | reader | becomes |
//! |---|---|---|
//! | `parachutes.csv` | [`csv_files`] | [`Canopy`] |
//! | `primary-motors.csv`, `sustainer-motors.csv` | [`csv_files`] | [`Motor`] |
//! | `system.json` | [`system`] | [`System`] and the two [`Pack`]s |
//! | `variables.json` | [`variables`] | [`Variables`], then the data set's [`crate::montecarlo::sampling::Scenario`] |
//!
//! [`Catalogue`] holds the first four, [`Dataset`] all five with the hash of every file.
//! Formats and the meaning of every field are in `data/README.md`.
//!
//! Every bad value is refused with one [`DataError`] whose message is one line,
//! `FILE:LINE: FIELD: what is wrong`; the loaders never panic, whatever the bytes.
//! JSON values are checked while they are deserialised (checked newtypes in
//! [`checked`]), and lines and field paths come from serde itself ([`json`]).
//!
//! **One source for each design setting.** The probe length and the delay are stated in
//! `system.json`, the burn times in the motor catalogues; `variables.json` gives only
//! their spread, and [`Dataset`] fills in the means. A `variables.json` that states such
//! a mean is refused, naming where the value lives.
//!
//! Thrusts are held as whole newtons (`i64`), so that motor combinations sum exactly
//! and no float is ever compared for equality. What a pack can *make* (its motor
//! combinations) is the solver's business: [`crate::solver::packs`].

use std::path::PathBuf;

use serde::Serialize;

mod catalogue;
pub mod checked;
pub mod csv_files;
mod dataset;
pub mod design_space;
pub mod edit;
pub mod json;
mod load;
pub mod system;
pub mod variables;

pub use catalogue::{
    Acceptance, Canopy, Catalogue, Criterion, DescentVelocity, Environment, Family, Increment,
    JudgedOn, Levels, LoadCriterion, Motor, Pack, PackRules, Preset, System, DEFAULT_ERROR_RATE,
    DEFAULT_WEIGHING_SD_REL,
};
pub use dataset::{DataFiles, Dataset, DATA_FILE_NAMES};
pub use variables::{Spread, Variables};

/// File name of the parachute catalogue.
pub const PARACHUTES_FILE: &str = "parachutes.csv";
/// File name of the primary motor catalogue.
pub const PRIMARY_MOTORS_FILE: &str = "primary-motors.csv";
/// File name of the sustainer motor catalogue.
pub const SUSTAINER_MOTORS_FILE: &str = "sustainer-motors.csv";
/// File name of the system settings.
pub const SYSTEM_FILE: &str = "system.json";
/// File name of the variable distributions.
pub const VARIABLES_FILE: &str = "variables.json";

/// Largest cluster count a `factor_N` column may name.
pub const MAX_CLUSTER_COUNT: u32 = 12;
/// Most motor sizes one motor file may list (bounds the combination search).
pub const MAX_MOTOR_SIZES: usize = 8;
/// Most motors a pack rule may allow (bounds the combination search).
pub const MAX_MOTORS_PER_PACK: u32 = 16;
/// Most thrust levels a pack may have before it is refused as too fine.
pub const MAX_LEVELS: usize = 5_000;

/// Why a data file was refused.
#[derive(Debug, thiserror::Error)]
pub enum DataError {
    /// A value, row or key of a data file is wrong.
    #[error("{file}:{line}: {field}: {message}")]
    Invalid {
        /// File as named to the user, e.g. `primary-motors.csv`.
        file: String,
        /// 1-based line of the offending row, key or array element.
        line: usize,
        /// Column or JSON key path, e.g. `thrust_kn` or `primary.pack.max_motors`.
        field: String,
        /// What is wrong, in words.
        message: String,
    },
    /// A data file could not be read.
    #[error("could not read {}: {source}", path.display())]
    Io {
        /// The path tried.
        path: PathBuf,
        /// The operating-system error.
        source: std::io::Error,
    },
}

impl DataError {
    /// A refused value of `file`.
    pub fn invalid(file: &str, line: usize, field: &str, message: impl Into<String>) -> DataError {
        DataError::Invalid {
            file: file.to_string(),
            line,
            field: field.to_string(),
            message: message.into(),
        }
    }

    /// A refused JSON text of `file`.
    pub fn from_json(file: &str, fault: json::JsonFault) -> DataError {
        DataError::Invalid {
            file: file.to_string(),
            line: fault.line,
            field: fault.field,
            message: fault.message,
        }
    }
}

/// Where a value was read: enough to refuse it later, when only a later stage can
/// tell that it is unusable (a thrust schedule no motor combination can make).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Place {
    /// File as named to the user.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// Field path, e.g. `sustainer.levels`.
    pub field: String,
}

impl std::fmt::Display for Place {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}: {}", self.file, self.line, self.field)
    }
}

/// The text of a JSON data file: UTF-8, with a leading byte-order mark dropped (as the
/// CSV reader drops it, so every data file follows the same encoding rules; line ends
/// `\n` or `\r\n` alike). Lines count from the text as given: the mark holds no line.
///
/// # Errors
/// [`DataError`] naming `file` and the line of the first byte that is not UTF-8.
pub(crate) fn json_text<'a>(file: &str, bytes: &'a [u8]) -> Result<&'a str, DataError> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = line_at_byte(bytes, e.valid_up_to());
        DataError::invalid(file, line, json::SYNTAX_FIELD, "not valid UTF-8")
    })?;
    Ok(text.strip_prefix('\u{feff}').unwrap_or(text))
}

/// The 1-based line of byte `at` of `bytes`.
pub(crate) fn line_at_byte(bytes: &[u8], at: usize) -> usize {
    bytes[..at.min(bytes.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// A data file the data set was read from, for provenance.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Source {
    /// File name, e.g. `system.json`.
    pub file: String,
    /// SHA-256 of the file's bytes, lower-case hex.
    pub sha256: String,
}

/// SHA-256 of `bytes` as lower-case hex: the provenance hash of a data file.
pub use crate::io::sha256_hex;

/// Newtons to kilonewtons.
pub fn n_to_kn(n: i64) -> f64 {
    n as f64 / 1000.0
}

/// Kilonewtons to whole newtons, if the value is positive and a whole number of newtons.
pub fn kn_to_n(kn: f64) -> Option<i64> {
    let n = kn * 1000.0;
    if !n.is_finite() || n <= 0.0 || n > 1e12 {
        return None;
    }
    let rounded = n.round();
    // A positive thrust that rounds to 0 N (1e-320 kN) is no thrust.
    ((n - rounded).abs() < 1e-6 && rounded >= 1.0).then_some(rounded as i64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_thrust_that_rounds_to_no_newton_is_not_one() {
        assert_eq!(kn_to_n(3.6), Some(3600));
        assert_eq!(kn_to_n(0.001), Some(1));
        assert_eq!(kn_to_n(1e-320), None);
        assert_eq!(kn_to_n(1e-7), None);
    }

    #[test]
    fn whole_newtons_only() {
        assert_eq!(kn_to_n(3.6), Some(3600));
        assert_eq!(kn_to_n(167.2), Some(167_200));
        assert_eq!(kn_to_n(0.0005), None);
        assert_eq!(kn_to_n(-1.0), None);
        assert_eq!(kn_to_n(f64::NAN), None);
    }

    #[test]
    fn an_invalid_value_is_one_line_naming_file_line_and_field() {
        let e = DataError::invalid("system.json", 12, "delay_s", "11 must be within [0, 10] s");
        assert_eq!(
            e.to_string(),
            "system.json:12: delay_s: 11 must be within [0, 10] s"
        );
        let p = Place {
            file: "system.json".into(),
            line: 18,
            field: "sustainer.levels".into(),
        };
        assert_eq!(p.to_string(), "system.json:18: sustainer.levels");
    }
}
