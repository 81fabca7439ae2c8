//! Physical constants and unit conversions shared by every module.
//!
//! The report works in SI with G = 9.8 m/s² (not 9.80665); riggers weigh loads in
//! pounds. Conversions live here and nowhere else, with the one way every module writes
//! a number back to the user ([`number`], re-exported by `output::wording`).

/// Gravitational acceleration used throughout the report, m/s².
pub const G: f64 = 9.8;

/// Standard temperature at which catalogue thrusts and burn times are quoted, K.
pub(crate) const T_STANDARD_K: f64 = 288.0;

/// Standard sea-level pressure, kPa (report Appendix A).
pub(crate) const P0_STANDARD_KPA: f64 = 101.325;

/// Kilograms per international avoirdupois pound.
pub(crate) const KG_PER_LB: f64 = 0.453_592_37;

/// Pounds to kilograms.
pub(crate) fn lb_to_kg(lb: f64) -> f64 {
    lb * KG_PER_LB
}

/// Kilograms to pounds.
pub fn kg_to_lb(kg: f64) -> f64 {
    kg / KG_PER_LB
}

/// Degrees to radians.
pub(crate) fn deg_to_rad(deg: f64) -> f64 {
    deg * (std::f64::consts::PI / 180.0)
}

/// A number as a user wrote it, short: `3.42`, `-3000`, `1e300`, `1e-9` (the exponent
/// form only where the plain one would run to hundreds of digits).
pub fn number(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-6..1e15).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pound_round_trip() {
        assert!((lb_to_kg(kg_to_lb(2994.0)) - 2994.0).abs() < 1e-9);
        // 6600 lb is the rigger's example load: 2993.7 kg.
        assert!((lb_to_kg(6600.0) - 2993.709).abs() < 1e-3);
    }
}
