//! What a person reads: numbers and rigs in words ([`wording`]), text tables
//! ([`table`]) and figures ([`plot`]). How the files land on disk is [`crate::io`]'s.

pub mod cells;
pub mod plot;
pub mod table;
pub mod wording;
