//! `quatcopter`: run, check and inspect quadcopter scenarios.

mod cli;
mod commands;
mod error;
mod output;
mod pacing;
mod progress;

use std::process::ExitCode;

use clap::Parser;
use quatcopter_files::builtin;

fn main() -> ExitCode {
    reset_sigpipe();
    let cli = cli::Cli::parse();
    match commands::dispatch(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e}");
            e.exit_code()
        }
    }
}

/// Restores the default action of SIGPIPE, which the Rust runtime ignores:
/// writing to a closed pipe (`quatcopter check FILE | head`) then ends the
/// process quietly, as it does every Unix tool, instead of a panic in
/// `println!`. Files are complete before anything is printed, so this never
/// cuts one short.
fn reset_sigpipe() {
    #[cfg(unix)]
    // SAFETY: called first in `main`, before any thread starts; `signal`
    // with SIG_DFL installs no handler.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
