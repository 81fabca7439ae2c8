//! The rigging chart as a model: the chart [`model`] that every exporter reads, made
//! by [`build`] from the validation; [`ballast`] for the loads of a row that does not
//! pass; the [`catalogue`] a chart records, which [`compare`] diffs against a previous
//! chart's; validation.json's one schema ([`record`]); a chart read back for a rigger
//! ([`held`]); and a written chart's kind and name ([`identity`]).
//!
//! Drawing it is [`crate::render`]'s: the renderers use the model, never the reverse.

pub mod ballast;
pub mod build;
pub mod catalogue;
pub mod compare;
pub mod held;
pub mod identity;
pub mod model;
pub mod record;
