//! How the rig fails at its deciding temperature: [`DIAGNOSIS_CASES`] landings, those
//! above the limit put in their modes, and the variables carrying the exceedance —
//! those whose mean over the exceeding landings is shifted from their mean over all by
//! at least [`MIN_SHIFT_SD`] standard deviations and [`SHIFT_SE`] standard errors.

use super::landings::{land, modes_of, why_seed, LandingSums};
use crate::data::Dataset;
use crate::design::held_back::{Failure, Shift};
use crate::montecarlo::engine::CHUNK;
use crate::montecarlo::sampling::Var;
use crate::solver::RiggingRow;
use crate::verdict::validate::{RowLoad, ValidationPlan};

/// Cases landed for a diagnosis: at a share of 1 % above the limit, some 650
/// exceeding landings, whose mean shift is known to about 0.04 standard deviations.
pub const DIAGNOSIS_CASES: u64 = 8 * CHUNK as u64;

/// Smallest shift listed, standard deviations of the variable.
pub const MIN_SHIFT_SD: f64 = 0.1;

/// Standard errors a listed shift lies from zero (15 variables a row: at 4 a variable
/// that carries nothing is listed about once in 2,000 rows).
pub const SHIFT_SE: f64 = 4.0;

/// Most variables listed.
const MAX_SHIFTS: usize = 5;

/// The shifts of `sums` that are listed (see the module documentation), largest
/// first.
fn shifts(sums: &LandingSums) -> Vec<Shift> {
    let (n, k) = (sums.n as f64, sums.k as f64);
    if sums.k < 2 || sums.n <= sums.k {
        return Vec::new();
    }
    let var = |sum: f64, sq: f64, m: f64| ((sq - sum * sum / m) / (m - 1.0)).max(0.0);
    let mut out: Vec<Shift> = Var::ALL
        .iter()
        .filter_map(|&v| {
            let i = v.index();
            let sd = var(sums.sum[i], sums.sq[i], n).sqrt();
            // A variable held fixed in this row (or all but fixed) carries nothing.
            if sd.is_nan() || sd <= 1e-12 * (sums.sum[i] / n).abs().max(1e-300) {
                return None;
            }
            let sd_k = var(sums.ksum[i], sums.ksq[i], k).sqrt();
            let shift = (sums.ksum[i] / k - sums.sum[i] / n) / sd;
            let se = sd_k / sd * (1.0 / k - 1.0 / n).max(0.0).sqrt();
            (shift.abs() >= MIN_SHIFT_SD && shift.abs() >= SHIFT_SE * se).then_some(Shift {
                variable: v.key(),
                symbol: v.symbol(),
                shift_sd: shift,
                standard_error_sd: se,
            })
        })
        .collect();
    out.sort_by(|a, b| {
        b.shift_sd
            .abs()
            .total_cmp(&a.shift_sd.abs())
            .then(a.variable.cmp(b.variable))
    });
    out.truncate(MAX_SHIFTS);
    out
}

/// How `rig` fails at `temperature_k` against the limit `limit_mps`: [`DIAGNOSIS_CASES`]
/// landings on the diagnosis's stream of `plan`'s seed, with `plan`'s sampling and
/// slope form. The same inputs give the same figures whatever the thread count.
///
/// `at` is the deciding temperature and, where the row is judged load by load, the
/// load that decided it (its measured weight, kg): the landings are of that load.
pub fn failure(
    data: &Dataset,
    plan: &ValidationPlan,
    rig: &RiggingRow,
    at: (f64, Option<f64>),
    limit_mps: f64,
) -> Failure {
    let (temperature_k, load_kg) = at;
    let load = load_kg.map_or(RowLoad::Uniform, RowLoad::At);
    let sums = land(
        data,
        plan,
        rig,
        temperature_k,
        load,
        limit_mps,
        DIAGNOSIS_CASES,
        why_seed(plan.seed),
    );
    let modes = modes_of(&sums);
    Failure {
        temperature_k,
        load_kg,
        limit_mps,
        cases: sums.n,
        exceeding: sums.k,
        mode: modes.first().map(|m| m.mode),
        shifts: shifts(&sums),
        modes,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::montecarlo::sampling::N_VARS;

    fn sums_of(rows: &[([f64; N_VARS], bool)]) -> LandingSums {
        let mut s = LandingSums::zero();
        for (x, above) in rows {
            s.n += 1;
            for (i, &v) in x.iter().enumerate() {
                s.sum[i] += v;
                s.sq[i] += v * v;
                if *above {
                    s.ksum[i] += v;
                    s.ksq[i] += v * v;
                }
            }
            s.k += u64::from(*above);
        }
        s
    }

    #[test]
    fn the_shift_names_the_variable_that_decides_the_exceedance() {
        // Mass uniform over 0..1 exceeds when below 0.1: the exceeding mean is 0.05,
        // the mean 0.5, the sd 1/√12, so the shift is −0.45·√12 = −1.559 sd; the other
        // variables, independent of the outcome, are not listed.
        let n = 20_000;
        let mut rows = Vec::with_capacity(n);
        for i in 0..n {
            let u = (i as f64 + 0.5) / n as f64;
            let mut x = [1.0; N_VARS];
            x[Var::Mass.index()] = u;
            // An unrelated variable: a fixed permutation of the grid.
            x[Var::DragArea.index()] = ((i * 7919) % n) as f64 / n as f64;
            rows.push((x, u < 0.1));
        }
        let s = shifts(&sums_of(&rows));
        assert_eq!(s.len(), 1, "{s:?}");
        assert_eq!(s[0].variable, "mass_kg");
        assert!((s[0].shift_sd + 0.45 * 12f64.sqrt()).abs() < 0.01, "{s:?}");
        assert_eq!(s[0].words(), "lighter loads (M −1.56 sd)");
    }
}
