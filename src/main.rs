//! The `retrorig` binary: parse, run, report. Everything else is in the library.

fn main() {
    if let Err(f) = retrorig::cli::run(std::env::args_os()) {
        eprintln!("error: {}", f.message);
        std::process::exit(f.code);
    }
}
