//! retrorig: parachute and retrorocket catalogues in, validated rigging charts out.
//!
//! Data flows one way: data files → [`data`] → [`solver`] → validate → chart.
//! The physics is [`atmosphere`] and [`descent`] (with [`fastmath`], the polynomials
//! of its common path); the Monte Carlo engine is [`rng`], [`sampling`], [`stats`] and
//! [`engine`]; [`calibrate`] tunes the design constants.
//! [`lookup`] answers the rigger's question from the solved chart; [`overrides`]
//! are the typed changes to a variable's distribution that studies and `--set` make.
//! The command line lives in the binary (`src/cli/`): no library module sees clap.
//! [`wording`] says every number and rig a person reads, one way everywhere; [`table`]
//! lays text tables out; [`plot`] draws the figures the chart and the studies share.

pub mod atmosphere;
pub mod atomic;
pub mod calibrate;
pub mod chart;
pub mod data;
pub mod decide;
pub mod descent;
pub mod design;
pub mod engine;
pub mod fastmath;
pub mod lookup;
pub mod overrides;
pub mod plot;
pub mod rng;
pub mod sampling;
pub mod solver;
pub mod stats;
pub mod study;
pub mod table;
pub mod tail;
pub mod units;
pub mod validate;
pub mod wording;
