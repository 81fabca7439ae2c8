//! Sequential decisions on an exceedance probability, with a stated error rate.
//!
//! A criterion says "at most `limit` of landings above 3.5 m/s". A row is judged by
//! running cases in segments (the engine's chunks) and looking after each one; it stops
//! at the first look that decides, or at a case cap. The looks are free: the error rate
//! holds however many looks are taken and whenever the procedure stops.
//!
//! **Method: testing by betting** (G. Shafer and V. Vovk, *Game-Theoretic Foundations
//! for Probability and Finance*, 2019; I. Waudby-Smith and A. Ramdas, "Estimating means
//! of bounded random variables by betting", *J. R. Statist. Soc. B* 86 (2024) 1–27).
//! To show that the exceedance p is *below* the limit m, a gambler starts with capital
//! 1 and, on each case X (1 if the landing exceeded, else 0), multiplies it by
//! 1 + λ·(m − X), with a stake λ ≥ 0 chosen from the earlier segments only. If p ≥ m,
//! every factor has expectation at most 1, so the capital is a non-negative
//! supermartingale and, by Ville's inequality, it ever reaches 1/α with probability at
//! most α. PASS is declared when it does: **were the true exceedance at or above the
//! limit, this procedure says PASS with probability at most α**, for any number of
//! looks. FAIL is the mirror bet, 1 + λ·(X − m), with the same guarantee for a row
//! whose true exceedance is at or below the limit. A row neither shows by the cap is
//! UNDECIDED.
//!
//! The stake is the Kelly bet for a two-point (0 or v) law with the earlier segments'
//! mean and second moment (for 0/1 outcomes, v = 1 and it is the textbook Kelly
//! fraction (m − p̂)/(m(1 − m))), shrunk towards a prior guess p = m/2 by 1/m
//! pseudo-cases and capped at half the stake that could lose everything. Any stake
//! computed from the past keeps the guarantee; these only make decisions come sooner.
//!
//! The same capital, as a function of m, gives anytime-valid confidence bounds: the
//! upper bound is the smallest m the PASS bet would already have won against, found by
//! bisection ([`Sequential::upper_bound`]).

use serde::Serialize;

/// What one look says.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Decision {
    /// Shown to be at most the limit, with error rate at most α.
    Pass,
    /// Shown to be above the limit, with error rate at most α.
    Fail,
    /// Not yet shown either way.
    Continue,
}

/// A bad parameter of a sequential test.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DecideError {
    #[error("the limit must be a fraction above 0 and below 1 (got {0})")]
    Limit(f64),
    #[error("the error rate must be above 0 and at most 0.5 (got {0})")]
    ErrorRate(f64),
}

/// The outcome counts of one segment of cases: `cases` landings, `exceeded` of them
/// above the velocity limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Segment {
    pub cases: u64,
    pub exceeded: u64,
}

/// Stakes are capped at this fraction of the stake that could lose all the capital on
/// one adverse case.
const STAKE_CAP: f64 = 0.5;

/// The sequential test of one criterion at one temperature: segments pushed in order,
/// a decision after each.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sequential {
    /// The criterion's limit on the exceedance fraction (e.g. 0.01).
    pub limit: f64,
    /// The error rate α of each decision.
    pub alpha: f64,
    segments: Vec<Segment>,
    cases: u64,
    exceeded: u64,
    /// ln of the PASS and FAIL bets' capital at m = limit.
    log_capital_pass: f64,
    log_capital_fail: f64,
}

/// The stakes (PASS bet, FAIL bet) at m after `cases` cases with `exceeded` exceedances.
fn stakes(m: f64, cases: u64, exceeded: u64) -> (f64, f64) {
    // Shrink towards the prior guess m/2 with 1/m pseudo-cases (one expected
    // exceedance at the limit), so the first segment bets moderately on PASS.
    let prior = 1.0 / m;
    let p = (exceeded as f64 + 0.5) / (cases as f64 + prior);
    // 0/1 outcomes: the two-point law is exact with v = 1.
    let kelly = (m - p) / (m * (1.0 - m));
    if kelly >= 0.0 {
        (kelly.min(STAKE_CAP / (1.0 - m)), 0.0)
    } else {
        (0.0, (-kelly).min(STAKE_CAP / m))
    }
}

/// ln of the PASS and FAIL capital gained over `seg` with stakes `(lp, lf)` at m.
fn segment_log_gain(m: f64, seg: Segment, (lp, lf): (f64, f64)) -> (f64, f64) {
    let (ones, zeros) = (seg.exceeded as f64, (seg.cases - seg.exceeded) as f64);
    let pass = zeros * (lp * m).ln_1p() + ones * (lp * (m - 1.0)).ln_1p();
    let fail = zeros * (-lf * m).ln_1p() + ones * (lf * (1.0 - m)).ln_1p();
    (pass, fail)
}

impl Sequential {
    /// A test of "exceedance ≤ `limit`" with error rate `alpha` per decision.
    ///
    /// # Errors
    /// `limit` outside (0, 1) or `alpha` outside (0, 0.5].
    pub fn new(limit: f64, alpha: f64) -> Result<Sequential, DecideError> {
        if !(limit > 0.0 && limit < 1.0) {
            return Err(DecideError::Limit(limit));
        }
        if !(alpha > 0.0 && alpha <= 0.5) {
            return Err(DecideError::ErrorRate(alpha));
        }
        Ok(Sequential {
            limit,
            alpha,
            segments: Vec::new(),
            cases: 0,
            exceeded: 0,
            log_capital_pass: 0.0,
            log_capital_fail: 0.0,
        })
    }

    /// Add the next segment (stakes from the segments before it) and say what the look
    /// after it decides.
    pub fn push(&mut self, seg: Segment) -> Decision {
        debug_assert!(seg.exceeded <= seg.cases);
        let s = stakes(self.limit, self.cases, self.exceeded);
        let (p, f) = segment_log_gain(self.limit, seg, s);
        self.log_capital_pass += p;
        self.log_capital_fail += f;
        self.cases += seg.cases;
        self.exceeded += seg.exceeded;
        self.segments.push(seg);
        self.decision()
    }

    /// The decision at the last look.
    pub fn decision(&self) -> Decision {
        let threshold = (1.0 / self.alpha).ln();
        if self.log_capital_pass >= threshold {
            Decision::Pass
        } else if self.log_capital_fail >= threshold {
            Decision::Fail
        } else {
            Decision::Continue
        }
    }

    /// Cases seen.
    pub fn cases(&self) -> u64 {
        self.cases
    }

    /// Exceedances seen.
    pub fn exceeded(&self) -> u64 {
        self.exceeded
    }

    /// The fraction exceeding so far (0 before any case).
    pub fn estimate(&self) -> f64 {
        if self.cases == 0 {
            0.0
        } else {
            self.exceeded as f64 / self.cases as f64
        }
    }

    /// ln capital of both bets at `m` over the whole history (stakes recomputed for m).
    fn log_capital_at(&self, m: f64) -> (f64, f64) {
        let (mut cases, mut exceeded) = (0, 0);
        let (mut pass, mut fail) = (0.0, 0.0);
        for &seg in &self.segments {
            let (p, f) = segment_log_gain(m, seg, stakes(m, cases, exceeded));
            pass += p;
            fail += f;
            cases += seg.cases;
            exceeded += seg.exceeded;
        }
        (pass, fail)
    }

    /// Anytime-valid upper confidence bound at level 1 − α: the smallest m against which
    /// the PASS bet has reached 1/α (1 when none has).
    pub fn upper_bound(&self) -> f64 {
        let threshold = (1.0 / self.alpha).ln();
        let won = |m: f64| self.log_capital_at(m).0 >= threshold;
        let (mut lo, mut hi) = (self.estimate(), 1.0 - 1e-12);
        if !won(hi) {
            return 1.0;
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if won(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        hi
    }

    /// Anytime-valid lower confidence bound at level 1 − α: the largest m against which
    /// the FAIL bet has reached 1/α (0 when none has).
    pub fn lower_bound(&self) -> f64 {
        let threshold = (1.0 / self.alpha).ln();
        let won = |m: f64| self.log_capital_at(m).1 >= threshold;
        let (mut lo, mut hi) = (1e-12, self.estimate());
        if hi <= lo || !won(lo) {
            return 0.0;
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if won(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Binomial, Distribution};
    use rand_xoshiro::Xoshiro256PlusPlus;

    /// The chart's default: 20,000 cases a look, cap 16 × that, 8192-case segments.
    const SEGMENT: u64 = 8192;
    const CAP: u64 = 320_000;
    const STREAMS: u64 = 20_000;

    /// One simulated row: segments of Binomial(SEGMENT, p) until a decision or the cap.
    fn run_stream(p: f64, limit: f64, alpha: f64, rng: &mut Xoshiro256PlusPlus) -> Decision {
        let mut t = Sequential::new(limit, alpha).unwrap();
        let b = Binomial::new(SEGMENT, p).unwrap();
        while t.cases() < CAP {
            let d = t.push(Segment {
                cases: SEGMENT,
                exceeded: b.sample(rng),
            });
            if d != Decision::Continue {
                return d;
            }
        }
        Decision::Continue
    }

    /// The rate of `want` over STREAMS streams, and its standard error.
    fn rate(p: f64, want: Decision, seed: u64) -> (f64, f64) {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let hits = (0..STREAMS)
            .filter(|_| run_stream(p, 0.01, 0.025, &mut rng) == want)
            .count() as f64;
        let r = hits / STREAMS as f64;
        (r, (r * (1.0 - r) / STREAMS as f64).sqrt().max(1e-4))
    }

    #[test]
    fn false_pass_rate_at_the_limit_is_at_most_alpha() {
        // A row exactly at the limit must be passed at most α = 2.5 % of the time,
        // however many looks it takes (up to 39 here), plus this test's own error.
        for p in [0.01, 0.012] {
            let (r, se) = rate(p, Decision::Pass, 7);
            eprintln!("p = {p}: false PASS rate {r:.4} ± {se:.4}");
            assert!(r <= 0.025 + 3.0 * se, "p = {p}: false PASS {r} ± {se}");
        }
    }

    #[test]
    fn false_fail_rate_at_the_limit_is_at_most_alpha() {
        let (r, se) = rate(0.01, Decision::Fail, 8);
        eprintln!("p = 0.01: false FAIL rate {r:.4} ± {se:.4}");
        assert!(r <= 0.025 + 3.0 * se, "false FAIL {r} ± {se}");
    }

    /// The procedure validation used before: a 95 % Wilson interval judged at 20,000
    /// cases and again at every doubling to the cap, stopping at the first clear look.
    fn wilson_doubling(p: f64, rng: &mut Xoshiro256PlusPlus) -> Decision {
        let (mut n, mut s) = (0u64, 0u64);
        let mut target = 20_000;
        loop {
            s += Binomial::new(target - n, p).unwrap().sample(rng);
            n = target;
            let (lo, hi) = crate::stats::wilson95(s, n);
            if hi <= 0.01 {
                return Decision::Pass;
            }
            if lo > 0.01 {
                return Decision::Fail;
            }
            if n >= CAP {
                return Decision::Continue;
            }
            target = (2 * n).min(CAP);
        }
    }

    #[test]
    fn the_same_check_sees_the_excess_of_wilson_with_doubling() {
        // Proof the test above can fail: judged as if each look were the only one, the
        // old procedure passes a row at the limit well over 2.5 % of the time.
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(9);
        let hits = (0..STREAMS)
            .filter(|_| wilson_doubling(0.01, &mut rng) == Decision::Pass)
            .count() as f64;
        let (r, se) = (hits / STREAMS as f64, 0.0011);
        eprintln!("Wilson with doubling at p = 0.01: false PASS rate {r:.4}");
        assert!(r > 0.025 + 3.0 * se, "Wilson with doubling: false PASS {r}");
    }

    #[test]
    fn clear_rows_are_decided_and_most_by_the_first_looks() {
        // A row at half the limit passes, and one at twice the limit fails, nearly
        // always within the cap (power, not validity: these bound the cost).
        let (pass, _) = rate(0.005, Decision::Pass, 10);
        eprintln!("p = 0.005: PASS rate {pass:.4}");
        assert!(pass > 0.95, "p = 0.5 %: PASS {pass}");
        let (fail, _) = rate(0.02, Decision::Fail, 11);
        assert!(fail > 0.99, "p = 2 %: FAIL {fail}");
    }

    #[test]
    fn bounds_bracket_the_estimate_and_agree_with_the_decision() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(12);
        for p in [0.002, 0.006, 0.01, 0.02, 0.2] {
            let mut t = Sequential::new(0.01, 0.025).unwrap();
            let b = Binomial::new(SEGMENT, p).unwrap();
            for _ in 0..6 {
                let d = t.push(Segment {
                    cases: SEGMENT,
                    exceeded: b.sample(&mut rng),
                });
                let (lo, hi) = (t.lower_bound(), t.upper_bound());
                assert!(lo <= t.estimate() && t.estimate() <= hi, "p {p}: {lo} {hi}");
                // PASS exactly when the upper bound is at or below the limit (to the
                // bisection's resolution), FAIL when the lower bound is above it.
                match d {
                    Decision::Pass => assert!(hi <= 0.01 + 1e-9, "p {p}: PASS, hi {hi}"),
                    Decision::Fail => assert!(lo >= 0.01 - 1e-9, "p {p}: FAIL, lo {lo}"),
                    Decision::Continue => assert!(lo <= 0.01 + 1e-9 && hi >= 0.01 - 1e-9),
                }
            }
        }
    }

    #[test]
    fn the_bounds_cover_the_true_value_at_the_stated_rate() {
        // Anytime-valid: the upper bound stays above p at every look in at least
        // 1 − α of the streams.
        let p = 0.008;
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(13);
        let b = Binomial::new(SEGMENT, p).unwrap();
        let n = 2_000;
        let missed = (0..n)
            .filter(|_| {
                let mut t = Sequential::new(0.01, 0.025).unwrap();
                (0..10).any(|_| {
                    t.push(Segment {
                        cases: SEGMENT,
                        exceeded: b.sample(&mut rng),
                    });
                    t.upper_bound() < p
                })
            })
            .count() as f64
            / n as f64;
        assert!(
            missed <= 0.025 + 3.0 * (0.025f64 * 0.975 / n as f64).sqrt(),
            "{missed}"
        );
    }

    #[test]
    fn bad_parameters_are_refused() {
        assert!(Sequential::new(0.0, 0.025).is_err());
        assert!(Sequential::new(1.0, 0.025).is_err());
        assert!(Sequential::new(0.01, 0.0).is_err());
        assert!(Sequential::new(0.01, 0.7).is_err());
        assert!(Sequential::new(f64::NAN, 0.025).is_err());
    }
}
