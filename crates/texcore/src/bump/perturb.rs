//! Bump mapping: tilting the normal by the gradient of a height field.
//!
//! The correct way (DESIGN.md) is the surface-gradient method: project the
//! height field's 3D gradient g onto the tangent plane, g_s = g − (g·N) N,
//! and use N' = normalize(N − A g_s). For a plane displaced by A·h this is
//! exactly the displaced surface's normal. The chapter's first-draft method,
//! adding the raw gradient to the normal, is kept as an option so the
//! previewer can show the difference: without the projection, the part of
//! g along N shortens or lengthens the normal before renormalizing, and the
//! tilt comes out wrong wherever the field varies across the surface.

use glam::Vec3;

/// How a height gradient tilts the normal.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum BumpMethod {
    /// Surface-gradient bump mapping: correct.
    #[default]
    SurfaceGradient,
    /// normalize(N − A g) without projecting g onto the surface: the naive
    /// "add the derivative to the normal" (with the sign that raises bumps
    /// for positive A).
    Unprojected,
}

/// The normal `n` (unit) tilted by the gradient `grad` of a height field
/// scaled by `amplitude`: 0 leaves `n` unchanged, negative values invert the
/// bumps.
///
/// ```
/// use texcore::{BumpMethod, bump_normal, glam::Vec3};
/// let n = bump_normal(Vec3::Z, Vec3::new(1.0, 0.0, 0.0), 0.5, BumpMethod::SurfaceGradient);
/// assert!((n - Vec3::new(-0.5, 0.0, 1.0).normalize()).length() < 1e-6);
/// ```
#[must_use]
pub fn bump_normal(n: Vec3, grad: Vec3, amplitude: f32, method: BumpMethod) -> Vec3 {
    if amplitude == 0.0 || !amplitude.is_finite() || !grad.is_finite() {
        return n;
    }
    let g = match method {
        BumpMethod::SurfaceGradient => grad - grad.dot(n) * n,
        BumpMethod::Unprojected => grad,
    };
    let tilted = n - amplitude * g;
    // A gradient that cancels the normal (possible only when unprojected)
    // leaves the normal as it was rather than producing NaN.
    tilted.try_normalize().unwrap_or(n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hash::SplitMix64;

    fn random_unit(rng: &mut SplitMix64) -> Vec3 {
        loop {
            let v = Vec3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
            if v.length_squared() > 0.01 && v.length_squared() <= 1.0 {
                return v.normalize();
            }
        }
    }

    #[test]
    fn zero_amplitude_returns_the_normal() {
        let mut rng = SplitMix64::new(1);
        for _ in 0..100 {
            let n = random_unit(&mut rng);
            let g = random_unit(&mut rng) * 3.0;
            for m in [BumpMethod::SurfaceGradient, BumpMethod::Unprojected] {
                assert_eq!(bump_normal(n, g, 0.0, m), n);
            }
        }
    }

    #[test]
    fn perturbed_normals_are_unit_and_parallel_gradients_change_nothing() {
        let mut rng = SplitMix64::new(2);
        for _ in 0..1000 {
            let n = random_unit(&mut rng);
            let g = random_unit(&mut rng) * rng.range(0.0, 10.0);
            let a = rng.range(-2.0, 2.0);
            let b = bump_normal(n, g, a, BumpMethod::SurfaceGradient);
            assert!((b.length() - 1.0).abs() < 1e-5);
            let parallel = bump_normal(n, n * 5.0, a, BumpMethod::SurfaceGradient);
            assert!((parallel - n).length() < 1e-5);
            // Negative amplitude mirrors the tilt.
            let inv = bump_normal(n, g, -a, BumpMethod::SurfaceGradient);
            let tilt = b - b.dot(n) * n;
            let tilt_inv = inv - inv.dot(n) * n;
            assert!((tilt + tilt_inv).length() < 1e-4);
        }
    }

    /// A height field for the displacement tests, with its gradient.
    fn field(p: Vec3) -> (f32, Vec3) {
        let v = (3.0 * p.x).sin() * (2.0 * p.y).cos() + 0.5 * (4.0 * p.z).sin();
        let g = Vec3::new(
            3.0 * (3.0 * p.x).cos() * (2.0 * p.y).cos(),
            -2.0 * (3.0 * p.x).sin() * (2.0 * p.y).sin(),
            2.0 * (4.0 * p.z).cos(),
        );
        (v, g)
    }

    #[test]
    fn matches_the_normal_of_a_displaced_plane() {
        // S(x, y) = (x, y, A h(x, y, 0)): its normal is exactly the
        // surface-gradient result.
        let a = 0.3;
        let surface = |x: f32, y: f32| Vec3::new(x, y, a * field(Vec3::new(x, y, 0.0)).0);
        let mut rng = SplitMix64::new(3);
        for _ in 0..200 {
            let (x, y) = (rng.range(-2.0, 2.0), rng.range(-2.0, 2.0));
            let h = 1e-3;
            let du = (surface(x + h, y) - surface(x - h, y)) / (2.0 * h);
            let dv = (surface(x, y + h) - surface(x, y - h)) / (2.0 * h);
            let reference = du.cross(dv).normalize();
            let g = field(Vec3::new(x, y, 0.0)).1;
            let ours = bump_normal(Vec3::Z, g, a, BumpMethod::SurfaceGradient);
            assert!((ours - reference).length() < 2e-3, "{ours} vs {reference}");
            // The unprojected method errs here: g has a z part.
            let naive = bump_normal(Vec3::Z, g, a, BumpMethod::Unprojected);
            if g.z.abs() > 0.5 && (g.x.abs() + g.y.abs()) > 0.5 {
                assert!((naive - reference).length() > 5e-3);
            }
        }
    }

    #[test]
    fn matches_the_normal_of_a_displaced_sphere() {
        // S(θ, φ) = (1 + A h(p)) p on the unit sphere; to first order in A its
        // normal is the surface-gradient result (the exact one divides g_s by
        // 1 + A h), so a small A matches closely.
        let a = 0.02;
        let point = |th: f32, ph: f32| Vec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
        let surface = |th: f32, ph: f32| {
            let p = point(th, ph);
            p * (1.0 + a * field(p).0)
        };
        let mut rng = SplitMix64::new(4);
        for _ in 0..200 {
            let (th, ph) = (rng.range(0.3, 2.8), rng.range(0.0, std::f32::consts::TAU));
            let h = 1e-3;
            let dt = (surface(th + h, ph) - surface(th - h, ph)) / (2.0 * h);
            let dp = (surface(th, ph + h) - surface(th, ph - h)) / (2.0 * h);
            let reference = dt.cross(dp).normalize();
            let p = point(th, ph);
            let ours = bump_normal(p, field(p).1, a, BumpMethod::SurfaceGradient);
            assert!((ours - reference).length() < 3e-3, "{ours} vs {reference}");
        }
    }
}
