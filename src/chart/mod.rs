//! The rigging chart as documents: the render [`model`] that validation fills, the
//! editable [`layout`] and notes from `templates/`, the handbook [`pdf`], and the
//! reusable [`plots`] drawing code (SVG/PNG via plotters and resvg).
//!
//! Renderers are pure functions of the model and layout: no I/O, no clock, so the
//! same inputs give byte-identical files.

pub mod compare;
pub mod export;
pub mod held;
pub mod layout;
pub mod model;
pub mod pdf;
pub mod plots;
pub mod report;
