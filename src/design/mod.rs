//! Design: from a failing chart to one whose every row passes — catalogue in,
//! certified chart out. What it searches and why it can be trusted: see docs/design.md,
//! *How the design reaches its chart*.
//!
//! - [`crate::data::design_space`]: the `design` section of `system.json`, checked on load by the data layer;
//! - [`options`]: what one row may choose;
//! - [`eval`]: the search's own Monte Carlo on an independent stream;
//! - [`search`]: screening, refinement and the sequential test of one row;
//! - [`run`]: the whole chart — confirmation, splits, field settings under a budget, merges;
//! - [`floor`]: the narrowest row the scale tells apart;
//! - [`result`]: the record written as `design.json`;
//! - [`output`]: the chart and `design.json` a design produces (the command line writes them);
//! - [`why`]: for a row that does not pass, the bound of the space its rig sits on and
//!   how its landings fail;
//! - [`held_back`]: what [`why`] finds, as the row record's `held_back`.
//!
//! [`crate::suggest`], a module above this one, designs with [`run`], never the reverse.

pub mod eval;
pub mod floor;
pub mod held_back;
pub mod options;
pub mod output;
pub mod result;
pub mod run;
pub mod search;
pub mod why;
