//! Sequential decisions on an exceedance probability, with a stated error rate:
//! testing by betting, whose error rate holds however many looks are taken. See
//! docs/model.md, "The sequential test in full" (§5) and "The bounded test in full"
//! (§8), for the method, its guarantee and its stakes.
//!
//! This file holds what the tests share (the fixed-stake gamblers' capital, the
//! decision, the bounds' bisection); `sequential.rs` the test on plain cases
//! ([`Sequential`]), `bounded.rs` the test on bounded, weighted observations
//! ([`BoundedSequential`]).

use serde::Serialize;

mod bounded;
mod sequential;

pub use bounded::{
    round_to_grid, Bounded, BoundedError, BoundedSequential, BOUNDED_STAKES, LEVELS_PER_HALVING,
};
pub use sequential::Sequential;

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
    log_spaced_n(lo, hi)
}

/// `N` values log-spaced from `lo` to `hi`.
fn log_spaced_n<const N: usize>(lo: f64, hi: f64) -> [f64; N] {
    let (a, b) = (lo.ln(), hi.ln());
    std::array::from_fn(|j| (a + (b - a) * j as f64 / (N - 1) as f64).exp())
}

/// ln of the mean of `terms`' exponentials (log-sum-exp, stable).
fn log_mean_exp<const N: usize>(terms: [f64; N]) -> f64 {
    let top = terms.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if top == f64::NEG_INFINITY {
        return top;
    }
    let sum: f64 = terms.iter().map(|t| (t - top).exp()).sum();
    top + (sum / N as f64).ln()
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
    (log_mean_exp(pass), log_mean_exp(fail))
}

/// ln(1/α): the ln capital at which a bet has won.
fn threshold(alpha: f64) -> f64 {
    (1.0 / alpha).ln()
}

/// The decision of a look whose PASS and FAIL bets have ln capitals `pass` and `fail`.
fn decision_of((pass, fail): (f64, f64), alpha: f64) -> Decision {
    if pass >= threshold(alpha) {
        Decision::Pass
    } else if fail >= threshold(alpha) {
        Decision::Fail
    } else {
        Decision::Continue
    }
}

/// The edge of the limits against which a bet has won, by `steps` halvings between
/// `inside` (won) and `outside` (not won): the last `inside`, a limit still won.
fn won_edge(mut inside: f64, mut outside: f64, steps: usize, won: impl Fn(f64) -> bool) -> f64 {
    for _ in 0..steps {
        let mid = 0.5 * (outside + inside);
        if won(mid) {
            inside = mid;
        } else {
            outside = mid;
        }
    }
    inside
}

/// [`won_edge`] by false position (the Illinois variant) on the bet's margin
/// `gap(m)` = ln capital − ln(1/α), continuous and monotone in m: the same edge, the
/// last `inside` still won, to a width of 10⁻⁵ of the bound (plus 10⁻⁹) in a few evaluations instead
/// of fifty (a capital of many distinct weighted values is costly to evaluate).
fn won_edge_by_gap(mut inside: f64, mut outside: f64, gap: impl Fn(f64) -> f64) -> f64 {
    let (mut g_in, mut g_out) = (gap(inside), gap(outside));
    let mut last_side = 0i8;
    for _ in 0..60 {
        if (inside - outside).abs() <= 1e-9 + 1e-5 * inside.abs() {
            break;
        }
        // The root of the chord, kept strictly inside the bracket.
        let mut m = if g_in.is_finite() && g_out.is_finite() && g_in != g_out {
            inside - g_in * (outside - inside) / (g_out - g_in)
        } else {
            0.5 * (inside + outside)
        };
        let (a, b) = (inside.min(outside), inside.max(outside));
        let margin = 1e-3 * (b - a);
        if !(m > a + margin && m < b - margin) {
            m = 0.5 * (inside + outside);
        }
        let g = gap(m);
        if g >= 0.0 {
            inside = m;
            g_in = g;
            if last_side == 1 {
                g_out *= 0.5;
            }
            last_side = 1;
        } else {
            outside = m;
            g_out = g;
            if last_side == -1 {
                g_in *= 0.5;
            }
            last_side = -1;
        }
    }
    inside
}

/// A narrower bracket of the edge between `inside` (won) and `outside` (not won):
/// steps from `outside` toward `inside`, 4 % of `outside` (at least 10⁻⁶) and doubling,
/// until one is won. A bound lies near the estimate, so a few steps find it and the
/// false position then starts on a short chord.
fn bracket(inside: f64, mut outside: f64, gap: &impl Fn(f64) -> f64) -> (f64, f64) {
    let dir = (inside - outside).signum();
    let mut step = (0.04 * outside.abs()).max(1e-6);
    loop {
        let m = outside + dir * step;
        if (m - inside) * dir >= 0.0 {
            return (inside, outside);
        }
        if gap(m) >= 0.0 {
            return (m, outside);
        }
        outside = m;
        step *= 2.0;
    }
}

/// Test helper for both tests modules: the bounds bracket the estimate, and the
/// decision at the limit 0.01 agrees with them — PASS exactly when the upper bound is
/// at or below the limit (to the bisection's resolution), FAIL when the lower bound is
/// above it.
#[cfg(test)]
fn bounds_agree(d: Decision, [lo, hi]: [f64; 2], estimate: f64, what: &str) {
    assert!(lo <= estimate && estimate <= hi, "{what}: {lo} {hi}");
    match d {
        Decision::Pass => assert!(hi <= 0.01 + 1e-9, "{what}: PASS, hi {hi}"),
        Decision::Fail => assert!(lo >= 0.01 - 1e-9, "{what}: FAIL, lo {lo}"),
        Decision::Continue => assert!(lo <= 0.01 + 1e-9 && hi >= 0.01 - 1e-9, "{what}"),
    }
}
