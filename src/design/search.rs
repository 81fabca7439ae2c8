//! The search for one row: which rig of the row's options passes the criteria at every
//! temperature — the solver's rig first, then screening, refinement and the sequential
//! test ([`RowSearch`]); where none passes, [`RowSearch::best_part`] tells where a rig
//! passes part of the row. The steps and why: see docs/design.md, *How the design
//! reaches its chart* (one row's search).

use std::collections::HashMap;

use rayon::prelude::*;

use crate::data::design_space::Objective;
use crate::design::eval::{Judge, Parts, RigKey, Tally, TallyCache, Trial, MASS_SLICES};
use crate::design::floor::RowFloor;
use crate::design::options::{Choice, Options};
use crate::verdict::validate::Verdict;

/// How many cases the search spends at each stage (per row and temperature).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchCaseBudget {
    /// Cases of a screening evaluation.
    pub screen_cases: u64,
    /// Cases of a refining evaluation.
    pub refine_cases: u64,
    /// First cases of the sequential test.
    pub test_cases: u64,
    /// Most cases of the sequential test.
    pub test_max_cases: u64,
    /// Most level combinations refined per row.
    pub refine_combos: usize,
    /// A combination is refined when its screened excess is at most this, in fraction
    /// points above the limit (or it is the best one); screening gives up on one that
    /// stays this far above the best so far.
    pub refine_within: f64,
    /// A part of a row counts as passed by a tested rig when its estimate is at most
    /// this fraction of each allowance (room for the part's own search and test).
    pub part_safety: f64,
}

impl SearchCaseBudget {
    /// The budget of a chart validated with `cases` per row and temperature: screening
    /// at 1/32, refining at 1/4, testing from the refined cases (the test looks first at
    /// what refining counted, so a clear verdict costs nothing more) to 4 × `cases`.
    pub fn for_cases(cases: u64) -> SearchCaseBudget {
        let batch = crate::model::descent::BATCH as u64;
        let round = |n: u64| (n / batch).max(1) * batch;
        let refine_cases = round(cases / 4).max(512);
        SearchCaseBudget {
            screen_cases: round(cases / 32).max(256),
            refine_cases,
            test_cases: refine_cases.min(cases.max(1)),
            test_max_cases: cases.saturating_mul(4).max(1),
            refine_combos: 3,
            refine_within: 0.02,
            part_safety: 0.8,
        }
    }
}

/// A rig that passed the search's test, or the best one found.
#[derive(Debug, Clone, PartialEq)]
pub struct Found {
    /// The rig.
    pub choice: Choice,
    /// Its verdict on the search's stream.
    pub verdict: Verdict,
    /// Its largest excess over the criteria, fraction points (negative: below).
    pub excess: f64,
    /// The temperature of that excess, K.
    pub worst_temperature_k: f64,
    /// Cases per temperature the verdict rests on (the most at any temperature).
    pub cases: u64,
}

/// What the search of one row found.
#[derive(Debug, Clone, PartialEq)]
pub struct RowSearchOutcome {
    /// Rigs that passed the test, best first by the objective.
    pub passed: Vec<Found>,
    /// The rig with the smallest excess found (the row's best when nothing passes).
    pub best: Found,
    /// Every rig tested (one per level combination refined).
    pub tested: Vec<Found>,
    /// Distinct rigs evaluated.
    pub candidates: usize,
    /// Cases simulated, over all temperatures.
    pub cases: u64,
}

/// The search state of one row: every tally so far, by rig.
pub struct RowSearch<'a> {
    judge: &'a Judge<'a>,
    options: &'a Options,
    budget: SearchCaseBudget,
    objective: &'a [Objective],
    tallies: HashMap<Choice, Vec<Tally>>,
    spent: u64,
    start: Option<(usize, usize)>,
    cache: Option<&'a TallyCache>,
}

/// A part of a row that a tested rig passes with room: where to cut.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// Lightest load of the part, kg.
    pub from_kg: f64,
    /// Heaviest load of the part, kg.
    pub to_kg: f64,
    /// Probe length of the rig that passes it, m (where its search starts).
    pub probe_m: f64,
    /// Delay of that rig, s.
    pub delay_s: f64,
}

impl<'a> RowSearch<'a> {
    /// A search of `options`.
    pub fn new(
        judge: &'a Judge<'a>,
        options: &'a Options,
        budget: SearchCaseBudget,
        objective: &'a [Objective],
    ) -> RowSearch<'a> {
        RowSearch {
            judge,
            options,
            budget,
            objective,
            tallies: HashMap::new(),
            spent: 0,
            start: None,
            cache: None,
        }
    }

    /// Continue the counts other searches of the design made (and leave this one's
    /// there for the next).
    pub fn with_cache(mut self, cache: &'a TallyCache) -> RowSearch<'a> {
        self.cache = Some(cache);
        self
    }

    /// Cases simulated so far, over all temperatures.
    pub fn spent(&self) -> u64 {
        self.spent
    }

    /// Distinct rigs evaluated so far.
    pub fn candidates(&self) -> usize {
        self.tallies.len()
    }

    /// Bring the `parts` of every rig of `choices` to `cases` at the temperatures
    /// `temps` (indices), in parallel; the result does not depend on the thread count.
    fn extend_with(&mut self, choices: &[Choice], temps: &[usize], cases: u64, parts: Parts) {
        let n_t = self.judge.environment.temperatures_k.len();
        let (options, cache) = (self.options, self.cache);
        let mut work: Vec<(Choice, Vec<Tally>)> = choices
            .iter()
            .map(|c| {
                let t = self.tallies.remove(c).unwrap_or_else(|| {
                    cache
                        .and_then(|k| k.get(&RigKey::of(&options.row(*c))))
                        .filter(|t| t.len() == n_t)
                        .unwrap_or_else(|| vec![Tally::default(); n_t])
                });
                (*c, t)
            })
            .collect();
        let judge = self.judge;
        let spent: u64 = work
            .par_iter_mut()
            .map(|(c, tallies)| {
                let trial: Trial = judge.trial(&options.row(*c));
                tallies
                    .par_iter_mut()
                    .enumerate()
                    .filter(|(ti, _)| temps.contains(ti))
                    .map(|(ti, t)| {
                        let before = t.total_cases();
                        judge.extend_parts(&trial, ti, t, cases, parts);
                        t.total_cases().saturating_sub(before)
                    })
                    .sum::<u64>()
            })
            .sum();
        self.spent += spent;
        if let Some(k) = cache {
            for (c, t) in &work {
                k.put(RigKey::of(&options.row(*c)), t);
            }
        }
        self.tallies.extend(work);
    }

    fn all_temps(&self) -> Vec<usize> {
        (0..self.judge.environment.temperatures_k.len()).collect()
    }

    /// Largest excess of `c` over the temperatures, and where (index).
    fn excess(&self, c: &Choice) -> (f64, usize) {
        self.tallies.get(c).map_or((f64::INFINITY, 0), |ts| {
            ts.iter()
                .enumerate()
                .map(|(i, t)| (self.judge.excess(t), i))
                .fold((f64::NEG_INFINITY, 0), |a, b| if b.0 > a.0 { b } else { a })
        })
    }

    /// Scores of `choices` at `cases`, in their order. Rigs judged load by load count
    /// the row's ends only: a rig fails there first, and the mass slices of its loads
    /// uniform over the row are counted only where a row is to be cut
    /// ([`RowSearch::count_slices`]).
    fn scores(&mut self, choices: &[Choice], cases: u64) -> Vec<f64> {
        let temps = self.all_temps();
        self.extend_with(choices, &temps, cases, Parts::Ends);
        choices.iter().map(|c| self.excess(c).0).collect()
    }

    /// Pattern search over probe and delay from `start` at `cases`, with initial steps
    /// `steps` (grid indices): the four axis neighbours, then the four diagonal ones
    /// when no axis move is better, moving to the best strictly better; steps halve
    /// when nothing is better, down to one. The search gives up on a combination whose
    /// score is still above `cutoff` when its steps halve. Returns the best rig and its
    /// score.
    fn pattern(
        &mut self,
        start: Choice,
        cases: u64,
        steps: (usize, usize),
        cutoff: f64,
    ) -> (Choice, f64) {
        let (np, nd) = (self.options.probes_m.len(), self.options.delays_s.len());
        let mut x = start;
        let mut fx = self.scores(&[x], cases)[0];
        let (mut sp, mut sd) = steps;
        let at = |x: Choice, dp: i64, dd: i64, sp: usize, sd: usize| {
            let p = x.probe as i64 + dp * sp as i64;
            let d = x.delay as i64 + dd * sd as i64;
            ((0..np as i64).contains(&p) && (0..nd as i64).contains(&d)).then_some(Choice {
                probe: p as usize,
                delay: d as usize,
                ..x
            })
        };
        // A bound on the moves: the grid crossed a few times at every step size.
        for _ in 0..(4 * (np + nd) + 16) {
            let mut moved = false;
            for ring in [
                [(1, 0), (-1, 0), (0, 1), (0, -1)],
                [(1, 1), (1, -1), (-1, 1), (-1, -1)],
            ] {
                let mut around: Vec<Choice> = ring
                    .iter()
                    .filter_map(|&(dp, dd)| at(x, dp, dd, sp, sd))
                    .filter(|c| *c != x)
                    .collect();
                around.dedup();
                let f = self.scores(&around, cases);
                let best = around
                    .iter()
                    .zip(&f)
                    .filter(|(_, &s)| s < fx)
                    .min_by(|a, b| a.1.total_cmp(b.1).then(a.0.cmp(b.0)));
                if let Some((c, &s)) = best {
                    x = *c;
                    fx = s;
                    moved = true;
                    break;
                }
            }
            if moved {
                continue;
            }
            if (sp <= 1 && sd <= 1) || fx > cutoff {
                break;
            }
            sp = sp.div_ceil(2).max(1);
            sd = sd.div_ceil(2).max(1);
        }
        (x, fx)
    }

    /// The sequential test of `c` on the search's stream: all temperatures from the
    /// test budget, doubling the cases of those still straddling a limit.
    pub fn test(&mut self, c: Choice) -> Found {
        let mut open = self.all_temps();
        let mut cases = self.budget.test_cases;
        let mut verdict;
        let mut first = true;
        loop {
            // The first look brings the ends (or, for loads judged together, the row)
            // to the test's first cases (what refining counted); later ones only the
            // parts still open.
            let parts = if first { Parts::Ends } else { Parts::Open };
            self.extend_with(&[c], &open, cases, parts);
            first = false;
            let tallies = &self.tallies[&c];
            verdict = Verdict::Pass;
            let mut still = Vec::new();
            for &ti in &open {
                match self.judge.verdict(&tallies[ti]) {
                    Verdict::Fail => verdict = Verdict::Fail,
                    Verdict::Undecided => still.push(ti),
                    Verdict::Pass => {}
                }
            }
            if verdict == Verdict::Fail {
                break;
            }
            if still.is_empty() {
                break;
            }
            if cases >= self.budget.test_max_cases {
                verdict = Verdict::Undecided;
                break;
            }
            open = still;
            cases = cases.saturating_mul(2).min(self.budget.test_max_cases);
        }
        self.found(c, verdict)
    }

    fn found(&self, c: Choice, verdict: Verdict) -> Found {
        let (excess, ti) = self.excess(&c);
        Found {
            choice: c,
            verdict,
            excess,
            worst_temperature_k: self.judge.environment.temperatures_k[ti],
            cases: self.tallies.get(&c).map_or(0, |ts| {
                ts.iter().map(|t| t.judged_cases()).max().unwrap_or(0)
            }),
        }
    }

    /// The verdict of the tallies of `c` as they stand: fail at any temperature, pass
    /// at all, else undecided.
    fn verdict_of(&self, c: &Choice) -> Verdict {
        let Some(ts) = self.tallies.get(c) else {
            return Verdict::Undecided;
        };
        let v: Vec<Verdict> = ts.iter().map(|t| self.judge.verdict(t)).collect();
        if v.contains(&Verdict::Fail) {
            Verdict::Fail
        } else if v.iter().all(|&x| x == Verdict::Pass) {
            Verdict::Pass
        } else {
            Verdict::Undecided
        }
    }

    /// How well `f` meets the objective after `rows` (smaller is better), in the
    /// data's order: motors, settings changed from the solver's, excess.
    fn rank(&self, f: &Found) -> Vec<f64> {
        let solver = self.options.solver_rig();
        let row = self.options.row(f.choice);
        self.objective
            .iter()
            .filter_map(|o| match o {
                Objective::Rows => None,
                Objective::Motors => Some(f64::from(self.options.motors(f.choice))),
                Objective::Settings => Some(
                    f64::from(u8::from(row.probe_length_m != solver.probe_length_m))
                        + f64::from(u8::from(row.delay_s != solver.delay_s)),
                ),
                Objective::Exceedance => Some(f.excess),
            })
            .collect()
    }

    /// One screening pattern search from `start`, given up early when it stays far
    /// above `best`.
    fn screen_one(
        &mut self,
        start: Choice,
        steps: (usize, usize),
        best: Option<(Choice, f64)>,
    ) -> (Choice, f64) {
        let cutoff = best.map_or(f64::INFINITY, |b| b.1 + self.budget.refine_within);
        self.pattern(start, self.budget.screen_cases, steps, cutoff)
    }

    /// Start the pattern searches at the grid values nearest `probe_m` and `delay_s`
    /// (the settings of the row this one was cut from) instead of the solver's.
    pub fn start_near(mut self, probe_m: f64, delay_s: f64) -> RowSearch<'a> {
        let nearest = |values: &[f64], x: f64| {
            (0..values.len())
                .min_by(|&a, &b| (values[a] - x).abs().total_cmp(&(values[b] - x).abs()))
                .unwrap_or(0)
        };
        self.start = Some((
            nearest(&self.options.probes_m, probe_m),
            nearest(&self.options.delays_s, delay_s),
        ));
        self
    }

    /// Run the search (see the module documentation).
    pub fn run(&mut self) -> RowSearchOutcome {
        let o = self.options;
        let (np, nd) = (o.probes_m.len(), o.delays_s.len());
        let solver = o.solver_choice();
        let (p0, d0) = self
            .start
            .unwrap_or_else(|| solver.map_or((np / 2, nd / 2), |c| (c.probe, c.delay)));
        let steps = ((np / 8).max(1), (nd / 8).max(1));
        // The solver's rig first: kept when it passes.
        if let Some(s) = solver {
            let screened = self.scores(&[s], self.budget.screen_cases)[0];
            if screened <= self.budget.refine_within {
                let f = self.test(s);
                if f.verdict == Verdict::Pass {
                    return self.outcome(vec![f], Vec::new());
                }
            }
        }
        // 1. Screen: every cluster × primary level with the solver's sustainer level,
        //    then every sustainer level for the closest of those; each pattern search
        //    starts from the best settings so far, and one that stays far above the
        //    best so far is given up early.
        let solver_sustainer = solver.map_or(o.sustainer.len() / 2, |c| c.sustainer);
        let mut pairs: Vec<(usize, usize)> = (0..o.parachutes.len())
            .flat_map(|a| (0..o.primary.len()).map(move |b| (a, b)))
            .collect();
        if let Some(s) = solver {
            pairs.sort_by_key(|&(a, b)| (a, b) != (s.parachutes, s.primary));
        }
        let mut screened: Vec<(Choice, f64)> = Vec::new();
        let mut best: Option<(Choice, f64)> = None;
        let place = |c: (usize, usize, usize), from: Option<Choice>| {
            let (probe, delay) = from.map_or((p0, d0), |x| (x.probe, x.delay));
            Choice {
                parachutes: c.0,
                primary: c.1,
                sustainer: c.2,
                probe,
                delay,
            }
        };
        for &(a, b) in &pairs {
            let start = place((a, b, solver_sustainer), best.map(|b| b.0));
            let r = self.screen_one(start, steps, best);
            if best.is_none_or(|b| r.1 < b.1) {
                best = Some(r);
            }
            screened.push(r);
        }
        let mut closest: Vec<(Choice, f64)> = screened.clone();
        closest.sort_by(|x, y| x.1.total_cmp(&y.1).then(x.0.cmp(&y.0)));
        closest.truncate(self.budget.refine_combos);
        for (c, _) in closest {
            for sustainer in (0..o.sustainer.len()).filter(|&s| s != solver_sustainer) {
                let start = place((c.parachutes, c.primary, sustainer), Some(c));
                let r = self.screen_one(start, steps, best);
                if best.is_none_or(|b| r.1 < b.1) {
                    best = Some(r);
                }
                screened.push(r);
            }
        }
        let best_score = best.map_or(f64::INFINITY, |b| b.1);
        // 2. Refine the closest, fewest motors first among them.
        let mut near: Vec<(Choice, f64)> = screened
            .iter()
            .copied()
            .filter(|s| s.1 <= self.budget.refine_within || s.1 <= best_score)
            .collect();
        near.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        near.truncate(self.budget.refine_combos);
        near.sort_by(|a, b| {
            o.motors(a.0)
                .cmp(&o.motors(b.0))
                .then(a.1.total_cmp(&b.1))
                .then(a.0.cmp(&b.0))
        });
        let mut found = Vec::new();
        for (c, _) in near {
            let (x, _) = self.pattern(c, self.budget.refine_cases, (1, 1), f64::INFINITY);
            // 3. Test.
            found.push(self.test(x));
        }
        let passed: Vec<Found> = found
            .iter()
            .filter(|f| f.verdict == Verdict::Pass)
            .cloned()
            .collect();
        self.outcome(passed, found)
    }

    /// Count the loads uniform over the row, to the refining cases, for every rig
    /// refined or tested whose ends were counted that far: where a row is to be cut,
    /// their mass slices tell where a part of it passes ([`RowSearch::best_part`]).
    pub fn count_slices(&mut self) {
        let refine = self.budget.refine_cases;
        let mut rigs: Vec<Choice> = self
            .tallies
            .iter()
            .filter(|(_, ts)| {
                ts.iter()
                    .all(|t| t.judged_cases() >= refine && t.cases < refine)
            })
            .map(|(c, _)| *c)
            .collect();
        rigs.sort();
        let temps = self.all_temps();
        self.extend_with(&rigs, &temps, refine, Parts::All);
    }

    /// The widest part of the row that a rig refined or tested on it passes with room
    /// (estimate at most [`SearchCaseBudget::part_safety`] × each allowance at every
    /// temperature), such that the part and what is left on either side are each empty
    /// or allowed by `floor`, and the part is not the whole row. A part at
    /// either end of the row is preferred (one cut, not two): a part in the middle is
    /// taken only when no end part passes.
    pub fn best_part(&self, floor: &RowFloor) -> Option<Part> {
        self.widest_part(floor, true)
            .or_else(|| self.widest_part(floor, false))
    }

    fn widest_part(&self, floor: &RowFloor, at_an_end: bool) -> Option<Part> {
        let o = self.options;
        let width = o.to_kg - o.from_kg;
        let edge = |i: usize| -> f64 {
            match i {
                0 => o.from_kg,
                MASS_SLICES => o.to_kg,
                _ => (o.from_kg + width * i as f64 / MASS_SLICES as f64).round(),
            }
        };
        let fits = |a: f64, b: f64| {
            let piece = |x: f64, y: f64| y - x == 0.0 || floor.allows(x, y);
            floor.allows(a, b) && piece(o.from_kg, a) && piece(b, o.to_kg) && b - a < width
        };
        let criteria = &self.judge.acceptance.criteria;
        let min_cases = (self.budget.refine_cases / 4).max(1);
        let mut rigs: Vec<(&Choice, &Vec<Tally>)> = self
            .tallies
            .iter()
            .filter(|(_, ts)| ts.iter().all(|t| t.cases >= self.budget.refine_cases))
            .collect();
        rigs.sort_by(|a, b| a.0.cmp(b.0));
        let mut best: Option<Part> = None;
        for (choice, tallies) in rigs {
            for i in 0..MASS_SLICES {
                for j in (i + 1)..=MASS_SLICES {
                    let (from_kg, to_kg) = (edge(i), edge(j));
                    if (at_an_end && i != 0 && j != MASS_SLICES)
                        || !fits(from_kg, to_kg)
                        || best
                            .as_ref()
                            .is_some_and(|b| b.to_kg - b.from_kg >= to_kg - from_kg)
                    {
                        continue;
                    }
                    let within = |n: u64, above: &[u64]| {
                        n >= min_cases
                            && criteria.iter().zip(above).all(|(c, &k)| {
                                k as f64 / n as f64 <= self.budget.part_safety * c.max_fraction
                            })
                    };
                    // Judged load by load, a part that holds an end of the row holds
                    // that end's own load too.
                    let ok = tallies.iter().all(|t| {
                        let (n, above) = t.counts.slices(i..j);
                        let end =
                            |k: usize| t.ends.get(k).is_none_or(|e| within(e.cases, &e.above));
                        within(n, &above) && (i != 0 || end(0)) && (j != MASS_SLICES || end(1))
                    });
                    if ok {
                        best = Some(Part {
                            from_kg,
                            to_kg,
                            probe_m: o.probes_m[choice.probe],
                            delay_s: o.delays_s[choice.delay],
                        });
                    }
                }
            }
        }
        best
    }

    fn outcome(&self, mut passed: Vec<Found>, tested: Vec<Found>) -> RowSearchOutcome {
        passed.sort_by(|a, b| {
            let (ra, rb) = (self.rank(a), self.rank(b));
            ra.partial_cmp(&rb)
                .unwrap_or(std::cmp::Ordering::Equal)
                .then(a.choice.cmp(&b.choice))
        });
        let best = passed.first().cloned().unwrap_or_else(|| {
            // The smallest excess of anything evaluated at the most cases.
            let most = self
                .tallies
                .values()
                .map(|ts| ts.iter().map(|t| t.judged_cases()).min().unwrap_or(0))
                .max()
                .unwrap_or(0);
            let c = self
                .tallies
                .iter()
                .filter(|(_, ts)| ts.iter().map(|t| t.judged_cases()).min().unwrap_or(0) == most)
                .map(|(c, _)| (*c, self.excess(c).0))
                .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
                .map_or(
                    Choice {
                        parachutes: 0,
                        primary: 0,
                        sustainer: 0,
                        probe: 0,
                        delay: 0,
                    },
                    |(c, _)| c,
                );
            self.found(c, self.verdict_of(&c))
        });
        // The best rig when nothing passed: the smallest excess among the tested.
        let best = if passed.is_empty() {
            tested
                .iter()
                .min_by(|a, b| a.excess.total_cmp(&b.excess).then(a.choice.cmp(&b.choice)))
                .cloned()
                .unwrap_or(best)
        } else {
            best
        };
        RowSearchOutcome {
            passed,
            best,
            tested,
            candidates: self.tallies.len(),
            cases: self.spent,
        }
    }
}
