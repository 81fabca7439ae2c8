//! What held a row back and how it fails: the row record's `held_back` in
//! `design.json` ([`RowDiagnosis`]), and the words the chart prints of it. The explainer
//! that lands the rig and fills it in is [`crate::design::why`]; this is the record
//! alone, so that the design's records ([`crate::design::result`]) need not import it.
//! `held_back/bound.rs`: a bound of the design space the rig sits on ([`Bound`]), as
//! the values that place it there.

use serde::Serialize;

use crate::model::descent::{Landing, Regime};
use crate::montecarlo::sampling::Var;
use crate::output::wording;

mod bound;

pub use bound::{BandBound, Bound, BoundKind, LeftOut, Level, NextPack, Setting, WindowBound};

/// Landings above the limit below which the mode of an exceedance is not named:
/// fewer say too little about how the landings fail.
pub const MIN_MODE_CASES: u64 = 10;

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
    /// Every mode, in the order a diagnosis counts them.
    pub(crate) const ALL: [FailureMode; 4] = [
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
    /// The load that decided it, kg (its measured weight); absent where the row is
    /// judged for loads uniform over it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub load_kg: Option<f64>,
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
        let at = match self.load_kg {
            Some(kg) => format!(
                "{} K for a load of {} kg",
                self.temperature_k,
                wording::mass(kg)
            ),
            None => format!("{} K", self.temperature_k),
        };
        let Some(mode) = self.mode else {
            return format!(
                "at {at} none of {} further landings was above {} m/s",
                wording::count(self.cases),
                self.limit_mps
            );
        };
        let share = self.modes.first().map_or(0.0, |m| m.share);
        let mut s = format!(
            "at {at}, {} of {} landings above {} m/s {}",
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
pub enum OppositeBraking {
    /// Over-braking cold, under-braking hot.
    OverColdUnderHot,
    /// Under-braking cold, over-braking hot.
    UnderColdOverHot,
}

impl OppositeBraking {
    /// In words, with what would help.
    pub fn words(self) -> &'static str {
        match self {
            OppositeBraking::OverColdUnderHot => {
                "squeezed between the two ends: a change that brakes harder hot and softer cold (a thrust that rises faster with temperature) is what this row needs"
            }
            OppositeBraking::UnderColdOverHot => {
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
    pub squeeze: Option<OppositeBraking>,
}

impl Balance {
    /// The balance of the two ends.
    pub fn new(cold: Exceedance, hot: Exceedance) -> Balance {
        let squeeze = match (cold.mostly(), hot.mostly()) {
            (Some(Braking::Over), Some(Braking::Under)) => Some(OppositeBraking::OverColdUnderHot),
            (Some(Braking::Under), Some(Braking::Over)) => Some(OppositeBraking::UnderColdOverHot),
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
pub struct RowDiagnosis {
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

impl RowDiagnosis {
    /// The bounds in words, one phrase each, or that there was none.
    pub fn bounds_words(&self) -> Vec<String> {
        if self.bounds.is_empty() {
            vec!["no bound of the design space: its rig lies inside every window and range".into()]
        } else {
            self.bounds.iter().map(Bound::to_string).collect()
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::why::{BALANCE_CASES, DIAGNOSIS_CASES};
    use crate::model::units::G;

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
        assert_eq!(b.squeeze, Some(OppositeBraking::OverColdUnderHot));
        assert_eq!(
            b.words(),
            "at 233 K 0.80 % of landings above 3.5 m/s, mostly stopped too high and fell; \
             at 311 K 4.50 %, mostly slowed too little by the primary — squeezed between the two ends: \
             a change that brakes harder hot and softer cold (a thrust that rises faster with temperature) \
             is what this row needs"
        );
        // The reverse pattern has its own advice.
        let r = Balance::new(end(233.0, 31, 100), end(311.0, 600, 137));
        assert_eq!(r.squeeze, Some(OppositeBraking::UnderColdOverHot));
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
            load_kg: None,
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
            load_kg: None,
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
        let mut h = RowDiagnosis {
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
