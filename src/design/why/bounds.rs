//! The bounds of the design space a row's rig sits on: a level window's edge (with the
//! next pack the motors make), a range's end or the end of the chart's few field
//! values, the descent-velocity band's edge, a row too narrow to cut. Facts about the
//! rig and the space, not a promise that the next value passes.

use crate::data::design_space::DesignSpace;
use crate::data::System;
use crate::design::floor::RowFloor;
use crate::design::held_back::{Bound, BoundKind};
use crate::design::options::{Catalog, WindowEdge};
use crate::design::result::Held;
use crate::model::units::G;
use crate::output::wording;
use crate::solver::{standard_v0, PackRig, RiggingRow};

/// What a diagnosis reads of the design: the space, the field sets and the chart's.
pub struct Space<'a> {
    /// The system (its windows' targets, band, scale).
    pub sys: &'a System,
    /// Its design space.
    pub space: &'a DesignSpace,
    /// The choice lists with the chart's field settings.
    pub catalog: &'a Catalog,
    /// The whole field sets (the ranges, with the system's own values).
    pub whole: &'a Held,
    /// The chart's field settings.
    pub held: &'a Held,
}

/// The bounds of the design space `rig` sits on, for a row cut from the solver rig
/// `solver`: the level windows', the descent-velocity band's, the field settings' and
/// the narrowest row's, in that order.
pub fn bounds(s: &Space<'_>, rig: &RiggingRow, solver: &RiggingRow) -> Vec<Bound> {
    let mut out = Vec::new();
    out.extend(window(
        "primary",
        &s.catalog.primary_edge(rig, solver),
        rig,
        &rig.primary,
        s.space.primary.ratio_within_g,
        [
            BoundKind::PrimaryWindowTop,
            BoundKind::PrimaryWindowBottom,
            BoundKind::PrimaryWindowOnly,
        ],
    ));
    out.extend(window(
        "sustainer",
        &s.catalog.sustainer_edge(rig, solver),
        rig,
        &rig.sustainer,
        s.space.sustainer.ratio_within_g,
        [
            BoundKind::SustainerWindowTop,
            BoundKind::SustainerWindowBottom,
            BoundKind::SustainerWindowOnly,
        ],
    ));
    out.extend(band(s, rig, solver));
    out.extend(setting(
        rig.probe_length_m,
        &s.held.probe_lengths_m,
        &s.whole.probe_lengths_m,
        "probe length",
        "m",
        [BoundKind::ProbeRangeEnd, BoundKind::ProbeBudget],
    ));
    out.extend(setting(
        rig.delay_s,
        &s.held.delays_s,
        &s.whole.delays_s,
        "delay",
        "s",
        [BoundKind::DelayRangeEnd, BoundKind::DelayBudget],
    ));
    out.extend(narrowest(s.sys, rig));
    out
}

/// A thrust/mass ratio `x`, G, in words: "1.25 G".
fn g(x: f64) -> String {
    format!("{} G", wording::quantity(x, 2))
}

/// Thrust/mass of `kn` on `kg`, G.
fn ratio(kn: f64, kg: f64) -> f64 {
    kn * 1e3 / (kg * G)
}

/// The bound of the `name` level window (its allowance `within_g`) that `pack`, the
/// rig's pack of that level, sits on, as `edge` places it: the strongest, the weakest
/// or the only pack the window allows (`kinds` in that order); none when the pack is
/// inside the window.
fn window(
    name: &str,
    edge: &WindowEdge,
    rig: &RiggingRow,
    pack: &PackRig,
    within_g: f64,
    kinds: [BoundKind; 3],
) -> Option<Bound> {
    let (from, to) = (rig.from_kg, rig.to_kg);
    let [lo, hi] = edge.window_g;
    let up = edge.above.as_ref().map(|next| {
        format!(
            "{} is {} at {} kg, over {}",
            wording::kn(next.thrust_kn),
            g(ratio(next.thrust_kn, from)),
            wording::mass(from),
            g(hi)
        )
    });
    let down = edge.below.as_ref().map(|next| {
        format!(
            "{} is {} at {} kg, under {}",
            wording::kn(next.thrust_kn),
            g(ratio(next.thrust_kn, to)),
            wording::mass(to),
            g(lo)
        )
    });
    let (kind, edge_words, next) = match (up, down) {
        (Some(u), Some(d)) => (kinds[2], "the only pack", format!("{u}; {d}")),
        (Some(u), None) => (kinds[0], "the strongest", u),
        (None, Some(d)) => (kinds[1], "the weakest", d),
        (None, None) => return None,
    };
    Some(Bound {
        kind,
        words: format!(
            "{name} window {} ± {} G: {} ({}) is {edge_words} it allows; {next}",
            wording::quantity(0.5 * (lo + hi), 2),
            wording::quantity(within_g, 2),
            wording::kn(pack.thrust_kn),
            pack.words(),
        ),
    })
}

/// The bounds of the descent-velocity band `rig`'s cluster sits on: the largest
/// cluster it allows, the smallest, or (both) the only one.
fn band(s: &Space<'_>, rig: &RiggingRow, solver: &RiggingRow) -> Vec<Bound> {
    let (from, to) = (rig.from_kg, rig.to_kg);
    let mut out = Vec::new();
    let cluster = s.catalog.cluster_edge(rig, solver);
    let band = &s.sys.descent_velocity.band_mps;
    // Bounded on both sides, the cluster is the only one the band allows: said so in
    // both bounds, each naming its neighbour, never "the largest" beside "the smallest".
    let only = cluster.larger.is_some() && cluster.smaller.is_some();
    let (larger_words, smaller_words) = if only {
        (
            "its cluster is the only one it allows; the next larger,",
            "its cluster is the only one it allows; the next smaller,",
        )
    } else {
        (
            "its cluster is the largest it allows; the next larger,",
            "its cluster is the smallest it allows; the next smaller,",
        )
    };
    if let Some(c) = &cluster.larger {
        out.push(Bound {
            kind: BoundKind::LargestCluster,
            words: format!(
                "descent-velocity band {}–{} m/s: {larger_words} {}, descends at {} m/s at {} kg",
                band[0],
                band[1],
                c.words(),
                wording::quantity(standard_v0(to, c.drag_area_m2), 1),
                wording::mass(to)
            ),
        });
    }
    if let Some(c) = &cluster.smaller {
        out.push(Bound {
            kind: BoundKind::SmallestCluster,
            words: format!(
                "descent-velocity band {}–{} m/s: {smaller_words} {}, descends at {} m/s at {} kg",
                band[0],
                band[1],
                c.words(),
                wording::quantity(standard_v0(from, c.drag_area_m2), 1),
                wording::mass(from)
            ),
        });
    }
    out
}

/// The bound of a field setting `v` (`what`, in `unit`) sits on: an end of its range
/// `whole` that the chart's values `held` reach (`kinds[0]`), or an end of the chart's
/// values inside the range (`kinds[1]`); none where it is neither.
fn setting(
    v: f64,
    held: &[f64],
    whole: &[f64],
    what: &str,
    unit: &str,
    kinds: [BoundKind; 2],
) -> Option<Bound> {
    let (Some(&h0), Some(&h1), Some(&w0), Some(&w1)) =
        (held.first(), held.last(), whole.first(), whole.last())
    else {
        return None;
    };
    let value = format!("{} {unit}", wording::setting(v));
    if v == w1 && v == h1 && w1 > w0 {
        Some(Bound {
            kind: kinds[0],
            words: format!("{what} range: {value} is its top"),
        })
    } else if v == w0 && v == h0 && w1 > w0 {
        Some(Bound {
            kind: kinds[0],
            words: format!("{what} range: {value} is its bottom"),
        })
    } else if (v == h1 && v < w1) || (v == h0 && v > w0) {
        let values: Vec<String> = held.iter().map(|x| wording::setting(*x)).collect();
        Some(Bound {
            kind: kinds[1],
            words: format!(
                "the chart's {what}s {} {unit} (range {}–{}): {value} is the {} of them",
                values.join(", "),
                wording::setting(w0),
                wording::setting(w1),
                if held.len() == 1 {
                    "only one"
                } else if v == h1 {
                    "largest"
                } else {
                    "smallest"
                }
            ),
        })
    } else {
        None
    }
}

/// The narrowest-row bound: `rig`'s row cannot be cut into two the floor of `sys`
/// allows.
fn narrowest(sys: &System, rig: &RiggingRow) -> Option<Bound> {
    let (from, to) = (rig.from_kg, rig.to_kg);
    let floor = RowFloor::of(sys);
    floor.middle(from, to).is_none().then(|| Bound {
        kind: BoundKind::NarrowestRow,
        words: format!(
            "narrowest row: the row's {} kg cannot be cut into two of at least {} kg",
            wording::mass(to - from),
            wording::mass(floor.narrowest_kg(from, to).ceil())
        ),
    })
}
