//! How big a change must be: a bisected kind's size halved between the largest known
//! not to certify and the smallest known to ([`bisect`]), a grid kind's values refined
//! between its grid points ([`refine_grid`]).

use serde::Serialize;

use super::trial::Trial;
use crate::data::edit::denoise_to_9_decimals;

/// The probes of one bisection: its sizes in the order tried, and whether each
/// certified.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bisection {
    /// (size, certified) in the order probed: the largest first.
    pub probes: Vec<(f64, bool)>,
    /// The smallest size probed that certified (`None`: not even the largest).
    pub smallest: Option<f64>,
    /// The largest size probed that did not, or 0 (the data as they are).
    pub below: f64,
}

/// Bisect the size of a change in (0, `up_to`]: probe `up_to` first; when it
/// certifies, halve the interval between the largest size known not to (0, the data
/// as they are) and the smallest known to, `probes` times, each midpoint on a grid of
/// 1e-4 ([`bisect_on`]). Assumes a larger change helps at least as much as a smaller
/// one; every probe is a fresh design and confirmation, so noise may break that, and
/// the result is the smallest size *probed* that certified.
pub fn bisect(up_to: f64, probes: usize, certifies: impl FnMut(f64) -> bool) -> Bisection {
    bisect_on(up_to, probes, 1e-4, certifies)
}

/// [`bisect`] with every midpoint on a grid of `resolution` (1: whole marks; 0.02: a
/// cut to 2 %), rounded up — to the larger change — where it falls between two grid
/// points ([`to_grid`]), so that every size found is one a maker could specify and
/// one that was tried. `up_to`, the data's own size, is tried as written.
pub fn bisect_on(
    up_to: f64,
    probes: usize,
    resolution: f64,
    mut certifies: impl FnMut(f64) -> bool,
) -> Bisection {
    let mut out = Bisection {
        probes: Vec::new(),
        smallest: None,
        below: 0.0,
    };
    let top = denoise_to_9_decimals(up_to);
    let ok = certifies(top);
    out.probes.push((top, ok));
    if !ok {
        out.below = top;
        return out;
    }
    let (mut lo, mut hi) = (0.0, top);
    for _ in 0..probes {
        let mid = to_grid(0.5 * (lo + hi), resolution, 0.0);
        if mid <= lo || mid >= hi {
            break;
        }
        let ok = certifies(mid);
        out.probes.push((mid, ok));
        if ok {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    out.smallest = Some(hi);
    out.below = lo;
    out
}

/// `x` on the grid of `resolution` through `no_change` (0 for a size, 1 for a factor),
/// rounded away from `no_change` — to the larger change — where it falls between two
/// grid points: 6.25 kN on 0.5 kN is 6.5 kN, × 1.315 on 0.02 is × 1.32, × 0.925 is
/// × 0.92. A value within 1e-9 of a grid point is that point.
pub fn to_grid(x: f64, resolution: f64, no_change: f64) -> f64 {
    let steps = (x - no_change) / resolution;
    let k = if steps >= 0.0 {
        (steps - 1e-9).ceil()
    } else {
        (steps + 1e-9).floor()
    };
    denoise_to_9_decimals(no_change + k * resolution)
}

/// What one trial did, as a search between grid points reads it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrialOutcome {
    /// Every failing load confirmed PASS.
    pub certifies: bool,
    /// Failing loads still not passing, kg (a refused change counts as no change).
    pub kg_left: f64,
}

impl TrialOutcome {
    /// The outcome of `trial` (`None`, or refused: nothing freed).
    pub(super) fn of(trial: Option<&Trial>) -> TrialOutcome {
        match trial {
            Some(t) if t.refused.is_none() => TrialOutcome {
                certifies: t.certifies(),
                kg_left: t.kg_not_passing,
            },
            _ => TrialOutcome {
                certifies: false,
                kg_left: f64::INFINITY,
            },
        }
    }
}

/// The probes of a grid kind between its grid points.
#[derive(Debug, Clone, PartialEq)]
pub struct Refinement {
    /// (value, outcome) in the order probed.
    pub probes: Vec<(f64, TrialOutcome)>,
    /// The smallest change known to certify every failing row: a grid value or a
    /// probe (`None`: none did).
    pub certifying: Option<f64>,
}

/// Refine a grid kind between its grid points, `probes` trials at most, each value on
/// a grid of `resolution`, rounded to the larger change (away from `origin`, or from 0
/// for an added size: [`to_grid`]) where a midpoint falls between two grid points. `tried` holds the grid values tried, in order, with their
/// outcomes; `origin` is the value that is no change (1 for a factor; `None` for an
/// added size, whose grid has no "no change" end) and counts as leaving `base_kg`.
///
/// - Where the last grid value tried certifies, the interval between it and its
///   neighbour towards no change (the next smaller size; for a factor, towards 1), which
///   did not certify, is halved: a probe that certifies becomes the upper end. The
///   smallest change probed that certified is returned.
/// - Where none certifies, the closest value (fewest kg left; the first tried on a tie)
///   is bracketed by its neighbours on the grid and the larger side halved, moving to a
///   probe that leaves fewer kg (a local search between grid points, never beyond the
///   grid's ends); the first probe that certifies ends it. Where no value freed anything,
///   nothing is probed.
///
/// Like [`bisect`], this assumes the outcome changes smoothly between neighbouring grid
/// points; each probe is a fresh design and confirmation, so noise may break that, and
/// what it finds is the smallest (or closest) value *probed*.
pub fn refine_grid(
    tried: &[(f64, TrialOutcome)],
    origin: Option<f64>,
    base_kg: f64,
    probes: usize,
    resolution: f64,
    mut probe: impl FnMut(f64) -> TrialOutcome,
) -> Refinement {
    let on_grid = |x: f64| to_grid(x, resolution, origin.unwrap_or(0.0));
    let mut out = Refinement {
        probes: Vec::new(),
        certifying: tried.iter().find(|(_, o)| o.certifies).map(|(v, _)| *v),
    };
    if probes == 0 || tried.is_empty() {
        return out;
    }
    // Every point known: the grid values tried and the origin.
    let mut points: Vec<(f64, TrialOutcome)> = tried.to_vec();
    if let Some(o) = origin {
        points.push((
            o,
            TrialOutcome {
                certifies: false,
                kg_left: base_kg,
            },
        ));
    }
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    if let Some(v) = out.certifying {
        // Towards no change: for a factor the side of the origin, else smaller values.
        let toward_smaller = origin.is_none_or(|o| v > o);
        let neighbour = if toward_smaller {
            points.iter().rev().find(|(x, _)| *x < v)
        } else {
            points.iter().find(|(x, _)| *x > v)
        };
        let Some(&(n, _)) = neighbour else {
            return out;
        };
        let (mut fails, mut holds) = (n, v);
        for _ in 0..probes {
            let mid = on_grid(0.5 * (fails + holds));
            if !strictly_between(mid, fails, holds) {
                break;
            }
            let o = probe(mid);
            out.probes.push((mid, o));
            if o.certifies {
                holds = mid;
            } else {
                fails = mid;
            }
        }
        out.certifying = Some(holds);
        return out;
    }
    // None certifies: a local search about the closest value.
    let Some(at) = points
        .iter()
        .enumerate()
        .filter(|(_, (x, _))| Some(*x) != origin)
        .min_by(|(i, a), (j, b)| a.1.kg_left.total_cmp(&b.1.kg_left).then(i.cmp(j)))
        .map(|(i, _)| i)
    else {
        return out;
    };
    let (mut x, mut best) = points[at];
    if best.kg_left >= base_kg - 1e-9 {
        return out;
    }
    let (mut lo, mut hi) = (
        (at > 0).then(|| points[at - 1].0),
        points.get(at + 1).map(|p| p.0),
    );
    for _ in 0..probes {
        let below = lo.map_or(0.0, |l| x - l);
        let above = hi.map_or(0.0, |h| h - x);
        let (mid, left, end) = if below >= above {
            match lo {
                Some(l) => (on_grid(0.5 * (l + x)), true, l),
                None => break,
            }
        } else {
            match hi {
                Some(h) => (on_grid(0.5 * (x + h)), false, h),
                None => break,
            }
        };
        // Rounded to the grid, a midpoint may land on an end of its interval (or, next
        // to a value of the data's off the grid, past it): nothing new to try there.
        if !strictly_between(mid, x, end) {
            break;
        }
        let o = probe(mid);
        out.probes.push((mid, o));
        if o.certifies {
            out.certifying = Some(mid);
            break;
        }
        if o.kg_left < best.kg_left {
            // The bracket closes on the new point from the side it left.
            if left {
                hi = Some(x);
            } else {
                lo = Some(x);
            }
            x = mid;
            best = o;
        } else if left {
            lo = Some(mid);
        } else {
            hi = Some(mid);
        }
    }
    out
}

/// `x` lies strictly between `a` and `b` (either order).
fn strictly_between(x: f64, a: f64, b: f64) -> bool {
    x > a.min(b) && x < a.max(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An outcome of a toy trial: certifies at `kg_left` 0.
    fn toy(kg_left: f64) -> TrialOutcome {
        TrialOutcome {
            certifies: kg_left <= 0.0,
            kg_left,
        }
    }

    #[test]
    fn a_grid_kind_refines_towards_no_change_below_its_first_certifying_value() {
        use crate::data::design_space::ChangeKind;
        // A toy added primary that certifies from 9.3 kN up: the grid 4, 8, 12 stops at
        // 12; three halvings of (8, 12) on the motor's 0.5 kN probe 10 (certifies), 9
        // (does not), 9.5 (certifies), and name 9.5, the smallest probed that
        // certified: within one step (0.5 kN) above the true 9.3, never below it.
        let kn = ChangeKind::AddPrimaryMotor.resolution();
        assert_eq!(kn, 0.5);
        let f = |x: f64| toy(if x >= 9.3 { 0.0 } else { 100.0 });
        let tried: Vec<(f64, TrialOutcome)> = [4.0, 8.0, 12.0].iter().map(|&x| (x, f(x))).collect();
        let mut seen = Vec::new();
        let r = refine_grid(&tried, None, 100.0, 3, kn, |x| {
            seen.push(x);
            f(x)
        });
        assert_eq!(seen, [10.0, 9.0, 9.5]);
        assert_eq!(r.certifying, Some(9.5));
        // A factor refines towards 1 (no change) on 0.02: 1.3 certifies, 1.2 did not;
        // the midpoint 1.25 is between grid points and goes to the larger change, 1.26
        // (certifies), then 1.23 to 1.24 (does not): a toy certifying from 1.255 is
        // found at 1.26, a factor a maker can specify, never 1.255.
        let factor = ChangeKind::PrimaryBurnTime.resolution();
        assert_eq!(factor, 0.02);
        let g = |x: f64| toy(if x >= 1.255 { 0.0 } else { 50.0 });
        let tried: Vec<(f64, TrialOutcome)> = [1.1, 0.9, 1.2, 0.8, 1.3]
            .iter()
            .map(|&x| (x, g(x)))
            .collect();
        let r = refine_grid(&tried, Some(1.0), 50.0, 2, factor, g);
        let probed: Vec<f64> = r.probes.iter().map(|p| p.0).collect();
        assert_eq!(probed, [1.26, 1.24]);
        assert_eq!(r.certifying, Some(1.26));
        // Below 1 the larger change is the smaller factor: 0.925 goes to 0.92.
        let h = |x: f64| toy(if x <= 0.93 { 0.0 } else { 50.0 });
        let tried: Vec<(f64, TrialOutcome)> = [0.95, 0.9].iter().map(|&x| (x, h(x))).collect();
        let r = refine_grid(&tried, Some(1.0), 50.0, 3, factor, h);
        let probed: Vec<f64> = r.probes.iter().map(|p| p.0).collect();
        assert_eq!(probed, [0.92]);
        assert_eq!(r.certifying, Some(0.92));
        // The first grid value certifies and no smaller size was tried: nothing to refine.
        let r = refine_grid(&[(5.0, toy(0.0))], None, 100.0, 3, kn, |_| unreachable!());
        assert_eq!(r.certifying, Some(5.0));
        assert!(r.probes.is_empty());
    }

    #[test]
    fn a_size_between_grid_points_goes_to_the_larger_change() {
        assert_eq!(to_grid(6.25, 0.5, 0.0), 6.5);
        assert_eq!(to_grid(7.5, 0.5, 0.0), 7.5);
        assert_eq!(to_grid(1.315, 0.02, 1.0), 1.32);
        assert_eq!(to_grid(0.925, 0.02, 1.0), 0.92);
        assert_eq!(to_grid(0.6094, 0.02, 0.0), 0.62);
        assert_eq!(to_grid(8.55, 0.1, 0.0), 8.6);
        // A value a hair off a grid point (floating noise) is that point.
        assert_eq!(to_grid(0.1 + 0.2, 0.1, 0.0), 0.3);
        assert_eq!(to_grid(1.0, 0.02, 1.0), 1.0);
    }

    #[test]
    fn every_size_a_search_makes_up_lies_on_its_kinds_grid() {
        use crate::data::design_space::ChangeKind;
        // For every kind, toys certifying from thresholds across its range: each probe
        // of a bisection (below the data's largest size) and of a refinement (between
        // the data's values) is a whole number of the kind's steps from no change.
        let on = |x: f64, kind: ChangeKind| {
            let k = (x - kind.no_change()) / kind.resolution();
            (k - k.round()).abs() < 1e-6
        };
        let kinds = [
            (ChangeKind::ThrustTolerance, 0.75, Vec::<f64>::new()),
            (ChangeKind::NarrowestRow, 0.5, vec![]),
            (
                ChangeKind::AddPrimaryMotor,
                0.0,
                vec![5.0, 10.0, 15.0, 20.0],
            ),
            (ChangeKind::AddCanopy, 0.0, vec![7.0, 8.5, 10.0, 11.5]),
            (
                ChangeKind::ThrustTemperature,
                0.0,
                vec![0.75, 1.25, 0.5, 1.5, 0.25, 1.75],
            ),
            (
                ChangeKind::PrimaryBurnTime,
                0.0,
                vec![0.95, 1.05, 0.9, 1.1, 0.85, 1.15],
            ),
        ];
        for (kind, up_to, grid) in kinds {
            for t in 1..40 {
                let t = f64::from(t) / 40.0;
                if kind.bisected() {
                    let threshold = t * up_to;
                    let b = bisect_on(up_to, 6, kind.resolution(), |x| x >= threshold);
                    for &(x, _) in &b.probes[1..] {
                        assert!(on(x, kind), "{kind:?} probe {x}");
                    }
                    if let Some(s) = b.smallest {
                        assert!(s >= threshold, "{kind:?}: {s} certifies from {threshold}");
                    }
                } else {
                    // Certifies from a threshold (sizes) or beyond a distance from 1
                    // (factors); kg left falls towards it, so either branch runs.
                    let (lo, hi) = (grid[0], grid[grid.len() - 1]);
                    let threshold = lo.min(hi) + t * (lo.max(hi) - lo.min(hi));
                    let f = |x: f64| {
                        let d = if kind.is_factor() {
                            (x - 1.0).abs() - (threshold - 1.0).abs()
                        } else {
                            x - threshold
                        };
                        toy(if d >= 0.0 { 0.0 } else { -100.0 * d })
                    };
                    let origin = kind.is_factor().then_some(1.0);
                    let mut tried = Vec::new();
                    for &v in &grid {
                        tried.push((v, f(v)));
                        if f(v).certifies {
                            break;
                        }
                    }
                    let r = refine_grid(&tried, origin, 1e3, 6, kind.resolution(), f);
                    for &(x, _) in &r.probes {
                        assert!(on(x, kind), "{kind:?} probe {x}");
                        assert!(!grid.contains(&x), "{kind:?}: {x} tried twice");
                    }
                }
            }
        }
    }

    #[test]
    fn where_no_grid_value_certifies_the_refinement_searches_about_the_closest() {
        // kg left falls to 0 at 0.62 (certifies within ±0.02), grid 0.25 apart.
        let f = |x: f64| {
            toy(if (x - 0.62f64).abs() <= 0.02 {
                0.0
            } else {
                300.0 * (x - 0.62f64).abs()
            })
        };
        let grid = [0.75, 1.25, 0.5, 1.5, 0.25, 1.75, 0.0, 2.0];
        let tried: Vec<(f64, TrialOutcome)> = grid.iter().map(|&x| (x, f(x))).collect();
        assert!(tried.iter().all(|(_, o)| !o.certifies));
        let factor = crate::data::design_space::ChangeKind::ThrustTemperature.resolution();
        let r = refine_grid(&tried, Some(1.0), 300.0, 4, factor, f);
        // The closest is 0.5 (36 kg; 0.75 leaves 39 kg) with brackets 0.25 and 0.75,
        // equal sides: the lower half first (0.375, on 0.02 away from 1: 0.36, worse),
        // then the upper (0.625 to 0.62, certifies) — and it stops there.
        let probed: Vec<f64> = r.probes.iter().map(|p| p.0).collect();
        assert_eq!(probed, [0.36, 0.62]);
        assert_eq!(r.certifying, Some(0.62));
        // Where no value of the grid freed anything, nothing is probed.
        let flat: Vec<(f64, TrialOutcome)> = grid.iter().map(|&x| (x, toy(300.0))).collect();
        let r = refine_grid(&flat, Some(1.0), 300.0, 4, factor, |_| unreachable!());
        assert!(r.probes.is_empty() && r.certifying.is_none());
        // Never beyond the grid's ends: the closest at the top end halves downward only.
        let up = |x: f64| toy(400.0 - 10.0 * x);
        let tried: Vec<(f64, TrialOutcome)> =
            [5.0, 10.0, 15.0].iter().map(|&x| (x, up(x))).collect();
        let r = refine_grid(&tried, None, 400.0, 3, 0.5, up);
        assert!(r.probes.iter().all(|p| p.0 > 10.0 && p.0 < 15.0), "{r:?}");
    }

    #[test]
    fn bisection_finds_the_certifying_size_of_a_toy_row_to_its_resolution() {
        // A toy row certified by any change of at least 0.3: from 1 the bisection
        // probes 0.5, 0.25, 0.375, 0.3125, 0.2813, 0.2969 — six halvings leave the
        // size within 1/64 above 0.3, never below it.
        let mut seen = Vec::new();
        let b = bisect(1.0, 6, |x| {
            seen.push(x);
            x >= 0.3
        });
        let smallest = b.smallest.expect("certifies at 1");
        assert!((0.3..=0.3 + 1.0 / 64.0 + 1e-4).contains(&smallest), "{b:?}");
        assert!(
            b.below < 0.3 && smallest - b.below <= 1.0 / 64.0 + 1e-4,
            "{b:?}"
        );
        assert_eq!(seen.first(), Some(&1.0), "the largest size first");
        assert_eq!(seen.len(), 7);
        assert_eq!(b.probes.len(), 7);
        for &(x, ok) in &b.probes {
            assert_eq!(ok, x >= 0.3, "{x}");
        }
        // Where the largest size does not certify, nothing smaller is tried.
        let none = bisect(0.2, 6, |x| x >= 0.3);
        assert_eq!(none.smallest, None);
        assert_eq!(none.probes, [(0.2, false)]);
    }

    #[test]
    fn a_range_bisection_is_on_whole_marks() {
        // A toy row certified by 3 marks or more: from 8, probes 4, 2, 3 find it.
        let b = bisect_on(8.0, 3, 1.0, |x| x >= 3.0);
        assert_eq!(
            b.probes,
            [(8.0, true), (4.0, true), (2.0, false), (3.0, true)]
        );
        assert_eq!(b.smallest, Some(3.0));
        assert_eq!(b.below, 2.0);
        // No halving is tried once the interval is one mark wide.
        let one = bisect_on(1.0, 5, 1.0, |x| x >= 1.0);
        assert_eq!(one.probes, [(1.0, true)]);
        assert_eq!(one.smallest, Some(1.0));
    }
}
