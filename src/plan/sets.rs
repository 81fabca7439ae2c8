//! A plan's outputs on disk, each group of files published as one set with its
//! manifest into a directory of its own ([`publish_own_set_with`]): a load card's PDF
//! and JSON ([`CARD_FILES`], `plan --card DIR`), a mission's cards, CSV and JSON
//! ([`MISSION_FILES`], `plan --loads … --out DIR`). A kill or a failure at any step
//! leaves the old set or the new one whole and vouched for, never a new PDF beside an
//! old JSON; a directory whose manifest vouches for another kind of set (a chart's, a
//! card's where a mission goes) is refused with nothing written.

use std::path::{Path, PathBuf};

use crate::io::{publish_own_set_with, PublishError, Stage};

/// The files of a load card's set, in the order published.
pub const CARD_FILES: [&str; 2] = ["load-card.pdf", "load-card.json"];

/// The files of a mission's set, in the order published.
pub const MISSION_FILES: [&str; 3] = ["load-cards.pdf", "mission.csv", "mission.json"];

/// Publish a load card into `dir` as one set: its one-page PDF and its JSON, then
/// the manifest; the paths written, the manifest's not among them. `hook` is called
/// before each step ([`Stage`]; tests inject faults through it).
///
/// # Errors
/// As [`publish_own_set_with`]: another kind of set in `dir`, or a file that could
/// not be written (every file then as before).
pub fn publish_card_with(
    dir: &Path,
    pdf: &[u8],
    json: &[u8],
    hook: &mut dyn FnMut(Stage<'_>) -> std::io::Result<()>,
) -> Result<Vec<PathBuf>, PublishError> {
    let [p, j] = CARD_FILES;
    publish_own_set_with(dir, &[(p, pdf), (j, json)], &CARD_FILES, hook)
}

/// Publish a mission into `dir` as one set: the load cards' PDF, the results CSV and
/// JSON, then the manifest; the paths written, the manifest's not among them.
///
/// # Errors
/// As [`publish_card_with`].
pub fn publish_mission_with(
    dir: &Path,
    pdf: &[u8],
    csv: &[u8],
    json: &[u8],
    hook: &mut dyn FnMut(Stage<'_>) -> std::io::Result<()>,
) -> Result<Vec<PathBuf>, PublishError> {
    let [p, c, j] = MISSION_FILES;
    publish_own_set_with(dir, &[(p, pdf), (c, csv), (j, json)], &MISSION_FILES, hook)
}
