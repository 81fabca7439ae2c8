//! Normal scores: every variable read as a standard normal draw (its own for a normal
//! variable, Φ⁻¹ of its distribution function for a uniform one).

use libm::erfc;

use crate::montecarlo::sampling::Dist;

/// The cumulative distribution of `d` at `x`, in [0, 1] (0.5 for a constant).
pub(super) fn cdf(d: &Dist, x: f64) -> f64 {
    match *d {
        Dist::Normal { mean, sd } => {
            if sd > 0.0 {
                0.5 * erfc(-(x - mean) / (sd * std::f64::consts::SQRT_2))
            } else {
                0.5
            }
        }
        Dist::Uniform { min, max } => {
            if max > min {
                ((x - min) / (max - min)).clamp(0.0, 1.0)
            } else {
                0.5
            }
        }
    }
}

/// The largest number below 1.
pub(super) const BELOW_ONE: f64 = 1.0 - f64::EPSILON / 2.0;

/// The standard normal distribution function.
#[inline]
pub(super) fn phi(z: f64) -> f64 {
    0.5 * erfc(-z / std::f64::consts::SQRT_2)
}

/// The standard normal quantile function, for u in (0, 1).
pub(super) fn phi_inv(u: f64) -> f64 {
    STANDARD.quantile(u.clamp(f64::MIN_POSITIVE, BELOW_ONE))
}

pub(super) const STANDARD: Dist = Dist::Normal { mean: 0.0, sd: 1.0 };

/// The normal score of a draw `x` of `d` (0 for a constant).
pub(super) fn z_score(d: &Dist, x: f64) -> f64 {
    match *d {
        Dist::Normal { mean, sd } if sd > 0.0 => (x - mean) / sd,
        Dist::Normal { .. } => 0.0,
        Dist::Uniform { .. } => phi_inv(cdf(d, x)),
    }
}

/// The value of `d` at normal score `z`.
#[inline]
pub(super) fn from_z(d: &Dist, z: f64) -> f64 {
    match *d {
        Dist::Normal { mean, sd } => mean + sd * z,
        Dist::Uniform { min, max } => min + (max - min) * phi(z),
    }
}
