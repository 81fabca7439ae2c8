//! The chart model as documents: the editable [`layout`] and notes from `templates/`,
//! the handbook [`pdf`] and its [`figures`] (drawn by the shared
//! [`crate::output::plot`] module), and the set's files, rendered and published as one
//! ([`export`]).
//!
//! Renderers are pure functions of the model and layout: no I/O, no clock, so the
//! same inputs give byte-identical files (reading the layout and publishing the set are
//! the only I/O here). They read [`crate::chart`]; the chart model knows none of them.

pub mod export;
pub mod figures;
pub mod layout;
pub mod pdf;
