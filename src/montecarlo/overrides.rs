//! Changes to one variable's distribution, typed: `M.sd_scale=1.5` is an [`Override`]
//! `{ var: Mass, field: SdScale, value: 1.5 }`, and `M.sd_scale=1:1.5:6` a
//! [`SweepSpec`] of six such values. Both parse with [`FromStr`] (the command line uses
//! them as value parsers); applying one to a [`Scenario`] checks the field against the
//! variable's shape and the result against the distribution's rules. Errors are typed
//! and name no flag: the command line adds the flag when it reports.

use std::fmt;
use std::str::FromStr;

use crate::montecarlo::sampling::{Dist, Range, Scenario, Var};

/// The parameter of a distribution an override changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// The mean (a uniform variable is shifted, keeping its width).
    Mean,
    /// σ of a normal variable.
    Sd,
    /// σ multiplied by the value (a uniform's half-width about its centre).
    SdScale,
    /// Lower end of a uniform variable.
    Min,
    /// Upper end of a uniform variable.
    Max,
}

impl Field {
    /// Every field, in the order the help text lists them.
    pub const ALL: [Field; 5] = [
        Field::Mean,
        Field::Sd,
        Field::SdScale,
        Field::Min,
        Field::Max,
    ];

    /// The field's name as written: `mean`, `sd`, `sd_scale`, `min`, `max`.
    pub fn name(self) -> &'static str {
        match self {
            Field::Mean => "mean",
            Field::Sd => "sd",
            Field::SdScale => "sd_scale",
            Field::Min => "min",
            Field::Max => "max",
        }
    }

    fn parse(s: &str) -> Option<Field> {
        Field::ALL.into_iter().find(|f| f.name() == s.trim())
    }
}

impl fmt::Display for Field {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Why an override cannot be read or applied.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OverrideError {
    /// Not of the form `VAR.FIELD=VALUE`.
    #[error("expected {expected}, e.g. {example}")]
    Syntax {
        expected: &'static str,
        example: &'static str,
    },
    /// No variable has this key or symbol.
    #[error("unknown variable `{0}` (one of {names})", names = symbols())]
    UnknownVariable(String),
    /// No such field.
    #[error("unknown field `{0}` (one of mean, sd, sd_scale, min, max)")]
    UnknownField(String),
    /// A value that is not a finite number.
    #[error("`{0}` is not a number")]
    NotANumber(String),
    /// A sweep's step count out of range.
    #[error("STEPS is a whole number from 2 to 50 (got `{0}`)")]
    Steps(String),
    /// The field does not exist for the variable's distribution.
    #[error("`{field}`: {var} is {shape} and takes {accepted}")]
    FieldNotForShape {
        field: Field,
        var: &'static str,
        shape: &'static str,
        accepted: &'static str,
    },
    /// A negative `sd_scale`.
    #[error("sd_scale {0} is negative: a spread is scaled by a factor of 0 or more")]
    NegativeScale(f64),
    /// The distribution the override would give is invalid.
    #[error("{0}")]
    Invalid(#[from] crate::montecarlo::sampling::DistError),
}

fn symbols() -> String {
    let names: Vec<&str> = Var::ALL.iter().map(|v| v.symbol()).collect();
    names.join(", ")
}

/// One change to one variable's distribution: `VAR.FIELD=VALUE`, VAR a key
/// (`mass_kg`) or a report symbol (`M`, `Rp/M`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Override {
    pub var: Var,
    pub field: Field,
    pub value: f64,
}

/// `VAR.FIELD` of an override or a sweep.
fn target(lhs: &str, example: &'static str) -> Result<(Var, Field), OverrideError> {
    let (name, field) = lhs.rsplit_once('.').ok_or(OverrideError::Syntax {
        expected: "VARIABLE.FIELD",
        example,
    })?;
    let var = Var::parse(name).ok_or_else(|| OverrideError::UnknownVariable(name.to_string()))?;
    let field =
        Field::parse(field).ok_or_else(|| OverrideError::UnknownField(field.to_string()))?;
    Ok((var, field))
}

fn number(s: &str) -> Result<f64, OverrideError> {
    s.trim()
        .parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| OverrideError::NotANumber(s.to_string()))
}

impl FromStr for Override {
    type Err = OverrideError;

    fn from_str(spec: &str) -> Result<Override, OverrideError> {
        let syntax = OverrideError::Syntax {
            expected: "VARIABLE.FIELD=VALUE",
            example: "M.sd=250",
        };
        let (lhs, value) = spec.split_once('=').ok_or(syntax)?;
        let (var, field) = target(lhs, "L.sd=0.05")?;
        Ok(Override {
            var,
            field,
            value: number(value)?,
        })
    }
}

impl fmt::Display for Override {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}.{}={}",
            self.var.symbol(),
            self.field,
            crate::model::units::number(self.value)
        )
    }
}

impl Override {
    /// `dist` with this override applied; the result must lie in `range`, the
    /// variable's physical range ([`Scenario::range`]).
    ///
    /// # Errors
    /// The field does not fit the distribution's shape (a normal variable takes mean,
    /// sd or sd_scale; a uniform one min, max, mean or sd_scale), or the result is not
    /// a valid distribution (negative σ, min above max, …) or leaves the range.
    pub fn applied_to(&self, dist: Dist, range: &Range) -> Result<Dist, OverrideError> {
        let x = self.value;
        // A negative scale would turn a uniform inside out and be reported as its
        // bounds ("min above max"): say what was given.
        if self.field == Field::SdScale && x < 0.0 {
            return Err(OverrideError::NegativeScale(x));
        }
        let d = match (dist, self.field) {
            (Dist::Normal { sd, .. }, Field::Mean) => Dist::Normal { mean: x, sd },
            (Dist::Normal { mean, .. }, Field::Sd) => Dist::Normal { mean, sd: x },
            (Dist::Normal { mean, sd }, Field::SdScale) => Dist::Normal { mean, sd: sd * x },
            (Dist::Uniform { max, .. }, Field::Min) => Dist::Uniform { min: x, max },
            (Dist::Uniform { min, .. }, Field::Max) => Dist::Uniform { min, max: x },
            (Dist::Uniform { min, max }, Field::SdScale) => {
                // Scale the half-width about the centre: σ of a uniform is width/√12.
                let (c, h) = (0.5 * (min + max), 0.5 * (max - min) * x);
                Dist::Uniform {
                    min: c - h,
                    max: c + h,
                }
            }
            (Dist::Uniform { min, max }, Field::Mean) => {
                let h = 0.5 * (max - min);
                Dist::Uniform {
                    min: x - h,
                    max: x + h,
                }
            }
            (Dist::Normal { .. }, field) => {
                return Err(OverrideError::FieldNotForShape {
                    field,
                    var: self.var.symbol(),
                    shape: "normal",
                    accepted: "mean, sd or sd_scale",
                })
            }
            (Dist::Uniform { .. }, field) => {
                return Err(OverrideError::FieldNotForShape {
                    field,
                    var: self.var.symbol(),
                    shape: "uniform",
                    accepted: "min, max, mean or sd_scale",
                })
            }
        };
        d.check_in(self.var.key(), range)
            .map_err(OverrideError::Invalid)?;
        Ok(d)
    }
}

impl Scenario {
    /// Apply one override. The shape of a variable (normal or uniform) stays as the
    /// data defines it.
    ///
    /// # Errors
    /// As [`Override::applied_to`]; the scenario is unchanged on error.
    pub fn apply(&mut self, o: &Override) -> Result<(), OverrideError> {
        let d = o.applied_to(self.dist(o.var), &self.range(o.var))?;
        self.set_dist(o.var, d);
        Ok(())
    }

    /// Apply overrides in order (a later one sees the earlier ones).
    ///
    /// # Errors
    /// The first override that fails, with the scenario left as it was before it.
    pub fn apply_all(&mut self, overrides: &[Override]) -> Result<(), (Override, OverrideError)> {
        for o in overrides {
            self.apply(o).map_err(|e| (*o, e))?;
        }
        Ok(())
    }
}

/// A sweep of one field: `VAR.FIELD=FROM:TO:STEPS`, e.g. `M.sd_scale=1:1.5:6`.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    pub var: Var,
    pub field: Field,
    /// The values, from FROM to TO in STEPS equal steps (ascending or descending as given).
    pub values: Vec<f64>,
}

impl FromStr for SweepSpec {
    type Err = OverrideError;

    fn from_str(spec: &str) -> Result<SweepSpec, OverrideError> {
        let syntax = OverrideError::Syntax {
            expected: "VAR.FIELD=FROM:TO:STEPS",
            example: "M.sd_scale=1:1.5:6",
        };
        let (lhs, range) = spec.split_once('=').ok_or(syntax.clone())?;
        let (var, field) = target(lhs, "L.sd_scale=1:2:5")?;
        let parts: Vec<&str> = range.split(':').collect();
        let [from, to, steps] = parts.as_slice() else {
            return Err(OverrideError::Syntax {
                expected: "a range FROM:TO:STEPS",
                example: "1:1.5:6",
            });
        };
        let (from, to) = (number(from)?, number(to)?);
        let steps: usize = steps
            .trim()
            .parse()
            .ok()
            .filter(|n| (2..=50).contains(n))
            .ok_or_else(|| OverrideError::Steps(steps.to_string()))?;
        let values = (0..steps)
            .map(|i| from + (to - from) * i as f64 / (steps - 1) as f64)
            .collect();
        Ok(SweepSpec { var, field, values })
    }
}

impl SweepSpec {
    /// The override that sets the swept field to `value`.
    pub fn at(&self, value: f64) -> Override {
        Override {
            var: self.var,
            field: self.field,
            value,
        }
    }

    /// `M.sd_scale` style name of the swept parameter.
    pub fn name(&self) -> String {
        format!("{}.{}", self.var.symbol(), self.field)
    }

    /// Check every value against `scenario`'s distribution of the variable.
    ///
    /// # Errors
    /// The first value the field does not accept.
    pub fn check(&self, scenario: &Scenario) -> Result<(), OverrideError> {
        let (d, range) = (scenario.dist(self.var), scenario.range(self.var));
        for &x in &self.values {
            self.at(x).applied_to(d, &range)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_key_or_symbol_and_field() {
        let o: Override = "M.sd=250".parse().unwrap();
        assert_eq!((o.var, o.field, o.value), (Var::Mass, Field::Sd, 250.0));
        let o: Override = "mass_kg.sd_scale=1.5".parse().unwrap();
        assert_eq!((o.var, o.field), (Var::Mass, Field::SdScale));
        let o: Override = "Rp/M.mean=6.5".parse().unwrap();
        assert_eq!(o.var, Var::PrimaryThrust);
    }

    #[test]
    fn bad_syntax_names_what_is_wrong() {
        for (bad, want) in [
            ("M.sd", "expected VARIABLE.FIELD=VALUE"),
            ("Msd=3", "expected VARIABLE.FIELD"),
            ("Q.sd=1", "unknown variable `Q`"),
            ("M.sigma=1", "unknown field `sigma`"),
            ("M.sd=abc", "`abc` is not a number"),
            ("M.sd=inf", "`inf` is not a number"),
        ] {
            let e = bad.parse::<Override>().unwrap_err().to_string();
            assert!(e.contains(want), "{bad}: {e}");
        }
    }

    #[test]
    fn a_field_must_fit_the_shape_and_the_result_must_be_valid() {
        let mut s = crate::data::Dataset::embedded()
            .expect("embedded data set")
            .scenario;
        let before = s.clone();
        // L is normal: no min; M is uniform: no sd.
        for bad in ["L.min=3", "M.sd=3", "L.sd=-1", "M.min=4000"] {
            let o: Override = bad.parse().unwrap();
            assert!(s.apply(&o).is_err(), "{bad}");
        }
        assert_eq!(s, before, "a failed override leaves the scenario alone");
        // The report's mass class 2650–3300 kg: σ 187.6 kg, mean 2975 kg.
        s.apply(&"M.sd_scale=1.5".parse().unwrap()).unwrap();
        assert!((s.dist(Var::Mass).sd() - 1.5 * 187.6).abs() < 0.1);
        assert_eq!(s.dist(Var::Mass).mean(), 2975.0);
        s.apply(&"L.sd=0.058".parse().unwrap()).unwrap();
        assert_eq!(s.dist(Var::ProbeLength).sd(), 0.058);
        let e = s.apply(&"L.sd=-1".parse().unwrap()).unwrap_err();
        assert!(e.to_string().contains("sd must not be negative"), "{e}");
        let e = s.apply(&"L.min=1".parse().unwrap()).unwrap_err();
        assert!(e.to_string().contains("L is normal"), "{e}");
    }

    #[test]
    fn sweep_gives_equal_steps_and_checks_against_the_scenario() {
        let s: SweepSpec = "M.sd_scale=1:1.5:6".parse().unwrap();
        assert_eq!(s.values.len(), 6);
        assert!((s.values[5] - 1.5).abs() < 1e-12 && (s.values[1] - 1.1).abs() < 1e-12);
        assert_eq!(s.name(), "M.sd_scale");
        let scen = crate::data::Dataset::embedded()
            .expect("embedded data set")
            .scenario;
        assert!(s.check(&scen).is_ok());
        for bad in [
            "M.sd_scale",
            "M.sd_scale=1:2",
            "M.sd_scale=1:2:1",
            "Q.sd=1:2:3",
        ] {
            assert!(bad.parse::<SweepSpec>().is_err(), "{bad}");
        }
        let neg: SweepSpec = "L.sd=-1:1:3".parse().unwrap();
        assert!(neg.check(&scen).is_err());
        let shape: SweepSpec = "L.min=1:2:3".parse().unwrap();
        assert!(shape.check(&scen).is_err());
    }
}
