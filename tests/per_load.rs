//! The per-load criterion judges each row at its two ends and at loads between them no
//! further apart than the weighing error's σ. What lies between two judged loads is
//! covered: a load there is no worse than the worse of its two judged neighbours.
//!
//! Why it holds: the scale reads (1 + ε) × the true mass, ε ~ normal(0, σ), so the
//! share over the limit at a measured weight W is the share at true mass averaged over
//! a normal of width σ·W about W/(1 + ε) — a smoothing wider than the spacing — and the
//! share at true mass falls from over-braked light loads and rises towards under-braked
//! heavy ones, so across a row it is falling, rising or U-shaped, never peaked inside.
//! The tests measure it on the solver's rigs (rigs far from passing, so the shares are
//! large and their shape shows) with common random numbers for every load of a row.
//!
//! `cargo test --release --test per_load -- --ignored --nocapture` measures every
//! solver row at every temperature at quarter spacings (docs/model.md §5 quotes it).

use retrorig::data::{Dataset, LoadCriterion};
use retrorig::model::descent::{Conditions, SlopeForm};
use retrorig::montecarlo::engine::{simulate, RunPlan};
use retrorig::montecarlo::sampling::SamplingDesign;
use retrorig::solver::{solve, RiggingRow};
use retrorig::verdict::validate::{load_scenario, row_loads, row_scenario, row_seed, RowLoad};

const CASES: u64 = 65_536;

/// The share of landings above 3.5 m/s for a load weighed at `kg` on `row`'s rig at
/// `t` K, on the row's stream (the same numbers for every load of the row).
fn share(data: &Dataset, row: &RiggingRow, kg: f64, t: f64) -> f64 {
    let env = &data.catalogue.system().environment;
    let s = load_scenario(&row_scenario(&data.scenario, row, env), RowLoad::At(kg));
    let cond = Conditions::new(t, &s.temperature_model, SlopeForm::Corrected);
    let plan = RunPlan::new(CASES, row_seed(11, row, t), SamplingDesign::Random);
    let stats = simulate(&s, &cond, &plan, &[3.5]);
    stats.above[0] as f64 / stats.cases as f64
}

/// The largest excess, in standard errors and in fraction points, of a load between
/// two judged neighbours over the worse of them, for rows `step` apart at `temps`,
/// `between` points in each interval.
fn worst_between(step: usize, temps: &[f64], between: usize) -> (f64, f64, String) {
    let data = Dataset::embedded().expect("embedded data");
    let env = &data.catalogue.system().environment;
    let tables = solve(&data.catalogue, 900.0).expect("solves");
    let mut worst = (f64::NEG_INFINITY, f64::NEG_INFINITY, String::new());
    for row in tables.rigging_rows.iter().step_by(step) {
        let loads: Vec<f64> = row_loads(row, env, LoadCriterion::Each)
            .iter()
            .filter_map(|l| l.kg())
            .collect();
        assert!(loads.len() >= 2, "{}–{} kg", row.from_kg, row.to_kg);
        for &t in temps {
            let at: Vec<f64> = loads.iter().map(|&kg| share(&data, row, kg, t)).collect();
            for (i, w) in loads.windows(2).enumerate() {
                let bound = at[i].max(at[i + 1]);
                for k in 1..=between {
                    let kg = w[0] + (w[1] - w[0]) * k as f64 / (between + 1) as f64;
                    let p = share(&data, row, kg, t);
                    // The standard error of the difference as if the two were
                    // independent (they share their numbers, so it is smaller).
                    let se = ((p * (1.0 - p) + bound * (1.0 - bound)) / CASES as f64)
                        .sqrt()
                        .max(1.0 / CASES as f64);
                    let z = (p - bound) / se;
                    if z > worst.0 {
                        worst = (
                            z,
                            p - bound,
                            format!(
                                "{kg:.1} kg at {t} K: {p:.5} against {bound:.5} ({}–{} kg)",
                                row.from_kg, row.to_kg
                            ),
                        );
                    }
                }
            }
        }
    }
    worst
}

#[test]
fn a_load_between_two_judged_loads_is_no_worse_than_the_worse_of_them() {
    let (z, points, at) = worst_between(9, &[233.0, 311.0], 1);
    eprintln!("largest excess over the worse neighbour: {z:.2} se ({points:.5}), {at}");
    assert!(z <= 4.0, "{z:.2} standard errors: {at}");
}

#[test]
#[ignore = "a measurement of every solver row (a minute): run with --ignored"]
fn every_solver_row_at_every_temperature_at_quarter_spacings() {
    let temps = [233.0, 250.0, 260.0, 288.0, 311.0];
    let (z, points, at) = worst_between(1, &temps, 3);
    eprintln!("largest excess over the worse neighbour: {z:.2} se ({points:.5}), {at}");
    assert!(z <= 4.5, "{z:.2} standard errors: {at}");
}
