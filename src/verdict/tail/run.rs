//! The run driver: the pilot, the replayed first look and the weighted waves, unit by
//! unit in parallel and folded in unit order.

use rayon::prelude::*;

use crate::model::descent::BATCH;
use crate::montecarlo::engine::CHUNK;
use crate::montecarlo::rng::Streams;
use crate::montecarlo::sampling::{
    chunk_rng, fill_column, for_each_batch, Dist, LhsBuffer, SampleBatch, SamplingDesign, Scenario,
    Var, N_VARS,
};
use crate::montecarlo::streams::Stream;
use crate::verdict::decide::{round_to_grid, Bounded, BoundedSequential, Decision, Segment};

use super::proposal::{fit, resample, Mixture, Point};
use super::scores::from_z;
use super::*;

/// What one chunk returns: cases, exceedances, the weights of the weighted ones, and
/// (up to [`POINTS_PER_CHUNK`]) the exceedance points.
pub(super) struct ChunkOut {
    pub(super) cases: u64,
    pub(super) exceeded: u64,
    pub(super) weights: Vec<f64>,
    pub(super) points: Vec<Point>,
}

impl ChunkOut {
    pub(super) fn new(cases: usize) -> ChunkOut {
        ChunkOut {
            cases: cases as u64,
            exceeded: 0,
            weights: Vec::new(),
            points: Vec::new(),
        }
    }

    /// Scale the kept points' ω so that they stand for all the chunk's exceedances.
    pub(super) fn finish(mut self) -> ChunkOut {
        let kept = self.points.len() as f64;
        let total: f64 = if self.weights.is_empty() {
            self.exceeded as f64
        } else {
            self.weights.iter().sum()
        };
        let held: f64 = self.points.iter().map(|p| p.w).sum();
        if kept > 0.0 && held > 0.0 {
            let k = total / held;
            for p in &mut self.points {
                p.w *= k;
            }
        }
        self
    }
}

/// A worker's buffers.
pub(super) struct Work {
    pub(super) batch: Box<SampleBatch>,
    /// The engine's sampling buffer (empty: plain waves sample at random).
    pub(super) lhs: LhsBuffer,
    /// The normal scores of the batch's cases (weighted waves).
    pub(super) z: Box<[[f64; BATCH]; N_VARS]>,
    pub(super) weight: [f64; BATCH],
}

impl Work {
    pub(super) fn new() -> Work {
        Work {
            batch: Box::default(),
            lhs: LhsBuffer::default(),
            z: Box::new([[0.0; BATCH]; N_VARS]),
            weight: [0.0; BATCH],
        }
    }
}

/// One decision or estimate in progress.
pub(super) struct Run<'a, E> {
    pub(super) scenario: &'a Scenario,
    pub(super) exceeds: &'a E,
    pub(super) dists: [Dist; N_VARS],
    pub(super) pilot_seed: u64,
    pub(super) is_seed: u64,
    pub(super) pilot_units: u64,
    pub(super) is_units: u64,
    pub(super) test: BoundedSequential,
    /// Exceedance points of the pilot and the weighted waves (thinned to at most
    /// [`MAX_FIT_POINTS`]).
    pub(super) points: Vec<Point>,
    /// The first look's nearest non-exceeding cases ([`Run::replay`]): aim points
    /// while the exceedances are fewer than [`ELITE_POINTS`].
    pub(super) near: Vec<Point>,
    /// Pilot cases of this run (plain, the caller's excluded) and their exceedances.
    pub(super) pilot: Segment,
    pub(super) mixture: Option<Mixture>,
    /// Weighted waves run.
    pub(super) waves: u64,
    /// The decision at the last look.
    pub(super) last: Decision,
    /// Σ over waves of n·(sample variance): for the standard error.
    pub(super) var_sum: f64,
}

impl<'a, E: Exceeds> Run<'a, E> {
    pub(super) fn new(
        scenario: &'a Scenario,
        exceeds: &'a E,
        seed: u64,
        test: BoundedSequential,
    ) -> Self {
        let dists: [Dist; N_VARS] = std::array::from_fn(|j| scenario.dist(Var::ALL[j]));
        Run {
            scenario,
            exceeds,
            dists,
            pilot_seed: Stream::TailPilot.seed(seed),
            is_seed: Stream::TailImportance.seed(seed),
            pilot_units: 0,
            is_units: 0,
            test,
            points: Vec::new(),
            near: Vec::new(),
            pilot: Segment {
                cases: 0,
                exceeded: 0,
            },
            mixture: None,
            waves: 0,
            last: Decision::Continue,
            var_sum: 0.0,
        }
    }

    /// Run until `max_cases` (all cases of the test) or, if `stop`, a decision.
    pub(super) fn go(&mut self, max_cases: u64, stop: bool) {
        // The decision of the last look (each push returns it).
        let done = |d: Decision| stop && d != Decision::Continue;
        // The pilot: plain cases until enough exceedances are seen.
        while !done(self.last)
            && self.test.cases() < max_cases
            && self.points.len() + self.near.len() < PILOT_POINTS
            && self.pilot_units < MAX_PILOT_UNITS
        {
            let n = (max_cases - self.test.cases()).min(FIRST_WAVE);
            self.plain_wave(n, stop);
        }
        self.mixture = self.fit();
        while self.mixture.is_some() && !done(self.last) && self.test.cases() < max_cases {
            // Waves of two units (both cores busy), then a quarter of the weighted
            // cases so far.
            let units = (self.is_units / 4).max(2);
            let n = (max_cases - self.test.cases()).min(units * UNIT as u64);
            let beta = if self.current_estimate() > self.test.limit {
                BETA_FAIL
            } else {
                BETA_PASS
            };
            let Some(prop) = self.mixture.as_ref().map(|m| m.with_beta(beta)) else {
                break;
            };
            self.weighted_wave(&prop, n, stop);
            // The proposal refitted to everything seen so far after each of the first
            // four waves (each brings hundreds of exceedances, and the fit gains most
            // from its first few hundred points), then after the eighth, sixteenth, …
            // (a fit costs like a few thousand cases).
            self.waves += 1;
            if self.waves <= 4 || self.waves.is_power_of_two() {
                if let Some(m) = self.fit() {
                    self.mixture = Some(m);
                }
            }
            if self.weighting_does_not_pay() {
                self.mixture = None;
            }
        }
        // No tail seen to aim at, or aiming did not pay: plain cases to the end.
        while !done(self.last) && self.test.cases() < max_cases {
            let n = (max_cases - self.test.cases()).min(16 * UNIT as u64);
            self.plain_wave(n, stop);
        }
    }

    /// The proposal fitted to the exceedances seen, and while they are fewer than
    /// [`ELITE_POINTS`] to the first look's nearest cases too.
    pub(super) fn fit(&self) -> Option<Mixture> {
        if self.points.len() >= ELITE_POINTS || self.near.is_empty() {
            return fit(&self.points, BETA_PASS);
        }
        let mut aim = self.points.clone();
        aim.extend_from_slice(&self.near);
        fit(&aim, BETA_PASS)
    }

    /// After four weighted waves (the first proposals refitted after each): whether
    /// the weighted cases' variance is above [`GIVE_UP_VARIANCE`] of a plain case's at
    /// the estimate (the components missed the tail, and the defensive share alone
    /// samples it, at a weight up to 1/(1 − β)).
    /// It reads only cases already run, so the choice it makes stays predictable.
    pub(super) fn weighting_does_not_pay(&self) -> bool {
        let n = self.test.bounded_cases();
        if self.waves < 4 || n == 0 {
            return false;
        }
        let p = self.test.bounded_estimate().clamp(0.0, 1.0);
        let var = self.var_sum / n as f64;
        var > GIVE_UP_VARIANCE * p * (1.0 - p)
    }

    pub(super) fn current_estimate(&self) -> f64 {
        if self.test.bounded_cases() > 0 {
            self.test.bounded_estimate()
        } else {
            self.test.estimate()
        }
    }

    /// The exceedance points of the caller's plain cases: the first `cases` of the
    /// random-sampling run seeded with `seed` (the engine's chunks), drawn again and
    /// landed again; and, while they are fewer than [`ELITE_POINTS`], the cases that
    /// came nearest to exceeding, as many as make up the number (the cross-entropy
    /// method's elite: aimed at, they put the first weighted wave's cases at the edge of
    /// the tail, whose exceedances then aim the next). They are observations the test
    /// has already counted, so they are not pushed; they only aim the proposal (which
    /// stays a function of the past).
    pub(super) fn replay(&mut self, seed: u64, cases: u64) {
        let mut buf = LhsBuffer::default();
        let chunk = CHUNK as u64;
        let (scenario, exceeds, dists) = (self.scenario, self.exceeds, &self.dists);
        let (points, near) = (&mut self.points, &mut self.near);
        // The nearest non-exceeding cases: at most 2·ELITE_POINTS held, cut back to the
        // ELITE_POINTS nearest whenever full.
        let mut candidates: Vec<(f64, Point)> = Vec::with_capacity(2 * ELITE_POINTS);
        // The margin a candidate must beat: the last kept one's after a cut.
        let mut floor = f64::NEG_INFINITY;
        let by_margin = |c: &mut Vec<(f64, Point)>, floor: &mut f64| {
            c.sort_by(|a, b| b.0.total_cmp(&a.0));
            c.truncate(ELITE_POINTS);
            if c.len() == ELITE_POINTS {
                *floor = c[ELITE_POINTS - 1].0;
            }
        };
        for k in 0..cases.div_ceil(chunk) {
            let len = (cases - k * chunk).min(chunk) as usize;
            plain_margins(scenario, exceeds, seed, k, len, &mut buf, |b, i, m| {
                if m > 0.0 {
                    if points.len() < MAX_FIT_POINTS {
                        points.push(Point::plain(dists, b, i));
                    }
                } else if m > floor {
                    candidates.push((m, Point::plain(dists, b, i)));
                    if candidates.len() == 2 * ELITE_POINTS {
                        by_margin(&mut candidates, &mut floor);
                    }
                }
            });
        }
        by_margin(&mut candidates, &mut floor);
        let wanted = ELITE_POINTS.saturating_sub(points.len());
        near.extend(candidates.into_iter().take(wanted).map(|(_, p)| p));
    }

    /// Keep at most [`MAX_FIT_POINTS`] points: when over, [`resample`] them to half
    /// that many.
    pub(super) fn thin_points(&mut self) {
        if self.points.len() > MAX_FIT_POINTS {
            self.points = resample(&self.points, MAX_FIT_POINTS / 2);
        }
    }

    /// `n` plain cases on the pilot stream, each unit pushed as a segment of its own
    /// in unit order (a look after each); with `stop`, the units after the one that
    /// decided are not counted (their cases were drawn on the other cores only).
    pub(super) fn plain_wave(&mut self, n: u64, stop: bool) {
        let first = self.pilot_units;
        let (scenario, exceeds, dists) = (self.scenario, self.exceeds, &self.dists);
        let seed = self.pilot_seed;
        let (units, outs) = run_units(n, |w, k, len| {
            let chunk = StreamChunk {
                seed,
                index: first + k,
                len,
            };
            plain_chunk(scenario, exceeds, dists, chunk, w)
        });
        self.pilot_units += units;
        for out in outs {
            let seg = Segment {
                cases: out.cases,
                exceeded: out.exceeded,
            };
            self.points.extend(out.points);
            self.pilot.cases += seg.cases;
            self.pilot.exceeded += seg.exceeded;
            self.last = self.test.push_plain(seg);
            if stop && self.last != Decision::Continue {
                break;
            }
        }
        self.thin_points();
    }

    /// `n` cases drawn from `prop`, each unit pushed as a bounded group of its own in
    /// unit order (a look after each); with `stop`, the units after the one that
    /// decided are not counted.
    pub(super) fn weighted_wave(&mut self, prop: &Mixture, n: u64, stop: bool) {
        let first = self.is_units;
        let (scenario, exceeds, dists) = (self.scenario, self.exceeds, &self.dists);
        let seed = self.is_seed;
        let (units, outs) = run_units(n, |w, k, len| {
            let chunk = StreamChunk {
                seed,
                index: first + k,
                len,
            };
            weighted_chunk(scenario, exceeds, dists, prop, chunk, w)
        });
        self.is_units += units;
        for out in outs {
            let group = Bounded {
                bound: prop.bound(),
                zeros: out.cases - out.exceeded,
                values: out.weights.iter().map(|&w| (w, 1)).collect(),
            };
            self.points.extend(out.points);
            let cases = group.cases();
            if cases > 1 {
                let mean = group.sum() / cases as f64;
                let var =
                    (group.sum_sq() - cases as f64 * mean * mean).max(0.0) / (cases - 1) as f64;
                self.var_sum += cases as f64 * var;
            }
            // `push_bounded` refuses a bound that is not finite and above the limit, or
            // a value outside [0, bound]. Neither can happen here: the bound is
            // 1/(1 − β) with β one of BETA_PASS, BETA_FAIL in (0, 1), so finite and at
            // least 1, and the test's limit is below 1 (`BoundedSequential::new` refuses
            // any other); every value went through `round_to_grid(bound, ..)`, which
            // returns 0 or a grid level bound·2^(−k/L) in (0, bound].
            self.last = self.test.push_bounded(group).expect(
                "invariant: a weighted wave's group has the bound 1/(1 − β) > 1 > limit \
                 and values rounded to that bound's grid, so push_bounded accepts it",
            );
            if stop && self.last != Decision::Continue {
                break;
            }
        }
        self.thin_points();
    }

    pub(super) fn drivers(&self) -> Vec<Var> {
        self.mixture
            .as_ref()
            .map(Mixture::drivers)
            .unwrap_or_default()
    }

    pub(super) fn decision(&self) -> TailDecision {
        let weighted = self.test.bounded_cases();
        TailDecision {
            decision: self.test.decision(),
            cases: self.test.cases(),
            estimate: self.current_estimate(),
            bounds: [self.test.lower_bound(), self.test.upper_bound()],
            method: if weighted > 0 {
                "defensive importance sampling"
            } else {
                "plain"
            },
            drivers: self.drivers(),
            weighted_cases: weighted,
        }
    }

    pub(super) fn estimate(&self) -> TailEstimate {
        let weighted = self.test.bounded_cases();
        let (estimate, std_error) = if weighted > 0 {
            let n = weighted as f64;
            (
                self.test.bounded_estimate(),
                (self.var_sum / (n * n)).sqrt(),
            )
        } else {
            let p = self.test.estimate();
            let n = self.test.cases().max(1) as f64;
            (p, (p * (1.0 - p) / n).sqrt())
        };
        TailEstimate {
            estimate,
            std_error,
            cases: self.test.cases(),
            weighted_cases: weighted,
            drivers: self.drivers(),
        }
    }
}

/// `n` cases in units of [`UNIT`], unit `k` (from 0) run by `f(work, k, len)` on
/// any thread of the pool; the outputs in unit order, whatever the thread count.
pub(super) fn run_units(
    n: u64,
    f: impl Fn(&mut Work, u64, usize) -> ChunkOut + Sync,
) -> (u64, Vec<ChunkOut>) {
    let units = n.div_ceil(UNIT as u64);
    let outs = (0..units as usize)
        .into_par_iter()
        .with_max_len(1)
        .map_init(Work::new, |w, k| {
            let k = k as u64;
            let len = (n - k * UNIT as u64).min(UNIT as u64) as usize;
            f(w, k, len)
        })
        .collect();
    (units, outs)
}

/// The `len` cases of chunk `chunk` of the plain run seeded `seed`, drawn as the
/// engine draws them ([`for_each_batch`], random sampling): `on(batch, i, margin)` for
/// each.
pub(super) fn plain_margins<E: Exceeds>(
    scenario: &Scenario,
    exceeds: &E,
    seed: u64,
    chunk: u64,
    len: usize,
    buf: &mut LhsBuffer,
    mut on: impl FnMut(&SampleBatch, usize, f64),
) {
    let mut margins = [0.0; BATCH];
    for_each_batch(
        scenario,
        SamplingDesign::Random,
        seed,
        chunk,
        len,
        buf,
        |b| {
            exceeds.margins(scenario, b, &mut margins);
            for (i, &m) in margins.iter().enumerate().take(b.len()) {
                on(b, i, m);
            }
        },
    );
}

/// Which cases a chunk draws: chunk `index` of the stream of `seed`, `len` cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct StreamChunk {
    /// The stream's seed (the pilot's or the weighted cases').
    pub(super) seed: u64,
    /// The chunk's index on that stream.
    pub(super) index: u64,
    /// Cases in the chunk.
    pub(super) len: usize,
}

/// One chunk of plain cases: counts, and the exceedances as points (ω = 1).
pub(super) fn plain_chunk<E: Exceeds>(
    scenario: &Scenario,
    exceeds: &E,
    dists: &[Dist; N_VARS],
    chunk: StreamChunk,
    w: &mut Work,
) -> ChunkOut {
    let StreamChunk {
        seed,
        index: chunk,
        len,
    } = chunk;
    let mut out = ChunkOut::new(len);
    plain_margins(
        scenario,
        exceeds,
        seed,
        chunk,
        len,
        &mut w.lhs,
        |b, i, m| {
            if m > 0.0 {
                out.exceeded += 1;
                if out.points.len() < POINTS_PER_CHUNK {
                    out.points.push(Point::plain(dists, b, i));
                }
            }
        },
    );
    out.finish()
}

/// One chunk of cases from `prop`: cases, the weights of the exceedances, and points.
pub(super) fn weighted_chunk<E: Exceeds>(
    scenario: &Scenario,
    exceeds: &E,
    dists: &[Dist; N_VARS],
    prop: &Mixture,
    chunk: StreamChunk,
    w: &mut Work,
) -> ChunkOut {
    let StreamChunk {
        seed,
        index: chunk,
        len,
    } = chunk;
    let mut rng: Streams = chunk_rng(seed, chunk);
    let mut out = ChunkOut::new(len);
    let live: [bool; N_VARS] = std::array::from_fn(|j| dists[j].sd() > 0.0);
    let mut margins = [0.0; BATCH];
    let mut start = 0;
    while start < len {
        let n = (len - start).min(BATCH);
        // Normal scores from f, column by column (constants at 0).
        for (j, col) in w.z.iter_mut().enumerate() {
            if live[j] {
                rng.fill_normal(&mut col[..n], 0.0, 1.0);
            } else {
                col[..n].fill(0.0);
            }
        }
        // Each case's component, its shift, and its likelihood ratio.
        for i in 0..n {
            let mut z: [f64; N_VARS] = std::array::from_fn(|j| w.z[j][i]);
            if let Some(k) = prop.component(rng.uniform()) {
                prop.components[k].draw(&mut z);
                for (col, x) in w.z.iter_mut().zip(&z) {
                    col[i] = *x;
                }
            }
            w.weight[i] = prop.ratio(&z);
        }
        let b = &mut *w.batch;
        for (j, col) in b.columns.iter_mut().enumerate() {
            if live[j] {
                for (x, &z) in col[..n].iter_mut().zip(&w.z[j][..n]) {
                    *x = from_z(&dists[j], z);
                }
            } else {
                fill_column(Var::ALL[j], &dists[j], &mut rng, &mut col[..n]);
            }
        }
        b.len = n;
        exceeds.margins(scenario, b, &mut margins);
        for (i, &m) in margins.iter().enumerate().take(n) {
            if m > 0.0 {
                out.exceeded += 1;
                // Rounded at random onto the test's grid (mean kept exactly).
                out.weights
                    .push(round_to_grid(prop.bound(), w.weight[i], rng.uniform()));
                if out.points.len() < POINTS_PER_CHUNK {
                    out.points.push(Point {
                        z: std::array::from_fn(|j| w.z[j][i]),
                        w: w.weight[i],
                    });
                }
            }
        }
        start += n;
    }
    out.finish()
}
