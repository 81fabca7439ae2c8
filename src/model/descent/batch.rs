//! Many landings at once: cases held as structure-of-arrays, the common paths (impact
//! under the sustainer or in the delay) run as one loop without branches, which the
//! compiler vectorises (with AVX2 where the processor has it; an AVX-512 build measured
//! no faster), and the few cases off those paths landed one by one.
//!
//! The result is bit-for-bit that of [`land`] on each case: the loop body is the same
//! [`land_common`] function, and vector lanes do the IEEE operations a scalar does, in
//! the same order (Rust never fuses a multiply and an add unasked).

use super::{land_common, land_general_above, Case, Conditions, Landing, Regime};

/// Cases in a batch.
pub const BATCH: usize = 64;

/// Where a batch's cases come from: anything that can make case `i` on demand (the
/// engine makes them from a batch of samples, column by column, inside the loop).
pub trait CaseSource {
    /// Number of cases (at most [`BATCH`]).
    fn len(&self) -> usize;
    /// No case.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Case `i`, for any `i < BATCH` (slots at or past `len` may hold stale values: their
    /// landings are computed and never read).
    fn case(&self, i: usize) -> Case;
}

/// The landings of a batch of cases, as structure of arrays.
#[derive(Debug, Clone)]
pub struct LandingBatch {
    len: usize,
    h0: [f64; BATCH],
    h1: [f64; BATCH],
    h2: [f64; BATCH],
    h3: [f64; BATCH],
    v0: [f64; BATCH],
    v2: [f64; BATCH],
    v3: [f64; BATCH],
    ti: [f64; BATCH],
    vi: [f64; BATCH],
    regime: [Regime; BATCH],
}

impl Default for LandingBatch {
    fn default() -> Self {
        LandingBatch {
            len: 0,
            h0: [0.0; BATCH],
            h1: [0.0; BATCH],
            h2: [0.0; BATCH],
            h3: [0.0; BATCH],
            v0: [0.0; BATCH],
            v2: [0.0; BATCH],
            v3: [0.0; BATCH],
            ti: [0.0; BATCH],
            vi: [0.0; BATCH],
            regime: [Regime::Sustainer; BATCH],
        }
    }
}

impl LandingBatch {
    /// Number of landings held.
    pub fn len(&self) -> usize {
        self.len
    }

    /// No landing held.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    #[inline(always)]
    fn set(&mut self, i: usize, l: &Landing) {
        self.h0[i] = l.h0;
        self.h1[i] = l.h1;
        self.h2[i] = l.h2;
        self.h3[i] = l.h3;
        self.v0[i] = l.v0;
        self.v2[i] = l.v2;
        self.v3[i] = l.v3;
        self.ti[i] = l.ti;
        self.vi[i] = l.vi;
        self.regime[i] = l.regime;
    }

    /// Landing `i` (< `len`).
    #[inline(always)]
    pub fn get(&self, i: usize) -> Landing {
        Landing {
            h0: self.h0[i],
            h1: self.h1[i],
            h2: self.h2[i],
            h3: self.h3[i],
            v0: self.v0[i],
            v2: self.v2[i],
            v3: self.v3[i],
            ti: self.ti[i],
            vi: self.vi[i],
            regime: self.regime[i],
            // Every path sets it so: V2 < 0 (V2 = V0 > 0 when the ground comes first).
            climbing: self.v2[i] < 0.0,
        }
    }
}

/// Land every case of `cases` into `out` (which then holds as many landings).
pub fn land_batch<S: CaseSource>(cases: &S, cond: &Conditions, out: &mut LandingBatch) {
    // No burnout velocity is above an infinite floor: every landing exact.
    land_batch_above(cases, cond, f64::INFINITY, out);
}

/// [`land_batch`] for counting impact velocities above limits of at most `floor`: a
/// case the ground reaches during a decelerating primary burn already above `floor`
/// at burnout gets that burnout velocity, a lower bound of its impact velocity
/// (`land_general_above`); every other case its exact landing (all of them for an
/// infinite `floor`).
pub fn land_batch_above<S: CaseSource>(
    cases: &S,
    cond: &Conditions,
    floor: f64,
    out: &mut LandingBatch,
) {
    let mut valid = [false; BATCH];
    kernel(cases, cond, out, &mut valid);
    out.len = cases.len();
    for (i, _) in valid[..out.len].iter().enumerate().filter(|(_, &v)| !v) {
        out.set(i, &land_general_above(&cases.case(i), cond, floor));
    }
}

/// The common paths over all `BATCH` slots (stale slots past `len` cost the same as
/// live ones and are never read).
fn kernel<S: CaseSource>(
    cases: &S,
    cond: &Conditions,
    out: &mut LandingBatch,
    valid: &mut [bool; BATCH],
) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has just been found to support AVX2.
        #[allow(unsafe_code)]
        unsafe {
            kernel_avx2(cases, cond, out, valid)
        };
        return;
    }
    kernel_body(cases, cond, out, valid);
}

/// [`kernel_body`] compiled for AVX2 (four lanes of f64); the same operations as the
/// baseline build, so the same bits.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn kernel_avx2<S: CaseSource>(
    cases: &S,
    cond: &Conditions,
    out: &mut LandingBatch,
    valid: &mut [bool; BATCH],
) {
    kernel_body(cases, cond, out, valid);
}

#[inline(always)]
fn kernel_body<S: CaseSource>(
    cases: &S,
    cond: &Conditions,
    out: &mut LandingBatch,
    valid: &mut [bool; BATCH],
) {
    for (i, ok) in valid.iter_mut().enumerate() {
        let (l, v) = land_common(&cases.case(i), cond);
        out.set(i, &l);
        *ok = v;
    }
}

#[cfg(test)]
mod tests {
    use super::super::{land, land_general, SlopeForm, TemperatureModel};
    use super::*;
    use crate::montecarlo::sampling::{for_each_batch, LhsBuffer, SamplingDesign};

    /// The embedded scenario with every σ tripled, so that every regime turns up (and
    /// once more with a sensor delay long enough to meet the ground before ignition),
    /// and the cases of its first `chunks` chunks at each temperature and slope form.
    fn spread_cases(chunks: u64, mut visit: impl FnMut(&Case, &Conditions, &Landing)) {
        spread_cases_counted(chunks, |case, cond, exact, _| visit(case, cond, exact));
    }

    /// [`spread_cases`], each case also as [`land_batch_above`] lands it for counting
    /// above [`COUNTED_UP_TO`].
    fn spread_cases_counted(
        chunks: u64,
        mut visit: impl FnMut(&Case, &Conditions, &Landing, &Landing),
    ) {
        let mut wide = crate::data::Dataset::embedded()
            .expect("embedded data")
            .scenario;
        for v in crate::montecarlo::sampling::Var::ALL {
            wide.apply(&crate::montecarlo::overrides::Override {
                var: v,
                field: crate::montecarlo::overrides::Field::SdScale,
                value: 3.0,
            })
            .unwrap();
        }
        let mut late = wide.clone();
        late.apply(&"tr.mean=0.2".parse().unwrap()).unwrap();
        let mut buf = LhsBuffer::default();
        let (mut out, mut counted) = (LandingBatch::default(), LandingBatch::default());
        for (s, form) in [
            (&wide, SlopeForm::Corrected),
            (&wide, SlopeForm::Printed),
            (&late, SlopeForm::Corrected),
        ] {
            for t in [233.0, 288.0, 311.0] {
                let cond = Conditions::new(t, &TemperatureModel::default(), form);
                for k in 0..chunks {
                    for_each_batch(s, SamplingDesign::Random, 5, k, 8192, &mut buf, |b| {
                        let cases = b.cases(s);
                        land_batch(&cases, &cond, &mut out);
                        land_batch_above(&cases, &cond, COUNTED_UP_TO, &mut counted);
                        assert_eq!(out.len(), b.len());
                        for i in 0..b.len() {
                            visit(&cases.case(i), &cond, &out.get(i), &counted.get(i));
                        }
                    });
                }
            }
        }
    }

    #[test]
    fn a_batch_lands_every_case_to_the_bit_as_land_does() {
        let mut seen = [0u64; Regime::ALL.len()];
        spread_cases(4, |case, cond, batched| {
            let alone = land(case, cond);
            assert_eq!(*batched, alone, "{case:?}");
            seen[alone.regime.index()] += 1;
        });
        // Every regime was exercised, the rare ones through the general path.
        assert!(seen.iter().all(|&n| n > 0), "{seen:?}");
    }

    /// The floor [`spread_cases_counted`] counts above.
    const COUNTED_UP_TO: f64 = 3.5;

    #[test]
    fn counting_above_a_floor_counts_every_limit_under_it_as_the_exact_landing_does() {
        // A wide spread of cases, many of them reaching the ground while the primary
        // burns: landed for counting above 3.5 m/s, each is above every limit up to
        // 3.5 exactly when its exact landing is, and only its impact velocity and time
        // may differ (bounds), where the burnout velocity was already above.
        let (mut bounded, mut burning) = (0u64, 0u64);
        spread_cases_counted(2, |case, cond, exact, counted| {
            for lim in [0.0, 1.5, 3.0, COUNTED_UP_TO] {
                assert_eq!(counted.vi > lim, exact.vi > lim, "{case:?}");
            }
            burning += u64::from(exact.regime == Regime::PrimaryBurn);
            if counted != exact {
                assert_eq!(exact.regime, Regime::PrimaryBurn);
                assert_eq!(*counted, land_general_above(case, cond, COUNTED_UP_TO));
                assert!(counted.vi <= exact.vi && counted.vi > COUNTED_UP_TO);
                assert!(counted.ti >= exact.ti);
                bounded += 1;
            }
        });
        assert!(bounded > 0 && bounded <= burning, "{bounded} of {burning}");
    }

    #[test]
    fn the_baseline_kernel_gives_the_bits_of_the_dispatched_one() {
        // On a processor with AVX2 `land_batch` runs the AVX2 build; the baseline build
        // (SSE2 on x86-64) must agree with it to the bit, or output would depend on the
        // machine.
        let s = crate::data::Dataset::embedded()
            .expect("embedded data")
            .scenario;
        let cond = Conditions::new(311.0, &TemperatureModel::default(), SlopeForm::Corrected);
        let mut buf = LhsBuffer::default();
        let (mut a, mut b) = (LandingBatch::default(), LandingBatch::default());
        for_each_batch(&s, SamplingDesign::Random, 11, 0, 8192, &mut buf, |batch| {
            let cases = batch.cases(&s);
            let (mut va, mut vb) = ([false; BATCH], [false; BATCH]);
            kernel(&cases, &cond, &mut a, &mut va);
            kernel_body(&cases, &cond, &mut b, &mut vb);
            assert_eq!(va, vb);
            for i in 0..batch.len() {
                assert_eq!(a.get(i), b.get(i));
            }
        });
    }

    #[test]
    fn the_common_path_agrees_with_the_general_path() {
        // Polynomials against the standard library: the same landing to 1e-12 wherever
        // the straight line claims the case; and it claims nearly every case that ends
        // under the sustainer or in the delay (it leaves only those with an argument
        // outside a polynomial's domain, or a contact exactly at a region's edge).
        let (mut claimed, mut common) = (0u64, 0u64);
        spread_cases(2, |case, cond, _| {
            let (fast, valid) = land_common(case, cond);
            let general = land_general(case, cond);
            common += u64::from(matches!(general.regime, Regime::Sustainer | Regime::Delay));
            if !valid {
                return;
            }
            claimed += 1;
            assert_eq!(fast.regime, general.regime, "{case:?}");
            assert_eq!(fast.climbing, general.climbing, "{case:?}");
            let pairs = [
                (fast.h0, general.h0),
                (fast.h1, general.h1),
                (fast.h2, general.h2),
                (fast.h3, general.h3),
                (fast.v0, general.v0),
                (fast.v2, general.v2),
                (fast.v3, general.v3),
                (fast.ti, general.ti),
                (fast.vi, general.vi),
            ];
            for (a, b) in pairs {
                assert!(
                    (a - b).abs() <= 1e-12 * b.abs().max(1.0),
                    "{a} vs {b}: {case:?}"
                );
            }
        });
        assert!(
            claimed as f64 >= 0.99 * common as f64,
            "{claimed} of {common}"
        );
    }
}
