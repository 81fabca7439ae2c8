use super::proposal::*;
use super::run::*;
use super::scores::*;
use super::*;
use crate::data::Dataset;
use crate::model::descent::SlopeForm;
use crate::montecarlo::engine::{simulate, thread_pool, RunPlan};
use crate::montecarlo::sampling::{chunk_rng, Dist, N_VARS};
use crate::verdict::validate::{row_scenario, row_seed};
use libm::erfc;

/// A toy tail with a closed form and two separate regions: the sum of two
/// standardised normals (slope and swing) above `t`, or the load in the lightest
/// `u0` of its range. P = Φ̄(t/√2) + u0 − Φ̄(t/√2)·u0.
struct Toy {
    a: (usize, f64, f64),
    b: (usize, f64, f64),
    mass: (usize, Dist),
    t: f64,
    u0: f64,
}

impl Toy {
    fn new(s: &Scenario) -> Toy {
        let z = |v: Var| (v.index(), s.dist(v).mean(), s.dist(v).sd());
        Toy {
            a: z(Var::Slope),
            b: z(Var::Swing),
            mass: (Var::Mass.index(), s.dist(Var::Mass)),
            t: 3.4,
            u0: 0.002,
        }
    }

    fn p(&self) -> f64 {
        let pa = 0.5 * erfc(self.t / 2.0);
        pa + self.u0 - pa * self.u0
    }
}

impl Exceeds for Toy {
    fn margins(&self, _: &Scenario, batch: &SampleBatch, out: &mut [f64; BATCH]) {
        for (i, o) in out.iter_mut().enumerate().take(batch.len()) {
            let za = (batch.columns[self.a.0][i] - self.a.1) / self.a.2;
            let zb = (batch.columns[self.b.0][i] - self.b.1) / self.b.2;
            let u = cdf(&self.mass.1, batch.columns[self.mass.0][i]);
            // Above 0 exactly when za + zb > t or u < u0.
            *o = (za + zb - self.t).max(self.u0 - u);
        }
    }
}

fn base() -> Scenario {
    Dataset::embedded().expect("embedded data").scenario
}

fn mean_sd(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|a| (a - m) * (a - m)).sum::<f64>() / (n - 1.0);
    (m, v.sqrt())
}

#[test]
fn the_estimate_is_unbiased_on_a_toy_with_a_closed_form() {
    let s = base();
    let toy = Toy::new(&s);
    let p = toy.p();
    let n = 30_000;
    let runs: Vec<TailEstimate> = (0..100)
        .map(|seed| estimate_with(&s, &toy, seed, 0.01, n).unwrap())
        .collect();
    let est: Vec<f64> = runs.iter().map(|r| r.estimate).collect();
    let (m, sd) = mean_sd(&est);
    let se = sd / (est.len() as f64).sqrt();
    let plain_sd = (p * (1.0 - p) / n as f64).sqrt();
    let reported = runs.iter().map(|r| r.std_error).sum::<f64>() / runs.len() as f64;
    eprintln!(
        "toy p = {p:.6}: mean estimate {m:.6} ± {se:.6}; sd {sd:.2e} (reported {reported:.2e}) vs plain {plain_sd:.2e}; drivers {:?}",
        runs[0].drivers
    );
    assert!((m - p).abs() <= 4.0 * se, "{m} vs {p} ± {se}");
    // The variance estimate is honest, and the variance is well below plain's.
    assert!(
        reported > 0.7 * sd && reported < 1.4 * sd,
        "{reported} vs {sd}"
    );
    // At equal cases (the pilot's included) the estimate is more precise than plain.
    assert!(sd < plain_sd, "{sd} vs plain {plain_sd}");
}

#[test]
fn the_bounds_cover_the_toys_value_at_the_stated_rate() {
    // With the limit at the true value the test runs to its cap: each
    // anytime-valid bound misses p in at most α of the runs (plus error), and
    // PASS (a wrong decision here) is as rare.
    let s = base();
    let toy = Toy::new(&s);
    let p = toy.p();
    let runs = 300;
    let (mut lo, mut hi, mut pass) = (0, 0, 0);
    for seed in 0..runs {
        let plain = Segment {
            cases: 0,
            exceeded: 0,
        };
        let d = decide_with(&s, &toy, 1000 + seed, p, 0.025, plain, 40_000).unwrap();
        lo += u64::from(d.bounds[0] > p);
        hi += u64::from(d.bounds[1] < p);
        pass += u64::from(d.decision == Decision::Pass);
    }
    let tol = 0.025 + 3.0 * (0.025f64 * 0.975 / runs as f64).sqrt();
    let r = |k: u64| k as f64 / runs as f64;
    eprintln!(
        "toy at its limit: lower bound above p {:.3}, upper below {:.3}, PASS {:.3}",
        r(lo),
        r(hi),
        r(pass)
    );
    assert!(r(lo) <= tol && r(hi) <= tol && r(pass) <= tol);
}

/// A row of the embedded chart whose exceedance at 233 K is near the 1 % limit.
fn near_row() -> (Scenario, Conditions, u64) {
    let data = Dataset::embedded().expect("embedded data");
    let tables = crate::solver::solve(&data.catalogue, 900.0).expect("solves");
    let env = &data.catalogue.system().environment;
    let row = &tables.rigging_rows[NEAR_ROW];
    let s = row_scenario(&data.scenario, row, env);
    let cond = Conditions::new(NEAR_K, &s.temperature_model, SlopeForm::Corrected);
    (s, cond, row_seed(1, row, NEAR_K))
}

/// [`decide_tail`] of the default criterion (P(Vi > 3.5 m/s) ≤ 1 %, α = 2.5 %) after
/// the plain first look `plain` of random sampling.
fn decide_near(
    s: &Scenario,
    cond: &Conditions,
    seed: u64,
    plain: Segment,
    max_cases: u64,
) -> Result<TailDecision, TailError> {
    let criterion = TailCriterion {
        limit_mps: 3.5,
        max_fraction: 0.01,
        alpha: 0.025,
    };
    let first = FirstLook {
        seed,
        plain,
        design: SamplingDesign::Random,
    };
    decide_tail(s, cond, criterion, first, max_cases)
}

const NEAR_ROW: usize = 53;
const NEAR_K: f64 = 233.0;

#[test]
fn the_estimate_equals_plain_monte_carlo_on_a_row_near_the_limit() {
    let (s, cond, seed) = near_row();
    let n_plain = 1_000_000;
    let plain = simulate(
        &s,
        &cond,
        &RunPlan::new(n_plain, seed, SamplingDesign::Random),
        &[3.5],
    );
    let p = plain.above[0] as f64 / n_plain as f64;
    let plain_se = (p * (1.0 - p) / n_plain as f64).sqrt();
    assert!(
        (0.005..=0.02).contains(&p),
        "the row is near the limit: {p}"
    );
    let n = 30_000;
    let est: Vec<TailEstimate> = (0..24)
        .map(|k| estimate_tail(&s, &cond, seed ^ (k + 1), 3.5, 0.01, n).unwrap())
        .collect();
    let e: Vec<f64> = est.iter().map(|r| r.estimate).collect();
    let (m, sd) = mean_sd(&e);
    let se = sd / (e.len() as f64).sqrt();
    let one_plain = (p * (1.0 - p) / n as f64).sqrt();
    eprintln!(
        "row {NEAR_ROW} at {NEAR_K} K: plain {p:.5} ± {plain_se:.5}; tail mean {m:.5} ± {se:.5}, sd of one {sd:.2e} vs plain {one_plain:.2e}; drivers {:?}",
        est[0].drivers
    );
    assert!(
        (m - p).abs() <= 4.0 * (se * se + plain_se * plain_se).sqrt(),
        "{m} vs {p}"
    );
}

#[test]
fn the_decision_does_not_depend_on_the_thread_count() {
    let (s, cond, seed) = near_row();
    let plain = Segment {
        cases: 8192,
        exceeded: 80,
    };
    let run = || decide_near(&s, &cond, seed, plain, 200_000).unwrap();
    let one = thread_pool(Some(1)).unwrap().install(run);
    let three = thread_pool(Some(3)).unwrap().install(run);
    eprintln!("{one:?}");
    assert_eq!(one, three);
    assert!(one.cases > plain.cases);
    let est = || estimate_tail(&s, &cond, seed, 3.5, 0.01, 50_000).unwrap();
    let one = thread_pool(Some(1)).unwrap().install(est);
    let three = thread_pool(Some(3)).unwrap().install(est);
    assert_eq!(one, three);
}

#[test]
fn a_rig_outside_the_data_ranges_is_taken() {
    // A design may hold a rig the data files would not admit (a delay of 0 s):
    // the estimator takes whatever the sampler can draw, as the engine does, and
    // refuses only distributions it cannot (a negative sd).
    let (mut s, cond, seed) = near_row();
    s.set_dist(
        Var::Delay,
        Dist::Normal {
            mean: 0.0,
            sd: 0.008,
        },
    );
    assert!(s.check().is_err(), "outside the data's range");
    let plain = Segment {
        cases: 0,
        exceeded: 0,
    };
    let decide = |s: &Scenario| decide_near(s, &cond, seed, plain, 8192);
    let d = decide(&s);
    assert!(d.is_ok(), "{d:?}");
    s.set_dist(
        Var::Delay,
        Dist::Normal {
            mean: 0.1,
            sd: -1.0,
        },
    );
    let d = decide(&s);
    assert!(matches!(d, Err(TailError::Scenario(_))), "{d:?}");
}

#[test]
fn bad_parameters_are_refused() {
    let (s, cond, seed) = near_row();
    let plain = Segment {
        cases: 0,
        exceeded: 0,
    };
    let d = |lim: f64, m: f64, a: f64| {
        let criterion = TailCriterion {
            limit_mps: lim,
            max_fraction: m,
            alpha: a,
        };
        let first = FirstLook {
            seed,
            plain,
            design: SamplingDesign::Random,
        };
        decide_tail(&s, &cond, criterion, first, 1000)
    };
    assert!(d(f64::NAN, 0.01, 0.025).is_err());
    assert!(d(3.5, 0.0, 0.025).is_err());
    assert!(d(3.5, 1.5, 0.025).is_err());
    assert!(d(3.5, 0.01, 0.0).is_err());
    assert!(d(3.5, 0.01, f64::NAN).is_err());
    assert!(estimate_tail(&s, &cond, seed, f64::INFINITY, 0.01, 100).is_err());
}

#[test]
fn the_proposal_is_a_distribution_with_bounded_weights() {
    // Two shifts; cases drawn from q as the weighted waves draw them: the weights
    // average 1 (E_q[w] = 1), never exceed 1/(1 − β), and reweight an event of f
    // to its probability (here z_0 > 2, P = Φ̄(2)).
    let mut a = [0.0; N_VARS];
    a[0] = 2.5;
    let mut b = [0.0; N_VARS];
    b[1] = -2.0;
    b[2] = 1.0;
    for beta in [BETA_PASS, BETA_FAIL] {
        let clusters = [
            Cluster {
                centre: a,
                mass: 3.0,
                spread: 0.5,
            },
            Cluster {
                centre: b,
                mass: 1.0,
                spread: 0.8,
            },
        ];
        let m = Mixture::new(beta, &clusters, true);
        let mut rng = chunk_rng(5, 0);
        let n = 400_000;
        let (mut sum, mut sum_sq, mut event) = (0.0, 0.0, 0.0);
        for _ in 0..n {
            let mut z: [f64; N_VARS] = std::array::from_fn(|_| rng.normal());
            if let Some(k) = m.component(rng.uniform()) {
                m.components[k].draw(&mut z);
            }
            let w = m.ratio(&z);
            assert!(w > 0.0 && w <= m.bound(), "{w}");
            sum += w;
            sum_sq += w * w;
            if z[0] > 2.0 {
                event += w;
            }
        }
        let nf = n as f64;
        let se = ((sum_sq / nf - (sum / nf).powi(2)) / nf).sqrt();
        assert!((sum / nf - 1.0).abs() < 4.0 * se, "{} ± {se}", sum / nf);
        let p = 0.5 * erfc(2.0 / std::f64::consts::SQRT_2);
        assert!(
            (event / nf - p).abs() < 4.0 * se.max(1e-4),
            "{} vs {p}",
            event / nf
        );
        assert_eq!(m.bound(), 1.0 / (1.0 - beta));
    }
}

#[test]
fn the_replayed_first_look_finds_the_callers_exceedances() {
    // The replay draws exactly the engine's cases of the row's stream: as many
    // exceedances as the engine counted (all kept, below the fit's cap).
    let (s, cond, seed) = near_row();
    let n = 4096;
    let plain = simulate(
        &s,
        &cond,
        &RunPlan::new(n, seed, SamplingDesign::Random),
        &[3.5],
    );
    let model = Model {
        cond: &cond,
        limit_mps: 3.5,
    };
    let test = BoundedSequential::new(0.01, 0.025).unwrap();
    let mut run = Run::new(&s, &model, seed, test);
    run.replay(seed, n);
    assert!(plain.above[0] > 0);
    assert_eq!(run.points.len() as u64, plain.above[0]);
    // Fewer than ELITE_POINTS exceedances: the nearest cases make up the number.
    assert!(run.points.len() < ELITE_POINTS);
    assert_eq!(run.points.len() + run.near.len(), ELITE_POINTS);
}

#[test]
fn resampling_keeps_the_weights_total_and_each_points_share() {
    // 300 points, weights spanning three decades: 100 drawn keep Σω exactly, and
    // a point of weight ω is drawn ω/(Σω/100) times, rounded one way or the other.
    let points: Vec<Point> = (0..300)
        .map(|i| {
            let mut z = [0.0; N_VARS];
            z[0] = i as f64;
            Point {
                z,
                w: 10f64.powf((i % 7) as f64 / 2.0),
            }
        })
        .collect();
    let total: f64 = points.iter().map(|p| p.w).sum();
    let out = resample(&points, 100);
    assert_eq!(out.len(), 100);
    let kept: f64 = out.iter().map(|p| p.w).sum();
    assert!((kept - total).abs() <= 1e-9 * total, "{kept} vs {total}");
    let step = total / 100.0;
    for p in &points {
        let drawn = out.iter().filter(|o| o.z[0] == p.z[0]).count() as f64;
        assert!(
            (drawn - p.w / step).abs() < 1.0 + 1e-9,
            "{drawn} vs {}",
            p.w / step
        );
    }
    // Repeated thinning keeps the total: no point's weight grows without bound.
    let mut again = out.clone();
    for _ in 0..20 {
        again.extend_from_slice(&out);
        again = resample(&again, 100);
    }
    let max = again.iter().map(|p| p.w).fold(0.0, f64::max);
    assert!(max <= 21.0 * step * 1.000_001, "{max} vs {}", 21.0 * step);
}

#[test]
fn shrinking_zeroes_the_coordinates_within_their_noise() {
    // 40 points at 3 along variable 0 with noise ±1 in variable 1 (mean about
    // 0.1, its standard error 0.16): variable 1's shift goes to 0, variable 0's
    // stays (its noise is 0).
    let points: Vec<Point> = (0..40)
        .map(|i| {
            let mut z = [0.0; N_VARS];
            z[0] = 3.0;
            z[1] = if i % 2 == 0 { 1.0 } else { -0.8 };
            Point { z, w: 1.0 }
        })
        .collect();
    let all: Vec<&Point> = points.iter().collect();
    let c = cluster(&all, 1);
    assert_eq!(c.len(), 1);
    assert_eq!(c[0].centre[1], 0.0, "{c:?}");
    assert!((c[0].centre[0] - 3.0).abs() < 1e-12, "{c:?}");
}

#[test]
fn clustering_finds_two_separate_tails() {
    // Points in two clumps, at +3 and −3 along variable 4: two components, one at
    // each, their masses as the clumps'.
    let pt = |x: f64, y: f64| {
        let mut z = [0.0; N_VARS];
        z[4] = x;
        z[5] = y;
        Point { z, w: 1.0 }
    };
    let mut points = Vec::new();
    for i in 0..60 {
        let d = (i % 5) as f64 * 0.1;
        points.push(pt(3.0 + d, d));
        if i % 2 == 0 {
            points.push(pt(-3.0 - d, -d));
        }
    }
    let all: Vec<&Point> = points.iter().collect();
    let mut c = cluster(&all, 2);
    c.sort_by(|a, b| a.centre[4].total_cmp(&b.centre[4]));
    assert_eq!(c.len(), 2);
    assert!(
        (c[0].centre[4] + 3.2).abs() < 0.05 && (c[1].centre[4] - 3.2).abs() < 0.05,
        "{c:?}"
    );
    assert_eq!((c[0].mass, c[1].mass), (30.0, 60.0));
    // Along its centre's direction u ≈ (0.998, 0.062) in variables 4 and 5 a clump
    // spreads by d·(u_4 + u_5): sd √0.02·1.06 = 0.15. The other variables'
    // coordinates are all 0, so shrinking leaves them 0.
    assert!((c[1].spread - 0.15).abs() < 0.01, "{c:?}");
    assert!(c.iter().all(|k| k.centre[0] == 0.0));
    let m = fit(&points, BETA_PASS).expect("enough points");
    assert_eq!(m.components.len(), 2, "two tails want two components");
}
