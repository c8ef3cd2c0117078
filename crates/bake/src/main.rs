//! `bake`: bakes Patina presets into PNG and OpenEXR maps. See `bake --help`.
//!
//! Every failure is one line on stderr naming the problem (file:line:col
//! where there is one), exit status 2, and nothing written or overwritten.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = bake::cli::Args::parse();
    match bake::cli::run(&args) {
        Ok(text) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("bake: {e:#}");
            ExitCode::from(2)
        }
    }
}
