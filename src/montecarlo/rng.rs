//! Cheap random numbers for the Monte Carlo: four xoshiro256++ generators advanced in
//! lock step (one 256-bit register's worth of state words, so the compiler vectorises
//! the update), uniform variates made from the bits without a division or a conversion
//! instruction, and normal variates by a 256-layer ziggurat whose tables are computed
//! here at first use.
//!
//! Every stream is a pure function of its seed: a chunk of cases always draws the same
//! numbers, whichever thread runs it.

use std::sync::LazyLock;

use rand::{Rng, RngExt, SeedableRng};
use rand_distr::Exp1;
use rand_xoshiro::Xoshiro256PlusPlus;

/// Lanes advanced together.
pub(crate) const LANES: usize = 4;

/// SplitMix64 (Steele, Lea and Flood): the recommended way to expand one 64-bit seed
/// into xoshiro state words.
#[derive(Debug, Clone)]
struct SplitMix64(u64);

/// SplitMix64's increment, the golden ratio in 64 bits.
pub(crate) const GOLDEN_GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

impl SplitMix64 {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(GOLDEN_GAMMA);
        mix64(self.0)
    }
}

/// SplitMix64's output function: a bijection of 64-bit words that scatters nearby
/// inputs (seeds, chunk numbers) to unrelated outputs.
pub(crate) fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The random streams of one chunk of cases: four xoshiro256++ lanes for the bulk
/// draws, and one more generator (the same algorithm, through `rand`'s interface) for
/// the rare draws of the ziggurat's slow path and for Latin hypercube permutations.
#[derive(Debug, Clone)]
pub struct Streams {
    /// `s[word][lane]`: state word `word` of lane `lane`.
    s: [[u64; LANES]; 4],
    /// Bits drawn but not yet used, and how many.
    pending: [u64; LANES],
    used: usize,
    spare: Xoshiro256PlusPlus,
}

impl Streams {
    /// The streams seeded from `seed`: SplitMix64 expands it into the 16 lane words and
    /// the spare generator's 4.
    pub fn new(seed: u64) -> Streams {
        let mut sm = SplitMix64(seed);
        let mut s = [[0u64; LANES]; 4];
        for lane in 0..LANES {
            for word in &mut s {
                word[lane] = sm.next();
            }
        }
        let mut bytes = [0u8; 32];
        for chunk in bytes.chunks_exact_mut(8) {
            chunk.copy_from_slice(&sm.next().to_le_bytes());
        }
        Streams {
            s,
            pending: [0; LANES],
            used: LANES,
            spare: Xoshiro256PlusPlus::from_seed(bytes),
        }
    }

    /// One output of every lane (xoshiro256++, Blackman and Vigna 2019).
    #[inline(always)]
    pub(crate) fn next4(&mut self) -> [u64; LANES] {
        let [s0, s1, s2, s3] = &mut self.s;
        let mut out = [0u64; LANES];
        for l in 0..LANES {
            out[l] = s0[l]
                .wrapping_add(s3[l])
                .rotate_left(23)
                .wrapping_add(s0[l]);
            let t = s1[l] << 17;
            s2[l] ^= s0[l];
            s3[l] ^= s1[l];
            s1[l] ^= s2[l];
            s0[l] ^= s3[l];
            s2[l] ^= t;
            s3[l] = s3[l].rotate_left(45);
        }
        out
    }

    /// The next 64 random bits of the lanes, in lane order.
    #[inline(always)]
    pub(crate) fn next_u64(&mut self) -> u64 {
        if self.used == LANES {
            self.pending = self.next4();
            self.used = 0;
        }
        let x = self.pending[self.used];
        self.used += 1;
        x
    }

    /// The generator for rare and sequential draws.
    pub(crate) fn spare(&mut self) -> &mut Xoshiro256PlusPlus {
        &mut self.spare
    }

    /// Fill `out` with `min + (max − min)·U`, U uniform on [0, 1).
    #[inline]
    pub(crate) fn fill_uniform(&mut self, out: &mut [f64], min: f64, max: f64) {
        let width = max - min;
        self.fill_uniform_with(out, |u| min + width * u);
    }

    /// Fill `out` with U itself, uniform on [0, 1): the draws [`Streams::fill_uniform`]
    /// scales, from the same bits (its `min + (max − min)·U` of these is its output).
    #[inline]
    pub(crate) fn fill_unit(&mut self, out: &mut [f64]) {
        self.fill_uniform_with(out, |u| u);
    }

    #[inline(always)]
    fn fill_uniform_with(&mut self, out: &mut [f64], f: impl Fn(f64) -> f64) {
        let mut it = out.chunks_exact_mut(LANES);
        for block in &mut it {
            let bits = self.next4();
            for (x, b) in block.iter_mut().zip(bits) {
                *x = f(unit(b));
            }
        }
        for x in it.into_remainder() {
            *x = f(self.uniform());
        }
    }

    /// Fill `out` with `mean + sd·Z`, Z standard normal.
    #[inline]
    pub fn fill_normal(&mut self, out: &mut [f64], mean: f64, sd: f64) {
        self.fill_normal_with(out, |z| mean + sd * z);
    }

    /// Fill `out` with Z itself, standard normal: the draws [`Streams::fill_normal`]
    /// scales, from the same bits (its `mean + sd·Z` of these is its output).
    #[inline]
    pub(crate) fn fill_std_normal(&mut self, out: &mut [f64]) {
        self.fill_normal_with(out, |z| z);
    }

    #[inline(always)]
    fn fill_normal_with(&mut self, out: &mut [f64], f: impl Fn(f64) -> f64) {
        let z = &*ZIGGURAT;
        let mut it = out.chunks_exact_mut(LANES);
        for block in &mut it {
            let bits = self.next4();
            for (x, b) in block.iter_mut().zip(bits) {
                *x = f(z.draw(b, &mut self.spare));
            }
        }
        for x in it.into_remainder() {
            *x = f(self.normal());
        }
    }

    /// One standard normal variate.
    #[inline]
    pub fn normal(&mut self) -> f64 {
        let b = self.next_u64();
        ZIGGURAT.draw(b, &mut self.spare)
    }

    /// One uniform variate on [0, 1).
    #[inline]
    pub fn uniform(&mut self) -> f64 {
        unit(self.next_u64())
    }
}

/// The top 52 bits as a uniform variate on [0, 1): they become the mantissa of a
/// number in [1, 2), from which 1 is taken (exact).
#[inline(always)]
fn unit(bits: u64) -> f64 {
    f64::from_bits((bits >> 12) | 0x3FF0_0000_0000_0000) - 1.0
}

/// The top 52 bits as a uniform variate on [−1, 1), through [2, 4).
#[inline(always)]
fn signed_unit(bits: u64) -> f64 {
    f64::from_bits((bits >> 12) | 0x4000_0000_0000_0000) - 3.0
}

/// Ziggurat tables for the standard normal (Marsaglia and Tsang 2000), 256 layers of
/// equal area `v` under f(x) = exp(−x²/2): layer 0 is the base strip with the tail
/// beyond `r`, layers 1…255 rectangles stacked on it.
struct Ziggurat {
    /// x[i]: half-width of layer i (x[0] = v/f(r), the base strip's equivalent width;
    /// x[1] = r; x[256] = 0).
    x: [f64; 257],
    /// f(x[i]).
    f: [f64; 257],
}

/// Right edge of the base strip for 256 layers: the r for which the stack of equal
/// layers closes exactly at the peak (checked in the tests).
const ZIG_R: f64 = 3.654_152_885_361_009;

static ZIGGURAT: LazyLock<Ziggurat> = LazyLock::new(Ziggurat::new);

impl Ziggurat {
    fn new() -> Ziggurat {
        let r = ZIG_R;
        let pdf = |x: f64| (-0.5 * x * x).exp();
        let v = r * pdf(r)
            + (std::f64::consts::PI / 2.0).sqrt()
                * statrs::function::erf::erfc(r / std::f64::consts::SQRT_2);
        let mut x = [0.0; 257];
        let mut f = [0.0; 257];
        x[0] = v / pdf(r);
        x[1] = r;
        for i in 1..255 {
            x[i + 1] = (-2.0 * (pdf(x[i]) + v / x[i]).ln()).sqrt();
        }
        x[256] = 0.0;
        for i in 0..257 {
            f[i] = pdf(x[i]);
        }
        Ziggurat { x, f }
    }

    /// A standard normal variate from 64 random bits: the low 8 pick the layer, the top
    /// 52 the position across it. About 99 % of draws end at the first comparison.
    #[inline(always)]
    fn draw(&self, bits: u64, spare: &mut Xoshiro256PlusPlus) -> f64 {
        match self.try_layer(bits) {
            (_, x, true) => x,
            (i, x, false) => self.slow(i, x, spare),
        }
    }

    /// The layer the bits pick, the point across it, and whether the point lies inside
    /// the layer's rectangle under the curve (then it is the variate).
    #[inline(always)]
    fn try_layer(&self, bits: u64) -> (usize, f64, bool) {
        let i = (bits & 0xFF) as usize;
        let x = signed_unit(bits) * self.x[i];
        (i, x, x.abs() < self.x[i + 1])
    }

    /// The rest of the ziggurat: the tail beyond r from layer 0, the wedge test in the
    /// other layers, and a fresh draw when the wedge rejects.
    #[cold]
    fn slow(&self, mut i: usize, mut x: f64, spare: &mut Xoshiro256PlusPlus) -> f64 {
        loop {
            if i == 0 {
                // Marsaglia's tail method: a = E₁/r, accepted when 2·E₂ > a², with E₁, E₂
                // standard exponential.
                let r = ZIG_R;
                loop {
                    let a: f64 = spare.sample::<f64, _>(Exp1) / r;
                    let b: f64 = spare.sample(Exp1);
                    if 2.0 * b > a * a {
                        return if x < 0.0 { -(r + a) } else { r + a };
                    }
                }
            }
            let y = self.f[i] + spare.random::<f64>() * (self.f[i + 1] - self.f[i]);
            if y < (-0.5 * x * x).exp() {
                return x;
            }
            let inside;
            (i, x, inside) = self.try_layer(spare.next_u64());
            if inside {
                return x;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_are_xoshiro256plusplus() {
        // Each lane, seeded with the same words, runs exactly as rand_xoshiro's generator.
        let mut st = Streams::new(42);
        let mut reference: Vec<Xoshiro256PlusPlus> = (0..LANES)
            .map(|l| {
                let mut bytes = [0u8; 32];
                for (w, chunk) in bytes.chunks_exact_mut(8).enumerate() {
                    chunk.copy_from_slice(&st.s[w][l].to_le_bytes());
                }
                Xoshiro256PlusPlus::from_seed(bytes)
            })
            .collect();
        for _ in 0..1000 {
            let out = st.next4();
            for (l, r) in reference.iter_mut().enumerate() {
                assert_eq!(out[l], r.next_u64());
            }
        }
    }

    #[test]
    fn seeds_give_reproducible_distinct_streams() {
        let a: Vec<u64> = (0..9).map(|_| Streams::new(7).next_u64()).collect();
        assert!(a.windows(2).all(|w| w[0] == w[1]));
        let mut s = Streams::new(7);
        let first: Vec<u64> = (0..8).map(|_| s.next_u64()).collect();
        let mut t = Streams::new(8);
        assert!(first.iter().all(|&x| x != t.next_u64()));
    }

    #[test]
    fn ziggurat_layers_close_at_the_peak_with_equal_areas() {
        let z = &*ZIGGURAT;
        // The top layer, of width x[255], reaches f = 1 exactly when r is right. The
        // recurrence magnifies r's last-digit rounding about 10⁵-fold by the top, so the
        // closure is checked to 10⁻⁹: a probability error far below any Monte Carlo's.
        let v = z.x[0] * z.f[1];
        let top = z.f[255] + v / z.x[255];
        assert!((top - 1.0).abs() < 1e-9, "{top}");
        for i in 1..255 {
            let area = z.x[i] * (z.f[i + 1] - z.f[i]);
            assert!(
                (area - v).abs() < 1e-12 * v.max(1.0),
                "layer {i}: {area} vs {v}"
            );
        }
        assert!(z.x.windows(2).skip(1).all(|w| w[0] > w[1]));
    }

    #[test]
    fn unit_variates_cover_their_intervals() {
        assert_eq!(unit(0), 0.0);
        assert_eq!(unit(u64::MAX), 1.0 - f64::EPSILON);
        assert_eq!(signed_unit(0), -1.0);
        assert_eq!(signed_unit(u64::MAX), 1.0 - 2.0 * f64::EPSILON);
    }

    /// Standard normal CDF.
    fn phi(x: f64) -> f64 {
        0.5 * statrs::function::erf::erfc(-x / std::f64::consts::SQRT_2)
    }

    #[test]
    fn normal_variates_have_the_normal_distribution() {
        // 4 million draws: the mean, variance and fourth moment, and the fraction below
        // each of 14 points from −4.5 to 4.5 (tails included), each within 5 standard
        // errors of its exact value — a defect in any layer or in the tail shows here.
        let n = 4_000_000usize;
        let mut st = Streams::new(2026);
        let mut buf = vec![0.0; n];
        st.fill_normal(&mut buf, 0.0, 1.0);
        let nf = n as f64;
        let mean = buf.iter().sum::<f64>() / nf;
        let var = buf.iter().map(|x| x * x).sum::<f64>() / nf;
        let m4 = buf.iter().map(|x| x.powi(4)).sum::<f64>() / nf;
        assert!(mean.abs() < 5.0 / nf.sqrt(), "mean {mean}");
        assert!(
            (var - 1.0).abs() < 5.0 * 2f64.sqrt() / nf.sqrt(),
            "var {var}"
        );
        assert!((m4 - 3.0).abs() < 5.0 * 96f64.sqrt() / nf.sqrt(), "m4 {m4}");
        for x in [
            -4.5, -3.7, -3.0, -2.0, -1.0, -0.5, -0.1, 0.1, 0.5, 1.0, 2.0, 3.0, 3.7, 4.5,
        ] {
            let p = phi(x);
            let got = buf.iter().filter(|&&z| z < x).count() as f64 / nf;
            let se = (p * (1.0 - p) / nf).sqrt();
            assert!((got - p).abs() < 5.0 * se, "P(Z < {x}): {got} vs {p}");
        }
        // Scaling: mean + sd·Z.
        let mut st = Streams::new(1);
        let mut few = [0.0; 7];
        st.fill_normal(&mut few, 10.0, 0.0);
        assert!(few.iter().all(|&x| x == 10.0));
    }

    #[test]
    fn uniform_variates_are_uniform() {
        let n = 1_000_000usize;
        let mut st = Streams::new(5);
        let mut buf = vec![0.0; n];
        st.fill_uniform(&mut buf, 2.0, 4.0);
        assert!(buf.iter().all(|&x| (2.0..4.0).contains(&x)));
        // Ten equal bins, each within 5 binomial standard errors of n/10.
        let mut bins = [0usize; 10];
        for x in &buf {
            bins[((x - 2.0) * 5.0) as usize] += 1;
        }
        let se = (n as f64 * 0.1 * 0.9).sqrt();
        for b in bins {
            assert!((b as f64 - n as f64 / 10.0).abs() < 5.0 * se, "{bins:?}");
        }
    }
}
