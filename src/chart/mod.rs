//! The rigging chart as documents: the chart [`model`] that every exporter reads, made
//! by [`build`] from the validation; the editable [`layout`] and notes from `templates/`, the handbook [`pdf`] and its
//! [`figures`] (drawn by the shared [`crate::output::plot`] module); [`ballast`] for the
//! loads of a row that does not pass; the [`catalogue`] a chart records, which
//! [`compare`] diffs against a previous chart's, and a written chart's kind and name
//! ([`identity`]).
//!
//! Renderers are pure functions of the model and layout: no I/O, no clock, so the
//! same inputs give byte-identical files.

pub mod ballast;
pub mod build;
pub mod catalogue;
pub mod compare;
pub mod export;
pub mod figures;
pub mod held;
pub mod identity;
pub mod layout;
pub mod model;
pub mod pdf;
pub mod record;
