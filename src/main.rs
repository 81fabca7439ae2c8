//! The `retrorig` binary: the command line ([`cli`]) over the library. `main` parses,
//! runs and reports; a failure is one line on stderr and its exit code.

mod cli;

fn main() {
    restore_sigpipe();
    if let Err(f) = cli::run(std::env::args_os()) {
        eprintln!("error: {}", cli::one_line(&f.message));
        std::process::exit(f.code);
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
