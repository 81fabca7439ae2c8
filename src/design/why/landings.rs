//! The rig landed again on a stream of the diagnosis's own: sums over the landings and
//! over those above the limit, the modes among these, and the share above the limit
//! at one temperature ([`exceedance`]).

use rayon::prelude::*;

use crate::data::Dataset;
use crate::design::held_back::{Exceedance, FailureMode, ModeShare};
use crate::model::descent::{Conditions, Landing};
use crate::montecarlo::engine::{for_each_case, RunPlan, CHUNK};
use crate::montecarlo::sampling::{LhsBuffer, Sample, N_VARS};
use crate::montecarlo::streams::Stream;
use crate::solver::RiggingRow;
use crate::verdict::validate::{load_scenario, row_scenario, row_seed, RowLoad, ValidationPlan};

/// The diagnosis's master seed for a chart seeded with `seed`: neither the chart's
/// nor the search's stream.
pub fn why_seed(seed: u64) -> u64 {
    Stream::Why.seed(seed)
}

/// Cases landed at an end of the temperature range, and for each primary family at
/// each temperature: a share of 1 % is known to about 0.08 points (one standard
/// error) and its some 160 exceeding landings split into modes; no shifts are drawn
/// from them.
pub const BALANCE_CASES: u64 = 2 * CHUNK as u64;

/// Sums of the sampled variables (and their squares) over some landings: all, and
/// those above the limit, with the failure modes of these.
#[derive(Debug, Clone)]
pub(super) struct LandingSums {
    pub(super) n: u64,
    pub(super) sum: [f64; N_VARS],
    pub(super) sq: [f64; N_VARS],
    pub(super) k: u64,
    pub(super) ksum: [f64; N_VARS],
    pub(super) ksq: [f64; N_VARS],
    pub(super) modes: [u64; 4],
}

impl LandingSums {
    pub(super) fn zero() -> LandingSums {
        LandingSums {
            n: 0,
            sum: [0.0; N_VARS],
            sq: [0.0; N_VARS],
            k: 0,
            ksum: [0.0; N_VARS],
            ksq: [0.0; N_VARS],
            modes: [0; 4],
        }
    }

    fn add_case(&mut self, s: &Sample, l: &Landing, limit: f64) {
        self.n += 1;
        for (i, &x) in s.0.iter().enumerate() {
            self.sum[i] += x;
            self.sq[i] += x * x;
        }
        if l.vi > limit {
            self.k += 1;
            for (i, &x) in s.0.iter().enumerate() {
                self.ksum[i] += x;
                self.ksq[i] += x * x;
            }
            let m = FailureMode::of(l, limit);
            if let Some(j) = FailureMode::ALL.iter().position(|&x| x == m) {
                self.modes[j] += 1;
            }
        }
    }

    fn add(mut self, o: &LandingSums) -> LandingSums {
        self.n += o.n;
        self.k += o.k;
        for i in 0..N_VARS {
            self.sum[i] += o.sum[i];
            self.sq[i] += o.sq[i];
            self.ksum[i] += o.ksum[i];
            self.ksq[i] += o.ksq[i];
        }
        for (a, b) in self.modes.iter_mut().zip(&o.modes) {
            *a += b;
        }
        self
    }
}

/// The sums of `cases` landings of `rig` at `temperature_k` for `load` (one load, or
/// loads uniform over the row) against `limit_mps` on the
/// stream `master` (mixed with the rig and temperature), with `plan`'s sampling and
/// slope form: chunks in parallel, summed in chunk order, so the same inputs give the
/// same sums whatever the thread count.
#[allow(clippy::too_many_arguments)]
pub(super) fn land(
    data: &Dataset,
    plan: &ValidationPlan,
    rig: &RiggingRow,
    temperature_k: f64,
    load: RowLoad,
    limit_mps: f64,
    cases: u64,
    master: u64,
) -> LandingSums {
    let env = &data.catalogue.system().environment;
    let scenario = load_scenario(&row_scenario(&data.scenario, rig, env), load);
    let cond = Conditions::new(temperature_k, &scenario.temperature_model, plan.slope_form);
    let seed = row_seed(master, rig, temperature_k);
    let run = RunPlan::new(cases, seed, plan.design);
    let chunks = cases.div_ceil(CHUNK as u64);
    let parts: Vec<LandingSums> = (0..chunks)
        .into_par_iter()
        .map(|k| {
            let len = (cases - k * CHUNK as u64).min(CHUNK as u64) as usize;
            let mut buf = LhsBuffer::default();
            let mut s = LandingSums::zero();
            for_each_case(&scenario, &cond, &run, k, len, &mut buf, |x, l| {
                s.add_case(x, l, limit_mps);
            });
            s
        })
        .collect();
    // Summed in chunk order: the same bytes whatever the thread count.
    parts.iter().fold(LandingSums::zero(), LandingSums::add)
}

/// The modes seen among the landings above the limit of `sums`, most common first.
pub(super) fn modes_of(sums: &LandingSums) -> Vec<ModeShare> {
    let mut modes: Vec<ModeShare> = FailureMode::ALL
        .iter()
        .zip(sums.modes)
        .filter(|(_, c)| *c > 0)
        .map(|(&mode, cases)| ModeShare {
            mode,
            cases,
            share: cases as f64 / sums.k as f64,
        })
        .collect();
    modes.sort_by_key(|m| std::cmp::Reverse(m.cases));
    modes
}

/// The share of [`BALANCE_CASES`] landings of `rig` above `limit_mps` at
/// `temperature_k`, on the stream `master`, and how they came about.
pub(super) fn exceedance(
    data: &Dataset,
    plan: &ValidationPlan,
    rig: &RiggingRow,
    temperature_k: f64,
    limit_mps: f64,
    master: u64,
) -> Exceedance {
    let sums = land(
        data,
        plan,
        rig,
        temperature_k,
        RowLoad::Uniform,
        limit_mps,
        BALANCE_CASES,
        master,
    );
    Exceedance::of(temperature_k, limit_mps, sums.n, sums.k, modes_of(&sums))
}
