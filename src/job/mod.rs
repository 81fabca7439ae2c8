//! The jobs the commands run, as library calls: a chart of the solver's rigs
//! ([`chart`]), the certified design and its suggestions ([`design`]), the chart a
//! rigger holds read back ([`held`]), a drop or a mission planned from it ([`plan`]),
//! and the case counts they share ([`cases`]). The command line turns its flags into
//! these calls and prints what they return; nothing here knows a flag.

pub mod cases;
pub mod chart;
pub mod design;
pub mod held;
pub mod plan;
