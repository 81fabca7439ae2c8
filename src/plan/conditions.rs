//! A drop's conditions, as the drop-zone officer knows them: the drop zone's elevation
//! (or its surface pressure), the ground temperature, the wind, the slope and the
//! swing, each a value, a range or unknown. Turned into the changes `simulate --set`
//! makes ([`Override`]s of the row's own distributions) and the temperatures judged,
//! and compared with the envelope the chart was validated for.

use std::fmt;

use serde::Serialize;

use crate::data::Environment;
use crate::model::atmosphere::altitude_factor;
use crate::model::units::number;
use crate::montecarlo::overrides::{Field, Override};
use crate::montecarlo::sampling::{Dist, Scenario, Var};
use crate::output::wording;

/// One condition: a value, or a range `lo..hi` (lo ≤ hi).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Condition {
    /// Known: this value.
    Value { value: f64 },
    /// Known to lie within [lo, hi].
    Range { lo: f64, hi: f64 },
}

impl Condition {
    /// The lowest value the condition allows.
    pub fn lo(self) -> f64 {
        match self {
            Condition::Value { value } => value,
            Condition::Range { lo, .. } => lo,
        }
    }

    /// The highest value the condition allows.
    pub fn hi(self) -> f64 {
        match self {
            Condition::Value { value } => value,
            Condition::Range { hi, .. } => hi,
        }
    }

    /// The condition as a person reads it, with `unit` and a real minus sign: "300 m",
    /// "0 to 6 m/s", "−2 to 3°".
    pub fn words(self, unit: &str) -> String {
        let sep = if unit == "°" { "" } else { " " };
        match self {
            Condition::Value { value } => format!("{}{sep}{unit}", wording::signed(value, 3)),
            Condition::Range { lo, hi } => format!(
                "{} to {}{sep}{unit}",
                wording::signed(lo, 3),
                wording::signed(hi, 3)
            ),
        }
    }
}

/// Why a condition could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConditionError {
    /// Not a number, nor `LO..HI`.
    #[error("`{0}` is not a value or a range (write e.g. `300` or `0..6`)")]
    Syntax(String),
    /// A range whose low end is above its high end.
    #[error("`{0}`: the low end is above the high end")]
    Reversed(String),
    /// Both the elevation and the surface pressure (each sets the air's density).
    #[error("give the drop zone's elevation or its surface pressure, not both")]
    Both,
    /// Outside what the model can take.
    #[error("{value} outside {accepted}")]
    Outside {
        /// The end or ends outside, with their verb: "150 m/s is", "-100 and 100
        /// m/s are both".
        value: String,
        accepted: String,
    },
}

/// Reads `300`, `-2.5`, `0..6` or `-2..3` (spaces allowed around `..`).
///
/// # Errors
/// [`ConditionError::Syntax`] or [`ConditionError::Reversed`].
///
/// # Examples
/// ```
/// use retrorig::plan::{parse_condition, Condition};
/// assert_eq!(parse_condition("0..6"), Ok(Condition::Range { lo: 0.0, hi: 6.0 }));
/// assert_eq!(parse_condition("-2"), Ok(Condition::Value { value: -2.0 }));
/// ```
pub fn parse_condition(text: &str) -> Result<Condition, ConditionError> {
    let t = text.trim();
    let num = |s: &str| {
        s.trim()
            .replace('−', "-")
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| ConditionError::Syntax(t.to_string()))
    };
    match t.split_once("..") {
        Some((a, b)) => {
            let (lo, hi) = (num(a)?, num(b)?);
            if lo > hi {
                return Err(ConditionError::Reversed(t.to_string()));
            }
            Ok(if lo == hi {
                Condition::Value { value: lo }
            } else {
                Condition::Range { lo, hi }
            })
        }
        None => Ok(Condition::Value { value: num(t)? }),
    }
}

/// The conditions a drop's plan knows; `None` keeps the data's distribution.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct DropConditions {
    /// Drop-zone elevation above sea level, m.
    pub elevation_m: Option<Condition>,
    /// Surface pressure at the drop zone, kPa (in place of the elevation).
    pub pressure_kpa: Option<Condition>,
    /// Ground temperature, K.
    pub temperature_k: Option<Condition>,
    /// Wind (the load's horizontal velocity), m/s.
    pub wind_mps: Option<Condition>,
    /// Terrain slope, degrees (uphill +).
    pub slope_deg: Option<Condition>,
    /// Swing (oscillation) angle, degrees.
    pub swing_deg: Option<Condition>,
}

/// Which condition, for messages and the card.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    Elevation,
    Pressure,
    Temperature,
    Wind,
    Slope,
    Swing,
}

impl Quantity {
    /// Every condition, in the order they are said.
    pub const ALL: [Quantity; 6] = [
        Quantity::Elevation,
        Quantity::Pressure,
        Quantity::Temperature,
        Quantity::Wind,
        Quantity::Slope,
        Quantity::Swing,
    ];

    /// "drop-zone elevation", "ground temperature", …
    pub fn name(self) -> &'static str {
        match self {
            Quantity::Elevation => "drop-zone elevation",
            Quantity::Pressure => "surface pressure",
            Quantity::Temperature => "ground temperature",
            Quantity::Wind => "wind",
            Quantity::Slope => "slope",
            Quantity::Swing => "swing",
        }
    }

    /// The unit a value is given in.
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::Elevation => "m",
            Quantity::Pressure => "kPa",
            Quantity::Temperature => "K",
            Quantity::Wind => "m/s",
            Quantity::Slope | Quantity::Swing => "°",
        }
    }

    /// The column of a mission's CSV and the key of the JSON: `elevation_m`, …
    pub fn key(self) -> &'static str {
        match self {
            Quantity::Elevation => "elevation_m",
            Quantity::Pressure => "pressure_kpa",
            Quantity::Temperature => "temperature_k",
            Quantity::Wind => "wind_mps",
            Quantity::Slope => "slope_deg",
            Quantity::Swing => "swing_deg",
        }
    }

    /// What the model takes (a condition outside it is refused, not planned).
    fn accepted(self) -> (f64, f64) {
        match self {
            // Af's range, 0.2–1.2, in metres (the atmosphere's formula).
            Quantity::Elevation => (-1500.0, 12_000.0),
            Quantity::Pressure => (50.0, 150.0),
            Quantity::Temperature => (150.0, 400.0),
            // A speed: never negative.
            Quantity::Wind => (0.0, 100.0),
            Quantity::Slope => (-45.0, 45.0),
            Quantity::Swing => (-60.0, 60.0),
        }
    }
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl DropConditions {
    /// The condition of `q`, where given.
    pub fn get(&self, q: Quantity) -> Option<Condition> {
        match q {
            Quantity::Elevation => self.elevation_m,
            Quantity::Pressure => self.pressure_kpa,
            Quantity::Temperature => self.temperature_k,
            Quantity::Wind => self.wind_mps,
            Quantity::Slope => self.slope_deg,
            Quantity::Swing => self.swing_deg,
        }
    }

    /// Sets the condition of `q`.
    pub fn set(&mut self, q: Quantity, c: Option<Condition>) {
        let slot = match q {
            Quantity::Elevation => &mut self.elevation_m,
            Quantity::Pressure => &mut self.pressure_kpa,
            Quantity::Temperature => &mut self.temperature_k,
            Quantity::Wind => &mut self.wind_mps,
            Quantity::Slope => &mut self.slope_deg,
            Quantity::Swing => &mut self.swing_deg,
        };
        *slot = c;
    }

    /// Every condition given is one the model can take, and the elevation and the
    /// surface pressure are not both given.
    ///
    /// # Errors
    /// The quantity and what is wrong with it.
    pub fn check(&self) -> Result<(), (Quantity, ConditionError)> {
        if self.elevation_m.is_some() && self.pressure_kpa.is_some() {
            return Err((Quantity::Pressure, ConditionError::Both));
        }
        for q in Quantity::ALL {
            let Some(c) = self.get(q) else { continue };
            let (lo, hi) = q.accepted();
            let out = |v: f64| !(lo..=hi).contains(&v);
            let value = match (out(c.lo()), out(c.hi())) {
                (true, true) if c.lo() != c.hi() => format!(
                    "{} and {} {} are both",
                    number(c.lo()),
                    number(c.hi()),
                    q.unit()
                ),
                (true, _) => format!("{} {} is", number(c.lo()), q.unit()),
                (false, true) => format!("{} {} is", number(c.hi()), q.unit()),
                (false, false) => continue,
            };
            return Err((
                q,
                ConditionError::Outside {
                    value,
                    accepted: format!("{}–{} {}", number(lo), number(hi), q.unit()),
                },
            ));
        }
        Ok(())
    }

    /// The temperatures a plan judges: the given value; for a range its ends and every
    /// temperature of the envelope inside it; without one, the envelope's.
    pub fn temperatures(&self, env: &Environment) -> Vec<f64> {
        match self.temperature_k {
            None => env.temperatures_k.clone(),
            Some(Condition::Value { value }) => vec![value],
            Some(Condition::Range { lo, hi }) => {
                let mut t = vec![lo];
                t.extend(
                    env.temperatures_k
                        .iter()
                        .copied()
                        .filter(|&k| lo < k && k < hi),
                );
                t.push(hi);
                t
            }
        }
    }

    /// The changes to the row's own scenario, in the form `simulate --set` takes, in
    /// an order every one of which applies (a uniform's ends moved so that its low end
    /// never passes its high end):
    ///
    /// - the load's measured weight: `M` uniform over [kg, kg] (with `mass_kg`);
    /// - elevation A: `Af` uniform over Af(A) (a range: Af of its ends);
    /// - surface pressure p: `P0` normal(p, 0) and `Af` 1 (the model sees the air only
    ///   through P0 · Af);
    /// - wind: `Vh` uniform over the value or the range;
    /// - slope and swing: a value is normal(value, 0); a range is what the envelope's
    ///   range is, normal about its centre with its ends at 3.5 σ.
    ///
    /// Temperature is no variable: see [`DropConditions::temperatures`].
    pub fn overrides(&self, s: &Scenario, mass_kg: Option<f64>) -> Vec<Override> {
        let mut b = Builder {
            out: Vec::new(),
            current: s.clone(),
        };
        if let Some(kg) = mass_kg {
            b.uniform(Var::Mass, kg, kg);
        }
        if let Some(c) = self.elevation_m {
            b.uniform(
                Var::AltitudeFactor,
                altitude_factor(c.hi()),
                altitude_factor(c.lo()),
            );
        }
        if let Some(c) = self.pressure_kpa {
            b.normal(Var::SeaLevelPressure, c);
            b.uniform(Var::AltitudeFactor, 1.0, 1.0);
        }
        if let Some(c) = self.wind_mps {
            b.uniform(Var::HorizontalVelocity, c.lo(), c.hi());
        }
        if let Some(c) = self.slope_deg {
            b.normal(Var::Slope, c);
        }
        if let Some(c) = self.swing_deg {
            b.normal(Var::Swing, c);
        }
        b.out
    }

    /// Each condition given that the chart's envelope does not cover, in words, with
    /// `verdict` the chart's word for the row ("PASS"): "drop-zone elevation 2,000 m is
    /// above the chart's 1,525 m: the chart's PASS does not cover this drop; the plan's
    /// figure does". `p0_kpa` is the data's mean sea-level pressure (a surface pressure
    /// is compared with the envelope's elevations through it).
    pub fn outside(&self, env: &Environment, p0_kpa: f64, verdict: &str) -> Vec<Outside> {
        let temps = &env.temperatures_k;
        let t_range = [
            temps.first().copied().unwrap_or(f64::NAN),
            temps.last().copied().unwrap_or(f64::NAN),
        ];
        let [a0, a1] = env.altitude_m;
        let p_range = [
            p0_kpa * altitude_factor(a1.max(a0)),
            p0_kpa * altitude_factor(a0.min(a1)),
        ];
        let mut out = Vec::new();
        for q in Quantity::ALL {
            let Some(c) = self.get(q) else { continue };
            let [lo, hi] = match q {
                Quantity::Elevation => [a0.min(a1), a0.max(a1)],
                Quantity::Pressure => p_range,
                Quantity::Temperature => t_range,
                Quantity::Wind => env.wind_mps,
                Quantity::Slope => env.slope_deg,
                Quantity::Swing => env.swing_deg,
            };
            let unit = q.unit();
            let sep = if unit == "°" { "" } else { " " };
            let say = |v: f64| {
                let digits = if q == Quantity::Pressure { 1 } else { 3 };
                format!("{}{sep}{unit}", wording::quantity(v, digits))
            };
            let tail = if verdict == "PASS" {
                "the chart's PASS does not cover this drop; the plan's figure does".to_string()
            } else {
                format!("the chart's {verdict} was not judged in such conditions; the plan's figure was")
            };
            if c.hi() > hi && c.lo() < lo {
                out.push(Outside {
                    quantity: q,
                    words: format!(
                        "{} {} is below the chart's {} and {} above its {}: {tail}",
                        q.name(),
                        say(c.lo()),
                        say(lo),
                        say(c.hi()),
                        say(hi)
                    ),
                });
            } else if c.hi() > hi {
                out.push(Outside {
                    quantity: q,
                    words: format!(
                        "{} {} is above the chart's {}: {tail}",
                        q.name(),
                        say(c.hi()),
                        say(hi)
                    ),
                });
            } else if c.lo() < lo {
                out.push(Outside {
                    quantity: q,
                    words: format!(
                        "{} {} is below the chart's {}: {tail}",
                        q.name(),
                        say(c.lo()),
                        say(lo)
                    ),
                });
            }
        }
        out
    }
}

/// The overrides so far, and the scenario they give (to order a uniform's ends).
struct Builder {
    out: Vec<Override>,
    current: Scenario,
}

impl Builder {
    fn push(&mut self, var: Var, field: Field, value: f64) {
        let o = Override { var, field, value };
        // One that does not apply is reported when the plan applies the list.
        let _ = self.current.apply(&o);
        self.out.push(o);
    }

    /// `var` uniform over [lo, hi]: the ends moved in the order that keeps them in order.
    fn uniform(&mut self, var: Var, lo: f64, hi: f64) {
        let max_now = match self.current.dist(var) {
            Dist::Uniform { max, .. } => max,
            Dist::Normal { mean, .. } => mean,
        };
        if lo > max_now {
            self.push(var, Field::Max, hi);
            self.push(var, Field::Min, lo);
        } else {
            self.push(var, Field::Min, lo);
            self.push(var, Field::Max, hi);
        }
    }

    /// `var` normal: a value with σ 0, a range about its centre with its ends at 3.5 σ
    /// (the envelope's rule).
    fn normal(&mut self, var: Var, c: Condition) {
        let (mean, sd) = (0.5 * (c.lo() + c.hi()), (c.hi() - c.lo()) / 7.0);
        // A narrower spread first, so that the mean moves with the spread it keeps.
        if sd <= self.current.dist(var).sd() {
            self.push(var, Field::Sd, sd);
            self.push(var, Field::Mean, mean);
        } else {
            self.push(var, Field::Mean, mean);
            self.push(var, Field::Sd, sd);
        }
    }
}

/// A condition the chart's envelope does not cover, and the sentence that says so.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outside {
    pub quantity: Quantity,
    pub words: String,
}

/// A distribution as a plan says it: "uniform 0–10", "normal, mean 0, σ 1.43", "10".
pub fn dist_words(d: Dist, unit: &str) -> String {
    let sep = if unit == "°" || unit.is_empty() {
        ""
    } else {
        " "
    };
    let q = |v: f64| wording::quantity(v, 4);
    match d {
        Dist::Normal { mean, sd } if sd > 0.0 && sd.is_finite() => {
            format!(
                "normal, mean {}{sep}{unit}, σ {}{sep}{unit}",
                q(mean),
                wording::quantity(sd, sigma_decimals(sd))
            )
        }
        Dist::Uniform { min, max } if min == max => format!("{}{sep}{unit}", q(min)),
        Dist::Uniform { min, max } => format!("uniform {} to {}{sep}{unit}", q(min), q(max)),
        Dist::Normal { mean, sd: 0.0 } => format!("{}{sep}{unit}", q(mean)),
        Dist::Normal { mean, sd } => {
            format!(
                "normal, mean {}{sep}{unit}, σ {}{sep}{unit}",
                q(mean),
                q(sd)
            )
        }
    }
}

/// The decimals that give a spread `sd` three significant figures (σ 1.43°, σ 0.67
/// kPa): a σ the data give from a range's ends at 3.5 σ has no more to tell.
fn sigma_decimals(sd: f64) -> usize {
    let magnitude = sd.abs().log10().floor();
    (2.0 - magnitude).clamp(0.0, 6.0) as usize
}

/// An override `K=V` as a person reads it: V to a millionth, without a float's
/// artefacts ("M.min=2993.709642", "Af.min=0.865689"); other text as it is.
pub fn override_words(o: &str) -> String {
    match o.split_once('=') {
        Some((k, v)) => match v.parse::<f64>() {
            Ok(x) if x.is_finite() => format!("{k}={}", (x * 1e6).round() / 1e6),
            _ => o.to_string(),
        },
        None => o.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::Dataset;

    #[test]
    fn a_condition_reads_with_a_real_minus_sign() {
        let r = Condition::Range { lo: -3.0, hi: 2.0 };
        assert_eq!(r.words("°"), "\u{2212}3 to 2°");
        assert_eq!(Condition::Value { value: -0.5 }.words("°"), "\u{2212}0.5°");
        assert_eq!(Condition::Value { value: 1525.0 }.words("m"), "1,525 m");
    }

    #[test]
    fn numbers_a_person_reads_carry_no_float_artefacts() {
        assert_eq!(
            override_words("M.min=2993.7096420000003"),
            "M.min=2993.709642"
        );
        assert_eq!(
            override_words("Af.max=0.865689389860323"),
            "Af.max=0.865689"
        );
        assert_eq!(override_words("Vh.min=0"), "Vh.min=0");
        let d = |sd| dist_words(Dist::Normal { mean: 0.0, sd }, "°");
        assert_eq!(d(5.0 / 3.5), "normal, mean 0°, σ 1.43°");
        assert_eq!(d(10.0 / 3.5), "normal, mean 0°, σ 2.86°");
        assert_eq!(
            dist_words(
                Dist::Normal {
                    mean: 101.325,
                    sd: 0.67
                },
                "kPa"
            ),
            "normal, mean 101.325 kPa, σ 0.67 kPa"
        );
    }

    #[test]
    fn conditions_read_as_written() {
        assert_eq!(
            parse_condition(" -2 .. 3 "),
            Ok(Condition::Range { lo: -2.0, hi: 3.0 })
        );
        assert_eq!(parse_condition("5..5"), Ok(Condition::Value { value: 5.0 }));
        assert!(matches!(
            parse_condition("6..0"),
            Err(ConditionError::Reversed(_))
        ));
        for bad in ["", "abc", "1..", "..2", "1..2..3", "inf", "NaN"] {
            assert!(
                matches!(parse_condition(bad), Err(ConditionError::Syntax(_))),
                "{bad}"
            );
        }
    }

    #[test]
    fn a_range_judges_its_ends_and_the_envelope_inside_it() {
        let data = Dataset::embedded().unwrap();
        let env = &data.catalogue.system().environment;
        let mut c = DropConditions::default();
        assert_eq!(c.temperatures(env), env.temperatures_k);
        c.temperature_k = Some(Condition::Range {
            lo: 255.0,
            hi: 290.0,
        });
        assert_eq!(c.temperatures(env), vec![255.0, 260.0, 288.0, 290.0]);
        c.temperature_k = Some(Condition::Value { value: 300.0 });
        assert_eq!(c.temperatures(env), vec![300.0]);
    }

    #[test]
    fn the_envelopes_own_ranges_change_nothing() {
        // Conditions equal to the envelope give the row's own distributions back.
        let data = Dataset::embedded().unwrap();
        let env = data.catalogue.system().environment.clone();
        let mut s = data.scenario.clone();
        crate::verdict::validate::apply_environment(&mut s, &env);
        let r = |[lo, hi]: [f64; 2]| Some(Condition::Range { lo, hi });
        let c = DropConditions {
            elevation_m: r(env.altitude_m),
            wind_mps: r(env.wind_mps),
            slope_deg: r(env.slope_deg),
            swing_deg: r(env.swing_deg),
            ..DropConditions::default()
        };
        let mut changed = s.clone();
        changed.apply_all(&c.overrides(&s, None)).expect("applies");
        for v in Var::ALL {
            let (a, b) = (s.dist(v), changed.dist(v));
            assert!(
                (a.mean() - b.mean()).abs() < 1e-12 && (a.sd() - b.sd()).abs() < 1e-12,
                "{v:?}: {a:?} became {b:?}"
            );
        }
        assert!(c.outside(&env, 101.33, "PASS").is_empty());
    }

    #[test]
    fn every_override_list_applies_in_its_order() {
        let data = Dataset::embedded().unwrap();
        let env = data.catalogue.system().environment.clone();
        let mut s = data.scenario.clone();
        crate::verdict::validate::apply_environment(&mut s, &env);
        for elevation in ["-300", "0", "2000", "1600..2000", "-200..100"] {
            let c = DropConditions {
                elevation_m: parse_condition(elevation).ok(),
                wind_mps: parse_condition("12..14").ok(),
                ..DropConditions::default()
            };
            let mut t = s.clone();
            t.apply_all(&c.overrides(&s, None))
                .unwrap_or_else(|e| panic!("{elevation}: {e:?}"));
            let af = t.dist(Var::AltitudeFactor);
            let want = altitude_factor(c.elevation_m.unwrap().hi());
            assert!((af.mean() - af.sd() * 3f64.sqrt() - want).abs() < 1e-9);
        }
        let c = DropConditions {
            pressure_kpa: parse_condition("80").ok(),
            ..DropConditions::default()
        };
        let mut t = s.clone();
        t.apply_all(&c.overrides(&s, None)).expect("applies");
        assert_eq!(
            t.dist(Var::SeaLevelPressure),
            Dist::Normal {
                mean: 80.0,
                sd: 0.0
            }
        );
        assert_eq!(
            t.dist(Var::AltitudeFactor),
            Dist::Uniform { min: 1.0, max: 1.0 }
        );
    }

    #[test]
    fn a_range_past_both_ends_names_both() {
        let env = Dataset::embedded()
            .expect("embedded")
            .catalogue
            .system()
            .environment
            .clone();
        // A slope range wider than the envelope's either way: possible, and outside at
        // both ends.
        let c = DropConditions {
            slope_deg: parse_condition("-20..20").ok(),
            ..DropConditions::default()
        };
        assert_eq!(c.check(), Ok(()));
        let out = c.outside(&env, 101.33, "PASS");
        assert_eq!(out.len(), 1);
        let w = &out[0].words;
        assert!(w.contains("-20") || w.contains("\u{2212}20"), "{w}");
        assert!(
            w.contains("below") && w.contains("above") && w.contains("20"),
            "{w}"
        );
        // A negative wind speed is no condition at all: refused, naming it.
        let c = DropConditions {
            wind_mps: parse_condition("-150..150").ok(),
            ..DropConditions::default()
        };
        let e = c
            .check()
            .err()
            .map(|(_, e)| e.to_string())
            .unwrap_or_default();
        assert!(e.contains("150"), "{e}");
    }

    #[test]
    fn conditions_outside_the_envelope_are_named() {
        let data = Dataset::embedded().unwrap();
        let env = data.catalogue.system().environment.clone();
        let c = DropConditions {
            elevation_m: parse_condition("2000").ok(),
            temperature_k: parse_condition("300..320").ok(),
            wind_mps: parse_condition("0..6").ok(),
            ..DropConditions::default()
        };
        let out = c.outside(&env, 101.33, "PASS");
        let words: Vec<&str> = out.iter().map(|o| o.words.as_str()).collect();
        assert_eq!(
            words,
            [
                "drop-zone elevation 2,000 m is above the chart's 1,525 m: the chart's PASS does not cover this drop; the plan's figure does",
                "ground temperature 320 K is above the chart's 311 K: the chart's PASS does not cover this drop; the plan's figure does",
            ]
        );
    }
}
