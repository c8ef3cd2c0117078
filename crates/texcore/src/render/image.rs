//! Rendered images: linear RGB floats, converted to sRGB bytes for display.

use glam::Vec3;

use rayon::prelude::*;

use crate::color::linear_to_srgb8;

/// A rendered image, row 0 at the top, linear RGB.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Pixels per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Row-major pixels.
    pub pixels: Vec<Vec3>,
}

impl Image {
    /// A black image.
    #[must_use]
    pub fn new(width: usize, height: usize) -> Self {
        Self { width, height, pixels: vec![Vec3::ZERO; width * height] }
    }

    /// The pixel at (x, y).
    #[must_use]
    pub fn get(&self, x: usize, y: usize) -> Vec3 {
        self.pixels[y * self.width + x]
    }

    /// sRGB-encoded RGBA bytes, row-major (what a screen or PNG wants),
    /// converted in parallel: the previewer converts every pass.
    #[must_use]
    pub fn to_srgba8(&self) -> Vec<u8> {
        let mut out = vec![255u8; self.pixels.len() * 4];
        out.par_chunks_mut(4 * 1024).zip(self.pixels.par_chunks(1024)).for_each(|(bytes, pixels)| {
            for (px, p) in bytes.chunks_exact_mut(4).zip(pixels) {
                px[0] = linear_to_srgb8(p.x);
                px[1] = linear_to_srgb8(p.y);
                px[2] = linear_to_srgb8(p.z);
            }
        });
        out
    }

    /// Each pixel's sRGB bytes made into a `T` by `make`, converted in
    /// parallel: a screen texture's pixels without an intermediate byte
    /// buffer.
    ///
    /// ```
    /// use texcore::render::Image;
    /// let image = Image::new(2, 1);
    /// assert_eq!(image.map_srgb8(|[r, g, b]| u32::from(r) + u32::from(g) + u32::from(b)), [0, 0]);
    /// ```
    #[must_use]
    pub fn map_srgb8<T: Send>(&self, make: impl Fn([u8; 3]) -> T + Sync + Send) -> Vec<T> {
        self.pixels
            .par_iter()
            .map(|p| make([linear_to_srgb8(p.x), linear_to_srgb8(p.y), linear_to_srgb8(p.z)]))
            .collect()
    }

    /// Whether every pixel is the same (a degenerate render).
    #[must_use]
    pub fn is_constant(&self) -> bool {
        self.pixels.windows(2).all(|w| (w[0] - w[1]).abs().max_element() < 1e-4)
    }

    /// Standard deviation of the pixels' luminance: how much is going on.
    #[must_use]
    pub fn luminance_spread(&self) -> f32 {
        let lum: Vec<f32> = self.pixels.iter().map(|p| p.dot(Vec3::new(0.2126, 0.7152, 0.0722))).collect();
        let n = lum.len().max(1) as f32;
        let mean = lum.iter().sum::<f32>() / n;
        (lum.iter().map(|l| (l - mean).powi(2)).sum::<f32>() / n).sqrt()
    }
}
