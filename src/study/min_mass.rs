//! `study min-mass`: impact-velocity percentiles and the fractions above 3.0 and
//! 3.5 m/s against the system minimum mass Msm (the report's Figure 7 and Table 13
//! layout), one curve per temperature.
//!
//! Two ways:
//! - the report's way ([`min_mass_study`]): one aggregate scenario per Msm, whose σ of
//!   Rp/M and Rs/M stand for every class at or above it (the presets I–VI);
//! - the honest way ([`honest_min_mass_study`]): every chart row at or above Msm with
//!   its own rig, through [`RowScenarios`]; a point is the worst of those rows (the
//!   highest P(Vi > 3.5)), since every row of a chart must hold on its own.

use super::curves::{Curve, CurvePoint, CurveStudy};
use super::{vi_point, Budget, ViPoint};
use crate::catalogue::Catalogue;
use crate::sampling::Scenario;
use crate::solver::{solve, RiggingRow};
use crate::validate::row_scenario;

/// One system of the report's way: its name, Msm (kg) and aggregate scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct MinMassSystem {
    /// Name, e.g. "I".
    pub name: String,
    /// System minimum mass, kg.
    pub min_mass_kg: f64,
    /// Aggregate scenario with the thrust-ratio σ for this Msm.
    pub scenario: Scenario,
}

/// The report's way: one curve per temperature, x = Msm.
pub fn min_mass_study(
    systems: &[MinMassSystem],
    temperatures_k: &[f64],
    budget: &Budget,
) -> CurveStudy {
    let curves = per_temperature(temperatures_k, |t| {
        systems
            .iter()
            .map(|s| (s.min_mass_kg, vi_point(&s.scenario, t, budget)))
            .collect()
    });
    let names: Vec<&str> = systems.iter().map(|s| s.name.as_str()).collect();
    study(
        format!(
            "the report's way: aggregate σ presets ({}) against system minimum mass (Figure 7, Table 13)",
            names.join(", ")
        ),
        curves,
        budget,
    )
}

/// Chart rows, each with its own rig, by minimum mass: the boundary the honest way
/// needs from the catalogue, solver and per-row validation.
pub trait RowScenarios {
    /// Every chart row whose masses lie at or above `min_mass_kg`, as (label, scenario).
    ///
    /// # Errors
    /// A one-line message if the rows cannot be built.
    fn rows_at_or_above(&self, min_mass_kg: f64) -> Result<Vec<(String, Scenario)>, String>;
}

/// The chart rows of a catalogue: solved from each Msm, each row's scenario as
/// per-row validation builds it ([`row_scenario`]), then `overrides` (`--set`) applied.
pub struct ChartRows<'a> {
    /// The catalogue to solve.
    pub catalogue: &'a Catalogue,
    /// The variables the rows start from.
    pub base: &'a Scenario,
    /// `VAR.FIELD=VALUE` overrides applied to every row's scenario.
    pub overrides: &'a [String],
}

impl ChartRows<'_> {
    /// The scenario of one row.
    ///
    /// # Errors
    /// The message of an override that does not apply.
    pub fn scenario(&self, row: &RiggingRow) -> Result<Scenario, String> {
        let mut s = row_scenario(self.base, row, &self.catalogue.system().environment);
        for o in self.overrides {
            s.apply_override(o).map_err(|e| e.0)?;
        }
        Ok(s)
    }
}

/// "row 3 (1,364–1,576 kg)": 1-based, as the chart numbers them.
pub fn row_label(index: usize, row: &RiggingRow) -> String {
    format!("row {} ({:.0}–{:.0} kg)", index + 1, row.from_kg, row.to_kg)
}

impl RowScenarios for ChartRows<'_> {
    fn rows_at_or_above(&self, min_mass_kg: f64) -> Result<Vec<(String, Scenario)>, String> {
        let tables =
            solve(self.catalogue, min_mass_kg).map_err(|e| format!("Msm {min_mass_kg} kg: {e}"))?;
        tables
            .rigging_rows
            .iter()
            .enumerate()
            .map(|(i, r)| Ok((row_label(i, r), self.scenario(r)?)))
            .collect()
    }
}

/// The honest way: at each Msm, every chart row at or above it is run with its own
/// rig, and the point is the worst row (highest P(Vi > 3.5)); its label is in the notes.
///
/// # Errors
/// The first error of `rows`, or a message if an Msm has no rows above it.
pub fn honest_min_mass_study(
    rows: &dyn RowScenarios,
    min_masses_kg: &[f64],
    temperatures_k: &[f64],
    budget: &Budget,
) -> Result<CurveStudy, String> {
    let mut row_sets = Vec::new();
    for &m in min_masses_kg {
        let set = rows.rows_at_or_above(m)?;
        if set.is_empty() {
            return Err(format!("no chart row lies at or above {m} kg"));
        }
        row_sets.push((m, set));
    }
    let mut notes = Vec::new();
    let curves = per_temperature(temperatures_k, |t| {
        row_sets
            .iter()
            .filter_map(|(m, set)| {
                let (label, worst) = worst_row(set, t, budget)?;
                notes.push(format!("{t:.0} K, Msm {m:.0} kg: worst is {label}"));
                Some((*m, worst))
            })
            .collect()
    });
    let mut s = study(
        "the honest way: the worst chart row at or above each system minimum mass, each row with its own rig".into(),
        curves,
        budget,
    );
    s.notes = notes;
    Ok(s)
}

/// The row with the highest P(Vi > 3.5) at `t`, and its statistics (`None` if `set`
/// is empty).
fn worst_row(set: &[(String, Scenario)], t: f64, budget: &Budget) -> Option<(String, ViPoint)> {
    let tail = |v: &ViPoint| v.above(budget.limits.tail).map_or(0.0, |e| e.fraction);
    set.iter()
        .map(|(label, s)| (label.clone(), vi_point(s, t, budget)))
        .max_by(|a, b| tail(&a.1).total_cmp(&tail(&b.1)))
}

fn per_temperature(
    temperatures_k: &[f64],
    mut points: impl FnMut(f64) -> Vec<(f64, ViPoint)>,
) -> Vec<Curve> {
    temperatures_k
        .iter()
        .map(|&t| Curve {
            label: format!("{t:.0} K"),
            points: points(t)
                .into_iter()
                .map(|(x, vi)| CurvePoint {
                    x,
                    temperature_k: t,
                    vi,
                })
                .collect(),
        })
        .collect()
}

fn study(description: String, curves: Vec<Curve>, budget: &Budget) -> CurveStudy {
    CurveStudy::new(
        "min-mass",
        description,
        "System minimum mass Msm, kg".into(),
        0,
        curves,
        budget,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::RunPlan;
    use crate::sampling::Design;

    /// Two fixed rows above every Msm: the report's case and one with a weak primary.
    struct TwoRows;

    impl RowScenarios for TwoRows {
        fn rows_at_or_above(&self, m: f64) -> Result<Vec<(String, Scenario)>, String> {
            if m > 5000.0 {
                return Ok(Vec::new());
            }
            let good = Scenario::embedded();
            let mut weak = good.clone();
            weak.apply_override("Rp/M.mean=6.0").map_err(|e| e.0)?;
            Ok(vec![("good".into(), good), ("weak".into(), weak)])
        }
    }

    #[test]
    fn the_honest_way_reports_the_worst_row_and_names_it() {
        let budget = Budget::fixed(RunPlan::new(5_000, 1, Design::Random));
        let s = honest_min_mass_study(&TwoRows, &[900.0, 2000.0], &[288.0], &budget).unwrap();
        let weak = vi_point(
            &TwoRows.rows_at_or_above(900.0).unwrap()[1].1,
            288.0,
            &budget,
        );
        assert_eq!(s.curves[0].points[0].vi, weak);
        assert!(
            s.notes.iter().all(|n| n.ends_with("worst is weak")),
            "{:?}",
            s.notes
        );
        let e = honest_min_mass_study(&TwoRows, &[6000.0], &[288.0], &budget).unwrap_err();
        assert!(e.contains("6000"), "{e}");
    }

    #[test]
    fn the_reports_way_puts_one_point_per_system_at_its_min_mass() {
        let budget = Budget::fixed(RunPlan::new(2_000, 1, Design::Random));
        let systems: Vec<MinMassSystem> = [900.0, 3180.0]
            .iter()
            .map(|&m| MinMassSystem {
                name: format!("Msm {m}"),
                min_mass_kg: m,
                scenario: Scenario::embedded(),
            })
            .collect();
        let s = min_mass_study(&systems, &[233.0, 311.0], &budget);
        assert_eq!(s.curves.len(), 2);
        let xs: Vec<f64> = s.curves[1].points.iter().map(|p| p.x).collect();
        assert_eq!(xs, [900.0, 3180.0]);
        assert_eq!(s.curves[1].points[0].temperature_k, 311.0);
    }
}
