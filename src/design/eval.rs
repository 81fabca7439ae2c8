//! The search's own Monte Carlo: exceedance counts of a candidate rig at every
//! temperature of the envelope, on random numbers the chart's validation never sees.
//!
//! A candidate is judged on the row's scenario ([`row_scenario`]) with the engine's
//! sampling and landing ([`count_each_case`]) chunk by chunk, so that `n` cases here are
//! exactly the `n` cases [`crate::montecarlo::engine::simulate`] would run with the same seed;
//! only the exceedance of the criteria's limits is counted (the search needs nothing
//! else, and the histograms of a full run would cost more than a small run's landings).
//! Full chunks are kept, so adding cases to an estimate runs only the new ones.
//!
//! **Seeds.** Every candidate of one row and temperature draws the same numbers
//! (common random numbers: differences between candidates are the rig's, not noise).
//! The search's master seed is [`search_seed`] of the chart's seed: an independent
//! domain, so the confirmation by the chart's validation, seeded from the chart's seed,
//! never reuses a number the search chose on.

use crate::data::LoadCriterion;
use crate::data::{Acceptance, Environment};
use crate::model::descent::{Conditions, SlopeForm};
use crate::montecarlo::draws::DrawCache;
use crate::montecarlo::engine::{count_each_case, Counting, RunPlan, CHUNK};
use crate::montecarlo::sampling::{LhsBuffer, SamplingDesign, Scenario, Var};
use crate::montecarlo::streams::Stream;
use crate::solver::RiggingRow;
use crate::verdict::validate::{
    decide, load_scenario, load_seed, row_scenario, row_seed, RowLoad, Verdict,
};

/// The search's master seed for a chart seeded with `seed`.
pub fn search_seed(seed: u64) -> u64 {
    Stream::Search.seed(seed)
}

/// Slices of a row's mass range the counts are also kept in (equal widths, lightest
/// first): the mass is uniform over the row, so the cases of a run of slices are a
/// sample of the same rig on that narrower row. A case is sliced by its *measured*
/// weight (the sample's mass column), not by the true mass it lands
/// ([`Scenario::case`](crate::montecarlo::sampling::Scenario::case) divides by
/// 1 + ε): rows are rigged by what the scale reads, so the cases of a run of slices
/// are the loads the rigger would put on that narrower row, each with its own
/// weighing error.
pub const MASS_SLICES: usize = 16;

/// Cases and cases above each criterion's limit, in all and per mass slice.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Counts {
    /// Cases counted.
    pub cases: u64,
    /// Cases above each criterion's limit.
    pub above: Vec<u64>,
    /// Cases per mass slice.
    pub slice_cases: [u64; MASS_SLICES],
    /// Cases above each criterion's limit (outer) per mass slice (inner).
    pub slice_above: Vec<[u64; MASS_SLICES]>,
}

impl Counts {
    fn zero(criteria: usize) -> Counts {
        Counts {
            above: vec![0; criteria],
            slice_above: vec![[0; MASS_SLICES]; criteria],
            ..Counts::default()
        }
    }

    fn add(&mut self, o: &Counts) {
        self.cases += o.cases;
        for (a, b) in self.above.iter_mut().zip(&o.above) {
            *a += b;
        }
        for (a, b) in self.slice_cases.iter_mut().zip(&o.slice_cases) {
            *a += b;
        }
        for (a, b) in self.slice_above.iter_mut().zip(&o.slice_above) {
            for (x, y) in a.iter_mut().zip(b) {
                *x += y;
            }
        }
    }

    /// The counts of the slices `range` only: (cases, above each limit).
    pub fn slices(&self, range: std::ops::Range<usize>) -> (u64, Vec<u64>) {
        let cases = self.slice_cases[range.clone()].iter().sum();
        let above = self
            .slice_above
            .iter()
            .map(|s| s[range.clone()].iter().sum())
            .collect();
        (cases, above)
    }
}

/// The counts after some cases at one temperature, kept so that more cases can be
/// added without counting the full chunks again.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Tally {
    /// Cases counted.
    pub cases: u64,
    /// Cases above each criterion's limit.
    pub above: Vec<u64>,
    /// Everything counted, also per mass slice.
    pub counts: Counts,
    /// Full chunks counted in `full`.
    full_chunks: u64,
    full: Counts,
    /// Under `acceptance.loads: each`, the counts of the row's lightest and heaviest
    /// load, each on its own stream (empty otherwise).
    pub ends: Vec<EndTally>,
}

impl Tally {
    /// Cases counted in all: the row's loads uniform over it and its ends.
    pub fn total_cases(&self) -> u64 {
        self.cases + self.ends.iter().map(|e| e.cases).sum::<u64>()
    }

    /// The most cases any of its parts was judged on.
    pub fn judged_cases(&self) -> u64 {
        self.ends.iter().map(|e| e.cases).fold(self.cases, u64::max)
    }

    /// Whether its loads uniform over the row count (not where the row is judged load
    /// by load and they were not counted).
    fn uniform_counts(&self) -> bool {
        self.ends.is_empty() || self.cases > 0
    }
}

/// Which parts of a [`Tally`] are brought to more cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parts {
    /// Every part: the loads uniform over the row and, judged load by load, its ends
    /// (what the mass slices are counted by).
    All,
    /// Only the parts whose sequential test is still open (a decided test is done).
    Open,
    /// Judged load by load, the row's ends only (where a rig fails first: what the
    /// screening, refining and the test's first look count); otherwise the loads
    /// uniform over the row.
    Ends,
}

/// The counts of one load (a row's end), kept as a [`Tally`]'s are.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct EndTally {
    /// Cases counted.
    pub cases: u64,
    /// Cases above each criterion's limit.
    pub above: Vec<u64>,
    full_chunks: u64,
    full_cases: u64,
    full_above: Vec<u64>,
}

/// The counts of one rig on one row, by what makes its trial: the row's range (which
/// seeds it), the drag area, each pack's thrust, burn time and tolerance, the probe
/// length and the delay (two rigs equal in these draw and land the same cases).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct RigKey([u64; 11]);

impl RigKey {
    /// The key of `row`.
    pub fn of(row: &RiggingRow) -> RigKey {
        let (p, s) = (&row.primary, &row.sustainer);
        RigKey(
            [
                row.from_kg,
                row.to_kg,
                row.parachutes.drag_area_m2,
                p.thrust_kn,
                p.burn_time_s,
                p.thrust_sigma_frac,
                s.thrust_kn,
                s.burn_time_s,
                s.thrust_sigma_frac,
                row.probe_length_m,
                row.delay_s,
            ]
            .map(f64::to_bits),
        )
    }
}

/// Every rig's counts so far, across the searches of one design: a rig's counts
/// depend only on its [`RigKey`] (the search's stream is seeded by the row's range),
/// so a later search of the same rig on the same row — a budget's design after the
/// free one, a part after its row — continues them instead of counting its cases
/// again. No two searches running at once share a key (they design disjoint mass
/// ranges), so what a search finds here does not depend on the thread count.
///
/// It keeps the chunks' standard draws as well ([`TallyCache::draws`]): the rigs of a
/// row differ in their parameters, not in their streams.
#[derive(Debug, Default)]
pub struct TallyCache {
    tallies: std::sync::Mutex<std::collections::HashMap<RigKey, Vec<Tally>>>,
    draws: DrawCache,
}

impl TallyCache {
    /// The counts of `key`, if any search has made them.
    pub fn get(&self, key: &RigKey) -> Option<Vec<Tally>> {
        self.tallies.lock().ok()?.get(key).cloned()
    }

    /// The chunks' standard draws the searches of this design share.
    pub fn draws(&self) -> &DrawCache {
        &self.draws
    }

    /// Keep `tallies` as the counts of `key` (they only ever grow).
    pub fn put(&self, key: RigKey, tallies: &[Tally]) {
        if let Ok(mut m) = self.tallies.lock() {
            let keep = m.get(&key).is_none_or(|old| {
                old.iter()
                    .zip(tallies)
                    .all(|(a, b)| b.cases >= a.cases && b.total_cases() >= a.total_cases())
            });
            if keep {
                m.insert(key, tallies.to_vec());
            }
        }
    }
}

/// What the search judges a rig on: the base scenario, the envelope, the criteria.
#[derive(Debug, Clone)]
pub struct Judge<'a> {
    /// The data's variables (the row's rig and the envelope are applied to them).
    pub base: &'a Scenario,
    /// The envelope.
    pub environment: &'a Environment,
    /// The criteria.
    pub acceptance: &'a Acceptance,
    /// Sampling design (the chart's).
    pub design: SamplingDesign,
    /// Slope term of eq. 14 (the chart's).
    pub slope_form: SlopeForm,
    /// The search's master seed ([`search_seed`]).
    pub seed: u64,
    /// Error rate of the search's sequential tests (the chart's per-judgement rate:
    /// what passes here is what the confirmation is likely to pass).
    pub error_rate: f64,
    /// The chunks' standard draws kept for the next rig (the same counts with or
    /// without; with them, each row's streams are drawn once for all its rigs).
    pub draws: Option<&'a DrawCache>,
}

/// A row's rig under evaluation: its scenario and its conditions at each temperature.
#[derive(Debug, Clone)]
pub struct Trial {
    scenario: Scenario,
    from_kg: f64,
    to_kg: f64,
    /// (temperature, conditions, seed) per temperature of the envelope.
    temperatures: Vec<(f64, Conditions, u64)>,
    /// Under `acceptance.loads: each`: the scenarios of the row's lightest and
    /// heaviest load, and their seeds per temperature.
    ends: Vec<(RowLoad, Scenario, Vec<u64>)>,
}

impl<'a> Judge<'a> {
    /// How its cases are counted against `limits`.
    fn counting(&self, limits: &[f64]) -> Counting<'a> {
        Counting {
            draws: self.draws,
            top_limit: limits.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        }
    }

    /// The limits counted: one per criterion.
    pub fn limits(&self) -> Vec<f64> {
        self.acceptance
            .criteria
            .iter()
            .map(|c| c.limit_mps)
            .collect()
    }

    /// Whether a rig is judged load by load (`acceptance.loads: each`): then its
    /// search judges the row's two ends, each on its own, beside its loads uniform
    /// over the row (whose mass slices tell where a part of it passes).
    pub fn each_load(&self) -> bool {
        self.acceptance.loads == LoadCriterion::Each
    }

    /// A trial of `row`. The seeds depend on the row's mass range and the temperature
    /// only, so every rig of the same range draws the same numbers.
    pub fn trial(&self, row: &RiggingRow) -> Trial {
        let scenario = row_scenario(self.base, row, self.environment);
        let temps = &self.environment.temperatures_k;
        let ends = if self.each_load() {
            [row.from_kg, row.to_kg]
                .into_iter()
                .map(|kg| {
                    let load = RowLoad::At(kg);
                    let seeds = temps
                        .iter()
                        .map(|&t| load_seed(self.seed, row, load, t))
                        .collect();
                    (load, load_scenario(&scenario, load), seeds)
                })
                .collect()
        } else {
            Vec::new()
        };
        let temperatures = self
            .environment
            .temperatures_k
            .iter()
            .map(|&t| {
                (
                    t,
                    Conditions::new(t, &scenario.temperature_model, self.slope_form),
                    row_seed(self.seed, row, t),
                )
            })
            .collect();
        Trial {
            scenario,
            from_kg: row.from_kg,
            to_kg: row.to_kg,
            temperatures,
            ends,
        }
    }

    /// Bring `tally` (of temperature index `ti` of `trial`) to `cases` cases; fewer
    /// cases than it holds leave it as it is. The counts equal those of
    /// [`crate::montecarlo::engine::simulate`] with the same seed and cases.
    pub fn extend(&self, trial: &Trial, ti: usize, tally: &mut Tally, cases: u64) {
        self.extend_parts(trial, ti, tally, cases, Parts::All);
    }

    /// [`Judge::extend`] of the `parts` of `tally` only.
    pub fn extend_parts(
        &self,
        trial: &Trial,
        ti: usize,
        tally: &mut Tally,
        cases: u64,
        parts: Parts,
    ) {
        let limits = self.limits();
        let open = |n: u64, above: &[u64]| {
            parts != Parts::Open || self.verdict_of(n, above) == Verdict::Undecided
        };
        // Judged load by load, the loads uniform over the row are counted only when
        // asked for in full (their mass slices tell where to cut a row); a test goes
        // on with them only where they were counted.
        let uniform = match parts {
            Parts::Ends => trial.ends.is_empty(),
            Parts::Open => trial.ends.is_empty() || tally.cases > 0,
            Parts::All => true,
        };
        if uniform && open(tally.cases, &tally.above) {
            self.extend_uniform(trial, ti, tally, cases);
        }
        let Some(&(_, cond, _)) = trial.temperatures.get(ti) else {
            return;
        };
        if tally.ends.len() != trial.ends.len() {
            tally.ends = trial
                .ends
                .iter()
                .map(|_| EndTally {
                    above: vec![0; limits.len()],
                    full_above: vec![0; limits.len()],
                    ..EndTally::default()
                })
                .collect();
        }
        let mut buf = LhsBuffer::default();
        for ((_, scenario, seeds), end) in trial.ends.iter().zip(&mut tally.ends) {
            if open(end.cases, &end.above) {
                self.extend_end(scenario, &cond, seeds[ti], &limits, end, cases, &mut buf);
            }
        }
    }

    /// Bring the counts of the loads uniform over the row to `cases`.
    fn extend_uniform(&self, trial: &Trial, ti: usize, tally: &mut Tally, cases: u64) {
        if cases <= tally.cases {
            return;
        }
        let limits = self.limits();
        let Some(&(_, cond, seed)) = trial.temperatures.get(ti) else {
            return;
        };
        if tally.full.above.len() != limits.len() {
            *tally = Tally {
                full: Counts::zero(limits.len()),
                ..Tally::default()
            };
        }
        let plan = RunPlan::new(cases, seed, self.design);
        let (from, width) = (
            trial.from_kg,
            (trial.to_kg - trial.from_kg).max(f64::MIN_POSITIVE),
        );
        let mut buf = LhsBuffer::default();
        let chunk = CHUNK as u64;
        let count = |k: u64, len: usize, buf: &mut LhsBuffer| {
            let mut c = Counts::zero(limits.len());
            let counting = self.counting(&limits);
            count_each_case(
                &trial.scenario,
                &cond,
                &plan,
                k,
                len,
                counting,
                buf,
                |s, l| {
                    // The measured weight, as rows are chosen (see MASS_SLICES).
                    let m = s.0[Var::Mass.index()];
                    let slice =
                        (((m - from) / width * MASS_SLICES as f64) as usize).min(MASS_SLICES - 1);
                    c.cases += 1;
                    c.slice_cases[slice] += 1;
                    for ((a, sa), &lim) in c.above.iter_mut().zip(&mut c.slice_above).zip(&limits) {
                        let over = u64::from(l.vi > lim);
                        *a += over;
                        sa[slice] += over;
                    }
                },
            );
            c
        };
        let full = cases / chunk;
        for k in tally.full_chunks..full {
            let c = count(k, CHUNK, &mut buf);
            tally.full.add(&c);
        }
        tally.full_chunks = tally.full_chunks.max(full);
        let rest = (cases % chunk) as usize;
        let mut total = tally.full.clone();
        if rest > 0 {
            total.add(&count(full, rest, &mut buf));
        }
        tally.cases = total.cases;
        tally.above = total.above.clone();
        tally.counts = total;
    }

    /// Bring the counts `end` of one load (its `scenario` under `cond`, its `seed`)
    /// to `cases`, counting full chunks once as [`Judge::extend`] does.
    #[allow(clippy::too_many_arguments)]
    fn extend_end(
        &self,
        scenario: &Scenario,
        cond: &Conditions,
        seed: u64,
        limits: &[f64],
        end: &mut EndTally,
        cases: u64,
        buf: &mut LhsBuffer,
    ) {
        if cases <= end.cases {
            return;
        }
        let plan = RunPlan::new(cases, seed, self.design);
        let chunk = CHUNK as u64;
        let count = |k: u64, len: usize, buf: &mut LhsBuffer| {
            let mut above = vec![0u64; limits.len()];
            let mut n = 0u64;
            let counting = self.counting(limits);
            count_each_case(scenario, cond, &plan, k, len, counting, buf, |_, l| {
                n += 1;
                for (a, &lim) in above.iter_mut().zip(limits) {
                    *a += u64::from(l.vi > lim);
                }
            });
            (n, above)
        };
        let full = cases / chunk;
        for k in end.full_chunks..full {
            let (n, above) = count(k, CHUNK, buf);
            end.full_cases += n;
            for (a, b) in end.full_above.iter_mut().zip(&above) {
                *a += b;
            }
        }
        end.full_chunks = end.full_chunks.max(full);
        end.cases = end.full_cases;
        end.above = end.full_above.clone();
        let rest = (cases % chunk) as usize;
        if rest > 0 {
            let (n, above) = count(full, rest, buf);
            end.cases += n;
            for (a, b) in end.above.iter_mut().zip(&above) {
                *a += b;
            }
        }
    }

    /// Temperatures of `trial`, K.
    pub fn temperatures(trial: &Trial) -> impl Iterator<Item = f64> + '_ {
        trial.temperatures.iter().map(|(t, _, _)| *t)
    }

    /// The verdict of the criteria on `tally` (judged as the chart judges): of the
    /// loads uniform over the row and, judged load by load, of each of its ends (a
    /// FAIL of any, else an UNDECIDED of any, else PASS).
    pub fn verdict(&self, tally: &Tally) -> Verdict {
        let mut v = if tally.uniform_counts() {
            self.verdict_of(tally.cases, &tally.above)
        } else {
            Verdict::Pass
        };
        for e in &tally.ends {
            v = match (v, self.verdict_of(e.cases, &e.above)) {
                (Verdict::Fail, _) | (_, Verdict::Fail) => Verdict::Fail,
                (Verdict::Undecided, _) | (_, Verdict::Undecided) => Verdict::Undecided,
                _ => Verdict::Pass,
            };
        }
        v
    }

    /// The verdict of the criteria on `above` of `cases`.
    pub fn verdict_of(&self, cases: u64, above: &[u64]) -> Verdict {
        let mut v = Verdict::Pass;
        for (c, &k) in self.acceptance.criteria.iter().zip(above) {
            match decide(c, self.error_rate, cases, k) {
                Verdict::Fail => return Verdict::Fail,
                Verdict::Undecided => v = Verdict::Undecided,
                Verdict::Pass => {}
            }
        }
        v
    }

    /// How far `tally` is over the criteria: the largest estimate minus allowance over
    /// the criteria, in fraction points (negative: under every limit).
    ///
    /// Judged load by load, the largest over the loads uniform over the row and each
    /// of its ends.
    pub fn excess(&self, tally: &Tally) -> f64 {
        let of = |cases: u64, above: &[u64]| {
            let n = cases.max(1) as f64;
            self.acceptance
                .criteria
                .iter()
                .zip(above)
                .map(|(c, &k)| k as f64 / n - c.max_fraction)
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let uniform = if tally.uniform_counts() {
            of(tally.cases, &tally.above)
        } else {
            f64::NEG_INFINITY
        };
        tally
            .ends
            .iter()
            .map(|e| of(e.cases, &e.above))
            .fold(uniform, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::Dataset;
    use crate::montecarlo::engine::simulate;

    /// The search's judge of `data` on the search stream of master seed `seed`.
    fn judge_of(data: &Dataset, seed: u64) -> Judge<'_> {
        let sys = data.catalogue.system();
        Judge {
            base: &data.scenario,
            environment: &sys.environment,
            acceptance: &sys.acceptance,
            design: SamplingDesign::Random,
            slope_form: SlopeForm::Corrected,
            seed: search_seed(seed),
            error_rate: 0.025,
            draws: None,
        }
    }

    #[test]
    fn counts_equal_the_engines_and_grow_without_recounting() {
        let data = Dataset::embedded().expect("embedded data");
        let tables = crate::solver::solve(&data.catalogue, 900.0).expect("solves");
        let judge = judge_of(&data, 7);
        let row = &tables.rigging_rows[0];
        let trial = judge.trial(row);
        let mut tally = Tally::default();
        for cases in [512, 8192, 8192 + 640, 3 * 8192 + 64] {
            judge.extend(&trial, 0, &mut tally, cases);
            let (t, cond, seed) = trial.temperatures[0];
            let plan = RunPlan::new(cases, seed, SamplingDesign::Random);
            let full = simulate(&trial.scenario, &cond, &plan, &judge.limits());
            assert_eq!(tally.above, full.above, "{cases} cases at {t} K");
            assert_eq!(tally.cases, cases);
        }
    }

    #[test]
    fn mass_slices_are_samples_of_the_narrower_row() {
        // The mass is uniform over the row and drawn independently of everything else,
        // so the cases of the lighter half of a row are a sample of the same rig on
        // that half: the two estimates agree within 4 standard errors of their
        // difference.
        let data = Dataset::embedded().expect("embedded data");
        let tables = crate::solver::solve(&data.catalogue, 900.0).expect("solves");
        let judge = judge_of(&data, 3);
        let row = tables.rigging_rows[0].clone();
        let mid = row.from_kg + (row.to_kg - row.from_kg) / 2.0;
        let half = RiggingRow {
            to_kg: mid,
            ..row.clone()
        };
        let last = data.catalogue.system().environment.temperatures_k.len() - 1;
        let (whole, part) = (judge.trial(&row), judge.trial(&half));
        let (mut a, mut b) = (Tally::default(), Tally::default());
        judge.extend(&whole, last, &mut a, 40_000);
        judge.extend(&part, last, &mut b, 20_000);
        assert_eq!(a.counts.slice_cases.iter().sum::<u64>(), a.cases);
        let (n1, k1) = a.counts.slices(0..MASS_SLICES / 2);
        let (n2, k2) = (b.cases, b.above[0]);
        let (p1, p2) = (k1[0] as f64 / n1 as f64, k2 as f64 / n2 as f64);
        let p = (k1[0] + k2) as f64 / (n1 + n2) as f64;
        let se = (p * (1.0 - p) * (1.0 / n1 as f64 + 1.0 / n2 as f64)).sqrt();
        assert!(
            p > 0.01,
            "the row fails at its hot end, so the test has a signal: {p}"
        );
        assert!((p1 - p2).abs() <= 4.0 * se, "{p1} vs {p2} (se {se})");
    }

    #[test]
    fn the_search_draws_other_numbers_than_the_chart() {
        let data = Dataset::embedded().expect("embedded data");
        let tables = crate::solver::solve(&data.catalogue, 900.0).expect("solves");
        let row = &tables.rigging_rows[3];
        for seed in [0, 1, 2, 42, u64::MAX] {
            for t in [233.0, 311.0] {
                let chart = row_seed(seed, row, t);
                let search = row_seed(search_seed(seed), row, t);
                assert_ne!(chart, search, "seed {seed} at {t} K");
                // Nor does the search use the chart stream of a neighbouring seed.
                for other in [seed.wrapping_add(1), seed.wrapping_sub(1)] {
                    assert_ne!(row_seed(other, row, t), search);
                }
            }
        }
        // Different seeds give different first draws: the streams differ, not only
        // their names.
        let (a, b) = (
            row_seed(1, row, 233.0),
            row_seed(search_seed(1), row, 233.0),
        );
        let mut sa = crate::montecarlo::sampling::chunk_rng(a, 0);
        let mut sb = crate::montecarlo::sampling::chunk_rng(b, 0);
        let da: Vec<u64> = (0..8).map(|_| sa.next_u64()).collect();
        let db: Vec<u64> = (0..8).map(|_| sb.next_u64()).collect();
        assert!(da.iter().zip(&db).all(|(x, y)| x != y));
    }
}
