//! The bounds of the design space a row's rig sits on: a level window's edge (with the
//! next pack the motors make), a range's end or the end of the chart's few field
//! values, the descent-velocity band's edge, a row too narrow to cut. Facts about the
//! rig and the space, not a promise that the next value passes.

use crate::data::design_space::DesignSpace;
use crate::data::System;
use crate::design::floor::RowFloor;
use crate::design::held_back::{BandBound, Bound, LeftOut, Level, NextPack, Setting, WindowBound};
use crate::design::options::{ChartOptions, WindowEdge};
use crate::design::result::FieldSettings;
use crate::model::units::G;
use crate::solver::{standard_v0, PackRig, RiggingRow};

/// What a diagnosis reads of the design: the space, the field sets and the chart's.
pub struct Space<'a> {
    /// The system (its windows' targets, band, scale).
    pub sys: &'a System,
    /// Its design space.
    pub space: &'a DesignSpace,
    /// The choice lists with the chart's field settings.
    pub chart_options: &'a ChartOptions,
    /// The whole field sets (the ranges, with the system's own values).
    pub whole: &'a FieldSettings,
    /// The chart's field settings.
    pub held: &'a FieldSettings,
}

/// The bounds of the design space `rig` sits on, for a row cut from the solver rig
/// `solver`: the level windows', the descent-velocity band's, the field settings' and
/// the narrowest row's, in that order.
pub fn bounds(s: &Space<'_>, rig: &RiggingRow, solver: &RiggingRow) -> Vec<Bound> {
    let mut out = Vec::new();
    out.extend(window(
        Level::Primary,
        &s.chart_options.primary_edge(rig, solver),
        rig,
        &rig.primary,
        s.space.primary.ratio_within_g,
    ));
    out.extend(window(
        Level::Sustainer,
        &s.chart_options.sustainer_edge(rig, solver),
        rig,
        &rig.sustainer,
        s.space.sustainer.ratio_within_g,
    ));
    out.extend(band(s, rig, solver));
    out.extend(setting(
        Setting::ProbeLength,
        rig.probe_length_m,
        &s.held.probe_lengths_m,
        &s.whole.probe_lengths_m,
    ));
    out.extend(setting(
        Setting::Delay,
        rig.delay_s,
        &s.held.delays_s,
        &s.whole.delays_s,
    ));
    out.extend(narrowest(s.sys, rig));
    out
}

/// The bound of the `level` window (its half-width `within_g`) that `pack`, the rig's
/// pack of that level, sits on, as `edge` places it: the strongest, the weakest or the
/// only pack the window allows; none when the pack is inside the window.
fn window(
    level: Level,
    edge: &WindowEdge,
    rig: &RiggingRow,
    pack: &PackRig,
    within_g: f64,
) -> Option<Bound> {
    let (from, to) = (rig.from_kg, rig.to_kg);
    // Thrust/mass of a pack of `kn` on `kg`, G.
    let ratio = |kn: f64, kg: f64| kn * 1e3 / (kg * G);
    let stronger = edge.above.as_ref().map(|next| NextPack {
        thrust_kn: next.thrust_kn,
        ratio_g: ratio(next.thrust_kn, from),
        at_kg: from,
    });
    let weaker = edge.below.as_ref().map(|next| NextPack {
        thrust_kn: next.thrust_kn,
        ratio_g: ratio(next.thrust_kn, to),
        at_kg: to,
    });
    let left_out = match (stronger, weaker) {
        (Some(stronger), Some(weaker)) => LeftOut::Both { stronger, weaker },
        (Some(s), None) => LeftOut::Stronger(s),
        (None, Some(w)) => LeftOut::Weaker(w),
        (None, None) => return None,
    };
    Some(Bound::Window(WindowBound {
        level,
        window_g: edge.window_g,
        within_g,
        pack: pack.clone(),
        left_out,
    }))
}

/// The bounds of the descent-velocity band `rig`'s cluster sits on: the largest
/// cluster it allows, the smallest, or (both) the only one.
fn band(s: &Space<'_>, rig: &RiggingRow, solver: &RiggingRow) -> Vec<Bound> {
    let cluster = s.chart_options.cluster_edge(rig, solver);
    let only = cluster.larger.is_some() && cluster.smaller.is_some();
    // A larger cluster left out descends too slowly at the heaviest load, a smaller
    // one too fast at the lightest.
    [
        (true, cluster.larger, rig.to_kg),
        (false, cluster.smaller, rig.from_kg),
    ]
    .into_iter()
    .filter_map(|(larger, next, at_kg)| {
        next.map(|c| {
            Bound::Band(BandBound {
                larger,
                only,
                band_mps: s.sys.descent_velocity.band_mps,
                v0_mps: standard_v0(at_kg, c.drag_area_m2),
                next: c,
                at_kg,
            })
        })
    })
    .collect()
}

/// The bound of a field setting of value `v` sits on: an end of its range `whole` that
/// the chart's values `held` reach, or an end of the chart's values inside the range;
/// none where it is neither.
fn setting(setting: Setting, v: f64, held: &[f64], whole: &[f64]) -> Option<Bound> {
    let (Some(&h0), Some(&h1), Some(&w0), Some(&w1)) =
        (held.first(), held.last(), whole.first(), whole.last())
    else {
        return None;
    };
    if v == w1 && v == h1 && w1 > w0 {
        Some(Bound::RangeEnd {
            setting,
            value: v,
            top: true,
        })
    } else if v == w0 && v == h0 && w1 > w0 {
        Some(Bound::RangeEnd {
            setting,
            value: v,
            top: false,
        })
    } else if (v == h1 && v < w1) || (v == h0 && v > w0) {
        Some(Bound::Budget {
            setting,
            value: v,
            held: held.to_vec(),
            range: [w0, w1],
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
    floor
        .middle(from, to)
        .is_none()
        .then(|| Bound::NarrowestRow {
            width_kg: to - from,
            narrowest_kg: floor.narrowest_kg(from, to),
        })
}
