//! The chart a rigger holds, read for `lookup`, `plan` and `study --chart`: vouched for
//! by its set's manifest, a chart, made from the data given, sane against their
//! catalogue, and riggable.

use std::path::{Path, PathBuf};

use crate::chart::held::{HeldChart, HeldError};
use crate::chart::model::FileHash;
use crate::data::Dataset;
use crate::io::SetError;

/// Where the certified chart is written by default, and read from without `--chart`.
pub const DEFAULT_CHART: &str = "out/validation.json";

/// The chart `given`, or the default chart when it exists (`None`: neither).
pub fn chart_path(given: Option<&Path>) -> Option<PathBuf> {
    match given {
        Some(p) => Some(p.to_path_buf()),
        None => Some(PathBuf::from(DEFAULT_CHART)).filter(|p| p.is_file()),
    }
}

/// Why a held chart is not given to a rigger. The text names the file (a command puts
/// its flag before it).
#[derive(Debug, thiserror::Error)]
pub enum HeldChartError {
    /// The file could not be read.
    #[error("{shown}: could not read: {source}")]
    Unreadable {
        /// The file as given.
        shown: String,
        /// The system's reason.
        source: std::io::Error,
    },
    /// The set's manifest could not be read or is not a manifest.
    #[error("{0}")]
    Manifest(SetError),
    /// The file is not a chart.
    #[error("{0}")]
    NotAChart(HeldError),
    /// No manifest vouches for the file, or it is not the file its manifest names.
    #[error("{0}")]
    NotVouched(SetError),
    /// The chart was made from other data.
    #[error("{shown}: made from other data than {data} (different: {}); give the --data it was made from, or make the chart again", .differ.join(", "))]
    OtherData {
        /// The file as given.
        shown: String,
        /// The data it was checked against, in words.
        data: String,
        /// The data files whose hashes differ.
        differ: Vec<String>,
    },
    /// The chart contradicts its catalogue (hashes prove the file is the one written,
    /// not that it is sane).
    #[error("{0}")]
    Insane(HeldError),
}

/// The chart at `path`, read and checked: its manifest vouches for it, it is a chart,
/// it was made from `data` (read from `data_dir`, `None`: the embedded data), and it
/// agrees with their catalogue.
///
/// # Errors
/// The first check it fails, as [`HeldChartError`].
pub fn read_held(
    path: &Path,
    data: &Dataset,
    data_dir: Option<&Path>,
) -> Result<HeldChart, HeldChartError> {
    let shown = path.display().to_string();
    let body = crate::io::read_regular_text(path).map_err(|source| HeldChartError::Unreadable {
        shown: shown.clone(),
        source,
    })?;
    let parsed = HeldChart::parse(&body, &shown);
    crate::io::vouch(path, body.as_bytes()).map_err(|e| match (e, &parsed) {
        (e @ (SetError::Read { .. } | SetError::BadManifest { .. }), _) => {
            HeldChartError::Manifest(e)
        }
        // A file that is no chart at all is bad input whatever vouches for it.
        (_, Err(not_chart)) => HeldChartError::NotAChart(not_chart.clone()),
        (e @ (SetError::NotVouched { .. } | SetError::NoManifest { .. }), Ok(_)) => {
            HeldChartError::NotVouched(e)
        }
    })?;
    let held = parsed.map_err(HeldChartError::NotAChart)?;
    let sources: Vec<FileHash> = data
        .sources
        .iter()
        .map(|s| FileHash {
            name: s.file.clone(),
            sha256: s.sha256.clone(),
        })
        .collect();
    let differ = held.data_mismatch(&sources);
    if !differ.is_empty() {
        return Err(HeldChartError::OtherData {
            shown,
            data: data_dir.map_or_else(
                || "the embedded data".to_string(),
                |d| d.display().to_string(),
            ),
            differ,
        });
    }
    held.check_against(&data.catalogue)
        .map_err(HeldChartError::Insane)?;
    Ok(held)
}

/// Why no rig is given from a chart.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NotForRigging {
    /// The chart's own file carries the mark.
    #[error("{chart}: the chart is marked not for rigging ({why}); no rig is given from it — rig from the chart of the catalogue as it is")]
    Chart {
        /// The chart's file.
        chart: String,
        /// The mark's reason.
        why: String,
    },
    /// The data are marked (a suggestion's changed catalogue).
    #[error("{chart}: made from data marked not for rigging (system.json not_for_rigging: {why}); no rig is given from it — rig from the chart of the catalogue as it is")]
    Data {
        /// The chart's file.
        chart: String,
        /// The mark's reason.
        why: String,
    },
}

/// Refuse a chart made from data marked not for rigging, or one whose own file carries
/// the mark whatever the data say: `lookup` and `plan` give no rig from it.
///
/// # Errors
/// Which mark refuses it.
pub fn riggable(data: &Dataset, held: &HeldChart, path: &Path) -> Result<(), NotForRigging> {
    let chart = path.display().to_string();
    if let Some(why) = &held.not_for_rigging {
        return Err(NotForRigging::Chart {
            chart,
            why: why.clone(),
        });
    }
    match &data.catalogue.system().not_for_rigging {
        None => Ok(()),
        Some(why) => Err(NotForRigging::Data {
            chart,
            why: why.clone(),
        }),
    }
}
