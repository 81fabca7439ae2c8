//! The loads a row is judged for: under `acceptance.loads: each` (the default) its
//! two ends and points between no further apart than the weighing error's σ, each
//! judged on its own; under `uniform` (the report's) one judgement of loads uniform
//! over the row. docs/model.md §5 gives the rule and the measurement behind it.

use super::*;
use crate::data::{LoadCriterion, DEFAULT_WEIGHING_SD_REL};
use crate::montecarlo::rng::mix64;

/// One load a row is judged for.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RowLoad {
    /// Loads uniform over the row (the report's criterion).
    Uniform,
    /// One load, weighed at this measured weight, kg.
    At(f64),
}

impl RowLoad {
    /// The measured weight, kg; `None` for loads uniform over the row.
    pub fn kg(self) -> Option<f64> {
        match self {
            RowLoad::Uniform => None,
            RowLoad::At(kg) => Some(kg),
        }
    }
}

/// The largest spacing of the loads judged, relative to the lighter end of the row:
/// the weighing error's σ (a scale that reads within σ cannot tell loads closer than
/// that apart), or with an exact scale the embedded data's σ.
pub fn load_spacing_rel(env: &Environment) -> f64 {
    if env.weighing_sd_rel > 0.0 {
        env.weighing_sd_rel
    } else {
        DEFAULT_WEIGHING_SD_REL
    }
}

/// The loads `row` is judged for under `criterion`: for [`LoadCriterion::Each`] the
/// two ends and evenly spaced points between, no two neighbours further apart than
/// [`load_spacing_rel`] × the row's lightest load; for
/// [`LoadCriterion::Uniform`] the one judgement of loads uniform over the row.
pub fn row_loads(row: &RiggingRow, env: &Environment, criterion: LoadCriterion) -> Vec<RowLoad> {
    let (from, to) = (row.from_kg, row.to_kg);
    match criterion {
        LoadCriterion::Uniform => vec![RowLoad::Uniform],
        LoadCriterion::Each => {
            if to <= from || to.is_nan() {
                return vec![RowLoad::At(from)];
            }
            let step = load_spacing_rel(env) * from;
            // Whole intervals; the float guard keeps a row exactly k steps wide at k.
            let n = ((to - from) / step * (1.0 - 1e-12)).ceil().max(1.0) as usize;
            (0..=n)
                .map(|i| match i {
                    0 => RowLoad::At(from),
                    _ if i == n => RowLoad::At(to),
                    _ => RowLoad::At(from + (to - from) * i as f64 / n as f64),
                })
                .collect()
        }
    }
}

/// How many loads the rows of `rows` are judged for in all.
pub fn loads_judged(rows: &[RiggingRow], env: &Environment, criterion: LoadCriterion) -> usize {
    rows.iter()
        .map(|r| row_loads(r, env, criterion).len())
        .sum()
}

/// The scenario of one load of a row: the row's own scenario with the measured weight
/// `load` (the true mass still measured ÷ (1 + ε)).
pub fn load_scenario(row_scenario: &Scenario, load: RowLoad) -> Scenario {
    let mut s = row_scenario.clone();
    if let RowLoad::At(kg) = load {
        s.set_dist(Var::Mass, Dist::Uniform { min: kg, max: kg });
    }
    s
}

/// The seed of one load of a row at one temperature: the row's own ([`row_seed`]) for
/// loads uniform over it, so the report's criterion draws exactly what it always drew;
/// for one load, mixed with its weight, so each load has its own stream and a row
/// whose ends a catalogue change leaves alone keeps them.
pub fn load_seed(seed: u64, row: &RiggingRow, load: RowLoad, temperature_k: f64) -> u64 {
    let base = row_seed(seed, row, temperature_k);
    match load {
        RowLoad::Uniform => base,
        RowLoad::At(kg) => mix64(base ^ mix64((kg * 1000.0).round() as i64 as u64 ^ 0x6C6F_6164)),
    }
}

/// One load's judgements at one temperature.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoadResult {
    /// The measured weight, kg.
    pub load_kg: f64,
    /// The plain cases run for it.
    pub cases: u64,
    /// Its judgements, one per criterion.
    pub judgements: Vec<Judgement>,
}

/// How bad a set of judgements is, to pick the load that decides a temperature: a
/// FAIL before an UNDECIDED before a PASS, then the figure its verdict rests on as a
/// share of the limit (a FAIL's lower bound, otherwise the upper bound, or the
/// estimate where the criterion is judged on it).
pub(super) fn severity(judgements: &[Judgement]) -> (u8, f64) {
    let rank = |v: Verdict| match v {
        Verdict::Fail => 2,
        Verdict::Undecided => 1,
        Verdict::Pass => 0,
    };
    let worst = judgements
        .iter()
        .map(|j| rank(j.verdict))
        .max()
        .unwrap_or(0);
    let figure = judgements
        .iter()
        .filter(|j| rank(j.verdict) == worst)
        .map(|j| j.share_of_limit(j.verdict))
        .fold(f64::NEG_INFINITY, f64::max);
    (worst, figure)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::Dataset;

    fn env(sd: f64) -> Environment {
        let mut e = Dataset::embedded()
            .unwrap()
            .catalogue
            .system()
            .environment
            .clone();
        e.weighing_sd_rel = sd;
        e
    }

    fn row(from: f64, to: f64) -> RiggingRow {
        let data = Dataset::embedded().unwrap();
        let tables = crate::solver::solve(&data.catalogue, 900.0).unwrap();
        RiggingRow {
            from_kg: from,
            to_kg: to,
            ..tables.rigging_rows[0].clone()
        }
    }

    #[test]
    fn every_load_is_within_half_a_spacing_of_a_judged_one_and_the_ends_are_judged() {
        let e = env(0.005);
        for (from, to) in [
            (900.0, 947.0),
            (15_335.0, 16_173.0),
            (1000.0, 1000.0),
            (1000.0, 1005.0),
        ] {
            let loads: Vec<f64> = row_loads(&row(from, to), &e, LoadCriterion::Each)
                .iter()
                .map(|l| l.kg().unwrap())
                .collect();
            assert_eq!(loads[0], from);
            assert_eq!(*loads.last().unwrap(), to);
            assert!(loads.windows(2).all(|w| w[1] > w[0]), "{loads:?}");
            let step = 0.005 * from;
            assert!(
                loads.windows(2).all(|w| w[1] - w[0] <= step * (1.0 + 1e-9)),
                "{from}–{to}: {loads:?}"
            );
            // No more points than the spacing needs.
            let needed = ((to - from) / step).ceil().max(1.0) as usize + 1;
            assert!(loads.len() <= needed.max(1), "{loads:?}");
        }
        // A row exactly one spacing wide is judged at its two ends.
        assert_eq!(
            row_loads(&row(1000.0, 1005.0), &e, LoadCriterion::Each).len(),
            2
        );
        // The report's criterion is one judgement of the whole row.
        assert_eq!(
            row_loads(&row(900.0, 947.0), &e, LoadCriterion::Uniform),
            vec![RowLoad::Uniform]
        );
        // An exact scale still judges points between the ends.
        assert!(row_loads(&row(900.0, 947.0), &env(0.0), LoadCriterion::Each).len() > 2);
    }

    #[test]
    fn each_load_has_its_own_stream_and_the_row_keeps_its_own() {
        let r = row(900.0, 947.0);
        assert_eq!(
            load_seed(7, &r, RowLoad::Uniform, 233.0),
            row_seed(7, &r, 233.0)
        );
        let a = load_seed(7, &r, RowLoad::At(900.0), 233.0);
        let b = load_seed(7, &r, RowLoad::At(905.875), 233.0);
        assert_ne!(a, b);
        assert_ne!(a, row_seed(7, &r, 233.0));
        assert_ne!(a, load_seed(7, &r, RowLoad::At(900.0), 311.0));
    }
}
