//! Checked values of the JSON data files: each newtype refuses a bad value while it is
//! deserialised (`#[serde(try_from = ...)]`), so a value that is read is in range. The
//! refusal says what the value must be; [`super::json`] adds the file, line and field.
//!
//! JSON has no NaN or infinity (serde_json refuses `1e999`), so every number read is
//! finite before it gets here.

use serde::Deserialize;

use super::kn_to_n;
use crate::output::wording::echo;

/// What a checked value of a data file must be and is not; the text is the refusal
/// [`super::json`] places after the file, line and field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CheckError {
    /// A number outside its interval; `must` is the words for the interval.
    #[error("{} must be {must}", echo(*value))]
    Interval { value: f64, must: &'static str },
    /// A `[low, high]` pair that is reversed or outside `[min, max]`.
    #[error("[{}, {}] must be [low, high] within [{min}, {max}]", echo(*low), echo(*high))]
    Span {
        low: f64,
        high: f64,
        min: f64,
        max: f64,
    },
    /// A thrust (kN) that is not a positive whole number of newtons.
    #[error("{} must be a positive whole number of newtons", echo(*.0))]
    Newtons(f64),
    /// A most-motors count outside 1..=`most`.
    #[error("{n} must be within 1..={most}")]
    MaxMotors { n: u32, most: u32 },
    /// No allowed count of a motor size.
    #[error("empty: no count of a motor size is allowed")]
    NoCounts,
    /// 0 among the allowed counts.
    #[error("0 is not a count: list the counts of one size a pack may hold (0 is always allowed)")]
    ZeroCount,
    /// A count listed twice.
    #[error("{0} is listed twice")]
    CountTwice(u32),
    /// Temperatures empty, not ascending or outside [150, 400] K.
    #[error("must be a non-empty ascending list within [150, 400] K")]
    Temperatures,
    /// Limits empty, not ascending or not positive.
    #[error("must be a non-empty ascending list of positive speeds")]
    Limits,
    /// A blank name.
    #[error("empty")]
    BlankName,
    /// A case count outside 1..=`most`.
    #[error("{n} must be a whole number of cases within 1..={most}")]
    Cases { n: u64, most: u64 },
}

/// A number in an interval: the newtype, its test and the words for what it must be.
macro_rules! interval {
    ($(#[$doc:meta])* $name:ident, |$v:ident| $ok:expr, $must:literal) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
        #[serde(try_from = "f64")]
        pub struct $name(pub f64);

        impl TryFrom<f64> for $name {
            type Error = CheckError;

            fn try_from($v: f64) -> Result<Self, CheckError> {
                if $ok {
                    Ok($name($v))
                } else {
                    Err(CheckError::Interval {
                        value: $v,
                        must: $must,
                    })
                }
            }
        }
    };
}

interval!(
    /// A positive number.
    Positive,
    |v| v > 0.0,
    "positive"
);
interval!(
    /// A number ≥ 0 (a standard deviation).
    NonNegative,
    |v| v >= 0.0,
    "at least 0"
);
interval!(
    /// A mass of the chart, kg: [10, 1e6]. Below 10 kg no parachute cluster and
    /// retrorocket pack is rigged, and the tables' descent velocities (a few cm/s at
    /// grams) and times to impact lose meaning.
    MassKg,
    |v| (10.0..=1e6).contains(&v),
    "within [10, 1e6] kg (10 kg: the lightest load a parachute cluster and a retrorocket pack are rigged for)"
);
interval!(
    /// The delay from primary burnout to sustainer ignition, s: [0, 10].
    DelayS,
    |v| (0.0..=10.0).contains(&v),
    "within [0, 10] s"
);
interval!(
    /// The relative standard deviation of the rigged-weight measurement: [0, 0.05]
    /// (0: an exact scale; 5 % is far worse than any scale a load is weighed on).
    WeighingSdRel,
    |v| (0.0..=0.05).contains(&v),
    "within [0, 0.05] (the relative σ of the rigged weight: 0.005 is 0.5 % of reading, 0 an exact scale)"
);
interval!(
    /// The step V0 is rounded to before the band check, m/s: [0, 1].
    ResolutionMps,
    |v| (0.0..=1.0).contains(&v),
    "within [0, 1] m/s"
);
interval!(
    /// A target thrust/mass ratio, G: (0, 100].
    RatioG,
    |v| v > 0.0 && v <= 100.0,
    "within (0, 100] G"
);
interval!(
    /// A σ of a thrust/mass ratio, G: [0, 10).
    SigmaG,
    |v| (0.0..10.0).contains(&v),
    "within [0, 10)"
);
interval!(
    /// A confidence level: (0, 1).
    Confidence,
    |v| v > 0.0 && v < 1.0,
    "within (0, 1)"
);
interval!(
    /// The error rate of a sequential decision: (0, 0.5].
    ErrorRate,
    |v| v > 0.0 && v <= 0.5,
    "within (0, 0.5]"
);
interval!(
    /// A fraction: [0, 1].
    Fraction,
    |v| (0.0..=1.0).contains(&v),
    "within [0, 1]"
);

/// A `[low, high]` range inside fixed bounds.
macro_rules! span {
    ($(#[$doc:meta])* $name:ident, $lo:expr, $hi:expr) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
        #[serde(try_from = "[f64; 2]")]
        pub struct $name(pub [f64; 2]);

        impl TryFrom<[f64; 2]> for $name {
            type Error = CheckError;

            fn try_from([a, b]: [f64; 2]) -> Result<Self, CheckError> {
                let (lo, hi): (f64, f64) = ($lo, $hi);
                if lo <= a && a <= b && b <= hi {
                    Ok($name([a, b]))
                } else {
                    Err(CheckError::Span {
                        low: a,
                        high: b,
                        min: lo,
                        max: hi,
                    })
                }
            }
        }
    };
}

span!(
    /// Drop-zone altitudes, m.
    AltitudeRange,
    -500.0,
    10_000.0
);
span!(
    /// Wind speeds, m/s.
    WindRange,
    0.0,
    100.0
);
span!(
    /// Terrain slopes, degrees.
    SlopeRange,
    -45.0,
    45.0
);
span!(
    /// Swing angles, degrees.
    SwingRange,
    -60.0,
    60.0
);

/// A thrust given in kN, held as whole newtons.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(try_from = "f64")]
pub struct Newtons(pub i64);

impl TryFrom<f64> for Newtons {
    type Error = CheckError;

    fn try_from(kn: f64) -> Result<Self, CheckError> {
        kn_to_n(kn).map(Newtons).ok_or(CheckError::Newtons(kn))
    }
}

/// Most motors of a pack: 1 to [`super::MAX_MOTORS_PER_PACK`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(try_from = "u32")]
pub struct MaxMotors(pub u32);

impl TryFrom<u32> for MaxMotors {
    type Error = CheckError;

    fn try_from(n: u32) -> Result<Self, CheckError> {
        let most = super::MAX_MOTORS_PER_PACK;
        if (1..=most).contains(&n) {
            Ok(MaxMotors(n))
        } else {
            Err(CheckError::MaxMotors { n, most })
        }
    }
}

/// A cap on the cases of one judgement: 1 to [`MAX_CASE_CAP`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(try_from = "u64")]
pub struct CaseCap(pub u64);

/// The most cases a data file may let one judgement run: about 10⁹, a quarter of an
/// hour of one core for one judgement at today's speed.
pub const MAX_CASE_CAP: u64 = 1 << 30;

impl TryFrom<u64> for CaseCap {
    type Error = CheckError;

    fn try_from(n: u64) -> Result<Self, CheckError> {
        if (1..=MAX_CASE_CAP).contains(&n) {
            Ok(CaseCap(n))
        } else {
            Err(CheckError::Cases {
                n,
                most: MAX_CASE_CAP,
            })
        }
    }
}

/// Allowed counts of one motor size: at least one, each ≥ 1, none twice; held ascending.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
#[serde(try_from = "Vec<u32>")]
pub struct Counts(pub Vec<u32>);

impl TryFrom<Vec<u32>> for Counts {
    type Error = CheckError;

    fn try_from(mut counts: Vec<u32>) -> Result<Self, CheckError> {
        if counts.is_empty() {
            return Err(CheckError::NoCounts);
        }
        if counts.contains(&0) {
            return Err(CheckError::ZeroCount);
        }
        counts.sort_unstable();
        if let Some(w) = counts.windows(2).find(|w| w[0] == w[1]) {
            return Err(CheckError::CountTwice(w[0]));
        }
        Ok(Counts(counts))
    }
}

fn ascending(values: &[f64]) -> bool {
    values.windows(2).all(|w| w[0] < w[1])
}

/// The validation temperatures, K: a non-empty ascending list within [150, 400].
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(try_from = "Vec<f64>")]
pub struct Temperatures(pub Vec<f64>);

impl TryFrom<Vec<f64>> for Temperatures {
    type Error = CheckError;

    fn try_from(t: Vec<f64>) -> Result<Self, CheckError> {
        if !t.is_empty() && ascending(&t) && t.iter().all(|v| (150.0..=400.0).contains(v)) {
            Ok(Temperatures(t))
        } else {
            Err(CheckError::Temperatures)
        }
    }
}

/// Impact-velocity limits, m/s: a non-empty ascending list of positive speeds.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(try_from = "Vec<f64>")]
pub struct Limits(pub Vec<f64>);

impl TryFrom<Vec<f64>> for Limits {
    type Error = CheckError;

    fn try_from(l: Vec<f64>) -> Result<Self, CheckError> {
        if !l.is_empty() && ascending(&l) && l.iter().all(|&v| v > 0.0) {
            Ok(Limits(l))
        } else {
            Err(CheckError::Limits)
        }
    }
}

/// A name that is not blank.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
#[serde(try_from = "String")]
pub struct Name(pub String);

impl TryFrom<String> for Name {
    type Error = CheckError;

    fn try_from(s: String) -> Result<Self, CheckError> {
        if s.trim().is_empty() {
            Err(CheckError::BlankName)
        } else {
            Ok(Name(s))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_newtype_keeps_good_values_and_says_what_a_bad_one_must_be() {
        assert_eq!(Positive::try_from(3.42), Ok(Positive(3.42)));
        assert_eq!(
            Positive::try_from(0.0).map_err(|e| e.to_string()),
            Err("0 must be positive".to_string())
        );
        assert_eq!(
            DelayS::try_from(11.0).map_err(|e| e.to_string()),
            Err("11 must be within [0, 10] s".to_string())
        );
        assert!(MassKg::try_from(2e6).is_err());
        assert!(Confidence::try_from(1.0).is_err());
        assert_eq!(Newtons::try_from(3.6), Ok(Newtons(3600)));
        assert!(Newtons::try_from(50.00001).is_err());
        assert_eq!(
            SlopeRange::try_from([5.0, -5.0]).map_err(|e| e.to_string()),
            Err("[5, -5] must be [low, high] within [-45, 45]".to_string())
        );
        assert_eq!(Counts::try_from(vec![4, 2, 3]), Ok(Counts(vec![2, 3, 4])));
        assert_eq!(
            Counts::try_from(vec![2, 3, 2]).map_err(|e| e.to_string()),
            Err("2 is listed twice".to_string())
        );
        assert!(Counts::try_from(vec![0, 2]).is_err());
        assert!(MaxMotors::try_from(17).is_err());
        assert!(Temperatures::try_from(vec![250.0, 233.0]).is_err());
        assert!(Limits::try_from(vec![]).is_err());
        assert!(Name::try_from("  ".to_string()).is_err());
    }
}
