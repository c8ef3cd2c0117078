//! The basketball of Figs. 6.8 and 6.9: black seams in a real ball's
//! eight-panel layout over an orange ball,
//! and a couple of thousand raised pips found through a spatial index (a
//! uniform grid over the sphere's bounding cube) instead of the chapter's
//! scan of every pip per sample.

use glam::Vec3;

use super::{Shader, Texture, texture_info};
use crate::handle::{Float, Int, Rgb};
use crate::hash::SplitMix64;
use crate::param::{ParamSet, ParamSpec};
use crate::shading::{ShadingContext, Surface};

// The parameters, each id written once: a handle declares the spec and
// reads the value back.
const BALL_COLOR: Rgb = Rgb::new("ball_color");
const BUMP: Float = Float::new("bump");
const PIP_SIZE: Float = Float::new("pip_size");
const PIPS: Int = Int::new("pips");
const SEED: Int = Int::new("seed");
const STRIPE_COLOR: Rgb = Rgb::new("stripe_color");
const STRIPE_WIDTH: Float = Float::new("stripe_width");

pub(crate) struct Basketball {
    specs: Vec<ParamSpec>,
}

impl Basketball {
    pub(crate) fn new() -> Self {
        Self {
            specs: vec![
                BALL_COLOR.spec("Ball color", "Color of the ball", Vec3::new(0.75, 0.22, 0.04)),
                STRIPE_COLOR.spec("Stripe color", "Color of the seams", Vec3::new(0.02, 0.015, 0.01)),
                STRIPE_WIDTH.spec(
                    "Stripe width",
                    "Width of the seams, as a fraction of the radius",
                    0.035,
                    (0.005, 0.1),
                ),
                PIPS.spec("Pips", "Number of pebbles on the leather", 2500, (100, 20000)).limited(0.0, 100_000.0),
                PIP_SIZE.spec("Pip size", "Pip radius relative to their spacing", 0.4, (0.1, 0.6)).limited(0.0, 1.0),
                BUMP.spec("Bump height", "Height of the pips and depth of the seams", 0.004, (-0.02, 0.02))
                    .with_unit("world units"),
                SEED.spec("Seed", "Placement of the pips", 0, (0, 1000)).limited(0.0, u32::MAX as f32),
            ],
        }
    }
}

/// Unit vectors in a uniform grid of cubic cells over [-1, 1]³, stored as
/// one flat list ordered by cell with each cell's start offset (CSR).
pub(crate) struct PointGrid {
    cells_per_axis: usize,
    starts: Vec<u32>,
    points: Vec<Vec3>,
}

impl PointGrid {
    /// A grid whose cells are at least `reach` wide, over `points`.
    pub(crate) fn new(points: &[Vec3], reach: f32) -> Self {
        let cells_per_axis = ((2.0 / reach.max(1e-3)).floor() as usize).clamp(1, 128);
        let cell_of = |p: Vec3| {
            let c = ((p + Vec3::ONE) * 0.5 * cells_per_axis as f32).floor();
            let clamp = |v: f32| (v.max(0.0) as usize).min(cells_per_axis - 1);
            (clamp(c.z) * cells_per_axis + clamp(c.y)) * cells_per_axis + clamp(c.x)
        };
        let n_cells = cells_per_axis.pow(3);
        let mut counts = vec![0u32; n_cells + 1];
        for &p in points {
            counts[cell_of(p) + 1] += 1;
        }
        for i in 0..n_cells {
            counts[i + 1] += counts[i];
        }
        let mut fill = counts.clone();
        let mut sorted = vec![Vec3::ZERO; points.len()];
        for &p in points {
            let c = cell_of(p);
            sorted[fill[c] as usize] = p;
            fill[c] += 1;
        }
        Self { cells_per_axis, starts: counts, points: sorted }
    }

    /// The nearest stored point to `q` within one cell's width, if any.
    pub(crate) fn nearest(&self, q: Vec3) -> Option<(Vec3, f32)> {
        let n = self.cells_per_axis as i32;
        let c = ((q + Vec3::ONE) * 0.5 * n as f32).floor();
        let (cx, cy, cz) = (c.x as i32, c.y as i32, c.z as i32);
        let mut best: Option<(Vec3, f32)> = None;
        for z in (cz - 1).max(0)..=(cz + 1).min(n - 1) {
            for y in (cy - 1).max(0)..=(cy + 1).min(n - 1) {
                for x in (cx - 1).max(0)..=(cx + 1).min(n - 1) {
                    let cell = ((z * n + y) * n + x) as usize;
                    let range = self.starts[cell] as usize..self.starts[cell + 1] as usize;
                    for &p in &self.points[range] {
                        let d = (p - q).length_squared();
                        if best.is_none_or(|b| d < b.1) {
                            best = Some((p, d));
                        }
                    }
                }
            }
        }
        best.map(|(p, d)| (p, d.sqrt()))
    }
}

/// `count` points spread evenly over the unit sphere: a Fibonacci spiral,
/// each point jittered along its ring by up to a fifth of the spacing so the
/// pips do not line up in spirals yet never pile onto their neighbours.
fn spread_points(count: usize, seed: u64) -> Vec<Vec3> {
    let mut rng = SplitMix64::new(seed);
    let golden = std::f32::consts::PI * (3.0 - 5.0f32.sqrt());
    let spacing = (4.0 * std::f32::consts::PI / count as f32).sqrt();
    (0..count)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f32 + rng.range(0.3, 0.7)) / count as f32;
            let r = (1.0 - z * z).max(0.0).sqrt();
            let a = golden * i as f32 + rng.range(-0.2, 0.2) * spacing / r.max(spacing);
            Vec3::new(r * a.cos(), r * a.sin(), z)
        })
        .collect()
}

struct Prepared {
    ball: Vec3,
    stripe: Vec3,
    stripe_width: f32,
    grid: PointGrid,
    pip_radius: f32,
    bump: f32,
}

impl Texture for Basketball {
    texture_info!(
        "basketball",
        "Basketball",
        "Eight-panel seams and a couple of thousand pips over a sphere, via a spatial index"
    );

    fn prepare(&self, params: &ParamSet) -> Box<dyn Shader> {
        let s = &self.specs;
        let count = params.read(s, PIPS).clamp(1, 200_000) as usize;
        let spacing = (4.0 * std::f32::consts::PI / count as f32).sqrt();
        let pip_radius = spacing * params.read(s, PIP_SIZE).clamp(0.01, 1.0);
        let points = spread_points(count, params.read(s, SEED) as u64);
        Box::new(Prepared {
            ball: params.read(s, BALL_COLOR),
            stripe: params.read(s, STRIPE_COLOR),
            stripe_width: params.read(s, STRIPE_WIDTH).abs(),
            // Cells one spacing wide: a pip touching q is in q's cell or a neighbour.
            grid: PointGrid::new(&points, spacing.max(pip_radius)),
            pip_radius,
            bump: params.read(s, BUMP),
        })
    }
}

/// The side seams' shape: |x| = SIDE_REACH · (1 − SIDE_PINCH · z²). Each is
/// a closed loop around ±X that crosses the equator at |x| = 0.6 and bows
/// toward the meridian near the poles without touching it, the "( | )" a
/// ball shows from the front.
const SIDE_REACH: f32 = 0.6;
const SIDE_PINCH: f32 = 0.8;

/// Angular distance (first order: |f| / |∇f| on the sphere) from the unit
/// vector `n` to the seam f = 0, and that distance's gradient.
fn distance_to_zero_set(n: Vec3, f: f32, grad_f: Vec3) -> (f32, Vec3) {
    let tangent = grad_f - n * n.dot(grad_f);
    let len = tangent.length().max(1e-6);
    (f.abs() / len, tangent * (f.signum() / len))
}

/// Distance (in radii) to the nearest seam and the gradient of that
/// distance on the unit sphere. The eight-panel layout of a real ball: two
/// great circles (the equator and the meridian through ±Y, which cross in
/// front of the camera) and two curved side seams, one around each end of
/// the X axis.
pub(crate) fn seam(n: Vec3) -> (f32, Vec3) {
    let side_f = n.x.abs() - SIDE_REACH * (1.0 - SIDE_PINCH * n.z * n.z);
    let side_grad = Vec3::new(n.x.signum(), 0.0, 2.0 * SIDE_REACH * SIDE_PINCH * n.z);
    [
        distance_to_zero_set(n, n.z, Vec3::Z),
        distance_to_zero_set(n, n.x, Vec3::X),
        distance_to_zero_set(n, side_f, side_grad),
    ]
    .into_iter()
    .fold((f32::INFINITY, Vec3::ZERO), |best, c| if c.0 < best.0 { c } else { best })
}

impl Shader for Prepared {
    fn shade(&self, ctx: &ShadingContext, s: &mut Surface) {
        let radius = ctx.p.length().max(1e-6);
        let n = ctx.p / radius;
        let (seam_d, seam_g) = seam(n);
        let half = self.stripe_width * 0.5;
        // A rounded groove across the seam, and a pip bump on the leather.
        let groove = (seam_d / half).min(1.0);
        let groove_h = groove * groove;
        let groove_grad = if seam_d < half { seam_g * (2.0 * groove / half) / radius } else { Vec3::ZERO };
        let (mut pip_h, mut pip_grad) = (0.0, Vec3::ZERO);
        if let Some((pip, d)) = self.grid.nearest(n)
            && d < self.pip_radius
        {
            let t = 1.0 - (d / self.pip_radius).powi(2);
            pip_h = t * t;
            // d(pip_h)/dq = 2t · (−2 (q − pip)/r²)
            pip_grad = (n - pip) * (-4.0 * t / (self.pip_radius * self.pip_radius)) / radius;
        }
        let on_leather = if seam_d < half { 0.0 } else { 1.0 };
        s.color = self.stripe.lerp(self.ball * (1.0 - 0.25 * pip_h), on_leather);
        s.bump(ctx, groove_h + 0.5 * pip_h * on_leather - 1.0, groove_grad + pip_grad * (0.5 * on_leather), self.bump);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_finds_the_same_nearest_pip_as_a_full_scan() {
        let points = spread_points(2000, 3);
        let spacing = (4.0 * std::f32::consts::PI / 2000.0).sqrt();
        let grid = PointGrid::new(&points, spacing);
        let mut rng = SplitMix64::new(4);
        let mut found = 0;
        for _ in 0..3000 {
            let q = Vec3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)).normalize();
            let scan = points
                .iter()
                .map(|&p| (p, (p - q).length()))
                .fold((Vec3::ZERO, f32::INFINITY), |b, c| if c.1 < b.1 { c } else { b });
            // Within the grid's reach the index must agree with the scan.
            if scan.1 < spacing {
                let (p, d) = grid.nearest(q).expect("a pip within reach");
                assert!((d - scan.1).abs() < 1e-6 && (p - scan.0).length() < 1e-6);
                found += 1;
            }
        }
        assert!(found > 2900, "points this dense are always near a pip ({found})");
    }

    /// Points of the right side seam, sampled densely along z.
    fn side_seam_points() -> Vec<Vec3> {
        let mut points = Vec::new();
        for i in 0..=20_000 {
            let z = -1.0 + 2.0 * i as f32 / 20_000.0;
            let x = SIDE_REACH * (1.0 - SIDE_PINCH * z * z);
            let y2 = 1.0 - x * x - z * z;
            if y2 >= 0.0 {
                points.extend([Vec3::new(x, y2.sqrt(), z), Vec3::new(x, -y2.sqrt(), z)]);
            }
        }
        points
    }

    #[test]
    fn the_seam_distance_is_the_angle_to_the_nearest_seam_near_the_seams() {
        let side = side_seam_points();
        let mut rng = SplitMix64::new(9);
        let mut checked = 0;
        for _ in 0..4000 {
            let n = Vec3::new(rng.range(0.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)).normalize();
            let (d, _) = seam(n);
            if d > 0.06 {
                continue; // only the groove's neighbourhood matters
            }
            let to_side = side.iter().map(|p| p.dot(n).clamp(-1.0, 1.0).acos()).fold(f32::INFINITY, f32::min);
            let exact = n.z.abs().asin().min(n.x.abs().asin()).min(to_side);
            assert!((d - exact).abs() < 0.1 * exact + 2e-3, "at {n}: {d} vs {exact}");
            checked += 1;
        }
        assert!(checked > 200, "{checked} points near the seams");
    }

    #[test]
    fn the_seam_distance_gradient_matches_finite_differences() {
        let mut rng = SplitMix64::new(10);
        let mut checked = 0;
        for _ in 0..5000 {
            let n = Vec3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)).normalize();
            let (d, grad) = seam(n);
            // Within the groove (where the first-order distance is exact to
            // first order), along a tangent, away from where the nearest
            // seam switches.
            if d > 0.05 {
                continue;
            }
            let t = n.any_orthonormal_vector();
            let h = 1e-3;
            let (a, ga) = seam((n + t * h).normalize());
            let (b, gb) = seam((n - t * h).normalize());
            if (ga - grad).length() > 0.05 || (gb - grad).length() > 0.05 {
                continue;
            }
            let numeric = (a - b) / (2.0 * h);
            assert!((numeric - grad.dot(t)).abs() < 0.05, "at {n}: {numeric} vs {}", grad.dot(t));
            checked += 1;
        }
        assert!(checked > 200, "{checked} points checked");
    }
}
