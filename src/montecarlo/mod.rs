//! The Monte Carlo engine: random streams ([`rng`]), the variables and their samples
//! ([`sampling`], changed by [`overrides`]), the chunked thread-count-independent runs
//! ([`engine`]) and the bounded-memory statistics they fold into ([`stats`]).

pub mod draws;
pub mod engine;
pub mod overrides;
pub mod rng;
pub mod sampling;
pub mod stats;
pub mod streams;
