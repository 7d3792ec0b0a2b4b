//! The `softbody` program: the desktop app with no arguments, headless subcommands with them.

use std::process::ExitCode;

fn main() -> ExitCode {
    // Errors are reported as messages; a panic would be a bug, but even then the user gets one
    // line, not a backtrace.
    std::panic::set_hook(Box::new(|info| {
        eprintln!("softbody: internal error: {info}");
    }));
    match softbody_app::cli::run(std::env::args_os().collect()) {
        Ok(code) => code,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}
