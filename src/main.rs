//! The `retrorig` binary: the command line ([`cli`]) over the library. `main` parses,
//! runs and reports; a failure is one line on stderr and its exit code.

mod cli;

fn main() {
    if let Err(f) = cli::run(std::env::args_os()) {
        eprintln!("error: {}", f.message);
        std::process::exit(f.code);
    }
}
