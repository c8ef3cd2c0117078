//! `stitch`: assembles the PNG or EXR bands a farm baked with `bake --tile I/N`
//! into the whole map, byte for byte what one machine would have baked.
//!
//! ```sh
//! stitch -o whole.png band1.png band2.png band3.png band4.png
//! ```
//!
//! Every failure is one line on stderr, exit status 2, and nothing written.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;

/// Assemble the PNG or EXR bands of `bake --tile` into the whole map.
#[derive(Parser)]
#[command(
    name = "stitch",
    version,
    about = "Assemble the PNG or EXR bands of `bake --tile` (or --tiles with --task) into the whole map, byte for byte what one machine bakes"
)]
struct Args {
    /// The whole map to write.
    #[arg(short, long)]
    output: PathBuf,
    /// The bands (`bake --tile` outputs), in any order.
    #[arg(required = true)]
    pieces: Vec<PathBuf>,
}

fn main() -> ExitCode {
    let args = match Args::try_parse() {
        Ok(args) => args,
        Err(e) if !e.use_stderr() => e.exit(),
        Err(e) => {
            eprintln!("stitch: {}", bake::cli::one_line_error_of(&e, "stitch"));
            return ExitCode::from(2);
        }
    };
    match bake::stitch::stitch(&args.pieces, &args.output) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("stitch: {e:#}");
            ExitCode::from(2)
        }
    }
}
