//! The rig's braking at the coldest and the hottest temperature of the plan, and
//! whether the row is squeezed between the two ends.

use super::landings::{exceedance, why_seed};
use crate::data::Dataset;
use crate::design::held_back::{Balance, Exceedance, Failure};
use crate::montecarlo::streams::Stream;
use crate::solver::RiggingRow;
use crate::verdict::validate::ValidationPlan;

/// The coldest and the hottest temperature of `plan` (`None` without temperatures).
fn ends(plan: &ValidationPlan) -> Option<(f64, f64)> {
    let cold = plan.temperatures_k.iter().copied().reduce(f64::min)?;
    let hot = plan.temperatures_k.iter().copied().reduce(f64::max)?;
    Some((cold, hot))
}

/// The braking balance of `rig` at the coldest and hottest temperature of `plan`
/// against `failure`'s limit: [`BALANCE_CASES`](super::BALANCE_CASES) landings at each
/// end on a stream of their own, `failure` itself at an end that is its deciding
/// temperature. `None` when the plan has no temperatures.
pub fn balance(
    data: &Dataset,
    plan: &ValidationPlan,
    rig: &RiggingRow,
    failure: &Failure,
) -> Option<Balance> {
    let (cold, hot) = ends(plan)?;
    // The ends' own numbers, not those of the deciding temperature's diagnosis.
    let master = Stream::WhyEnds.seed(why_seed(plan.seed));
    let at = |t: f64| {
        // The diagnosis is of the row's loads together only where they are judged so.
        if t == failure.temperature_k && failure.load_kg.is_none() {
            Exceedance::from_failure(failure)
        } else {
            exceedance(data, plan, rig, t, failure.limit_mps, master)
        }
    };
    let (cold, hot) = rayon::join(|| at(cold), || at(hot));
    Some(Balance::new(cold, hot))
}
