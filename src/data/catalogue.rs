//! The catalogue's domain types: canopies, motors, packs and the system settings, as
//! the readers of [`super::csv_files`] and [`super::system`] check and build them
//! (`load.rs` reads the files into one).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::{n_to_kn, Place, Source};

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
    /// Line of its row in the motor file (0: not read from a file).
    #[serde(skip)]
    pub line: usize,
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
    /// Where the levels are stated, to refuse them if no motor combination can make one.
    #[serde(skip)]
    pub levels_place: Place,
    /// `allow_dropped_rows` of the pack's section: levels of an explicit list that no
    /// motor combination makes are skipped rather than refused (default false).
    #[serde(skip)]
    pub allow_dropped_rows: bool,
    /// The file the motors were read from, to name a motor's row.
    #[serde(skip)]
    pub motors_file: &'static str,
}

/// Target descent velocity and its band.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DescentVelocity {
    /// Nominal standard-atmosphere descent velocity, m/s.
    pub target_mps: f64,
    /// Lowest and highest acceptable V0 in a class, m/s.
    pub band_mps: [f64; 2],
    /// Resolution at which V0 is judged against the band, m/s: V0 is rounded to this
    /// step (the chart's printed precision) before the comparison; 0 judges exactly.
    pub band_resolution_mps: f64,
    /// `allow_out_of_band`: a parachute class whose V0 leaves the band is kept and
    /// flagged rather than refused (default false).
    #[serde(skip)]
    pub allow_out_of_band: bool,
    /// Where the band is stated, to refuse a class that leaves it.
    #[serde(skip)]
    pub band_place: Place,
}

/// Environment envelope of the drop zone.
#[derive(Debug, Clone, PartialEq, Serialize)]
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
    /// σ of the rigged-weight measurement, relative: the scale reads (1 + ε) × the
    /// true mass, ε ~ normal(0, σ). A chart row's mass is the measured weight; the
    /// load it stands for weighs measured ÷ (1 + ε). 0: an exact scale.
    pub weighing_sd_rel: f64,
}

/// `environment.weighing_sd_rel` when a `system.json` leaves it out: the embedded
/// data's 0.5 % of reading (a test keeps the two equal; `data/README.md` gives the
/// reasoning).
pub const DEFAULT_WEIGHING_SD_REL: f64 = 0.005;

/// The two-sided 95 % point of the standard normal, Φ⁻¹(0.975).
const Z_975: f64 = 1.959_964;

impl Environment {
    /// The narrowest chart row the scale resolves at a mass of `at_kg`:
    /// 2 × 1.959964 × σ × `at_kg`, σ = [`Environment::weighing_sd_rel`]. A load whose
    /// true mass is at the middle of a row this wide is weighed into the row with
    /// probability at least 95 % (the reading (1 + ε)·M stays within M ± 1.96·σ·M with
    /// probability 95 %, and the row reaches half its width either side of M); a
    /// narrower row puts more than 5 % of its own loads into a neighbour's rig.
    /// 0 when σ = 0 (an exact scale resolves any row).
    pub fn narrowest_row_kg(&self, at_kg: f64) -> f64 {
        2.0 * Z_975 * self.weighing_sd_rel * at_kg
    }
}

/// What an acceptance criterion is judged on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JudgedOn {
    /// The sequential test (testing by betting, [`crate::verdict::decide`]): PASS when its
    /// anytime-valid upper bound is at most the limit, FAIL when its lower bound is
    /// above it.
    UpperBound,
    /// The point estimate of the fraction.
    Estimate,
}

impl JudgedOn {
    /// The value as the data files and the chart's CSV spell it: "upper_bound",
    /// "estimate".
    pub fn key(self) -> &'static str {
        match self {
            JudgedOn::UpperBound => "upper_bound",
            JudgedOn::Estimate => "estimate",
        }
    }

    /// What a fraction is judged on, in words, for decisions at error rate
    /// `error_rate` (e.g. "a sequential test with error rate 2.5 %").
    pub fn describe(self, error_rate: f64) -> String {
        match self {
            JudgedOn::UpperBound => format!(
                "a sequential test with error rate {} %",
                crate::output::wording::quantity(100.0 * error_rate, 3)
            ),
            JudgedOn::Estimate => "its estimate (no error rate is claimed)".to_string(),
        }
    }
}

/// One acceptance criterion: at every temperature, the fraction of impacts above
/// `limit_mps` is at most `max_fraction`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Criterion {
    /// Impact-velocity limit, m/s (one of the exceedance limits).
    pub limit_mps: f64,
    /// Largest acceptable fraction above the limit.
    pub max_fraction: f64,
    /// Judged on the interval's upper bound or on the estimate.
    pub judged_on: JudgedOn,
}

/// The error rate α of each sequential judgement when the data do not give one.
pub const DEFAULT_ERROR_RATE: f64 = 0.025;

/// Which claim the error rate α is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    /// Each judgement (row, temperature, criterion) errs with probability at most α;
    /// the chart states the family-wise bound that follows (Bonferroni).
    PerJudgement,
    /// The whole chart (the default): every judgement at α divided by the number of
    /// judgements made, so the chance that any PASS of the chart is wrong is at most α.
    #[default]
    Chart,
}

impl Family {
    /// The data's word for it.
    pub fn key(self) -> &'static str {
        match self {
            Family::PerJudgement => "per_judgement",
            Family::Chart => "chart",
        }
    }
}

/// Which loads of a row its verdict is for (`acceptance.loads`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LoadCriterion {
    /// Every load weighed into the row (the default): the row is judged at loads
    /// across it — its two ends and points between no further apart than the
    /// weighing error's σ — each load on its own, every criterion at every
    /// temperature; the row passes when every load does (docs/model.md §5).
    #[default]
    Each,
    /// Loads uniform over the row, as the report judged its rows: a row passes when
    /// the share over the limit among all its loads together is within it, so the
    /// light end's over-braking and the heavy end's under-braking average out.
    Uniform,
}

impl LoadCriterion {
    /// The data's word for it.
    pub fn key(self) -> &'static str {
        match self {
            LoadCriterion::Each => "each",
            LoadCriterion::Uniform => "uniform",
        }
    }
}

/// Acceptance criteria of the per-row validation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Acceptance {
    /// Impact-velocity limits whose exceedance fraction is reported, m/s (ascending).
    pub exceedance_limits_mps: Vec<f64>,
    /// Confidence level of the reported intervals of the limits that are not judged
    /// (Wilson intervals), e.g. 0.95.
    pub confidence_level: f64,
    /// Error rate α of the sequential decisions (see [`Family`] for what it bounds).
    pub error_rate: f64,
    /// Whether α is per judgement or for the whole chart.
    pub family: Family,
    /// Which loads of a row a verdict is for: each load (the default) or loads
    /// uniform over the row (the report's).
    pub loads: LoadCriterion,
    /// The most cases a judgement of a row left UNDECIDED at the run's cap is continued
    /// to, on its own stream, before the chart prints it UNDECIDED (`None`: not
    /// continued).
    pub undecided_max_cases: Option<u64>,
    /// The criteria that are judged (each limit must be an exceedance limit).
    pub criteria: Vec<Criterion>,
}

/// An aggregate-mode preset: the report's systems I–VI, each a system minimum mass
/// and the σ of the two thrust/mass ratios above it.
#[derive(Debug, Clone, PartialEq, Serialize)]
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
    pub design: crate::data::design_space::DesignSpace,
    /// Why these data are not for rigging (`None`: they are the catalogue as it is):
    /// `design --suggest` marks the changed catalogue of a suggestion so.
    pub not_for_rigging: Option<String>,
}

/// A checked catalogue: every value in range, every name unique, every list in order.
///
/// Only the loaders construct one, so a `Catalogue` always holds sensible data. Whether
/// a pack's levels can be made by its motors is the solver's question
/// ([`crate::solver::packs`]); it refuses a pack that can make none, naming
/// [`Pack::levels_place`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Catalogue {
    pub(super) parachutes: Vec<Canopy>,
    pub(super) primary: Pack,
    pub(super) sustainer: Pack,
    pub(super) system: System,
    pub(super) sources: Vec<Source>,
}

impl Catalogue {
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

impl Pack {
    /// The burn time at 288 K of this kind of motor in the report's aggregate case (the
    /// mean of tpn or tsn), s: the one burn time the motors share; where they differ,
    /// their thrust-weighted mean, one motor of each size — the rule a chart pack
    /// applies to its own motors ([`crate::solver::pack_rig`]), applied to the whole
    /// catalogue. `None` only for a pack without motors (the loader refuses one).
    pub fn aggregate_burn_time_s(&self) -> Option<f64> {
        let first = self.motors.first()?.burn_time_s;
        if self.motors.iter().all(|m| m.burn_time_s == first) {
            return Some(first);
        }
        let thrust: f64 = self.motors.iter().map(|m| m.thrust_n as f64).sum();
        let weighted: f64 = self
            .motors
            .iter()
            .map(|m| m.thrust_n as f64 * m.burn_time_s)
            .sum();
        Some(weighted / thrust)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::load::embedded_text;
    use crate::data::{DataError, SYSTEM_FILE};

    /// The embedded `system.json` with its `weighing_sd_rel` line replaced by `line`
    /// (`""` drops the key), read with the embedded motors.
    fn system_with_weighing(line: &str) -> Result<System, DataError> {
        let text = embedded_text(SYSTEM_FILE);
        let old = "    \"swing_deg\": [-10, 10],\n    \"weighing_sd_rel\": 0.005\n";
        assert!(
            text.contains(old),
            "the embedded system.json states the scale"
        );
        let new = if line.is_empty() {
            "    \"swing_deg\": [-10, 10]\n".to_string()
        } else {
            format!("    \"swing_deg\": [-10, 10],\n    {line}\n")
        };
        let cat = Catalogue::embedded()?;
        let (sys, _, _) = crate::data::system::read(
            text.replace(old, &new).as_bytes(),
            cat.primary().motors.clone(),
            cat.sustainer().motors.clone(),
        )?;
        Ok(sys)
    }

    #[test]
    fn weighing_sd_rel_is_read_defaulted_and_range_checked() {
        let embedded = Catalogue::embedded().expect("embedded");
        assert_eq!(
            embedded.system().environment.weighing_sd_rel,
            DEFAULT_WEIGHING_SD_REL
        );
        // Absent: the embedded default.
        let absent = system_with_weighing("").expect("absent is fine");
        assert_eq!(absent.environment.weighing_sd_rel, DEFAULT_WEIGHING_SD_REL);
        for ok in [0.0, 0.012, 0.05] {
            let sys =
                system_with_weighing(&format!("\"weighing_sd_rel\": {ok}")).expect("in range");
            assert_eq!(sys.environment.weighing_sd_rel, ok);
        }
        // Out of range: one line naming the file, the key's line and what is accepted.
        let line = embedded_text(SYSTEM_FILE)
            .lines()
            .position(|l| l.contains("\"weighing_sd_rel\""))
            .expect("key")
            + 1;
        for bad in ["0.051", "-0.01", "1"] {
            let e = system_with_weighing(&format!("\"weighing_sd_rel\": {bad}"))
                .expect_err("out of range")
                .to_string();
            assert_eq!(
                e,
                format!(
                    "system.json:{line}: environment.weighing_sd_rel: {bad} must be within [0, 0.05] \
                     (the relative σ of the rigged weight: 0.005 is 0.5 % of reading, 0 an exact scale)"
                )
            );
        }
    }

    #[test]
    fn narrowest_row_the_scale_resolves() {
        let mut env = Catalogue::embedded()
            .expect("embedded")
            .system()
            .environment
            .clone();
        // 2 × 1.959964 × 0.005 × 2600 kg = 50.96 kg.
        assert!((env.narrowest_row_kg(2600.0) - 50.959_064).abs() < 1e-9);
        assert!((env.narrowest_row_kg(900.0) - 17.639_676).abs() < 1e-9);
        // A load at the middle of a row that wide is weighed into it with 95 %:
        // |ε|·M ≤ half the width ⇔ |ε| ≤ 1.959964·σ.
        let (m, w) = (10_000.0, env.narrowest_row_kg(10_000.0));
        assert!((0.5 * w / m - 1.959_964 * env.weighing_sd_rel).abs() < 1e-15);
        env.weighing_sd_rel = 0.0;
        assert_eq!(env.narrowest_row_kg(25_000.0), 0.0);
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
    fn aggregate_burn_time_is_the_shared_one_or_the_thrust_weighted_mean() {
        let cat = Catalogue::embedded().expect("embedded");
        // Every report motor of a kind burns equally long: that value, exactly.
        assert_eq!(cat.primary().aggregate_burn_time_s(), Some(0.26));
        assert_eq!(cat.sustainer().aggregate_burn_time_s(), Some(1.1));
        // 10 kN at 0.20 s and 50 kN at 0.32 s: (10·0.20 + 50·0.32)/60 = 0.30 s.
        let mut pack = cat.primary().clone();
        pack.motors.truncate(2);
        pack.motors[0].burn_time_s = 0.20;
        pack.motors[1].burn_time_s = 0.32;
        let t = pack.aggregate_burn_time_s().expect("motors");
        assert!((t - 0.30).abs() < 1e-12, "{t}");
        pack.motors.clear();
        assert_eq!(pack.aggregate_burn_time_s(), None);
    }
}
