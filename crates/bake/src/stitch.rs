//! Stitching: the bands a farm baked with `--tile`, each PNG saying which
//! rows of the whole map it holds, assembled into the whole map a row at a
//! time (memory bounded by one row), in exactly the bytes a one-machine
//! bake writes. A set of pieces that does not make one map — a band
//! missing or given twice, pieces of different maps, a file that is not a
//! piece — is refused before anything is written.

use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};

use crate::write::{PIECE_KEYWORD, Piece, PngLayout, PngStream};

/// One piece, read up to its pixels.
struct Opened {
    path: PathBuf,
    piece: Piece,
    layout: PngLayout,
    reader: png::Reader<BufReader<File>>,
}

fn open(path: &Path) -> Result<Opened> {
    let meta = std::fs::metadata(path).with_context(|| format!("{}: cannot read", path.display()))?;
    if !meta.is_file() {
        bail!("{}: not a regular file", path.display());
    }
    if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("exr")) {
        bail!("{}: stitching EXR pieces is not supported yet; bake the bands as PNG", path.display());
    }
    let file = File::open(path).with_context(|| format!("{}: cannot read", path.display()))?;
    let mut decoder = png::Decoder::new(BufReader::new(file));
    decoder.set_transformations(png::Transformations::IDENTITY);
    let reader = decoder.read_info().with_context(|| format!("{}: not a PNG", path.display()))?;
    let info = reader.info();
    let text = info.uncompressed_latin1_text.iter().find(|t| t.keyword == PIECE_KEYWORD);
    let Some(text) = text else {
        bail!("{}: not a piece of a map (bake it with --tile)", path.display());
    };
    let piece: Piece = text.text.parse().map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    let gray = match info.color_type {
        png::ColorType::Grayscale => true,
        png::ColorType::Rgb => false,
        other => bail!("{}: {other:?} pixels, not a bake's", path.display()),
    };
    let layout = PngLayout {
        width: info.width as usize,
        height: info.height as usize,
        gray,
        sixteen: info.bit_depth == png::BitDepth::Sixteen,
        srgb: info.srgb.is_some(),
    };
    if layout.height != piece.end - piece.start {
        bail!("{}: holds {} rows but says {piece}", path.display(), layout.height);
    }
    Ok(Opened { path: path.to_path_buf(), piece, layout, reader })
}

/// Stitches `pieces` (in any order) into the whole map at `out`.
///
/// # Errors
/// When the pieces do not make exactly one map, or a file cannot be read
/// or written; `out` is then untouched.
pub fn stitch(pieces: &[PathBuf], out: &Path) -> Result<()> {
    if pieces.is_empty() {
        bail!("no pieces given");
    }
    let mut opened = pieces.iter().map(|p| open(p)).collect::<Result<Vec<_>>>()?;
    opened.sort_by_key(|o| o.piece.start);
    let first = &opened[0];
    let (height, like) = (first.piece.height, PngLayout { height: 0, ..first.layout });
    for o in &opened {
        if (PngLayout { height: 0, ..o.layout }) != like || o.piece.height != height {
            bail!("{} and {} are pieces of different maps", first.path.display(), o.path.display());
        }
        if crate::cli::same_file(out, &o.path) {
            bail!("{}: the output would overwrite a piece", out.display());
        }
    }
    let mut next = 0;
    for (i, o) in opened.iter().enumerate() {
        if o.piece.start < next {
            let other = &opened[i - 1];
            bail!("{} and {} both hold rows {}..{}", other.path.display(), o.path.display(), o.piece.start, next);
        }
        if o.piece.start > next {
            bail!("rows {next}..{} of {height} are missing", o.piece.start);
        }
        next = o.piece.end;
    }
    if next != height {
        bail!("rows {next}..{height} of {height} are missing");
    }
    let mut whole = PngStream::create_as(out, PngLayout { height, ..like }, None)?;
    for o in &mut opened {
        while let Some(row) = o.reader.next_row().with_context(|| format!("{}: cannot decode", o.path.display()))? {
            whole.write_rows(row.data())?;
        }
    }
    whole.finish()
}
