//! Rendered images: linear RGB floats, converted to sRGB bytes for display.

use glam::Vec3;

use rayon::prelude::*;

use crate::color::linear_to_srgb8_slice;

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
        self.map_srgb8(|[r, g, b]| [r, g, b, 255]).into_flattened()
    }

    /// Each pixel's sRGB bytes made into a `T` by `make`, converted in
    /// parallel and with vector instructions
    /// ([`crate::color::linear_to_srgb8_slice`]): a screen texture's
    /// pixels without an intermediate byte buffer.
    ///
    /// ```
    /// use texcore::render::Image;
    /// let image = Image::new(2, 1);
    /// assert_eq!(image.map_srgb8(|[r, g, b]| u32::from(r) + u32::from(g) + u32::from(b)), [0, 0]);
    /// ```
    #[must_use]
    pub fn map_srgb8<T: Send>(&self, make: impl Fn([u8; 3]) -> T + Sync + Send) -> Vec<T> {
        const CHUNK: usize = 1024;
        let mut out = Vec::with_capacity(self.pixels.len());
        out.spare_capacity_mut()[..self.pixels.len()]
            .par_chunks_mut(CHUNK)
            .zip(self.pixels.par_chunks(CHUNK))
            .for_each(|(out, pixels)| {
                let mut linear = [0.0f32; 3 * CHUNK];
                for (l, p) in linear.chunks_exact_mut(3).zip(pixels) {
                    l.copy_from_slice(&p.to_array());
                }
                let mut codes = [0u8; 3 * CHUNK];
                let n = 3 * pixels.len();
                linear_to_srgb8_slice(&linear[..n], &mut codes[..n]);
                for (o, c) in out.iter_mut().zip(codes.chunks_exact(3)) {
                    o.write(make([c[0], c[1], c[2]]));
                }
            });
        // SAFETY: the loop above wrote every one of the first
        // `pixels.len()` elements (the chunks of `out` and of the pixels
        // pair up one to one).
        unsafe { out.set_len(self.pixels.len()) };
        out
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
