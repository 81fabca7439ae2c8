//! `variables.json`: the distributions of the 14 independent variables of the report's
//! standard case and the propellant temperature model. The 15th variable, the weighing
//! error ε, is no key of the file: the aggregate mode weighs exactly (ε normal(0, 0);
//! `--set eps.sd=…` still changes it for one run), and a chart row takes its σ from
//! `environment.weighing_sd_rel` of `system.json`.
//!
//! Ten variables are given whole (normal by `mean` and `sd`/`sd_rel`, or uniform by
//! `min` and `max`). The four design settings — probe length L, delay td and the burn
//! times tpn and tsn — have their value elsewhere: `probe_length_m` and `delay_s` in
//! `system.json`, `burn_time_s` in the motor catalogues. Here they take only their
//! spread ([`Spread`]); a `mean` (or `min`/`max`) for one of them is refused, naming
//! where the value lives, so a setting can never have two values that disagree.
//! [`Variables::scenario`] puts the values and the spreads together.

use serde::Deserialize;

use super::checked::NonNegative;
use super::json;
use super::DataError;
use crate::model::descent::TemperatureModel;
use crate::montecarlo::sampling::{Dist, Scenario, Var, N_VARS};

/// The report's variables, compiled in.
pub const EMBEDDED_VARIABLES: &str = include_str!("../../data/variables.json");

/// The spread of a design setting about its value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spread {
    /// σ in the variable's unit.
    Sd(f64),
    /// σ as a fraction of the value (the report's 0.018·tpn).
    Relative(f64),
}

impl Spread {
    /// The normal distribution of this spread about `mean`.
    pub fn about(self, mean: f64) -> Dist {
        let sd = match self {
            Spread::Sd(sd) => sd,
            Spread::Relative(rel) => rel * mean.abs(),
        };
        Dist::Normal { mean, sd }
    }
}

/// The values of the four design settings, from their one source each.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesignSettings {
    /// L, m: `probe_length_m` of `system.json`.
    pub probe_length_m: f64,
    /// td, s: `delay_s` of `system.json`.
    pub delay_s: f64,
    /// tpn at 288 K, s: the primary motors' burn time ([`super::Pack::aggregate_burn_time_s`]).
    pub primary_burn_time_s: f64,
    /// tsn at 288 K, s: the sustainer motors' burn time.
    pub sustainer_burn_time_s: f64,
}

impl DesignSettings {
    /// The value of `setting`.
    pub fn value(&self, setting: Setting) -> f64 {
        match setting {
            Setting::ProbeLength => self.probe_length_m,
            Setting::Delay => self.delay_s,
            Setting::PrimaryBurnTime => self.primary_burn_time_s,
            Setting::SustainerBurnTime => self.sustainer_burn_time_s,
        }
    }
}

/// The four design settings among the variables.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Setting {
    /// L.
    ProbeLength,
    /// td.
    Delay,
    /// tpn.
    PrimaryBurnTime,
    /// tsn.
    SustainerBurnTime,
}

impl Setting {
    /// The design setting variable `v` is, if it is one.
    pub fn of(v: Var) -> Option<Setting> {
        match v {
            Var::ProbeLength => Some(Setting::ProbeLength),
            Var::Delay => Some(Setting::Delay),
            Var::PrimaryBurnTime => Some(Setting::PrimaryBurnTime),
            Var::SustainerBurnTime => Some(Setting::SustainerBurnTime),
            _ => None,
        }
    }

    /// Where its value lives, in words.
    pub fn source(self) -> &'static str {
        match self {
            Setting::ProbeLength => "the probe length is `probe_length_m` in system.json",
            Setting::Delay => "the delay is `delay_s` in system.json",
            Setting::PrimaryBurnTime => {
                "the primary burn time is `burn_time_s` in primary-motors.csv"
            }
            Setting::SustainerBurnTime => {
                "the sustainer burn time is `burn_time_s` in sustainer-motors.csv"
            }
        }
    }
}

/// One variable as `variables.json` gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Given {
    Whole(Dist),
    Spread(Setting, Spread),
}

/// The contents of a checked `variables.json`.
#[derive(Debug, Clone, PartialEq)]
pub struct Variables {
    given: [Given; N_VARS],
    /// Where each design setting's spread is written: the file, its line and field.
    spread_at: [Option<(String, usize, String)>; N_VARS],
    /// Propellant temperature sensitivities.
    pub temperature_model: TemperatureModel,
}

impl Variables {
    /// Reads `variables.json` text; `file` names it in errors.
    ///
    /// # Errors
    /// `FILE:LINE: FIELD: what is wrong` for malformed JSON, an unknown or missing
    /// variable, an invalid distribution, or a design setting's value given here.
    pub fn from_json(text: &str, file: &str) -> Result<Variables, DataError> {
        let raw: RawVariables = json::parse(text).map_err(|f| DataError::from_json(file, f))?;
        let mut given = [Given::Whole(Dist::Normal { mean: 0.0, sd: 0.0 }); N_VARS];
        let mut spread_at: [Option<(String, usize, String)>; N_VARS] = Default::default();
        for v in Var::ALL {
            let Some(raw_dist) = raw.variables.get(v) else {
                // Not a key of the file: the aggregate mode's exact scale.
                given[v.index()] = Given::Whole(EXACT_SCALE);
                continue;
            };
            let path = format!("variables.{}", v.key());
            let err = |field: &str, message: String| {
                let field = if field.is_empty() {
                    path.clone()
                } else {
                    format!("{path}.{field}")
                };
                DataError::invalid(file, json::line_of(text, &field), &field, message)
            };
            let g = raw_dist.resolve(v, &err)?;
            if let Given::Whole(d) = g {
                d.check_in(v.key(), &v.range()).map_err(|m| {
                    err(raw_dist.blamed(&d, &v.range()), unkeyed(&m.to_string(), v))
                })?;
            }
            if let Given::Spread(..) = g {
                let field = format!("{path}.{}", raw_dist.spread_key());
                spread_at[v.index()] = Some((file.to_string(), json::line_of(text, &field), field));
            }
            given[v.index()] = g;
        }
        raw.temperature_model.check().map_err(|m| {
            let m = m.to_string();
            let (field, message) = m.split_once(": ").unwrap_or(("temperature_model", &m));
            DataError::invalid(file, json::line_of(text, field), field, message)
        })?;
        Ok(Variables {
            given,
            spread_at,
            temperature_model: raw.temperature_model,
        })
    }

    /// The report's variables, from the embedded file.
    ///
    /// # Errors
    /// Only if the embedded file were broken (a test guards against it).
    pub fn embedded() -> Result<Variables, DataError> {
        Variables::from_json(EMBEDDED_VARIABLES, super::VARIABLES_FILE)
    }

    /// The spread of design setting `v`, or `None` for a variable given whole.
    pub fn spread(&self, v: Var) -> Option<Spread> {
        match self.given[v.index()] {
            Given::Spread(_, s) => Some(s),
            Given::Whole(_) => None,
        }
    }

    /// The scenario: the variables given whole, and each design setting's spread about
    /// its value in `settings`.
    pub fn scenario(&self, settings: &DesignSettings) -> Scenario {
        let dists = self.given.map(|g| match g {
            Given::Whole(d) => d,
            Given::Spread(setting, s) => s.about(settings.value(setting)),
        });
        Scenario::new(dists, self.temperature_model)
    }

    /// [`Variables::scenario`], each design setting's spread about its value checked
    /// against the variable's physical range.
    ///
    /// # Errors
    /// `FILE:LINE: variables.KEY.sd: …` for a spread that leaves the range.
    pub fn checked_scenario(&self, settings: &DesignSettings) -> Result<Scenario, DataError> {
        let s = self.scenario(settings);
        for v in Var::ALL {
            if let Some((file, line, field)) = &self.spread_at[v.index()] {
                s.dist(v).check_in(v.key(), &v.range()).map_err(|m| {
                    DataError::invalid(file, *line, field, unkeyed(&m.to_string(), v))
                })?;
            }
        }
        Ok(s)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawVariables {
    #[serde(default, rename = "description")]
    _description: Option<String>,
    temperature_model: TemperatureModel,
    variables: RawSet,
}

/// The weighing error of the aggregate mode: none.
const EXACT_SCALE: Dist = Dist::Normal { mean: 0.0, sd: 0.0 };

/// The 14 variables by their keys ([`Var::key`]): serde refuses an unknown or missing one.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSet {
    mass_kg: RawDist,
    sea_level_pressure_kpa: RawDist,
    drag_area_m2: RawDist,
    altitude_factor: RawDist,
    horizontal_velocity_mps: RawDist,
    slope_deg: RawDist,
    swing_deg: RawDist,
    probe_length_m: RawDist,
    sensor_delay_s: RawDist,
    primary_burn_time_s: RawDist,
    primary_tmr_g: RawDist,
    sustainer_tmr_g: RawDist,
    sustainer_burn_time_s: RawDist,
    delay_s: RawDist,
}

impl RawSet {
    /// The entry of `v`; `None` for the weighing error, which has none.
    fn get(&self, v: Var) -> Option<&RawDist> {
        Some(match v {
            Var::Mass => &self.mass_kg,
            Var::SeaLevelPressure => &self.sea_level_pressure_kpa,
            Var::DragArea => &self.drag_area_m2,
            Var::AltitudeFactor => &self.altitude_factor,
            Var::HorizontalVelocity => &self.horizontal_velocity_mps,
            Var::Slope => &self.slope_deg,
            Var::Swing => &self.swing_deg,
            Var::ProbeLength => &self.probe_length_m,
            Var::SensorDelay => &self.sensor_delay_s,
            Var::PrimaryBurnTime => &self.primary_burn_time_s,
            Var::PrimaryThrust => &self.primary_tmr_g,
            Var::SustainerThrust => &self.sustainer_tmr_g,
            Var::SustainerBurnTime => &self.sustainer_burn_time_s,
            Var::Delay => &self.delay_s,
            Var::WeighingError => return None,
        })
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
enum Shape {
    Normal,
    Uniform,
}

/// A distribution as written: which keys are given is checked in [`RawDist::resolve`].
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDist {
    dist: Shape,
    mean: Option<f64>,
    sd: Option<NonNegative>,
    /// σ as a fraction of the mean (the report's 0.018·tpn).
    sd_rel: Option<NonNegative>,
    min: Option<f64>,
    max: Option<f64>,
    #[serde(default, rename = "note")]
    _note: Option<String>,
}

/// A check's message without the `KEY: ` it starts with (the field names the key).
pub(crate) fn unkeyed(message: &str, v: Var) -> String {
    let prefix = format!("{}: ", v.key());
    message.strip_prefix(&prefix).unwrap_or(message).to_string()
}

impl RawDist {
    /// The key to blame when `d`, read from this entry, leaves `range`: the mean of a
    /// normal outside it, else its spread; the end of a uniform outside it.
    fn blamed(&self, d: &Dist, range: &crate::montecarlo::sampling::Range) -> &'static str {
        match *d {
            Dist::Normal { mean, .. } if !range.contains(mean) => "mean",
            Dist::Normal { .. } if self.sd_rel.is_some() => "sd_rel",
            Dist::Normal { .. } => "sd",
            Dist::Uniform { min, .. } if !range.contains(min) => "min",
            Dist::Uniform { .. } => "max",
        }
    }

    /// The key of the spread given (`sd` or `sd_rel`).
    pub(crate) fn spread_key(&self) -> &'static str {
        if self.sd_rel.is_some() {
            "sd_rel"
        } else {
            "sd"
        }
    }

    /// The checked distribution of `v`; `err(key, message)` refuses key `key` of the
    /// variable (`""`: the variable as a whole).
    fn resolve(
        &self,
        v: Var,
        err: &impl Fn(&str, String) -> DataError,
    ) -> Result<Given, DataError> {
        let spread = match (self.sd, self.sd_rel) {
            (Some(sd), None) => Some(Spread::Sd(sd.0)),
            (None, Some(rel)) => Some(Spread::Relative(rel.0)),
            (Some(_), Some(_)) => {
                return Err(err("sd_rel", "give `sd` or `sd_rel`, not both".into()))
            }
            (None, None) => None,
        };
        if let Some(setting) = Setting::of(v) {
            let source = setting.source();
            for (key, given) in [
                ("mean", self.mean.is_some()),
                ("min", self.min.is_some()),
                ("max", self.max.is_some()),
            ] {
                if given {
                    return Err(err(
                        key,
                        format!("{source}, its one source; give only the spread here (`sd` or `sd_rel`)"),
                    ));
                }
            }
            if self.dist != Shape::Normal {
                return Err(err(
                    "dist",
                    format!("must be \"normal\": {source}, and only a normal spread (`sd` or `sd_rel`) about it is given here"),
                ));
            }
            return spread
                .map(|s| Given::Spread(setting, s))
                .ok_or_else(|| err("", "needs `sd` or `sd_rel`".into()));
        }
        match self.dist {
            Shape::Normal => {
                if self.min.is_some() || self.max.is_some() {
                    let key = if self.min.is_some() { "min" } else { "max" };
                    return Err(err(key, "belongs to a uniform distribution".into()));
                }
                let mean = self
                    .mean
                    .ok_or_else(|| err("", "a normal distribution needs `mean`".into()))?;
                let spread = spread.ok_or_else(|| {
                    err("", "a normal distribution needs `sd` or `sd_rel`".into())
                })?;
                Ok(Given::Whole(spread.about(mean)))
            }
            Shape::Uniform => {
                for (key, given) in [
                    ("mean", self.mean.is_some()),
                    ("sd", self.sd.is_some()),
                    ("sd_rel", self.sd_rel.is_some()),
                ] {
                    if given {
                        return Err(err(
                            key,
                            "a uniform distribution takes `min` and `max` only".into(),
                        ));
                    }
                }
                let (Some(min), Some(max)) = (self.min, self.max) else {
                    return Err(err(
                        "",
                        "a uniform distribution needs `min` and `max`".into(),
                    ));
                };
                if min > max {
                    return Err(err("min", format!("{min} is above max {max}")));
                }
                Ok(Given::Whole(Dist::Uniform { min, max }))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const REPORT: DesignSettings = DesignSettings {
        probe_length_m: 3.42,
        delay_s: 0.15,
        primary_burn_time_s: 0.26,
        sustainer_burn_time_s: 1.1,
    };

    fn error(text: &str) -> String {
        match Variables::from_json(text, "variables.json") {
            Ok(_) => "loaded".into(),
            Err(e) => e.to_string(),
        }
    }

    fn line_of(text: &str, needle: &str) -> usize {
        let at = text.find(needle).expect("needle in text");
        text[..at].matches('\n').count() + 1
    }

    #[test]
    fn embedded_variables_hold_the_report_defaults_and_spreads() {
        let vars = Variables::embedded().expect("embedded variables.json");
        assert_eq!(vars.spread(Var::ProbeLength), Some(Spread::Sd(0.029)));
        assert_eq!(vars.spread(Var::Delay), Some(Spread::Sd(0.008)));
        assert_eq!(
            vars.spread(Var::PrimaryBurnTime),
            Some(Spread::Relative(0.018))
        );
        assert_eq!(
            vars.spread(Var::SustainerBurnTime),
            Some(Spread::Relative(0.018))
        );
        assert_eq!(vars.spread(Var::Mass), None);
        let s = vars.scenario(&REPORT);
        assert_eq!(
            s.dist(Var::Mass),
            Dist::Uniform {
                min: 2650.0,
                max: 3300.0
            }
        );
        // Report Table 5: σ of M over 2650–3300 kg is 187.6 kg.
        assert!((s.dist(Var::Mass).sd() - 187.6).abs() < 0.05);
        assert_eq!(
            s.dist(Var::PrimaryThrust),
            Dist::Normal {
                mean: 7.0,
                sd: 0.29
            }
        );
        assert_eq!(s.temperature_model, TemperatureModel::default());
    }

    #[test]
    fn design_settings_take_their_value_from_their_source_and_their_spread_from_here() {
        let vars = Variables::embedded().expect("embedded");
        let s = vars.scenario(&DesignSettings {
            probe_length_m: 3.6,
            sustainer_burn_time_s: 1.3,
            ..REPORT
        });
        assert_eq!(
            s.dist(Var::ProbeLength),
            Dist::Normal {
                mean: 3.6,
                sd: 0.029
            }
        );
        // σ of tsn is 0.018·tsn about the catalogue's 1.3 s.
        assert_eq!(
            s.dist(Var::SustainerBurnTime),
            Dist::Normal {
                mean: 1.3,
                sd: 0.018 * 1.3
            }
        );
        assert_eq!(s.dist(Var::Delay).mean(), 0.15);
        assert_eq!(s.dist(Var::PrimaryBurnTime).mean(), 0.26);
    }

    #[test]
    fn a_design_settings_mean_here_is_refused_naming_where_it_lives() {
        let good = EMBEDDED_VARIABLES;
        for (key, source) in [
            ("probe_length_m", "`probe_length_m` in system.json"),
            ("delay_s", "`delay_s` in system.json"),
            ("primary_burn_time_s", "`burn_time_s` in primary-motors.csv"),
            (
                "sustainer_burn_time_s",
                "`burn_time_s` in sustainer-motors.csv",
            ),
        ] {
            let from = format!("\"{key}\":");
            let at = good.find(&from).expect("key");
            let text = format!(
                "{}{from} {{ \"mean\": 1.0,{}",
                &good[..at],
                &good[at + from.len()..].replacen('{', "", 1)
            );
            let line = line_of(&text, &from);
            let e = error(&text);
            assert!(
                e.starts_with(&format!("variables.json:{line}: variables.{key}.mean: ")),
                "{e}"
            );
            assert!(e.contains(source) && e.contains("one source"), "{e}");
        }
        let uniform = good.replacen(
            "\"dist\": \"normal\", \"sd\": 0.008",
            "\"dist\": \"uniform\", \"min\": 0.1, \"max\": 0.2",
            1,
        );
        assert_ne!(uniform, good);
        let e = error(&uniform);
        assert!(e.contains("variables.delay_s.min: the delay is"), "{e}");
        let none = good.replacen(
            "\"dist\": \"normal\", \"sd\": 0.029,",
            "\"dist\": \"normal\",",
            1,
        );
        assert_ne!(none, good);
        let e = error(&none);
        assert!(
            e.contains("variables.probe_length_m: needs `sd` or `sd_rel`"),
            "{e}"
        );
    }

    #[test]
    fn a_description_or_note_that_is_not_text_is_refused() {
        let good = EMBEDDED_VARIABLES;
        let at = good.find("\"description\": \"").expect("a description");
        let end = good[at + 16..].find('"').expect("its end") + at + 17;
        let bad = format!("{}\"description\": 3{}", &good[..at], &good[end..]);
        let e = error(&bad);
        assert!(e.contains("description") && e.contains("string"), "{e}");
        let bad = good.replacen("\"note\": \"drop zone 0-1525 m\"", "\"note\": [1]", 1);
        let e = error(&bad);
        assert!(e.contains("note") && e.contains("string"), "{e}");
    }

    #[test]
    fn bad_variable_files_name_file_line_and_key() {
        let good = EMBEDDED_VARIABLES;
        let bad = good.replacen("\"sd\": 0.029", "\"sd\": -0.029", 1);
        assert_eq!(
            error(&bad),
            format!(
                "variables.json:{}: variables.probe_length_m.sd: -0.029 must be at least 0",
                line_of(&bad, "-0.029")
            )
        );
        let bad = good.replacen("\"delay_s\"", "\"delay_ms\"", 1);
        let e = error(&bad);
        assert!(
            e.starts_with(&format!(
                "variables.json:{}: variables.delay_ms: unknown field `delay_ms`",
                line_of(&bad, "delay_ms")
            )),
            "{e}"
        );
        let bad = good.replacen("\"min\": 2650, ", "", 1);
        let e = error(&bad);
        assert!(
            e.starts_with(&format!(
                "variables.json:{}: variables.mass_kg: a uniform distribution needs `min` and `max`",
                line_of(&bad, "\"mass_kg\"")
            )),
            "{e}"
        );
        let bad = good.replacen(
            "\"dist\": \"normal\", \"mean\": 101.33",
            "\"dist\": \"gamma\", \"mean\": 101.33",
            1,
        );
        let e = error(&bad);
        assert!(
            e.contains("variables.sea_level_pressure_kpa.dist: unknown variant `gamma`"),
            "{e}"
        );
        let bad = good.replacen(
            "\"mean\": 186.7, \"sd\": 7.8",
            "\"mean\": 186.7, \"sd\": 7.8, \"sd_rel\": 0.04",
            1,
        );
        assert!(
            error(&bad).contains("variables.drag_area_m2.sd_rel: give `sd` or `sd_rel`, not both")
        );
        assert!(error("{").starts_with("variables.json:1: json: "));
        // Every variable's key is the one `Var::key` documents; the weighing error has
        // none (the aggregate mode weighs exactly), and naming it is refused.
        let extra = good.replacen(
            "\"delay_s\":",
            "\"weighing_error\": { \"dist\": \"normal\", \"mean\": 0, \"sd\": 0.01 },\n    \"delay_s\":",
            1,
        );
        assert!(
            error(&extra).contains("unknown field `weighing_error`"),
            "{}",
            error(&extra)
        );
        for v in Var::ALL.into_iter().filter(|&v| v != Var::WeighingError) {
            let key = format!("\"{}\":", v.key());
            let renamed = good.replacen(&key, "\"renamed\":", 1);
            assert!(
                error(&renamed).contains("unknown field `renamed`"),
                "{}",
                v.key()
            );
        }
    }
}
