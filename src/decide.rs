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
//! The gambler does not know the right stake, so the capital is the average of
//! [`STAKES`] gamblers, each with a fixed stake: a fraction c of the largest stake that
//! cannot lose everything on one case, log-spaced up to 50 %. An average of
//! supermartingales is one, so the guarantee holds; the gambler whose c is nearest the
//! row's margin to the limit wins fastest, at the price of ln 16 ≈ 2.8 in log capital
//! for not knowing it in advance. (For the FAIL bet c runs from a tenth of the limit.) With fixed stakes the capital depends only on
//! the totals (cases, exceedances), so segments of any size and order give the same
//! decision.
//!
//! The same capital, as a function of m, gives anytime-valid confidence bounds: the
//! upper bound is the smallest m against which the PASS bet has won, found by bisection
//! ([`Sequential::upper_bound`]).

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

/// Number of fixed-stake gamblers whose capital is averaged.
pub const STAKES: usize = 16;

/// `STAKES` values log-spaced from `lo` to `hi`.
fn log_spaced(lo: f64, hi: f64) -> [f64; STAKES] {
    let (a, b) = (lo.ln(), hi.ln());
    std::array::from_fn(|j| (a + (b - a) * j as f64 / (STAKES - 1) as f64).exp())
}

/// ln of the mean of `terms`' exponentials (log-sum-exp, stable).
fn log_mean_exp(terms: impl Iterator<Item = f64> + Clone) -> f64 {
    let top = terms.clone().fold(f64::NEG_INFINITY, f64::max);
    if top == f64::NEG_INFINITY {
        return top;
    }
    let sum: f64 = terms.map(|t| (t - top).exp()).sum();
    top + (sum / STAKES as f64).ln()
}

/// ln capital of the PASS and FAIL bets at m after `exceeded` of `cases` exceeded.
fn log_capital(m: f64, cases: u64, exceeded: u64) -> (f64, f64) {
    let (ones, zeros) = (exceeded as f64, (cases - exceeded) as f64);
    // PASS: factor 1 + λ(m − X) with λ = c/(1 − m); its Kelly c is the relative margin
    // (m − p)/m, so c runs from 1 % to 50 % of the limit.
    let pass = log_spaced(0.01, 0.5).map(|c| {
        let l = c / (1.0 - m);
        zeros * (l * m).ln_1p() + ones * (l * (m - 1.0)).ln_1p()
    });
    // FAIL: 1 + λ(X − m) with λ = c/m; its Kelly c is (p − m)/(1 − m), from a tenth of
    // the limit above it to 50 %.
    let fail = log_spaced((0.1 * m).min(0.5), 0.5).map(|c| {
        let l = c / m;
        zeros * (-l * m).ln_1p() + ones * (l * (1.0 - m)).ln_1p()
    });
    (
        log_mean_exp(pass.into_iter()),
        log_mean_exp(fail.into_iter()),
    )
}

/// The sequential test of one criterion at one temperature: segments pushed in order,
/// a decision after each.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sequential {
    /// The criterion's limit on the exceedance fraction (e.g. 0.01).
    pub limit: f64,
    /// The error rate α of each decision.
    pub alpha: f64,
    cases: u64,
    exceeded: u64,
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
            cases: 0,
            exceeded: 0,
        })
    }

    /// Add the next segment and say what the look after it decides.
    pub fn push(&mut self, seg: Segment) -> Decision {
        debug_assert!(seg.exceeded <= seg.cases);
        self.cases += seg.cases;
        self.exceeded += seg.exceeded.min(seg.cases);
        self.decision()
    }

    fn threshold(&self) -> f64 {
        (1.0 / self.alpha).ln()
    }

    /// The decision at the last look.
    pub fn decision(&self) -> Decision {
        let (pass, fail) = log_capital(self.limit, self.cases, self.exceeded);
        if pass >= self.threshold() {
            Decision::Pass
        } else if fail >= self.threshold() {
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

    /// Anytime-valid upper confidence bound at level 1 − α: the smallest m against which
    /// the PASS bet has reached 1/α (1 when none has).
    pub fn upper_bound(&self) -> f64 {
        let won = |m: f64| log_capital(m, self.cases, self.exceeded).0 >= self.threshold();
        let (mut lo, mut hi) = (self.estimate(), 1.0 - 1e-9);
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
        let won = |m: f64| log_capital(m, self.cases, self.exceeded).1 >= self.threshold();
        let (mut lo, mut hi) = (1e-9, self.estimate());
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
        let n = 1_000;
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
