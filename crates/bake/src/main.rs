//! `bake`: bakes Patina presets into PNG and OpenEXR maps. See `bake --help`.
//!
//! Every failure is one line on stderr naming the problem (file:line:col
//! where there is one), exit status 2, and nothing written or overwritten.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = match bake::cli::Args::try_parse() {
        Ok(args) => args,
        Err(e) if !e.use_stderr() => e.exit(), // --help and --version
        Err(e) => {
            eprintln!("bake: {}", bake::cli::one_line_error(&e));
            return ExitCode::from(2);
        }
    };
    match bake::cli::run(&args) {
        Ok(text) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("bake: {e:#}");
            // 130 is the shells' status for a process ended by SIGINT.
            ExitCode::from(if e.is::<bake::Cancelled>() { 130 } else { 2 })
        }
    }
}
