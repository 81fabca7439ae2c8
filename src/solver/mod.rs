//! The rigging-chart solver: parachute classes, thrust classes, rigging rows, each
//! table a nearest-target partition of the mass range with whole-kilogram boundaries.
//! See docs/model.md §4 ("How the tables are partitioned") for the closed-form
//! boundaries, the skipped levels, the rounding and the band check.
//!
//! This file holds the tables and their solving; `packs.rs` the motor combinations,
//! `text.rs` the text and CSV tables.

use serde::{Deserialize, Serialize};

use crate::data::{n_to_kn, Catalogue, DescentVelocity, Pack, Place, MAX_LEVELS};
use crate::model::atmosphere::{altitude_factor, descent_velocity, nominal_area};
use crate::model::units::{G, P0_STANDARD_KPA, T_STANDARD_K};
use crate::output::wording::{self, MassRange};

pub mod text;

pub use text::{tables_text, write_tables_csv};

pub mod packs;

use packs::{LevelOption, MotorUse};

/// The narrowest chart the solver makes, kg: its rows are whole kilograms.
pub(crate) const MIN_CHART_KG: f64 = 1.0;

/// Why the solver could not build the tables.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// The requested minimum mass is outside the catalogue's mass range.
    #[error("minimum mass {} kg is outside the catalogue's range: it must be at least {} and at most {}, a whole kilogram below the maximum {}", wording::as_given(*min_mass_kg), wording::kg(*catalogue_min_kg), wording::kg(*max_mass_kg - MIN_CHART_KG), wording::kg(*max_mass_kg))]
    MinMass {
        /// The requested minimum mass, kg.
        min_mass_kg: f64,
        /// The catalogue's minimum mass, kg.
        catalogue_min_kg: f64,
        /// The catalogue's maximum mass, kg.
        max_mass_kg: f64,
    },
    /// No cluster of the parachute catalogue is usable.
    #[error("the parachute catalogue offers no cluster")]
    NoParachute,
    /// A pack's levels are unusable: none can be made by its motors under the pack
    /// rules, or there are too many. Named where the data state the levels.
    #[error("{at}: {message}")]
    Levels {
        /// Where the levels are stated (`system.json`, line, `primary.levels`).
        at: Place,
        /// What is wrong.
        message: String,
    },
    /// The data forbid what the tables would hold: a parachute class out of the band,
    /// or an explicit level no combination makes (unless `system.json` allows it).
    #[error("{at}: {message}")]
    Refused {
        /// Where the data state the rule (`system.json`, line, field).
        at: Place,
        /// What is wrong and what would be accepted.
        message: String,
    },
    /// A table does not cover the mass range exactly once (a bug if it ever shows).
    #[error("{table} classes do not cover the mass range without gaps or overlaps: {detail}")]
    Coverage {
        /// Which table.
        table: &'static str,
        /// Where it fails.
        detail: String,
    },
}

/// The parachute part of a rig.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParachuteRig {
    /// Number of canopies N.
    pub count: u32,
    /// Nominal diameter of each canopy, m.
    pub diameter_m: f64,
    /// Canopy name from the catalogue.
    pub canopy: String,
    /// Drag coefficient CD.
    pub drag_coefficient: f64,
    /// Cluster factor F for this count.
    pub cluster_factor: f64,
    /// Nominal drag area N·F·CD·S, m².
    pub drag_area_m2: f64,
}

impl ParachuteRig {
    /// The cluster in words: `4 × 9.8 m`.
    pub fn words(&self) -> String {
        wording::cluster(self.count, self.diameter_m)
    }
}

/// Motors of one size in a pack.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MotorCount {
    /// Motor name from the catalogue.
    pub name: String,
    /// Thrust of one motor at 288 K, kN.
    pub thrust_kn: f64,
    /// How many of them.
    pub count: u32,
}

/// One rocket pack of a rig.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PackRig {
    /// Total thrust at 288 K, kN.
    pub thrust_kn: f64,
    /// The motors, largest first.
    pub motors: Vec<MotorCount>,
    /// Total number of motors.
    pub motor_count: u32,
    /// Burn time at 288 K, s: thrust-weighted mean of the motors'.
    pub burn_time_s: f64,
    /// 1-σ relative thrust tolerance: thrust-weighted mean of the motors'.
    pub thrust_sigma_frac: f64,
}

impl PackRig {
    /// The motors in words, largest first: `2 × 50 kN + 2 × 10 kN`.
    pub fn words(&self) -> String {
        wording::motors(self.motors.iter().map(|m| (m.count, m.thrust_kn)))
    }
}

/// One class of Table 4.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParachuteClass {
    /// Lightest load, kg (inclusive).
    pub from_kg: f64,
    /// Heaviest load, kg (exclusive, except for the last class).
    pub to_kg: f64,
    /// The cluster.
    #[serde(flatten)]
    pub rig: ParachuteRig,
    /// Standard-atmosphere descent velocity at `from_kg`, m/s.
    pub v0_from_mps: f64,
    /// Standard-atmosphere descent velocity at `to_kg`, m/s.
    pub v0_to_mps: f64,
    /// Whether both V0 lie in the band at the band resolution.
    pub in_band: bool,
}

/// One class of Table 8 or 9.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ThrustClass {
    /// Lightest load, kg (inclusive).
    pub from_kg: f64,
    /// Heaviest load, kg (exclusive, except for the last class).
    pub to_kg: f64,
    /// The pack.
    #[serde(flatten)]
    pub pack: PackRig,
    /// Thrust/mass ratio at `from_kg`, G.
    pub tmr_from_g: f64,
    /// Thrust/mass ratio at `to_kg`, G.
    pub tmr_to_g: f64,
}

/// Levels of the schedule or list that no combination realises, per pack, kN.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SkippedLevels {
    /// Primary levels skipped, kN.
    pub primary_kn: Vec<f64>,
    /// Sustainer levels skipped, kN.
    pub sustainer_kn: Vec<f64>,
}

/// Extreme thrust/mass ratios over a table and the aggregate σ (docs/model.md §2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RatioSummary {
    /// Smallest thrust/mass ratio over all classes, G.
    pub min_g: f64,
    /// Largest thrust/mass ratio over all classes, G.
    pub max_g: f64,
    /// σ = (max − min)/7: the extremes taken as ±3.5 σ.
    pub sigma_g: f64,
}

/// How far from its target a pack's classes may rig before the data is warned about:
/// a thrust/mass ratio outside target ÷ 1.5 to target × 1.5 (the report's system rigs
/// its primaries 6.0–8.0 G for 7 G and its sustainers 0.56–0.84 G for 0.7 G).
pub const FAR_FROM_TARGET: f64 = 1.5;

/// A pack whose classes rig thrust/mass ratios far from its target: its levels (or
/// its motors) are too coarse or too few for the loads, so its rows will likely fail
/// for that reason alone.
#[derive(Debug, Clone, PartialEq)]
pub struct FarFromTarget {
    /// The pack's levels in system.json.
    pub levels: Place,
    /// The pack's target ratio, G.
    pub target_g: f64,
    /// The classes' smallest and largest ratios, G.
    pub ratios: RatioSummary,
}

impl std::fmt::Display for FarFromTarget {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}: the classes rig {} G to {} G against the {} G target (more than {FAR_FROM_TARGET} times off): the levels or motors are too coarse or too few for these loads, and rows rigged so far off will likely not pass",
            self.levels,
            wording::quantity(self.ratios.min_g, 3),
            wording::quantity(self.ratios.max_g, 3),
            wording::quantity(self.target_g, 3),
        )
    }
}

impl Tables {
    /// The packs whose classes rig far from their target ratio ([`FAR_FROM_TARGET`]),
    /// primary first; `cat` the catalogue the tables were solved from.
    pub fn far_from_target(&self, cat: &Catalogue) -> Vec<FarFromTarget> {
        [
            (cat.primary(), self.thrust_ratio_summary.primary),
            (cat.sustainer(), self.thrust_ratio_summary.sustainer),
        ]
        .into_iter()
        .filter(|(pack, r)| {
            let k = pack.target_ratio_g;
            r.min_g < k / FAR_FROM_TARGET || r.max_g > k * FAR_FROM_TARGET
        })
        .map(|(pack, r)| FarFromTarget {
            levels: pack.levels_place.clone(),
            target_g: pack.target_ratio_g,
            ratios: r,
        })
        .collect()
    }
}

/// [`RatioSummary`] of both packs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ThrustRatioSummary {
    /// Primary pack.
    pub primary: RatioSummary,
    /// Sustainer pack.
    pub sustainer: RatioSummary,
}

/// One row of the rigging chart: one complete rig for loads `from_kg ≤ M < to_kg`
/// (the last row also holds `M = to_kg`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RiggingRow {
    /// Lightest load, kg (inclusive).
    pub from_kg: f64,
    /// Heaviest load, kg (exclusive, except for the last row).
    pub to_kg: f64,
    /// The parachute cluster.
    pub parachutes: ParachuteRig,
    /// The primary pack.
    pub primary: PackRig,
    /// The sustainer pack.
    pub sustainer: PackRig,
    /// Ground-sensing probe length, m.
    pub probe_length_m: f64,
    /// Delay from primary burnout to sustainer ignition, s.
    pub delay_s: f64,
}

impl RiggingRow {
    /// The row's range in kilograms and whole pounds as a row with a heavier one after
    /// it ([`MassRange::row`]); the chart's last row is [`Tables::row_range`].
    pub(crate) fn mass_range(&self) -> MassRange {
        MassRange::row(self.from_kg, self.to_kg)
    }
}

/// The solver's output: the three tables, the summary and the rigging chart.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Tables {
    /// Lightest load of the chart (the system minimum mass Msm), kg.
    pub min_mass_kg: f64,
    /// Heaviest load of the chart, kg.
    pub max_mass_kg: f64,
    /// Target descent velocity, m/s.
    pub target_v0_mps: f64,
    /// Lowest and highest acceptable V0 of a parachute class, m/s.
    pub v0_band_mps: [f64; 2],
    /// Resolution of the band check, m/s.
    pub v0_band_resolution_mps: f64,
    /// Target thrust/mass ratio of the primary pack, G.
    pub primary_target_ratio_g: f64,
    /// Target thrust/mass ratio of the sustainer pack, G.
    pub sustainer_target_ratio_g: f64,
    /// Table 4.
    pub parachute_classes: Vec<ParachuteClass>,
    /// Table 8.
    pub primary_classes: Vec<ThrustClass>,
    /// Table 9.
    pub sustainer_classes: Vec<ThrustClass>,
    /// Levels nothing realises that would otherwise have had a class.
    pub skipped_levels: SkippedLevels,
    /// Thrust/mass extremes and σ over the classes from `min_mass_kg` up.
    pub thrust_ratio_summary: ThrustRatioSummary,
    /// The rigging chart: the union of all class boundaries. Serialised with each
    /// row's chart number first (`"row": 1`, …; [`row_number`]).
    #[serde(serialize_with = "numbered_rows")]
    pub rigging_rows: Vec<RiggingRow>,
}

/// The chart's number of the rigging row at `index` (0-based, lightest first): 1, 2, …
///
/// The one source of row numbers: the PDF's Row column and its reasons, `tables`,
/// `rigging-chart.csv`, `validation.json`, `changes.csv`, `lookup` and the chart's
/// figures all number rows with it, and `--row N` names the row numbered `N` here.
pub fn row_number(index: usize) -> usize {
    index + 1
}

/// A value with the chart number of its row in front: serialised as `"row": N`
/// followed by the value's own fields.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Numbered<'a, T: Serialize> {
    /// The row's chart number ([`row_number`]).
    pub row: usize,
    /// The row.
    #[serde(flatten)]
    pub value: &'a T,
}

impl<'a, T: Serialize> Numbered<'a, T> {
    /// Every item of `rows` with its chart number.
    pub fn all(rows: &'a [T]) -> Vec<Numbered<'a, T>> {
        rows.iter()
            .enumerate()
            .map(|(i, value)| Numbered {
                row: row_number(i),
                value,
            })
            .collect()
    }
}

fn numbered_rows<S: serde::Serializer>(rows: &[RiggingRow], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(Numbered::all(rows))
}

impl Tables {
    /// The range of rigging row `index` as the chart prints it
    /// ([`MassRange::of_row`]: the last row holds the chart's maximum).
    pub fn row_range(&self, index: usize) -> Option<MassRange> {
        let r = self.rigging_rows.get(index)?;
        Some(MassRange::of_row(
            r.from_kg,
            r.to_kg,
            index + 1 == self.rigging_rows.len(),
        ))
    }

    /// Parachute classes whose V0 leaves the band.
    pub fn out_of_band(&self) -> impl Iterator<Item = &ParachuteClass> {
        self.parachute_classes.iter().filter(|c| !c.in_band)
    }
}

/// Solves the catalogue for a chart starting at `min_mass_kg` (the system minimum
/// mass Msm) and ending at the catalogue's maximum mass.
///
/// # Errors
/// [`SolveError::MinMass`] if `min_mass_kg` is below the catalogue's minimum or not
/// below its maximum; the other variants only for catalogues the loader would refuse.
///
/// # Examples
/// ```
/// let cat = retrorig::data::Catalogue::embedded().unwrap();
/// let tables = retrorig::solver::solve(&cat, 900.0).unwrap();
/// assert_eq!(tables.primary_classes[0].pack.thrust_kn, 60.0);
/// ```
pub fn solve(cat: &Catalogue, min_mass_kg: f64) -> Result<Tables, SolveError> {
    let sys = cat.system();
    let max = sys.max_mass_kg;
    // A chart narrower than a kilogram has no whole-kilogram (or whole-pound) row.
    if !(min_mass_kg.is_finite()
        && min_mass_kg >= sys.min_mass_kg
        && min_mass_kg <= max - MIN_CHART_KG)
    {
        return Err(SolveError::MinMass {
            min_mass_kg,
            catalogue_min_kg: sys.min_mass_kg,
            max_mass_kg: max,
        });
    }
    let parachute_classes = parachute_classes(cat, min_mass_kg, max)?;
    let dv = &sys.descent_velocity;
    if let Some(c) = parachute_classes.iter().find(|c| !c.in_band) {
        if !dv.allow_out_of_band {
            return Err(SolveError::Refused {
                at: dv.band_place.clone(),
                message: format!(
                    "the parachute class {} ({}) descends at {:.2}–{:.2} m/s, outside [{}, {}] m/s; change the canopies or the band, or set descent_velocity.allow_out_of_band to true to chart it flagged",
                    MassRange::row(c.from_kg, c.to_kg).kg(),
                    c.rig.words(),
                    c.v0_from_mps,
                    c.v0_to_mps,
                    dv.band_mps[0],
                    dv.band_mps[1]
                ),
            });
        }
    }
    let (primary_classes, primary_skipped) = thrust_classes(cat.primary(), min_mass_kg, max)?;
    let (sustainer_classes, sustainer_skipped) = thrust_classes(cat.sustainer(), min_mass_kg, max)?;
    for (name, pack, skipped) in [
        ("primary", cat.primary(), &primary_skipped),
        ("sustainer", cat.sustainer(), &sustainer_skipped),
    ] {
        let explicit = matches!(pack.levels, crate::data::Levels::Explicit(_));
        if explicit && !pack.allow_dropped_rows && !skipped.is_empty() {
            let list: Vec<String> = skipped.iter().map(|&kn| wording::quantity(kn, 3)).collect();
            return Err(SolveError::Refused {
                at: pack.levels_place.clone(),
                message: format!(
                    "no motor combination makes {} kN, so the chart would lose its row; list only levels the motors make, or set {name}.allow_dropped_rows to true",
                    list.join(", ")
                ),
            });
        }
    }
    check_coverage(
        "parachute",
        parachute_classes.iter().map(|c| (c.from_kg, c.to_kg)),
        min_mass_kg,
        max,
    )?;
    check_coverage(
        "primary",
        primary_classes.iter().map(|c| (c.from_kg, c.to_kg)),
        min_mass_kg,
        max,
    )?;
    check_coverage(
        "sustainer",
        sustainer_classes.iter().map(|c| (c.from_kg, c.to_kg)),
        min_mass_kg,
        max,
    )?;
    let rigging_rows = rigging_rows(
        &parachute_classes,
        &primary_classes,
        &sustainer_classes,
        sys.probe_length_m,
        sys.delay_s,
    )?;
    Ok(Tables {
        min_mass_kg,
        max_mass_kg: max,
        target_v0_mps: sys.descent_velocity.target_mps,
        v0_band_mps: sys.descent_velocity.band_mps,
        v0_band_resolution_mps: sys.descent_velocity.band_resolution_mps,
        primary_target_ratio_g: cat.primary().target_ratio_g,
        sustainer_target_ratio_g: cat.sustainer().target_ratio_g,
        thrust_ratio_summary: ThrustRatioSummary {
            primary: ratio_summary(&primary_classes),
            sustainer: ratio_summary(&sustainer_classes),
        },
        parachute_classes,
        primary_classes,
        sustainer_classes,
        skipped_levels: SkippedLevels {
            primary_kn: primary_skipped,
            sustainer_kn: sustainer_skipped,
        },
        rigging_rows,
    })
}

/// Standard-atmosphere descent velocity, m/s, of `mass_kg` under `drag_area_m2`.
pub fn standard_v0(mass_kg: f64, drag_area_m2: f64) -> f64 {
    descent_velocity(
        mass_kg,
        T_STANDARD_K,
        P0_STANDARD_KPA,
        drag_area_m2,
        altitude_factor(0.0),
    )
}

/// Interior boundaries are whole kilograms (see the module documentation).
fn round_kg(kg: f64) -> f64 {
    kg.round()
}

/// Spans of candidates 0..=n separated by the ascending `boundaries` (n of them):
/// candidate i holds `[b[i-1], b[i])`, clipped to `[min, max]`; `None` if empty.
fn spans(boundaries: &[f64], min: f64, max: f64) -> Vec<Option<(f64, f64)>> {
    (0..=boundaries.len())
        .map(|i| {
            let from = if i == 0 {
                min
            } else {
                round_kg(boundaries[i - 1]).max(min)
            };
            let to = boundaries.get(i).map_or(max, |&b| round_kg(b).min(max));
            (from < to).then_some((from, to))
        })
        .collect()
}

/// Every cluster the parachute catalogue allows, ascending by drag area (of clusters
/// with the same area, the one with fewer canopies).
pub fn parachute_clusters(cat: &Catalogue) -> Vec<ParachuteRig> {
    let mut clusters: Vec<ParachuteRig> = cat
        .parachutes()
        .iter()
        .flat_map(|canopy| {
            canopy
                .cluster_factors
                .iter()
                .map(move |(&count, &factor)| ParachuteRig {
                    count,
                    diameter_m: canopy.diameter_m,
                    canopy: canopy.name.clone(),
                    drag_coefficient: canopy.drag_coefficient,
                    cluster_factor: factor,
                    drag_area_m2: f64::from(count)
                        * factor
                        * canopy.drag_coefficient
                        * nominal_area(canopy.diameter_m),
                })
        })
        .collect();
    // Ascending drag area; of clusters with the same area keep the one with fewer canopies.
    clusters.sort_by(|a, b| {
        a.drag_area_m2
            .total_cmp(&b.drag_area_m2)
            .then(a.count.cmp(&b.count))
            .then(a.diameter_m.total_cmp(&b.diameter_m))
    });
    clusters.dedup_by(|later, kept| {
        (later.drag_area_m2 - kept.drag_area_m2).abs() <= 1e-9 * kept.drag_area_m2
    });
    clusters
}

fn parachute_classes(
    cat: &Catalogue,
    min: f64,
    max: f64,
) -> Result<Vec<ParachuteClass>, SolveError> {
    let clusters = parachute_clusters(cat);
    if clusters.is_empty() {
        return Err(SolveError::NoParachute);
    }
    let dv = &cat.system().descent_velocity;
    let target = dv.target_mps;
    let w: Vec<f64> = clusters
        .iter()
        .map(|c| standard_v0(1.0, c.drag_area_m2))
        .collect();
    let boundaries: Vec<f64> = w
        .windows(2)
        .map(|p| (2.0 * target / (p[0] + p[1])).powi(2))
        .collect();
    let in_band = |v: f64| v0_in_band(dv, v);
    Ok(spans(&boundaries, min, max)
        .into_iter()
        .zip(clusters)
        .filter_map(|(span, rig)| span.map(|s| (s, rig)))
        .map(|((from, to), rig)| {
            let v0_from_mps = standard_v0(from, rig.drag_area_m2);
            let v0_to_mps = standard_v0(to, rig.drag_area_m2);
            ParachuteClass {
                from_kg: from,
                to_kg: to,
                in_band: in_band(v0_from_mps) && in_band(v0_to_mps),
                v0_from_mps,
                v0_to_mps,
                rig,
            }
        })
        .collect())
}

/// Whether a descent velocity `v0_mps`, rounded to the band resolution, lies in the band.
pub fn v0_in_band(dv: &DescentVelocity, v0_mps: f64) -> bool {
    let r = dv.band_resolution_mps;
    let judged = if r > 0.0 {
        (v0_mps / r).round() * r
    } else {
        v0_mps
    };
    // A tolerance of 1e-9 m/s absorbs the float error of `round × resolution`.
    judged >= dv.band_mps[0] - 1e-9 && judged <= dv.band_mps[1] + 1e-9
}

/// Builds the [`PackRig`] of a combination.
pub fn pack_rig(pack: &Pack, combination: &[MotorUse]) -> PackRig {
    let mut thrust_n = 0_i64;
    let (mut burn, mut sigma) = (0.0, 0.0);
    let mut motors = Vec::with_capacity(combination.len());
    for used in combination {
        let Some(motor) = pack.motors.get(used.motor) else {
            continue;
        };
        let part = motor.thrust_n * i64::from(used.count);
        thrust_n += part;
        burn += part as f64 * motor.burn_time_s;
        sigma += part as f64 * motor.thrust_sigma_frac;
        motors.push(MotorCount {
            name: motor.name.clone(),
            thrust_kn: motor.thrust_kn(),
            count: used.count,
        });
    }
    let weight = (thrust_n as f64).max(f64::MIN_POSITIVE);
    PackRig {
        thrust_kn: n_to_kn(thrust_n),
        motor_count: motors.iter().map(|m| m.count).sum(),
        motors,
        burn_time_s: burn / weight,
        thrust_sigma_frac: sigma / weight,
    }
}

/// Mass at which levels `a_n < b_n` are equally near the target ratio, kg.
fn thrust_boundary(a_n: i64, b_n: i64, target_ratio_g: f64) -> f64 {
    (a_n + b_n) as f64 / (2.0 * target_ratio_g * G)
}

fn boundaries_of(levels: &[i64], target_ratio_g: f64) -> Vec<f64> {
    levels
        .windows(2)
        .map(|p| thrust_boundary(p[0], p[1], target_ratio_g))
        .collect()
}

/// The classes of one pack and the levels skipped, kN.
fn thrust_classes(
    pack: &Pack,
    min: f64,
    max: f64,
) -> Result<(Vec<ThrustClass>, Vec<f64>), SolveError> {
    let refuse = |message: String| SolveError::Levels {
        at: pack.levels_place.clone(),
        message,
    };
    let options = pack.level_options(max);
    if options.len() >= MAX_LEVELS {
        // Levels run on past what the heaviest load needs (twice its target thrust)
        // only to reach a motor whose smallest pack lies beyond: that motor is the
        // cause, named on its row of the motor file.
        let enough_n = 2.0 * pack.target_ratio_g * G * max;
        let least = pack.rules.allowed_counts.first().copied().unwrap_or(1);
        if let Some(m) = pack
            .motors
            .iter()
            .find(|m| m.thrust_n as f64 * f64::from(least) > enough_n)
        {
            return Err(SolveError::Refused {
                at: Place {
                    file: pack.motors_file.to_string(),
                    line: m.line,
                    field: "thrust_kn".to_string(),
                },
                message: format!(
                    "{} kN is more than any row needs: its smallest pack ({least} of it) exceeds {} kN, twice the target thrust of the heaviest load ({} at {} G), and the levels up to it are more than {MAX_LEVELS}",
                    wording::quantity(m.thrust_kn(), 3),
                    wording::quantity((enough_n / 1e3).floor(), 0),
                    wording::kg(max),
                    pack.target_ratio_g
                ),
            });
        }
        return Err(refuse(format!(
            "more than {MAX_LEVELS} levels: the step is too fine"
        )));
    }
    let realised: Vec<(&LevelOption, &Vec<MotorUse>)> = options
        .iter()
        .filter_map(|o| o.combination.as_ref().map(|c| (o, c)))
        .collect();
    if realised.is_empty() {
        return Err(refuse(
            "no level can be made by any combination of the motors under the pack rules".into(),
        ));
    }
    let k = pack.target_ratio_g;
    let levels: Vec<i64> = realised.iter().map(|(o, _)| o.thrust_n).collect();
    let classes = spans(&boundaries_of(&levels, k), min, max)
        .into_iter()
        .zip(&realised)
        .filter_map(|(span, (opt, combo))| span.map(|(from, to)| (from, to, opt.thrust_n, *combo)))
        .map(|(from, to, thrust_n, combo)| ThrustClass {
            from_kg: from,
            to_kg: to,
            tmr_from_g: thrust_n as f64 / (from * G),
            tmr_to_g: thrust_n as f64 / (to * G),
            pack: pack_rig(pack, combo),
        })
        .collect();
    let all: Vec<i64> = options.iter().map(|o| o.thrust_n).collect();
    let skipped = spans(&boundaries_of(&all, k), min, max)
        .into_iter()
        .zip(&options)
        .filter(|(span, opt)| span.is_some() && opt.combination.is_none())
        .map(|(_, opt)| n_to_kn(opt.thrust_n))
        .collect();
    Ok((classes, skipped))
}

fn check_coverage(
    table: &'static str,
    spans: impl Iterator<Item = (f64, f64)>,
    min: f64,
    max: f64,
) -> Result<(), SolveError> {
    let mut reached = min;
    for (from, to) in spans {
        if from != reached || to <= from {
            let detail = if from > reached {
                format!("gap from {reached} to {from} kg")
            } else {
                format!("class {from}–{to} kg overlaps or is empty (expected it to start at {reached} kg)")
            };
            return Err(SolveError::Coverage { table, detail });
        }
        reached = to;
    }
    if reached != max {
        return Err(SolveError::Coverage {
            table,
            detail: format!("ends at {reached} kg, not {max} kg"),
        });
    }
    Ok(())
}

fn ratio_summary(classes: &[ThrustClass]) -> RatioSummary {
    let max_g = classes
        .iter()
        .map(|c| c.tmr_from_g)
        .fold(f64::NEG_INFINITY, f64::max);
    let min_g = classes
        .iter()
        .map(|c| c.tmr_to_g)
        .fold(f64::INFINITY, f64::min);
    RatioSummary {
        min_g,
        max_g,
        sigma_g: (max_g - min_g) / 7.0,
    }
}

/// The class of `table` holding `mass` (`from ≤ mass < to`).
fn holding<T>(table: &[T], span: impl Fn(&T) -> (f64, f64), mass: f64) -> Option<&T> {
    table.iter().find(|c| {
        let (from, to) = span(c);
        from <= mass && mass < to
    })
}

fn rigging_rows(
    parachutes: &[ParachuteClass],
    primary: &[ThrustClass],
    sustainer: &[ThrustClass],
    probe_length_m: f64,
    delay_s: f64,
) -> Result<Vec<RiggingRow>, SolveError> {
    let mut cuts: Vec<f64> = parachutes
        .iter()
        .map(|c| (c.from_kg, c.to_kg))
        .chain(
            primary
                .iter()
                .chain(sustainer)
                .map(|c| (c.from_kg, c.to_kg)),
        )
        .flat_map(|(a, b)| [a, b])
        .collect();
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    let thrust_span = |c: &ThrustClass| (c.from_kg, c.to_kg);
    cuts.windows(2)
        .map(|w| {
            let (from, to) = (w[0], w[1]);
            let missing = |table| SolveError::Coverage {
                table,
                detail: format!("no class holds {from} kg"),
            };
            let chute = holding(parachutes, |c| (c.from_kg, c.to_kg), from)
                .ok_or_else(|| missing("parachute"))?;
            let p = holding(primary, thrust_span, from).ok_or_else(|| missing("primary"))?;
            let s = holding(sustainer, thrust_span, from).ok_or_else(|| missing("sustainer"))?;
            Ok(RiggingRow {
                from_kg: from,
                to_kg: to,
                parachutes: chute.rig.clone(),
                primary: p.pack.clone(),
                sustainer: s.pack.clone(),
                probe_length_m,
                delay_s,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The embedded catalogue's tables from 900 kg (the text tests use them too).
    pub(super) fn tables() -> Tables {
        let cat = Catalogue::embedded().expect("embedded catalogue");
        solve(&cat, 900.0).expect("embedded catalogue solves")
    }

    #[test]
    fn spans_clip_and_drop_empty() {
        let s = spans(&[500.2, 1000.4, 1000.6, 3000.0], 900.0, 2000.0);
        assert_eq!(
            s,
            vec![
                None,
                Some((900.0, 1000.0)),
                Some((1000.0, 1001.0)),
                Some((1001.0, 2000.0)),
                None
            ]
        );
    }

    #[test]
    fn boundary_is_equal_ratio_distance() {
        // At the boundary both levels are equally far from the target ratio.
        let m = thrust_boundary(60_000, 80_000, 7.0);
        let (r1, r2) = (60_000.0 / (m * G), 80_000.0 / (m * G));
        assert!((7.0 - r1 - (r2 - 7.0)).abs() < 1e-12);
    }

    #[test]
    fn parachute_boundary_is_equal_v0_distance() {
        let t = tables();
        for pair in t.parachute_classes.windows(2) {
            let m = pair[0].to_kg;
            let (lighter, heavier) = (
                standard_v0(m, pair[0].rig.drag_area_m2),
                standard_v0(m, pair[1].rig.drag_area_m2),
            );
            // Within the rounding of the boundary to whole kg: dV0/dM = V0/(2M).
            let slack = lighter / (2.0 * m) + heavier / (2.0 * m);
            assert!(
                ((lighter - 16.0) - (16.0 - heavier)).abs() <= slack,
                "at {m}: {lighter} {heavier}"
            );
        }
    }

    #[test]
    fn first_parachute_class_is_in_band_only_at_printed_precision() {
        let t = tables();
        let first = &t.parachute_classes[0];
        assert!(
            first.v0_from_mps < 15.0 && first.v0_from_mps >= 14.95,
            "{}",
            first.v0_from_mps
        );
        assert!(first.in_band);
    }

    #[test]
    fn pack_means_are_thrust_weighted() {
        let cat = Catalogue::embedded().expect("embedded");
        let pack = cat.primary();
        let rig = pack_rig(
            pack,
            &[
                MotorUse { motor: 0, count: 2 },
                MotorUse { motor: 1, count: 2 },
            ],
        );
        assert_eq!(rig.thrust_kn, 120.0);
        assert!((rig.burn_time_s - 0.26).abs() < 1e-12);
        assert_eq!(rig.motor_count, 4);
    }

    #[test]
    fn min_mass_outside_range_is_refused() {
        let cat = Catalogue::embedded().expect("embedded");
        assert!(matches!(
            solve(&cat, 899.0),
            Err(SolveError::MinMass { .. })
        ));
        assert!(matches!(
            solve(&cat, 25_000.0),
            Err(SolveError::MinMass { .. })
        ));
        assert!(matches!(
            solve(&cat, f64::NAN),
            Err(SolveError::MinMass { .. })
        ));
    }
}
