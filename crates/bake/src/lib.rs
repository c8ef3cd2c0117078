//! Baking Patina presets into 2D image maps (PNG 8/16-bit, OpenEXR float)
//! through a UV mapping: sphere, cylinder, plane or a mesh's own UVs. The
//! `bake` binary is a thin command line over [`cli::run`]; the previewer's
//! export calls [`bake_to_file`] directly.
//!
//! Maps are streamed: bands of rows are baked in parallel and written as
//! they finish, so memory stays bounded for any size, mesh bakes included
//! (their island margins are grown band by band from a few extra rows).

pub mod bake;
pub mod cli;
pub mod mapping;
pub mod mesh;
pub mod shapes;
pub mod write;

use std::ops::Range;
use std::path::Path;

use anyhow::Result;
use texcore::PreparedMaterial;

use crate::bake::{BakeSpec, Mapping, Texel};
use crate::write::{Format, PngStream, png_row, write_exr};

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
    let band_height = rows.len();
    // Mesh bands bake `margin` extra rows on each side for the dilation;
    // taller bands keep that overhead small.
    let rows_per_band = if matches!(spec.mapping, Mapping::Mesh(_)) { BAND.max(4 * out.margin) } else { BAND };
    // Rows `r` of the output image are rows `rows.start + r` of the map.
    let band = |r: Range<usize>| {
        // A cancelled bake bakes nothing more; the writer's error below
        // (or the check after it) discards the file.
        if progress.cancelled() {
            return vec![([0.0; 4], false); r.len() * spec.width];
        }
        let texels = finished_rows(material, spec, rows.start + r.start..rows.start + r.end, out.margin);
        progress.rows_done(r.len());
        texels
    };
    match out.format {
        Format::Exr => {
            write_exr(out.path, spec.width, band_height, spec.channel, rows_per_band, &band, &|| progress.cancelled())?;
        }
        Format::Png => {
            let mut png = PngStream::create(out.path, spec.width, band_height, spec.channel, out.bits)?;
            for start in (0..band_height).step_by(rows_per_band) {
                if progress.cancelled() {
                    return Err(Cancelled.into());
                }
                let end = (start + rows_per_band).min(band_height);
                let mut bytes = Vec::new();
                for (k, row) in band(start..end).chunks(spec.width).enumerate() {
                    bytes.extend(png_row(spec.channel, out.bits, rows.start + start + k, row));
                }
                png.write_rows(&bytes)?;
            }
            png.finish()?;
        }
    }
    Ok(())
}

/// Rows `rows` of the finished map. Mesh maps grow their islands by
/// `margin` texels; the dilation of a row depends on the `margin` rows on
/// each side, so those are baked too and dropped after: any split into
/// bands or tiles gives exactly the whole-map result, in memory bounded by
/// the band. Rows past the map's last are left out.
#[must_use]
pub fn finished_rows(material: &PreparedMaterial, spec: &BakeSpec, rows: Range<usize>, margin: usize) -> Vec<Texel> {
    let rows = rows.start.min(spec.height)..rows.end.min(spec.height);
    if !matches!(spec.mapping, Mapping::Mesh(_)) || margin == 0 {
        return spec.rows(material, rows);
    }
    let baked = rows.start.saturating_sub(margin)..(rows.end + margin).min(spec.height);
    let texels = spec.rows(material, baked.clone());
    let mut values: Vec<[f32; 4]> = texels.iter().map(|t| t.0).collect();
    let mut covered: Vec<bool> = texels.iter().map(|t| t.1).collect();
    mesh::dilate(&mut ArrayVec4(&mut values), &mut covered, spec.width, baked.len(), margin);
    let keep = (rows.start - baked.start) * spec.width..(rows.end - baked.start) * spec.width;
    values[keep.clone()].iter().copied().zip(covered[keep].iter().copied()).collect()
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
