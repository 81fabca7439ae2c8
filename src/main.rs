//! The `retrorig` binary: the command line ([`cli`]) over the library. `main` parses,
//! runs and reports; a failure is one line on stderr and its exit code.

mod cli;

fn main() {
    if let Err(f) = cli::run(std::env::args_os()) {
        eprintln!("error: {}", one_line(&f.message));
        std::process::exit(f.code);
    }
}

/// `message` with every control character (a newline or tab from an echoed input)
/// written as its escape, so the error stays one line.
fn one_line(message: &str) -> String {
    message
        .chars()
        .map(|c| {
            if c.is_control() {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}
