//! The `retrorig` binary: the command line ([`cli`]) over the library. `main` parses,
//! runs and reports; a failure is one line on stderr and its exit code.

mod cli;

fn main() {
    restore_sigpipe();
    let result = cli::run(std::env::args_os());
    // A run's own failure stands (after a chart is written, `--strict`'s 1); else a
    // stdout that could not take the output (full, closed) is the file system's (3).
    let failure = result.err().or_else(|| {
        cli::stream::stdout_failure()
            .map(|e| cli::Failure::io(format!("could not write to stdout: {e}")))
    });
    if let Some(f) = failure {
        cli::stream::stderr(format_args!("error: {}\n", cli::one_line(&f.message)));
        std::process::exit(f.code.into());
    }
}

/// Let a closed pipe end the process quietly, as it does other command-line tools
/// (`retrorig tables --json | head`): Rust ignores SIGPIPE, which turns the next write
/// into an error that `println!` panics on.
fn restore_sigpipe() {
    #[cfg(unix)]
    #[allow(unsafe_code)]
    // SAFETY: called first thing in main, before any thread exists; SIG_DFL is a
    // valid disposition for SIGPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
