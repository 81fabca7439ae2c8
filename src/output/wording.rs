//! Numbers and rigs in words: every mass, thrust, pack, parachute cluster, percentage
//! and thousands separator that a person reads is written here, so that every output
//! says one quantity one way. It knows numbers only (no catalogue or solver type), so
//! every module can use it. The rules, with examples: see docs/outputs.md, "Numbers in
//! words".

use std::fmt;

use crate::model::units::kg_to_lb;
/// A number as a user wrote it (kept in [`crate::model::units`], the lowest module, so
/// that the model's and the Monte Carlo engine's error messages can say it too).
pub use crate::model::units::number;

/// Commas between groups of three digits of a run of ASCII digits: `1234567` → `1,234,567`.
fn group(digits: &str) -> String {
    let mut grouped = String::with_capacity(digits.len() + digits.len() / 3);
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            grouped.push(',');
        }
        grouped.push(c);
    }
    grouped
}

/// `v` with `decimals` digits and commas between thousands: `-1,234.5`. A value that
/// rounds to zero has no sign.
pub fn thousands(v: f64, decimals: usize) -> String {
    let text = format!("{:.*}", decimals, v.abs());
    let (int, frac) = text.split_at(text.find('.').unwrap_or(text.len()));
    let sign = if v < 0.0 && text.bytes().any(|b| b.is_ascii_digit() && b != b'0') {
        "-"
    } else {
        ""
    };
    format!("{sign}{}{frac}", group(int))
}

/// A quantity for people: at most `max_decimals` digits, trailing zeros dropped,
/// thousands grouped: `3.6`, `100`, `1,715.25`.
pub fn quantity(v: f64, max_decimals: usize) -> String {
    let s = thousands(v, max_decimals);
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// `s` with its first letter in capitals: "Refer to …", "Ground temperature".
pub fn capital(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map_or_else(String::new, |f| f.to_uppercase().chain(c).collect())
}

/// A signed quantity for people, as [`quantity`] but with a real minus sign (U+2212):
/// `−40`, `−5`, `1,525`. Machine-read outputs (CSV, JSON) keep the ASCII hyphen.
pub fn signed(v: f64, max_decimals: usize) -> String {
    let s = quantity(v, max_decimals);
    match s.strip_prefix('-') {
        Some(rest) => format!("\u{2212}{rest}"),
        None => s,
    }
}

/// A mass (or weight) as a number: to 0.1, a whole number without decimals, thousands
/// grouped: `2,993.7`, `6,600`.
pub fn mass(v: f64) -> String {
    quantity(v, 1)
}

/// A mass in kilograms: `2,993.7 kg`.
pub fn kg(v: f64) -> String {
    format!("{} kg", mass(v))
}

/// A weight in pounds: `6,600 lb`.
pub fn lb(v: f64) -> String {
    format!("{} lb", mass(v))
}

/// A number as a person gave it, every digit kept and thousands grouped: `1,019.99`,
/// `6,600` (a weight the user typed, echoed without rounding).
pub(crate) fn as_given(v: f64) -> String {
    // Beyond any weight a person types, a number is echoed short.
    if v.is_nan() || v.abs() >= 1e12 {
        return echo(v);
    }
    let plain = number(v.abs());
    if plain.contains('e') {
        return number(v);
    }
    let (int, frac) = plain.split_at(plain.find('.').unwrap_or(plain.len()));
    let sign = if v < 0.0 { "-" } else { "" };
    format!("{sign}{}{frac}", group(int))
}

/// Whole numbers in ascending order as a short list, runs joined: `1–12, 15, 17–18`.
pub(crate) fn number_list(numbers: &[usize]) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut i = 0;
    while i < numbers.len() {
        let mut j = i;
        while j + 1 < numbers.len() && numbers[j + 1] == numbers[j] + 1 {
            j += 1;
        }
        parts.push(if j > i {
            format!("{}–{}", numbers[i], numbers[j])
        } else {
            numbers[i].to_string()
        });
        i = j + 1;
    }
    parts.join(", ")
}

/// A field setting as every output prints it — a probe length in metres or a delay in
/// seconds — to the hundredth, the finest step a rigger sets: `3.30`, `0.15`, `0.00`.
pub fn setting(v: f64) -> String {
    format!("{v:.2}")
}

/// A number echoed in a message, in at most about 20 characters whatever it is:
/// `3.42`, `0.012832`, `1.000e308`, `NaN`, `inf`.
pub fn echo(x: f64) -> String {
    if x.is_finite() && (x == 0.0 || (1e-4..1e9).contains(&x.abs())) {
        let s = format!("{x:.6}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{x:.3e}")
    }
}

/// A thrust in kilonewtons: `3.6 kN`, `1,700 kN`.
pub(crate) fn kn(v: f64) -> String {
    format!("{} kN", quantity(v, 3))
}

/// A count with thousands grouped, for the printed chart: `20,000`.
pub fn count(n: u64) -> String {
    group(&n.to_string())
}

/// Two numbers as a range, without a unit: `2,886–3,061` (a table cell whose header
/// names the unit).
pub fn span(from: f64, to: f64) -> String {
    format!("{}–{}", mass(from), mass(to))
}

/// A mass range in kilograms and whole pounds (see the module documentation): the one
/// type every chart row, change line and design entry holds its weights in (flattened
/// into their JSON as `from_lb`, `to_lb`, `from_kg`, `to_kg`, the order the chart's id
/// hashes them in: the field order is part of every chart id).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MassRange {
    /// Lightest whole-pound weight in the range, lb.
    pub from_lb: f64,
    /// The whole-pound bound at the heavy end, lb: the first weight of the next row
    /// for a row, the heaviest weight held for the whole chart.
    pub to_lb: f64,
    /// Lightest mass, kg.
    pub from_kg: f64,
    /// Heaviest mass, kg.
    pub to_kg: f64,
}

impl MassRange {
    /// A chart row, `from_kg ≤ M < to_kg`: a whole-pound weight `w` is in it exactly
    /// when `from_lb ≤ w < to_lb` (both ends rounded up).
    pub fn row(from_kg: f64, to_kg: f64) -> MassRange {
        MassRange {
            from_kg,
            to_kg,
            from_lb: kg_to_lb(from_kg).ceil(),
            to_lb: kg_to_lb(to_kg).ceil(),
        }
    }

    /// The whole chart, `min_kg ≤ M ≤ max_kg`: pounds rounded inwards, so every
    /// whole-pound weight shown is in the chart.
    pub fn chart(min_kg: f64, max_kg: f64) -> MassRange {
        MassRange {
            from_kg: min_kg,
            to_kg: max_kg,
            from_lb: kg_to_lb(min_kg).ceil(),
            to_lb: kg_to_lb(max_kg).floor(),
        }
    }

    /// Row `from_kg`–`to_kg` of a chart, `last` when no row follows it: [`MassRange::row`],
    /// except that the last row also holds the chart's maximum, so its upper pounds
    /// are rounded down as the whole chart's are ([`MassRange::chart`]) and every
    /// whole-pound weight the chart prints is a weight it holds. The chart, its CSV,
    /// `tables`, `lookup` and `--compare` all state a row's range with this.
    pub fn of_row(from_kg: f64, to_kg: f64, last: bool) -> MassRange {
        if last {
            MassRange::chart(from_kg, to_kg)
        } else {
            MassRange::row(from_kg, to_kg)
        }
    }

    /// The kilograms: `2,886–3,061 kg`.
    pub fn kg(&self) -> String {
        format!("{} kg", span(self.from_kg, self.to_kg))
    }

    /// The pounds: `6,363–6,749 lb`.
    pub fn lb(&self) -> String {
        format!("{} lb", span(self.from_lb, self.to_lb))
    }
}

impl fmt::Display for MassRange {
    /// `2,886–3,061 kg (6,363–6,749 lb)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} ({})", self.kg(), self.lb())
    }
}

/// A rocket pack from its motors as (count, thrust of one motor in kN), in the order
/// given: `2 × 50 kN + 2 × 10 kN`.
pub fn motors(motors: impl IntoIterator<Item = (u32, f64)>) -> String {
    motors
        .into_iter()
        .map(|(n, thrust_kn)| format!("{n} × {}", kn(thrust_kn)))
        .collect::<Vec<_>>()
        .join(" + ")
}

/// A parachute cluster: `4 × 9.8 m`.
pub fn cluster(count: u32, diameter_m: f64) -> String {
    format!("{count} × {} m", quantity(diameter_m, 3))
}

/// A fraction as a percentage number with `decimals` digits, without the sign:
/// `0.0177` → `1.77`.
pub(crate) fn percent_number(fraction: f64, decimals: usize) -> String {
    format!("{:.*}", decimals, 100.0 * fraction)
}

/// An estimated fraction or an interval bound as a percentage: `1.77 %`.
pub fn percent(fraction: f64) -> String {
    format!("{} %", percent_number(fraction, 2))
}

/// An estimate with its interval: `1.77 % [1.41 %, 2.23 %]`.
pub fn percent_interval(fraction: f64, ci: [f64; 2]) -> String {
    format!(
        "{} [{}, {}]",
        percent(fraction),
        percent(ci[0]),
        percent(ci[1])
    )
}

/// An estimate with its interval for a cell whose header says %, without the signs:
/// `1.77 [1.41, 2.23]`.
pub fn percent_interval_number(fraction: f64, ci: [f64; 2]) -> String {
    format!(
        "{} [{}, {}]",
        percent_number(fraction, 2),
        percent_number(ci[0], 2),
        percent_number(ci[1], 2)
    )
}

/// A set fraction (a criterion's allowance, a confidence level) as a percentage, as
/// given: `1 %`, `0.5 %`.
pub fn percent_setting(fraction: f64) -> String {
    format!("{} %", quantity(100.0 * fraction, 3))
}

/// A confidence level as a percentage with as many decimals as show its first digit
/// short of 100 %: `95 %`, `99.985 %`.
pub(crate) fn confidence(level: f64) -> String {
    let miss = (1.0 - level) * 100.0;
    let decimals = if miss > 0.0 && miss.is_finite() {
        (-miss.log10()).ceil().max(0.0) as usize + 1
    } else {
        0
    };
    let s = format!("{:.*}", decimals, 100.0 * level);
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    format!("{s} %")
}

/// A difference of two fractions in percentage points, with two decimals, or three
/// when two would show 0.00 (a bound just over its limit): `0.47`, `0.004`, or
/// `less than 0.001`.
pub fn points(difference: f64) -> String {
    let v = 100.0 * difference;
    if v >= 0.005 {
        format!("{v:.2}")
    } else if v >= 0.0005 {
        format!("{v:.3}")
    } else {
        "less than 0.001".to_string()
    }
}

/// A percentage for a narrow cell, without the sign: two decimals below 10 %, one
/// above (`0.42`, `12.3`).
pub fn percent_brief(fraction: f64) -> String {
    let v = fraction * 100.0;
    if v < 9.995 {
        format!("{v:.2}")
    } else {
        format!("{v:.1}")
    }
}

/// A bound as a percentage beside its limit: two decimals, more where two would print
/// the limit itself (a bound of 1.004 % against 1 % reads "1.004 %", never "1.00 %").
pub fn percent_against(bound: f64, limit: f64) -> String {
    let mut decimals = 2;
    while decimals < 5
        && (100.0 * bound * 10f64.powi(decimals)).round()
            == (100.0 * limit * 10f64.powi(decimals)).round()
        && bound != limit
    {
        decimals += 1;
    }
    format!("{:.*} %", decimals as usize, 100.0 * bound)
}

/// An exceedance criterion in words: `at most 1 % of landings above 3.5 m/s`.
pub fn criterion(limit_mps: f64, max_fraction: f64) -> String {
    format!(
        "at most {} of landings above {} m/s",
        percent_setting(max_fraction),
        quantity(limit_mps, 3)
    )
}

/// `x` with `decimals` digits, thousands grouped and a real minus sign (U+2212), for a
/// person's table (a CSV keeps the plain number), or `—` when it is not a finite number
/// (a cell of a statistic that a run could not estimate): "1,364", "−2.299". A value
/// that rounds to zero has no sign: "0.000", not "−0.000".
pub(crate) fn decimal(x: f64, decimals: usize) -> String {
    if !x.is_finite() {
        return "—".to_string();
    }
    let s = thousands(x, decimals);
    match s.strip_prefix('-') {
        Some(rest) => format!("\u{2212}{rest}"),
        None => s,
    }
}

/// `x` with `decimals` digits and its sign always written, a real minus sign for a
/// negative value: "+0.0123", "−2.299" (a calibration's residual).
pub(crate) fn with_sign(x: f64, decimals: usize) -> String {
    let s = format!("{x:+.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) => format!("\u{2212}{rest}"),
        None => s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::units::lb_to_kg;

    #[test]
    fn thousands_are_grouped_and_signed() {
        assert_eq!(thousands(1_234_567.0, 0), "1,234,567");
        assert_eq!(thousands(999.0, 0), "999");
        assert_eq!(thousands(-1234.5, 1), "-1,234.5");
        assert_eq!(thousands(-0.0004, 3), "0.000");
        assert_eq!(count(20_000), "20,000");
        assert_eq!(count(100), "100");
    }

    #[test]
    fn quantities_drop_trailing_zeros() {
        assert_eq!(quantity(3.6, 3), "3.6");
        assert_eq!(quantity(100.0, 3), "100");
        assert_eq!(quantity(1715.25, 3), "1,715.25");
        assert_eq!(kn(167.2), "167.2 kN");
        assert_eq!(kn(1700.0), "1,700 kN");
    }

    #[test]
    fn a_mass_is_given_to_a_tenth_and_whole_without_decimals() {
        assert_eq!(kg(2993.709), "2,993.7 kg");
        assert_eq!(kg(2886.04), "2,886 kg");
        assert_eq!(kg(900.0), "900 kg");
        // 6600 lb converted and back is not exactly 6600: it still reads 6,600 lb.
        assert_eq!(lb(kg_to_lb(lb_to_kg(6600.0))), "6,600 lb");
    }

    #[test]
    fn row_pounds_hold_exactly_the_whole_pound_weights_of_the_row() {
        let r = MassRange::row(2886.0, 3061.0);
        assert_eq!(r.to_string(), "2,886–3,061 kg (6,363–6,749 lb)");
        // The bounds are whole pounds, and the weights from_lb … to_lb − 1 are in the
        // row in kilograms while the neighbours outside are not.
        let in_row = |w: f64| (r.from_kg..r.to_kg).contains(&lb_to_kg(w));
        assert!(in_row(r.from_lb) && in_row(r.to_lb - 1.0));
        assert!(!in_row(r.from_lb - 1.0) && !in_row(r.to_lb));
    }

    #[test]
    fn the_last_row_holds_the_chart_s_maximum_in_pounds_too() {
        // 25,000 kg is 55,115.6 lb: the last row ends at 55,115 lb, a weight it holds,
        // as the whole chart does; a row with a heavier one after it ends at the first
        // weight of that row.
        let last = MassRange::of_row(24_052.0, 25_000.0, true);
        assert_eq!(last.lb(), "53,026–55,115 lb");
        assert!(lb_to_kg(last.to_lb) <= 25_000.0);
        assert_eq!(
            MassRange::of_row(24_052.0, 25_000.0, false).lb(),
            "53,026–55,116 lb"
        );
        assert_eq!(
            MassRange::of_row(2886.0, 3061.0, false),
            MassRange::row(2886.0, 3061.0)
        );
    }

    #[test]
    fn number_lists_join_runs() {
        assert_eq!(number_list(&[1, 2, 3, 5, 7, 8]), "1–3, 5, 7–8");
        assert_eq!(number_list(&[4]), "4");
        assert_eq!(number_list(&[]), "");
    }

    #[test]
    fn a_number_as_given_keeps_every_digit() {
        assert_eq!(as_given(1019.99), "1,019.99");
        assert_eq!(as_given(6600.0), "6,600");
        assert_eq!(as_given(2994.5), "2,994.5");
        assert_eq!(as_given(0.25), "0.25");
    }

    #[test]
    fn chart_pounds_are_rounded_inwards() {
        let c = MassRange::chart(900.0, 25_000.0);
        assert_eq!(c.to_string(), "900–25,000 kg (1,985–55,115 lb)");
        let in_chart = |w: f64| (c.from_kg..=c.to_kg).contains(&lb_to_kg(w));
        assert!(in_chart(c.from_lb) && in_chart(c.to_lb));
        assert!(!in_chart(c.from_lb - 1.0) && !in_chart(c.to_lb + 1.0));
    }

    #[test]
    fn packs_and_clusters() {
        assert_eq!(motors([(2, 50.0), (2, 10.0)]), "2 × 50 kN + 2 × 10 kN");
        assert_eq!(motors([(6, 3.6)]), "6 × 3.6 kN");
        assert_eq!(cluster(4, 9.8), "4 × 9.8 m");
    }

    #[test]
    fn percentages() {
        assert_eq!(percent(0.0177), "1.77 %");
        assert_eq!(percent_number(0.1424, 2), "14.24");
        let ci = [0.0141, 0.0223];
        assert_eq!(percent_interval(0.0177, ci), "1.77 % [1.41 %, 2.23 %]");
        assert_eq!(percent_interval_number(0.0177, ci), "1.77 [1.41, 2.23]");
        assert_eq!(percent_setting(0.01), "1 %");
        // 100 × 0.07 is 7.000000000000001 in binary: a setting still reads as given.
        assert_eq!(percent_setting(0.07), "7 %");
        assert_eq!(percent_brief(0.0042), "0.42");
        assert_eq!(percent_brief(0.1234), "12.3");
        assert_eq!(
            criterion(3.5, 0.01),
            "at most 1 % of landings above 3.5 m/s"
        );
    }

    #[test]
    fn confidence_levels_show_their_first_digit_short_of_all() {
        assert_eq!(confidence(0.95), "95 %");
        assert_eq!(confidence(0.975), "97.5 %");
        assert_eq!(confidence(0.99), "99 %");
        // α = 2.5 % spread over 340 judgements: 1 − 2α/340 = 99.9853 %.
        assert_eq!(confidence(1.0 - 0.05 / 340.0), "99.985 %");
        assert_eq!(confidence(1.0), "100 %");
    }

    #[test]
    fn points_never_read_zero_for_a_difference_above_zero() {
        assert_eq!(points(0.0047), "0.47");
        assert_eq!(points(0.000_04), "0.004");
        assert_eq!(points(0.000_001), "less than 0.001");
    }

    #[test]
    fn a_statistic_that_is_not_a_number_is_a_dash() {
        assert_eq!(decimal(f64::NAN, 3), "—");
        assert_eq!(decimal(2.5, 2), "2.50");
        assert_eq!(decimal(-0.2316, 3), "\u{2212}0.232");
        assert_eq!(decimal(-0.0001, 3), "0.000");
        assert_eq!(decimal(1364.0, 0), "1,364");
        assert_eq!(decimal(-2974.5, 1), "\u{2212}2,974.5");
        assert_eq!(with_sign(-2.2991, 3), "\u{2212}2.299");
        assert_eq!(with_sign(0.01234, 4), "+0.0123");
    }
}
