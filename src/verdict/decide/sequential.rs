//! The sequential test on plain cases: Bernoulli observations, the capital on the
//! totals.

use super::*;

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

    /// The decision at the last look.
    pub fn decision(&self) -> Decision {
        decision_of(
            log_capital(self.limit, self.cases, self.exceeded),
            self.alpha,
        )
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
        let won = |m: f64| log_capital(m, self.cases, self.exceeded).0 >= threshold(self.alpha);
        let (lo, hi) = (self.estimate(), 1.0 - 1e-9);
        if !won(hi) {
            return 1.0;
        }
        won_edge(hi, lo, 60, won)
    }

    /// Anytime-valid lower confidence bound at level 1 − α: the largest m against which
    /// the FAIL bet has reached 1/α (0 when none has).
    pub fn lower_bound(&self) -> f64 {
        let won = |m: f64| log_capital(m, self.cases, self.exceeded).1 >= threshold(self.alpha);
        let (lo, hi) = (1e-9, self.estimate());
        if hi <= lo || !won(lo) {
            return 0.0;
        }
        won_edge(lo, hi, 60, won)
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
            let (lo, hi) = crate::montecarlo::stats::wilson95(s, n);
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
                let what = format!("p {p}");
                bounds_agree(d, [t.lower_bound(), t.upper_bound()], t.estimate(), &what);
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
