//! `study temperature`: impact-velocity percentiles (0, 2.5, 25, 50, 75, 97.5, 100) and
//! exceedance against ambient temperature, one curve per system — the report's
//! Figures 9–12. Each point is exactly one `engine::simulate` run, so its numbers are
//! those `simulate --json` prints for the same seed and cases.

use super::curves::{Curve, CurvePoint, CurveStudy};
use super::{vi_point, Budget};
use crate::montecarlo::sampling::Scenario;
use crate::output::plot::TEMPERATURE_AXIS;

/// The default grid: 233–311 K every 13 K (seven points, both envelope ends).
pub fn default_grid() -> Vec<f64> {
    (0..=6).map(|i| 233.0 + 13.0 * f64::from(i)).collect()
}

/// Percentiles against temperature for each `(label, scenario)` at `temperatures_k`.
pub fn temperature_study(
    systems: &[(String, Scenario)],
    temperatures_k: &[f64],
    budget: &Budget,
) -> CurveStudy {
    let curves = systems
        .iter()
        .map(|(label, scenario)| Curve {
            label: label.clone(),
            points: temperatures_k
                .iter()
                .map(|&t| CurvePoint {
                    x: t,
                    temperature_k: t,
                    vi: vi_point(scenario, t, budget),
                })
                .collect(),
        })
        .collect();
    CurveStudy::new(
        "temperature",
        "impact velocity against ambient temperature (report Figures 9–12)".into(),
        (TEMPERATURE_AXIS.into(), "temperature_k".into()),
        0,
        curves,
        budget,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::montecarlo::engine::{simulate, RunPlan};
    use crate::montecarlo::sampling::SamplingDesign;

    #[test]
    fn percentiles_equal_those_of_simulate_for_the_same_seed() {
        let s = crate::data::Dataset::embedded()
            .expect("embedded data")
            .scenario;
        let plan = RunPlan::new(20_000, 42, SamplingDesign::Random);
        let budget = Budget::fixed(plan);
        let study = temperature_study(&[("I".into(), s.clone())], &[233.0, 311.0], &budget);
        for p in &study.curves[0].points {
            let cond = budget.conditions(&s, p.temperature_k);
            let d = simulate(&s, &cond, &plan, &budget.limits.all).summary(p.temperature_k);
            let v = &d.impact_velocity_mps;
            assert_eq!(
                p.vi.spread.values(),
                [v.min, v.p2_5, v.p25, v.p50, v.p75, v.p97_5, v.max]
            );
            assert_eq!(p.vi.mean, v.mean);
            assert_eq!(p.vi.exceedance, d.exceedance);
        }
    }

    #[test]
    fn default_grid_spans_the_envelope() {
        let g = default_grid();
        assert_eq!(g.first(), Some(&233.0));
        assert_eq!(g.last(), Some(&311.0));
    }
}
