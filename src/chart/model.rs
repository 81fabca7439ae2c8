//! The chart model: one value, [`Chart`], that every exporter reads — the PDF pages,
//! the chart CSV and `validation.json` ([`crate::render::export`]) — and nothing else.
//!
//! [`Chart::new`] (in [`crate::chart::build`]) makes it from the solved tables and
//! their validation. Every number is already decided here: exporters format, they
//! never compute or judge. Masses are given in both units so no exporter converts, and
//! text such as a parachute cluster ("4 × 9.8 m") arrives ready to print, in the words
//! of [`crate::output::wording`]. [`Chart::validation`] keeps the statistics of every row as
//! `validation.json` records them; the rest is the chart as printed.

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::chart::catalogue::CatalogueRecord;
use crate::data::{Acceptance, Environment};
use crate::output::wording::MassRange;
use crate::solver::SkippedLevels;
use crate::verdict::validate::{Claim, RowResult};

/// Everything the chart's files say.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Chart {
    /// Document title, e.g. "Rigging chart — retrorocket soft landing".
    pub title: String,
    /// One line naming the system (aircraft, platform, parachute and motor family).
    pub system_description: String,
    /// The environment envelope the chart holds over, as (label, value) pairs in print
    /// order, e.g. ("Ambient temperature", "233 K to 311 K (−40 °C to +38 °C)").
    pub envelope: Vec<(String, String)>,
    /// The acceptance criteria in the wording printed on the title page.
    pub criteria: Vec<String>,
    /// The exceedance criterion drawn on the plots and named in the chart header.
    pub exceedance_criterion: ExceedanceCriterion,
    /// Where the chart came from: tool, seed, case count and file hashes.
    pub provenance: Provenance,
    /// The rigging rows, lightest first.
    pub rows: Vec<ChartRow>,
    /// Impact-velocity percentile bands against temperature, one series each.
    pub temperature_bands: Vec<TemperatureBand>,
    /// Exceedance of every row against mass, one point per row and temperature.
    pub exceedance: Vec<ExceedancePoint>,
    /// What changed against a previous chart; `None` when no comparison was asked for.
    pub changes: Option<Changes>,
    /// What `retrorig design` changed and spent; `None` for a chart that judges the
    /// solver's rigs as they are.
    pub design: Option<DesignPage>,
    /// The validation the rows come from, with every row's statistics.
    pub validation: Validation,
    /// Why the chart is not for rigging (its data say so: a suggestion's changed
    /// catalogue); `None` for a chart of the catalogue as it is.
    pub not_for_rigging: Option<String>,
}

/// What a chart of data marked not for rigging adds to its title.
pub const NOT_FOR_RIGGING: &str = "NOT FOR RIGGING";

/// The validation behind a chart, as `validation.json` records it (with the chart's
/// provenance): the criteria, the envelope, the mass range and every row with its
/// statistics per temperature.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Validation {
    /// The acceptance criteria the rows were judged on.
    pub criteria: Acceptance,
    /// The envelope they were validated over.
    pub environment: Environment,
    /// Lightest load of the chart, kg.
    pub min_mass_kg: f64,
    /// Heaviest load of the chart, kg.
    pub max_mass_kg: f64,
    /// Levels of the schedule no motor combination realises, kN.
    pub skipped_levels: SkippedLevels,
    /// What the verdicts claim as a whole: method, error rates, judgements and the
    /// family-wise bound.
    pub claim: Claim,
    /// The canopies and motors the rows were made from, with their quantities
    /// ([`CatalogueRecord::of`]; `None` until the caller records them).
    pub catalogue: Option<CatalogueRecord>,
    /// The validated rows, lightest first (the same rows as [`Chart::rows`]).
    pub rows: Vec<RowResult>,
}

impl Chart {
    /// Whether the chart was designed ([`Chart::design`] is set) or is the solver's.
    pub fn kind(&self) -> ChartKind {
        if self.design.is_some() {
            ChartKind::Designed
        } else {
            ChartKind::Solver
        }
    }

    /// The chart's id: the first 12 hex digits of the SHA-256 of what the chart says —
    /// its kind, provenance (tool, seed, cases, every data and template file's hash),
    /// claim and rows as printed — so two charts that differ in data, templates, seed,
    /// command or any row's rig or verdict have different ids, and the same inputs
    /// always the same id. The comparison page is not part of it.
    pub fn id(&self) -> String {
        #[derive(Serialize)]
        struct Identity<'a> {
            kind: ChartKind,
            provenance: &'a Provenance,
            claim: &'a Claim,
            rows: &'a [ChartRow],
        }
        let identity = Identity {
            kind: self.kind(),
            provenance: &self.provenance,
            claim: &self.validation.claim,
            rows: &self.rows,
        };
        // Serialising plain data cannot fail; an empty text would still give an id.
        let bytes = serde_json::to_vec(&identity).unwrap_or_default();
        hex(&Sha256::digest(&bytes))[..12].to_string()
    }

    /// Counts of rows by verdict, derived from [`Chart::rows`] so it cannot disagree.
    pub fn summary(&self) -> Summary {
        let count = |v: Verdict| self.rows.iter().filter(|r| r.verdict == v).count();
        Summary {
            rows: self.rows.len(),
            passed: count(Verdict::Pass),
            failed: count(Verdict::Fail),
            undecided: count(Verdict::Undecided),
        }
    }

    /// The rows not to rig as runs of neighbours that share one instruction (the same
    /// ballast target, or the engineering authority), lightest first: what a rigger
    /// with a load on one of them does, in one line a run. The terminal's summary and
    /// the PDF's instructions page both list these.
    pub fn not_to_rig_runs(&self) -> Vec<InstructionRun> {
        let mut runs: Vec<InstructionRun> = Vec::new();
        for r in self.rows.iter().filter(|r| r.verdict != Verdict::Pass) {
            let instead = r.instead.clone().unwrap_or_else(|| REFER.to_string());
            match runs.last_mut() {
                Some(run)
                    if run.last_row + 1 == r.row
                        && run.instead == instead
                        && run.instruction == r.instruction =>
                {
                    run.last_row = r.row;
                    run.range.to_kg = r.range.to_kg;
                    run.range.to_lb = r.range.to_lb;
                }
                _ => runs.push(InstructionRun {
                    first_row: r.row,
                    last_row: r.row,
                    range: r.range,
                    instruction: r.instruction.clone(),
                    instead,
                }),
            }
        }
        runs
    }
}

/// What a row not to rig says to do when it gives no ballast: refer the load.
pub const REFER: &str = "refer to the engineering authority";

/// Neighbouring rows not to rig that share one instruction ([`Chart::not_to_rig_runs`]).
#[derive(Debug, Clone, PartialEq)]
pub struct InstructionRun {
    /// The first row's number.
    pub first_row: usize,
    /// The last row's number (the first's for a run of one).
    pub last_row: usize,
    /// From the first row's lightest weight to the last row's heaviest.
    pub range: MassRange,
    /// The rows' instruction ([`DO_NOT_RIG`], or [`NOT_FOR_RIGGING`]).
    pub instruction: String,
    /// What to do instead: the ballast and the row it takes the load to, or
    /// [`REFER`].
    pub instead: String,
}

impl InstructionRun {
    /// "row 7" or "rows 2–4".
    pub fn rows(&self) -> String {
        if self.first_row == self.last_row {
            format!("row {}", self.first_row)
        } else {
            format!("rows {}–{}", self.first_row, self.last_row)
        }
    }
}

impl std::fmt::Display for InstructionRun {
    /// "rows 2–4, 919–980 kg (2,027–2,161 lb): DO NOT RIG — ballast to …".
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}, {}: {} — {}",
            self.rows(),
            self.range,
            self.instruction,
            self.instead
        )
    }
}

/// The impact-velocity exceedance criterion: at most `max_fraction` of landings faster
/// than `limit_mps`, judged on the upper bound of the 95 % interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ExceedanceCriterion {
    /// Impact-velocity limit, m/s (default 3.5).
    pub limit_mps: f64,
    /// Largest allowed fraction above the limit, 0–1 (default 0.01).
    pub max_fraction: f64,
}

/// Provenance printed on the title page and, in short form, in every page footer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// Version of the tool that made the chart, e.g. "retrorig 0.1.0".
    pub tool_version: String,
    /// Master seed of the Monte Carlo run.
    pub seed: u64,
    /// Cases simulated per row and temperature (before any extension of undecided rows).
    pub cases_per_row_temperature: u64,
    /// Every data file read, with the SHA-256 of its bytes (lower-case hex).
    pub data_files: Vec<FileHash>,
    /// Every template file read (layout, notes), with its SHA-256.
    pub template_files: Vec<FileHash>,
}

impl Provenance {
    /// A short hash naming the whole set of data files: the first 12 hex digits of the
    /// SHA-256 of their `name:sha256` lines in the given order.
    pub fn short_data_hash(&self) -> String {
        short_hash(&self.data_files)
    }

    /// A short hash naming the whole set of template files (layout, notes), made as
    /// [`Provenance::short_data_hash`] is.
    pub fn short_template_hash(&self) -> String {
        short_hash(&self.template_files)
    }
}

/// The first 12 hex digits of the SHA-256 of `files`' `name:sha256` lines in order.
fn short_hash(files: &[FileHash]) -> String {
    let mut hasher = Sha256::new();
    for file in files {
        hasher.update(file.name.as_bytes());
        hasher.update(b":");
        hasher.update(file.sha256.as_bytes());
        hasher.update(b"\n");
    }
    hex(&hasher.finalize())[..12].to_string()
}

/// Lower-case hexadecimal of a byte string.
pub(crate) fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// A file name and the SHA-256 of its contents.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct FileHash {
    /// File name as the user knows it (relative to the data or template directory).
    pub name: String,
    /// SHA-256 of the bytes, lower-case hex (64 digits).
    pub sha256: String,
}

impl FileHash {
    /// Hashes `bytes` under `name`.
    pub fn of_bytes(name: &str, bytes: &[u8]) -> Self {
        Self {
            name: name.to_string(),
            sha256: crate::data::sha256_hex(bytes),
        }
    }
}

/// The verdict of a row, decided by validation, and the figure that decided it.
pub use crate::verdict::validate::{Deciding, Verdict};

/// The instruction of a row that passes.
pub const RIG: &str = "RIG";

/// The instruction of a row that does not pass (FAIL or UNDECIDED), printed beside it
/// wherever its rig is shown.
pub const DO_NOT_RIG: &str = "DO NOT RIG";

/// Who made a chart: `retrorig design` (rigs designed to pass) or `retrorig chart`
/// (the solver's rigs judged as they are).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ChartKind {
    /// Made by `retrorig design`.
    Designed,
    /// Made by `retrorig chart` from the solver's rigs.
    Solver,
}

impl ChartKind {
    /// The kind in words, before "chart": "designed", "solver's".
    pub fn label(self) -> &'static str {
        match self {
            ChartKind::Designed => "designed",
            ChartKind::Solver => "solver's",
        }
    }
}

/// One line of the rigging chart: a mass range and the rig for it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChartRow {
    /// The row's number, 1 for the lightest ([`crate::solver::row_number`]).
    pub row: usize,
    /// The row's masses, `from_kg ≤ M < to_kg` (the last row inclusive), and its
    /// whole-pound weights ([`MassRange::of_row`]).
    #[serde(flatten)]
    pub range: MassRange,
    /// Number of canopies.
    pub parachute_count: u32,
    /// Nominal diameter of each canopy, m.
    pub parachute_diameter_m: f64,
    /// Parachute cluster as printed, e.g. "4 × 9.8 m".
    pub parachutes: String,
    /// Total thrust of the primary pack at 288 K, kN.
    pub primary_thrust_kn: f64,
    /// Primary pack as printed, e.g. "2 × 100 kN + 2 × 10 kN".
    pub primary: String,
    /// Total thrust of the sustainer pack at 288 K, kN.
    pub sustainer_thrust_kn: f64,
    /// Sustainer pack as printed, e.g. "3 × 4 kN".
    pub sustainer: String,
    /// Ground-sensing probe length, m.
    pub probe_length_m: f64,
    /// Ignition delay after probe contact, s.
    pub delay_s: f64,
    /// Pass, fail or undecided.
    pub verdict: Verdict,
    /// What a rigger does with the row: [`RIG`] for a PASS, [`DO_NOT_RIG`] otherwise;
    /// [`NOT_FOR_RIGGING`] on every row of a chart made from data marked so.
    pub instruction: String,
    /// For a row not to be rigged, what to do instead: the ballast that takes its loads
    /// to a passing row, or the engineering authority. `None` on a PASS.
    pub instead: Option<String>,
    /// For a row not to be rigged, what its rig cells read in place of a rig: DO NOT
    /// RIG and the instruction ([`crate::chart::ballast::Rule::cell`]). `None` on a PASS.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub in_place_of_rig: Option<String>,
    /// The figure that decided the verdict (the lower bound of a FAIL, both bounds of
    /// an UNDECIDED, the upper bound of a PASS), with its temperature.
    pub deciding: Option<Deciding>,
    /// The deciding figure in words ([`Deciding::words`]), the same in every output.
    pub deciding_words: String,
    /// Why the row failed or is undecided: what, where and by how much. Empty on pass.
    pub reasons: Vec<String>,
    /// Observations that are not criteria (e.g. ti p99 beyond the sustainer burn).
    pub notes: Vec<String>,
}

/// One series of impact-velocity percentiles against temperature (for one
/// representative row, or aggregated over rows).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TemperatureBand {
    /// Series label, e.g. "Row 12 · 2,994–3,266 kg".
    pub label: String,
    /// One point per envelope temperature, coldest first.
    pub points: Vec<BandPoint>,
}

/// Impact-velocity percentiles (m/s) at one temperature.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BandPoint {
    /// Ambient temperature, K.
    pub temperature_k: f64,
    /// Impact-velocity percentiles, m/s.
    #[serde(flatten)]
    pub spread: crate::montecarlo::stats::Spread,
}

/// Fraction of landings above the exceedance limit for one row at one temperature.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ExceedancePoint {
    /// Mid-mass of the row, kg.
    pub mid_mass_kg: f64,
    /// Ambient temperature, K.
    pub temperature_k: f64,
    /// Point estimate, 0–1.
    pub fraction: f64,
    /// Lower bound of the 95 % interval, 0–1.
    pub ci_low: f64,
    /// Upper bound of the 95 % interval, 0–1.
    pub ci_high: f64,
}

/// What kind of difference a [`ChangeLine`] reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ChangeKind {
    /// Weights that passed before and do not now (one line per weight range).
    WeightLost,
    /// Weights that did not pass before and do now.
    WeightGained,
    /// Weights that pass in both charts on another rig.
    WeightRigChanged,
    /// The row's rig (parachutes, packs, probe, delay) changed.
    RigChanged,
    /// The verdict changed (pass ↔ fail, or to/from undecided).
    ResultChanged,
    /// An estimate against an acceptance criterion moved beyond both intervals.
    ExceedanceMoved,
    /// A row exists now that did not before.
    Added,
    /// A row existed before that does not now.
    Removed,
}

impl ChangeKind {
    /// Short label printed in the change table.
    pub fn label(self) -> &'static str {
        match self {
            ChangeKind::WeightLost => "weight no longer passes",
            ChangeKind::WeightGained => "weight now passes",
            ChangeKind::WeightRigChanged => "weight rigged otherwise",
            ChangeKind::RigChanged => "rig changed",
            ChangeKind::ResultChanged => "verdict changed",
            ChangeKind::ExceedanceMoved => "estimate moved",
            ChangeKind::Added => "added",
            ChangeKind::Removed => "removed",
        }
    }
}

/// What changed against a previous chart ([`crate::chart::compare`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Changes {
    /// The previous chart in words, with no directory of the machine: its kind, its
    /// id (or its data's hash) and its file name ("the designed chart 1a2b3c4d5e6f
    /// (validation.json)").
    pub against: String,
    /// What differs in the data the two charts were made from, one data file a line
    /// with the quantities the rows show ("system.json: probe length 3.42 → 3.60 m").
    pub data: Vec<String>,
    /// How the two runs differ beyond their data (case counts, seeds) and what that
    /// means for the estimates.
    pub runs: Vec<String>,
    /// The changes: by weight first (weights no longer passing, now passing, rigged
    /// otherwise), then by row (verdicts, rigs, rows added or removed, estimates).
    pub lines: Vec<ChangeLine>,
    /// Kilograms not passing in the previous chart and in this one, over the weights
    /// both cover.
    #[serde(default)]
    pub kg_not_passing: [f64; 2],
}

/// One difference against a previous chart.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChangeLine {
    /// Kind of change.
    pub kind: ChangeKind,
    /// The row's number in the new chart (for a removed row, in the previous one).
    pub row: usize,
    /// The row concerned.
    #[serde(flatten)]
    pub range: MassRange,
    /// What changed, before → after, as printed.
    pub detail: String,
    /// For a verdict change, the verdicts before and after.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub verdicts: Option<(Verdict, Verdict)>,
    /// For a weight that no longer passes: why, in words.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

/// The design page: what the design changed from the solver's rigs and what its search
/// spent, every figure already worded.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignPage {
    /// Sentences saying what was designed and how the verdicts were reached.
    pub summary: Vec<String>,
    /// The search's budget and spending, as (label, value) pairs in print order.
    pub budget: Vec<(String, String)>,
    /// What each budget of distinct field settings passes, as (budget, result) pairs
    /// from one setting each to per row; the chart's budget marked.
    pub tradeoff: Vec<(String, String)>,
    /// The rows whose rig or range differs from the solver's, in chart order.
    pub changed: Vec<DesignChange>,
    /// The rows that do not pass, in chart order: what held each back and how it
    /// fails.
    pub held_back: Vec<DiagnosedRow>,
}

/// One chart row that does not pass: the bounds of the design space its rig sits on
/// and how its landings fail, in words.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DiagnosedRow {
    /// 1-based row number, as the chart prints it.
    pub row: usize,
    /// The row's masses and weights.
    #[serde(flatten)]
    pub range: MassRange,
    /// The row's verdict (the confirmation's).
    pub verdict: Verdict,
    /// The bounds its rig sits on, one phrase each, or that there is none.
    pub bounds: Vec<String>,
    /// How it fails at the deciding temperature.
    pub failure: String,
    /// Its braking at the coldest and hottest temperature (empty: not known).
    pub braking: String,
    /// Where no bound held it: a lead phrase, then its primary families, one phrase
    /// each (empty otherwise).
    pub families: Vec<String>,
}

/// One chart row the design changed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignChange {
    /// 1-based row number, as the chart prints it.
    pub row: usize,
    /// The row's masses and weights.
    #[serde(flatten)]
    pub range: MassRange,
    /// The row's verdict (the confirmation's).
    pub verdict: Verdict,
    /// What differs from the solver's rig, one phrase a setting.
    pub changes: Vec<String>,
}

/// Row counts by verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Summary {
    /// All rows.
    pub rows: usize,
    /// Rows that pass.
    pub passed: usize,
    /// Rows that fail.
    pub failed: usize,
    /// Rows still undecided at the case cap.
    pub undecided: usize,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_data_hash_depends_on_names_and_hashes() {
        let mut p = Provenance {
            tool_version: "retrorig 0.1.0".into(),
            seed: 1,
            cases_per_row_temperature: 10,
            data_files: vec![FileHash::of_bytes("a.csv", b"x")],
            template_files: vec![],
        };
        let first = p.short_data_hash();
        assert_eq!(first.len(), 12);
        p.data_files[0].name = "b.csv".into();
        assert_ne!(first, p.short_data_hash());
    }

    #[test]
    fn file_hash_is_sha256_hex() {
        let h = FileHash::of_bytes("empty", b"");
        assert_eq!(
            h.sha256,
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"
        );
    }

    #[test]
    fn verdict_serialises_lowercase() {
        let s = serde_json::to_string(&Verdict::Undecided).unwrap_or_default();
        assert_eq!(s, "\"undecided\"");
    }
}
