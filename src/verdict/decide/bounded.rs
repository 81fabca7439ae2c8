//! Bounded observations: the same betting test for importance-sampled cases.

use super::*;

/// A bad parameter or observation of a [`BoundedSequential`] test.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BoundedError {
    #[error(transparent)]
    Parameter(#[from] DecideError),
    #[error("the bound of a group of observations must be a finite number above the limit {limit} (got {bound})")]
    Bound { bound: f64, limit: f64 },
    #[error("an observation must be a finite number in [0, {bound}] (got {value})")]
    Value { value: f64, bound: f64 },
}

/// A group of observations that share a known bound `B`: each in [0, B], given as the
/// number equal to 0 and the others as (value, count) pairs. The bound must be fixed
/// before the group's cases are drawn (it is a property of the proposal they are drawn
/// from), never from the group itself.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Bounded {
    /// Bound B of every observation of the group.
    pub bound: f64,
    /// Observations equal to 0.
    pub zeros: u64,
    /// Positive observations: (value, how many).
    pub values: Vec<(f64, u64)>,
}

impl Bounded {
    /// Observations in the group.
    pub fn cases(&self) -> u64 {
        self.zeros + self.values.iter().map(|&(_, n)| n).sum::<u64>()
    }

    /// Sum of the observations.
    pub fn sum(&self) -> f64 {
        self.values.iter().map(|&(v, n)| v * n as f64).sum()
    }

    /// Sum of the squared observations.
    pub fn sum_sq(&self) -> f64 {
        self.values.iter().map(|&(v, n)| v * v * n as f64).sum()
    }
}

/// Stake fractions c of the weighted (bounded) PASS gamblers, stake c/(B − m): from
/// 10 % to 90 % of the largest stake one observation at the bound cannot ruin. The
/// Kelly fraction is about (B − m)(m − p)/Var Y: importance-sampled observations have
/// a variance far below the Bernoulli's, so it is larger than a plain case's — on the
/// default chart's rows near the limit 0.2 to well above 1 (then the cap binds); a
/// fraction below 10 % would pay only where p is so near m that no cap of cases
/// decides. Fewer decades, closer stakes: the mixture loses less to the gamblers that
/// bet wrong.
const BOUNDED_PASS_C: (f64, f64) = (0.1, 0.9);

/// Gamblers of the weighted stage: fewer than [`STAKES`] (each costs a log per level
/// held, and the mixture costs at most ln 8 instead of ln 16; adjacent stakes are
/// 1.4× apart for PASS and 1.9× for FAIL).
pub const BOUNDED_STAKES: usize = 8;

/// The stake fractions of the weighted PASS gamblers ([`BOUNDED_PASS_C`]) and of the
/// FAIL gamblers at `m`, stake c/m: from a tenth of the limit to ten times it, at most
/// 50 % (the FAIL Kelly fraction is about m(p − m)/Var Y; near the limit, where the
/// cases are spent, a weighted case's variance puts it between a tenth of m and m).
fn bounded_stakes(m: f64) -> ([f64; BOUNDED_STAKES], [f64; BOUNDED_STAKES]) {
    (
        log_spaced_n(BOUNDED_PASS_C.0, BOUNDED_PASS_C.1),
        log_spaced_n((0.1 * m).min(0.5), (10.0 * m).min(0.5)),
    )
}

/// The sequential test of one criterion on observations bounded in [0, B] whose
/// conditional mean, given everything before them, is the exceedance p: plain cases
/// (Bernoulli, B = 1) and importance-sampled cases Y = w·1{exceeds} with the
/// likelihood ratio w ≤ B of a defensive proposal.
///
/// Why its error rate holds (the bets, the two stages, the grid and its safe rounding,
/// the bounds): docs/model.md §8 ("The bounded test in full").
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoundedSequential {
    /// The criterion's limit on the exceedance fraction (e.g. 0.01).
    pub limit: f64,
    /// The error rate α of each decision.
    pub alpha: f64,
    plain: Segment,
    groups: Vec<Levels>,
}

/// Levels of the bets' grid per halving below a group's bound (adjacent levels
/// 4.4 % apart).
pub const LEVELS_PER_HALVING: u32 = 16;

/// The last level of the grid: B·2^−40.
const LAST_LEVEL: u32 = 40 * LEVELS_PER_HALVING;

/// 2^(−k/[`LEVELS_PER_HALVING`]) for every level k of the grid.
fn level_factors() -> &'static [f64] {
    static TABLE: std::sync::OnceLock<Vec<f64>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        (0..=LAST_LEVEL)
            .map(|k| (-f64::from(k) / f64::from(LEVELS_PER_HALVING)).exp2())
            .collect()
    })
}

/// The value of level `k` (at most [`LAST_LEVEL`]) below the bound `b`.
#[inline]
fn level(b: f64, k: u32) -> f64 {
    b * level_factors()[k as usize]
}

/// The levels at or above and at or below `v` in (0, `b`]: (up, down), down `None`
/// when `v` is below the last level (it is read as 0).
fn levels_of(b: f64, v: f64) -> (u32, Option<u32>) {
    let x = (b / v).log2() * f64::from(LEVELS_PER_HALVING);
    // The estimate x can be off by rounding: correct it against the levels' values.
    // up: the last level at or above v; down: the first at or below it.
    let mut up = (x.floor().max(0.0) as u32).min(LAST_LEVEL);
    while up > 0 && level(b, up) < v {
        up -= 1;
    }
    while up < LAST_LEVEL && level(b, up + 1) >= v {
        up += 1;
    }
    let mut down = (x.ceil().max(0.0) as u32).min(LAST_LEVEL + 1);
    while down <= LAST_LEVEL && level(b, down) > v {
        down += 1;
    }
    while down > 0 && down <= LAST_LEVEL + 1 && level(b, down - 1) <= v {
        down -= 1;
    }
    (up, (down <= LAST_LEVEL).then_some(down))
}

/// `v` in [0, `bound`] rounded at random to one of the two grid levels around it (or 0
/// below the last level), up with probability (v − below)/(above − below), so that the
/// result has mean `v` exactly; `u` is a uniform number in [0, 1) drawn independently
/// of `v`. An importance sampler rounds its weighted observations so before it pushes
/// them: each keeps its conditional mean p and its bound, so the test stays exact, and
/// a group then holds at most one value per level (a look costs one log per level and
/// gambler however many distinct weights there were). The variance it adds is at most
/// (4.4 % of v)²/4 per observation, negligible beside the sampling's own.
pub fn round_to_grid(bound: f64, v: f64, u: f64) -> f64 {
    if v.is_nan() || v <= 0.0 {
        return 0.0;
    }
    let v = v.min(bound);
    let (up, down) = levels_of(bound, v);
    let above = level(bound, up);
    let below = down.map_or(0.0, |k| level(bound, k));
    if above <= below {
        return above;
    }
    if u < (v - below) / (above - below) {
        above
    } else {
        below
    }
}

/// One bound's observations as the bets read them (see [`BoundedSequential`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
struct Levels {
    bound: f64,
    /// Observations equal to 0.
    zeros: u64,
    /// Positive observations rounded up to their level: count at each level (PASS bet).
    up: Vec<u64>,
    /// Positive observations rounded down (FAIL bet); those below the grid are 0 to
    /// it and not held.
    down: Vec<u64>,
    cases: u64,
    /// Exact sum and sum of squares of the observations.
    sum: f64,
    sum_sq: f64,
    /// The held levels read out for the bets, made again after each group added.
    #[serde(skip)]
    read: Compact,
}

impl Levels {
    fn new(bound: f64) -> Levels {
        Levels {
            bound,
            zeros: 0,
            up: vec![0; LAST_LEVEL as usize + 1],
            down: vec![0; LAST_LEVEL as usize + 1],
            cases: 0,
            sum: 0.0,
            sum_sq: 0.0,
            read: Compact::default(),
        }
    }

    /// Add a checked group of this bound.
    fn add(&mut self, g: &Bounded) {
        self.zeros += g.zeros;
        self.cases += g.zeros;
        for &(v, n) in g.values.iter().filter(|&&(_, n)| n > 0) {
            if v == 0.0 {
                self.zeros += n;
            } else {
                let (up, down) = levels_of(self.bound, v);
                self.up[up as usize] += n;
                if let Some(d) = down {
                    self.down[d as usize] += n;
                }
                self.sum += v * n as f64;
                self.sum_sq += v * v * n as f64;
            }
            self.cases += n;
        }
        self.read = self.compact();
    }

    /// The PASS bet's values (rounded up) and the FAIL bet's (rounded down) with
    /// their counts, and the FAIL bet's zeros: the held levels only.
    fn compact(&self) -> Compact {
        let f = level_factors();
        let held = |counts: &[u64]| -> Vec<(f64, f64)> {
            counts
                .iter()
                .zip(f)
                .filter(|(&n, _)| n > 0)
                .map(|(&n, &fk)| (self.bound * fk, n as f64))
                .collect()
        };
        let down = held(&self.down);
        let held_down: f64 = down.iter().map(|&(_, n)| n).sum();
        Compact {
            zeros: self.zeros as f64,
            up: held(&self.up),
            fail_zeros: self.cases as f64 - held_down,
            down,
        }
    }
}

/// A [`Levels`] read out for the bets: (value, count) of the held levels.
#[derive(Debug, Clone, PartialEq, Default)]
struct Compact {
    zeros: f64,
    up: Vec<(f64, f64)>,
    fail_zeros: f64,
    down: Vec<(f64, f64)>,
}

impl Compact {
    /// ln capital of the PASS bet with stake `l`, the values rounded up.
    fn log_pass(&self, l: f64, m: f64) -> f64 {
        let mut s = self.zeros * (l * m).ln_1p();
        for &(v, n) in &self.up {
            s += n * (l * (m - v)).ln_1p();
        }
        s
    }

    /// ln capital of the FAIL bet with stake `l`, the values rounded down.
    fn log_fail(&self, l: f64, m: f64) -> f64 {
        let mut s = self.fail_zeros * (-l * m).ln_1p();
        for &(v, n) in &self.down {
            s += n * (l * (v - m)).ln_1p();
        }
        s
    }
}

impl BoundedSequential {
    /// A test of "exceedance ≤ `limit`" with error rate `alpha` per decision.
    ///
    /// # Errors
    /// `limit` outside (0, 1) or `alpha` outside (0, 0.5].
    pub fn new(limit: f64, alpha: f64) -> Result<BoundedSequential, BoundedError> {
        Sequential::new(limit, alpha)?;
        Ok(BoundedSequential {
            limit,
            alpha,
            plain: Segment {
                cases: 0,
                exceeded: 0,
            },
            groups: Vec::new(),
        })
    }

    /// Add a segment of plain cases (each 1 if it exceeded, else 0) and say what the
    /// look after it decides.
    pub fn push_plain(&mut self, seg: Segment) -> Decision {
        let exceeded = seg.exceeded.min(seg.cases);
        if self.groups.is_empty() {
            self.plain.cases += seg.cases;
            self.plain.exceeded += exceeded;
        } else {
            let values = if exceeded > 0 {
                vec![(1.0, exceeded)]
            } else {
                Vec::new()
            };
            self.merge(&Bounded {
                bound: 1.0,
                zeros: seg.cases - exceeded,
                values,
            });
        }
        self.decision()
    }

    /// Add a group of bounded observations and say what the look after it decides.
    ///
    /// # Errors
    /// A bound that is not a finite number above the limit, or an observation outside
    /// [0, bound]; the test is left as it was.
    pub fn push_bounded(&mut self, group: Bounded) -> Result<Decision, BoundedError> {
        let b = group.bound;
        if !(b.is_finite() && b > self.limit) {
            return Err(BoundedError::Bound {
                bound: b,
                limit: self.limit,
            });
        }
        if let Some(&(v, _)) = group
            .values
            .iter()
            .find(|&&(v, _)| !(v.is_finite() && (0.0..=b).contains(&v)))
        {
            return Err(BoundedError::Value { value: v, bound: b });
        }
        self.merge(&group);
        Ok(self.decision())
    }

    fn merge(&mut self, g: &Bounded) {
        let at = match self
            .groups
            .iter()
            .position(|o| o.bound.to_bits() == g.bound.to_bits())
        {
            Some(i) => i,
            None => {
                self.groups.push(Levels::new(g.bound));
                self.groups.len() - 1
            }
        };
        self.groups[at].add(g);
    }

    /// ln capital of the PASS and FAIL bets at `m` (in (0, 1)).
    pub fn log_capital(&self, m: f64) -> (f64, f64) {
        let (plain_pass, plain_fail) = log_capital(m, self.plain.cases, self.plain.exceeded);
        if self.groups.is_empty() {
            return (plain_pass, plain_fail);
        }
        let (pass_c, fail_c) = bounded_stakes(m);
        let pass = pass_c.map(|c| {
            self.groups
                .iter()
                .map(|g| g.read.log_pass(c / (g.bound - m), m))
                .sum::<f64>()
        });
        let fail = fail_c.map(|c| {
            self.groups
                .iter()
                .map(|g| g.read.log_fail(c / m, m))
                .sum::<f64>()
        });
        (
            plain_pass + log_mean_exp(pass),
            plain_fail + log_mean_exp(fail),
        )
    }

    /// The decision at the last look.
    pub fn decision(&self) -> Decision {
        // Neither bet can have won when even its ceiling is short: no logs needed.
        let t = threshold(self.alpha);
        let (pass, fail) = self.log_capital_ceiling(self.limit);
        if pass < t && fail < t {
            return Decision::Continue;
        }
        decision_of(self.log_capital(self.limit), self.alpha)
    }

    /// Upper bounds of the PASS and FAIL ln capitals at `m` from the groups' sums
    /// alone: ln(1 + x) ≤ x for each observation, and an average of gamblers is at most
    /// the best one.
    fn log_capital_ceiling(&self, m: f64) -> (f64, f64) {
        let (plain_pass, plain_fail) = log_capital(m, self.plain.cases, self.plain.exceeded);
        if self.groups.is_empty() {
            return (plain_pass, plain_fail);
        }
        let best = |stakes: [f64; BOUNDED_STAKES], gain: &dyn Fn(f64, &Levels) -> f64| {
            stakes
                .iter()
                .map(|&c| self.groups.iter().map(|g| gain(c, g)).sum::<f64>())
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let (pass_c, fail_c) = bounded_stakes(m);
        let pass = best(pass_c, &|c, g| {
            c / (g.bound - m) * (g.cases as f64 * m - g.sum)
        });
        let fail = best(fail_c, &|c, g| c / m * (g.sum - g.cases as f64 * m));
        (plain_pass + pass, plain_fail + fail)
    }

    /// Observations seen (plain and bounded).
    pub fn cases(&self) -> u64 {
        self.plain.cases + self.bounded_cases()
    }

    /// Plain cases seen before the first bounded group.
    pub fn plain(&self) -> Segment {
        self.plain
    }

    /// Bounded observations seen.
    pub fn bounded_cases(&self) -> u64 {
        self.groups.iter().map(|g| g.cases).sum()
    }

    /// The mean of all observations (0 before any): unbiased for p at a fixed number
    /// of cases, since every observation has conditional mean p.
    pub fn estimate(&self) -> f64 {
        let n = self.cases();
        if n == 0 {
            return 0.0;
        }
        let sum = self.plain.exceeded as f64 + self.groups.iter().map(|g| g.sum).sum::<f64>();
        sum / n as f64
    }

    /// The mean of the bounded observations only (0 before any).
    pub fn bounded_estimate(&self) -> f64 {
        let n = self.bounded_cases();
        if n == 0 {
            0.0
        } else {
            self.groups.iter().map(|g| g.sum).sum::<f64>() / n as f64
        }
    }

    /// Anytime-valid upper confidence bound at level 1 − α: the smallest m against
    /// which the PASS bet has reached 1/α (1 when none has).
    pub fn upper_bound(&self) -> f64 {
        let won = |m: f64| self.log_capital(m).0 >= threshold(self.alpha);
        let (lo, hi) = (self.estimate().clamp(1e-12, 1.0 - 1e-9), 1.0 - 1e-9);
        if !won(hi) {
            return 1.0;
        }
        if won(lo) {
            return lo;
        }
        if self.groups.is_empty() {
            return won_edge(hi, lo, 50, won);
        }
        let gap = |m: f64| self.log_capital(m).0 - threshold(self.alpha);
        let (inside, outside) = bracket(hi, lo, &gap);
        won_edge_by_gap(inside, outside, gap)
    }

    /// Anytime-valid lower confidence bound at level 1 − α: the largest m against
    /// which the FAIL bet has reached 1/α (0 when none has).
    pub fn lower_bound(&self) -> f64 {
        let won = |m: f64| self.log_capital(m).1 >= threshold(self.alpha);
        let (lo, hi) = (1e-9, self.estimate().min(1.0 - 1e-9));
        if hi <= lo || !won(lo) {
            return 0.0;
        }
        if won(hi) {
            return hi;
        }
        if self.groups.is_empty() {
            return won_edge(lo, hi, 50, won);
        }
        let gap = |m: f64| self.log_capital(m).1 - threshold(self.alpha);
        let (inside, outside) = bracket(lo, hi, &gap);
        won_edge_by_gap(inside, outside, gap)
    }
}

#[cfg(test)]
mod bounded_tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Binomial, Distribution};
    use rand_xoshiro::Xoshiro256PlusPlus;

    const GROUP: u64 = 8192;
    const GROUPS: usize = 20;
    const STREAMS: u64 = 20_000;

    /// An importance sampler in miniature: cells of f-probability `p_f`, drawn with
    /// probability `q`, so weight w = p_f/q; a case of cell c exceeds with probability
    /// `a[c]` (its exceedance under f given the cell). Y = w·1{exceeds}, E[Y] = Σ p_f a.
    struct Toy {
        q: Vec<f64>,
        w: Vec<f64>,
        a: Vec<f64>,
        bound: f64,
    }

    impl Toy {
        fn new(p_f: &[f64], q: &[f64], a: &[f64]) -> Toy {
            let w: Vec<f64> = p_f.iter().zip(q).map(|(p, q)| p / q).collect();
            let bound = w.iter().copied().fold(0.0, f64::max);
            Toy {
                q: q.to_vec(),
                w,
                a: a.to_vec(),
                bound,
            }
        }

        fn mean(&self) -> f64 {
            (0..self.q.len())
                .map(|c| self.q[c] * self.w[c] * self.a[c])
                .sum()
        }

        /// The same proposal with every exceedance probability scaled by `k`.
        fn scaled(&self, k: f64) -> Toy {
            Toy {
                a: self.a.iter().map(|a| a * k).collect(),
                q: self.q.clone(),
                w: self.w.clone(),
                bound: self.bound,
            }
        }

        /// One group of `n` cases: multinomial counts of "exceeded in cell c".
        fn group(&self, n: u64, rng: &mut Xoshiro256PlusPlus) -> Bounded {
            let mut left = n;
            let mut rest = 1.0;
            let mut values = Vec::new();
            for c in 0..self.q.len() {
                let pc = self.q[c] * self.a[c];
                let k = if left == 0 || pc <= 0.0 {
                    0
                } else {
                    Binomial::new(left, (pc / rest).min(1.0))
                        .map(|b| b.sample(rng))
                        .unwrap_or(0)
                };
                rest -= pc;
                left -= k;
                if k > 0 {
                    values.push((self.w[c], k));
                }
            }
            Bounded {
                bound: self.bound,
                zeros: left,
                values,
            }
        }
    }

    /// Cells: a wide defensive cell at the bound (w = 2) that holds much of the
    /// exceedance, and the proposal's target cells with small weights.
    fn mixed() -> Toy {
        Toy::new(
            &[0.9, 0.08, 0.02],
            &[0.45, 0.15, 0.40],
            &[0.005, 0.00625, 0.25],
        )
    }

    /// The worst case for a PASS bet: every exceedance at the bound, Y = B·Bernoulli.
    fn at_the_bound() -> Toy {
        Toy::new(&[0.5, 0.5], &[0.25, 0.75], &[0.02, 0.0])
    }

    /// One stream: `plain` Bernoulli groups at the toy's mean, then weighted groups
    /// until a decision or `GROUPS` groups.
    fn stream(toy: &Toy, plain: u64, rng: &mut Xoshiro256PlusPlus) -> Decision {
        let mut t = BoundedSequential::new(0.01, 0.025).unwrap();
        let b = Binomial::new(GROUP, toy.mean()).unwrap();
        for _ in 0..plain {
            let d = t.push_plain(Segment {
                cases: GROUP,
                exceeded: b.sample(rng),
            });
            if d != Decision::Continue {
                return d;
            }
        }
        for _ in 0..GROUPS {
            let d = t.push_bounded(toy.group(GROUP, rng)).unwrap();
            if d != Decision::Continue {
                return d;
            }
        }
        Decision::Continue
    }

    fn rate(toy: &Toy, plain: u64, want: Decision, seed: u64) -> (f64, f64) {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let hits = (0..STREAMS)
            .filter(|_| stream(toy, plain, &mut rng) == want)
            .count() as f64;
        let r = hits / STREAMS as f64;
        (r, (r * (1.0 - r) / STREAMS as f64).sqrt().max(1e-4))
    }

    #[test]
    fn toys_have_the_intended_means() {
        assert!((mixed().mean() - 0.01).abs() < 1e-15);
        assert!((at_the_bound().mean() - 0.01).abs() < 1e-15);
        assert_eq!(mixed().bound, 2.0);
        assert_eq!(at_the_bound().bound, 2.0);
    }

    fn false_pass(name: &str, toy: &Toy, seed: u64) {
        // Weighted observations with mean exactly at the limit (and 1.2 × it), alone
        // and after a plain prefix: PASS at most α = 2.5 % of the time, plus this
        // test's own error, however many looks.
        for (k, plain) in [(1.0, 0), (1.0, 2), (1.2, 0)] {
            let (r, se) = rate(&toy.scaled(k), plain, Decision::Pass, seed + plain);
            eprintln!("{name}, p = {k}·m, {plain} plain groups: false PASS {r:.4} ± {se:.4}");
            assert!(r <= 0.025 + 3.0 * se, "{name} {k} {plain}: {r} ± {se}");
        }
    }

    #[test]
    fn bounded_false_pass_rate_at_the_limit_is_at_most_alpha_mixed() {
        false_pass("mixed", &mixed(), 21);
    }

    #[test]
    fn bounded_false_pass_rate_at_the_limit_is_at_most_alpha_at_the_bound() {
        false_pass("at the bound", &at_the_bound(), 25);
    }

    #[test]
    fn bounded_false_fail_rate_at_the_limit_is_at_most_alpha() {
        for (name, toy) in [("mixed", mixed()), ("at the bound", at_the_bound())] {
            let (r, se) = rate(&toy, 1, Decision::Fail, 31);
            eprintln!("{name}, p = m: false FAIL {r:.4} ± {se:.4}");
            assert!(r <= 0.025 + 3.0 * se, "{name}: {r} ± {se}");
        }
    }

    #[test]
    fn the_check_sees_the_excess_of_a_normal_interval_looked_at_often() {
        // Proof the false-PASS check can fail on weighted observations: the usual
        // normal 97.5 % upper bound (mean + 1.96 standard errors), judged after every
        // group as if it were the only look, passes the mixed toy at the limit well
        // over α.
        let toy = mixed();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(41);
        let n = 4_000;
        let hits = (0..n)
            .filter(|_| {
                let (mut cases, mut sum, mut sq) = (0.0, 0.0, 0.0);
                (0..GROUPS).any(|_| {
                    let g = toy.group(GROUP, &mut rng);
                    cases += g.cases() as f64;
                    sum += g.sum();
                    sq += g.sum_sq();
                    let mean = sum / cases;
                    let sd = ((sq / cases - mean * mean).max(0.0) / cases).sqrt();
                    mean + 1.96 * sd <= 0.01
                })
            })
            .count() as f64
            / n as f64;
        eprintln!("normal interval, a look per group: false PASS {hits:.4}");
        assert!(
            hits > 0.025 + 3.0 * (0.025f64 * 0.975 / n as f64).sqrt() + 0.02,
            "{hits}"
        );
    }

    #[test]
    fn weighted_rows_off_the_limit_are_decided() {
        // Power, not validity: the mixed proposal at 0.8 × and 1.25 × the limit decides
        // nearly always within `GROUPS` groups.
        let (pass, _) = rate(&mixed().scaled(0.8), 0, Decision::Pass, 51);
        let (fail, _) = rate(&mixed().scaled(1.25), 0, Decision::Fail, 52);
        eprintln!("mixed at 0.8 m: PASS {pass:.4}; at 1.25 m: FAIL {fail:.4}");
        assert!(pass > 0.9 && fail > 0.9, "{pass} {fail}");
    }

    #[test]
    fn plain_only_is_exactly_the_plain_test() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(61);
        for p in [0.004, 0.009, 0.01, 0.012, 0.03] {
            let mut a = Sequential::new(0.01, 0.025).unwrap();
            let mut b = BoundedSequential::new(0.01, 0.025).unwrap();
            let bin = Binomial::new(GROUP, p).unwrap();
            for _ in 0..8 {
                let seg = Segment {
                    cases: GROUP,
                    exceeded: bin.sample(&mut rng),
                };
                assert_eq!(a.push(seg), b.push_plain(seg), "p {p}");
                assert_eq!(a.decision(), b.decision(), "p {p}");
                // The same capital; the bounds to the bisections' resolution.
                assert!((a.upper_bound() - b.upper_bound()).abs() < 1e-12, "p {p}");
                assert!((a.lower_bound() - b.lower_bound()).abs() < 1e-12, "p {p}");
                assert_eq!(a.estimate(), b.estimate());
            }
        }
    }

    #[test]
    fn bounded_bounds_cover_the_mean_at_the_stated_rate() {
        // Anytime-valid: the upper bound stays above the mean at every look in at
        // least 1 − α of the streams, and so does the lower bound below it.
        let toy = mixed().scaled(0.9);
        let p = toy.mean();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(71);
        let n = 1_000;
        let (mut hi_missed, mut lo_missed) = (0, 0);
        for _ in 0..n {
            let mut t = BoundedSequential::new(0.01, 0.025).unwrap();
            let (mut hi, mut lo) = (false, false);
            for _ in 0..8 {
                t.push_bounded(toy.group(GROUP, &mut rng)).unwrap();
                hi |= t.upper_bound() < p;
                lo |= t.lower_bound() > p;
            }
            hi_missed += u64::from(hi);
            lo_missed += u64::from(lo);
        }
        let tol = 0.025 + 3.0 * (0.025f64 * 0.975 / n as f64).sqrt();
        let (h, l) = (hi_missed as f64 / n as f64, lo_missed as f64 / n as f64);
        eprintln!("upper bound missed {h:.4}, lower bound missed {l:.4}");
        assert!(h <= tol && l <= tol, "{h} {l}");
    }

    #[test]
    fn bounds_agree_with_the_decision_and_bracket_the_estimate() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(81);
        for k in [0.3, 0.8, 1.0, 1.3, 3.0] {
            let toy = mixed().scaled(k);
            let mut t = BoundedSequential::new(0.01, 0.025).unwrap();
            for _ in 0..5 {
                let d = t.push_bounded(toy.group(GROUP, &mut rng)).unwrap();
                bounds_agree(
                    d,
                    [t.lower_bound(), t.upper_bound()],
                    t.estimate(),
                    &k.to_string(),
                );
            }
        }
    }

    #[test]
    fn bad_bounds_and_observations_are_refused() {
        let mut t = BoundedSequential::new(0.01, 0.025).unwrap();
        let g = |bound: f64, v: f64| Bounded {
            bound,
            zeros: 10,
            values: vec![(v, 1)],
        };
        assert!(t.push_bounded(g(0.005, 0.001)).is_err());
        assert!(t.push_bounded(g(f64::NAN, 0.5)).is_err());
        assert!(t.push_bounded(g(f64::INFINITY, 0.5)).is_err());
        assert!(t.push_bounded(g(2.0, 2.5)).is_err());
        assert!(t.push_bounded(g(2.0, -0.1)).is_err());
        assert!(t.push_bounded(g(2.0, f64::NAN)).is_err());
        assert_eq!(t.cases(), 0, "a refused group leaves the test as it was");
        assert!(t.push_bounded(g(2.0, 2.0)).is_ok());
        assert_eq!(t.cases(), 11);
        assert!(BoundedSequential::new(0.0, 0.025).is_err());
        assert!(BoundedSequential::new(0.01, 0.9).is_err());
    }

    #[test]
    fn groups_of_one_bound_merge_into_their_totals() {
        let mut a = BoundedSequential::new(0.01, 0.025).unwrap();
        let mut b = BoundedSequential::new(0.01, 0.025).unwrap();
        let one = |z: u64, v: Vec<(f64, u64)>| Bounded {
            bound: 2.0,
            zeros: z,
            values: v,
        };
        a.push_bounded(one(100, vec![(0.5, 2), (0.25, 1)])).unwrap();
        a.push_bounded(one(50, vec![(0.5, 1)])).unwrap();
        b.push_bounded(one(150, vec![(0.25, 1), (0.5, 3)])).unwrap();
        assert_eq!(a.log_capital(0.01), b.log_capital(0.01));
        assert_eq!(a.cases(), 154);
    }

    #[test]
    fn the_grid_rounds_each_bet_its_safe_way() {
        // Many distinct values off the grid: the PASS capital read on the grid is at
        // most the exact one and the FAIL capital too, each short of it by no more than
        // one grid step (4.4 %) of every value can cost; values on the grid are read
        // exactly.
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(91);
        let b = 2.0;
        let values: Vec<(f64, u64)> = (0..3000)
            .map(|_| (b * rand::RngExt::random::<f64>(&mut rng).powi(3), 1))
            .collect();
        let mut t = BoundedSequential::new(0.01, 0.025).unwrap();
        t.push_bounded(Bounded {
            bound: b,
            zeros: 50_000,
            values: values.clone(),
        })
        .unwrap();
        assert!(t.groups[0].up.iter().filter(|&&n| n > 0).count() < values.len());
        let halving = f64::from(LEVELS_PER_HALVING);
        let (step_up, step_down) = ((1.0 / halving).exp2() - 1.0, 1.0 - (-1.0 / halving).exp2());
        for m in [0.005, 0.01, 0.02] {
            for c in [0.05, 0.5, 0.9] {
                let l = c / (b - m);
                let exact: f64 = 50_000.0 * (l * m).ln_1p()
                    + values
                        .iter()
                        .map(|&(v, _)| (l * (m - v)).ln_1p())
                        .sum::<f64>();
                let grid = t.groups[0].read.log_pass(l, m);
                // Each factor moves by at most l·(v⁺ − v)/(1 + l(m − v⁺)), v⁺ − v ≤ v·step.
                let loss: f64 = values
                    .iter()
                    .map(|&(v, _)| l * v * step_up / (1.0 + l * (m - b)))
                    .sum();
                assert!(
                    grid <= exact && grid >= exact - loss - 1e-9,
                    "{grid} {exact} {loss}"
                );
                let l = c / m;
                let exact: f64 = 50_000.0 * (-l * m).ln_1p()
                    + values
                        .iter()
                        .map(|&(v, _)| (l * (v - m)).ln_1p())
                        .sum::<f64>();
                let grid = t.groups[0].read.log_fail(l, m);
                let loss: f64 = values
                    .iter()
                    .map(|&(v, _)| l * v * step_down / (1.0 - l * m))
                    .sum();
                assert!(
                    grid <= exact && grid >= exact - loss - 1e-9,
                    "{grid} {exact} {loss}"
                );
            }
        }
        for k in [0, 1, 15, 16, 100, LAST_LEVEL] {
            let v = level(b, k);
            assert_eq!(levels_of(b, v), (k, Some(k)), "level {k}");
        }
        assert_eq!(levels_of(b, 1e-300), (LAST_LEVEL, None));
    }

    #[test]
    fn rounding_to_the_grid_keeps_the_mean_and_the_bound() {
        let b = 2.0;
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(93);
        for v in [1e-15, 0.003, 0.0123, 0.5, 1.37, 2.0] {
            let n = 200_000;
            let (mut sum, mut seen) = (0.0, std::collections::BTreeSet::new());
            for _ in 0..n {
                let r = round_to_grid(b, v, rand::RngExt::random::<f64>(&mut rng));
                assert!((0.0..=b).contains(&r));
                seen.insert(r.to_bits());
                sum += r;
            }
            assert!(seen.len() <= 2, "{v}: {} values", seen.len());
            let (lo, hi) = levels_of(b, v);
            let step = level(b, lo) - lo_value(b, hi);
            let se = 0.5 * step / (n as f64).sqrt();
            assert!(
                (sum / n as f64 - v).abs() <= 5.0 * se + 1e-15,
                "{v}: {}",
                sum / n as f64
            );
        }
        assert_eq!(round_to_grid(b, 0.0, 0.3), 0.0);
        assert_eq!(round_to_grid(b, level(b, 7), 0.99), level(b, 7));
    }

    fn lo_value(b: f64, k: Option<u32>) -> f64 {
        k.map_or(0.0, |k| level(b, k))
    }
}
