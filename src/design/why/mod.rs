//! Why a row does not pass: the bounds of the design space its rig sits on
//! ([`bounds()`]), how its landings fail at the temperature that decides it
//! ([`failure()`]), its braking at the coldest and the hottest temperature
//! ([`balance()`]) and, where no bound held it, the primary families its search
//! screened ([`families()`]) — what the row record's
//! [`RowDiagnosis`](crate::design::held_back::RowDiagnosis) holds. Every landing here is on a
//! stream of its own ([`why_seed`]): a description, never a verdict.
//!
//! The reasoning (the failure modes, mean shifts rather than Sobol indices, the squeeze
//! between the ends) is in docs/model.md §7, *Why a row does not pass*.

mod bounds;
mod ends;
mod failure;
mod families;
mod landings;

pub use bounds::{bounds, Space};
pub use ends::balance;
pub use failure::{failure, DIAGNOSIS_CASES, MIN_SHIFT_SD, SHIFT_SE};
pub use families::{families, MAX_FAMILIES};
pub use landings::{why_seed, BALANCE_CASES};
