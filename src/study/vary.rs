//! `study vary`: one distribution parameter (σ, mean, limits or a σ scale) swept over
//! a range, showing its effect on the impact-velocity range and mean — the report's two
//! experiments, σ of M ×1…×1.5 and σ of L ×1…×2. One curve per temperature; every value
//! is run with the same seed (common random numbers), so differences between values
//! are the parameter's effect, not sampling noise.

use super::curves::{Curve, CurvePoint, CurveStudy};
use super::{vi_point, Budget};
use crate::sampling::{Dist, Scenario, Var, VariableError};

/// A parameter sweep: `VAR.FIELD` from `from` to `to` in `steps` values.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// The variable.
    pub var: Var,
    /// The field of `--set` it changes (mean, sd, sd_scale, min, max).
    pub field: String,
    /// The values, ascending or descending as given.
    pub values: Vec<f64>,
}

impl Sweep {
    /// Parse `VAR.FIELD=FROM:TO:STEPS`, e.g. `M.sd_scale=1:1.5:6`; the field is checked
    /// against `scenario` (a normal variable takes mean, sd, sd_scale; a uniform one
    /// min, max, mean, sd_scale) by applying the first and last values.
    ///
    /// # Errors
    /// A one-line message naming `--set-range` and what it accepts.
    pub fn parse(spec: &str, scenario: &Scenario) -> Result<Sweep, VariableError> {
        let err = |m: &str| VariableError(format!("--set-range {spec}: {m}"));
        let (lhs, range) = spec
            .split_once('=')
            .ok_or_else(|| err("expected VAR.FIELD=FROM:TO:STEPS, e.g. M.sd_scale=1:1.5:6"))?;
        let (name, field) = lhs
            .rsplit_once('.')
            .ok_or_else(|| err("expected VAR.FIELD=FROM:TO:STEPS, e.g. L.sd_scale=1:2:5"))?;
        let var = Var::parse(name).ok_or_else(|| err(&format!("unknown variable `{name}`")))?;
        let parts: Vec<&str> = range.split(':').collect();
        let [from, to, steps] = parts.as_slice() else {
            return Err(err("the range is FROM:TO:STEPS, e.g. 1:1.5:6"));
        };
        let number = |s: &str| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| err(&format!("`{s}` is not a number")))
        };
        let (from, to) = (number(from)?, number(to)?);
        let steps: usize = steps
            .trim()
            .parse()
            .ok()
            .filter(|n| (2..=50).contains(n))
            .ok_or_else(|| err("STEPS is a whole number from 2 to 50"))?;
        let values = (0..steps)
            .map(|i| from + (to - from) * i as f64 / (steps - 1) as f64)
            .collect();
        let sweep = Sweep {
            var,
            field: field.to_string(),
            values,
        };
        for x in [from, to] {
            sweep
                .at(scenario, x)
                .map_err(|e| err(e.0.trim_start_matches("--set ")))?;
        }
        Ok(sweep)
    }

    /// `scenario` with the swept field set to `x`.
    ///
    /// # Errors
    /// The override's message if `x` is not valid for the field.
    pub fn at(&self, scenario: &Scenario, x: f64) -> Result<Scenario, VariableError> {
        let mut s = scenario.clone();
        s.apply_override(&format!("{}.{}={x}", self.var.key(), self.field))?;
        Ok(s)
    }

    /// `M.sd_scale` style name of the swept parameter.
    pub fn name(&self) -> String {
        format!("{}.{}", self.var.symbol(), self.field)
    }
}

/// "uniform 2650–3300 (mean 2975, σ 187.6)" or "normal, mean 3.42, σ 0.029".
fn describe(d: Dist) -> String {
    match d {
        Dist::Uniform { min, max } => {
            format!("uniform {min}–{max}, mean {:.4}, σ {:.4}", d.mean(), d.sd())
        }
        Dist::Normal { mean, sd } => format!("normal, mean {mean:.4}, σ {sd:.4}"),
    }
}

/// Run `scenario` at every value of `sweep` and every temperature.
///
/// # Errors
/// The message of a value the field does not accept.
pub fn vary_study(
    scenario: &Scenario,
    sweep: &Sweep,
    temperatures_k: &[f64],
    budget: &Budget,
) -> Result<CurveStudy, VariableError> {
    let scenarios = sweep
        .values
        .iter()
        .map(|&x| sweep.at(scenario, x).map(|s| (x, s)))
        .collect::<Result<Vec<_>, _>>()?;
    let curves = temperatures_k
        .iter()
        .map(|&t| Curve {
            label: format!("{t:.0} K"),
            points: scenarios
                .iter()
                .map(|(x, s)| CurvePoint {
                    x: *x,
                    temperature_k: t,
                    vi: vi_point(s, t, budget),
                })
                .collect(),
        })
        .collect();
    let base = scenario.dist(sweep.var);
    Ok(CurveStudy::new(
        "vary",
        format!(
            "{} from {} to {} in {} steps ({} is {}); same seed at every value",
            sweep.name(),
            sweep.values.first().copied().unwrap_or(f64::NAN),
            sweep.values.last().copied().unwrap_or(f64::NAN),
            sweep.values.len(),
            sweep.var.symbol(),
            describe(base)
        ),
        sweep.name(),
        3,
        curves,
        budget,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sweep_parses_and_names_its_flag_on_error() {
        let s = crate::data::Dataset::embedded()
            .expect("embedded data")
            .scenario;
        let w = Sweep::parse("M.sd_scale=1:1.5:6", &s).unwrap();
        assert_eq!(w.var, Var::Mass);
        assert_eq!(w.values.len(), 6);
        assert!((w.values[5] - 1.5).abs() < 1e-12);
        for bad in [
            "M.sd_scale",
            "M.sd_scale=1:2",
            "Q.sd=1:2:3",
            "L.min=1:2:3",
            "L.sd=-1:1:3",
            "M.sd_scale=1:2:1",
        ] {
            let e = Sweep::parse(bad, &s).unwrap_err().0;
            assert!(e.starts_with("--set-range "), "{e}");
        }
    }

    #[test]
    fn scaling_sigma_of_mass_widens_the_mass_spread_only() {
        let s = crate::data::Dataset::embedded()
            .expect("embedded data")
            .scenario;
        let w = Sweep::parse("M.sd_scale=1:1.5:2", &s).unwrap();
        let wide = w.at(&s, 1.5).unwrap();
        assert!((wide.dist(Var::Mass).sd() - 1.5 * s.dist(Var::Mass).sd()).abs() < 1e-9);
        assert_eq!(wide.dist(Var::ProbeLength), s.dist(Var::ProbeLength));
    }
}
