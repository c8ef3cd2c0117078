//! Pictures for image maps: read once through the `image` crate (PNG, JPEG
//! or EXR), turned into linear RGBA, and kept with their mip levels, each a
//! 2×2 box-filtered half of the one above. A lookup blends bilinear samples
//! of the two levels around the footprint (trilinear filtering), so a
//! picture seen from far away shows its average, as the procedural
//! textures do.
//!
//! ```
//! use texcore::glam::{Vec2, Vec4};
//! use texcore::picture::{Picture, Wrap};
//! let checker = Picture::from_pixels(2, 2, vec![Vec4::ONE, Vec4::ZERO, Vec4::ZERO, Vec4::ONE]);
//! // A texel centre at full resolution is that texel...
//! assert_eq!(checker.sample(Vec2::new(0.25, 0.25), 0.0, Wrap::Tile), Vec4::ONE);
//! // ...and a footprint of the whole picture is its mean.
//! assert_eq!(checker.sample(Vec2::new(0.25, 0.25), 2.0, Wrap::Tile), Vec4::splat(0.5));
//! ```

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::SystemTime;

use glam::{Vec2, Vec4};

use crate::color::srgb_to_linear;

/// The largest picture file read.
pub const MAX_FILE_BYTES: u64 = 256 << 20;
/// The largest side of a picture.
pub const MAX_SIDE: u32 = 16384;

/// Why a picture cannot be used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PictureError {
    /// The file cannot be read.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// A folder or a device, not a file.
    #[error("not a regular file")]
    NotAFile,
    /// Larger than [`MAX_FILE_BYTES`].
    #[error("larger than {} MiB", MAX_FILE_BYTES >> 20)]
    TooLarge,
    /// Empty, or a side longer than [`MAX_SIDE`].
    #[error("{width}×{height} pixels; a picture is 1 to {MAX_SIDE} pixels on each side")]
    Size {
        /// Its width in pixels.
        width: u32,
        /// Its height in pixels.
        height: u32,
    },
    /// Not a PNG, JPEG or EXR that decodes.
    #[error("{0}")]
    Decode(String),
    /// Another thread panicked while caching a picture.
    #[error("the picture cache is poisoned")]
    Poisoned,
}

crate::choice::choice! {
    /// What a lookup outside [0, 1)² sees.
    pub enum Wrap {
        /// The picture repeats.
        Tile = "tile",
        /// The edge texels extend.
        Clamp = "clamp",
    }
}

/// One mip level: linear RGBA, row 0 at the top.
struct Level {
    width: usize,
    height: usize,
    pixels: Vec<Vec4>,
}

impl Level {
    fn texel(&self, x: i64, y: i64, wrap: Wrap) -> Vec4 {
        let (w, h) = (self.width as i64, self.height as i64);
        let (x, y) = match wrap {
            Wrap::Tile => (x.rem_euclid(w), y.rem_euclid(h)),
            Wrap::Clamp => (x.clamp(0, w - 1), y.clamp(0, h - 1)),
        };
        self.pixels[(y * w + x) as usize]
    }

    /// Bilinear lookup at `uv` (texel centres at (i + ½) / size).
    fn bilinear(&self, uv: Vec2, wrap: Wrap) -> Vec4 {
        let p = uv * Vec2::new(self.width as f32, self.height as f32) - Vec2::splat(0.5);
        let base = p.floor();
        let f = p - base;
        let (x, y) = (base.x as i64, base.y as i64);
        let top = self.texel(x, y, wrap).lerp(self.texel(x + 1, y, wrap), f.x);
        let bottom = self.texel(x, y + 1, wrap).lerp(self.texel(x + 1, y + 1, wrap), f.x);
        top.lerp(bottom, f.y)
    }

    /// The level below: each texel the mean of (up to) 2×2 above it.
    fn half(&self) -> Level {
        let (w, h) = (self.width.div_ceil(2).max(1), self.height.div_ceil(2).max(1));
        let mut pixels = Vec::with_capacity(w * h);
        for y in 0..h {
            for x in 0..w {
                let (mut sum, mut n) = (Vec4::ZERO, 0.0);
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    let (sx, sy) = (2 * x + dx, 2 * y + dy);
                    if sx < self.width && sy < self.height {
                        sum += self.pixels[sy * self.width + sx];
                        n += 1.0;
                    }
                }
                pixels.push(sum / n);
            }
        }
        Level { width: w, height: h, pixels }
    }
}

/// A picture with its mip levels.
pub struct Picture {
    levels: Vec<Level>,
}

impl std::fmt::Debug for Picture {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Picture({}×{}, {} levels)", self.width(), self.height(), self.levels.len())
    }
}

impl Picture {
    /// A picture of `width` × `height` linear RGBA pixels, row 0 at the
    /// top.
    ///
    /// # Panics
    /// When `pixels` does not hold `width × height` pixels or a side is 0.
    #[must_use]
    pub fn from_pixels(width: usize, height: usize, pixels: Vec<Vec4>) -> Self {
        assert!(width > 0 && height > 0 && pixels.len() == width * height, "a {width}×{height} picture");
        let mut levels = vec![Level { width, height, pixels }];
        while levels.last().is_some_and(|l| l.width > 1 || l.height > 1) {
            let next = levels.last().map(Level::half).expect("a level");
            levels.push(next);
        }
        Self { levels }
    }

    /// Pixels per row at full resolution.
    #[must_use]
    pub fn width(&self) -> usize {
        self.levels[0].width
    }

    /// Rows at full resolution.
    #[must_use]
    pub fn height(&self) -> usize {
        self.levels[0].height
    }

    /// The picture at `uv` (u right, v down, 0 to 1 across it) seen by a
    /// footprint `footprint` full-resolution texels wide: bilinear in the
    /// two mip levels around it, blended by the fraction between them.
    #[must_use]
    pub fn sample(&self, uv: Vec2, footprint: f32, wrap: Wrap) -> Vec4 {
        let lod = if footprint > 1.0 { footprint.log2() } else { 0.0 };
        let last = self.levels.len() - 1;
        let lod = lod.clamp(0.0, last as f32);
        let (i, t) = (lod.floor() as usize, lod.fract());
        let a = self.levels[i].bilinear(uv, wrap);
        if t == 0.0 || i == last {
            return a;
        }
        a.lerp(self.levels[i + 1].bilinear(uv, wrap), t)
    }

    /// Reads the picture at `path` (cached while the file is unchanged).
    /// PNG and JPEG colors are sRGB and become linear; EXR is linear.
    ///
    /// # Errors
    /// A [`PictureError`] saying why the file cannot be used.
    pub fn load(path: &Path) -> Result<Arc<Picture>, PictureError> {
        type Cache = Mutex<HashMap<PathBuf, (SystemTime, u64, Arc<Picture>)>>;
        static CACHE: OnceLock<Cache> = OnceLock::new();
        let meta = std::fs::metadata(path)?;
        if !meta.is_file() {
            return Err(PictureError::NotAFile);
        }
        if meta.len() > MAX_FILE_BYTES {
            return Err(PictureError::TooLarge);
        }
        let stamp = (meta.modified().unwrap_or(SystemTime::UNIX_EPOCH), meta.len());
        let cache = CACHE.get_or_init(Cache::default);
        if let Some((m, len, p)) = cache.lock().map_err(|_| PictureError::Poisoned)?.get(path)
            && (*m, *len) == stamp
        {
            return Ok(p.clone());
        }
        let picture = Arc::new(read(path)?);
        cache
            .lock()
            .map_err(|_| PictureError::Poisoned)?
            .insert(path.to_path_buf(), (stamp.0, stamp.1, picture.clone()));
        Ok(picture)
    }
}

/// Decodes `path` into a picture.
fn read(path: &Path) -> Result<Picture, PictureError> {
    let decode = |e: image::ImageError| PictureError::Decode(e.to_string());
    let reader = image::ImageReader::open(path)?.with_guessed_format()?;
    let (width, height) = reader.into_dimensions().map_err(decode)?;
    if width == 0 || height == 0 || width > MAX_SIDE || height > MAX_SIDE {
        return Err(PictureError::Size { width, height });
    }
    let image = image::ImageReader::open(path)?.with_guessed_format()?.decode().map_err(decode)?;
    let linear = matches!(image, image::DynamicImage::ImageRgb32F(_) | image::DynamicImage::ImageRgba32F(_));
    let rgba = image.into_rgba32f();
    let (w, h) = (rgba.width() as usize, rgba.height() as usize);
    let pixels = rgba
        .pixels()
        .map(|p| {
            let [r, g, b, a] = p.0;
            let c = |v: f32| if linear { v } else { srgb_to_linear(v) };
            Vec4::new(c(r), c(g), c(b), a)
        })
        .collect();
    Ok(Picture::from_pixels(w, h, pixels))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp() -> Picture {
        Picture::from_pixels(4, 4, (0..16).map(|i| Vec4::splat(i as f32)).collect())
    }

    #[test]
    fn texel_centres_sample_their_texel_exactly() {
        let p = ramp();
        for y in 0..4 {
            for x in 0..4 {
                let uv = Vec2::new((x as f32 + 0.5) / 4.0, (y as f32 + 0.5) / 4.0);
                assert_eq!(p.sample(uv, 1.0, Wrap::Clamp), Vec4::splat((y * 4 + x) as f32));
            }
        }
        // Half way between two texels, their mean; tiling wraps around.
        assert_eq!(p.sample(Vec2::new(0.25, 0.125), 0.0, Wrap::Clamp), Vec4::splat(0.5));
        assert_eq!(p.sample(Vec2::new(1.0, 0.125), 0.0, Wrap::Tile), Vec4::splat(1.5), "between texels 3 and 0");
        assert_eq!(p.sample(Vec2::new(1.0, 0.125), 0.0, Wrap::Clamp), Vec4::splat(3.0));
    }

    #[test]
    fn mip_levels_hold_the_means_and_footprints_pick_them() {
        let p = ramp();
        assert_eq!(p.levels.len(), 3);
        // Level 1's first texel: the mean of 0, 1, 4, 5.
        assert_eq!(p.levels[1].pixels[0], Vec4::splat(2.5));
        assert_eq!(p.levels[2].pixels[0], Vec4::splat(7.5), "the last level is the mean of all");
        let uv = Vec2::new(0.125, 0.125);
        assert_eq!(p.sample(uv, 2.0, Wrap::Clamp), p.levels[1].bilinear(uv, Wrap::Clamp));
        // Between levels the two are blended.
        let between = p.sample(uv, 2f32.powf(1.5), Wrap::Clamp);
        let expected = p.levels[1].bilinear(uv, Wrap::Clamp).lerp(p.levels[2].bilinear(uv, Wrap::Clamp), 0.5);
        assert!((between - expected).abs().max_element() < 1e-5);
        assert_eq!(p.sample(uv, 1e9, Wrap::Clamp), Vec4::splat(7.5));
    }

    #[test]
    fn files_decode_to_linear_and_bad_ones_say_why() {
        let dir = tempfile::tempdir().unwrap();
        let png = dir.path().join("two.png");
        let mut img = image::RgbaImage::new(2, 1);
        img.put_pixel(0, 0, image::Rgba([255, 0, 188, 255]));
        img.put_pixel(1, 0, image::Rgba([0, 0, 0, 128]));
        img.save(&png).unwrap();
        let p = Picture::load(&png).unwrap();
        assert_eq!((p.width(), p.height()), (2, 1));
        let left = p.sample(Vec2::new(0.25, 0.5), 0.0, Wrap::Clamp);
        assert!((left - Vec4::new(1.0, 0.0, srgb_to_linear(188.0 / 255.0), 1.0)).abs().max_element() < 1e-6);
        let right = p.sample(Vec2::new(0.75, 0.5), 0.0, Wrap::Clamp);
        assert!((right.w - 128.0 / 255.0).abs() < 1e-6, "alpha stays linear");
        let broken = dir.path().join("broken.png");
        std::fs::write(&broken, b"\x89PNG\r\n\x1a\nnot really").unwrap();
        assert!(Picture::load(&broken).is_err());
        assert!(Picture::load(&dir.path().join("missing.png")).is_err());
        assert!(matches!(Picture::load(dir.path()), Err(PictureError::NotAFile)));
        assert!(matches!(Picture::load(&dir.path().join("missing.png")), Err(PictureError::Io(_))));
    }
}
