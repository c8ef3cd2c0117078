//! The texture glTF's `KHR_materials_specular` reads, derived from a baked
//! specular map.
//!
//! Patina's specular level s (0.5 is 4% reflectance head-on) reflects
//! F0 = 0.08 s head-on and rises toward grazing angles by min(1, 2 s):
//! F = F0 + (1 − F0) · min(1, 2 s) · (1 − cos)⁵. The extension reflects
//! F = w · (F0c + (1 − F0c)(1 − cos)⁵), with the weight w in the alpha of
//! `specularTexture` and F0c = 0.04 · `specularColorFactor` · the sRGB
//! color of `specularColorTexture`. One RGBA image read as both, with a
//! color factor of 2 (the extension allows factors above 1; it clamps
//! F0c to 1), gives back both curves:
//!
//! - alpha w = min(1, 2 s), the grazing weight;
//! - color c = max(½, s) (sRGB-encoded, as the extension decodes it).
//!
//! For s ≥ ½: w = 1 and F0c = 0.08 s, Patina's curve exactly. For s < ½:
//! w F0c = 2 s · 0.04 = 0.08 s head-on, and the grazing rise is
//! 2 s (1 − 0.04) against Patina's 2 s (1 − 0.08 s): within 4%.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use texcore::color::linear_to_srgb;
use texcore::file::PendingFile;

/// The color factor that lets the extension's 4% dielectric reach
/// Patina's 8% at specular 1.
pub const COLOR_FACTOR: f32 = 2.0;

/// Where the glTF specular texture of the specular map at `map` goes:
/// beside it, `NAME_gltf.png` for `NAME.png`.
#[must_use]
pub fn texture_path(map: &Path) -> PathBuf {
    let stem = map.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    map.with_file_name(format!("{stem}_gltf.png"))
}

/// The texture's (color, alpha) for specular level `s` in 0..1: the
/// linear color the sRGB color channels hold, and the linear alpha.
#[must_use]
pub fn encode(s: f32) -> (f32, f32) {
    let s = s.clamp(0.0, 1.0);
    (s.max(0.5), (2.0 * s).min(1.0))
}

/// Writes the texture for the gray PNG specular map at `map` beside its
/// target (see [`texture_path`]), row by row, in the map's bit depth; it
/// is committed with the glTF scene.
///
/// # Errors
/// When the map cannot be read or is not a gray PNG, or the texture
/// cannot be written.
pub fn write_pending(map: &Path) -> Result<PendingFile> {
    let file = std::fs::File::open(map).with_context(|| format!("{}: cannot read the specular map", map.display()))?;
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .with_context(|| format!("{}: not a PNG", map.display()))?;
    let info = reader.info();
    let (width, height, depth) = (info.width, info.height, info.bit_depth);
    if info.color_type != png::ColorType::Grayscale || !matches!(depth, png::BitDepth::Eight | png::BitDepth::Sixteen) {
        bail!("{}: the specular map is not an 8- or 16-bit gray PNG", map.display());
    }
    let target = texture_path(map);
    let pending = PendingFile::create(&target).with_context(|| format!("{}: cannot write there", target.display()))?;
    let out = pending.reopen().with_context(|| format!("{}: cannot write there", target.display()))?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(out), width, height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(depth);
    encoder.set_compression(png::Compression::Fast);
    encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
    let mut writer = encoder.write_header().context("writing the PNG header")?.into_stream_writer()?;
    let sixteen = depth == png::BitDepth::Sixteen;
    let max = if sixteen { 65535.0 } else { 255.0 };
    let quantize = |v: f32| (v.clamp(0.0, 1.0) * max + 0.5) as u16;
    let mut row_out = Vec::new();
    while let Some(row) = reader.next_row().with_context(|| format!("{}: a damaged PNG", map.display()))? {
        row_out.clear();
        let values: Box<dyn Iterator<Item = f32>> = if sixteen {
            Box::new(row.data().chunks_exact(2).map(|b| f32::from(u16::from_be_bytes([b[0], b[1]])) / max))
        } else {
            Box::new(row.data().iter().map(|&b| f32::from(b) / max))
        };
        for s in values {
            let (color, alpha) = encode(s);
            let c = quantize(linear_to_srgb(color));
            for v in [c, c, c, quantize(alpha)] {
                if sixteen {
                    row_out.extend_from_slice(&v.to_be_bytes());
                } else {
                    row_out.push(v as u8);
                }
            }
        }
        writer.write_all(&row_out).with_context(|| format!("writing {}", target.display()))?;
    }
    writer.finish().with_context(|| format!("finishing {}", target.display()))?;
    Ok(pending)
}

#[cfg(test)]
mod tests {
    use super::*;
    use texcore::render::{fresnel, reflectance};

    /// The extension's Fresnel for the texture of specular `s`.
    fn khr_fresnel(s: f32, cos: f32) -> f32 {
        let (color, weight) = encode(s);
        let f0 = (0.04 * COLOR_FACTOR * color).min(1.0);
        weight * (f0 + (1.0 - f0) * (1.0 - cos).powi(5))
    }

    #[test]
    fn the_texture_gives_back_patinas_fresnel() {
        for i in 0..=20 {
            let s = i as f32 / 20.0;
            let grazing = (2.0 * s).min(1.0);
            for cos in [1.0, 0.7, 0.3, 0.0] {
                let ours = fresnel(reflectance(s), grazing, cos);
                let theirs = khr_fresnel(s, cos);
                assert!((ours - theirs).abs() <= 0.04 * ours.max(1e-6) + 1e-6, "s {s}, cos {cos}: {ours} vs {theirs}");
                if s >= 0.5 {
                    assert!((ours - theirs).abs() < 1e-6, "exact from specular ½ up");
                }
            }
            assert!((khr_fresnel(s, 1.0) - reflectance(s)).abs() < 1e-6, "head-on, exactly 0.08 s");
        }
    }
}
