//! Bounded-memory statistics for Monte Carlo runs: fixed-width histograms (mergeable,
//! integer counts, so merging is exact in any order), central moments merged with
//! Pébay's formulas, percentiles, and binomial confidence intervals.
//!
//! Precision: a histogram of bin width `h` locates every percentile within `h/2`
//! (values are interpolated linearly inside a bin). Impact velocity uses 0.1 mm/s bins
//! over −10…30 m/s; values outside land in under/overflow counters and the exact
//! minimum and maximum are kept separately.

use serde::Serialize;

/// Fixed-width histogram with under/overflow counters and the exact extremes.
///
/// Its counts are held only over the bins between the lowest and the highest value
/// recorded (with some room either side), grown when a value lands outside: a run's
/// values fill a small part of the range its bins cover, and a run of a few thousand
/// cases then neither allocates nor clears nor copies the whole range. Every bin
/// outside holds zero; equality, quantiles and rebinning read it as the full range.
#[derive(Debug, Clone)]
pub struct Histogram {
    lo: f64,
    width: f64,
    inv_width: f64,
    /// Bins the histogram covers.
    bins: usize,
    /// The first bin held.
    start: usize,
    /// Counts of bins `start..start + counts.len()`.
    counts: Vec<u32>,
    under: u64,
    over: u64,
    n: u64,
    min: f64,
    max: f64,
}

/// Bins held past a new value at least, either side, when the bins held grow.
const ROOM: usize = 1024;

impl Histogram {
    /// `bins` bins of `width` starting at `lo`.
    pub fn new(lo: f64, width: f64, bins: usize) -> Histogram {
        Histogram {
            lo,
            width,
            inv_width: 1.0 / width,
            bins,
            start: 0,
            counts: Vec::new(),
            under: 0,
            over: 0,
            n: 0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        }
    }

    /// Impact velocity: −10…30 m/s at 0.1 mm/s.
    pub(crate) fn impact_velocity() -> Histogram {
        Histogram::new(-10.0, 1e-4, 400_000)
    }

    /// Time to impact: 0…20 s at 0.1 ms.
    pub(crate) fn time_to_impact() -> Histogram {
        Histogram::new(0.0, 1e-4, 200_000)
    }

    /// Bin width.
    pub fn width(&self) -> f64 {
        self.width
    }

    /// Record one value.
    #[inline]
    pub fn add(&mut self, x: f64) {
        self.n += 1;
        self.min = self.min.min(x);
        self.max = self.max.max(x);
        let k = (x - self.lo) * self.inv_width;
        if k < 0.0 {
            self.under += 1;
            return;
        }
        let i = k as usize;
        if let Some(c) = self.counts.get_mut(i.wrapping_sub(self.start)) {
            *c += 1;
        } else if i < self.bins {
            self.hold(i, i + 1, ROOM.max(self.counts.len()));
            self.counts[i - self.start] += 1;
        } else {
            self.over += 1;
        }
    }

    /// Hold the bins `from..to` (within the range) as well, with `room` more either
    /// side where the held bins grow that way.
    #[cold]
    fn hold(&mut self, from: usize, to: usize, room: usize) {
        let end = self.start + self.counts.len();
        let (start, stop) = if self.counts.is_empty() {
            (
                from.saturating_sub(room),
                to.saturating_add(room).min(self.bins),
            )
        } else {
            (
                if from < self.start {
                    from.saturating_sub(room)
                } else {
                    self.start
                },
                if to > end {
                    to.saturating_add(room).min(self.bins)
                } else {
                    end
                },
            )
        };
        if start == self.start && stop == end {
            return;
        }
        let mut counts = vec![0; stop - start];
        if !self.counts.is_empty() {
            counts[self.start - start..end - start].copy_from_slice(&self.counts);
        }
        self.start = start;
        self.counts = counts;
    }

    /// The count of bin `i`.
    fn bin(&self, i: usize) -> u32 {
        self.counts
            .get(i.wrapping_sub(self.start))
            .copied()
            .unwrap_or(0)
    }

    /// Add another histogram of the same shape.
    pub(crate) fn merge(&mut self, other: &Histogram) {
        debug_assert!(self.bins == other.bins && self.lo == other.lo);
        if !other.counts.is_empty() {
            self.hold(other.start, other.start + other.counts.len(), 0);
            let at = other.start - self.start;
            for (a, b) in self.counts[at..].iter_mut().zip(&other.counts) {
                *a += *b;
            }
        }
        self.under += other.under;
        self.over += other.over;
        self.n += other.n;
        self.min = self.min.min(other.min);
        self.max = self.max.max(other.max);
    }

    /// Number of values recorded.
    pub fn count(&self) -> u64 {
        self.n
    }

    /// Exact minimum (NaN when empty).
    pub fn min(&self) -> f64 {
        if self.n == 0 {
            f64::NAN
        } else {
            self.min
        }
    }

    /// Exact maximum (NaN when empty).
    pub fn max(&self) -> f64 {
        if self.n == 0 {
            f64::NAN
        } else {
            self.max
        }
    }

    /// Upper edge of the last bin (values at or above go to the overflow counter).
    pub fn upper(&self) -> f64 {
        self.lo + self.width * self.bins as f64
    }

    /// Values recorded below the first bin or above the last.
    pub fn outside(&self) -> u64 {
        self.under + self.over
    }

    /// Counts in `bins` equal bins over `[lo, hi]` (for display): each fine bin goes
    /// to the coarse bin holding its centre; fine bins outside `[lo, hi]` and the
    /// under/overflow counters are left out.
    pub(crate) fn rebin(&self, lo: f64, hi: f64, bins: usize) -> Vec<u64> {
        let mut out = vec![0u64; bins];
        if bins == 0 || hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
            return out;
        }
        let scale = bins as f64 / (hi - lo);
        for (j, &c) in self.counts.iter().enumerate() {
            let i = self.start + j;
            let centre = self.lo + self.width * (i as f64 + 0.5);
            let k = (centre - lo) * scale;
            if c > 0 && k >= 0.0 && centre <= hi {
                out[(k as usize).min(bins - 1)] += u64::from(c);
            }
        }
        out
    }

    /// Values at the given cumulative fractions (each in [0, 1], ascending), in one
    /// pass over the bins. The 0 and 1 fractions give the exact min and max.
    pub(crate) fn quantiles(&self, fractions: &[f64]) -> Vec<f64> {
        let mut out = Vec::with_capacity(fractions.len());
        if self.n == 0 {
            out.resize(fractions.len(), f64::NAN);
            return out;
        }
        let n = self.n as f64;
        // The bins below those held hold zero: the walk would pass them without
        // adding to `cum` (it stops only at a bin that reaches the target, never at an
        // empty one), so it starts at the first bin held.
        let mut cum = self.under as f64;
        let mut bin = 0usize;
        for &f in fractions {
            let target = (f * n).clamp(0.0, n);
            if f <= 0.0 {
                out.push(self.min);
                continue;
            }
            if f >= 1.0 {
                out.push(self.max);
                continue;
            }
            if target <= self.under as f64 {
                out.push(self.min);
                continue;
            }
            while bin < self.counts.len() && cum + f64::from(self.counts[bin]) < target {
                cum += f64::from(self.counts[bin]);
                bin += 1;
            }
            if bin >= self.counts.len() {
                out.push(self.max);
                continue;
            }
            let c = f64::from(self.counts[bin]).max(1.0);
            let at = (self.start + bin) as f64;
            let x = self.lo + self.width * (at + (target - cum) / c);
            // max/min, not clamp: never a panic, whatever was recorded.
            out.push(x.max(self.min).min(self.max));
        }
        out
    }
}

impl PartialEq for Histogram {
    /// Equal shapes and equal counts in every bin, however many of them each holds.
    fn eq(&self, o: &Histogram) -> bool {
        let held = |h: &Histogram| (h.start, h.start + h.counts.len());
        let ((a, b), (c, d)) = (held(self), held(o));
        let bins_equal = (a.min(c)..b.max(d)).all(|i| self.bin(i) == o.bin(i));
        (self.lo, self.width, self.bins) == (o.lo, o.width, o.bins)
            && (self.under, self.over, self.n) == (o.under, o.over, o.n)
            && (self.min, self.max) == (o.min, o.max)
            && bins_equal
    }
}

/// Running central moments up to the fourth (Welford update, Pébay merge).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Moments {
    n: f64,
    mean: f64,
    m2: f64,
    m3: f64,
    m4: f64,
}

impl Moments {
    /// Record one value.
    #[inline]
    pub fn add(&mut self, x: f64) {
        let n1 = self.n;
        self.n += 1.0;
        let n = self.n;
        let delta = x - self.mean;
        let dn = delta / n;
        let dn2 = dn * dn;
        let t1 = delta * dn * n1;
        self.mean += dn;
        self.m4 += t1 * dn2 * (n * n - 3.0 * n + 3.0) + 6.0 * dn2 * self.m2 - 4.0 * dn * self.m3;
        self.m3 += t1 * dn * (n - 2.0) - 3.0 * dn * self.m2;
        self.m2 += t1;
    }

    /// Combine with another set (order matters only in the last bits; callers merge in a
    /// fixed order for reproducibility).
    pub(crate) fn merge(&mut self, o: &Moments) {
        if o.n == 0.0 {
            return;
        }
        if self.n == 0.0 {
            *self = *o;
            return;
        }
        let (na, nb) = (self.n, o.n);
        let n = na + nb;
        let d = o.mean - self.mean;
        let d2 = d * d;
        let d3 = d2 * d;
        let d4 = d2 * d2;
        let m2 = self.m2 + o.m2 + d2 * na * nb / n;
        let m3 = self.m3
            + o.m3
            + d3 * na * nb * (na - nb) / (n * n)
            + 3.0 * d * (na * o.m2 - nb * self.m2) / n;
        let m4 = self.m4
            + o.m4
            + d4 * na * nb * (na * na - na * nb + nb * nb) / (n * n * n)
            + 6.0 * d2 * (na * na * o.m2 + nb * nb * self.m2) / (n * n)
            + 4.0 * d * (na * o.m3 - nb * self.m3) / n;
        *self = Moments {
            n,
            mean: self.mean + d * nb / n,
            m2,
            m3,
            m4,
        };
    }

    /// Number of values.
    pub fn count(&self) -> u64 {
        self.n as u64
    }

    /// Sample mean.
    pub fn mean(&self) -> f64 {
        if self.n == 0.0 {
            f64::NAN
        } else {
            self.mean
        }
    }

    /// Sample standard deviation (n − 1 denominator).
    pub fn std(&self) -> f64 {
        if self.n < 2.0 {
            0.0
        } else {
            (self.m2 / (self.n - 1.0)).sqrt()
        }
    }

    /// Skewness g1 = m3 / m2^1.5 (population moments; 0 for a constant).
    pub fn skewness(&self) -> f64 {
        if self.m2 <= 0.0 {
            0.0
        } else {
            self.n.sqrt() * self.m3 / self.m2.powf(1.5)
        }
    }

    /// Excess kurtosis g2 = m4/m2² − 3 (0 for a normal; 0 for a constant by convention).
    pub fn excess_kurtosis(&self) -> f64 {
        if self.m2 <= 0.0 {
            0.0
        } else {
            self.n * self.m4 / (self.m2 * self.m2) - 3.0
        }
    }
}

/// Power sums about a pivot (the first value): the cheap per-case accumulator of a
/// chunk, with no division per value. Converted to [`Moments`] once per chunk; with
/// the pivot inside the data the sums stay well conditioned.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PowerSums {
    pivot: f64,
    n: u64,
    s1: f64,
    s2: f64,
    s3: f64,
    s4: f64,
}

impl PowerSums {
    /// Record one value.
    #[inline]
    pub fn add(&mut self, x: f64) {
        if self.n == 0 {
            self.pivot = x;
        }
        self.n += 1;
        let d = x - self.pivot;
        let d2 = d * d;
        self.s1 += d;
        self.s2 += d2;
        self.s3 += d2 * d;
        self.s4 += d2 * d2;
    }

    /// Central moments of the recorded values.
    pub fn moments(&self) -> Moments {
        if self.n == 0 {
            return Moments::default();
        }
        let n = self.n as f64;
        let m = self.s1 / n;
        let (m2, m3, m4) = (self.s2 / n, self.s3 / n, self.s4 / n);
        // Raw moments about the pivot → central moments about the mean (times n).
        let c2 = (m2 - m * m).max(0.0);
        let c3 = m3 - 3.0 * m * m2 + 2.0 * m * m * m;
        let c4 = m4 - 4.0 * m * m3 + 6.0 * m * m * m2 - 3.0 * m * m * m * m;
        Moments {
            n,
            mean: self.pivot + m,
            m2: c2 * n,
            m3: c3 * n,
            m4: c4.max(0.0) * n,
        }
    }
}

/// Wilson score interval for a binomial proportion at 95 % (z = 1.959964).
pub(crate) fn wilson95(successes: u64, trials: u64) -> (f64, f64) {
    if trials == 0 {
        return (0.0, 1.0);
    }
    let z = 1.959_963_984_540_054_f64;
    let n = trials as f64;
    let p = successes as f64 / n;
    let z2 = z * z;
    let denom = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denom;
    let half = z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denom;
    let lo = if successes == 0 {
        0.0
    } else {
        (centre - half).max(0.0)
    };
    let hi = if successes == trials {
        1.0
    } else {
        (centre + half).min(1.0)
    };
    (lo, hi)
}

/// The seven percentiles a band chart draws: 0, 2.5, 25, 50, 75, 97.5 and 100 %.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct Spread {
    /// Smallest value.
    pub p0: f64,
    /// 2.5th percentile.
    pub p2_5: f64,
    /// 25th percentile.
    pub p25: f64,
    /// Median.
    pub p50: f64,
    /// 75th percentile.
    pub p75: f64,
    /// 97.5th percentile.
    pub p97_5: f64,
    /// Largest value.
    pub p100: f64,
}

impl Spread {
    /// The seven values, lowest first.
    pub fn values(&self) -> [f64; 7] {
        [
            self.p0, self.p2_5, self.p25, self.p50, self.p75, self.p97_5, self.p100,
        ]
    }
}

/// Summary of one distribution, in the JSON shape `simulate --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Distribution {
    pub mean: f64,
    pub std: f64,
    pub min: f64,
    pub max: f64,
    pub p2_5: f64,
    pub p25: f64,
    pub p50: f64,
    pub p75: f64,
    pub p97_5: f64,
    pub p99: f64,
    pub skewness: f64,
    /// Excess kurtosis g2 (0 for a normal).
    pub excess_kurtosis: f64,
    /// Percentile resolution of the histogram behind it.
    pub resolution: f64,
}

impl Distribution {
    /// Its band-chart percentiles.
    pub fn spread(&self) -> Spread {
        Spread {
            p0: self.min,
            p2_5: self.p2_5,
            p25: self.p25,
            p50: self.p50,
            p75: self.p75,
            p97_5: self.p97_5,
            p100: self.max,
        }
    }

    /// From a histogram (percentiles) and the matching moments.
    pub(crate) fn from_parts(h: &Histogram, m: &Moments) -> Distribution {
        let q = h.quantiles(&[0.025, 0.25, 0.5, 0.75, 0.975, 0.99]);
        Distribution {
            mean: m.mean(),
            std: m.std(),
            min: h.min(),
            max: h.max(),
            p2_5: q[0],
            p25: q[1],
            p50: q[2],
            p75: q[3],
            p97_5: q[4],
            p99: q[5],
            skewness: m.skewness(),
            excess_kurtosis: m.excess_kurtosis(),
            resolution: h.width(),
        }
    }
}

/// The report's frequency table: the value at every 0.2 % from 0 to 100 %.
pub fn frequency_table(h: &Histogram) -> Vec<(f64, f64)> {
    let fr: Vec<f64> = (0..=500).map(|i| f64::from(i) / 500.0).collect();
    let q = h.quantiles(&fr);
    fr.into_iter().map(|f| f * 100.0).zip(q).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moments_of_known_data() {
        let xs = [2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0];
        let mut m = Moments::default();
        xs.iter().for_each(|&x| m.add(x));
        assert!((m.mean() - 5.0).abs() < 1e-12);
        // Sample variance 32/7.
        assert!((m.std() - (32.0f64 / 7.0).sqrt()).abs() < 1e-12);
        // Population central moments: m2 = 4, m3 = 5.25, m4 = 44.5.
        assert!((m.skewness() - 5.25 / 8.0).abs() < 1e-12);
        assert!((m.excess_kurtosis() - (44.5 / 16.0 - 3.0)).abs() < 1e-12);
    }

    #[test]
    fn merged_moments_equal_sequential_moments() {
        let xs: Vec<f64> = (0..1000)
            .map(|i| ((i * 7919) % 1000) as f64 / 37.0)
            .collect();
        let mut all = Moments::default();
        xs.iter().for_each(|&x| all.add(x));
        let mut parts = Moments::default();
        for chunk in xs.chunks(77) {
            let mut p = Moments::default();
            chunk.iter().for_each(|&x| p.add(x));
            parts.merge(&p);
        }
        for (a, b) in [
            (all.mean(), parts.mean()),
            (all.std(), parts.std()),
            (all.skewness(), parts.skewness()),
            (all.excess_kurtosis(), parts.excess_kurtosis()),
        ] {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
    }

    #[test]
    fn power_sums_give_the_same_moments_as_welford() {
        let xs: Vec<f64> = (0..5000)
            .map(|i| 2.5 + (((i * 7919) % 1000) as f64 / 300.0).powi(2))
            .collect();
        let mut w = Moments::default();
        let mut p = PowerSums::default();
        for &x in &xs {
            w.add(x);
            p.add(x);
        }
        let q = p.moments();
        for (a, b) in [
            (w.mean(), q.mean()),
            (w.std(), q.std()),
            (w.skewness(), q.skewness()),
            (w.excess_kurtosis(), q.excess_kurtosis()),
        ] {
            assert!((a - b).abs() < 1e-9 * a.abs().max(1.0), "{a} vs {b}");
        }
    }

    #[test]
    fn histogram_quantiles_within_half_a_bin() {
        let mut h = Histogram::new(0.0, 0.01, 1000);
        for i in 0..10_000 {
            h.add(f64::from(i) / 1000.0); // 0 .. 9.999, uniform
        }
        let q = h.quantiles(&[0.0, 0.25, 0.5, 0.99, 1.0]);
        assert_eq!(q[0], 0.0);
        assert_eq!(q[4], 9.999);
        for (got, want) in [(q[1], 2.5), (q[2], 5.0), (q[3], 9.9)] {
            assert!((got - want).abs() <= 0.005 + 1e-3, "{got} vs {want}");
        }
    }

    #[test]
    fn rebin_keeps_every_count_inside_the_range() {
        let mut h = Histogram::new(0.0, 0.01, 1000);
        for i in 0..1000 {
            h.add(f64::from(i) / 100.0 + 0.005);
        }
        let coarse = h.rebin(0.0, 10.0, 4);
        assert_eq!(coarse, vec![250, 250, 250, 250]);
        assert_eq!(h.rebin(2.5, 5.0, 1), vec![250]);
        assert_eq!(h.outside(), 0);
        assert_eq!(h.upper(), 10.0);
    }

    /// The quantile walk over every bin of the range, as the histogram read before it
    /// held only some.
    fn dense_quantiles(h: &Histogram, fractions: &[f64]) -> Vec<f64> {
        let n = h.n as f64;
        let (mut cum, mut bin, mut out) = (h.under as f64, 0usize, Vec::new());
        for &f in fractions {
            let target = (f * n).clamp(0.0, n);
            if f <= 0.0 || target <= h.under as f64 {
                out.push(h.min);
                continue;
            }
            if f >= 1.0 {
                out.push(h.max);
                continue;
            }
            while bin < h.bins && cum + f64::from(h.bin(bin)) < target {
                cum += f64::from(h.bin(bin));
                bin += 1;
            }
            if bin >= h.bins {
                out.push(h.max);
                continue;
            }
            let c = f64::from(h.bin(bin)).max(1.0);
            let x = h.lo + h.width * (bin as f64 + (target - cum) / c);
            out.push(x.max(h.min).min(h.max));
        }
        out
    }

    #[test]
    fn the_bins_held_grow_both_ways_and_read_as_the_whole_range() {
        let mut h = Histogram::impact_velocity();
        let mut parts = [Histogram::impact_velocity(), Histogram::impact_velocity()];
        // Values far apart, each landing outside the bins held so far, then inside.
        let xs = [
            2.0, 2.05, 1.0, 25.0, -9.99, -12.0, 31.0, 2.0, 7.5, 0.0, 3.25, 3.25,
        ];
        for (i, &x) in xs.iter().enumerate() {
            h.add(x);
            parts[i % 2].add(x);
        }
        let [mut a, b] = parts;
        a.merge(&b);
        assert_eq!(a, h);
        assert!(h.counts.len() < h.bins, "holds {} bins", h.counts.len());
        assert_eq!((h.under, h.over, h.count()), (1, 1, 12));
        let fractions: Vec<f64> = (0..=400).map(|i| f64::from(i) / 400.0).collect();
        let (got, want) = (h.quantiles(&fractions), dense_quantiles(&h, &fractions));
        for (g, w) in got.iter().zip(&want) {
            assert_eq!(g.to_bits(), w.to_bits(), "{g} vs {w}");
        }
        // An empty histogram equals one that held bins and had none counted in them.
        let mut e = Histogram::impact_velocity();
        e.hold(10, 20, 0);
        assert_eq!(e, Histogram::impact_velocity());
    }

    #[test]
    fn histogram_merge_is_exact() {
        let mut a = Histogram::new(-1.0, 0.5, 8);
        let mut b = a.clone();
        let mut whole = a.clone();
        for (i, x) in [-3.0, 0.1, 0.2, 1.7, 2.9, 5.0].iter().enumerate() {
            whole.add(*x);
            if i % 2 == 0 {
                a.add(*x)
            } else {
                b.add(*x)
            }
        }
        a.merge(&b);
        assert_eq!(a, whole);
    }

    #[test]
    fn wilson_interval_brackets_and_is_exactish() {
        // Known value: 10 of 100 → (0.0552, 0.1744).
        let (lo, hi) = wilson95(10, 100);
        assert!(
            (lo - 0.0552).abs() < 1e-4 && (hi - 0.1744).abs() < 1e-4,
            "{lo} {hi}"
        );
        let (lo, hi) = wilson95(0, 1000);
        assert_eq!(lo, 0.0);
        // Rule of three: upper bound near 3/n for zero events (Wilson gives ~3.83/n).
        assert!(hi > 0.003 && hi < 0.004, "{hi}");
    }
}
