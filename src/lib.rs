//! retrorig: parachute and retrorocket catalogues in, validated rigging charts out.
//!
//! Data flows one way: data files → [`data`] → [`solver`] → [`verdict`] → [`chart`] →
//! [`render`].
//! Each top-level module is one part of the architecture:
//!
//! - [`model`]: the physics of one landing (units, atmosphere, the descent model);
//! - [`montecarlo`]: random streams, the variables' samples, the chunked engine and its
//!   statistics;
//! - [`data`]: the data files read and checked into the catalogue, variables and design
//!   space;
//! - [`solver`]: the report's mass-class tables and rigging rows;
//! - [`verdict`]: every row validated with its own rig and judged by sequential tests;
//! - [`chart`]: the one chart model every exporter reads (compare, validation.json's
//!   schema, a held chart read back);
//! - [`render`]: the chart model as files: its layout, PDF, figures, CSV and JSON, and
//!   the set they are published as;
//! - [`design`]: the per-row search, splits and confirmation of `retrorig design`;
//! - [`suggest`]: the catalogue changes `design --suggest` tries where no rig of the
//!   design space passes a row, and the chart of the one that certifies;
//! - [`study`]: the engineer's analyses and the report's calibrations;
//! - [`lookup`]: the rigger's question answered from a chart;
//! - [`plan`]: one drop's risk in its own conditions, from the chart's rig, and its
//!   load card;
//! - [`output`]: wording, text tables and plots, shared by every output;
//! - [`io`]: what lands on disk and is read back, apart from what it says: the output
//!   directory's locks, atomic writes, a file set's manifest, publishing and recovery,
//!   and inputs read safely.
//!
//! The command line lives in the binary (`src/cli/`): no library module sees clap, and
//! no library code writes to stdout or stderr (the lints below; unit tests may print).

#![cfg_attr(not(test), warn(clippy::print_stdout, clippy::print_stderr))]

pub mod chart;
pub mod data;
pub mod design;
pub mod io;
pub mod job;
pub mod lookup;
pub mod model;
pub mod montecarlo;
pub mod output;
pub mod plan;
pub mod render;
pub mod solver;
pub mod study;
pub mod suggest;
pub mod verdict;
