//! The rig's braking at the coldest and the hottest temperature of the plan, and
//! whether the row is squeezed between the two ends.

use super::landings::{exceedance, why_seed};
use crate::data::Dataset;
use crate::design::held_back::{Balance, Exceedance, Failure};
use crate::montecarlo::rng::mix64;
use crate::solver::RiggingRow;
use crate::verdict::validate::Plan;

/// Domain of the balance's landings at the ends of the temperature range
/// ("why-ends" in ASCII): not the numbers of the deciding temperature's diagnosis.
const BALANCE_DOMAIN: u64 = 0x7768_792D_656E_6473;

/// The coldest and the hottest temperature of `plan` (`None` without temperatures).
fn ends(plan: &Plan) -> Option<(f64, f64)> {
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
    plan: &Plan,
    rig: &RiggingRow,
    failure: &Failure,
) -> Option<Balance> {
    let (cold, hot) = ends(plan)?;
    let master = mix64(why_seed(plan.seed) ^ BALANCE_DOMAIN);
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
