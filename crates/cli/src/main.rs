//! `meniscus`: the one binary, thin over the libraries (ripgrep-style: parse, run, report).

mod args;
mod cmd;
mod grammar;
mod plot;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    // Rust ignores SIGPIPE, so a closed pipe (`meniscus ... | head`) would surface as a failed
    // print (a panic in `println!`) anywhere in the output code; with the default action the
    // process ends quietly when the reader goes away, as ripgrep and the coreutils do.
    #[cfg(unix)]
    // SAFETY: called first thing in main, before any thread exists; SIG_DFL is a valid action.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = args::Cli::parse();
    match cmd::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            // a closed pipe (`meniscus ... | head`) is no error
            if let Some(io) = err.downcast_ref::<std::io::Error>() {
                if io.kind() == std::io::ErrorKind::BrokenPipe {
                    return ExitCode::SUCCESS;
                }
            }
            eprintln!("meniscus: {err:#}");
            ExitCode::from(2)
        }
    }
}
