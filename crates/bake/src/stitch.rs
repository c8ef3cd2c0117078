//! Stitching: the bands a farm baked with `--tile`, each PNG or EXR saying
//! which rows of the whole map it holds, assembled into the whole map (PNG
//! a row at a time, EXR a band at a time, so memory is bounded by one
//! piece), in exactly the bytes a one-machine bake writes. A set of pieces
//! that does not make one map — a band missing or given twice, pieces of
//! different maps, a file that is not a piece — is refused before anything
//! is written.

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

/// One EXR piece, read up to its pixels.
struct OpenedExr {
    path: PathBuf,
    piece: Piece,
    width: usize,
    /// Channel names, sorted as EXR stores them.
    channels: Vec<String>,
}

fn open_exr(path: &Path) -> Result<OpenedExr> {
    use exr::meta::attribute::{AttributeValue, Text};
    let meta = std::fs::metadata(path).with_context(|| format!("{}: cannot read", path.display()))?;
    if !meta.is_file() {
        bail!("{}: not a regular file", path.display());
    }
    let meta = exr::meta::MetaData::read_from_file(path, false)
        .map_err(|e| anyhow::anyhow!("{}: not an EXR ({e})", path.display()))?;
    let [header] = &meta.headers[..] else { bail!("{}: not a bake's EXR (several layers)", path.display()) };
    let text = match header.own_attributes.other.get(&Text::from(PIECE_KEYWORD)) {
        Some(AttributeValue::Text(t)) => t.to_string(),
        _ => bail!("{}: not a piece of a map (bake it with --tile)", path.display()),
    };
    let piece: Piece = text.parse().map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    if header.layer_size.height() != piece.end - piece.start {
        bail!("{}: holds {} rows but says {piece}", path.display(), header.layer_size.height());
    }
    let channels = header.channels.list.iter().map(|c| c.name.to_string()).collect();
    Ok(OpenedExr { path: path.to_path_buf(), piece, width: header.layer_size.width(), channels })
}

/// Checks that `pieces` (path, rows, what kind of map) sorted by their first
/// row make exactly one map, and that none is `out`.
fn check_one_map<K: PartialEq>(pieces: &[(&Path, Piece, K)], out: &Path) -> Result<usize> {
    let (first, height, like) = (pieces[0].0, pieces[0].1.height, &pieces[0].2);
    for (path, piece, kind) in pieces {
        if kind != like || piece.height != height {
            bail!("{} and {} are pieces of different maps", first.display(), path.display());
        }
        if crate::cli::same_file(out, path) {
            bail!("{}: the output would overwrite a piece", out.display());
        }
    }
    let mut next = 0;
    for (i, (path, piece, _)) in pieces.iter().enumerate() {
        if piece.start < next {
            let other = pieces[i - 1].0;
            bail!("{} and {} both hold rows {}..{}", other.display(), path.display(), piece.start, next);
        }
        if piece.start > next {
            bail!("rows {next}..{} of {height} are missing", piece.start);
        }
        next = piece.end;
    }
    if next != height {
        bail!("rows {next}..{height} of {height} are missing");
    }
    Ok(height)
}

/// Stitches `pieces` (in any order) into the whole map at `out`: PNG
/// bands into a PNG, EXR bands into an EXR.
///
/// # Errors
/// When the pieces do not make exactly one map, or a file cannot be read
/// or written; `out` is then untouched.
pub fn stitch(pieces: &[PathBuf], out: &Path) -> Result<()> {
    if pieces.is_empty() {
        bail!("no pieces given");
    }
    let exr = |p: &Path| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("exr"));
    if let Some(other) = pieces.iter().find(|p| exr(p) != exr(&pieces[0])) {
        bail!("{} and {} are pieces of different maps", pieces[0].display(), other.display());
    }
    if exr(&pieces[0]) {
        return stitch_exr(pieces, out);
    }
    let mut opened = pieces.iter().map(|p| open(p)).collect::<Result<Vec<_>>>()?;
    opened.sort_by_key(|o| o.piece.start);
    let like = PngLayout { height: 0, ..opened[0].layout };
    let kinds: Vec<_> =
        opened.iter().map(|o| (o.path.as_path(), o.piece, PngLayout { height: 0, ..o.layout })).collect();
    let height = check_one_map(&kinds, out)?;
    let mut whole = PngStream::create_as(out, PngLayout { height, ..like }, None)?;
    for o in &mut opened {
        while let Some(row) = o.reader.next_row().with_context(|| format!("{}: cannot decode", o.path.display()))? {
            whole.write_rows(row.data())?;
        }
    }
    whole.finish()
}

/// [`stitch`] for EXR pieces: each read whole when the encoder reaches its
/// rows (one piece in memory at a time) and written through the bake's own
/// EXR writer, so the bytes are the one-machine bake's.
fn stitch_exr(pieces: &[PathBuf], out: &Path) -> Result<()> {
    use crate::{Channel, Texel};
    let mut opened = pieces.iter().map(|p| open_exr(p)).collect::<Result<Vec<_>>>()?;
    opened.sort_by_key(|o| o.piece.start);
    let kinds: Vec<_> = opened.iter().map(|o| (o.path.as_path(), o.piece, (o.width, o.channels.clone()))).collect();
    let height = check_one_map(&kinds, out)?;
    let width = opened[0].width;
    let names: Vec<&str> = opened[0].channels.iter().map(String::as_str).collect();
    // The bake writes R, G, B, A (color), R, G, B (normal, emission) or Y
    // (height, opacity, roughness); one channel of each layout writes it.
    let (channel, order): (Channel, &[&str]) = match names[..] {
        ["A", "B", "G", "R"] => (Channel::Color, &["R", "G", "B", "A"]),
        ["B", "G", "R"] => (Channel::Normal, &["R", "G", "B"]),
        ["Y"] => (Channel::Height, &["Y"]),
        _ => bail!("{}: channels {names:?} are not a bake's", opened[0].path.display()),
    };
    struct Loaded {
        index: usize,
        texels: Vec<Texel>,
    }
    let loaded = std::sync::Mutex::new(Loaded { index: usize::MAX, texels: Vec::new() });
    let failed = std::sync::Mutex::new(None);
    let map = crate::write::ExrMap::new(width, height, channel, None);
    let row = |rows: std::ops::Range<usize>| -> Result<crate::write::ExrBand> {
        let y = rows.start;
        let index = opened.iter().position(|o| (o.piece.start..o.piece.end).contains(&y)).unwrap_or(0);
        let piece = &opened[index];
        let mut cache = loaded.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        if cache.index != index {
            cache.index = index;
            cache.texels = match read_exr_texels(&piece.path, order) {
                Ok(texels) => texels,
                Err(e) => {
                    *failed.lock().unwrap_or_else(std::sync::PoisonError::into_inner) = Some(e);
                    vec![([0.0; 4], false); width * (piece.piece.end - piece.piece.start)]
                }
            };
        }
        let start = (y - piece.piece.start) * width;
        map.compress(y, &cache.texels[start..start + width * rows.len()])
    };
    let pending = map.write_pending(out, 1, &row)?;
    if let Some(e) = failed.into_inner().unwrap_or_else(std::sync::PoisonError::into_inner) {
        return Err(e);
    }
    pending.commit().with_context(|| format!("{}: cannot replace", out.display()))
}

/// The pixels of an EXR piece as texels, channels in `order`.
fn read_exr_texels(path: &Path, order: &[&str]) -> Result<Vec<crate::Texel>> {
    let image = exr::prelude::read_first_flat_layer_from_file(path)
        .map_err(|e| anyhow::anyhow!("{}: cannot decode ({e})", path.display()))?;
    let channels = &image.layer_data.channel_data.list;
    let n = image.layer_data.size.area();
    let mut texels = vec![([0.0f32, 0.0, 0.0, 1.0], true); n];
    for (k, name) in order.iter().enumerate() {
        let channel = channels
            .iter()
            .find(|c| c.name.to_string() == *name)
            .ok_or_else(|| anyhow::anyhow!("{}: no channel {name}", path.display()))?;
        let exr::prelude::FlatSamples::F32(samples) = &channel.sample_data else {
            bail!("{}: channel {name} is not 32-bit float, not a bake's", path.display());
        };
        for (t, &v) in texels.iter_mut().zip(samples) {
            t.0[k] = v;
        }
    }
    Ok(texels)
}
