//! What a person reads and what lands on disk: numbers and rigs in words ([`wording`]),
//! text tables ([`table`]), figures ([`plot`]) and atomic writes of every output file
//! ([`atomic`]).

// The output directory's lock is one `libc::flock` call (atomic.rs, `lock_dir`).
#[allow(unsafe_code)]
pub mod atomic;
pub mod plot;
pub mod table;
pub mod wording;
