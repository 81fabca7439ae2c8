//! The proposal: the tail's points, their clustering, and the defensive mixture of
//! shifted normal components fitted to them.

use rayon::prelude::*;

use crate::montecarlo::sampling::{Dist, SampleBatch, Var, N_VARS};

use super::scores::z_score;
use super::{KMEANS_ITERATIONS, MAX_COMPONENTS, MIN_POINTS, POINTS_PER_COMPONENT};

/// An exceedance seen, in normal scores, with its sampling weight ω: 1 for a plain
/// case, the likelihood ratio w for a weighted one (times the share of its chunk's
/// exceedances it stands for), so sums of ω over the points estimate integrals over
/// the tail under f.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Point {
    pub(super) z: [f64; N_VARS],
    pub(super) w: f64,
}

impl Point {
    /// Case `i` of a plain batch (ω = 1).
    pub(super) fn plain(dists: &[Dist; N_VARS], b: &SampleBatch, i: usize) -> Point {
        Point {
            z: std::array::from_fn(|j| z_score(&dists[j], b.columns[j][i])),
            w: 1.0,
        }
    }
}

/// A cluster of the tail's points: its ω-weighted centre, its ω-mass, and the spread
/// (ω-weighted standard deviation) of its points along the direction of its centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Cluster {
    pub(super) centre: [f64; N_VARS],
    pub(super) mass: f64,
    pub(super) spread: f64,
}

/// Narrowest spread a component is given along its shift (a fit on few points
/// must not squeeze the component onto them).
pub(super) const MIN_SPREAD: f64 = 0.35;

/// One shifted component of the proposal: the normal with mean μ and, along the unit
/// direction u = μ/|μ|, standard deviation σ ≤ 1 (1 across it):
/// N(μ, I − (1 − σ²)·u·uᵀ). With t = u·z its density against f's is
///
/// ln g(z)/f(z) = |μ|·t − |μ|²/2 − (1/σ² − 1)·(t − |μ|)²/2 − ln σ,
///
/// a function of t alone (σ = 1: the plain shift, μ·z − |μ|²/2). The cross-entropy
/// fit of this family to a tail that lies beyond a plane is its points' mean and
/// their spread across the plane, below 1: it puts fewer cases deep in the tail,
/// where f is smallest.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Component {
    /// The shift μ.
    pub(super) mu: [f64; N_VARS],
    /// u = μ/|μ| (0 when μ = 0).
    pub(super) u: [f64; N_VARS],
    pub(super) norm: f64,
    pub(super) sigma: f64,
    /// ln π − ln σ − |μ|²/2.
    pub(super) offset: f64,
    /// (1/σ² − 1)/2.
    pub(super) squeeze: f64,
}

impl Component {
    pub(super) fn new(mu: [f64; N_VARS], share: f64, sigma: f64) -> Component {
        let norm = dot(&mu, &mu).sqrt();
        let (u, sigma) = if norm > 0.0 {
            (mu.map(|x| x / norm), sigma)
        } else {
            ([0.0; N_VARS], 1.0)
        };
        Component {
            mu,
            u,
            norm,
            sigma,
            offset: share.ln() - sigma.ln() - 0.5 * norm * norm,
            squeeze: 0.5 * (1.0 / (sigma * sigma) - 1.0),
        }
    }

    /// ln π·g(z)/f(z).
    #[inline]
    pub(super) fn log_ratio(&self, z: &[f64; N_VARS]) -> f64 {
        let t = dot(&self.u, z);
        let d = t - self.norm;
        self.offset + self.norm * t - self.squeeze * d * d
    }

    /// A draw of the component from a draw `z` of f: narrowed along u, then shifted.
    #[inline]
    pub(super) fn draw(&self, z: &mut [f64; N_VARS]) {
        let t = (self.sigma - 1.0) * dot(&self.u, z);
        for ((x, m), u) in z.iter_mut().zip(&self.mu).zip(&self.u) {
            *x += m + t * u;
        }
    }
}

/// The defensive mixture q = (1 − β)·f + β·Σ_k π_k·g_k of the standard normal f of
/// the normal scores and its components g_k ([`Component`]) toward the clusters of the
/// tail.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Mixture {
    pub(super) beta: f64,
    pub(super) components: Vec<Component>,
    /// Cumulative π_k, the last exactly 1.
    pub(super) cum: Vec<f64>,
}

impl Mixture {
    /// From the clusters (positive masses, any scale); `narrow`: each component as
    /// narrow along its shift as its cluster's spread (at least [`MIN_SPREAD`]), else
    /// of unit spread.
    pub(super) fn new(beta: f64, clusters: &[Cluster], narrow: bool) -> Mixture {
        let total: f64 = clusters.iter().map(|c| c.mass).sum();
        let mut acc = 0.0;
        let mut cum: Vec<f64> = clusters
            .iter()
            .map(|c| {
                acc += c.mass / total;
                acc
            })
            .collect();
        if let Some(last) = cum.last_mut() {
            *last = 1.0;
        }
        Mixture {
            beta,
            components: clusters
                .iter()
                .map(|c| {
                    let sigma = if narrow {
                        c.spread.clamp(MIN_SPREAD, 1.0)
                    } else {
                        1.0
                    };
                    Component::new(c.centre, c.mass / total, sigma)
                })
                .collect(),
            cum,
        }
    }

    /// The same shifts with defensive share `beta`.
    pub(super) fn with_beta(&self, beta: f64) -> Mixture {
        Mixture {
            beta,
            ..self.clone()
        }
    }

    /// The likelihood ratio w(z) = f(z)/q(z), in (0, [`Mixture::bound`]].
    #[inline]
    pub(super) fn ratio(&self, z: &[f64; N_VARS]) -> f64 {
        let mut s = 0.0;
        for c in &self.components {
            s += c.log_ratio(z).exp();
        }
        // (1 − β) + β·s ≥ 1 − β in floating point too, so w ≤ the bound.
        1.0 / ((1.0 - self.beta) + self.beta * s)
    }

    /// The bound 1/(1 − β) of every weight.
    pub(super) fn bound(&self) -> f64 {
        1.0 / (1.0 - self.beta)
    }

    /// The component a uniform `u` picks: None for f itself, else the shift's index.
    #[inline]
    pub(super) fn component(&self, u: f64) -> Option<usize> {
        if u < 1.0 - self.beta {
            return None;
        }
        let v = (u - (1.0 - self.beta)) / self.beta;
        Some(
            self.cum
                .partition_point(|&c| c <= v)
                .min(self.cum.len() - 1),
        )
    }

    /// The variables that move most in the shifts, largest first (up to three, each
    /// at least a third of its shift's length).
    pub(super) fn drivers(&self) -> Vec<Var> {
        let mut part = [0.0f64; N_VARS];
        for c in &self.components {
            for (p, x) in part.iter_mut().zip(&c.u) {
                *p = p.max(x.abs());
            }
        }
        let mut idx: Vec<usize> = (0..N_VARS).filter(|&j| part[j] >= 1.0 / 3.0).collect();
        idx.sort_by(|&i, &j| part[j].total_cmp(&part[i]));
        idx.into_iter().take(3).map(|j| Var::ALL[j]).collect()
    }
}

#[inline]
pub(super) fn dot(a: &[f64; N_VARS], b: &[f64; N_VARS]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

pub(super) fn distance2(a: &[f64; N_VARS], b: &[f64; N_VARS]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// Weighted k-means (Lloyd's iterations) of `points` into `k` clusters: the centres
/// and ω-masses of the non-empty ones. Started from the weighted mean, each further
/// centre at the point farthest (in ω·distance²) from those chosen: no random numbers,
/// so the fit depends on the points only.
pub(super) fn cluster(points: &[&Point], k: usize) -> Vec<Cluster> {
    let mean = |members: &mut dyn Iterator<Item = &&Point>| {
        let mut c = [0.0; N_VARS];
        let mut m = 0.0;
        for p in members {
            for (s, x) in c.iter_mut().zip(&p.z) {
                *s += p.w * x;
            }
            m += p.w;
        }
        (c.map(|x| if m > 0.0 { x / m } else { 0.0 }), m)
    };
    let mut centres = vec![mean(&mut points.iter()).0];
    while centres.len() < k {
        let far = points.iter().max_by(|a, b| {
            let d = |p: &Point| {
                p.w * centres
                    .iter()
                    .map(|c| distance2(c, &p.z))
                    .fold(f64::INFINITY, f64::min)
            };
            d(a).total_cmp(&d(b))
        });
        match far {
            Some(p) => centres.push(p.z),
            None => break,
        }
    }
    let nearest = |z: &[f64; N_VARS], centres: &[[f64; N_VARS]]| {
        (0..centres.len())
            .min_by(|&i, &j| distance2(&centres[i], z).total_cmp(&distance2(&centres[j], z)))
            .unwrap_or(0)
    };
    let mut owner = vec![0usize; points.len()];
    for _ in 0..KMEANS_ITERATIONS {
        let mut moved = false;
        for (o, p) in owner.iter_mut().zip(points) {
            let n = nearest(&p.z, &centres);
            moved |= n != *o;
            *o = n;
        }
        for (j, c) in centres.iter_mut().enumerate() {
            let (m, w) = mean(
                &mut points
                    .iter()
                    .zip(&owner)
                    .filter(|(_, &o)| o == j)
                    .map(|(p, _)| p),
            );
            if w > 0.0 {
                *c = m;
            }
        }
        if !moved {
            break;
        }
    }
    (0..centres.len())
        .filter_map(|j| {
            let members: Vec<&Point> = points
                .iter()
                .zip(&owner)
                .filter(|(_, &o)| o == j)
                .map(|(p, _)| *p)
                .collect();
            let centre = shrunk(&centres[j], &members);
            let norm = dot(&centre, &centre).sqrt();
            let (mut mass, mut moment) = (0.0, 0.0);
            for p in &members {
                mass += p.w;
                if norm > 0.0 {
                    let d = dot(&centre, &p.z) / norm - norm;
                    moment += p.w * d * d;
                }
            }
            (mass > 0.0).then(|| Cluster {
                centre,
                mass,
                spread: if norm > 0.0 {
                    (moment / mass).sqrt()
                } else {
                    1.0
                },
            })
        })
        .collect()
}

/// A cluster's centre with each coordinate shrunk toward 0 by its own noise (the
/// positive-part James–Stein rule, coordinate by coordinate): c_j·max(0, 1 − s_j²/c_j²),
/// s_j² the squared standard error of the ω-weighted mean of the members' z_j (ω-spread
/// over the effective number (Σω)²/Σω² of members). A variable that does not drive
/// the tail gets a shift of about its noise from a few points, and each such shift
/// multiplies the weighted cases' second moment by about exp(s_j²); shrunk, most are 0.
pub(super) fn shrunk(centre: &[f64; N_VARS], members: &[&Point]) -> [f64; N_VARS] {
    let (mut sw, mut sw2) = (0.0, 0.0);
    let mut var = [0.0; N_VARS];
    for p in members {
        sw += p.w;
        sw2 += p.w * p.w;
        for ((v, x), c) in var.iter_mut().zip(&p.z).zip(centre) {
            *v += p.w * (x - c) * (x - c);
        }
    }
    if !(sw > 0.0 && sw2 > 0.0) {
        return *centre;
    }
    let n_eff = sw * sw / sw2;
    std::array::from_fn(|j| {
        let c = centre[j];
        let se2 = var[j] / sw / n_eff;
        if c * c > se2 {
            c * (1.0 - se2 / (c * c))
        } else {
            0.0
        }
    })
}

/// The mixture of one to [`MAX_COMPONENTS`] components that best holds the tail's
/// points: each number of clusters, with components of unit spread and narrowed to
/// the clusters' spreads, is fitted on the even points and scored on the odd ones by
/// Σ ω·w(z), the estimated second moment E_f[w·1{exceeds}] of the weighted cases
/// (lower is better); the best is then fitted on all the points. None when there are
/// too few points to aim with.
pub(super) fn fit(points: &[Point], beta: f64) -> Option<Mixture> {
    if points.len() < MIN_POINTS {
        return None;
    }
    let train: Vec<&Point> = points.iter().step_by(2).collect();
    let test: Vec<&Point> = points.iter().skip(1).step_by(2).collect();
    let most = MAX_COMPONENTS
        .min(train.len() / POINTS_PER_COMPONENT)
        .max(1);
    // Each number of clusters on a core of its own; the choice made in order of k.
    let scores: Vec<[(f64, bool); 2]> = (1..=most)
        .into_par_iter()
        .map(|k| {
            let clusters = cluster(&train, k);
            [false, true].map(|narrow| {
                let m = Mixture::new(beta, &clusters, narrow);
                (
                    test.iter().map(|p| p.w * m.ratio(&p.z)).sum::<f64>(),
                    narrow,
                )
            })
        })
        .collect();
    let mut best: Option<(f64, usize, bool)> = None;
    for (k, pair) in (1..).zip(&scores) {
        for &(score, narrow) in pair {
            if best.is_none_or(|(b, _, _)| score < b) {
                best = Some((score, k, narrow));
            }
        }
    }
    let (_, k, narrow) = best?;
    let all: Vec<&Point> = points.iter().collect();
    let clusters = cluster(&all, k);
    (!clusters.is_empty()).then(|| Mixture::new(beta, &clusters, narrow))
}

/// `m` points drawn from `points` in proportion to their ω by systematic resampling
/// (at the fixed offsets (i + ½)·Σω/m of the running sum of ω: no random numbers),
/// each with ω = Σω/m. Σω is kept exactly, and each point is drawn about ω/(Σω/m)
/// times, so ω-weighted sums over the points keep their means; a heavy point may be
/// drawn more than once. (Keeping every other point and doubling its ω instead would
/// keep the first point at every thinning and double it each time.)
pub(super) fn resample(points: &[Point], m: usize) -> Vec<Point> {
    let total: f64 = points.iter().map(|p| p.w).sum();
    if m == 0 || total.is_nan() || total <= 0.0 {
        return Vec::new();
    }
    let step = total / m as f64;
    let mut out = Vec::with_capacity(m);
    let mut acc = 0.0;
    let mut it = points.iter();
    let mut current = it.next();
    for i in 0..m {
        let at = (i as f64 + 0.5) * step;
        while let Some(p) = current {
            if acc + p.w > at {
                break;
            }
            acc += p.w;
            current = it.next();
        }
        // Rounding can run past the last point: it takes the remaining draws.
        let p = current.or(points.last()).copied();
        if let Some(p) = p {
            out.push(Point { z: p.z, w: step });
        }
    }
    out
}
