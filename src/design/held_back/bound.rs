//! A bound of the design space a row's rig sits on, as the values that place it there;
//! `design.json` holds its kind and its words.

use std::fmt;

use serde::ser::SerializeStruct;
use serde::{Serialize, Serializer};

use crate::output::wording;
use crate::solver::{PackRig, ParachuteRig};

/// A kind of bound of the design space.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BoundKind {
    /// The primary is the strongest pack the primary window allows the row.
    PrimaryWindowTop,
    /// The primary is the weakest pack the window allows.
    PrimaryWindowBottom,
    /// The primary is the only pack the window allows (both edges).
    PrimaryWindowOnly,
    /// The sustainer is the strongest pack the sustainer window allows the row.
    SustainerWindowTop,
    /// The sustainer is the weakest pack the window allows.
    SustainerWindowBottom,
    /// The sustainer is the only pack the window allows (both edges).
    SustainerWindowOnly,
    /// The cluster is the largest the descent-velocity band allows.
    LargestCluster,
    /// The cluster is the smallest the band allows.
    SmallestCluster,
    /// The probe length is an end of the probe range.
    ProbeRangeEnd,
    /// The probe length is an end of the chart's few probe lengths, inside the range.
    ProbeBudget,
    /// The delay is an end of the delay range.
    DelayRangeEnd,
    /// The delay is an end of the chart's few delays, inside the range.
    DelayBudget,
    /// The row cannot be cut into two rows the floor allows.
    NarrowestRow,
}

/// The level of a pack: the primary or the sustainer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    /// The primary pack.
    Primary,
    /// The sustainer pack.
    Sustainer,
}

impl Level {
    /// Its name: "primary", "sustainer".
    pub fn name(self) -> &'static str {
        match self {
            Level::Primary => "primary",
            Level::Sustainer => "sustainer",
        }
    }
}

/// A field setting: the probe length or the delay.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Setting {
    /// The probe length, m.
    ProbeLength,
    /// The delay, s.
    Delay,
}

impl Setting {
    /// Its name: "probe length", "delay".
    pub fn name(self) -> &'static str {
        match self {
            Setting::ProbeLength => "probe length",
            Setting::Delay => "delay",
        }
    }

    /// Its unit: "m", "s".
    pub fn unit(self) -> &'static str {
        match self {
            Setting::ProbeLength => "m",
            Setting::Delay => "s",
        }
    }
}

/// A pack a level window leaves out, next to the rig's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NextPack {
    /// Its thrust, kN.
    pub thrust_kn: f64,
    /// Its thrust/mass at the row's end nearest the window's edge, G.
    pub ratio_g: f64,
    /// That end, kg: the lightest load for a stronger pack, the heaviest for a weaker.
    pub at_kg: f64,
}

/// The packs a level window leaves out beside the rig's: a stronger one (the rig's is
/// the strongest the window allows), a weaker one (the weakest), or both (the only).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LeftOut {
    /// The nearest stronger pack.
    Stronger(NextPack),
    /// The nearest weaker pack.
    Weaker(NextPack),
    /// Both.
    Both {
        /// The nearest stronger pack.
        stronger: NextPack,
        /// The nearest weaker pack.
        weaker: NextPack,
    },
}

/// The rig's pack of a level at an edge of its window, and the packs the window leaves
/// out beside it.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowBound {
    /// The level.
    pub level: Level,
    /// The window's bottom and top, thrust/mass in G.
    pub window_g: [f64; 2],
    /// Its half-width about the target ratio, G.
    pub within_g: f64,
    /// The rig's pack.
    pub pack: PackRig,
    /// The packs the window leaves out beside it.
    pub left_out: LeftOut,
}

/// The rig's cluster the largest (or smallest) the descent-velocity band allows: the
/// next larger (smaller) cluster descends too slowly (fast) at the row's heaviest
/// (lightest) load.
#[derive(Debug, Clone, PartialEq)]
pub struct BandBound {
    /// The next cluster is larger (else smaller).
    pub larger: bool,
    /// The band bounds the cluster on both sides: it is the only one it allows.
    pub only: bool,
    /// The band, m/s.
    pub band_mps: [f64; 2],
    /// The next cluster the band leaves out.
    pub next: ParachuteRig,
    /// Its descent velocity at `at_kg`, m/s.
    pub v0_mps: f64,
    /// The row's end it is judged at, kg.
    pub at_kg: f64,
}

/// A bound the row's rig sits on, with the values that place it there: its
/// [`BoundKind`] ([`Bound::kind`]) and its words (`Display`) are what `design.json`
/// holds.
#[derive(Debug, Clone, PartialEq)]
pub enum Bound {
    /// The rig's pack of a level is at an edge of its window.
    Window(WindowBound),
    /// The rig's cluster is the largest (or smallest) the descent-velocity band allows.
    Band(BandBound),
    /// The rig's field setting is an end of its range, which the chart's values reach.
    RangeEnd {
        /// The setting.
        setting: Setting,
        /// Its value.
        value: f64,
        /// The top of the range (else the bottom).
        top: bool,
    },
    /// The rig's field setting is an end of the chart's few values, inside its range.
    Budget {
        /// The setting.
        setting: Setting,
        /// Its value.
        value: f64,
        /// The chart's values, ascending.
        held: Vec<f64>,
        /// The range's ends.
        range: [f64; 2],
    },
    /// The row cannot be cut into two rows the floor allows.
    NarrowestRow {
        /// The row's width, kg.
        width_kg: f64,
        /// The narrowest row the floor allows there, kg.
        narrowest_kg: f64,
    },
}

impl Bound {
    /// Its kind.
    pub fn kind(&self) -> BoundKind {
        match self {
            Bound::Window(w) => match (w.level, &w.left_out) {
                (Level::Primary, LeftOut::Stronger(_)) => BoundKind::PrimaryWindowTop,
                (Level::Primary, LeftOut::Weaker(_)) => BoundKind::PrimaryWindowBottom,
                (Level::Primary, LeftOut::Both { .. }) => BoundKind::PrimaryWindowOnly,
                (Level::Sustainer, LeftOut::Stronger(_)) => BoundKind::SustainerWindowTop,
                (Level::Sustainer, LeftOut::Weaker(_)) => BoundKind::SustainerWindowBottom,
                (Level::Sustainer, LeftOut::Both { .. }) => BoundKind::SustainerWindowOnly,
            },
            Bound::Band(b) if b.larger => BoundKind::LargestCluster,
            Bound::Band(_) => BoundKind::SmallestCluster,
            Bound::RangeEnd { setting, .. } => match setting {
                Setting::ProbeLength => BoundKind::ProbeRangeEnd,
                Setting::Delay => BoundKind::DelayRangeEnd,
            },
            Bound::Budget { setting, .. } => match setting {
                Setting::ProbeLength => BoundKind::ProbeBudget,
                Setting::Delay => BoundKind::DelayBudget,
            },
            Bound::NarrowestRow { .. } => BoundKind::NarrowestRow,
        }
    }
}

/// A thrust/mass ratio `x`, G, in words: "1.25 G".
fn g(x: f64) -> String {
    format!("{} G", wording::quantity(x, 2))
}

/// A pack left out in words: its thrust, its thrust/mass at the row's end, and the
/// window's edge `edge_g` it is `side` ("over" or "under").
fn next_words(next: &NextPack, side: &str, edge_g: f64) -> String {
    format!(
        "{} is {} at {} kg, {side} {}",
        wording::kn(next.thrust_kn),
        g(next.ratio_g),
        wording::mass(next.at_kg),
        g(edge_g)
    )
}

impl fmt::Display for WindowBound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [lo, hi] = self.window_g;
        let (edge, next) = match &self.left_out {
            LeftOut::Both { stronger, weaker } => (
                "the only pack",
                format!(
                    "{}; {}",
                    next_words(stronger, "over", hi),
                    next_words(weaker, "under", lo)
                ),
            ),
            LeftOut::Stronger(n) => ("the strongest", next_words(n, "over", hi)),
            LeftOut::Weaker(n) => ("the weakest", next_words(n, "under", lo)),
        };
        write!(
            f,
            "{} window {} ± {} G: {} ({}) is {edge} it allows; {next}",
            self.level.name(),
            wording::quantity(0.5 * (lo + hi), 2),
            wording::quantity(self.within_g, 2),
            wording::kn(self.pack.thrust_kn),
            self.pack.words(),
        )
    }
}

impl fmt::Display for BandBound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // Bounded on both sides, the cluster is the only one the band allows: said so
        // in both bounds, each naming its neighbour, never "the largest" beside "the
        // smallest".
        let words = match (self.only, self.larger) {
            (true, true) => "its cluster is the only one it allows; the next larger,",
            (true, false) => "its cluster is the only one it allows; the next smaller,",
            (false, true) => "its cluster is the largest it allows; the next larger,",
            (false, false) => "its cluster is the smallest it allows; the next smaller,",
        };
        write!(
            f,
            "descent-velocity band {}–{} m/s: {words} {}, descends at {} m/s at {} kg",
            self.band_mps[0],
            self.band_mps[1],
            self.next.words(),
            wording::quantity(self.v0_mps, 1),
            wording::mass(self.at_kg)
        )
    }
}

impl fmt::Display for Bound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Bound::Window(w) => w.fmt(f),
            Bound::Band(b) => b.fmt(f),
            Bound::RangeEnd {
                setting,
                value,
                top,
            } => write!(
                f,
                "{} range: {} {} is its {}",
                setting.name(),
                wording::setting(*value),
                setting.unit(),
                if *top { "top" } else { "bottom" }
            ),
            Bound::Budget {
                setting,
                value,
                held,
                range,
            } => {
                let values: Vec<String> = held.iter().map(|x| wording::setting(*x)).collect();
                let unit = setting.unit();
                write!(
                    f,
                    "the chart's {}s {} {unit} (range {}–{}): {} {unit} is the {} of them",
                    setting.name(),
                    values.join(", "),
                    wording::setting(range[0]),
                    wording::setting(range[1]),
                    wording::setting(*value),
                    if held.len() == 1 {
                        "only one"
                    } else if held.last() == Some(value) {
                        "largest"
                    } else {
                        "smallest"
                    }
                )
            }
            Bound::NarrowestRow {
                width_kg,
                narrowest_kg,
            } => write!(
                f,
                "narrowest row: the row's {} kg cannot be cut into two of at least {} kg",
                wording::mass(*width_kg),
                wording::mass(narrowest_kg.ceil())
            ),
        }
    }
}

/// As `design.json` holds it: `{"kind": …, "words": …}`.
impl Serialize for Bound {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut b = s.serialize_struct("Bound", 2)?;
        b.serialize_field("kind", &self.kind())?;
        b.serialize_field("words", &self.to_string())?;
        b.end()
    }
}
