//! The Mandelbrot set on the XY plane, colored by its smooth iteration
//! count through a color spline. "An awfully fun way to waste valuable CPU
//! time": as the camera nears the surface the detail zooms on its own.

use glam::Vec3;

use super::palettes::palette;
use super::{Shader, Texture, texture_info};
use crate::handle::{Float, Int, Rgb, Spline};
use crate::mapping::PreparedColorSpline;
use crate::param::{ParamSet, ParamSpec};
use crate::shading::{ShadingContext, Surface};
use crate::simd::multiversion;

// The parameters, each id written once: a handle declares the spec and
// reads the value back.
const CENTER_X: Float = Float::new("center_x");
const CENTER_Y: Float = Float::new("center_y");
const COLORS: Spline = Spline::new("colors");
const CYCLE: Float = Float::new("cycle");
const INSIDE_COLOR: Rgb = Rgb::new("inside_color");
const ITERATIONS: Int = Int::new("iterations");
const ZOOM: Float = Float::new("zoom");

pub(crate) struct Mandelbrot {
    specs: Vec<ParamSpec>,
}

impl Mandelbrot {
    pub(crate) fn new() -> Self {
        Self {
            specs: vec![
                CENTER_X.spec(
                    "Center x (real part)",
                    "Real part of the complex number at the origin",
                    -0.75,
                    (-2.0, 1.0),
                ),
                CENTER_Y.spec("Center y (imaginary part)", "Imaginary part at the origin", 0.0, (-1.5, 1.5)),
                ZOOM.spec("Zoom", "World units per unit of the complex plane", 1.0, (0.1, 1000.0)),
                ITERATIONS
                    .spec("Iterations", "Iterations before a point counts as inside", 200, (16, 2000))
                    .limited(1.0, 100_000.0),
                CYCLE.spec("Color cycle", "Iterations per trip through the color spline", 32.0, (2.0, 256.0)),
                COLORS.spec("Colors", "Color by smooth iteration count (cycled)", palette("mandelbrot", COLORS)),
                INSIDE_COLOR.spec("Inside color", "Color of points in the set", Vec3::ZERO),
            ],
        }
    }
}

struct Prepared {
    center: (f64, f64),
    zoom: f64,
    iterations: u32,
    cycle: f32,
    colors: PreparedColorSpline,
    inside: Vec3,
}

impl Texture for Mandelbrot {
    texture_info!("mandelbrot", "Mandelbrot set", "The Mandelbrot set on the XY plane with smooth iteration coloring");

    fn prepare(&self, params: &ParamSet) -> Box<dyn Shader> {
        let s = &self.specs;
        Box::new(Prepared {
            center: (f64::from(params.read(s, CENTER_X)), f64::from(params.read(s, CENTER_Y))),
            zoom: f64::from(params.read(s, ZOOM)).abs().max(1e-9),
            iterations: params.read(s, ITERATIONS).clamp(1, 100_000) as u32,
            cycle: params.read(s, CYCLE).max(1e-3),
            colors: params.read(s, COLORS).prepare(),
            inside: params.read(s, INSIDE_COLOR),
        })
    }
}

impl Prepared {
    /// Smooth iteration count at c, or None inside the set.
    fn smooth_count(&self, cx: f64, cy: f64) -> Option<f32> {
        let (mut x, mut y) = (0.0f64, 0.0f64);
        for n in 0..self.iterations {
            let (x2, y2) = (x * x, y * y);
            if x2 + y2 > 256.0 {
                // ν = n + 1 − log2(ln |z|): continuous across iteration bands.
                let log_z = 0.5 * (x2 + y2).ln();
                return Some((f64::from(n) + 1.0 - log_z.log2()) as f32);
            }
            y = 2.0 * x * y + cy;
            x = x2 - y2 + cx;
        }
        None
    }
}

impl Prepared {
    /// Smooth iteration counts of many points at once, equal to
    /// [`Prepared::smooth_count`] at each.
    fn smooth_counts(&self, points: &[(f64, f64)]) -> Vec<Option<f32>> {
        let (cx, cy): (Vec<f64>, Vec<f64>) = points.iter().copied().unzip();
        let mut escape = vec![0u32; points.len()];
        let mut radius2 = vec![0.0f64; points.len()];
        escapes(self.iterations, &cx, &cy, &mut escape, &mut radius2);
        escape
            .iter()
            .zip(&radius2)
            .map(|(&n, &r2)| {
                (n != u32::MAX).then(|| {
                    let log_z = 0.5 * r2.ln();
                    (f64::from(n) + 1.0 - log_z.log2()) as f32
                })
            })
            .collect()
    }

    fn color(&self, count: Option<f32>) -> Vec3 {
        match count {
            Some(nu) => self.colors.eval((nu / self.cycle).rem_euclid(1.0)),
            None => self.inside,
        }
    }

    fn point(&self, ctx: &ShadingContext) -> (f64, f64) {
        (self.center.0 + f64::from(ctx.p.x) / self.zoom, self.center.1 + f64::from(ctx.p.y) / self.zoom)
    }
}

/// Orbits iterated together: four AVX-512 vectors of f64, enough to hide
/// the latency of each orbit's dependent multiplies.
const LANES: usize = 32;

multiversion! {
    /// The iteration at which each orbit of c = (cx[i], cy[i]) escapes
    /// (|z|² > 256) and |z|² then; u32::MAX for orbits still bounded after
    /// `iterations`. All lanes iterate in lock step, branch-free (an escaped
    /// orbit is frozen), so the loop vectorizes; each orbit follows exactly
    /// the arithmetic of [`Prepared::smooth_count`].
    fn escapes<>(iterations: u32, cx: &[f64], cy: &[f64], escape: &mut [u32], radius2: &mut [f64]) {
        let n = cx.len().min(cy.len()).min(escape.len()).min(radius2.len());
        for start in (0..n).step_by(LANES) {
            let m = (n - start).min(LANES);
            let (mut ax, mut ay) = ([0.0f64; LANES], [0.0f64; LANES]);
            ax[..m].copy_from_slice(&cx[start..start + m]);
            ay[..m].copy_from_slice(&cy[start..start + m]);
            let (mut x, mut y) = ([0.0f64; LANES], [0.0f64; LANES]);
            // Lanes past the end start out escaped.
            let mut done: [bool; LANES] = std::array::from_fn(|l| l >= m);
            let (mut at, mut r2_at) = ([u32::MAX; LANES], [0.0f64; LANES]);
            for it in 0..iterations {
                for l in 0..LANES {
                    let (x2, y2) = (x[l] * x[l], y[l] * y[l]);
                    let r2 = x2 + y2;
                    let escapes_now = !done[l] && r2 > 256.0;
                    at[l] = if escapes_now { it } else { at[l] };
                    r2_at[l] = if escapes_now { r2 } else { r2_at[l] };
                    done[l] = done[l] || r2 > 256.0;
                    let next_y = 2.0 * x[l] * y[l] + ay[l];
                    let next_x = x2 - y2 + ax[l];
                    x[l] = if done[l] { x[l] } else { next_x };
                    y[l] = if done[l] { y[l] } else { next_y };
                }
                if done.iter().all(|&d| d) {
                    break;
                }
            }
            escape[start..start + m].copy_from_slice(&at[..m]);
            radius2[start..start + m].copy_from_slice(&r2_at[..m]);
        }
    }
}

impl Shader for Prepared {
    fn shade_batch(&self, ctxs: &[ShadingContext], surfaces: &mut [Surface]) {
        let points: Vec<(f64, f64)> = ctxs.iter().map(|c| self.point(c)).collect();
        for (s, count) in surfaces.iter_mut().zip(self.smooth_counts(&points)) {
            s.color = self.color(count);
        }
    }

    fn shade(&self, ctx: &ShadingContext, s: &mut Surface) {
        let (cx, cy) = self.point(ctx);
        s.color = self.color(self.smooth_count(cx, cy));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_points_inside_and_outside() {
        let t = Mandelbrot::new();
        let p = t.prepare(&ParamSet::defaults(&t.specs));
        let shade = |x: f32, y: f32| {
            let ctx = ShadingContext::at(Vec3::new(x, y, 0.0), Vec3::Z);
            let mut s = Surface::base(&ctx);
            p.shade(&ctx, &mut s);
            s.color
        };
        // c = -0.75 + 0i (the origin) and c = 0 are in the set; c = 1 is not.
        assert_eq!(shade(0.0, 0.0), Vec3::ZERO);
        assert_eq!(shade(0.75, 0.0), Vec3::ZERO);
        assert_ne!(shade(1.75, 0.0), Vec3::ZERO);
    }
}
