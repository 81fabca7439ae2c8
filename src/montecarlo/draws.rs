//! The standard draws of a chunk, kept for the next rig that samples it.
//!
//! The design's search judges hundreds of rigs on each row, every one on the same
//! random numbers (common random numbers, see `design::eval`): only the
//! distributions' parameters differ between them, never the streams. The random design
//! fills a batch column as `mean + sd·Z` or `min + (max − min)·U`, so the Z and U of a
//! chunk are a function of its seed, its chunk number and which variables draw, and can
//! be drawn once and scaled for each rig. The scaled values are the very expressions
//! [`Streams::fill_normal`] and `fill_uniform` compute, on the same Z and U: a batch
//! filled here is bit for bit the batch `sampling::for_each_batch` fills.
//!
//! A chunk's draws are kept batch by batch as far as a caller needed them, with the
//! streams' state after the last, so a longer run of the same chunk draws only the
//! batches it adds. The cache holds at most [`CAPACITY_BYTES`]; the entry used least
//! recently goes first. What it holds changes only how much is drawn again, never a
//! value, so the results do not depend on it, on its size or on the threads.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, PoisonError};

use crate::model::descent::BATCH;
use crate::montecarlo::rng::Streams;
use crate::montecarlo::sampling::{
    chunk_rng, draws_nothing, Dist, SampleBatch, Scenario, Var, N_VARS,
};

/// Most bytes of draws kept: about 270 full chunks of 8,192 cases, the working set of
/// a few rows' searches at once.
pub const CAPACITY_BYTES: usize = 256 << 20;

/// What a variable draws from a chunk's streams.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Kind {
    /// Nothing (the weighing error while its σ is 0).
    Nothing,
    /// A standard normal Z per case.
    Normal,
    /// A uniform U on [0, 1) per case.
    Uniform,
}

fn kinds_of(scenario: &Scenario) -> [Kind; N_VARS] {
    std::array::from_fn(|j| {
        let d = scenario.dists_in_order()[j];
        if draws_nothing(Var::ALL[j], &d) {
            Kind::Nothing
        } else {
            match d {
                Dist::Normal { .. } => Kind::Normal,
                Dist::Uniform { .. } => Kind::Uniform,
            }
        }
    })
}

/// The first batches of one chunk's standard draws, and the streams after them.
#[derive(Clone)]
pub struct Draws {
    kinds: [Kind; N_VARS],
    /// Variables that draw.
    drawing: usize,
    /// Batch by batch, the [`BATCH`] draws of each variable that draws, in variable
    /// order.
    values: Vec<f64>,
    batches: usize,
    rng: Streams,
}

impl Draws {
    fn new(kinds: [Kind; N_VARS], seed: u64, chunk: u64) -> Draws {
        Draws {
            kinds,
            drawing: kinds.iter().filter(|&&k| k != Kind::Nothing).count(),
            values: Vec::new(),
            batches: 0,
            rng: chunk_rng(seed, chunk),
        }
    }

    /// These draws continued to `batches` batches (as far as they are, if further).
    fn extended(&self, batches: usize) -> Draws {
        let mut d = self.clone();
        let per = d.drawing * BATCH;
        d.values.reserve(batches.saturating_sub(d.batches) * per);
        while d.batches < batches {
            for k in self.kinds {
                let start = d.values.len();
                match k {
                    Kind::Nothing => continue,
                    Kind::Normal => {
                        d.values.resize(start + BATCH, 0.0);
                        d.rng.fill_std_normal(&mut d.values[start..]);
                    }
                    Kind::Uniform => {
                        d.values.resize(start + BATCH, 0.0);
                        d.rng.fill_unit(&mut d.values[start..]);
                    }
                }
            }
            d.batches += 1;
        }
        d
    }

    fn bytes(&self) -> usize {
        self.values.len() * std::mem::size_of::<f64>()
    }

    /// Fill `batch` with batch `b` (< the batches drawn) of these draws under
    /// `scenario`, whose variables draw as the ones these were drawn for.
    pub fn fill(&self, b: usize, scenario: &Scenario, batch: &mut SampleBatch) {
        let mut at = b * self.drawing * BATCH;
        let dists = scenario.dists_in_order();
        for ((col, k), d) in batch.columns.iter_mut().zip(self.kinds).zip(dists) {
            if k == Kind::Nothing {
                col.fill(d.mean());
                continue;
            }
            let raw = &self.values[at..at + BATCH];
            at += BATCH;
            match *d {
                Dist::Normal { mean, sd } => {
                    for (x, z) in col.iter_mut().zip(raw) {
                        *x = mean + sd * z;
                    }
                }
                Dist::Uniform { min, max } => {
                    let width = max - min;
                    for (x, u) in col.iter_mut().zip(raw) {
                        *x = min + width * u;
                    }
                }
            }
        }
        batch.len = BATCH;
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
struct Key {
    seed: u64,
    chunk: u64,
    kinds: [Kind; N_VARS],
}

#[derive(Default)]
struct Held {
    map: HashMap<Key, (u64, Arc<Draws>)>,
    tick: u64,
    bytes: usize,
}

/// Chunks' standard draws, shared by the threads of one design.
#[derive(Default)]
pub struct DrawCache(Mutex<Held>);

impl std::fmt::Debug for DrawCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let held = self.0.lock().unwrap_or_else(PoisonError::into_inner);
        f.debug_struct("DrawCache")
            .field("chunks", &held.map.len())
            .field("bytes", &held.bytes)
            .finish()
    }
}

impl DrawCache {
    /// The first `batches` batches of chunk `chunk` of the random design seeded with
    /// `seed`, for the variables of `scenario`: kept ones, or drawn (from where the
    /// kept ones end) and kept.
    pub fn get(&self, scenario: &Scenario, seed: u64, chunk: u64, batches: usize) -> Arc<Draws> {
        let key = Key {
            seed,
            chunk,
            kinds: kinds_of(scenario),
        };
        let kept = {
            let mut held = self.lock();
            held.tick += 1;
            let tick = held.tick;
            match held.map.get_mut(&key) {
                Some((used, d)) => {
                    *used = tick;
                    Some(Arc::clone(d))
                }
                None => None,
            }
        };
        if let Some(d) = &kept {
            if d.batches >= batches {
                return Arc::clone(d);
            }
        }
        let drawn = Arc::new(match &kept {
            Some(d) => d.extended(batches),
            None => Draws::new(key.kinds, seed, chunk).extended(batches),
        });
        self.keep(key, &drawn);
        drawn
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Held> {
        self.0.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Keep `d` as the draws of `key` unless longer ones are kept, making room by the
    /// entries used least recently.
    fn keep(&self, key: Key, d: &Arc<Draws>) {
        let mut held = self.lock();
        held.tick += 1;
        let tick = held.tick;
        let old = held.map.get(&key).map(|(_, o)| (o.batches, o.bytes()));
        if old.is_some_and(|(b, _)| b >= d.batches) {
            return;
        }
        held.bytes -= old.map_or(0, |(_, bytes)| bytes);
        held.bytes += d.bytes();
        held.map.insert(key, (tick, Arc::clone(d)));
        while held.bytes > CAPACITY_BYTES && held.map.len() > 1 {
            let Some(oldest) = held
                .map
                .iter()
                .filter(|(k, _)| **k != key)
                .min_by_key(|(_, (used, _))| *used)
                .map(|(k, _)| *k)
            else {
                break;
            };
            if let Some((_, gone)) = held.map.remove(&oldest) {
                held.bytes -= gone.bytes();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::Dataset;
    use crate::montecarlo::sampling::{for_each_batch, LhsBuffer, SamplingDesign};

    fn batches_of(
        scenario: &Scenario,
        seed: u64,
        chunk: u64,
        len: usize,
    ) -> Vec<[[f64; BATCH]; N_VARS]> {
        let mut out = Vec::new();
        let mut buf = LhsBuffer::default();
        for_each_batch(
            scenario,
            SamplingDesign::Random,
            seed,
            chunk,
            len,
            &mut buf,
            |b| {
                out.push(b.columns);
            },
        );
        out
    }

    #[test]
    fn kept_draws_scale_to_the_batches_the_streams_fill() {
        let data = Dataset::embedded().expect("embedded data");
        let mut a = data.scenario.clone();
        a.set_dist(
            Var::Mass,
            Dist::Uniform {
                min: 2_000.0,
                max: 2_100.0,
            },
        );
        // Another rig on the same streams: other parameters, the same kinds.
        let mut b = a.clone();
        b.set_dist(
            Var::DragArea,
            Dist::Normal {
                mean: 300.0,
                sd: 9.0,
            },
        );
        b.set_dist(
            Var::Mass,
            Dist::Uniform {
                min: 5_000.0,
                max: 5_300.0,
            },
        );
        let cache = DrawCache::default();
        for (scenario, len) in [(&a, 8 * BATCH), (&b, 128 * BATCH), (&a, 64 * BATCH)] {
            let want = batches_of(scenario, 77, 3, len);
            let d = cache.get(scenario, 77, 3, len / BATCH);
            let mut batch = SampleBatch::default();
            for (i, w) in want.iter().enumerate() {
                d.fill(i, scenario, &mut batch);
                for (x, y) in batch.columns.iter().flatten().zip(w.iter().flatten()) {
                    assert_eq!(x.to_bits(), y.to_bits());
                }
            }
        }
    }

    #[test]
    fn an_exact_scale_draws_nothing_for_the_weighing_error_here_either() {
        let data = Dataset::embedded().expect("embedded data");
        let mut s = data.scenario.clone();
        s.set_dist(Var::WeighingError, Dist::Normal { mean: 0.0, sd: 0.0 });
        let mut t = s.clone();
        t.set_dist(
            Var::WeighingError,
            Dist::Normal {
                mean: 0.0,
                sd: 0.002,
            },
        );
        let cache = DrawCache::default();
        for scenario in [&s, &t] {
            let want = batches_of(scenario, 5, 0, 4 * BATCH);
            let d = cache.get(scenario, 5, 0, 4);
            let mut batch = SampleBatch::default();
            for (i, w) in want.iter().enumerate() {
                d.fill(i, scenario, &mut batch);
                assert_eq!(&batch.columns, w);
            }
        }
        // Two entries: the two scenarios draw different kinds.
        assert_eq!(cache.lock().map.len(), 2);
    }

    #[test]
    fn the_cache_keeps_within_its_capacity() {
        let data = Dataset::embedded().expect("embedded data");
        let cache = DrawCache::default();
        let full = 8192 / BATCH;
        for chunk in 0..400 {
            cache.get(&data.scenario, 9, chunk, full);
        }
        let held = cache.lock();
        assert!(held.bytes <= CAPACITY_BYTES, "{} bytes", held.bytes);
        assert!(held.map.len() < 400);
        let sum: usize = held.map.values().map(|(_, d)| d.bytes()).sum();
        assert_eq!(sum, held.bytes);
    }
}
