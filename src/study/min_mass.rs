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
use crate::data::Catalogue;
use crate::montecarlo::overrides::{Override, OverrideError};
use crate::montecarlo::sampling::Scenario;
use crate::output::wording;
use crate::solver::{solve, RiggingRow, SolveError};
use crate::verdict::validate::row_scenario;
use crate::verdict::validate::{decide, Verdict};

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

/// Why the honest way's rows, or its study, could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StudyError {
    /// An override that does not apply to a row's scenario.
    #[error("{over}: {error}")]
    Override {
        over: Override,
        error: OverrideError,
    },
    /// The solver could not build the chart for a minimum mass.
    #[error("Msm {}: {error}", wording::kg(*.min_mass_kg))]
    Solve { min_mass_kg: f64, error: SolveError },
    /// No chart row at or above a minimum mass.
    #[error("no chart row lies at or above {}", wording::kg(*.min_mass_kg))]
    NoRows { min_mass_kg: f64 },
}

/// Chart rows, each with its own rig, by minimum mass: the boundary the honest way
/// needs from the catalogue, solver and per-row validation.
pub trait RowScenarios {
    /// Every chart row whose masses lie at or above `min_mass_kg`, as (label, scenario).
    ///
    /// # Errors
    /// Why the rows cannot be built.
    fn rows_at_or_above(&self, min_mass_kg: f64) -> Result<Vec<(String, Scenario)>, StudyError>;
}

/// The chart rows of a catalogue: solved from each Msm, each row's scenario as
/// per-row validation builds it ([`row_scenario`]), then `overrides` (`--set`) applied.
pub struct ChartRows<'a> {
    /// The catalogue to solve.
    pub catalogue: &'a Catalogue,
    /// The variables the rows start from.
    pub base: &'a Scenario,
    /// Overrides (`VAR.FIELD=VALUE`) applied to every row's scenario.
    pub overrides: &'a [Override],
}

impl ChartRows<'_> {
    /// The scenario of one row.
    ///
    /// # Errors
    /// The message of an override that does not apply.
    pub fn scenario(&self, row: &RiggingRow) -> Result<Scenario, StudyError> {
        let mut s = row_scenario(self.base, row, &self.catalogue.system().environment);
        s.apply_all(self.overrides)
            .map_err(|(over, error)| StudyError::Override { over, error })?;
        Ok(s)
    }
}

/// "row 3 (1,364–1,576 kg)": 1-based, as the chart numbers them.
pub fn row_label(index: usize, row: &RiggingRow) -> String {
    format!("row {} ({})", index + 1, row.mass_range().kg())
}

impl RowScenarios for ChartRows<'_> {
    fn rows_at_or_above(&self, min_mass_kg: f64) -> Result<Vec<(String, Scenario)>, StudyError> {
        let tables = solve(self.catalogue, min_mass_kg)
            .map_err(|error| StudyError::Solve { min_mass_kg, error })?;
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
) -> Result<CurveStudy, StudyError> {
    let mut row_sets = Vec::new();
    for &m in min_masses_kg {
        let set = rows.rows_at_or_above(m)?;
        if set.is_empty() {
            return Err(StudyError::NoRows { min_mass_kg: m });
        }
        row_sets.push((m, set));
    }
    let mut notes = Vec::new();
    let curves = per_temperature(temperatures_k, |t| {
        row_sets
            .iter()
            .filter_map(|(m, set)| {
                let (label, worst, tally) = worst_row(set, t, budget)?;
                notes.push(format!(
                    "{t:.0} K, Msm {}: worst is {label}; of {} rows, {} fail, {} undecided, {} pass",
                    wording::kg(*m),
                    set.len(),
                    tally[1],
                    tally[2],
                    tally[0]
                ));
                Some((*m, worst))
            })
            .collect()
    });
    let c = &budget.limits.criterion;
    let on = c.judged_on.describe(budget.limits.error_rate);
    notes.push(format!(
        "Rows judged at each temperature alone on the criterion ({}), by {on}, at the cases above (the chart adds cases to an undecided row).",
        wording::criterion(c.limit_mps, c.max_fraction)
    ));
    let mut s = study(
        "the honest way: the worst chart row at or above each system minimum mass, each row with its own rig".into(),
        curves,
        budget,
    );
    s.notes = notes;
    Ok(s)
}

/// The row with the highest P(Vi > tail limit) at `t`, its statistics, and how many
/// rows of `set` pass, fail and are undecided on the budget's criterion (`None` if
/// `set` is empty).
fn worst_row(
    set: &[(String, Scenario)],
    t: f64,
    budget: &Budget,
) -> Option<(String, ViPoint, [usize; 3])> {
    let crit = &budget.limits.criterion;
    let mut tally = [0usize; 3];
    let worst = set
        .iter()
        .map(|(label, s)| {
            let v = vi_point(s, t, budget);
            if let Some(e) = v.above(crit.limit_mps) {
                let k = match decide(crit, budget.limits.error_rate, v.cases, e.count) {
                    Verdict::Pass => 0,
                    Verdict::Fail => 1,
                    Verdict::Undecided => 2,
                };
                tally[k] += 1;
            }
            (label.clone(), v)
        })
        .max_by(|a, b| {
            let f = |v: &ViPoint| v.above(crit.limit_mps).map_or(0.0, |e| e.fraction);
            f(&a.1).total_cmp(&f(&b.1))
        })?;
    Some((worst.0, worst.1, tally))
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
        ("System minimum mass Msm, kg".into(), "min_mass_kg".into()),
        0,
        curves,
        budget,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::montecarlo::engine::RunPlan;
    use crate::montecarlo::sampling::SamplingDesign;

    /// Two fixed rows above every Msm: the report's case and one with a weak primary.
    struct TwoRows;

    impl RowScenarios for TwoRows {
        fn rows_at_or_above(&self, m: f64) -> Result<Vec<(String, Scenario)>, StudyError> {
            if m > 5000.0 {
                return Ok(Vec::new());
            }
            let good = crate::data::Dataset::embedded()
                .expect("embedded data")
                .scenario;
            let mut weak = good.clone();
            let over: Override = "Rp/M.mean=6.0".parse().expect("a valid override");
            weak.apply(&over)
                .map_err(|error| StudyError::Override { over, error })?;
            Ok(vec![("good".into(), good), ("weak".into(), weak)])
        }
    }

    #[test]
    fn the_honest_way_reports_the_worst_row_and_names_it() {
        let budget = Budget::fixed(RunPlan::new(5_000, 1, SamplingDesign::Random));
        let s = honest_min_mass_study(&TwoRows, &[900.0, 2000.0], &[288.0], &budget).unwrap();
        let weak = vi_point(
            &TwoRows.rows_at_or_above(900.0).unwrap()[1].1,
            288.0,
            &budget,
        );
        assert_eq!(s.curves[0].points[0].vi, weak);
        // One note per Msm naming the worst row and counting verdicts, then the rule.
        // Both rows fail at 288 K: the report's system I has P(Vi > 3.5) near 3 % (its
        // Wilson lower bound at 5,000 cases is above 2 %, over the 1 % allowance), and
        // the weak primary lands faster still.
        let (per_msm, rule) = s.notes.split_at(2);
        assert!(
            per_msm
                .iter()
                .all(|n| n.contains("worst is weak; of 2 rows, 2 fail, 0 undecided, 0 pass")),
            "{:?}",
            s.notes
        );
        assert!(
            rule[0].contains("at most 1 % of landings above 3.5 m/s"),
            "{rule:?}"
        );
        let e = honest_min_mass_study(&TwoRows, &[6000.0], &[288.0], &budget).unwrap_err();
        assert!(e.to_string().contains("6,000 kg"), "{e}");
    }

    #[test]
    fn the_reports_way_puts_one_point_per_system_at_its_min_mass() {
        let budget = Budget::fixed(RunPlan::new(2_000, 1, SamplingDesign::Random));
        let systems: Vec<MinMassSystem> = [900.0, 3180.0]
            .iter()
            .map(|&m| MinMassSystem {
                name: format!("Msm {m}"),
                min_mass_kg: m,
                scenario: crate::data::Dataset::embedded()
                    .expect("embedded data")
                    .scenario,
            })
            .collect();
        let s = min_mass_study(&systems, &[233.0, 311.0], &budget);
        assert_eq!(s.curves.len(), 2);
        let xs: Vec<f64> = s.curves[1].points.iter().map(|p| p.x).collect();
        assert_eq!(xs, [900.0, 3180.0]);
        assert_eq!(s.curves[1].points[0].temperature_k, 311.0);
    }
}
