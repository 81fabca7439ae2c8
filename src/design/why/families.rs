//! The primary families of a row that no bound held: the row's rig with each primary
//! pack nearest the target ratio, at its worst temperature.

use rayon::prelude::*;

use super::landings::{exceedance, why_seed};
use crate::data::Dataset;
use crate::design::held_back::{Exceedance, Family};
use crate::model::units::G;
use crate::montecarlo::streams::Stream;
use crate::solver::{PackRig, RiggingRow};
use crate::verdict::validate::ValidationPlan;

/// Most primary families described for a row that no bound held.
pub const MAX_FAMILIES: usize = 6;

/// The primary families of a row that no bound held: of the primary packs `primary`
/// its search could choose (ascending by thrust), the [`MAX_FAMILIES`] whose
/// thrust/mass at the row's middle is nearest `target_ratio_g`, each as `rig` with that
/// primary, landed [`BALANCE_CASES`](super::BALANCE_CASES) times at every temperature
/// of `plan` against `limit_mps` on a stream of their own, and described at its worst
/// (the largest share; the first in the plan's order of equal ones). Ascending by
/// thrust.
pub fn families(
    data: &Dataset,
    plan: &ValidationPlan,
    rig: &RiggingRow,
    primary: &[PackRig],
    target_ratio_g: f64,
    limit_mps: f64,
) -> Vec<Family> {
    let middle = 0.5 * (rig.from_kg + rig.to_kg);
    let ratio = |p: &PackRig| p.thrust_kn * 1e3 / (middle * G);
    let mut near: Vec<&PackRig> = primary.iter().collect();
    near.sort_by(|a, b| {
        (ratio(a) - target_ratio_g)
            .abs()
            .total_cmp(&(ratio(b) - target_ratio_g).abs())
            .then(a.thrust_kn.total_cmp(&b.thrust_kn))
    });
    near.truncate(MAX_FAMILIES);
    near.sort_by(|a, b| a.thrust_kn.total_cmp(&b.thrust_kn));
    let master = Stream::WhyFamilies.seed(why_seed(plan.seed));
    near.par_iter()
        .filter_map(|p| {
            let member = RiggingRow {
                primary: (*p).clone(),
                ..rig.clone()
            };
            let at: Vec<Exceedance> = plan
                .temperatures_k
                .par_iter()
                .map(|&t| exceedance(data, plan, &member, t, limit_mps, master))
                .collect();
            let worst = at
                .into_iter()
                .reduce(|a, b| if b.share > a.share { b } else { a })?;
            Some(Family {
                thrust_kn: p.thrust_kn,
                motors: p.words(),
                ratio_g: ratio(p),
                own: **p == rig.primary,
                worst,
            })
        })
        .collect()
}
