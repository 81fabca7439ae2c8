//! The claim a chart's verdicts make as a whole, and its prose.

use super::*;

/// What a chart's verdicts claim as a whole: the method, the error rate of each
/// judgement, how many judgements were made, and the bound on a wrong PASS anywhere in
/// the chart that follows (Bonferroni: the chance of any wrong PASS is at most the sum
/// of the judgements' error rates).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Claim {
    /// The decision method, in words.
    pub method: String,
    /// Where it is described.
    pub reference: String,
    /// The data's error rate α.
    pub error_rate: f64,
    /// What α is for: each judgement, or the whole chart.
    pub family: Family,
    /// The error rate each judgement was made at.
    pub per_judgement_error_rate: f64,
    /// Judgements the chart prints: rows × temperatures × criteria decided by the test.
    pub judgements: u64,
    /// Judgements made on the chart's random numbers, the printed ones and those of
    /// rigs tried and set aside (the design's confirmations).
    pub judgements_made: u64,
    /// Upper bound on the chance that any PASS of the chart is wrong.
    pub family_wise_bound: f64,
    /// The sampling the error rate holds for.
    pub holds_for_sampling: String,
    /// How judgements left open by the first look went on.
    pub estimator: Estimator,
}

/// The method's name and reference, as the chart states them.
pub const METHOD: &str =
    "sequential test by betting (anytime-valid; a mixture of 16 fixed-stake bets)";
/// How `--estimator tail` goes on, in the claim's method.
pub const TAIL_METHOD: &str = "judgements open after the first look continued on defensive importance-sampled cases (a mixture of normals fitted to the tail by the cross-entropy method; Hesterberg, Technometrics 37 (1995) 185-194; Rubinstein & Kroese, The Cross-Entropy Method (2004)), the same test on bounded weighted observations";
/// The method's name in the chart's sentences.
pub const METHOD_SHORT: &str = "sequential test by betting (anytime-valid)";
/// Where the method is described.
pub const REFERENCE: &str = "Waudby-Smith & Ramdas, J. R. Statist. Soc. B 86 (2024) 1-27; Shafer & Vovk, Game-Theoretic Foundations for Probability and Finance (2019)";

/// Judgements decided by the test in a chart whose rows are judged for `loads` loads
/// in all ([`super::loads_judged`]: one per row where loads are uniform over it) at
/// `temperatures` temperatures.
pub fn judgements(acc: &Acceptance, loads: usize, temperatures: usize) -> u64 {
    let tested = acc
        .criteria
        .iter()
        .filter(|c| c.judged_on == JudgedOn::UpperBound)
        .count();
    (loads * temperatures * tested) as u64
}

/// The error rate of each judgement when `made` judgements are made: the data's α,
/// or with `family: chart` α shared among them.
pub fn per_judgement_rate(acc: &Acceptance, made: u64) -> f64 {
    match acc.family {
        Family::PerJudgement => acc.error_rate,
        Family::Chart => acc.error_rate / made.max(1) as f64,
    }
}

impl Claim {
    /// The claim of a chart printing `judgements` judgements after `made` were made
    /// on its random numbers, each at `per_judgement` (with `design`'s sampling).
    pub fn new(
        acc: &Acceptance,
        judgements: u64,
        made: u64,
        per_judgement: f64,
        design: SamplingDesign,
        estimator: Estimator,
    ) -> Claim {
        let made = made.max(judgements);
        Claim {
            method: match estimator {
                Estimator::Plain => METHOD.to_string(),
                Estimator::Tail => format!("{METHOD}; {TAIL_METHOD}"),
            },
            estimator,
            reference: REFERENCE.to_string(),
            error_rate: acc.error_rate,
            family: acc.family,
            per_judgement_error_rate: per_judgement,
            judgements,
            judgements_made: made,
            family_wise_bound: (made as f64 * per_judgement).min(1.0),
            holds_for_sampling: match design {
                SamplingDesign::Random => "random sampling (as run)".to_string(),
                SamplingDesign::Lhs => "random sampling; this chart was run with Latin hypercube sampling, whose cases within a chunk are not independent, so the rate is not claimed exactly".to_string(),
            },
        }
    }

    /// The claim as a handbook reader needs it: one sentence, one figure. "Each PASS
    /// on this chart holds for every load weighed into its row at every temperature
    /// of the envelope; the chance that any PASS on it is wrong is at most 2.5 %."
    /// [`Claim::statement`] says how it was reached.
    pub fn promise(&self) -> String {
        if self.family_wise_bound < 1.0 {
            format!(
                "The chance that any PASS on this chart is wrong is at most {}.",
                rate_words(self.family_wise_bound)
            )
        } else {
            format!(
                "Each PASS on this chart is wrong with probability at most {}; the chart as a whole claims no bound (acceptance.family chart makes it one).",
                rate_words(self.per_judgement_error_rate)
            )
        }
    }

    /// The claim in words, for the chart's title page and the command's summary.
    pub fn statement(&self) -> String {
        let made = if self.judgements_made > self.judgements {
            format!(
                " ({} made on the chart's random numbers, with those of rigs tried and set aside)",
                crate::output::wording::count(self.judgements_made)
            )
        } else {
            String::new()
        };
        let method = match self.estimator {
            Estimator::Plain => METHOD_SHORT.to_string(),
            Estimator::Tail => {
                format!("{METHOD_SHORT}, open judgements continued on importance-sampled cases")
            }
        };
        if self.family == Family::Chart && self.family_wise_bound < 1.0 {
            // The conclusion first: the one sentence a reader may rely on.
            return format!(
                "The probability that any PASS on this chart is wrong is at most {}: each of its {} judgements{made} was decided at {} by a {}, which would say PASS of a share above the limit with probability at most that, however many looks it took (Bonferroni over every judgement made).",
                rate_words(self.family_wise_bound),
                crate::output::wording::count(self.judgements),
                rate_words(self.per_judgement_error_rate),
                method,
            );
        }
        let family = if self.family_wise_bound >= 1.0 {
            "together they bound nothing (judgements × error rate ≥ 100 %): acceptance.family chart makes the claim one for the whole chart".to_string()
        } else {
            format!(
                "the chance that any PASS of the chart is wrong is at most {} (Bonferroni)",
                rate_words(self.family_wise_bound)
            )
        };
        format!(
            "Each PASS is decided by a {}: were the true share above the limit, it would say PASS with probability at most {}, however many looks it took. {} judgements{made}; {family}.",
            method,
            rate_words(self.per_judgement_error_rate),
            crate::output::wording::count(self.judgements),
        )
    }
}

/// A rate as a percentage with three significant digits (never rounded to zero).
pub fn rate_words(x: f64) -> String {
    let pct = 100.0 * x;
    let decimals = if pct >= 1.0 {
        2
    } else {
        (2.0 - pct.log10().floor()).clamp(2.0, 12.0) as usize
    };
    format!("{} %", crate::output::wording::quantity(pct, decimals))
}
