//! The judgement of one criterion: the sequential test on the counts, or the tail
//! estimator's continuation.

use super::*;

/// The verdict of criterion `c` after `exceeded` of `cases` landings exceeded its
/// limit, each sequential decision at error rate `alpha`. Cheap: no bounds are
/// computed.
pub fn decide(c: &Criterion, alpha: f64, cases: u64, exceeded: u64) -> Verdict {
    match c.judged_on {
        JudgedOn::Estimate => {
            if exceeded as f64 <= c.max_fraction * cases as f64 {
                Verdict::Pass
            } else {
                Verdict::Fail
            }
        }
        JudgedOn::UpperBound => match test(c, alpha, cases, exceeded) {
            Some(t) => match t.decision() {
                Decision::Pass => Verdict::Pass,
                Decision::Fail => Verdict::Fail,
                Decision::Continue => Verdict::Undecided,
            },
            None => Verdict::Undecided,
        },
    }
}

/// The sequential test of `c` after `exceeded` of `cases`; `None` before any case. The
/// data layer admits only limits a test can take (within (0, 1)) and α within (0, 0.5].
fn test(c: &Criterion, alpha: f64, cases: u64, exceeded: u64) -> Option<Sequential> {
    let mut t = Sequential::new(c.max_fraction, alpha).ok()?;
    (cases > 0).then(|| {
        t.push(Segment { cases, exceeded });
        t
    })
}

/// The judgement of `c` after `exceeded` of `cases`, with the test's bounds.
pub fn judgement(c: &Criterion, alpha: f64, cases: u64, exceeded: u64) -> Judgement {
    let bounds =
        test(c, alpha, cases, exceeded).map_or([0.0, 1.0], |t| [t.lower_bound(), t.upper_bound()]);
    Judgement {
        limit_mps: c.limit_mps,
        max_fraction: c.max_fraction,
        fraction: if cases == 0 {
            0.0
        } else {
            exceeded as f64 / cases as f64
        },
        bounds,
        cases,
        method: "plain",
        judged_on: c.judged_on,
        verdict: decide(c, alpha, cases, exceeded),
    }
}

/// The judgement of `c`, open after the plain first look `first`, carried on by the
/// tail estimator on `scenario` under `cond`; the plain judgement when the estimator
/// refuses its inputs (it takes what the data layer admits, so it does not).
pub(super) fn judgement_by_tail(
    c: &Criterion,
    alpha: f64,
    scenario: &Scenario,
    cond: &Conditions,
    first: FirstLook,
    max_cases: u64,
) -> Judgement {
    let criterion = TailCriterion {
        limit_mps: c.limit_mps,
        max_fraction: c.max_fraction,
        alpha,
    };
    let plain = first.plain;
    match crate::verdict::tail::decide_tail(scenario, cond, criterion, first, max_cases) {
        Ok(t) => Judgement {
            limit_mps: c.limit_mps,
            max_fraction: c.max_fraction,
            fraction: t.estimate,
            bounds: t.bounds,
            cases: t.cases,
            method: t.method,
            judged_on: c.judged_on,
            verdict: match t.decision {
                Decision::Pass => Verdict::Pass,
                Decision::Fail => Verdict::Fail,
                Decision::Continue => Verdict::Undecided,
            },
        },
        Err(_) => judgement(c, alpha, plain.cases, plain.exceeded),
    }
}
