//! Catalogues: load and check the data files into domain types.
//!
//! A catalogue is four files (formats in `data/README.md`):
//!
//! | file | holds |
//! |---|---|
//! | `parachutes.csv` | canopies: name, nominal diameter, CD, cluster factor per allowed count |
//! | `primary-motors.csv` | primary motors: name, thrust at 288 K, burn time, thrust tolerance |
//! | `sustainer-motors.csv` | sustainer motors, same columns |
//! | `system.json` | mass range, descent-velocity target and band, pack rules and thrust levels, probe, delay, environment, acceptance criteria, aggregate presets |
//!
//! Every file is read into plain rows first, then checked and converted into the
//! domain types of this module; a bad value is refused with a [`CatalogueError`]
//! whose message is one line, `FILE:LINE: FIELD: what is wrong`. The loader never
//! panics, whatever the bytes.
//!
//! Thrusts are held as whole newtons (`i64`), so that motor combinations sum exactly
//! and no float is ever compared for equality.
//!
//! The catalogue also owns *what a pack can make*: [`Pack::combination`] finds the
//! motor combination for a total thrust under the pack rules. It lives here rather
//! than in the solver because the loader needs it to refuse a thrust schedule no
//! combination can realise, and data flows one way (catalogue → solver).

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::units::G;

/// File name of the parachute catalogue.
pub const PARACHUTES_FILE: &str = "parachutes.csv";
/// File name of the primary motor catalogue.
pub const PRIMARY_MOTORS_FILE: &str = "primary-motors.csv";
/// File name of the sustainer motor catalogue.
pub const SUSTAINER_MOTORS_FILE: &str = "sustainer-motors.csv";
/// File name of the system settings.
pub const SYSTEM_FILE: &str = "system.json";

/// Largest cluster count a `factor_N` column may name.
pub const MAX_CLUSTER_COUNT: u32 = 12;
/// Most motor sizes one motor file may list (bounds the combination search).
pub const MAX_MOTOR_SIZES: usize = 8;
/// Most motors a pack rule may allow (bounds the combination search).
pub const MAX_MOTORS_PER_PACK: u32 = 16;
/// Most thrust levels a schedule may generate before it is refused as too fine.
pub const MAX_LEVELS: usize = 5_000;

const EMBEDDED: [(&str, &str); 4] = [
    (PARACHUTES_FILE, include_str!("../data/parachutes.csv")),
    (
        PRIMARY_MOTORS_FILE,
        include_str!("../data/primary-motors.csv"),
    ),
    (
        SUSTAINER_MOTORS_FILE,
        include_str!("../data/sustainer-motors.csv"),
    ),
    (SYSTEM_FILE, include_str!("../data/system.json")),
];

/// Why a catalogue was refused.
#[derive(Debug, thiserror::Error)]
pub enum CatalogueError {
    /// A value, row or key of a data file is wrong.
    #[error("{file}:{line}: {field}: {message}")]
    Invalid {
        /// File name (not the full path), e.g. `primary-motors.csv`.
        file: String,
        /// 1-based line of the offending row or JSON key.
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

fn invalid(file: &str, line: usize, field: &str, message: impl Into<String>) -> CatalogueError {
    CatalogueError::Invalid {
        file: file.to_string(),
        line,
        field: field.to_string(),
        message: message.into(),
    }
}

// ---------------------------------------------------------------------------
// Domain types
// ---------------------------------------------------------------------------

/// One canopy type and the cluster counts it may be rigged in.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Canopy {
    /// Catalogue name.
    pub name: String,
    /// Nominal diameter, m.
    pub diameter_m: f64,
    /// Drag coefficient CD (on the nominal area).
    pub drag_coefficient: f64,
    /// Cluster factor F for each allowed count N (only allowed counts are present).
    pub cluster_factors: BTreeMap<u32, f64>,
}

/// One rocket motor size.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Motor {
    /// Catalogue name.
    pub name: String,
    /// Thrust at 288 K, whole newtons.
    pub thrust_n: i64,
    /// Burn time at 288 K, s.
    pub burn_time_s: f64,
    /// 1-σ relative thrust tolerance.
    pub thrust_sigma_frac: f64,
}

impl Motor {
    /// Thrust at 288 K in kN.
    pub fn thrust_kn(&self) -> f64 {
        n_to_kn(self.thrust_n)
    }
}

/// Which counts of one motor size a pack may hold, and how many motors in all.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PackRules {
    /// Most motors in the pack.
    pub max_motors: u32,
    /// Allowed counts of one motor size (ascending, no duplicates); 0 is always allowed.
    pub allowed_counts: Vec<u32>,
}

/// One step of a thrust schedule: add `step_n` until `up_to_n` (or without end).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Increment {
    /// Thrust step, N.
    pub step_n: i64,
    /// Last level of this step, N; `None` only for the last increment.
    pub up_to_n: Option<i64>,
}

/// How a pack's total-thrust levels are given.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Levels {
    /// Levels step from zero by each increment in turn (Table 8).
    Schedule(Vec<Increment>),
    /// An explicit ascending list of levels, N (Table 9).
    Explicit(Vec<i64>),
}

/// A pack: its motors, its rules, its thrust levels and its target thrust/mass ratio.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Pack {
    /// Target thrust/mass ratio at 288 K, in G.
    pub target_ratio_g: f64,
    /// Motor sizes, ascending by thrust.
    pub motors: Vec<Motor>,
    /// Pack rules.
    pub rules: PackRules,
    /// Thrust levels.
    pub levels: Levels,
}

/// Use of one motor size in a combination.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MotorUse {
    /// Index into [`Pack::motors`].
    pub motor: usize,
    /// How many motors of that size.
    pub count: u32,
}

/// A candidate thrust level and the combination realising it, if any.
#[derive(Debug, Clone, PartialEq)]
pub struct LevelOption {
    /// Total thrust, N.
    pub thrust_n: i64,
    /// The best combination (largest motors first), or `None` if no combination exists.
    pub combination: Option<Vec<MotorUse>>,
}

/// Target descent velocity and its band.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DescentVelocity {
    /// Nominal standard-atmosphere descent velocity, m/s.
    pub target_mps: f64,
    /// Lowest and highest acceptable V0 in a class, m/s.
    pub band_mps: [f64; 2],
    /// Resolution at which V0 is judged against the band, m/s: V0 is rounded to this
    /// step (the chart's printed precision) before the comparison; 0 judges exactly.
    pub band_resolution_mps: f64,
}

/// Environment envelope of the drop zone.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Environment {
    /// Temperatures at which every row is validated, K (ascending).
    pub temperatures_k: Vec<f64>,
    /// Drop-zone altitude range, m.
    pub altitude_m: [f64; 2],
    /// Horizontal (wind) velocity range, m/s.
    pub wind_mps: [f64; 2],
    /// Terrain slope range, degrees.
    pub slope_deg: [f64; 2],
    /// Oscillation (swing) angle range, degrees.
    pub swing_deg: [f64; 2],
}

/// What an acceptance criterion is judged on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JudgedOn {
    /// The upper bound of the confidence interval of the fraction.
    UpperBound,
    /// The point estimate of the fraction.
    Estimate,
}

impl JudgedOn {
    /// What a fraction is judged on, in words, for intervals at `confidence_level`
    /// (e.g. "the upper bound of its 95 % interval").
    pub fn describe(self, confidence_level: f64) -> String {
        match self {
            JudgedOn::UpperBound => format!(
                "the upper bound of its {:.0} % interval",
                100.0 * confidence_level
            ),
            JudgedOn::Estimate => "its estimate".to_string(),
        }
    }
}

/// One acceptance criterion: at every temperature, the fraction of impacts above
/// `limit_mps` is at most `max_fraction`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Criterion {
    /// Impact-velocity limit, m/s (one of the exceedance limits).
    pub limit_mps: f64,
    /// Largest acceptable fraction above the limit.
    pub max_fraction: f64,
    /// Judged on the interval's upper bound or on the estimate.
    pub judged_on: JudgedOn,
}

/// Acceptance criteria of the per-row validation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Acceptance {
    /// Impact-velocity limits whose exceedance fraction is reported, m/s (ascending).
    pub exceedance_limits_mps: Vec<f64>,
    /// Confidence level of the reported intervals, e.g. 0.95.
    pub confidence_level: f64,
    /// The criteria that are judged (each limit must be an exceedance limit).
    pub criteria: Vec<Criterion>,
}

/// An aggregate-mode preset (SPEC §3, systems I–VI).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Preset {
    /// Preset name, e.g. `I`.
    pub name: String,
    /// System minimum mass Msm, kg.
    pub min_mass_kg: f64,
    /// σ of the primary thrust/mass ratio, G.
    pub primary_sigma_g: f64,
    /// σ of the sustainer thrust/mass ratio, G.
    pub sustainer_sigma_g: f64,
}

/// System settings from `system.json` (the packs are in [`Catalogue`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct System {
    /// Lightest load of the chart, kg.
    pub min_mass_kg: f64,
    /// Heaviest load of the chart, kg.
    pub max_mass_kg: f64,
    /// Descent-velocity target and band.
    pub descent_velocity: DescentVelocity,
    /// Ground-sensing probe length, m.
    pub probe_length_m: f64,
    /// Delay from primary burnout to sustainer ignition, s.
    pub delay_s: f64,
    /// Environment envelope.
    pub environment: Environment,
    /// Acceptance criteria.
    pub acceptance: Acceptance,
    /// Aggregate presets.
    pub aggregate_presets: Vec<Preset>,
    /// What the design may change, and what it minimises.
    pub design: crate::design::space::DesignSpace,
}

/// A data file the catalogue was read from, for provenance.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Source {
    /// File name, e.g. `system.json`.
    pub file: String,
    /// SHA-256 of the file's bytes, lower-case hex.
    pub sha256: String,
}

/// A checked catalogue: every value in range, every pack able to make some level.
///
/// Only the loaders construct one, so a `Catalogue` always holds sensible data.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Catalogue {
    parachutes: Vec<Canopy>,
    primary: Pack,
    sustainer: Pack,
    system: System,
    sources: Vec<Source>,
}

impl Catalogue {
    /// The report's system, compiled into the binary from `data/`.
    ///
    /// # Errors
    /// Only if the embedded data were broken (a test guards against it).
    pub fn embedded() -> Result<Catalogue, CatalogueError> {
        let files = EMBEDDED.map(|(name, text)| (name, text.as_bytes()));
        Catalogue::from_bytes(&files)
    }

    /// Reads the four data files from `dir`.
    ///
    /// # Errors
    /// [`CatalogueError::Io`] naming a missing or unreadable file, or
    /// [`CatalogueError::Invalid`] for bad content.
    pub fn load_dir(dir: &Path) -> Result<Catalogue, CatalogueError> {
        let mut contents = Vec::with_capacity(EMBEDDED.len());
        for (name, _) in EMBEDDED {
            let path = dir.join(name);
            let bytes = std::fs::read(&path).map_err(|source| CatalogueError::Io {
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
    /// [`CatalogueError::Invalid`] for a missing file or bad content.
    pub fn from_bytes(files: &[(&str, &[u8])]) -> Result<Catalogue, CatalogueError> {
        let get = |name: &str| {
            files
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, b)| *b)
                .ok_or_else(|| invalid(name, 0, "file", "missing"))
        };
        let parachutes = parse_parachutes(get(PARACHUTES_FILE)?)?;
        let primary_motors = parse_motors(PRIMARY_MOTORS_FILE, get(PRIMARY_MOTORS_FILE)?)?;
        let sustainer_motors = parse_motors(SUSTAINER_MOTORS_FILE, get(SUSTAINER_MOTORS_FILE)?)?;
        let (system, primary, sustainer) =
            parse_system(get(SYSTEM_FILE)?, primary_motors, sustainer_motors)?;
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

    /// The canopies, in file order.
    pub fn parachutes(&self) -> &[Canopy] {
        &self.parachutes
    }
    /// The primary pack.
    pub fn primary(&self) -> &Pack {
        &self.primary
    }
    /// The sustainer pack.
    pub fn sustainer(&self) -> &Pack {
        &self.sustainer
    }
    /// The system settings.
    pub fn system(&self) -> &System {
        &self.system
    }
    /// The files read and the SHA-256 of each, for provenance.
    pub fn sources(&self) -> &[Source] {
        &self.sources
    }
}

/// SHA-256 of `bytes` as lower-case hex: the provenance hash of a data file.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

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
    ((n - rounded).abs() < 1e-6).then_some(rounded as i64)
}

// ---------------------------------------------------------------------------
// Packs: combinations and levels
// ---------------------------------------------------------------------------

impl Pack {
    /// An upper bound of the total thrust any combination can make, N
    /// (the largest motor times the most motors).
    pub fn max_thrust_n(&self) -> i64 {
        let largest = self.motors.iter().map(|m| m.thrust_n).max().unwrap_or(0);
        largest.saturating_mul(i64::from(self.rules.max_motors))
    }

    /// The best motor combination summing exactly to `thrust_n`, or `None`
    /// (see [`Pack::combinations`]).
    pub fn combination(&self, thrust_n: i64) -> Option<Vec<MotorUse>> {
        self.combinations(&[thrust_n]).pop().flatten()
    }

    /// The best motor combination for each of `levels` (N), in the same order.
    ///
    /// Rules: each size is used 0 times or an allowed count; at most `max_motors` in
    /// all. Best means fewest motors, then fewest distinct sizes, then more of the
    /// larger motors (compared from the largest size down). Each result lists the
    /// sizes used, largest first; `None` where nothing sums exactly to the level.
    ///
    /// Every combination the rules allow is enumerated once (at most
    /// C(`max_motors` + sizes, sizes) of them, 1,820 for the report's packs), so the
    /// answer is exact and the cost does not grow with the number of levels.
    pub fn combinations(&self, levels: &[i64]) -> Vec<Option<Vec<MotorUse>>> {
        let mut order: Vec<usize> = (0..self.motors.len()).collect();
        order.sort_by(|&a, &b| self.motors[b].thrust_n.cmp(&self.motors[a].thrust_n));
        let thrusts: Vec<i64> = order.iter().map(|&i| self.motors[i].thrust_n).collect();
        let mut best: HashMap<i64, Vec<u32>> = HashMap::new();
        let wanted: std::collections::HashSet<i64> =
            levels.iter().copied().filter(|&l| l > 0).collect();
        if thrusts.iter().all(|&t| t > 0) {
            let mut enumeration = Enumeration {
                thrusts: &thrusts,
                rules: &self.rules,
                wanted: &wanted,
                ceiling: wanted.iter().copied().max().unwrap_or(0),
                counts: vec![0; thrusts.len()],
                best: &mut best,
            };
            enumeration.visit(0, 0, 0);
        }
        levels
            .iter()
            .map(|level| {
                best.get(level).map(|counts| {
                    order
                        .iter()
                        .zip(counts)
                        .filter(|(_, c)| **c > 0)
                        .map(|(&motor, &count)| MotorUse { motor, count })
                        .collect()
                })
            })
            .collect()
    }

    /// The candidate levels, ascending, each with its best combination.
    ///
    /// For an explicit list, the list. For a schedule, the levels it generates, ending
    /// at the schedule's end, at the largest thrust the pack can make, or just after the
    /// first realised level of at least `2·k·G·max_mass_kg` (no higher level can be
    /// nearest the target ratio for any mass of the chart) — whichever comes first.
    /// At most [`MAX_LEVELS`] levels are returned.
    pub fn level_options(&self, max_mass_kg: f64) -> Vec<LevelOption> {
        let options = |levels: &[i64]| -> Vec<LevelOption> {
            levels
                .iter()
                .zip(self.combinations(levels))
                .map(|(&thrust_n, combination)| LevelOption {
                    thrust_n,
                    combination,
                })
                .collect()
        };
        let increments = match &self.levels {
            Levels::Explicit(list) => return options(&list[..list.len().min(MAX_LEVELS)]),
            Levels::Schedule(increments) => increments,
        };
        let enough = 2.0 * self.target_ratio_g * G * max_mass_kg;
        let mut levels = schedule_levels(increments, self.max_thrust_n())
            .take(MAX_LEVELS)
            .peekable();
        // First every level below `enough`; if none at or above it is made by then,
        // the rest in one go (two enumerations at most), cut after the first made.
        let below: Vec<i64> =
            std::iter::from_fn(|| levels.next_if(|&l| (l as f64) < enough)).collect();
        let mut out = options(&below);
        let rest: Vec<i64> = levels.collect();
        for option in options(&rest) {
            let made = option.combination.is_some();
            out.push(option);
            if made {
                break;
            }
        }
        out
    }
}

/// Enumerates every combination the pack rules allow whose sum does not exceed
/// `ceiling`, keeping the best one for each wanted sum.
struct Enumeration<'a> {
    /// Thrust of each size, N, largest first.
    thrusts: &'a [i64],
    rules: &'a PackRules,
    wanted: &'a std::collections::HashSet<i64>,
    ceiling: i64,
    counts: Vec<u32>,
    best: &'a mut HashMap<i64, Vec<u32>>,
}

impl Enumeration<'_> {
    fn visit(&mut self, depth: usize, sum: i64, used: u32) {
        let Some(&thrust) = self.thrusts.get(depth) else {
            self.offer(sum);
            return;
        };
        self.visit(depth + 1, sum, used);
        for &count in &self.rules.allowed_counts {
            if used + count > self.rules.max_motors {
                break;
            }
            let total = sum.saturating_add(thrust.saturating_mul(i64::from(count)));
            if total > self.ceiling {
                break;
            }
            self.counts[depth] = count;
            self.visit(depth + 1, total, used + count);
        }
        self.counts[depth] = 0;
    }

    fn offer(&mut self, sum: i64) {
        if !self.wanted.contains(&sum) {
            return;
        }
        let better = self
            .best
            .get(&sum)
            .is_none_or(|kept| combination_key(&self.counts) < combination_key(kept));
        if better {
            self.best.insert(sum, self.counts.clone());
        }
    }
}

/// The levels of a schedule up to `cap_n` (inclusive), ascending.
fn schedule_levels(increments: &[Increment], cap_n: i64) -> impl Iterator<Item = i64> + '_ {
    let mut level = 0_i64;
    let mut index = 0;
    std::iter::from_fn(move || loop {
        let inc = increments.get(index)?;
        let next = level.checked_add(inc.step_n)?;
        if inc.step_n <= 0 || next > cap_n {
            return None;
        }
        if inc.up_to_n.is_some_and(|end| next > end) {
            index += 1;
            continue;
        }
        level = next;
        return Some(level);
    })
}

/// Ordering key of a combination given as counts largest size first: smaller is better.
fn combination_key(counts: &[u32]) -> (u32, usize, Vec<std::cmp::Reverse<u32>>) {
    let total = counts.iter().sum();
    let sizes = counts.iter().filter(|&&c| c > 0).count();
    (
        total,
        sizes,
        counts.iter().map(|&c| std::cmp::Reverse(c)).collect(),
    )
}

// ---------------------------------------------------------------------------
// CSV files
// ---------------------------------------------------------------------------

/// A CSV file read as text: trimmed header names and rows with their line numbers.
struct CsvTable {
    file: &'static str,
    headers: Vec<String>,
    rows: Vec<(usize, Vec<String>)>,
}

impl CsvTable {
    fn read(file: &'static str, bytes: &[u8]) -> Result<CsvTable, CatalogueError> {
        // Spreadsheets often save CSV with a UTF-8 byte-order mark.
        let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
        let mut reader = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_reader(bytes);
        let csv_err = |e: csv::Error| {
            let line = e.position().map_or(1, |p| p.line() as usize);
            let message = match e.kind() {
                csv::ErrorKind::Utf8 { .. } => "not valid UTF-8".to_string(),
                csv::ErrorKind::UnequalLengths {
                    expected_len, len, ..
                } => format!("{len} fields, the header has {expected_len}"),
                _ => e.to_string(),
            };
            invalid(file, line, "row", message)
        };
        let headers: Vec<String> = reader
            .headers()
            .map_err(csv_err)?
            .iter()
            .map(str::to_string)
            .collect();
        if headers.iter().all(String::is_empty) {
            return Err(invalid(file, 1, "header", "file is empty"));
        }
        let mut seen = Vec::new();
        for h in &headers {
            if seen.contains(&h) {
                return Err(invalid(file, 1, h, "column appears twice"));
            }
            seen.push(h);
        }
        let mut rows = Vec::new();
        for record in reader.records() {
            let record = record.map_err(csv_err)?;
            let line = record.position().map_or(0, |p| p.line() as usize);
            rows.push((line, record.iter().map(str::to_string).collect()));
        }
        if rows.is_empty() {
            return Err(invalid(file, 1, "rows", "no data rows under the header"));
        }
        Ok(CsvTable {
            file,
            headers,
            rows,
        })
    }

    fn column(&self, name: &str) -> Result<usize, CatalogueError> {
        self.headers
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| invalid(self.file, 1, name, "required column missing"))
    }
}

/// One cell of a row, with what is needed to refuse it.
struct Cell<'a> {
    file: &'static str,
    line: usize,
    field: &'a str,
    text: &'a str,
}

impl Cell<'_> {
    fn err(&self, message: impl Into<String>) -> CatalogueError {
        invalid(self.file, self.line, self.field, message)
    }

    fn text(&self) -> Result<String, CatalogueError> {
        if self.text.is_empty() {
            return Err(self.err("empty"));
        }
        Ok(self.text.to_string())
    }

    fn number(&self) -> Result<f64, CatalogueError> {
        if self.text.is_empty() {
            return Err(self.err("empty"));
        }
        match self.text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(self.err(format!("not a number: {:?}", self.text))),
        }
    }

    /// A number inside `allowed`.
    fn number_in(&self, allowed: Interval) -> Result<f64, CatalogueError> {
        let v = self.number()?;
        if allowed.contains(v) {
            Ok(v)
        } else {
            Err(self.err(format!("{v} is outside {allowed}")))
        }
    }
}

/// An interval of allowed values, printed as `(0, 3]` or `[0, 0.5)`.
#[derive(Clone, Copy)]
enum Interval {
    /// `lo < v ≤ hi`.
    OpenClosed(f64, f64),
    /// `lo ≤ v < hi`.
    ClosedOpen(f64, f64),
}

impl Interval {
    fn contains(self, v: f64) -> bool {
        match self {
            Interval::OpenClosed(lo, hi) => lo < v && v <= hi,
            Interval::ClosedOpen(lo, hi) => lo <= v && v < hi,
        }
    }
}

impl std::fmt::Display for Interval {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Interval::OpenClosed(lo, hi) => write!(f, "({lo}, {hi}]"),
            Interval::ClosedOpen(lo, hi) => write!(f, "[{lo}, {hi})"),
        }
    }
}

fn cell<'a>(
    table: &CsvTable,
    line: usize,
    row: &'a [String],
    col: usize,
    field: &'a str,
) -> Cell<'a> {
    Cell {
        file: table.file,
        line,
        field,
        text: row.get(col).map_or("", String::as_str),
    }
}

fn parse_parachutes(bytes: &[u8]) -> Result<Vec<Canopy>, CatalogueError> {
    let table = CsvTable::read(PARACHUTES_FILE, bytes)?;
    let name_col = table.column("name")?;
    let diameter_col = table.column("diameter_m")?;
    let cd_col = table.column("drag_coefficient")?;
    let mut factor_cols = Vec::new();
    for (col, header) in table.headers.iter().enumerate() {
        if [name_col, diameter_col, cd_col].contains(&col) {
            continue;
        }
        let count = header
            .strip_prefix("factor_")
            .and_then(|n| n.parse::<u32>().ok())
            .filter(|n| (1..=MAX_CLUSTER_COUNT).contains(n));
        match count {
            Some(n) => factor_cols.push((col, n, header.as_str())),
            None => {
                return Err(invalid(
                    PARACHUTES_FILE,
                    1,
                    header,
                    format!("unknown column (expected name, diameter_m, drag_coefficient, factor_1 … factor_{MAX_CLUSTER_COUNT})"),
                ))
            }
        }
    }
    if factor_cols.is_empty() {
        return Err(invalid(
            PARACHUTES_FILE,
            1,
            "factor_N",
            "no cluster-factor column",
        ));
    }
    let mut canopies: Vec<Canopy> = Vec::new();
    for (line, row) in &table.rows {
        let line = *line;
        let name = cell(&table, line, row, name_col, "name").text()?;
        let diameter_m = cell(&table, line, row, diameter_col, "diameter_m")
            .number_in(Interval::OpenClosed(0.0, 100.0))?;
        let drag_coefficient = cell(&table, line, row, cd_col, "drag_coefficient")
            .number_in(Interval::OpenClosed(0.0, 3.0))?;
        let mut cluster_factors = BTreeMap::new();
        for &(col, count, header) in &factor_cols {
            let c = cell(&table, line, row, col, header);
            if !c.text.is_empty() {
                cluster_factors.insert(count, c.number_in(Interval::OpenClosed(0.0, 1.0))?);
            }
        }
        if cluster_factors.is_empty() {
            return Err(invalid(
                PARACHUTES_FILE,
                line,
                "factor_N",
                "no cluster count allowed (every factor cell is empty)",
            ));
        }
        if canopies.iter().any(|c| c.name == name) {
            return Err(invalid(
                PARACHUTES_FILE,
                line,
                "name",
                format!("duplicate canopy {name:?}"),
            ));
        }
        if canopies.iter().any(|c| c.diameter_m == diameter_m) {
            return Err(invalid(
                PARACHUTES_FILE,
                line,
                "diameter_m",
                format!("duplicate diameter {diameter_m} m"),
            ));
        }
        canopies.push(Canopy {
            name,
            diameter_m,
            drag_coefficient,
            cluster_factors,
        });
    }
    Ok(canopies)
}

fn parse_motors(file: &'static str, bytes: &[u8]) -> Result<Vec<Motor>, CatalogueError> {
    const COLUMNS: [&str; 4] = ["name", "thrust_kn", "burn_time_s", "thrust_sigma_frac"];
    let table = CsvTable::read(file, bytes)?;
    if let Some(extra) = table
        .headers
        .iter()
        .find(|h| !COLUMNS.contains(&h.as_str()))
    {
        return Err(invalid(
            file,
            1,
            extra,
            "unknown column (expected name, thrust_kn, burn_time_s, thrust_sigma_frac)",
        ));
    }
    let name_col = table.column("name")?;
    let thrust_col = table.column("thrust_kn")?;
    let burn_col = table.column("burn_time_s")?;
    let sigma_col = table.column("thrust_sigma_frac")?;
    let mut motors: Vec<Motor> = Vec::new();
    for (line, row) in &table.rows {
        let line = *line;
        let name = cell(&table, line, row, name_col, "name").text()?;
        let thrust = cell(&table, line, row, thrust_col, "thrust_kn");
        let thrust_kn = thrust.number_in(Interval::OpenClosed(0.0, 1e6))?;
        let thrust_n = kn_to_n(thrust_kn)
            .ok_or_else(|| thrust.err(format!("{thrust_kn} is not a whole number of newtons")))?;
        let burn_time_s = cell(&table, line, row, burn_col, "burn_time_s")
            .number_in(Interval::OpenClosed(0.0, 100.0))?;
        let thrust_sigma_frac = cell(&table, line, row, sigma_col, "thrust_sigma_frac")
            .number_in(Interval::ClosedOpen(0.0, 0.5))?;
        if motors.iter().any(|m| m.name == name) {
            return Err(invalid(
                file,
                line,
                "name",
                format!("duplicate motor {name:?}"),
            ));
        }
        if motors.iter().any(|m| m.thrust_n == thrust_n) {
            return Err(invalid(
                file,
                line,
                "thrust_kn",
                format!("duplicate thrust {thrust_kn} kN"),
            ));
        }
        if motors.len() == MAX_MOTOR_SIZES {
            return Err(invalid(
                file,
                line,
                "name",
                format!("more than {MAX_MOTOR_SIZES} motor sizes"),
            ));
        }
        motors.push(Motor {
            name,
            thrust_n,
            burn_time_s,
            thrust_sigma_frac,
        });
    }
    motors.sort_by_key(|m| m.thrust_n);
    Ok(motors)
}

// ---------------------------------------------------------------------------
// system.json
// ---------------------------------------------------------------------------

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSystem {
    min_mass_kg: f64,
    max_mass_kg: f64,
    descent_velocity: DescentVelocity,
    primary: RawPack,
    sustainer: RawPack,
    probe_length_m: f64,
    delay_s: f64,
    environment: Environment,
    acceptance: Acceptance,
    aggregate_presets: Vec<Preset>,
    /// Checked by [`crate::design::space`]; absent, the embedded section applies.
    #[serde(default)]
    design: Option<serde_json::Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPack {
    target_thrust_ratio_g: f64,
    pack: RawRules,
    levels: RawLevels,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRules {
    max_motors: u32,
    allowed_counts: Vec<u32>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
enum RawLevels {
    Schedule(Vec<RawIncrement>),
    ExplicitKn(Vec<f64>),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawIncrement {
    step_kn: f64,
    up_to_kn: Option<f64>,
}

/// Refuses values of `system.json` with the line of their key.
struct JsonChecker {
    lines: HashMap<String, usize>,
}

impl JsonChecker {
    fn err(&self, path: &str, message: impl Into<String>) -> CatalogueError {
        invalid(SYSTEM_FILE, self.line(path), path, message)
    }

    /// Line of `path`'s key, else of its nearest recorded parent, else 1.
    fn line(&self, path: &str) -> usize {
        let mut p = path;
        loop {
            if let Some(&line) = self.lines.get(p) {
                return line;
            }
            match p.rfind(['.', '[']) {
                Some(i) => p = &p[..i],
                None => return 1,
            }
        }
    }

    fn check(
        &self,
        ok: bool,
        path: &str,
        message: impl FnOnce() -> String,
    ) -> Result<(), CatalogueError> {
        if ok {
            Ok(())
        } else {
            Err(self.err(path, message()))
        }
    }

    fn positive(&self, v: f64, path: &str) -> Result<(), CatalogueError> {
        self.check(v.is_finite() && v > 0.0, path, || {
            format!("{v} must be positive")
        })
    }

    fn range(&self, r: [f64; 2], lo: f64, hi: f64, path: &str) -> Result<(), CatalogueError> {
        self.check(
            r.iter().all(|v| v.is_finite() && (lo..=hi).contains(v)) && r[0] <= r[1],
            path,
            || {
                format!(
                    "[{}, {}] must be [low, high] within [{lo}, {hi}]",
                    r[0], r[1]
                )
            },
        )
    }
}

/// The key a serde message names (`unknown field `colour``), else `json`.
fn serde_field(message: &str) -> &str {
    let names_key = [
        "unknown field",
        "missing field",
        "duplicate field",
        "unknown variant",
    ]
    .iter()
    .any(|p| message.starts_with(p));
    match message.split('`').nth(1) {
        Some(key) if names_key && !key.is_empty() => key,
        _ => "json",
    }
}

fn parse_system(
    bytes: &[u8],
    primary_motors: Vec<Motor>,
    sustainer_motors: Vec<Motor>,
) -> Result<(System, Pack, Pack), CatalogueError> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1;
        invalid(SYSTEM_FILE, line, "json", "not valid UTF-8")
    })?;
    if text.trim().is_empty() {
        return Err(invalid(SYSTEM_FILE, 1, "json", "file is empty"));
    }
    let raw: RawSystem = serde_json::from_str(text).map_err(|e| {
        let message = e.to_string();
        let message = message
            .split(" at line ")
            .next()
            .unwrap_or(&message)
            .to_string();
        let field = serde_field(&message).to_string();
        invalid(SYSTEM_FILE, e.line().max(1), &field, message)
    })?;
    let checker = JsonChecker {
        lines: crate::jsonlines::key_lines(text),
    };
    let system = check_system(&checker, &raw)?;
    let primary = check_pack(
        &checker,
        "primary",
        raw.primary,
        primary_motors,
        system.max_mass_kg,
    )?;
    let sustainer = check_pack(
        &checker,
        "sustainer",
        raw.sustainer,
        sustainer_motors,
        system.max_mass_kg,
    )?;
    Ok((system, primary, sustainer))
}

fn check_system(c: &JsonChecker, raw: &RawSystem) -> Result<System, CatalogueError> {
    c.positive(raw.min_mass_kg, "min_mass_kg")?;
    c.positive(raw.max_mass_kg, "max_mass_kg")?;
    c.check(raw.max_mass_kg > raw.min_mass_kg, "max_mass_kg", || {
        format!(
            "{} must exceed min_mass_kg {}",
            raw.max_mass_kg, raw.min_mass_kg
        )
    })?;
    c.check(raw.max_mass_kg <= 1e6, "max_mass_kg", || {
        "must be at most 1e6 kg".into()
    })?;
    let dv = &raw.descent_velocity;
    c.positive(dv.target_mps, "descent_velocity.target_mps")?;
    c.check(
        dv.band_mps.iter().all(|v| v.is_finite())
            && dv.band_mps[0] <= dv.target_mps
            && dv.target_mps <= dv.band_mps[1],
        "descent_velocity.band_mps",
        || {
            format!(
                "[{}, {}] must hold the target {}",
                dv.band_mps[0], dv.band_mps[1], dv.target_mps
            )
        },
    )?;
    c.check(
        dv.band_resolution_mps.is_finite() && (0.0..=1.0).contains(&dv.band_resolution_mps),
        "descent_velocity.band_resolution_mps",
        || format!("{} must be within [0, 1] m/s", dv.band_resolution_mps),
    )?;
    c.positive(raw.probe_length_m, "probe_length_m")?;
    c.check(
        raw.delay_s.is_finite() && (0.0..=10.0).contains(&raw.delay_s),
        "delay_s",
        || format!("{} must be within [0, 10] s", raw.delay_s),
    )?;
    check_environment(c, &raw.environment)?;
    check_acceptance(c, &raw.acceptance)?;
    check_presets(c, &raw.aggregate_presets, raw.min_mass_kg, raw.max_mass_kg)?;
    let design = crate::design::space::DesignSpace::from_section(
        raw.design.as_ref(),
        raw.max_mass_kg - raw.min_mass_kg,
    )
    .map_err(|e| c.err(&e.path, e.message))?;
    Ok(System {
        min_mass_kg: raw.min_mass_kg,
        max_mass_kg: raw.max_mass_kg,
        descent_velocity: raw.descent_velocity.clone(),
        probe_length_m: raw.probe_length_m,
        delay_s: raw.delay_s,
        environment: raw.environment.clone(),
        acceptance: raw.acceptance.clone(),
        aggregate_presets: raw.aggregate_presets.clone(),
        design,
    })
}

fn ascending(values: &[f64]) -> bool {
    values.iter().all(|v| v.is_finite()) && values.windows(2).all(|w| w[0] < w[1])
}

fn check_environment(c: &JsonChecker, env: &Environment) -> Result<(), CatalogueError> {
    let t = &env.temperatures_k;
    c.check(
        !t.is_empty() && ascending(t) && t.iter().all(|v| (150.0..=400.0).contains(v)),
        "environment.temperatures_k",
        || "must be a non-empty ascending list within [150, 400] K".into(),
    )?;
    c.range(env.altitude_m, -500.0, 10_000.0, "environment.altitude_m")?;
    c.range(env.wind_mps, 0.0, 100.0, "environment.wind_mps")?;
    c.range(env.slope_deg, -45.0, 45.0, "environment.slope_deg")?;
    c.range(env.swing_deg, -60.0, 60.0, "environment.swing_deg")
}

fn check_acceptance(c: &JsonChecker, acc: &Acceptance) -> Result<(), CatalogueError> {
    let limits = &acc.exceedance_limits_mps;
    c.check(
        !limits.is_empty() && ascending(limits) && limits.iter().all(|&v| v > 0.0),
        "acceptance.exceedance_limits_mps",
        || "must be a non-empty ascending list of positive speeds".into(),
    )?;
    c.check(
        acc.confidence_level.is_finite()
            && acc.confidence_level > 0.0
            && acc.confidence_level < 1.0,
        "acceptance.confidence_level",
        || format!("{} must be within (0, 1)", acc.confidence_level),
    )?;
    c.check(!acc.criteria.is_empty(), "acceptance.criteria", || {
        "no criterion".into()
    })?;
    for (i, crit) in acc.criteria.iter().enumerate() {
        c.check(
            limits.contains(&crit.limit_mps),
            &format!("acceptance.criteria[{i}].limit_mps"),
            || format!("{} is not one of exceedance_limits_mps", crit.limit_mps),
        )?;
        c.check(
            crit.max_fraction.is_finite() && (0.0..=1.0).contains(&crit.max_fraction),
            &format!("acceptance.criteria[{i}].max_fraction"),
            || format!("{} must be within [0, 1]", crit.max_fraction),
        )?;
    }
    Ok(())
}

fn check_presets(
    c: &JsonChecker,
    presets: &[Preset],
    min: f64,
    max: f64,
) -> Result<(), CatalogueError> {
    for (i, p) in presets.iter().enumerate() {
        let path = |f: &str| format!("aggregate_presets[{i}].{f}");
        c.check(!p.name.trim().is_empty(), &path("name"), || "empty".into())?;
        c.check(
            presets[..i].iter().all(|q| q.name != p.name),
            &path("name"),
            || format!("duplicate preset {:?}", p.name),
        )?;
        c.check(
            p.min_mass_kg.is_finite() && p.min_mass_kg >= min && p.min_mass_kg < max,
            &path("min_mass_kg"),
            || format!("{} must be within [{min}, {max})", p.min_mass_kg),
        )?;
        for (field, v) in [
            ("primary_sigma_g", p.primary_sigma_g),
            ("sustainer_sigma_g", p.sustainer_sigma_g),
        ] {
            c.check(
                v.is_finite() && (0.0..10.0).contains(&v),
                &path(field),
                || format!("{v} must be within [0, 10)"),
            )?;
        }
    }
    Ok(())
}

fn check_pack(
    c: &JsonChecker,
    name: &str,
    raw: RawPack,
    motors: Vec<Motor>,
    max_mass_kg: f64,
) -> Result<Pack, CatalogueError> {
    let ratio_path = format!("{name}.target_thrust_ratio_g");
    c.check(
        raw.target_thrust_ratio_g.is_finite()
            && raw.target_thrust_ratio_g > 0.0
            && raw.target_thrust_ratio_g <= 100.0,
        &ratio_path,
        || format!("{} must be within (0, 100] G", raw.target_thrust_ratio_g),
    )?;
    let rules = check_rules(c, name, raw.pack)?;
    let levels = check_levels(c, name, raw.levels)?;
    let pack = Pack {
        target_ratio_g: raw.target_thrust_ratio_g,
        motors,
        rules,
        levels,
    };
    let options = pack.level_options(max_mass_kg);
    let levels_path = format!("{name}.levels");
    c.check(options.len() < MAX_LEVELS, &levels_path, || {
        format!("more than {MAX_LEVELS} levels: the step is too fine")
    })?;
    c.check(
        options.iter().any(|o| o.combination.is_some()),
        &levels_path,
        || "no level can be made by any combination of the motors under the pack rules".into(),
    )?;
    Ok(pack)
}

fn check_rules(c: &JsonChecker, name: &str, raw: RawRules) -> Result<PackRules, CatalogueError> {
    let max_path = format!("{name}.pack.max_motors");
    c.check(
        (1..=MAX_MOTORS_PER_PACK).contains(&raw.max_motors),
        &max_path,
        || {
            format!(
                "{} must be within 1..={MAX_MOTORS_PER_PACK}",
                raw.max_motors
            )
        },
    )?;
    let counts_path = format!("{name}.pack.allowed_counts");
    let mut counts = raw.allowed_counts;
    c.check(!counts.is_empty(), &counts_path, || {
        "empty: no count of a motor size is allowed".into()
    })?;
    if let Some(bad) = counts.iter().find(|&&n| n == 0 || n > raw.max_motors) {
        return Err(c.err(
            &counts_path,
            format!("{bad} must be within 1..={}", raw.max_motors),
        ));
    }
    counts.sort_unstable();
    if let Some(w) = counts.windows(2).find(|w| w[0] == w[1]) {
        return Err(c.err(&counts_path, format!("{} is listed twice", w[0])));
    }
    Ok(PackRules {
        max_motors: raw.max_motors,
        allowed_counts: counts,
    })
}

fn check_levels(c: &JsonChecker, name: &str, raw: RawLevels) -> Result<Levels, CatalogueError> {
    match raw {
        RawLevels::ExplicitKn(list) => {
            let path = format!("{name}.levels.explicit_kn");
            c.check(!list.is_empty(), &path, || "empty".into())?;
            let mut levels = Vec::with_capacity(list.len());
            for (i, &kn) in list.iter().enumerate() {
                let n = kn_to_n(kn).ok_or_else(|| {
                    c.err(
                        &format!("{path}[{i}]"),
                        format!("{kn} must be a positive whole number of newtons"),
                    )
                })?;
                c.check(
                    levels.last().is_none_or(|&prev| prev < n),
                    &format!("{path}[{i}]"),
                    || format!("{kn} must exceed the level before it"),
                )?;
                levels.push(n);
            }
            c.check(levels.len() <= MAX_LEVELS, &path, || {
                format!("more than {MAX_LEVELS} levels")
            })?;
            Ok(Levels::Explicit(levels))
        }
        RawLevels::Schedule(list) => {
            let path = format!("{name}.levels.schedule");
            c.check(!list.is_empty(), &path, || "empty".into())?;
            let mut increments: Vec<Increment> = Vec::with_capacity(list.len());
            let last = list.len() - 1;
            for (i, inc) in list.iter().enumerate() {
                let here = format!("{path}[{i}]");
                let step_n = kn_to_n(inc.step_kn).ok_or_else(|| {
                    c.err(
                        &format!("{here}.step_kn"),
                        format!("{} must be a positive whole number of newtons", inc.step_kn),
                    )
                })?;
                let up_to_n = match inc.up_to_kn {
                    None if i < last => {
                        return Err(c.err(
                            &here,
                            "up_to_kn is missing (only the last increment may run without end)",
                        ))
                    }
                    None => None,
                    Some(kn) => Some(kn_to_n(kn).ok_or_else(|| {
                        c.err(
                            &format!("{here}.up_to_kn"),
                            format!("{kn} must be a positive whole number of newtons"),
                        )
                    })?),
                };
                let previous_end = increments.last().and_then(|p| p.up_to_n).unwrap_or(0);
                if let Some(end) = up_to_n {
                    c.check(end > previous_end, &format!("{here}.up_to_kn"), || {
                        "must exceed the previous increment's up_to_kn".into()
                    })?;
                }
                increments.push(Increment { step_n, up_to_n });
            }
            Ok(Levels::Schedule(increments))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pack(thrusts_kn: &[f64], max_motors: u32, counts: &[u32]) -> Pack {
        Pack {
            target_ratio_g: 7.0,
            motors: thrusts_kn
                .iter()
                .map(|&kn| Motor {
                    name: format!("M{kn}"),
                    thrust_n: kn_to_n(kn).unwrap_or(1),
                    burn_time_s: 0.26,
                    thrust_sigma_frac: 0.018,
                })
                .collect(),
            rules: PackRules {
                max_motors,
                allowed_counts: counts.to_vec(),
            },
            levels: Levels::Explicit(vec![1]),
        }
    }

    #[test]
    fn embedded_catalogue_loads() {
        let cat = Catalogue::embedded().expect("embedded data must be valid");
        assert_eq!(cat.parachutes().len(), 4);
        assert_eq!(cat.primary().motors.len(), 4);
        assert_eq!(cat.sustainer().motors.len(), 2);
        assert_eq!(cat.sources().len(), 4);
        assert!(cat.sources().iter().all(|s| s.sha256.len() == 64));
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
    fn combination_prefers_fewest_motors_then_larger() {
        let p = pack(
            &[10.0, 50.0, 100.0, 200.0],
            12,
            &[2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12],
        );
        // 300 kN: 3 × 100 beats the report's 2 × 50 + 2 × 100.
        let c = p.combination(300_000).expect("300 kN is realisable");
        assert_eq!(c, vec![MotorUse { motor: 2, count: 3 }]);
        // 1700 kN: 8 × 200 + 2 × 50 and 7 × 200 + 3 × 100 both use 10 motors of
        // 2 sizes; more of the largest size wins.
        let c = p.combination(1_700_000).expect("1700 kN is realisable");
        assert_eq!(
            c,
            vec![
                MotorUse { motor: 3, count: 8 },
                MotorUse { motor: 1, count: 2 }
            ]
        );
        // 10 kN needs a single motor, which the rules forbid.
        assert_eq!(p.combination(10_000), None);
    }

    #[test]
    fn schedule_steps_through_increments() {
        let incs = vec![
            Increment {
                step_n: 20,
                up_to_n: Some(60),
            },
            Increment {
                step_n: 50,
                up_to_n: Some(200),
            },
            Increment {
                step_n: 100,
                up_to_n: None,
            },
        ];
        let levels: Vec<i64> = schedule_levels(&incs, 500).collect();
        assert_eq!(levels, vec![20, 40, 60, 110, 160, 260, 360, 460]);
    }
}
