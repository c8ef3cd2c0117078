//! Writing maps: PNG (8 or 16 bit, streamed row by row, dithered when
//! quantizing to 8 bits) and OpenEXR (float), always into a temporary file
//! beside the target that is renamed over it only when complete.

use std::io::{BufWriter, Write};
use std::path::Path;

use anyhow::{Context, Result, bail};
use texcore::color::linear_to_srgb;
use texcore::file::PendingFile;

use crate::{Channel, Texel};

/// The file format, from the output's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// PNG.
    Png,
    /// OpenEXR.
    Exr,
}

impl Format {
    /// The format of `path`.
    ///
    /// # Errors
    /// When the extension is neither .png nor .exr.
    pub fn of(path: &Path) -> Result<Self> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("png") => Ok(Format::Png),
            Some("exr") => Ok(Format::Exr),
            _ => bail!("{}: the output must end in .png or .exr", path.display()),
        }
    }
}

/// PNG height maps store 0.5 + HEIGHT_SCALE · height (so ±0.05 world units
/// span the range); EXR stores the height itself.
pub const HEIGHT_SCALE: f32 = 10.0;

/// Intervals of the linear → sRGB table 8-bit maps encode through.
const SRGB_INTERVALS: usize = 4096;

/// Linear → sRGB for 8-bit maps: a table read linearly between entries
/// (within 1e-4 of the exact curve, a thirtieth of an 8-bit step; a `powf`
/// per component was the largest cost of writing a map).
fn srgb_8bit(v: f32) -> f32 {
    srgb_8bit_in(srgb_table(), v)
}

/// The table [`srgb_8bit`] reads: `SRGB_INTERVALS + 1` entries.
fn srgb_table() -> &'static [f32] {
    static TABLE: std::sync::OnceLock<Vec<f32>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| (0..=SRGB_INTERVALS).map(|i| linear_to_srgb(i as f32 / SRGB_INTERVALS as f32)).collect())
}

/// [`srgb_8bit`] from its table, fetched once by the caller.
#[inline(always)]
fn srgb_8bit_in(table: &[f32], v: f32) -> f32 {
    if v.is_nan() {
        return 0.0;
    }
    let x = v.clamp(0.0, 1.0) * SRGB_INTERVALS as f32;
    let i = (x as i32 as usize).min(SRGB_INTERVALS - 1);
    let t = x - i as f32;
    table[i] + t * (table[i + 1] - table[i])
}

/// [`srgb_8bit_in`] for a value about to be quantized by
/// [`quantize_unclamped`]: below 0 it reads past the curve's start instead
/// of clamping (and NaN stays NaN), which quantizing turns into the byte
/// clamping gives, 0; above 1 it reads the curve's end.
/// The same bytes in fewer instructions (a third of a color map's writing).
#[inline(always)]
fn srgb_8bit_unclamped(table: &[f32; SRGB_INTERVALS + 1], v: f32) -> f32 {
    let x = v * SRGB_INTERVALS as f32;
    // Not `min`, which would take NaN to the end of the curve.
    let x = if x > SRGB_INTERVALS as f32 { SRGB_INTERVALS as f32 } else { x };
    // Negative and NaN read interval 0 (`max` takes NaN to 0), large
    // values the last; with the index in range the conversion is one
    // instruction, where a saturating `as` compares per value.
    // SAFETY: `x.max(0.0)` is finite, within 0..=SRGB_INTERVALS.
    let whole: u32 = unsafe { x.max(0.0).to_int_unchecked() };
    let i = whole.min(SRGB_INTERVALS as u32 - 1) as usize;
    let t = x - i as f32;
    table[i] + t * (table[i + 1] - table[i])
}

/// The 8-bit level of `value` (0..1) dithered by `d`: the byte clamping to
/// 0..1 first gives. Clamped with `max` and `min` (`max` takes NaN to 0)
/// so the conversion is one vector instruction, where `as u8` saturates
/// with compares per value.
#[inline(always)]
#[allow(clippy::manual_clamp)] // clamp would pass NaN through
fn quantize_unclamped(value: f32, d: f32) -> u8 {
    let level = (value * 255.0 + 0.5 + d).max(0.0).min(255.0);
    // SAFETY: `level` is finite and within 0..=255.
    let level: i32 = unsafe { level.to_int_unchecked() };
    level as u8
}

/// A texel's components as PNG stores them, in 0..1 (`bits` 8 reads the
/// sRGB curve from its table).
fn png_components(channel: Channel, bits: u8, v: [f32; 4]) -> [f32; 3] {
    match channel {
        Channel::Color | Channel::Emission if bits == 8 => [srgb_8bit(v[0]), srgb_8bit(v[1]), srgb_8bit(v[2])],
        Channel::Color | Channel::Emission => [linear_to_srgb(v[0]), linear_to_srgb(v[1]), linear_to_srgb(v[2])],
        Channel::Normal => [v[0] * 0.5 + 0.5, v[1] * 0.5 + 0.5, v[2] * 0.5 + 0.5],
        Channel::Height => [0.5 + HEIGHT_SCALE * v[0], 0.0, 0.0],
        Channel::Opacity | Channel::Roughness | Channel::Specular => [v[0], 0.0, 0.0],
    }
}

/// Deterministic dither hash of texel `x` of the row whose hash is `row`
/// ([`row_hash`]): Wellons' lowbias32, 32-bit so a row of them is one
/// vector loop.
#[inline(always)]
fn dither_hash(x: u32, row: u32) -> u32 {
    let mut h = x.wrapping_mul(0x9e37_79b9) ^ row;
    h ^= h >> 16;
    h = h.wrapping_mul(0x7feb_352d);
    h ^= h >> 15;
    h = h.wrapping_mul(0x846c_a68b);
    h ^ (h >> 16)
}

/// Component `k` (0 to 2) of the dither a texel's hash `h` gives: a
/// 10-bit field as an offset in (−0.5, 0.5) of one quantization step,
/// centred (field + ½ over 1024, less ½).
#[inline(always)]
fn dither_of(h: u32, k: usize) -> f32 {
    ((h >> (11 * k)) & 0x3ff) as f32 * (1.0 / 1024.0) + (0.5 / 1024.0 - 0.5)
}

/// The three dither offsets of texel `x` of the row whose hash is `row`.
#[cfg(test)]
fn dither(x: u32, row: u32) -> [f32; 3] {
    let h = dither_hash(x, row);
    [dither_of(h, 0), dither_of(h, 1), dither_of(h, 2)]
}

/// The part of the dither hash that row `y` shares.
fn row_hash(y: usize) -> u32 {
    (y as u32).wrapping_mul(0xc2b2_ae35) ^ ((y as u64 >> 32) as u32)
}

/// Encodes one row of texels (row `y` of the image) for PNG.
#[must_use]
pub fn png_row(channel: Channel, bits: u8, y: usize, texels: &[Texel]) -> Vec<u8> {
    let mut out = Vec::new();
    png_row_into(channel, bits, y, texels, &mut out);
    out
}

/// [`png_row`], appended to `out`.
pub fn png_row_into(channel: Channel, bits: u8, y: usize, texels: &[Texel], out: &mut Vec<u8>) {
    let comps = channel.components();
    if bits == 16 {
        for (v, _) in texels {
            for &value in png_components(channel, bits, *v).iter().take(comps) {
                out.extend_from_slice(&((value.clamp(0.0, 1.0) * 65535.0 + 0.5) as u16).to_be_bytes());
            }
        }
        return;
    }
    let start = out.len();
    out.resize(start + texels.len() * comps, 0);
    let bytes = &mut out[start..];
    #[cfg(target_arch = "x86_64")]
    if matches!(texcore::simd_level(), texcore::SimdLevel::Avx2 | texcore::SimdLevel::Avx512) {
        // SAFETY: the level is reported only on processors with AVX2.
        unsafe { quantize_row_avx2(channel, y, texels, bytes) };
        return;
    }
    quantize_row(channel, y, texels, bytes);
}

/// [`quantize_row`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn quantize_row_avx2(channel: Channel, y: usize, texels: &[Texel], bytes: &mut [u8]) {
    quantize_row(channel, y, texels, bytes);
}

/// Texels [`quantize_row`] takes at a time: its buffers stay on the stack.
const QUANTIZE_TEXELS: usize = 64;

/// Row `y` of 8-bit texels into `bytes` (`components` per texel). A chunk
/// at a time: the stored values (one loop per channel, so nothing is
/// matched per texel), the dither hashes, then value plus dither to bytes
/// as one flat loop, which vectorizes. Every instruction set gives the
/// same bytes (no fused multiply-adds).
#[inline(always)]
fn quantize_row(channel: Channel, y: usize, texels: &[Texel], bytes: &mut [u8]) {
    let comps = channel.components();
    let row = row_hash(y);
    let table: &[f32; SRGB_INTERVALS + 1] = srgb_table().try_into().expect("the table's length");
    let mut values = [0.0f32; 3 * QUANTIZE_TEXELS];
    let mut dithers = [0.0f32; 3 * QUANTIZE_TEXELS];
    let mut hashes = [0u32; QUANTIZE_TEXELS];
    for (c, (chunk, out)) in texels.chunks(QUANTIZE_TEXELS).zip(bytes.chunks_mut(QUANTIZE_TEXELS * comps)).enumerate() {
        let n = chunk.len() * comps;
        let (values, dithers, hashes) = (&mut values[..n], &mut dithers[..n], &mut hashes[..chunk.len()]);
        match channel {
            Channel::Color | Channel::Emission => {
                for ((v, _), stored) in chunk.iter().zip(values.chunks_exact_mut(3)) {
                    for k in 0..3 {
                        stored[k] = srgb_8bit_unclamped(table, v[k]);
                    }
                }
            }
            Channel::Normal => {
                for ((v, _), stored) in chunk.iter().zip(values.chunks_exact_mut(3)) {
                    for k in 0..3 {
                        stored[k] = v[k] * 0.5 + 0.5;
                    }
                }
            }
            Channel::Height => {
                for ((v, _), stored) in chunk.iter().zip(values.iter_mut()) {
                    *stored = 0.5 + HEIGHT_SCALE * v[0];
                }
            }
            Channel::Opacity | Channel::Roughness | Channel::Specular => {
                for ((v, _), stored) in chunk.iter().zip(values.iter_mut()) {
                    *stored = v[0];
                }
            }
        }
        let first = (c * QUANTIZE_TEXELS) as u32;
        for (t, h) in hashes.iter_mut().enumerate() {
            *h = dither_hash(first + t as u32, row);
        }
        if comps == 3 {
            for (&h, d) in hashes.iter().zip(dithers.chunks_exact_mut(3)) {
                for (k, d) in d.iter_mut().enumerate() {
                    *d = dither_of(h, k);
                }
            }
        } else {
            for (&h, d) in hashes.iter().zip(dithers.iter_mut()) {
                *d = dither_of(h, 0);
            }
        }
        for ((b, &v), &d) in out.iter_mut().zip(values.iter()).zip(dithers.iter()) {
            *b = quantize_unclamped(v, d);
        }
    }
}

/// A PNG being written row by row into a temporary file.
pub struct PngStream {
    writer: png::StreamWriter<'static, std::fs::File>,
    tmp: PendingFile,
}

/// Opens a temporary file beside `path` (so the final rename is atomic and
/// the finished file gets the user's usual mode).
fn temp_beside(path: &Path) -> Result<PendingFile> {
    PendingFile::create(path).with_context(|| format!("{}: cannot write there", path.display()))
}

impl PngStream {
    /// Starts a PNG of `width` × `height` for `channel` at `bits` per sample.
    ///
    /// # Errors
    /// When the temporary file cannot be created or the header written.
    pub fn create(path: &Path, width: usize, height: usize, channel: Channel, bits: u8) -> Result<Self> {
        let layout = PngLayout {
            width,
            height,
            gray: channel.components() == 1,
            sixteen: bits == 16,
            srgb: matches!(channel, Channel::Color | Channel::Emission),
        };
        Self::create_as(path, layout, None)
    }

    /// Starts a PNG of `layout`, with `piece` (rows A..B of a map H rows
    /// tall) recorded in a text chunk when it is a band of a larger map,
    /// for `stitch`.
    ///
    /// # Errors
    /// When the temporary file cannot be created or the header written.
    pub fn create_as(path: &Path, layout: PngLayout, piece: Option<Piece>) -> Result<Self> {
        let tmp = temp_beside(path)?;
        // A second handle writes; `tmp` keeps the name for the final rename.
        let file = tmp.reopen().with_context(|| format!("{}: cannot write there", path.display()))?;
        let mut encoder = png::Encoder::new(file, layout.width as u32, layout.height as u32);
        encoder.set_color(if layout.gray { png::ColorType::Grayscale } else { png::ColorType::Rgb });
        encoder.set_depth(if layout.sixteen { png::BitDepth::Sixteen } else { png::BitDepth::Eight });
        // Fast deflate: baking, not compression, should be the cost of a bake.
        encoder.set_compression(png::Compression::Fast);
        if layout.srgb {
            encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        }
        if let Some(piece) = piece {
            encoder.add_text_chunk(PIECE_KEYWORD.into(), piece.to_string()).context("writing the piece's rows")?;
        }
        let writer = encoder.write_header().context("writing the PNG header")?;
        let writer = writer.into_stream_writer().context("starting the PNG stream")?;
        Ok(Self { writer, tmp })
    }

    /// Appends encoded rows.
    ///
    /// # Errors
    /// On a write error.
    pub fn write_rows(&mut self, bytes: &[u8]) -> Result<()> {
        self.writer.write_all(bytes).context("writing PNG rows")
    }

    /// Finishes the file and renames it over its target.
    ///
    /// # Errors
    /// On a write or rename error; the target is then untouched.
    pub fn finish(self) -> Result<()> {
        self.finish_pending()?.commit().context("cannot replace the output")?;
        Ok(())
    }

    /// Finishes the file, leaving it beside its target to be committed
    /// (with the other maps of a set, once all are complete).
    ///
    /// # Errors
    /// On a write error.
    pub fn finish_pending(self) -> Result<PendingFile> {
        self.writer.finish().context("finishing the PNG")?;
        Ok(self.tmp)
    }
}

/// How a PNG map is laid out: what `stitch` must match to write the bytes
/// a whole bake writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PngLayout {
    /// Pixels per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// One gray sample a pixel (else RGB).
    pub gray: bool,
    /// 16 bits a sample (else 8).
    pub sixteen: bool,
    /// Marked sRGB (color and emission maps).
    pub srgb: bool,
}

/// The PNG text keyword naming which rows of the whole map a piece holds.
pub const PIECE_KEYWORD: &str = "patina-piece";

/// Rows `start..end` of a map `height` rows tall: a band baked with
/// `--tile`, which `stitch` puts in its place.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Piece {
    /// First row.
    pub start: usize,
    /// One past the last row.
    pub end: usize,
    /// Rows of the whole map.
    pub height: usize,
}

impl std::fmt::Display for Piece {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "rows {}..{} of {}", self.start, self.end, self.height)
    }
}

impl std::str::FromStr for Piece {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("{s:?} is not \"rows A..B of H\"");
        let rest = s.strip_prefix("rows ").ok_or_else(bad)?;
        let (range, height) = rest.split_once(" of ").ok_or_else(bad)?;
        let (a, b) = range.split_once("..").ok_or_else(bad)?;
        let n = |t: &str| t.parse::<usize>().map_err(|_| bad());
        let piece = Piece { start: n(a)?, end: n(b)?, height: n(height)? };
        if piece.start >= piece.end || piece.end > piece.height {
            return Err(bad());
        }
        Ok(piece)
    }
}

/// The channels of `channel`'s EXR in the order the file stores them (by
/// name), each with the texel component it holds: R, G, B, A for color;
/// R, G, B for normal and emission; a single Y for height, opacity,
/// roughness and specular.
fn exr_channels(channel: Channel) -> &'static [(&'static str, usize)] {
    match channel {
        Channel::Color => &[("A", 3), ("B", 2), ("G", 1), ("R", 0)],
        Channel::Normal | Channel::Emission => &[("B", 2), ("G", 1), ("R", 0)],
        Channel::Height | Channel::Opacity | Channel::Roughness | Channel::Specular => &[("Y", 0)],
    }
}

/// An OpenEXR float map being written: its layout (size, the channel's
/// layout, a band's piece) and the compression of its lines, so that
/// bands can be compressed where the texels are (the bake's thread pool)
/// and only written in order where the file is. The file holds
/// RLE-compressed scan lines: lossless, and cheap on the constant maps a
/// set often has.
pub struct ExrMap {
    headers: exr::meta::Headers,
    channel: Channel,
    width: usize,
    height: usize,
}

/// A band of an [`ExrMap`], compressed: each of its lines' row and chunk.
pub struct ExrBand(Vec<(usize, exr::block::chunk::Chunk)>);

impl ExrMap {
    /// A map of `width` × `height` texels of `channel`; a band of a larger
    /// map records its `piece` in a text attribute (as PNG bands do), for
    /// `stitch`.
    #[must_use]
    pub fn new(width: usize, height: usize, channel: Channel, piece: Option<Piece>) -> ExrMap {
        use exr::compression::Compression;
        use exr::meta::BlockDescription;
        use exr::meta::attribute::{AttributeValue, ChannelDescription, LineOrder, SampleType, Text};
        use exr::meta::header::{Header, LayerAttributes};
        use exr::prelude::SmallVec;

        let mut attributes = LayerAttributes::default();
        if let Some(piece) = piece {
            attributes
                .other
                .insert(Text::from(PIECE_KEYWORD), AttributeValue::Text(Text::from(piece.to_string().as_str())));
        }
        let channels = exr_channels(channel)
            .iter()
            .map(|&(name, _)| ChannelDescription::named(name, SampleType::F32))
            .collect::<SmallVec<_>>();
        let header = Header::new(Text::default(), (width, height), channels)
            .with_encoding(Compression::RLE, BlockDescription::ScanLines, LineOrder::Increasing)
            .with_attributes(attributes);
        ExrMap { headers: SmallVec::from_vec(vec![header]), channel, width, height }
    }

    /// Compresses whole rows of texels, the first of them row `first`:
    /// each line's samples channel after channel (R, G, B, A for color; R,
    /// G, B for normal and emission; a single Y for height, opacity and
    /// roughness), one RLE block per line.
    ///
    /// # Errors
    /// When the rows are not whole or fall outside the map.
    pub fn compress(&self, first: usize, texels: &[Texel]) -> Result<ExrBand> {
        use exr::block::{BlockIndex, UncompressedBlock};
        use exr::prelude::Vec2;
        let width = self.width.max(1);
        let rows = texels.len() / width;
        if !texels.len().is_multiple_of(width) || first + rows > self.height {
            bail!("EXR rows {first}..{} of a {}-row map, {} texels wide", first + rows, self.height, self.width);
        }
        let mut line = Vec::with_capacity(exr_channels(self.channel).len() * 4 * width);
        let mut chunks = Vec::with_capacity(rows);
        for (k, row) in texels.chunks_exact(width).enumerate() {
            line.clear();
            for &(_, component) in exr_channels(self.channel) {
                line.extend(row.iter().flat_map(|t| t.0[component].to_ne_bytes()));
            }
            let block = UncompressedBlock {
                index: BlockIndex {
                    layer: 0,
                    pixel_position: Vec2(0, first + k),
                    pixel_size: Vec2(self.width, 1),
                    level: Vec2(0, 0),
                },
                data: line.clone(),
            };
            let chunk = block.compress_to_chunk(&self.headers).map_err(|e| anyhow::anyhow!("compressing EXR: {e}"))?;
            chunks.push((first + k, chunk));
        }
        Ok(ExrBand(chunks))
    }

    /// Writes the map from `band(rows)`, the compressed bands of rows
    /// `rows_per_band` at a time, in row order: only the current band is
    /// held, so memory stays bounded at any size. The complete file waits
    /// beside `path`, to be committed with the other maps of its bake.
    ///
    /// # Errors
    /// On a write error, the first error `band` gives, or a band that does
    /// not hold the rows asked for; the target is untouched.
    pub fn write_pending(
        &self,
        path: &Path,
        rows_per_band: usize,
        band: &(dyn Fn(std::ops::Range<usize>) -> Result<ExrBand> + Sync),
    ) -> Result<PendingFile> {
        use exr::block::writer::ChunksWriter;
        let mut pending = temp_beside(path)?;
        let mut out = BufWriter::new(pending.file());
        let rows_per_band = rows_per_band.max(1);
        let mut failed = None;
        let result = exr::block::write(&mut out, self.headers.clone(), true, |_, chunks| {
            for start in (0..self.height).step_by(rows_per_band) {
                let rows = start..(start + rows_per_band).min(self.height);
                let lines = match band(rows.clone()) {
                    Ok(ExrBand(lines)) if lines.iter().map(|(y, _)| *y).eq(rows.clone()) => lines,
                    Ok(_) => {
                        failed = Some(anyhow::anyhow!("EXR band {rows:?} does not hold those rows"));
                        return Err(exr::error::Error::Aborted);
                    }
                    Err(e) => {
                        failed = Some(e);
                        return Err(exr::error::Error::Aborted);
                    }
                };
                for (y, chunk) in lines {
                    chunks.write_chunk(y, chunk)?;
                }
            }
            Ok(())
        });
        if let Some(e) = failed {
            return Err(e);
        }
        result.map_err(|e| anyhow::anyhow!("writing EXR: {e}"))?;
        out.flush().context("flushing the EXR")?;
        drop(out);
        Ok(pending)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exr_maps_read_back_exactly_in_every_layout() {
        // Every channel layout, odd sizes and bands that do not divide the
        // height, values of every kind (a constant run, noise, negatives):
        // the file reads back bit for bit under the layout's channel names,
        // with a band's piece recorded.
        let (width, height) = (37, 23);
        let value = |i: usize, k: usize| if i < 40 { 0.25 } else { ((i * 7 + k * 13) % 101) as f32 / 17.0 - 2.5 };
        let texels: Vec<Texel> = (0..width * height).map(|i| ([0, 1, 2, 3].map(|k| value(i, k)), true)).collect();
        let dir = tempfile::tempdir().unwrap();
        for channel in Channel::ALL {
            let path = dir.path().join(format!("{}.exr", channel.name()));
            let piece = Piece { start: 5, end: 28, height: 40 };
            let map = ExrMap::new(width, height, channel, Some(piece));
            let band =
                |rows: std::ops::Range<usize>| map.compress(rows.start, &texels[rows.start * width..rows.end * width]);
            map.write_pending(&path, 10, &band).unwrap().commit().unwrap();
            let image = exr::prelude::read_first_flat_layer_from_file(&path).unwrap();
            let layer = &image.layer_data;
            assert_eq!((layer.size.x(), layer.size.y()), (width, height));
            let names: Vec<String> = layer.channel_data.list.iter().map(|c| c.name.to_string()).collect();
            let expected: Vec<&str> = exr_channels(channel).iter().map(|&(name, _)| name).collect();
            assert_eq!(names, expected, "{channel:?}");
            for (c, &(_, component)) in layer.channel_data.list.iter().zip(exr_channels(channel)) {
                let exr::prelude::FlatSamples::F32(samples) = &c.sample_data else { panic!("f32 samples") };
                for (i, (&read, t)) in samples.iter().zip(&texels).enumerate() {
                    assert_eq!(read.to_bits(), t.0[component].to_bits(), "{channel:?} {} texel {i}", c.name);
                }
            }
            let recorded = layer.attributes.other.get(&exr::meta::attribute::Text::from(PIECE_KEYWORD));
            assert!(
                matches!(recorded, Some(exr::meta::attribute::AttributeValue::Text(t)) if t.to_string() == piece.to_string())
            );
        }
        // Rows that are not whole, past the map or not the band's are
        // errors, and nothing is written.
        let map = ExrMap::new(width, height, Channel::Height, None);
        assert!(map.compress(0, &texels[..width + 1]).is_err());
        assert!(map.compress(height - 1, &texels[..2 * width]).is_err());
        let path = dir.path().join("wrong.exr");
        let wrong = |rows: std::ops::Range<usize>| map.compress(rows.start + 1, &texels[..rows.len() * width]);
        assert!(map.write_pending(&path, 10, &wrong).is_err());
        let failing = |_: std::ops::Range<usize>| -> Result<ExrBand> { bail!("no texels") };
        assert_eq!(map.write_pending(&path, 10, &failing).err().map(|e| e.to_string()).as_deref(), Some("no texels"));
        assert!(!path.exists());
    }

    #[test]
    fn dithered_8_bit_rows_average_to_the_value() {
        // A value between two 8-bit levels comes out as a mix of both whose
        // mean is the value, in every component, with the dither centred.
        for value in [0.2, 0.50123, 0.8] {
            let texels = vec![([value, value, value, 1.0], true); 4096];
            for channel in [Channel::Normal, Channel::Roughness] {
                let bytes = png_row(channel, 8, 7, &texels);
                let comps = channel.components();
                for k in 0..comps {
                    let mean = bytes.iter().skip(k).step_by(comps).map(|&b| f64::from(b)).sum::<f64>() / 4096.0;
                    let stored = if channel == Channel::Normal { value * 0.5 + 0.5 } else { value };
                    assert!((mean - f64::from(stored) * 255.0).abs() < 0.2, "{channel:?} {k}: {mean}");
                }
            }
        }
        let all: Vec<f32> = (0..10_000).flat_map(|x| dither(x, row_hash(3))).collect();
        assert!(all.iter().all(|d| (-0.5..0.5).contains(d)));
        assert!((all.iter().sum::<f32>() / all.len() as f32).abs() < 0.01);
    }

    #[test]
    fn unclamped_quantizing_gives_the_clamped_bytes() {
        // The byte the map used to store: clamp, read the table, clamp,
        // round with the dither.
        let clamped = |v: f32, d: f32, srgb: bool| {
            let value = if srgb { srgb_8bit(v) } else { v };
            (value.clamp(0.0, 1.0) * 255.0 + 0.5 + d).clamp(0.0, 255.0) as u8
        };
        let table: &[f32; SRGB_INTERVALS + 1] = srgb_table().try_into().unwrap();
        let specials =
            [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, -1e30, -1.0, -1e-9, 0.0, 1.0, 1.0 + 1e-7, 2.0, 1e30];
        let sweep = (-2000..=22_000).map(|i| i as f32 / 20_000.0);
        for v in specials.into_iter().chain(sweep) {
            for d in [-0.5, -0.25, 0.0, 0.2, 0.499_999_9] {
                assert_eq!(quantize_unclamped(srgb_8bit_unclamped(table, v), d), clamped(v, d, true), "sRGB {v} {d}");
                assert_eq!(quantize_unclamped(v, d), clamped(v, d, false), "{v} {d}");
            }
        }
    }

    #[test]
    fn every_instruction_set_quantizes_to_the_same_bytes() {
        // Values across and past 0..1, NaN and infinities, in rows long
        // enough for several chunks and a partial one.
        let specials = [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, -1e30, -1e-9, 0.0, 1.0, 2.0];
        let texels: Vec<Texel> = (0..1000)
            .map(|i| {
                let v = |k: u32| {
                    let h = dither_hash(i * 3 + k, 77);
                    if h.is_multiple_of(17) {
                        specials[(h >> 8) as usize % specials.len()]
                    } else {
                        (h >> 8) as f32 / 1.4e7 - 0.1
                    }
                };
                ([v(0), v(1), v(2), 1.0], true)
            })
            .collect();
        for channel in Channel::ALL {
            let comps = channel.components();
            let mut portable = vec![0; texels.len() * comps];
            quantize_row(channel, 5, &texels, &mut portable);
            let mut dispatched = Vec::new();
            png_row_into(channel, 8, 5, &texels, &mut dispatched);
            assert_eq!(portable, dispatched, "{channel:?}");
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx2") {
                let mut avx2 = vec![0; texels.len() * comps];
                // SAFETY: the processor has AVX2.
                unsafe { quantize_row_avx2(channel, 5, &texels, &mut avx2) };
                assert_eq!(portable, avx2, "{channel:?}");
            }
        }
    }

    #[test]
    fn the_8_bit_srgb_table_follows_the_curve() {
        let n = 200_000;
        let worst = (0..=n)
            .map(|i| {
                let v = i as f32 / n as f32;
                (srgb_8bit(v) - linear_to_srgb(v)).abs()
            })
            .fold(0.0, f32::max);
        assert!(worst < 1e-4, "off by {worst}");
        assert_eq!((srgb_8bit(-1.0), srgb_8bit(f32::NAN)), (0.0, 0.0));
        assert_eq!(srgb_8bit(2.0), linear_to_srgb(1.0), "clamped to white");
    }
}
