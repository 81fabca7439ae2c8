//! The physics of one landing: units and constants, the standard atmosphere, and the
//! one-body descent model (regions I–IV) with the polynomials of its common path.
//! Nothing here draws a random number or knows of a chart.

pub mod atmosphere;
pub mod descent;
pub mod units;
