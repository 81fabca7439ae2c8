//! What a person reads and what lands on disk: numbers and rigs in words ([`wording`]),
//! text tables ([`table`]), figures ([`plot`]) and atomic writes of every output file
//! ([`atomic`]).

pub mod atomic;
pub mod plot;
pub mod table;
pub mod wording;
