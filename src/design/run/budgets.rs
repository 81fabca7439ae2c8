//! The chart designed under budgets of distinct field settings: the sets grown a pair
//! of values at a time from the free design's choices, the rows not yet passing
//! designed within each, and the trade-off of every budget (see [`super::design`]).

use super::{all_pass, DesignCaseBudget, Designer, Row};
use crate::data::Dataset;
use crate::design::eval::TallyCache;
use crate::design::result::{FieldSettings, SettingsBudgetStep};
use crate::solver::RiggingRow;
use crate::verdict::validate::{ValidationPlan, Verdict};

/// Budgets designed past the data's, for the trade-off (when they still gain).
const EXTRA_BUDGETS: usize = 1;

/// The designs of a chart under budgets of distinct field settings (see [`design`]):
/// what they share, and what they spent.
pub(super) struct SettingsBudgets<'r, 'a> {
    pub(super) data: &'a Dataset,
    pub(super) plan: &'a ValidationPlan,
    pub(super) budget: DesignCaseBudget,
    pub(super) cache: &'r TallyCache,
    /// The segments of the chart (the solver's rows, the narrow ones joined).
    pub(super) segments: &'r [RiggingRow],
    /// The whole field sets.
    pub(super) whole: &'r FieldSettings,
    /// The chart designed with every value of the sets free per row.
    pub(super) free: &'r [Vec<Row>],
    /// Most distinct probe lengths (`None`: the whole set per row).
    pub(super) np: Option<usize>,
    /// Most distinct delays (`None`: the whole set per row).
    pub(super) nd: Option<usize>,
    /// Cases the segments designed anew spent, over every budget.
    pub(super) spent: u64,
    /// Loads confirmed by those designs.
    pub(super) confirmations: u64,
}

/// The sets grown a pair of values at a time, and the design within each.
struct Grown {
    /// Each budget's design (its segments' rows) and its sets, from one value up.
    steps: Vec<(Vec<Vec<Row>>, FieldSettings)>,
    /// Each budget's step of the trade-off.
    tradeoff: Vec<SettingsBudgetStep>,
    /// The probe lengths grown, in the order they were added.
    ps: Vec<f64>,
    /// The delays grown, in the order they were added.
    ds: Vec<f64>,
}

impl SettingsBudgets<'_, '_> {
    /// The chart at the data's budget: its segments' rows, its field settings, and the
    /// trade-off of every budget designed (without the per-row design). `progress` is
    /// called once per segment of the first budget.
    pub(super) fn run(
        &mut self,
        progress: &(dyn Fn() + Sync),
    ) -> (Vec<Vec<Row>>, FieldSettings, Vec<SettingsBudgetStep>) {
        let want = self.np.unwrap_or(1).max(self.nd.unwrap_or(1));
        let Grown {
            mut steps,
            mut tradeoff,
            ps,
            ds,
        } = self.grow(want, progress);
        // The chart's budget: the step that reached it (or the last, where a larger
        // budget gained nothing); where the two budgets differ, the sets at their
        // budgets designed from the step of the smaller.
        let equal = match (self.np, self.nd) {
            (Some(a), Some(b)) => a == b,
            _ => true,
        };
        let (chosen, settings) = if equal {
            let i = (want - 1).min(steps.len() - 1);
            tradeoff[i].chosen = true;
            steps.swap_remove(i)
        } else {
            let low = self.np.unwrap_or(want).min(self.nd.unwrap_or(want));
            let held = self.sets(&ps, &ds, self.np, self.nd);
            let base = steps.get(low - 1).or(steps.last()).map(|s| &s.0);
            let rows = self.within(&held, base, &|| {});
            let mut step = SettingsBudgetStep::of(self.np, self.nd, &held, &rows);
            step.chosen = true;
            tradeoff.push(step);
            (rows, held)
        };
        (chosen, settings, tradeoff)
    }

    /// Grow the sets a pair at a time (a budget of `None` keeps the whole set), from
    /// one value of each up to `want` and [`EXTRA_BUDGETS`] past it, designing the rows
    /// not yet passing within each; stopped early where every row passes past `want`,
    /// or where a larger budget would design the same chart.
    fn grow(&mut self, want: usize, progress: &(dyn Fn() + Sync)) -> Grown {
        let (np, nd) = (self.np, self.nd);
        let (marks_p, marks_d) = (&self.whole.probe_lengths_m, &self.whole.delays_s);
        let limit = (want + EXTRA_BUDGETS).min(marks_p.len().max(marks_d.len()));
        let mut grown = Grown {
            steps: Vec::new(),
            tradeoff: Vec::new(),
            ps: Vec::new(),
            ds: Vec::new(),
        };
        for k in 1..=limit {
            let base = grown.steps.last().map(|(rows, _)| rows);
            let failing: Vec<usize> = (0..self.segments.len())
                .filter(|&i| base.is_none_or(|b| !all_pass(&b[i])))
                .collect();
            if failing.is_empty() && k > want {
                break;
            }
            let (add_p, add_d) = next_pair(self.free, &failing, &grown.ps, &grown.ds, np, nd);
            if k > 1 && add_p.is_none() && add_d.is_none() {
                // No row not passing chose a value outside the sets when free: a larger
                // budget would design the same chart.
                break;
            }
            grown.ps.extend(add_p);
            grown.ds.extend(add_d);
            let held = self.sets(&grown.ps, &grown.ds, np.map(|_| k), nd.map(|_| k));
            let tick: &(dyn Fn() + Sync) = if k == 1 { progress } else { &|| {} };
            let rows = self.within(&held, base, tick);
            grown.tradeoff.push(SettingsBudgetStep::of(
                np.map(|_| k),
                nd.map(|_| k),
                &held,
                &rows,
            ));
            grown.steps.push((rows, held));
        }
        grown
    }

    /// The sets with the first `kp` and `kd` values of `ps` and `ds` grown (`None`: the
    /// whole set).
    fn sets(&self, ps: &[f64], ds: &[f64], kp: Option<usize>, kd: Option<usize>) -> FieldSettings {
        let take = |all: &[f64], grown: &[f64], k: Option<usize>| match k {
            None => all.to_vec(),
            Some(k) => {
                let mut v: Vec<f64> = grown.iter().copied().take(k).collect();
                v.sort_by(f64::total_cmp);
                v
            }
        };
        FieldSettings {
            probe_lengths_m: take(&self.whole.probe_lengths_m, ps, kp),
            delays_s: take(&self.whole.delays_s, ds, kd),
        }
    }

    /// The segments designed within `held`, keeping `base`'s passing rows (or the
    /// free design's where they are settable); the cases the segments designed anew
    /// spent and the confirmations made are counted.
    fn within(
        &mut self,
        held: &FieldSettings,
        base: Option<&Vec<Vec<Row>>>,
        tick: &(dyn Fn() + Sync),
    ) -> Vec<Vec<Row>> {
        let designer = Designer::new(self.data, self.plan, self.budget, held, self.cache, tick);
        let (rows, new_cases) = designer.within(self.segments, base, self.free);
        self.spent += new_cases;
        self.confirmations += designer.loads_confirmed.into_inner();
        rows
    }
}

/// The next probe length and delay to add to the sets `ps`, `ds` (a budget of `None`
/// adds nothing: its whole set is in use): the pair that most kilograms of the rows of
/// the `failing` segments chose when free (and passed with) would bring within the
/// sets; ties to the smaller values. `None` where no such row gains from a new value.
fn next_pair(
    free: &[Vec<Row>],
    failing: &[usize],
    ps: &[f64],
    ds: &[f64],
    np: Option<usize>,
    nd: Option<usize>,
) -> (Option<f64>, Option<f64>) {
    let wanted: Vec<(f64, f64, f64)> = failing
        .iter()
        .flat_map(|&i| free[i].iter())
        .filter(|r| r.result.verdict == Verdict::Pass)
        .map(|r| {
            let x = &r.result.row;
            (x.probe_length_m, x.delay_s, x.to_kg - x.from_kg)
        })
        .collect();
    let distinct = |pick: fn(&(f64, f64, f64)) -> f64, have: &[f64], grows: bool| {
        let mut v: Vec<Option<f64>> = vec![None];
        if grows {
            let mut xs: Vec<f64> = wanted
                .iter()
                .map(pick)
                .filter(|x| !have.contains(x))
                .collect();
            xs.sort_by(f64::total_cmp);
            xs.dedup();
            v.extend(xs.into_iter().map(Some));
        }
        v
    };
    let cand_p = distinct(|w| w.0, ps, np.is_some());
    let cand_d = distinct(|w| w.1, ds, nd.is_some());
    let covered = |p: Option<f64>, d: Option<f64>| -> f64 {
        wanted
            .iter()
            .filter(|w| {
                (np.is_none() || ps.contains(&w.0) || p == Some(w.0))
                    && (nd.is_none() || ds.contains(&w.1) || d == Some(w.1))
            })
            .map(|w| w.2)
            .sum()
    };
    let mut best = (None, None);
    let mut best_kg = covered(None, None);
    for &p in &cand_p {
        for &d in &cand_d {
            let kg = covered(p, d);
            if kg > best_kg + 1e-9 {
                best = (p, d);
                best_kg = kg;
            }
        }
    }
    // The first values of a set: the chart needs one even where no row passes.
    let most = |pick: fn(&Row) -> f64| {
        let mut counts: Vec<(f64, f64)> = Vec::new();
        for r in free.iter().flatten() {
            let v = pick(r);
            let w = r.result.row.to_kg - r.result.row.from_kg;
            match counts.iter_mut().find(|c| c.0 == v) {
                Some(c) => c.1 += w,
                None => counts.push((v, w)),
            }
        }
        counts
            .into_iter()
            .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.total_cmp(&a.0)))
            .map(|c| c.0)
    };
    if ps.is_empty() && np.is_some() && best.0.is_none() {
        best.0 = most(|r| r.result.row.probe_length_m);
    }
    if ds.is_empty() && nd.is_some() && best.1.is_none() {
        best.1 = most(|r| r.result.row.delay_s);
    }
    best
}
