//! The Mandelbrot set on the XY plane, colored by its smooth iteration
//! count through a color spline. "An awfully fun way to waste valuable CPU
//! time": as the camera nears the surface the detail zooms on its own.

use glam::Vec3;

use super::{Shader, Texture, texture_info};
use crate::mapping::{ColorSpace, ColorSpline, Interpolation, PreparedColorSpline};
use crate::param::{ParamSet, ParamSpec};
use crate::shading::{ShadingContext, Surface};

pub(crate) struct Mandelbrot {
    specs: Vec<ParamSpec>,
}

impl Mandelbrot {
    pub(crate) fn new() -> Self {
        Self {
            specs: vec![
                ParamSpec::float(
                    "center_x",
                    "Centre (real)",
                    "Real part of the complex number at the origin",
                    -0.75,
                    (-2.0, 1.0),
                ),
                ParamSpec::float("center_y", "Centre (imaginary)", "Imaginary part at the origin", 0.0, (-1.5, 1.5)),
                ParamSpec::float("zoom", "Zoom", "World units per unit of the complex plane", 1.0, (0.1, 1000.0)),
                ParamSpec::int(
                    "iterations",
                    "Iterations",
                    "Iterations before a point counts as inside",
                    200,
                    (16, 2000),
                ),
                ParamSpec::float(
                    "cycle",
                    "Color cycle",
                    "Iterations per trip through the color spline",
                    32.0,
                    (2.0, 256.0),
                ),
                ParamSpec::spline(
                    "colors",
                    "Colors",
                    "Color by smooth iteration count (cycled)",
                    ColorSpline::new(
                        &[
                            (0.0, Vec3::new(0.0, 0.01, 0.08)),
                            (0.3, Vec3::new(0.05, 0.3, 0.7)),
                            (0.6, Vec3::new(1.0, 0.9, 0.6)),
                            (0.8, Vec3::new(0.9, 0.4, 0.0)),
                            (1.0, Vec3::new(0.0, 0.01, 0.08)),
                        ],
                        Interpolation::CatmullRom,
                        ColorSpace::Oklab,
                    ),
                ),
                ParamSpec::color("inside_color", "Inside", "Color of points in the set", Vec3::ZERO),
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
            center: (f64::from(params.float(s, "center_x")), f64::from(params.float(s, "center_y"))),
            zoom: f64::from(params.float(s, "zoom")).abs().max(1e-9),
            iterations: params.int(s, "iterations").clamp(1, 100_000) as u32,
            cycle: params.float(s, "cycle").max(1e-3),
            colors: params.spline(s, "colors").prepare(),
            inside: params.color(s, "inside_color"),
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
    /// Smooth iteration counts of many points at once: eight orbits
    /// interleaved, so the processor overlaps their dependent multiplies.
    /// Each orbit follows exactly the arithmetic of [`Prepared::smooth_count`].
    fn smooth_counts(&self, points: &[(f64, f64)]) -> Vec<Option<f32>> {
        const LANES: usize = 8;
        let mut out = Vec::with_capacity(points.len());
        for chunk in points.chunks(LANES) {
            let m = chunk.len();
            let (mut x, mut y) = ([0.0f64; LANES], [0.0f64; LANES]);
            let mut escaped: [Option<(u32, f64)>; LANES] = [None; LANES];
            for n in 0..self.iterations {
                let mut all = true;
                for l in 0..m {
                    if escaped[l].is_some() {
                        continue;
                    }
                    let (x2, y2) = (x[l] * x[l], y[l] * y[l]);
                    if x2 + y2 > 256.0 {
                        escaped[l] = Some((n, x2 + y2));
                        continue;
                    }
                    all = false;
                    y[l] = 2.0 * x[l] * y[l] + chunk[l].1;
                    x[l] = x2 - y2 + chunk[l].0;
                }
                if all {
                    break;
                }
            }
            out.extend(escaped[..m].iter().map(|e| {
                e.map(|(n, r2)| {
                    let log_z = 0.5 * r2.ln();
                    (f64::from(n) + 1.0 - log_z.log2()) as f32
                })
            }));
        }
        out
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
