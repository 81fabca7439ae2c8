//! Why a row does not pass: which bound of the design space its rig sits on, and how
//! its landings fail at the temperature that decides it.
//!
//! **Bounds.** A row that nothing passes keeps the best rig the search found. Where
//! that rig is the strongest (or weakest) pack a level window allows the row while the
//! motors make a stronger (weaker) one, the window's edge held the search back; so
//! does a probe length or delay at the end of its range, or at the end of the chart's
//! few field values where the range goes on; a cluster the descent-velocity band
//! allows at its edge; a row too narrow to be cut into two the scale tells apart.
//! These are facts about the rig and the space, not a promise that the next value
//! passes: `design --suggest` tries that.
//!
//! **Failure.** The rig is landed again at its deciding temperature (the criterion and
//! temperature with the least margin in its confirmation), on a stream of its own
//! ([`why_seed`]) — a description, never a verdict. Every landing above the limit is
//! put in one of four modes:
//! - *stopped too high and fell*: the primary burnt out with the load stopped or
//!   climbing, and the fall after it reached the ground above the limit;
//! - *slowed too little*: the load was still descending at primary burnout, slower
//!   than the limit, and the delay's fall with a sustainer under 1 G made it faster
//!   than the limit by the ground (a weak or short primary, thin air);
//! - *not stopped in time*: the ground came before primary burnout, or the load was
//!   still faster than the limit at burnout;
//! - *sustainer burnt out above ground*: the load fell freely after the sustainer.
//!
//! The variables carrying the exceedance are those whose mean over the exceeding
//! landings is shifted from their mean over all, in standard deviations of the
//! variable: at a share of about 1 % the indicator's variance is too small for
//! first-order indices to be told from noise at these sample sizes, while the shift of
//! some hundreds of exceeding cases is known to a few hundredths of a deviation. A
//! shift is listed when it is at least [`MIN_SHIFT_SD`] and [`SHIFT_SE`] standard errors
//! from zero.
//!
//! **Balance.** Cold dense air slows the descent and rigs over-brake; hot thin air the
//! reverse, the propellant's temperature response partly making up for it. The rig is
//! landed [`BALANCE_CASES`] times at the coldest and the hottest temperature of the plan
//! (the deciding temperature's diagnosis is used where it is an end), on a stream of
//! their own, and each end gives its share of landings above the limit and its most
//! common braking, its modes summed: over (stopped too high and fell), under (slowed
//! too little or not stopped in time), or the sustainer burning out above ground. A row
//! braked mostly over at one end and mostly under at the other is squeezed between the
//! two: what it needs is a thrust that changes differently with temperature, not more
//! or less of it.
//!
//! **Families.** Where no bound held the row, the search screened every primary pack
//! the window allows it; the search keeps no estimate of them, so each of the
//! [`MAX_FAMILIES`] nearest the target ratio is landed again as the row's rig with that
//! primary, [`BALANCE_CASES`] times at every temperature, and described at its worst.

use rayon::prelude::*;

use crate::data::design_space::DesignSpace;
use crate::data::{Dataset, System};
use crate::design::floor::RowFloor;
use crate::design::held_back::{
    Balance, Bound, BoundKind, Exceedance, Failure, FailureMode, Family, ModeShare, Shift,
};
use crate::design::options::Catalog;
use crate::design::result::Held;
use crate::model::descent::{Conditions, Landing};
use crate::model::units::G;
use crate::montecarlo::engine::{for_each_case, RunPlan, CHUNK};
use crate::montecarlo::rng::mix64;
use crate::montecarlo::sampling::{LhsBuffer, Sample, Var, N_VARS};
use crate::output::wording;
use crate::solver::{standard_v0, PackRig, RiggingRow};
use crate::verdict::validate::{row_scenario, row_seed, Plan};

/// Domain of the diagnosis's random numbers ("why-fail" in ASCII).
const WHY_DOMAIN: u64 = 0x7768_792D_6661_696C;

/// The diagnosis's master seed for a chart seeded with `seed`: neither the chart's
/// nor the search's stream.
pub fn why_seed(seed: u64) -> u64 {
    mix64(seed ^ WHY_DOMAIN)
}

/// Cases landed for a diagnosis: at a share of 1 % above the limit, some 650
/// exceeding landings, whose mean shift is known to about 0.04 standard deviations.
pub const DIAGNOSIS_CASES: u64 = 8 * CHUNK as u64;

/// Domain of the balance's landings at the ends of the temperature range
/// ("why-ends" in ASCII): not the numbers of the deciding temperature's diagnosis.
const BALANCE_DOMAIN: u64 = 0x7768_792D_656E_6473;

/// Domain of the primary families' landings ("why-fams" in ASCII).
const FAMILY_DOMAIN: u64 = 0x7768_792D_6661_6D73;

/// Cases landed at an end of the temperature range, and for each primary family at
/// each temperature: a share of 1 % is known to about 0.08 points (one standard
/// error) and its some 160 exceeding landings split into modes; no shifts are drawn
/// from them.
pub const BALANCE_CASES: u64 = 2 * CHUNK as u64;

/// Most primary families described for a row that no bound held.
pub const MAX_FAMILIES: usize = 6;

/// Smallest shift listed, standard deviations of the variable.
pub const MIN_SHIFT_SD: f64 = 0.1;

/// Standard errors a listed shift lies from zero (15 variables a row: at 4 a variable
/// that carries nothing is listed about once in 2,000 rows).
pub const SHIFT_SE: f64 = 4.0;

/// Most variables listed.
const MAX_SHIFTS: usize = 5;

/// What a diagnosis reads of the design: the space, the field sets and the chart's.
pub struct Space<'a> {
    /// The system (its windows' targets, band, scale).
    pub sys: &'a System,
    /// Its design space.
    pub space: &'a DesignSpace,
    /// The choice lists with the chart's field settings.
    pub catalog: &'a Catalog,
    /// The whole field sets (the ranges, with the system's own values).
    pub whole: &'a Held,
    /// The chart's field settings.
    pub held: &'a Held,
}

/// The bounds of the design space `rig` sits on, for a row cut from the solver rig
/// `solver`.
pub fn bounds(s: &Space<'_>, rig: &RiggingRow, solver: &RiggingRow) -> Vec<Bound> {
    let mut out = Vec::new();
    let (from, to) = (rig.from_kg, rig.to_kg);
    let ratio = |kn: f64, kg: f64| kn * 1e3 / (kg * G);
    let g = |x: f64| format!("{} G", wording::quantity(x, 2));
    for (name, edge, pack, w, kinds) in [
        (
            "primary",
            s.catalog.primary_edge(rig, solver),
            &rig.primary,
            s.space.primary.ratio_within_g,
            [
                BoundKind::PrimaryWindowTop,
                BoundKind::PrimaryWindowBottom,
                BoundKind::PrimaryWindowOnly,
            ],
        ),
        (
            "sustainer",
            s.catalog.sustainer_edge(rig, solver),
            &rig.sustainer,
            s.space.sustainer.ratio_within_g,
            [
                BoundKind::SustainerWindowTop,
                BoundKind::SustainerWindowBottom,
                BoundKind::SustainerWindowOnly,
            ],
        ),
    ] {
        let [lo, hi] = edge.window_g;
        let up = edge.above.as_ref().map(|next| {
            format!(
                "{} is {} at {} kg, over {}",
                wording::kn(next.thrust_kn),
                g(ratio(next.thrust_kn, from)),
                wording::mass(from),
                g(hi)
            )
        });
        let down = edge.below.as_ref().map(|next| {
            format!(
                "{} is {} at {} kg, under {}",
                wording::kn(next.thrust_kn),
                g(ratio(next.thrust_kn, to)),
                wording::mass(to),
                g(lo)
            )
        });
        let (kind, edge_words, next) = match (up, down) {
            (Some(u), Some(d)) => (kinds[2], "the only pack", format!("{u}; {d}")),
            (Some(u), None) => (kinds[0], "the strongest", u),
            (None, Some(d)) => (kinds[1], "the weakest", d),
            (None, None) => continue,
        };
        out.push(Bound {
            kind,
            words: format!(
                "{name} window {} ± {} G: {} ({}) is {edge_words} it allows; {next}",
                wording::quantity(0.5 * (lo + hi), 2),
                wording::quantity(w, 2),
                wording::kn(pack.thrust_kn),
                pack.words(),
            ),
        });
    }
    let cluster = s.catalog.cluster_edge(rig, solver);
    let band = &s.sys.descent_velocity.band_mps;
    if let Some(c) = &cluster.larger {
        out.push(Bound {
            kind: BoundKind::LargestCluster,
            words: format!(
                "descent-velocity band {}–{} m/s: its cluster is the largest it allows; {} descends at {} m/s at {} kg",
                band[0],
                band[1],
                c.words(),
                wording::quantity(standard_v0(to, c.drag_area_m2), 1),
                wording::mass(to)
            ),
        });
    }
    if let Some(c) = &cluster.smaller {
        out.push(Bound {
            kind: BoundKind::SmallestCluster,
            words: format!(
                "descent-velocity band {}–{} m/s: its cluster is the smallest it allows; {} descends at {} m/s at {} kg",
                band[0],
                band[1],
                c.words(),
                wording::quantity(standard_v0(from, c.drag_area_m2), 1),
                wording::mass(from)
            ),
        });
    }
    let setting = |v: f64,
                   held: &[f64],
                   whole: &[f64],
                   what: &str,
                   unit: &str,
                   kinds: [BoundKind; 2],
                   out: &mut Vec<Bound>| {
        let (Some(&h0), Some(&h1), Some(&w0), Some(&w1)) =
            (held.first(), held.last(), whole.first(), whole.last())
        else {
            return;
        };
        let value = format!("{} {unit}", wording::setting(v));
        if v == w1 && v == h1 && w1 > w0 {
            out.push(Bound {
                kind: kinds[0],
                words: format!("{what} range: {value} is its top"),
            });
        } else if v == w0 && v == h0 && w1 > w0 {
            out.push(Bound {
                kind: kinds[0],
                words: format!("{what} range: {value} is its bottom"),
            });
        } else if (v == h1 && v < w1) || (v == h0 && v > w0) {
            let values: Vec<String> = held.iter().map(|x| wording::setting(*x)).collect();
            out.push(Bound {
                kind: kinds[1],
                words: format!(
                    "the chart's {what}s {} {unit} (range {}–{}): {value} is the {} of them",
                    values.join(", "),
                    wording::setting(w0),
                    wording::setting(w1),
                    if held.len() == 1 {
                        "only one"
                    } else if v == h1 {
                        "largest"
                    } else {
                        "smallest"
                    }
                ),
            });
        }
    };
    setting(
        rig.probe_length_m,
        &s.held.probe_lengths_m,
        &s.whole.probe_lengths_m,
        "probe length",
        "m",
        [BoundKind::ProbeRangeEnd, BoundKind::ProbeBudget],
        &mut out,
    );
    setting(
        rig.delay_s,
        &s.held.delays_s,
        &s.whole.delays_s,
        "delay",
        "s",
        [BoundKind::DelayRangeEnd, BoundKind::DelayBudget],
        &mut out,
    );
    let floor = RowFloor::of(s.sys);
    if floor.middle(from, to).is_none() {
        out.push(Bound {
            kind: BoundKind::NarrowestRow,
            words: format!(
                "narrowest row: the row's {} kg cannot be cut into two of at least {} kg",
                wording::mass(to - from),
                wording::mass(floor.narrowest_kg(from, to).ceil())
            ),
        });
    }
    out
}

/// Sums over some cases: all, and those above the limit.
#[derive(Debug, Clone)]
struct Sums {
    n: u64,
    sum: [f64; N_VARS],
    sq: [f64; N_VARS],
    k: u64,
    ksum: [f64; N_VARS],
    ksq: [f64; N_VARS],
    modes: [u64; 4],
}

impl Sums {
    fn zero() -> Sums {
        Sums {
            n: 0,
            sum: [0.0; N_VARS],
            sq: [0.0; N_VARS],
            k: 0,
            ksum: [0.0; N_VARS],
            ksq: [0.0; N_VARS],
            modes: [0; 4],
        }
    }

    fn add_case(&mut self, s: &Sample, l: &Landing, limit: f64) {
        self.n += 1;
        for (i, &x) in s.0.iter().enumerate() {
            self.sum[i] += x;
            self.sq[i] += x * x;
        }
        if l.vi > limit {
            self.k += 1;
            for (i, &x) in s.0.iter().enumerate() {
                self.ksum[i] += x;
                self.ksq[i] += x * x;
            }
            let m = FailureMode::of(l, limit);
            if let Some(j) = FailureMode::ALL.iter().position(|&x| x == m) {
                self.modes[j] += 1;
            }
        }
    }

    fn add(mut self, o: &Sums) -> Sums {
        self.n += o.n;
        self.k += o.k;
        for i in 0..N_VARS {
            self.sum[i] += o.sum[i];
            self.sq[i] += o.sq[i];
            self.ksum[i] += o.ksum[i];
            self.ksq[i] += o.ksq[i];
        }
        for (a, b) in self.modes.iter_mut().zip(&o.modes) {
            *a += b;
        }
        self
    }
}

/// The shifts of `sums` that are listed (see the module documentation), largest
/// first.
fn shifts(sums: &Sums) -> Vec<Shift> {
    let (n, k) = (sums.n as f64, sums.k as f64);
    if sums.k < 2 || sums.n <= sums.k {
        return Vec::new();
    }
    let var = |sum: f64, sq: f64, m: f64| ((sq - sum * sum / m) / (m - 1.0)).max(0.0);
    let mut out: Vec<Shift> = Var::ALL
        .iter()
        .filter_map(|&v| {
            let i = v.index();
            let sd = var(sums.sum[i], sums.sq[i], n).sqrt();
            // A variable held fixed in this row (or all but fixed) carries nothing.
            if sd.is_nan() || sd <= 1e-12 * (sums.sum[i] / n).abs().max(1e-300) {
                return None;
            }
            let sd_k = var(sums.ksum[i], sums.ksq[i], k).sqrt();
            let shift = (sums.ksum[i] / k - sums.sum[i] / n) / sd;
            let se = sd_k / sd * (1.0 / k - 1.0 / n).max(0.0).sqrt();
            (shift.abs() >= MIN_SHIFT_SD && shift.abs() >= SHIFT_SE * se).then_some(Shift {
                variable: v.key(),
                symbol: v.symbol(),
                shift_sd: shift,
                standard_error_sd: se,
            })
        })
        .collect();
    out.sort_by(|a, b| {
        b.shift_sd
            .abs()
            .total_cmp(&a.shift_sd.abs())
            .then(a.variable.cmp(b.variable))
    });
    out.truncate(MAX_SHIFTS);
    out
}

/// The sums of `cases` landings of `rig` at `temperature_k` against `limit_mps` on the
/// stream `master` (mixed with the rig and temperature), with `plan`'s sampling and
/// slope form: chunks in parallel, summed in chunk order, so the same inputs give the
/// same sums whatever the thread count.
fn land(
    data: &Dataset,
    plan: &Plan,
    rig: &RiggingRow,
    temperature_k: f64,
    limit_mps: f64,
    cases: u64,
    master: u64,
) -> Sums {
    let env = &data.catalogue.system().environment;
    let scenario = row_scenario(&data.scenario, rig, env);
    let cond = Conditions::new(temperature_k, &scenario.temperature_model, plan.slope_form);
    let seed = row_seed(master, rig, temperature_k);
    let run = RunPlan::new(cases, seed, plan.design);
    let chunks = cases.div_ceil(CHUNK as u64);
    let parts: Vec<Sums> = (0..chunks)
        .into_par_iter()
        .map(|k| {
            let len = (cases - k * CHUNK as u64).min(CHUNK as u64) as usize;
            let mut buf = LhsBuffer::default();
            let mut s = Sums::zero();
            for_each_case(&scenario, &cond, &run, k, len, &mut buf, |x, l| {
                s.add_case(x, l, limit_mps);
            });
            s
        })
        .collect();
    // Summed in chunk order: the same bytes whatever the thread count.
    parts.iter().fold(Sums::zero(), Sums::add)
}

/// The modes seen among the landings above the limit of `sums`, most common first.
fn modes_of(sums: &Sums) -> Vec<ModeShare> {
    let mut modes: Vec<ModeShare> = FailureMode::ALL
        .iter()
        .zip(sums.modes)
        .filter(|(_, c)| *c > 0)
        .map(|(&mode, cases)| ModeShare {
            mode,
            cases,
            share: cases as f64 / sums.k as f64,
        })
        .collect();
    modes.sort_by_key(|m| std::cmp::Reverse(m.cases));
    modes
}

/// How `rig` fails at `temperature_k` against the limit `limit_mps`: [`DIAGNOSIS_CASES`]
/// landings on the diagnosis's stream of `plan`'s seed, with `plan`'s sampling and
/// slope form. The same inputs give the same figures whatever the thread count.
pub fn failure(
    data: &Dataset,
    plan: &Plan,
    rig: &RiggingRow,
    temperature_k: f64,
    limit_mps: f64,
) -> Failure {
    let sums = land(
        data,
        plan,
        rig,
        temperature_k,
        limit_mps,
        DIAGNOSIS_CASES,
        why_seed(plan.seed),
    );
    let modes = modes_of(&sums);
    Failure {
        temperature_k,
        limit_mps,
        cases: sums.n,
        exceeding: sums.k,
        mode: modes.first().map(|m| m.mode),
        shifts: shifts(&sums),
        modes,
    }
}

/// The share of [`BALANCE_CASES`] landings of `rig` above `limit_mps` at
/// `temperature_k`, on the stream `master`, and how they came about.
fn exceedance(
    data: &Dataset,
    plan: &Plan,
    rig: &RiggingRow,
    temperature_k: f64,
    limit_mps: f64,
    master: u64,
) -> Exceedance {
    let sums = land(
        data,
        plan,
        rig,
        temperature_k,
        limit_mps,
        BALANCE_CASES,
        master,
    );
    Exceedance::of(temperature_k, limit_mps, sums.n, sums.k, modes_of(&sums))
}

/// The coldest and the hottest temperature of `plan` (`None` without temperatures).
fn ends(plan: &Plan) -> Option<(f64, f64)> {
    let cold = plan.temperatures_k.iter().copied().reduce(f64::min)?;
    let hot = plan.temperatures_k.iter().copied().reduce(f64::max)?;
    Some((cold, hot))
}

/// The braking balance of `rig` at the coldest and hottest temperature of `plan`
/// against `failure`'s limit: [`BALANCE_CASES`] landings at each end on a stream of
/// their own, `failure` itself at an end that is its deciding temperature. `None`
/// when the plan has no temperatures.
pub fn balance(
    data: &Dataset,
    plan: &Plan,
    rig: &RiggingRow,
    failure: &Failure,
) -> Option<Balance> {
    let (cold, hot) = ends(plan)?;
    let master = mix64(why_seed(plan.seed) ^ BALANCE_DOMAIN);
    let at = |t: f64| {
        if t == failure.temperature_k {
            Exceedance::from_failure(failure)
        } else {
            exceedance(data, plan, rig, t, failure.limit_mps, master)
        }
    };
    let (cold, hot) = rayon::join(|| at(cold), || at(hot));
    Some(Balance::new(cold, hot))
}

/// The primary families of a row that no bound held: of the primary packs `primary`
/// its search could choose (ascending by thrust), the [`MAX_FAMILIES`] whose
/// thrust/mass at the row's middle is nearest `target_ratio_g`, each as `rig` with that
/// primary, landed [`BALANCE_CASES`] times at every temperature of `plan` against
/// `limit_mps` on a stream of their own, and described at its worst (the largest
/// share; the first in the plan's order of equal ones). Ascending by thrust.
pub fn families(
    data: &Dataset,
    plan: &Plan,
    rig: &RiggingRow,
    primary: &[PackRig],
    target_ratio_g: f64,
    limit_mps: f64,
) -> Vec<Family> {
    let middle = 0.5 * (rig.from_kg + rig.to_kg);
    let ratio = |p: &PackRig| p.thrust_kn * 1e3 / (middle * G);
    let mut near: Vec<&PackRig> = primary.iter().collect();
    near.sort_by(|a, b| {
        (ratio(a) - target_ratio_g)
            .abs()
            .total_cmp(&(ratio(b) - target_ratio_g).abs())
            .then(a.thrust_kn.total_cmp(&b.thrust_kn))
    });
    near.truncate(MAX_FAMILIES);
    near.sort_by(|a, b| a.thrust_kn.total_cmp(&b.thrust_kn));
    let master = mix64(why_seed(plan.seed) ^ FAMILY_DOMAIN);
    near.par_iter()
        .filter_map(|p| {
            let member = RiggingRow {
                primary: (*p).clone(),
                ..rig.clone()
            };
            let at: Vec<Exceedance> = plan
                .temperatures_k
                .par_iter()
                .map(|&t| exceedance(data, plan, &member, t, limit_mps, master))
                .collect();
            let worst = at
                .into_iter()
                .reduce(|a, b| if b.share > a.share { b } else { a })?;
            Some(Family {
                thrust_kn: p.thrust_kn,
                motors: p.words(),
                ratio_g: ratio(p),
                own: **p == rig.primary,
                worst,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sums_of(rows: &[([f64; N_VARS], bool)]) -> Sums {
        let mut s = Sums::zero();
        for (x, above) in rows {
            s.n += 1;
            for (i, &v) in x.iter().enumerate() {
                s.sum[i] += v;
                s.sq[i] += v * v;
                if *above {
                    s.ksum[i] += v;
                    s.ksq[i] += v * v;
                }
            }
            s.k += u64::from(*above);
        }
        s
    }

    #[test]
    fn the_shift_names_the_variable_that_decides_the_exceedance() {
        // Mass uniform over 0..1 exceeds when below 0.1: the exceeding mean is 0.05,
        // the mean 0.5, the sd 1/√12, so the shift is −0.45·√12 = −1.559 sd; the other
        // variables, independent of the outcome, are not listed.
        let n = 20_000;
        let mut rows = Vec::with_capacity(n);
        for i in 0..n {
            let u = (i as f64 + 0.5) / n as f64;
            let mut x = [1.0; N_VARS];
            x[Var::Mass.index()] = u;
            // An unrelated variable: a fixed permutation of the grid.
            x[Var::DragArea.index()] = ((i * 7919) % n) as f64 / n as f64;
            rows.push((x, u < 0.1));
        }
        let s = shifts(&sums_of(&rows));
        assert_eq!(s.len(), 1, "{s:?}");
        assert_eq!(s[0].variable, "mass_kg");
        assert!((s[0].shift_sd + 0.45 * 12f64.sqrt()).abs() < 0.01, "{s:?}");
        assert_eq!(s[0].words(), "lighter loads (M −1.56 sd)");
    }
}
