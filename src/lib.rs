//! retrorig: parachute and retrorocket catalogues in, validated rigging charts out.
//!
//! Data flows one way: data files → [`catalogue`] → solver → validate → chart.
//! The physics is [`atmosphere`] and [`descent`]; the Monte Carlo engine is
//! [`sampling`], [`stats`] and [`engine`].

pub mod atmosphere;
pub mod catalogue;
pub mod lookup;
pub mod solver;
pub mod units;
