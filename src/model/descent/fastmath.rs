//! The elementary functions of the descent model's common path as plain polynomials:
//! no table, no branch and no call, so that the batch kernel
//! ([`crate::model::descent::land_batch`]) vectorises, and a case landed alone gives the same
//! bits as the same case landed in a batch.
//!
//! Each function is valid on a stated domain only; the model checks the domain and sends
//! any case outside it down the general path, which uses the standard library's
//! functions. On their domains the polynomials are the Taylor series truncated where
//! the first omitted term is below 10⁻¹⁸ of the result, so their error is that of
//! evaluating them in `f64`: about one unit in the last place (tested against the
//! standard library below).

/// Largest |x| for [`sin_cos`], rad (just under π/4).
pub const TRIG_MAX: f64 = 0.785;

/// Domain of [`ln`]: [1/√2, √2].
pub const LN_MIN: f64 = std::f64::consts::FRAC_1_SQRT_2;
/// Upper end of the domain of [`ln`].
pub const LN_MAX: f64 = std::f64::consts::SQRT_2;

/// 1/n!, correctly rounded (n! is exact in `f64` for n ≤ 18).
const fn inv_factorial(n: u32) -> f64 {
    let mut f = 1.0;
    let mut k = 2;
    while k <= n {
        f *= k as f64;
        k += 1;
    }
    1.0 / f
}

/// (−1)ᵏ/(2k + first)!, k = 1…8: the Taylor coefficients after the leading term of
/// sin x / x (first = 1) and of cos x (first = 0).
const fn alternating_series(first: u32) -> [f64; 8] {
    let mut c = [0.0; 8];
    let mut k = 0;
    while k < 8 {
        let v = inv_factorial(2 * (k as u32 + 1) + first);
        c[k] = if k % 2 == 0 { -v } else { v };
        k += 1;
    }
    c
}

/// Coefficients of sin x / x in x², after the leading 1.
const SIN: [f64; 8] = alternating_series(1);

/// Coefficients of cos x in x², after the leading 1.
const COS: [f64; 8] = alternating_series(0);

/// 1/(2k+1), k = 1…11: the series of atanh f / f.
const ATANH: [f64; 11] = {
    let mut c = [0.0; 11];
    let mut k = 0;
    while k < 11 {
        c[k] = 1.0 / (2 * k + 3) as f64;
        k += 1;
    }
    c
};

/// Horner evaluation of c[0] + c[1]·z + … (coefficients in ascending order).
#[inline(always)]
fn horner<const N: usize>(c: &[f64; N], z: f64) -> f64 {
    let mut p = c[N - 1];
    let mut k = N - 1;
    while k > 0 {
        k -= 1;
        p = p * z + c[k];
    }
    p
}

/// (sin x, cos x) for |x| ≤ [`TRIG_MAX`]. The omitted terms x¹⁹/19! and x¹⁸/18! are
/// below 2·10⁻¹⁸ there.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let z = x * x;
    let s = x + x * z * horner(&SIN, z);
    let c = 1.0 + z * horner(&COS, z);
    (s, c)
}

/// tan x for |x| ≤ [`TRIG_MAX`].
#[inline(always)]
pub fn tan(x: f64) -> f64 {
    let (s, c) = sin_cos(x);
    s / c
}

/// Natural logarithm for `d` in [[`LN_MIN`], [`LN_MAX`]]: 2·atanh f with
/// f = (d − 1)/(d + 1), |f| ≤ 0.1716, so the omitted term f²⁵/25 is below 10⁻¹⁹ of
/// the result. `d − 1` is exact there (Sterbenz), so the relative error stays near one
/// ulp even as d → 1.
#[inline(always)]
pub fn ln(d: f64) -> f64 {
    let f = (d - 1.0) / (d + 1.0);
    let z = f * f;
    let t = f + f;
    t + t * z * horner(&ATANH, z)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place.
    fn ulps(a: f64, b: f64) -> f64 {
        ((a - b) / b.abs().max(f64::MIN_POSITIVE) / f64::EPSILON).abs()
    }

    #[test]
    fn coefficients_are_the_taylor_series() {
        assert_eq!(SIN[0], -1.0 / 6.0);
        assert_eq!(SIN[1], 1.0 / 120.0);
        assert_eq!(COS[0], -0.5);
        assert_eq!(COS[1], 1.0 / 24.0);
        assert_eq!(ATANH[0], 1.0 / 3.0);
        assert_eq!(ATANH[10], 1.0 / 23.0);
        assert_eq!(inv_factorial(17), 1.0 / 355_687_428_096_000.0);
    }

    #[test]
    fn trig_agrees_with_the_standard_library_on_its_domain() {
        let n = 200_000;
        let mut worst = (0.0f64, 0.0f64, 0.0f64);
        for i in 0..=n {
            let x = TRIG_MAX * (2.0 * f64::from(i) / f64::from(n) - 1.0);
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            if x != 0.0 {
                worst.0 = worst.0.max(ulps(s, s0));
            } else {
                assert_eq!(s, 0.0);
            }
            worst.1 = worst.1.max(ulps(c, c0));
            worst.2 = worst.2.max(ulps(tan(x), x.tan()));
        }
        assert!(
            worst.0 <= 2.0 && worst.1 <= 2.0 && worst.2 <= 3.0,
            "{worst:?}"
        );
        // Tiny arguments: sin x = x and cos x = 1 to the last bit.
        assert_eq!(sin_cos(1e-9), (1e-9, 1.0));
    }

    #[test]
    fn ln_agrees_with_the_standard_library_on_its_domain() {
        let n = 200_000;
        let mut worst = 0.0f64;
        for i in 0..=n {
            let d = LN_MIN + (LN_MAX - LN_MIN) * f64::from(i) / f64::from(n);
            if d != 1.0 {
                worst = worst.max(ulps(ln(d), d.ln()));
            }
        }
        assert!(worst <= 2.0, "{worst}");
        assert_eq!(ln(1.0), 0.0);
        // Next to 1, where ln d ≈ d − 1, the relative error stays small.
        let d = 1.0 + 1e-12;
        assert!(ulps(ln(d), d.ln()) <= 2.0);
    }
}
