//! `study vary`: one distribution parameter (σ, mean, limits or a σ scale) swept over
//! a range, showing its effect on the impact-velocity range and mean — the report's two
//! experiments, σ of M ×1…×1.5 and σ of L ×1…×2. One curve per temperature; every value
//! is run with the same seed (common random numbers), so differences between values
//! are the parameter's effect, not sampling noise.

use super::curves::{Curve, CurvePoint, CurveStudy};
use super::{vi_point, Budget};
use crate::montecarlo::overrides::{OverrideError, SweepSpec};
use crate::montecarlo::sampling::{Dist, Scenario};
use crate::output::wording::signed;

/// "uniform 2,650–3,300, mean 2,975, σ 187.6388" or "normal, mean 3.42, σ 0.029".
fn describe(d: Dist) -> String {
    let n = |v: f64| signed(v, 4);
    match d {
        Dist::Uniform { min, max } => {
            format!(
                "uniform {}–{}, mean {}, σ {}",
                n(min),
                n(max),
                n(d.mean()),
                n(d.sd())
            )
        }
        Dist::Normal { mean, sd } => format!("normal, mean {}, σ {}", n(mean), n(sd)),
    }
}

/// Run `scenario` at every value of `sweep` and every temperature.
///
/// # Errors
/// The message of a value the field does not accept.
pub fn vary_study(
    scenario: &Scenario,
    sweep: &SweepSpec,
    temperatures_k: &[f64],
    budget: &Budget,
) -> Result<CurveStudy, OverrideError> {
    let scenarios = sweep
        .values
        .iter()
        .map(|&x| {
            let mut s = scenario.clone();
            s.apply(&sweep.at(x)).map(|()| (x, s))
        })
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
        (sweep.name(), sweep.name()),
        3,
        curves,
        budget,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::montecarlo::engine::RunPlan;
    use crate::montecarlo::sampling::{SamplingDesign, Var};

    #[test]
    fn each_value_of_the_sweep_is_run_on_its_own_scenario() {
        let s = crate::data::Dataset::embedded()
            .expect("embedded data set")
            .scenario;
        let sweep: SweepSpec = "M.sd_scale=1:1.5:2".parse().unwrap();
        let budget = Budget::fixed(RunPlan::new(2_000, 1, SamplingDesign::Random));
        let study = vary_study(&s, &sweep, &[288.0], &budget).unwrap();
        let json = serde_json::to_value(&study).unwrap();
        assert_eq!(json["curves"][0]["points"].as_array().unwrap().len(), 2);
        // A wider mass spread widens the impact-velocity spread (same seed at both).
        let sd = |i: usize| json["curves"][0]["points"][i]["std"].as_f64().unwrap();
        assert!(sd(1) > sd(0), "{} vs {}", sd(1), sd(0));
        assert_eq!(sweep.var, Var::Mass);
    }

    #[test]
    fn a_value_the_field_refuses_is_an_error() {
        let s = crate::data::Dataset::embedded()
            .expect("embedded data set")
            .scenario;
        let sweep: SweepSpec = "L.sd=-1:1:3".parse().unwrap();
        let budget = Budget::fixed(RunPlan::new(100, 1, SamplingDesign::Random));
        assert!(vary_study(&s, &sweep, &[288.0], &budget).is_err());
    }
}
