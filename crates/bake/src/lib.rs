//! Baking Patina presets into 2D image maps (PNG 8/16-bit, OpenEXR float)
//! through a UV mapping: sphere, cylinder, plane or a mesh's own UVs. The
//! `bake` binary is a thin command line over [`cli::run`]; the previewer's
//! export calls [`bake_to_file`] directly.
//!
//! Maps are streamed: bands of rows are baked in parallel and written as
//! they finish, so memory stays bounded for any size, mesh bakes included
//! (their island margins are grown band by band from a few extra rows).

pub mod cli;
pub mod gltf;
pub mod gltf_specular;
pub mod mesh;
pub mod obj;
pub mod shapes;
mod spec;
pub mod stitch;
pub mod variants;
pub mod write;

use std::ops::Range;
use std::path::Path;
use std::sync::{Mutex, mpsc};

use anyhow::{Context, Result};
use texcore::PreparedMaterial;
use texcore::glam::Vec2;

use texcore::file::PendingFile;

use crate::write::{ExrBand, ExrMap, Format, PngStream, png_row_into};

pub use crate::spec::{BakeSpec, Channel, Filter, Green, Mapping, MappingKind, NormalSpace, Texel};

/// Where and how a map is written.
pub struct Output<'a> {
    /// The file.
    pub path: &'a Path,
    /// PNG or EXR.
    pub format: Format,
    /// PNG bits per sample (8 or 16).
    pub bits: u8,
    /// Island margin for mesh bakes, in texels.
    pub margin: usize,
}

/// Watches a bake: told as rows finish, asked between bands whether to
/// stop. `()` watches nothing.
pub trait BakeProgress: Sync {
    /// `rows` more rows are finished.
    fn rows_done(&self, rows: usize) {
        let _ = rows;
    }
    /// Whether the bake should stop (it then fails with [`Cancelled`] and
    /// writes nothing).
    fn cancelled(&self) -> bool {
        false
    }
}

impl BakeProgress for () {}

/// The error of a bake stopped through [`BakeProgress::cancelled`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Cancelled;

impl std::fmt::Display for Cancelled {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "cancelled; nothing was written")
    }
}

impl std::error::Error for Cancelled {}

/// Rows baked and written at a time when streaming.
pub const BAND: usize = 64;

/// One map of a material set: the channel and the file it goes to.
#[derive(Clone, Copy, Debug)]
pub struct MapFile<'a> {
    /// The file.
    pub path: &'a Path,
    /// What it stores.
    pub channel: Channel,
    /// PNG or EXR.
    pub format: Format,
    /// PNG bits per sample (8 or 16).
    pub bits: u8,
}

/// Bakes rows `rows` of `spec` and writes them to `out` atomically,
/// telling `progress` as bands finish and stopping when it asks.
///
/// # Errors
/// When the file cannot be written, or the bake was cancelled
/// ([`Cancelled`]); nothing is left behind then.
pub fn bake_to_file(
    material: &PreparedMaterial,
    spec: &BakeSpec,
    rows: Range<usize>,
    out: &Output<'_>,
    progress: &dyn BakeProgress,
) -> Result<()> {
    let map = MapFile { path: out.path, channel: spec.channel, format: out.format, bits: out.bits };
    bake_set_to_files(material, spec, rows, &[map], out.margin, progress)
}

/// The material prepared at `time` for baking through `mapping`, and for
/// the tile mapping how its figures were snapped to a whole number per
/// tile (see [`texcore::Material::prepare_tiled_at`]).
#[must_use]
pub fn prepare_for(material: &texcore::Material, mapping: &Mapping, time: f32) -> (PreparedMaterial, Vec<String>) {
    match mapping {
        Mapping::Tile => material.prepare_tiled_at(time, texcore::tile::SIDE),
        _ => (material.prepare_at(time), Vec::new()),
    }
}

/// The largest margin that can matter on a map: beyond it every texel an
/// island can reach is covered.
fn useful_margin(spec: &BakeSpec, margin: usize) -> usize {
    margin.min(spec.width.max(spec.height))
}

/// Bakes rows `rows` of every map of `maps` from one evaluation of the
/// material per subsample (`spec.channel` is not used), streaming each to
/// its file: PNGs row by row here, each EXR on a thread of its own fed a
/// band at a time. The files replace their targets only when every map is
/// complete.
///
/// # Errors
/// When a file cannot be written, or the bake was cancelled ([`Cancelled`]);
/// no map is replaced then and no temporary file is left.
pub fn bake_set_to_files(
    material: &PreparedMaterial,
    spec: &BakeSpec,
    rows: Range<usize>,
    maps: &[MapFile<'_>],
    margin: usize,
    progress: &dyn BakeProgress,
) -> Result<()> {
    let channels: Vec<Channel> = maps.iter().map(|m| m.channel).collect();
    let margin = useful_margin(spec, margin);
    let (width, band_height) = (spec.width, rows.len());
    // Mesh bands bake `margin` extra rows on each side for the dilation;
    // taller bands keep that overhead small.
    let rows_per_band = if matches!(spec.mapping, Mapping::Mesh(_)) { BAND.max(4 * margin) } else { BAND };
    // PNG files are opened here, so that a folder that cannot be written
    // fails before any baking.
    let mut pngs: Vec<Option<PngStream>> = Vec::new();
    // A band of a larger map says which, for `stitch`.
    let piece =
        (rows.len() < spec.height).then_some(write::Piece { start: rows.start, end: rows.end, height: spec.height });
    for m in maps {
        pngs.push(match m.format {
            Format::Png => {
                let layout = write::PngLayout {
                    width,
                    height: band_height,
                    gray: m.channel.components() == 1,
                    sixteen: m.bits == 16,
                    srgb: matches!(m.channel, Channel::Color | Channel::Emission),
                };
                Some(PngStream::create_as(m.path, layout, piece)?)
            }
            Format::Exr => None,
        });
    }
    let exrs: Vec<Option<ExrMap>> = maps
        .iter()
        .map(|m| (m.format == Format::Exr).then(|| ExrMap::new(width, band_height, m.channel, piece)))
        .collect();
    std::thread::scope(|scope| -> Result<()> {
        // Each EXR is written on a thread of its own, fed its compressed
        // lines a band at a time.
        let mut feeds = Vec::new();
        let mut writers = Vec::new();
        for (m, exr) in maps.iter().zip(&exrs) {
            let Some(exr) = exr else {
                feeds.push(None);
                continue;
            };
            let (feed, bands) = mpsc::sync_channel::<ExrBand>(1);
            feeds.push(Some(feed));
            writers.push(scope.spawn(move || -> Result<PendingFile> {
                // The writer asks for bands in row order, as they are
                // sent; once the sender is gone (a failed or cancelled
                // bake) it stops and the file is discarded.
                let bands = Mutex::new(bands);
                let band = |_: Range<usize>| -> Result<ExrBand> {
                    let next = bands.lock().unwrap_or_else(std::sync::PoisonError::into_inner).recv();
                    next.map_err(|_| Cancelled.into())
                };
                exr.write_pending(m.path, rows_per_band, &band)
            }));
        }
        // Bands are encoded in the bake's own thread pool while the next
        // band bakes (threads of their own, one per map, took cores from
        // the bake on small machines): PNG rows straight into their
        // streams, EXR lines compressed and handed to their writers. `encoded` counts the
        // rows in every map so far; `held` is the band baked but not yet
        // encoded (its first row, then a texel array per map).
        let mut encoded = 0;
        let mut held: Option<(usize, Vec<Vec<Texel>>)> = None;
        // The arrays of the band encoded last, baked into again.
        let mut spare: Vec<Vec<Texel>> = Vec::new();
        let mut cancelled = false;
        let mut failed = None;
        // Hands a band's EXR lines to their writers; false once one has
        // stopped (it reports its error when joined).
        let feed_exrs = |lines: Vec<Option<ExrBand>>| {
            let mut all_took = true;
            for (lines, feed) in lines.into_iter().zip(&feeds) {
                if let (Some(lines), Some(feed)) = (lines, feed) {
                    all_took &= feed.send(lines).is_ok();
                }
            }
            all_took
        };
        for start in (0..band_height).step_by(rows_per_band) {
            if progress.cancelled() {
                cancelled = true;
                break;
            }
            let end = (start + rows_per_band).min(band_height);
            let reuse = std::mem::take(&mut spare);
            let (band, written) = rayon::join(
                || finished_rows_into(material, spec, &channels, rows.start + start..rows.start + end, margin, reuse),
                || encode_bands(maps, &mut pngs, &exrs, rows.start, width, held.take()),
            );
            match written {
                Ok(band) => {
                    encoded += band.rows;
                    spare = band.arrays;
                    if !feed_exrs(band.exr_lines) {
                        break;
                    }
                }
                Err(e) => {
                    failed = Some(e);
                    break;
                }
            }
            progress.rows_done(end - start);
            held = Some((rows.start + start, band));
        }
        if failed.is_none() {
            match encode_bands(maps, &mut pngs, &exrs, rows.start, width, held.take()) {
                Ok(band) => {
                    encoded += band.rows;
                    feed_exrs(band.exr_lines);
                }
                Err(e) => failed = Some(e),
            }
        }
        drop(feeds);
        let mut pending = Vec::new();
        let mut errors: Vec<anyhow::Error> = failed.into_iter().collect();
        for (m, png) in maps.iter().zip(pngs.drain(..)) {
            let Some(png) = png else { continue };
            if encoded < band_height || !errors.is_empty() {
                errors.push(Cancelled.into());
                continue;
            }
            match png.finish_pending().with_context(|| format!("{}", m.path.display())) {
                Ok(file) => pending.push(file),
                Err(e) => errors.push(e),
            }
        }
        for writer in writers {
            match writer.join() {
                Ok(Ok(file)) => pending.push(file),
                Ok(Err(e)) => errors.push(e),
                Err(_) => errors.push(anyhow::anyhow!("a map writer failed")),
            }
        }
        if cancelled || progress.cancelled() {
            return Err(Cancelled.into());
        }
        // Writers cut short by another's failure report Cancelled; the
        // failure itself is the error to tell.
        if let Some(e) = errors.iter().position(|e| !e.is::<Cancelled>()).map(|i| errors.swap_remove(i)) {
            return Err(e);
        }
        if let Some(e) = errors.pop() {
            return Err(e);
        }
        for file in pending {
            file.commit().context("cannot replace the output")?;
        }
        Ok(())
    })
}

/// A band [`encode_bands`] has encoded.
struct EncodedBand {
    /// Its rows (0 without a band).
    rows: usize,
    /// Its texel arrays, for the next band to be baked into.
    arrays: Vec<Vec<Texel>>,
    /// Per map, an EXR's compressed lines (none for PNG maps).
    exr_lines: Vec<Option<ExrBand>>,
}

/// Encodes one baked band (its first row in the map, then one texel array
/// per map): PNG rows go into their streams, EXR maps get their lines
/// compressed for their writers; the maps in parallel. `first_row` is the
/// map's row where the files start (a band of a larger map starts later).
fn encode_bands(
    maps: &[MapFile<'_>],
    pngs: &mut [Option<PngStream>],
    exrs: &[Option<ExrMap>],
    first_row: usize,
    width: usize,
    band: Option<(usize, Vec<Vec<Texel>>)>,
) -> Result<EncodedBand> {
    use rayon::prelude::*;
    let Some((first, texels)) = band else {
        return Ok(EncodedBand { rows: 0, arrays: Vec::new(), exr_lines: Vec::new() });
    };
    let rows = texels.first().map_or(0, |t| t.len() / width.max(1));
    let exr_lines = pngs
        .par_iter_mut()
        .zip(exrs)
        .zip(&texels)
        .zip(maps)
        .map(|(((png, exr), texels), m)| -> Result<Option<ExrBand>> {
            if let Some(exr) = exr {
                return exr.compress(first - first_row, texels).map(Some);
            }
            let Some(png) = png else { return Ok(None) };
            let mut bytes = Vec::new();
            // A row at a time: one row's bytes stay in cache on their way
            // to the encoder, where a band's would be fresh megabytes.
            for (k, row) in texels.chunks(width.max(1)).enumerate() {
                bytes.clear();
                png_row_into(m.channel, m.bits, first + k, row, &mut bytes);
                png.write_rows(&bytes).with_context(|| format!("{}", m.path.display()))?;
            }
            Ok(None)
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(EncodedBand { rows, arrays: texels, exr_lines })
}

/// Rows `rows` of the finished map. Mesh maps grow their islands by
/// `margin` texels; the dilation of a row depends on the `margin` rows on
/// each side, so those are baked too and dropped after: any split into
/// bands or tiles gives exactly the whole-map result, in memory bounded by
/// the band. Rows past the map's last are left out.
#[must_use]
pub fn finished_rows(material: &PreparedMaterial, spec: &BakeSpec, rows: Range<usize>, margin: usize) -> Vec<Texel> {
    finished_rows_of(material, spec, &[spec.channel], rows, margin).pop().unwrap_or_default()
}

/// [`finished_rows`] of every channel of `channels`, from one evaluation
/// of the material per subsample.
#[must_use]
pub fn finished_rows_of(
    material: &PreparedMaterial,
    spec: &BakeSpec,
    channels: &[Channel],
    rows: Range<usize>,
    margin: usize,
) -> Vec<Vec<Texel>> {
    finished_rows_into(material, spec, channels, rows, margin, Vec::new())
}

/// [`finished_rows_of`] written into the arrays of an earlier band where
/// it can (see [`BakeSpec::rows_of_into`]).
fn finished_rows_into(
    material: &PreparedMaterial,
    spec: &BakeSpec,
    channels: &[Channel],
    rows: Range<usize>,
    margin: usize,
    reuse: Vec<Vec<Texel>>,
) -> Vec<Vec<Texel>> {
    let margin = useful_margin(spec, margin);
    let rows = rows.start.min(spec.height)..rows.end.min(spec.height);
    if !matches!(spec.mapping, Mapping::Mesh(_)) || margin == 0 {
        return spec.rows_of_into(material, channels, rows, reuse);
    }
    let baked = rows.start.saturating_sub(margin)..(rows.end + margin).min(spec.height);
    let keep = (rows.start - baked.start) * spec.width..(rows.end - baked.start) * spec.width;
    let sets = spec.rows_of(material, channels, baked.clone());
    let in_island: Vec<bool> = sets.first().map(|t| t[keep.clone()].iter().map(|t| t.1).collect()).unwrap_or_default();
    // Islands grow by `margin` texels, each new texel the mean of its
    // neighbours; the rows around the kept ones take part.
    let mut grown: Vec<Vec<Texel>> = sets
        .into_iter()
        .map(|texels| {
            let mut values: Vec<[f32; 4]> = texels.iter().map(|t| t.0).collect();
            let mut covered: Vec<bool> = texels.iter().map(|t| t.1).collect();
            mesh::dilate(&mut ArrayVec4(&mut values), &mut covered, spec.width, baked.len(), margin);
            values[keep.clone()].iter().copied().zip(covered[keep.clone()].iter().copied()).collect()
        })
        .collect();
    // Where the border the margin grew from is a seam, its texels show the
    // face across instead (the surface as it goes on); a texel's fill
    // depends on that texel alone, so bands and tiles agree.
    if let (Mapping::Mesh(mesh), Some(first)) = (&spec.mapping, grown.first()) {
        let fill = mesh.seam_fill(spec.width, spec.height, margin);
        let (mut at, mut points, mut uvs) = (Vec::new(), Vec::new(), Vec::new());
        for (i, (texel, &island)) in first.iter().zip(&in_island).enumerate() {
            let (x, y) = (i % spec.width, rows.start + i / spec.width);
            let centre = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            if texel.1
                && !island
                && let Some(sp) = fill.point(mesh, centre)
            {
                at.push(i);
                points.push(sp);
                uvs.push(centre / Vec2::new(spec.width as f32, spec.height as f32));
            }
        }
        for (set, values) in grown.iter_mut().zip(spec.texels_at(material, channels, &points, &uvs)) {
            for (&i, value) in at.iter().zip(values) {
                set[i].0 = value;
            }
        }
    }
    grown
}

/// `[f32; 4]` texels as the arithmetic `mesh::dilate` averages.
struct ArrayVec4<'a>(&'a mut Vec<[f32; 4]>);

impl std::ops::Deref for ArrayVec4<'_> {
    type Target = [Px];
    fn deref(&self) -> &[Px] {
        // SAFETY: Px is a transparent wrapper of [f32; 4].
        unsafe { std::slice::from_raw_parts(self.0.as_ptr().cast(), self.0.len()) }
    }
}

impl std::ops::DerefMut for ArrayVec4<'_> {
    fn deref_mut(&mut self) -> &mut [Px] {
        // SAFETY: as above.
        unsafe { std::slice::from_raw_parts_mut(self.0.as_mut_ptr().cast(), self.0.len()) }
    }
}

/// A texel value with the + and * the margin averaging needs.
#[derive(Clone, Copy, Default)]
#[repr(transparent)]
struct Px([f32; 4]);

impl std::ops::Add for Px {
    type Output = Px;
    fn add(self, o: Px) -> Px {
        Px([self.0[0] + o.0[0], self.0[1] + o.0[1], self.0[2] + o.0[2], self.0[3] + o.0[3]])
    }
}

impl std::ops::Mul<f32> for Px {
    type Output = Px;
    fn mul(self, s: f32) -> Px {
        Px(self.0.map(|c| c * s))
    }
}
