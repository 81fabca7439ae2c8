//! retrorig: parachute and retrorocket catalogues in, validated rigging charts out.
//!
//! Data flows one way: data files → [`catalogue`] → [`solver`] → validate → chart.
//! The physics is [`atmosphere`] and [`descent`] (with [`fastmath`], the polynomials
//! of its common path); the Monte Carlo engine is [`rng`], [`sampling`], [`stats`] and
//! [`engine`]; [`calibrate`] tunes the design constants.
//! [`lookup`] answers the rigger's question from the solved chart.

pub mod atmosphere;
pub mod calibrate;
pub mod catalogue;
pub mod chart;
pub mod cli;
pub mod cli_chart;
pub mod dataset;
pub mod descent;
pub mod design;
pub mod engine;
pub mod fastmath;
pub mod jsonlines;
pub mod lookup;
pub mod rng;
pub mod sampling;
pub mod solver;
pub mod stats;
pub mod study;
pub mod units;
pub mod validate;
