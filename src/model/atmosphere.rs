//! Air density and parachute descent velocity (report eqs. 3–4, Appendix A).

use crate::model::units::G;

/// Altitude factor Af = (1 − A/44334)^5.2561 for a drop zone at `altitude_m` above sea level.
pub fn altitude_factor(altitude_m: f64) -> f64 {
    (1.0 - altitude_m / 44_334.0).powf(5.2561)
}

/// Steady descent velocity V0 (m/s, positive downward), report eq. 3:
/// V0 = sqrt(0.574·M·G·T / (P0·NFCDS·Af)), with P0 in kPa and the drag area in m².
#[inline]
pub fn descent_velocity(
    mass_kg: f64,
    temperature_k: f64,
    p0_kpa: f64,
    drag_area_m2: f64,
    altitude_factor: f64,
) -> f64 {
    (0.574 * mass_kg * G * temperature_k / (p0_kpa * drag_area_m2 * altitude_factor)).sqrt()
}

/// Nominal canopy area S = π d²/4 for a nominal diameter `d` in metres.
pub(crate) fn nominal_area(diameter_m: f64) -> f64 {
    std::f64::consts::PI * diameter_m * diameter_m / 4.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn altitude_factor_matches_report_range() {
        // Report §(d): A from 0 to 1525 m gives Af from 1 to 0.832.
        assert_eq!(altitude_factor(0.0), 1.0);
        assert!((altitude_factor(1525.0) - 0.832).abs() < 5e-4);
    }

    #[test]
    fn report_standard_case_drag_area() {
        // Report §(c): four 9.8 m canopies, F = 0.825, CD = 0.75 give NFCDS = 186.7 m².
        let nfcds = 4.0 * 0.825 * 0.75 * nominal_area(9.8);
        assert!((nfcds - 186.7).abs() < 0.05, "{nfcds}");
        assert!((nominal_area(9.8) - 75.43).abs() < 0.01);
    }
}
