//! Why two hand-written kernels stay hand-written: the ziggurat normals of `rng`
//! against `rand_distr`'s `StandardNormal` on the same generator family
//! (xoshiro256++), and the polynomial sin/cos, tan and ln of `fastmath` against the
//! standard library's, over one batch of the model (64 values, as the sampler and the
//! batch kernel use them; the normals also over a long column).
//!
//! Run with `cargo bench --bench kernels`; each group reports the time per batch of
//! the hand-written version and of the crate or library one. The polynomials are
//! measured as the batch kernel runs them: compiled for AVX2 when the processor has
//! it (the same dispatch as `descent::batch`), for the baseline otherwise.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;
use rand_xoshiro::Xoshiro256PlusPlus;
use retrorig::model::descent::fastmath::{self, LN_MAX, LN_MIN, TRIG_MAX};
use retrorig::model::descent::BATCH;
use retrorig::montecarlo::rng::Streams;

/// Standard normals into a column of `len` values: the sampler's batch (`BATCH`) and a
/// long column, where the per-call cost no longer counts.
fn normals(c: &mut Criterion) {
    for len in [BATCH, 4096] {
        let mut g = c.benchmark_group(format!("standard normal x{len}"));
        g.throughput(Throughput::Elements(len as u64));
        let mut out = vec![0.0f64; len];
        let mut streams = Streams::new(1);
        g.bench_function("rng::Streams::fill_normal (ziggurat)", |b| {
            b.iter(|| {
                streams.fill_normal(&mut out, 0.0, 1.0);
                black_box(&out);
            })
        });
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
        g.bench_function("rand_distr::StandardNormal on Xoshiro256PlusPlus", |b| {
            b.iter(|| {
                for x in out.iter_mut() {
                    *x = rng.sample(StandardNormal);
                }
                black_box(&out);
            })
        });
        g.finish();
    }
}

/// `BATCH` points spread over `[lo, hi]`.
fn grid(lo: f64, hi: f64) -> [f64; BATCH] {
    std::array::from_fn(|i| lo + (hi - lo) * i as f64 / (BATCH - 1) as f64)
}

/// Applies `f` to every input, the way the batch kernel's loop does.
#[inline(always)]
fn map_batch(xs: &[f64; BATCH], out: &mut [f64; BATCH], f: impl Fn(f64) -> f64) {
    for (o, &x) in out.iter_mut().zip(xs) {
        *o = f(x);
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn map_batch_avx2(xs: &[f64; BATCH], out: &mut [f64; BATCH], f: impl Fn(f64) -> f64) {
    map_batch(xs, out, f);
}

/// The polynomial loop as the model runs it: AVX2 where the processor has it.
fn map_poly(xs: &[f64; BATCH], out: &mut [f64; BATCH], f: impl Fn(f64) -> f64) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has just been found to support AVX2.
        #[allow(unsafe_code)]
        unsafe {
            map_batch_avx2(xs, out, f)
        };
        return;
    }
    map_batch(xs, out, f);
}

/// One function, hand-written against the standard library's, over `xs`. Both are
/// passed as closures (not function pointers) so that each loop inlines its function,
/// as the batch kernel does.
fn compare(
    c: &mut Criterion,
    name: &str,
    xs: &[f64; BATCH],
    poly: impl Fn(f64) -> f64 + Copy,
    std_fn: impl Fn(f64) -> f64 + Copy,
) {
    let mut out = [0.0f64; BATCH];
    let mut g = c.benchmark_group(name);
    g.throughput(Throughput::Elements(BATCH as u64));
    g.bench_function(BenchmarkId::new("fastmath", name), |b| {
        b.iter(|| {
            map_poly(black_box(xs), &mut out, poly);
            black_box(&out);
        })
    });
    g.bench_function(BenchmarkId::new("std", name), |b| {
        b.iter(|| {
            map_batch(black_box(xs), &mut out, std_fn);
            black_box(&out);
        })
    });
    g.finish();
}

fn elementary(c: &mut Criterion) {
    let trig = grid(-TRIG_MAX, TRIG_MAX);
    compare(
        c,
        "sin_cos",
        &trig,
        |x| {
            let (s, c) = fastmath::sin_cos(x);
            s + c
        },
        |x| {
            let (s, c) = x.sin_cos();
            s + c
        },
    );
    compare(c, "tan", &trig, fastmath::tan, f64::tan);
    compare(c, "ln", &grid(LN_MIN, LN_MAX), fastmath::ln, f64::ln);
}

criterion_group!(benches, normals, elementary);
criterion_main!(benches);
