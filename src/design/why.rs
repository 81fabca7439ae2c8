//! Why a row does not pass: which bound of the design space its rig sits on, and how
//! its landings fail at the temperature that decides it.
//!
//! **Bounds.** A row that nothing passes keeps the best rig the search found. Where
//! that rig is the strongest (or weakest) pack a level window allows the row while the
//! motors make a stronger (weaker) one, the window's edge held the search back; so
//! does a probe length or delay at the end of its range, or at the end of the chart's
//! few field values where the range goes on; a cluster the descent-velocity band
//! allows at its edge; a row too narrow to be cut into two the scale tells apart.
//! These are facts about the rig and the space, not a promise that the next value
//! passes: `design --suggest` tries that.
//!
//! **Failure.** The rig is landed again at its deciding temperature (the criterion and
//! temperature with the least margin in its confirmation), on a stream of its own
//! ([`why_seed`]) — a description, never a verdict. Every landing above the limit is
//! put in one of four modes:
//! - *stopped too high and fell*: the primary burnt out with the load stopped or
//!   climbing, and the fall after it reached the ground above the limit;
//! - *slowed too little*: the load was still descending at primary burnout, slower
//!   than the limit, and the delay's fall with a sustainer under 1 G made it faster
//!   than the limit by the ground (a weak or short primary, thin air);
//! - *not stopped in time*: the ground came before primary burnout, or the load was
//!   still faster than the limit at burnout;
//! - *sustainer burnt out above ground*: the load fell freely after the sustainer.
//!
//! The variables carrying the exceedance are those whose mean over the exceeding
//! landings is shifted from their mean over all, in standard deviations of the
//! variable: at a share of about 1 % the indicator's variance is too small for
//! first-order indices to be told from noise at these sample sizes, while the shift of
//! some hundreds of exceeding cases is known to a few hundredths of a deviation. A
//! shift is listed when it is at least [`MIN_SHIFT_SD`] and [`SHIFT_SE`] standard errors
//! from zero.
//!
//! **Balance.** Cold dense air slows the descent and rigs over-brake; hot thin air the
//! reverse, the propellant's temperature response partly making up for it. The rig is
//! landed [`BALANCE_CASES`] times at the coldest and the hottest temperature of the plan
//! (the deciding temperature's diagnosis is used where it is an end), on a stream of
//! their own, and each end gives its share of landings above the limit and its most
//! common braking, its modes summed: over (stopped too high and fell), under (slowed
//! too little or not stopped in time), or the sustainer burning out above ground. A row
//! braked mostly over at one end and mostly under at the other is squeezed between the
//! two: what it needs is a thrust that changes differently with temperature, not more
//! or less of it.
//!
//! **Families.** Where no bound held the row, the search screened every primary pack
//! the window allows it; the search keeps no estimate of them, so each of the
//! [`MAX_FAMILIES`] nearest the target ratio is landed again as the row's rig with that
//! primary, [`BALANCE_CASES`] times at every temperature, and described at its worst.

use rayon::prelude::*;
use serde::Serialize;

use crate::data::design_space::DesignSpace;
use crate::data::{Dataset, System};
use crate::design::floor::RowFloor;
use crate::design::options::Catalog;
use crate::design::result::Held;
use crate::model::descent::{Conditions, Landing, Regime};
use crate::model::units::G;
use crate::montecarlo::engine::{for_each_case, RunPlan, CHUNK};
use crate::montecarlo::rng::mix64;
use crate::montecarlo::sampling::{LhsBuffer, Sample, Var, N_VARS};
use crate::output::wording;
use crate::solver::{standard_v0, PackRig, RiggingRow};
use crate::verdict::validate::{row_scenario, row_seed, Plan};

/// Domain of the diagnosis's random numbers ("why-fail" in ASCII).
const WHY_DOMAIN: u64 = 0x7768_792D_6661_696C;

/// The diagnosis's master seed for a chart seeded with `seed`: neither the chart's
/// nor the search's stream.
pub fn why_seed(seed: u64) -> u64 {
    mix64(seed ^ WHY_DOMAIN)
}

/// Cases landed for a diagnosis: at a share of 1 % above the limit, some 650
/// exceeding landings, whose mean shift is known to about 0.04 standard deviations.
pub const DIAGNOSIS_CASES: u64 = 8 * CHUNK as u64;

/// Domain of the balance's landings at the ends of the temperature range
/// ("why-ends" in ASCII): not the numbers of the deciding temperature's diagnosis.
const BALANCE_DOMAIN: u64 = 0x7768_792D_656E_6473;

/// Domain of the primary families' landings ("why-fams" in ASCII).
const FAMILY_DOMAIN: u64 = 0x7768_792D_6661_6D73;

/// Cases landed at an end of the temperature range, and for each primary family at
/// each temperature: a share of 1 % is known to about 0.08 points (one standard
/// error) and its some 160 exceeding landings split into modes; no shifts are drawn
/// from them.
pub const BALANCE_CASES: u64 = 2 * CHUNK as u64;

/// Landings above the limit below which the mode of an exceedance is not named:
/// fewer say too little about how the landings fail.
pub const MIN_MODE_CASES: u64 = 10;

/// Most primary families described for a row that no bound held.
pub const MAX_FAMILIES: usize = 6;

/// Smallest shift listed, standard deviations of the variable.
pub const MIN_SHIFT_SD: f64 = 0.1;

/// Standard errors a listed shift lies from zero (15 variables a row: at 4 a variable
/// that carries nothing is listed about once in 2,000 rows).
pub const SHIFT_SE: f64 = 4.0;

/// Most variables listed.
const MAX_SHIFTS: usize = 5;

/// A kind of bound of the design space.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BoundKind {
    /// The primary is the strongest pack the primary window allows the row.
    PrimaryWindowTop,
    /// The primary is the weakest pack the window allows.
    PrimaryWindowBottom,
    /// The primary is the only pack the window allows (both edges).
    PrimaryWindowOnly,
    /// The sustainer is the strongest pack the sustainer window allows the row.
    SustainerWindowTop,
    /// The sustainer is the weakest pack the window allows.
    SustainerWindowBottom,
    /// The sustainer is the only pack the window allows (both edges).
    SustainerWindowOnly,
    /// The cluster is the largest the descent-velocity band allows.
    LargestCluster,
    /// The cluster is the smallest the band allows.
    SmallestCluster,
    /// The probe length is an end of the probe range.
    ProbeRangeEnd,
    /// The probe length is an end of the chart's few probe lengths, inside the range.
    ProbeBudget,
    /// The delay is an end of the delay range.
    DelayRangeEnd,
    /// The delay is an end of the chart's few delays, inside the range.
    DelayBudget,
    /// The row cannot be cut into two rows the floor allows.
    NarrowestRow,
}

/// A bound the row's rig sits on.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bound {
    /// Its kind.
    pub kind: BoundKind,
    /// In words, with the values.
    pub words: String,
}

/// How a landing above the limit came about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureMode {
    /// Stopped (or climbing) at primary burnout, then fell.
    StoppedHighAndFell,
    /// Still descending at primary burnout, slower than the limit, and faster than it
    /// by the ground: the delay's fall and a sustainer under 1 G added the speed the
    /// primary left.
    DescendingAtBurnout,
    /// Ground before primary burnout, or still faster than the limit at burnout.
    NotStoppedInTime,
    /// The sustainer burnt out above ground and the load fell from there.
    BurnoutAboveGround,
}

impl FailureMode {
    const ALL: [FailureMode; 4] = [
        FailureMode::StoppedHighAndFell,
        FailureMode::DescendingAtBurnout,
        FailureMode::NotStoppedInTime,
        FailureMode::BurnoutAboveGround,
    ];

    /// In words.
    pub fn words(self) -> &'static str {
        match self {
            FailureMode::StoppedHighAndFell => {
                "were stopped too high and fell (stopped or climbing at primary burnout)"
            }
            FailureMode::DescendingAtBurnout => {
                "were slowed too little (still descending at primary burnout, below the limit, and faster by the ground)"
            }
            FailureMode::NotStoppedInTime => {
                "were not stopped in time (faster than the limit at primary burnout)"
            }
            FailureMode::BurnoutAboveGround => "fell after the sustainer burnt out above ground",
        }
    }

    /// The mode of a landing above a limit of `limit_mps`.
    pub fn of(l: &Landing, limit_mps: f64) -> FailureMode {
        match l.regime {
            Regime::AfterSustainerBurnout => FailureMode::BurnoutAboveGround,
            Regime::BeforeIgnition | Regime::PrimaryBurn => FailureMode::NotStoppedInTime,
            Regime::Delay | Regime::Sustainer => {
                if l.climbing || l.v2 <= 0.0 {
                    FailureMode::StoppedHighAndFell
                } else if l.v2 < limit_mps {
                    FailureMode::DescendingAtBurnout
                } else {
                    FailureMode::NotStoppedInTime
                }
            }
        }
    }
}

/// The landings of one mode among those above the limit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeShare {
    /// The mode.
    pub mode: FailureMode,
    /// Landings above the limit in this mode.
    pub cases: u64,
    /// Their share of the landings above the limit.
    pub share: f64,
}

/// How far a variable's mean over the exceeding landings is from its mean over all.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Shift {
    /// The variable's key (`variables.json`).
    pub variable: &'static str,
    /// Its symbol.
    pub symbol: &'static str,
    /// The shift, standard deviations of the variable over all the landings.
    pub shift_sd: f64,
    /// Its standard error, the same units.
    pub standard_error_sd: f64,
}

impl Shift {
    /// In words: "lighter loads (M −0.82 sd)".
    pub fn words(&self) -> String {
        let var = Var::ALL
            .iter()
            .find(|v| v.key() == self.variable)
            .copied()
            .unwrap_or(Var::Mass);
        let (up, down) = direction_words(var);
        format!(
            "{} ({} {} sd)",
            if self.shift_sd > 0.0 { up } else { down },
            self.symbol,
            signed(self.shift_sd)
        )
    }
}

fn signed(x: f64) -> String {
    if x < 0.0 {
        format!("−{:.2}", -x)
    } else {
        format!("+{x:.2}")
    }
}

/// What a variable higher and lower than usual is, in words.
fn direction_words(v: Var) -> (&'static str, &'static str) {
    match v {
        Var::Mass => ("heavier loads", "lighter loads"),
        Var::SeaLevelPressure => ("higher sea-level pressure", "lower sea-level pressure"),
        Var::DragArea => ("larger drag areas", "smaller drag areas"),
        Var::AltitudeFactor => ("low, dense-air drop zones", "high, thin-air drop zones"),
        Var::HorizontalVelocity => ("stronger winds", "lighter winds"),
        Var::Slope => ("slopes further positive", "slopes further negative"),
        Var::Swing => ("swing further positive", "swing further negative"),
        Var::ProbeLength => ("longer probes", "shorter probes"),
        Var::SensorDelay => ("longer sensor delays", "shorter sensor delays"),
        Var::PrimaryBurnTime => ("longer primary burns", "shorter primary burns"),
        Var::PrimaryThrust => ("stronger primaries", "weaker primaries"),
        Var::SustainerThrust => ("stronger sustainers", "weaker sustainers"),
        Var::SustainerBurnTime => ("longer sustainer burns", "shorter sustainer burns"),
        Var::Delay => ("longer delays", "shorter delays"),
        Var::WeighingError => ("scales reading high", "scales reading low"),
    }
}

/// How the row's rig fails at its deciding temperature.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Failure {
    /// The deciding temperature, K.
    pub temperature_k: f64,
    /// The deciding criterion's limit, m/s.
    pub limit_mps: f64,
    /// Landings of the diagnosis.
    pub cases: u64,
    /// Of them, above the limit.
    pub exceeding: u64,
    /// The most common mode among those above the limit (`None` when none was).
    pub mode: Option<FailureMode>,
    /// Every mode seen, most common first.
    pub modes: Vec<ModeShare>,
    /// The variables carrying the exceedance, largest shift first.
    pub shifts: Vec<Shift>,
}

impl Failure {
    /// In words: the mode with its share, then the variables.
    pub fn words(&self) -> String {
        let Some(mode) = self.mode else {
            return format!(
                "at {} K none of {} further landings was above {} m/s",
                self.temperature_k,
                wording::count(self.cases),
                self.limit_mps
            );
        };
        let share = self.modes.first().map_or(0.0, |m| m.share);
        let mut s = format!(
            "at {} K, {} of {} landings above {} m/s {}",
            self.temperature_k,
            wording::percent_setting((share * 100.0).round() / 100.0),
            wording::count(self.exceeding),
            self.limit_mps,
            mode.words()
        );
        if !self.shifts.is_empty() {
            let v: Vec<String> = self.shifts.iter().map(Shift::words).collect();
            s.push_str(&format!("; carried by {}", v.join(", ")));
        }
        s
    }
}

/// Which way a landing above the limit was braked wrong.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Braking {
    /// Braked too hard: stopped too high, and fell ([`FailureMode::StoppedHighAndFell`]).
    Over,
    /// Braked too softly: still descending at burnout or not stopped in time
    /// ([`FailureMode::DescendingAtBurnout`], [`FailureMode::NotStoppedInTime`]).
    Under,
    /// The sustainer burnt out above ground ([`FailureMode::BurnoutAboveGround`]).
    SustainerBurnout,
}

impl Braking {
    /// The braking of a failure mode.
    pub fn of(mode: FailureMode) -> Braking {
        match mode {
            FailureMode::StoppedHighAndFell => Braking::Over,
            FailureMode::DescendingAtBurnout | FailureMode::NotStoppedInTime => Braking::Under,
            FailureMode::BurnoutAboveGround => Braking::SustainerBurnout,
        }
    }

    /// In words: "stopped too high and fell", "slowed too little by the primary".
    pub fn words(self) -> &'static str {
        match self {
            Braking::Over => "stopped too high and fell",
            Braking::Under => "slowed too little by the primary",
            Braking::SustainerBurnout => "falling after the sustainer burnt out above ground",
        }
    }
}

/// The share of some landings of a rig above a limit at one temperature, and how they
/// came about.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Exceedance {
    /// The temperature, K.
    pub temperature_k: f64,
    /// The limit, m/s.
    pub limit_mps: f64,
    /// Landings.
    pub cases: u64,
    /// Of them, above the limit.
    pub exceeding: u64,
    /// `exceeding` / `cases` (0 without cases).
    pub share: f64,
    /// The most common braking among the landings above the limit (its modes summed),
    /// when at least [`MIN_MODE_CASES`] were.
    pub braking: Option<Braking>,
    /// Its share of the landings above the limit (0 when `braking` is none).
    pub braking_share: f64,
    /// Every mode seen, most common first.
    pub modes: Vec<ModeShare>,
}

impl Exceedance {
    /// Of `exceeding` landings of `cases` above `limit_mps` at `temperature_k`, in
    /// the modes `modes` (most common first).
    pub fn of(
        temperature_k: f64,
        limit_mps: f64,
        cases: u64,
        exceeding: u64,
        modes: Vec<ModeShare>,
    ) -> Exceedance {
        // The modes summed by braking: slowed too little and not stopped in time are
        // both too little braking.
        let mut by_braking: Vec<(Braking, f64)> = Vec::new();
        for m in &modes {
            let b = Braking::of(m.mode);
            match by_braking.iter_mut().find(|(x, _)| *x == b) {
                Some((_, share)) => *share += m.share,
                None => by_braking.push((b, m.share)),
            }
        }
        // The largest; on a tie the one of the more common mode (listed first).
        let top = by_braking
            .into_iter()
            .reduce(|a, b| if b.1 > a.1 { b } else { a })
            .filter(|_| exceeding >= MIN_MODE_CASES);
        Exceedance {
            temperature_k,
            limit_mps,
            cases,
            exceeding,
            share: if cases > 0 {
                exceeding as f64 / cases as f64
            } else {
                0.0
            },
            braking: top.map(|(b, _)| b),
            braking_share: top.map_or(0.0, |(_, share)| share),
            modes,
        }
    }

    /// The share and modes of a deciding temperature's diagnosis.
    pub fn from_failure(f: &Failure) -> Exceedance {
        Exceedance::of(
            f.temperature_k,
            f.limit_mps,
            f.cases,
            f.exceeding,
            f.modes.clone(),
        )
    }

    /// The braking when it is that of more than half the landings above the limit.
    pub fn mostly(&self) -> Option<Braking> {
        self.braking.filter(|_| self.braking_share > 0.5)
    }

    /// In words, after "at 233 K": "0.80 % of landings above 3.5 m/s, mostly
    /// over-braking (stopped too high and fell)"; `with_limit`: name the limit.
    fn words(&self, with_limit: bool) -> String {
        let limit = if with_limit {
            format!(" of landings above {} m/s", self.limit_mps)
        } else {
            String::new()
        };
        if self.exceeding == 0 {
            return format!(
                "none of {} landings above {} m/s",
                wording::count(self.cases),
                self.limit_mps
            );
        }
        let share = wording::percent(self.share);
        match self.braking {
            None => format!(
                "{share}{limit} ({} of {}: too few to say how)",
                wording::count(self.exceeding),
                wording::count(self.cases)
            ),
            Some(b) => format!(
                "{share}{limit}, {} {}",
                if self.braking_share > 0.5 {
                    "mostly"
                } else {
                    "most often"
                },
                b.words()
            ),
        }
    }
}

/// A row squeezed between the two ends of the temperature range: braked wrong one way
/// cold and the other way hot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Squeeze {
    /// Over-braking cold, under-braking hot.
    OverColdUnderHot,
    /// Under-braking cold, over-braking hot.
    UnderColdOverHot,
}

impl Squeeze {
    /// In words, with what would help.
    pub fn words(self) -> &'static str {
        match self {
            Squeeze::OverColdUnderHot => {
                "squeezed between the two ends: a change that brakes harder hot and softer cold (a thrust that rises faster with temperature) is what this row needs"
            }
            Squeeze::UnderColdOverHot => {
                "squeezed between the two ends: a change that brakes harder cold and softer hot (a thrust that rises more slowly with temperature) is what this row needs"
            }
        }
    }
}

/// The braking of a row's rig at the coldest and the hottest temperature of the plan.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Balance {
    /// At the coldest temperature.
    pub cold: Exceedance,
    /// At the hottest.
    pub hot: Exceedance,
    /// Braked wrong one way at one end and the other way at the other (each end's
    /// braking that of more than half its landings above the limit).
    pub squeeze: Option<Squeeze>,
}

impl Balance {
    /// The balance of the two ends.
    pub fn new(cold: Exceedance, hot: Exceedance) -> Balance {
        let squeeze = match (cold.mostly(), hot.mostly()) {
            (Some(Braking::Over), Some(Braking::Under)) => Some(Squeeze::OverColdUnderHot),
            (Some(Braking::Under), Some(Braking::Over)) => Some(Squeeze::UnderColdOverHot),
            _ => None,
        };
        Balance { cold, hot, squeeze }
    }

    /// In words: "at 233 K 0.80 % of landings above 3.5 m/s, mostly over-braking
    /// (…); at 311 K 4.50 %, mostly under-braking (…) — squeezed between …".
    pub fn words(&self) -> String {
        let mut s = format!("at {} K {}", self.cold.temperature_k, self.cold.words(true));
        if self.hot.temperature_k != self.cold.temperature_k {
            s.push_str(&format!(
                "; at {} K {}",
                self.hot.temperature_k,
                self.hot.words(false)
            ));
        }
        if let Some(q) = self.squeeze {
            s.push_str(&format!(" — {}", q.words()));
        }
        s
    }
}

/// The rigs of one primary pack, for a row that no bound held: the row's rig with
/// that primary, at its worst temperature.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Family {
    /// The primary's thrust, kN.
    pub thrust_kn: f64,
    /// Its motors in words.
    pub motors: String,
    /// Its thrust/mass at the row's middle, G.
    pub ratio_g: f64,
    /// It is the row's rig's own primary.
    pub own: bool,
    /// Its landings at the temperature with the largest share above the limit.
    pub worst: Exceedance,
}

impl Family {
    /// In words: "60 kN (6 × 10 kN, 6.3 G; the row's): worst at 311 K, 4.50 % of
    /// landings above 3.5 m/s, mostly slowed too little by the primary".
    pub fn words(&self) -> String {
        format!(
            "{} ({}, {} G{}): worst at {} K, {}",
            wording::kn(self.thrust_kn),
            self.motors,
            wording::quantity(self.ratio_g, 1),
            if self.own { "; the row's" } else { "" },
            self.worst.temperature_k,
            self.worst.words(true)
        )
    }
}

/// What held a row back and how it fails: the row record's `held_back`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HeldBack {
    /// The bounds of the design space its rig sits on (empty: none).
    pub bounds: Vec<Bound>,
    /// How its rig fails at the deciding temperature.
    pub failure: Failure,
    /// Its rig's braking at the coldest and hottest temperature of the plan.
    pub balance: Option<Balance>,
    /// Where no bound held it (`bounds` empty): the primary families its search
    /// screened, nearest the target ratio first kept, ascending by thrust (empty
    /// otherwise).
    pub families: Vec<Family>,
}

impl HeldBack {
    /// The bounds in words, one phrase each, or that there was none.
    pub fn bounds_words(&self) -> Vec<String> {
        if self.bounds.is_empty() {
            vec!["no bound of the design space: its rig lies inside every window and range".into()]
        } else {
            self.bounds.iter().map(|b| b.words.clone()).collect()
        }
    }

    /// The braking at the two ends in words, after "Braking: " (empty without it).
    pub fn balance_words(&self) -> String {
        self.balance
            .as_ref()
            .map_or_else(String::new, Balance::words)
    }

    /// The primary families in words: a lead phrase, then one phrase a family (empty
    /// where a bound held the row).
    pub fn families_words(&self) -> Vec<String> {
        if self.families.is_empty() {
            return Vec::new();
        }
        let mut out = vec![
            "the search screened every primary pack the window allows; the row's rig with each of those nearest the target, at its worst temperature:".to_string(),
        ];
        out.extend(self.families.iter().map(Family::words));
        out
    }
}

/// What a diagnosis reads of the design: the space, the field sets and the chart's.
pub struct Space<'a> {
    /// The system (its windows' targets, band, scale).
    pub sys: &'a System,
    /// Its design space.
    pub space: &'a DesignSpace,
    /// The choice lists with the chart's field settings.
    pub catalog: &'a Catalog,
    /// The whole field sets (the ranges, with the system's own values).
    pub whole: &'a Held,
    /// The chart's field settings.
    pub held: &'a Held,
}

/// The bounds of the design space `rig` sits on, for a row cut from the solver rig
/// `solver`.
pub fn bounds(s: &Space<'_>, rig: &RiggingRow, solver: &RiggingRow) -> Vec<Bound> {
    let mut out = Vec::new();
    let (from, to) = (rig.from_kg, rig.to_kg);
    let ratio = |kn: f64, kg: f64| kn * 1e3 / (kg * G);
    let g = |x: f64| format!("{} G", wording::quantity(x, 2));
    for (name, edge, pack, w, kinds) in [
        (
            "primary",
            s.catalog.primary_edge(rig, solver),
            &rig.primary,
            s.space.primary.ratio_within_g,
            [
                BoundKind::PrimaryWindowTop,
                BoundKind::PrimaryWindowBottom,
                BoundKind::PrimaryWindowOnly,
            ],
        ),
        (
            "sustainer",
            s.catalog.sustainer_edge(rig, solver),
            &rig.sustainer,
            s.space.sustainer.ratio_within_g,
            [
                BoundKind::SustainerWindowTop,
                BoundKind::SustainerWindowBottom,
                BoundKind::SustainerWindowOnly,
            ],
        ),
    ] {
        let [lo, hi] = edge.window_g;
        let up = edge.above.as_ref().map(|next| {
            format!(
                "{} is {} at {} kg, over {}",
                wording::kn(next.thrust_kn),
                g(ratio(next.thrust_kn, from)),
                wording::mass(from),
                g(hi)
            )
        });
        let down = edge.below.as_ref().map(|next| {
            format!(
                "{} is {} at {} kg, under {}",
                wording::kn(next.thrust_kn),
                g(ratio(next.thrust_kn, to)),
                wording::mass(to),
                g(lo)
            )
        });
        let (kind, edge_words, next) = match (up, down) {
            (Some(u), Some(d)) => (kinds[2], "the only pack", format!("{u}; {d}")),
            (Some(u), None) => (kinds[0], "the strongest", u),
            (None, Some(d)) => (kinds[1], "the weakest", d),
            (None, None) => continue,
        };
        out.push(Bound {
            kind,
            words: format!(
                "{name} window {} ± {} G: {} ({}) is {edge_words} it allows; {next}",
                wording::quantity(0.5 * (lo + hi), 2),
                wording::quantity(w, 2),
                wording::kn(pack.thrust_kn),
                pack.words(),
            ),
        });
    }
    let cluster = s.catalog.cluster_edge(rig, solver);
    let band = &s.sys.descent_velocity.band_mps;
    if let Some(c) = &cluster.larger {
        out.push(Bound {
            kind: BoundKind::LargestCluster,
            words: format!(
                "descent-velocity band {}–{} m/s: its cluster is the largest it allows; {} descends at {} m/s at {} kg",
                band[0],
                band[1],
                c.words(),
                wording::quantity(standard_v0(to, c.drag_area_m2), 1),
                wording::mass(to)
            ),
        });
    }
    if let Some(c) = &cluster.smaller {
        out.push(Bound {
            kind: BoundKind::SmallestCluster,
            words: format!(
                "descent-velocity band {}–{} m/s: its cluster is the smallest it allows; {} descends at {} m/s at {} kg",
                band[0],
                band[1],
                c.words(),
                wording::quantity(standard_v0(from, c.drag_area_m2), 1),
                wording::mass(from)
            ),
        });
    }
    let setting = |v: f64,
                   held: &[f64],
                   whole: &[f64],
                   what: &str,
                   unit: &str,
                   kinds: [BoundKind; 2],
                   out: &mut Vec<Bound>| {
        let (Some(&h0), Some(&h1), Some(&w0), Some(&w1)) =
            (held.first(), held.last(), whole.first(), whole.last())
        else {
            return;
        };
        let value = format!("{} {unit}", wording::setting(v));
        if v == w1 && v == h1 && w1 > w0 {
            out.push(Bound {
                kind: kinds[0],
                words: format!("{what} range: {value} is its top"),
            });
        } else if v == w0 && v == h0 && w1 > w0 {
            out.push(Bound {
                kind: kinds[0],
                words: format!("{what} range: {value} is its bottom"),
            });
        } else if (v == h1 && v < w1) || (v == h0 && v > w0) {
            let values: Vec<String> = held.iter().map(|x| wording::setting(*x)).collect();
            out.push(Bound {
                kind: kinds[1],
                words: format!(
                    "the chart's {what}s {} {unit} (range {}–{}): {value} is the {} of them",
                    values.join(", "),
                    wording::setting(w0),
                    wording::setting(w1),
                    if held.len() == 1 {
                        "only one"
                    } else if v == h1 {
                        "largest"
                    } else {
                        "smallest"
                    }
                ),
            });
        }
    };
    setting(
        rig.probe_length_m,
        &s.held.probe_lengths_m,
        &s.whole.probe_lengths_m,
        "probe length",
        "m",
        [BoundKind::ProbeRangeEnd, BoundKind::ProbeBudget],
        &mut out,
    );
    setting(
        rig.delay_s,
        &s.held.delays_s,
        &s.whole.delays_s,
        "delay",
        "s",
        [BoundKind::DelayRangeEnd, BoundKind::DelayBudget],
        &mut out,
    );
    let floor = RowFloor::of(s.sys);
    if floor.middle(from, to).is_none() {
        out.push(Bound {
            kind: BoundKind::NarrowestRow,
            words: format!(
                "narrowest row: the row's {} kg cannot be cut into two of at least {} kg",
                wording::mass(to - from),
                wording::mass(floor.narrowest_kg(from, to).ceil())
            ),
        });
    }
    out
}

/// Sums over some cases: all, and those above the limit.
#[derive(Debug, Clone)]
struct Sums {
    n: u64,
    sum: [f64; N_VARS],
    sq: [f64; N_VARS],
    k: u64,
    ksum: [f64; N_VARS],
    ksq: [f64; N_VARS],
    modes: [u64; 4],
}

impl Sums {
    fn zero() -> Sums {
        Sums {
            n: 0,
            sum: [0.0; N_VARS],
            sq: [0.0; N_VARS],
            k: 0,
            ksum: [0.0; N_VARS],
            ksq: [0.0; N_VARS],
            modes: [0; 4],
        }
    }

    fn add_case(&mut self, s: &Sample, l: &Landing, limit: f64) {
        self.n += 1;
        for (i, &x) in s.0.iter().enumerate() {
            self.sum[i] += x;
            self.sq[i] += x * x;
        }
        if l.vi > limit {
            self.k += 1;
            for (i, &x) in s.0.iter().enumerate() {
                self.ksum[i] += x;
                self.ksq[i] += x * x;
            }
            let m = FailureMode::of(l, limit);
            if let Some(j) = FailureMode::ALL.iter().position(|&x| x == m) {
                self.modes[j] += 1;
            }
        }
    }

    fn add(mut self, o: &Sums) -> Sums {
        self.n += o.n;
        self.k += o.k;
        for i in 0..N_VARS {
            self.sum[i] += o.sum[i];
            self.sq[i] += o.sq[i];
            self.ksum[i] += o.ksum[i];
            self.ksq[i] += o.ksq[i];
        }
        for (a, b) in self.modes.iter_mut().zip(&o.modes) {
            *a += b;
        }
        self
    }
}

/// The shifts of `sums` that are listed (see the module documentation), largest
/// first.
fn shifts(sums: &Sums) -> Vec<Shift> {
    let (n, k) = (sums.n as f64, sums.k as f64);
    if sums.k < 2 || sums.n <= sums.k {
        return Vec::new();
    }
    let var = |sum: f64, sq: f64, m: f64| ((sq - sum * sum / m) / (m - 1.0)).max(0.0);
    let mut out: Vec<Shift> = Var::ALL
        .iter()
        .filter_map(|&v| {
            let i = v.index();
            let sd = var(sums.sum[i], sums.sq[i], n).sqrt();
            // A variable held fixed in this row (or all but fixed) carries nothing.
            if sd.is_nan() || sd <= 1e-12 * (sums.sum[i] / n).abs().max(1e-300) {
                return None;
            }
            let sd_k = var(sums.ksum[i], sums.ksq[i], k).sqrt();
            let shift = (sums.ksum[i] / k - sums.sum[i] / n) / sd;
            let se = sd_k / sd * (1.0 / k - 1.0 / n).max(0.0).sqrt();
            (shift.abs() >= MIN_SHIFT_SD && shift.abs() >= SHIFT_SE * se).then_some(Shift {
                variable: v.key(),
                symbol: v.symbol(),
                shift_sd: shift,
                standard_error_sd: se,
            })
        })
        .collect();
    out.sort_by(|a, b| {
        b.shift_sd
            .abs()
            .total_cmp(&a.shift_sd.abs())
            .then(a.variable.cmp(b.variable))
    });
    out.truncate(MAX_SHIFTS);
    out
}

/// The sums of `cases` landings of `rig` at `temperature_k` against `limit_mps` on the
/// stream `master` (mixed with the rig and temperature), with `plan`'s sampling and
/// slope form: chunks in parallel, summed in chunk order, so the same inputs give the
/// same sums whatever the thread count.
fn land(
    data: &Dataset,
    plan: &Plan,
    rig: &RiggingRow,
    temperature_k: f64,
    limit_mps: f64,
    cases: u64,
    master: u64,
) -> Sums {
    let env = &data.catalogue.system().environment;
    let scenario = row_scenario(&data.scenario, rig, env);
    let cond = Conditions::new(temperature_k, &scenario.temperature_model, plan.slope_form);
    let seed = row_seed(master, rig, temperature_k);
    let run = RunPlan::new(cases, seed, plan.design);
    let chunks = cases.div_ceil(CHUNK as u64);
    let parts: Vec<Sums> = (0..chunks)
        .into_par_iter()
        .map(|k| {
            let len = (cases - k * CHUNK as u64).min(CHUNK as u64) as usize;
            let mut buf = LhsBuffer::default();
            let mut s = Sums::zero();
            for_each_case(&scenario, &cond, &run, k, len, &mut buf, |x, l| {
                s.add_case(x, l, limit_mps);
            });
            s
        })
        .collect();
    // Summed in chunk order: the same bytes whatever the thread count.
    parts.iter().fold(Sums::zero(), Sums::add)
}

/// The modes seen among the landings above the limit of `sums`, most common first.
fn modes_of(sums: &Sums) -> Vec<ModeShare> {
    let mut modes: Vec<ModeShare> = FailureMode::ALL
        .iter()
        .zip(sums.modes)
        .filter(|(_, c)| *c > 0)
        .map(|(&mode, cases)| ModeShare {
            mode,
            cases,
            share: cases as f64 / sums.k as f64,
        })
        .collect();
    modes.sort_by_key(|m| std::cmp::Reverse(m.cases));
    modes
}

/// How `rig` fails at `temperature_k` against the limit `limit_mps`: [`DIAGNOSIS_CASES`]
/// landings on the diagnosis's stream of `plan`'s seed, with `plan`'s sampling and
/// slope form. The same inputs give the same figures whatever the thread count.
pub fn failure(
    data: &Dataset,
    plan: &Plan,
    rig: &RiggingRow,
    temperature_k: f64,
    limit_mps: f64,
) -> Failure {
    let sums = land(
        data,
        plan,
        rig,
        temperature_k,
        limit_mps,
        DIAGNOSIS_CASES,
        why_seed(plan.seed),
    );
    let modes = modes_of(&sums);
    Failure {
        temperature_k,
        limit_mps,
        cases: sums.n,
        exceeding: sums.k,
        mode: modes.first().map(|m| m.mode),
        shifts: shifts(&sums),
        modes,
    }
}

/// The share of [`BALANCE_CASES`] landings of `rig` above `limit_mps` at
/// `temperature_k`, on the stream `master`, and how they came about.
fn exceedance(
    data: &Dataset,
    plan: &Plan,
    rig: &RiggingRow,
    temperature_k: f64,
    limit_mps: f64,
    master: u64,
) -> Exceedance {
    let sums = land(
        data,
        plan,
        rig,
        temperature_k,
        limit_mps,
        BALANCE_CASES,
        master,
    );
    Exceedance::of(temperature_k, limit_mps, sums.n, sums.k, modes_of(&sums))
}

/// The coldest and the hottest temperature of `plan` (`None` without temperatures).
fn ends(plan: &Plan) -> Option<(f64, f64)> {
    let cold = plan.temperatures_k.iter().copied().reduce(f64::min)?;
    let hot = plan.temperatures_k.iter().copied().reduce(f64::max)?;
    Some((cold, hot))
}

/// The braking balance of `rig` at the coldest and hottest temperature of `plan`
/// against `failure`'s limit: [`BALANCE_CASES`] landings at each end on a stream of
/// their own, `failure` itself at an end that is its deciding temperature. `None`
/// when the plan has no temperatures.
pub fn balance(
    data: &Dataset,
    plan: &Plan,
    rig: &RiggingRow,
    failure: &Failure,
) -> Option<Balance> {
    let (cold, hot) = ends(plan)?;
    let master = mix64(why_seed(plan.seed) ^ BALANCE_DOMAIN);
    let at = |t: f64| {
        if t == failure.temperature_k {
            Exceedance::from_failure(failure)
        } else {
            exceedance(data, plan, rig, t, failure.limit_mps, master)
        }
    };
    let (cold, hot) = rayon::join(|| at(cold), || at(hot));
    Some(Balance::new(cold, hot))
}

/// The primary families of a row that no bound held: of the primary packs `primary`
/// its search could choose (ascending by thrust), the [`MAX_FAMILIES`] whose
/// thrust/mass at the row's middle is nearest `target_ratio_g`, each as `rig` with that
/// primary, landed [`BALANCE_CASES`] times at every temperature of `plan` against
/// `limit_mps` on a stream of their own, and described at its worst (the largest
/// share; the first in the plan's order of equal ones). Ascending by thrust.
pub fn families(
    data: &Dataset,
    plan: &Plan,
    rig: &RiggingRow,
    primary: &[PackRig],
    target_ratio_g: f64,
    limit_mps: f64,
) -> Vec<Family> {
    let middle = 0.5 * (rig.from_kg + rig.to_kg);
    let ratio = |p: &PackRig| p.thrust_kn * 1e3 / (middle * G);
    let mut near: Vec<&PackRig> = primary.iter().collect();
    near.sort_by(|a, b| {
        (ratio(a) - target_ratio_g)
            .abs()
            .total_cmp(&(ratio(b) - target_ratio_g).abs())
            .then(a.thrust_kn.total_cmp(&b.thrust_kn))
    });
    near.truncate(MAX_FAMILIES);
    near.sort_by(|a, b| a.thrust_kn.total_cmp(&b.thrust_kn));
    let master = mix64(why_seed(plan.seed) ^ FAMILY_DOMAIN);
    near.par_iter()
        .filter_map(|p| {
            let member = RiggingRow {
                primary: (*p).clone(),
                ..rig.clone()
            };
            let at: Vec<Exceedance> = plan
                .temperatures_k
                .par_iter()
                .map(|&t| exceedance(data, plan, &member, t, limit_mps, master))
                .collect();
            let worst = at
                .into_iter()
                .reduce(|a, b| if b.share > a.share { b } else { a })?;
            Some(Family {
                thrust_kn: p.thrust_kn,
                motors: p.words(),
                ratio_g: ratio(p),
                own: **p == rig.primary,
                worst,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sums_of(rows: &[([f64; N_VARS], bool)]) -> Sums {
        let mut s = Sums::zero();
        for (x, above) in rows {
            s.n += 1;
            for (i, &v) in x.iter().enumerate() {
                s.sum[i] += v;
                s.sq[i] += v * v;
                if *above {
                    s.ksum[i] += v;
                    s.ksq[i] += v * v;
                }
            }
            s.k += u64::from(*above);
        }
        s
    }

    #[test]
    fn the_shift_names_the_variable_that_decides_the_exceedance() {
        // Mass uniform over 0..1 exceeds when below 0.1: the exceeding mean is 0.05,
        // the mean 0.5, the sd 1/√12, so the shift is −0.45·√12 = −1.559 sd; the other
        // variables, independent of the outcome, are not listed.
        let n = 20_000;
        let mut rows = Vec::with_capacity(n);
        for i in 0..n {
            let u = (i as f64 + 0.5) / n as f64;
            let mut x = [1.0; N_VARS];
            x[Var::Mass.index()] = u;
            // An unrelated variable: a fixed permutation of the grid.
            x[Var::DragArea.index()] = ((i * 7919) % n) as f64 / n as f64;
            rows.push((x, u < 0.1));
        }
        let s = shifts(&sums_of(&rows));
        assert_eq!(s.len(), 1, "{s:?}");
        assert_eq!(s[0].variable, "mass_kg");
        assert!((s[0].shift_sd + 0.45 * 12f64.sqrt()).abs() < 0.01, "{s:?}");
        assert_eq!(s[0].words(), "lighter loads (M −1.56 sd)");
    }

    #[test]
    fn a_landing_stopped_at_burnout_fell_and_one_still_descending_was_slowed_too_little() {
        let l = |regime, v2| Landing {
            h0: 0.0,
            h1: 0.0,
            h2: 0.0,
            h3: 0.0,
            v0: 16.0,
            v2,
            v3: 0.0,
            ti: 0.0,
            vi: 5.0,
            regime,
            climbing: v2 < 0.0,
        };
        assert_eq!(
            FailureMode::of(&l(Regime::Sustainer, -1.0), 3.5),
            FailureMode::StoppedHighAndFell
        );
        assert_eq!(
            FailureMode::of(&l(Regime::Delay, 0.0), 3.5),
            FailureMode::StoppedHighAndFell
        );
        // Descending at 2 m/s at burnout, under the 3.5 m/s limit, and at 5 m/s by the
        // ground: the primary left too much speed for the delay and the sustainer (the
        // hot, thin-air landings of a weak, short primary), not a stop too high.
        assert_eq!(
            FailureMode::of(&l(Regime::Delay, 2.0), 3.5),
            FailureMode::DescendingAtBurnout
        );
        assert_eq!(
            FailureMode::of(&l(Regime::Sustainer, 3.49), 3.5),
            FailureMode::DescendingAtBurnout
        );
        assert_eq!(
            Braking::of(FailureMode::DescendingAtBurnout),
            Braking::Under
        );
        assert_eq!(
            FailureMode::of(&l(Regime::Sustainer, 6.0), 3.5),
            FailureMode::NotStoppedInTime
        );
        assert_eq!(
            FailureMode::of(&l(Regime::PrimaryBurn, 0.0), 3.5),
            FailureMode::NotStoppedInTime
        );
        assert_eq!(
            FailureMode::of(&l(Regime::AfterSustainerBurnout, 0.0), 3.5),
            FailureMode::BurnoutAboveGround
        );
    }

    fn mode(mode: FailureMode, cases: u64, of: u64) -> ModeShare {
        ModeShare {
            mode,
            cases,
            share: cases as f64 / of as f64,
        }
    }

    /// 16,384 landings at `t` K with `over` stopped high and `under` not stopped.
    fn end(t: f64, over: u64, under: u64) -> Exceedance {
        let k = over + under;
        let mut modes: Vec<ModeShare> = [
            (FailureMode::StoppedHighAndFell, over),
            (FailureMode::NotStoppedInTime, under),
        ]
        .into_iter()
        .filter(|(_, c)| *c > 0)
        .map(|(m, c)| mode(m, c, k))
        .collect();
        modes.sort_by_key(|m| std::cmp::Reverse(m.cases));
        Exceedance::of(t, 3.5, BALANCE_CASES, k, modes)
    }

    #[test]
    fn a_rig_over_braking_cold_and_under_braking_hot_is_squeezed() {
        // 131 of 16,384 is 0.80 %, 100 of them stopped high; 737 is 4.50 %, 600 not
        // stopped in time.
        let b = Balance::new(end(233.0, 100, 31), end(311.0, 137, 600));
        assert_eq!(b.cold.braking, Some(Braking::Over));
        assert_eq!(b.hot.mostly(), Some(Braking::Under));
        assert_eq!(b.squeeze, Some(Squeeze::OverColdUnderHot));
        assert_eq!(
            b.words(),
            "at 233 K 0.80 % of landings above 3.5 m/s, mostly stopped too high and fell; \
             at 311 K 4.50 %, mostly slowed too little by the primary — squeezed between the two ends: \
             a change that brakes harder hot and softer cold (a thrust that rises faster with temperature) \
             is what this row needs"
        );
        // The reverse pattern has its own advice.
        let r = Balance::new(end(233.0, 31, 100), end(311.0, 600, 137));
        assert_eq!(r.squeeze, Some(Squeeze::UnderColdOverHot));
        assert!(r
            .words()
            .ends_with("rises more slowly with temperature) is what this row needs"));
    }

    #[test]
    fn the_two_modes_of_too_little_braking_count_together() {
        // 40 % slowed too little, 35 % not stopped in time, 25 % stopped too high: the
        // most common mode is under half, but too little braking is three quarters.
        let modes = vec![
            mode(FailureMode::DescendingAtBurnout, 400, 1000),
            mode(FailureMode::NotStoppedInTime, 350, 1000),
            mode(FailureMode::StoppedHighAndFell, 250, 1000),
        ];
        let e = Exceedance::of(311.0, 3.5, BALANCE_CASES, 1000, modes);
        assert_eq!(e.braking, Some(Braking::Under));
        assert!(
            (e.braking_share - 0.75).abs() < 1e-12,
            "{}",
            e.braking_share
        );
        assert_eq!(e.mostly(), Some(Braking::Under));
    }

    #[test]
    fn no_squeeze_without_a_clear_majority_at_both_ends() {
        // The same braking at both ends: no squeeze.
        assert_eq!(
            Balance::new(end(233.0, 0, 50), end(311.0, 0, 700)).squeeze,
            None
        );
        // Half and half is not "mostly": named "most often", and no squeeze.
        let even = Balance::new(end(233.0, 60, 60), end(311.0, 0, 700));
        assert_eq!(even.cold.mostly(), None);
        assert_eq!(even.squeeze, None);
        assert!(even
            .words()
            .starts_with("at 233 K 0.73 % of landings above 3.5 m/s, most often"));
        // Fewer than MIN_MODE_CASES above the limit: the mode is not named.
        let few = Balance::new(end(233.0, 5, 0), end(311.0, 0, 700));
        assert_eq!(few.cold.braking, None);
        assert_eq!(few.squeeze, None);
        assert!(
            few.words().starts_with(
                "at 233 K 0.03 % of landings above 3.5 m/s (5 of 16,384: too few to say how);"
            ),
            "{}",
            few.words()
        );
        // None above the limit.
        let none = Balance::new(end(233.0, 0, 0), end(311.0, 0, 700));
        assert!(none
            .words()
            .starts_with("at 233 K none of 16,384 landings above 3.5 m/s;"));
        assert_eq!(none.cold.share, 0.0);
    }

    #[test]
    fn a_deciding_temperature_at_an_end_gives_its_own_figures() {
        let f = Failure {
            temperature_k: 311.0,
            limit_mps: 3.5,
            cases: DIAGNOSIS_CASES,
            exceeding: 3000,
            mode: Some(FailureMode::NotStoppedInTime),
            modes: vec![
                mode(FailureMode::NotStoppedInTime, 2000, 3000),
                mode(FailureMode::StoppedHighAndFell, 1000, 3000),
            ],
            shifts: Vec::new(),
        };
        let e = Exceedance::from_failure(&f);
        assert_eq!((e.cases, e.exceeding), (DIAGNOSIS_CASES, 3000));
        assert!((e.share - 3000.0 / DIAGNOSIS_CASES as f64).abs() < 1e-15);
        assert_eq!(e.mostly(), Some(Braking::Under));
        assert!((e.braking_share - 2.0 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn families_are_listed_after_a_lead_only_where_no_bound_held_the_row() {
        let f = Failure {
            temperature_k: 311.0,
            limit_mps: 3.5,
            cases: DIAGNOSIS_CASES,
            exceeding: 0,
            mode: None,
            modes: Vec::new(),
            shifts: Vec::new(),
        };
        let family = |kn: f64, own: bool, e: Exceedance| Family {
            thrust_kn: kn,
            motors: format!("{} × 10 kN", kn / 10.0),
            ratio_g: kn * 1e3 / (1000.0 * G),
            own,
            worst: e,
        };
        let mut h = HeldBack {
            bounds: Vec::new(),
            failure: f,
            balance: None,
            families: vec![
                family(60.0, false, end(233.0, 100, 31)),
                family(70.0, true, end(311.0, 137, 600)),
            ],
        };
        let w = h.families_words();
        assert_eq!(w.len(), 3);
        assert!(w[0].starts_with("the search screened every primary pack"));
        assert_eq!(
            w[2],
            "70 kN (7 × 10 kN, 7.1 G; the row's): worst at 311 K, 4.50 % of landings above 3.5 m/s, mostly slowed too little by the primary"
        );
        assert!(w[1].starts_with("60 kN (6 × 10 kN, 6.1 G): worst at 233 K, 0.80 %"));
        assert_eq!(h.balance_words(), "");
        h.families.clear();
        assert!(h.families_words().is_empty());
    }
}
