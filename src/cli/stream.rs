//! Standard output and standard error that never panic. `println!` panics when stdout
//! is full or closed (`retrorig tables > /dev/full`), which loses the exit code of a run
//! that already wrote its chart. Here the first failed write is kept, later writes to
//! that stream are skipped, and `main` ends with that error in one line (exit 3) — or
//! with the run's own failure where it has one (`--strict`'s 1 stands). A failed write
//! to stderr has nowhere to be reported and is dropped.

use std::fmt;
use std::io::Write;
use std::sync::OnceLock;

/// The first write to stdout that failed, in words.
static STDOUT_FAILED: OnceLock<String> = OnceLock::new();

/// Write `args` to stdout, unless an earlier write failed.
pub(crate) fn stdout(args: fmt::Arguments<'_>) {
    if STDOUT_FAILED.get().is_some() {
        return;
    }
    if let Err(e) = std::io::stdout().lock().write_fmt(args) {
        let _ = STDOUT_FAILED.set(e.to_string());
    }
}

/// Write `args` to stderr; a failure is dropped (there is nowhere left to say it).
pub(crate) fn stderr(args: fmt::Arguments<'_>) {
    let _ = std::io::stderr().lock().write_fmt(args);
}

/// Flush stdout and say whether any write to it failed: the first failure, in words.
pub(crate) fn stdout_failure() -> Option<String> {
    if STDOUT_FAILED.get().is_none() {
        if let Err(e) = std::io::stdout().lock().flush() {
            let _ = STDOUT_FAILED.set(e.to_string());
        }
    }
    STDOUT_FAILED.get().cloned()
}

/// After a command printed its answer: when stdout did not take it (full, closed),
/// the answer is lost, so say it on stderr in `answer` and fail with the file
/// system's code (3) — a rigger must not take a silent exit for the answer.
pub(crate) fn answer_delivered(answer: &str) -> Result<(), crate::cli::Failure> {
    match stdout_failure() {
        None => Ok(()),
        Some(e) => Err(crate::cli::Failure::io(format!(
            "could not write the answer to stdout ({e}); it was: {answer}"
        ))),
    }
}

/// `print!` to stdout without a panic ([`stdout`]).
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::cli::stream::stdout(format_args!($($arg)*))
    };
}

/// `println!` to stdout without a panic ([`stdout`]).
macro_rules! outln {
    () => {
        $crate::cli::stream::stdout(format_args!("\n"))
    };
    ($($arg:tt)*) => {
        $crate::cli::stream::stdout(format_args!("{}\n", format_args!($($arg)*)))
    };
}

/// `eprintln!` without a panic ([`stderr`]).
macro_rules! errln {
    ($($arg:tt)*) => {
        $crate::cli::stream::stderr(format_args!("{}\n", format_args!($($arg)*)))
    };
}
