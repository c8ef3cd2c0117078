//! Dragon scales that look at the geometry, one of the chapter's open
//! problems ("intelligent textures"): overlapping scales that shrink where
//! the skin bends sharply, so high-curvature areas stay flexible.
//!
//! Each scale is a ball around a jittered lattice point; where balls
//! overlap, the one whose centre is higher (along +Z) lies on top, as roof
//! tiles and fish scales do. On a surface this leaves each scale's lower
//! crescent showing, its rounded free edge over the top of the scale below,
//! which it shades: scales rise toward their free edge, carry a ridge down
//! their middle and darken at the rim and where they tuck under the scale
//! above.
//!
//! Scales cannot change size continuously without breaking apart, so the
//! size is chosen in octaves like a mip-map: the curvature picks a
//! fractional level ℓ = log2(1 + k·|κ|·size); scales of size·2^−⌊ℓ⌋ and half
//! that are both shaded and cross-fade over the middle of each octave of ℓ. Without curvature
//! from the geometry (a plane, a mesh without it) the scales keep their size.

use glam::Vec3;

use super::common::vary;
use super::{Shader, Texture, texture_info};
use crate::handle::{Float, Int, Rgb};
use crate::hash::{floor_to_int, spread_seed};
use crate::noise::cell_site;
use crate::param::{ParamSet, ParamSpec};
use crate::shading::{ShadingContext, Surface};

// The parameters, each id written once: a handle declares the spec and
// reads the value back.
const BUMP: Float = Float::new("bump");
const CURVATURE_RESPONSE: Float = Float::new("curvature_response");
const EDGE_COLOR: Rgb = Rgb::new("edge_color");
const SCALE_COLOR: Rgb = Rgb::new("scale_color");
const SEED: Int = Int::new("seed");
const SIZE: Float = Float::new("size");
const VARIATION: Float = Float::new("variation");

pub(crate) struct DragonScales {
    specs: Vec<ParamSpec>,
}

impl DragonScales {
    pub(crate) fn new() -> Self {
        Self {
            specs: vec![
                SIZE.spec("Scale size", "Size of a scale where the skin is flat", 0.25, (0.02, 1.0))
                    .with_unit("world units"),
                CURVATURE_RESPONSE.spec(
                    "Curvature response",
                    "How strongly curvature shrinks the scales (0: not at all)",
                    2.0,
                    (0.0, 8.0),
                ),
                SCALE_COLOR.spec(
                    "Scale color",
                    "Color of a scale, darkening where it tucks under the one above",
                    Vec3::new(0.1, 0.35, 0.15),
                ),
                EDGE_COLOR.spec("Edge color", "Color at a scale's rim", Vec3::new(0.02, 0.06, 0.03)),
                VARIATION.spec("Variation", "Random variation between scales", 0.3, (0.0, 1.0)).limited(0.0, 1.0),
                BUMP.spec("Bump height", "How far each scale lifts toward its free edge", 0.01, (-0.05, 0.05))
                    .with_unit("world units"),
                SEED.spec("Seed", "Layout of the scales", 0, (0, 1000)).limited(0.0, u32::MAX as f32),
            ],
        }
    }
}

/// The fractional size level for curvature κ: 0 where flat.
#[must_use]
pub(crate) fn size_level(size: f32, response: f32, curvature: Option<f32>) -> f32 {
    let k = curvature.unwrap_or(0.0).abs();
    (1.0 + response.max(0.0) * k * size).log2().clamp(0.0, 8.0)
}

/// How far to blend toward the finer size level at fractional level
/// `fraction`: scales keep one size over most of each octave and cross-fade
/// over its middle fifth only, so two layers of scales rarely show at once
/// (and rarely cost twice).
#[must_use]
pub(crate) fn level_blend(fraction: f32) -> f32 {
    ((fraction - 0.4) / 0.2).clamp(0.0, 1.0)
}

struct Prepared {
    size: f32,
    response: f32,
    center: Vec3,
    edge: Vec3,
    variation: f32,
    bump: f32,
    seed: u32,
}

impl Texture for DragonScales {
    texture_info!(
        "dragon_scales",
        "Dragon scales",
        "Overlapping scales, free edges down, that shrink where the surface curves sharply"
    );

    fn prepare(&self, params: &ParamSet) -> Box<dyn Shader> {
        let s = &self.specs;
        Box::new(Prepared {
            size: params.read(s, SIZE).abs().max(1e-4),
            response: params.read(s, CURVATURE_RESPONSE),
            center: params.read(s, SCALE_COLOR),
            edge: params.read(s, EDGE_COLOR),
            variation: params.read(s, VARIATION),
            bump: params.read(s, BUMP),
            seed: params.read(s, SEED) as u32,
        })
    }
}

/// A scale's radius, in lattice cells: wide enough that the balls all but
/// cover space (the rare point outside every ball shows the nearest
/// scale's rim), and under the 1.1 cells beyond which a ball could reach a
/// point from outside the 3×3×3 neighbourhood searched.
const RADIUS: f32 = 1.0;
/// How far lattice points stray from their cell centres.
const JITTER: f32 = 0.8;
/// Where the rim's bevel starts, as a fraction of the radius.
const RIM: f32 = 0.82;
/// Half-width of the ridge down a scale's middle, as a fraction of the
/// radius, and its height over the scale's.
const RIDGE_WIDTH: f32 = 0.35;
const RIDGE_HEIGHT: f32 = 0.2;

/// The scale on top at a point, in lattice units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TopScale {
    /// Height: about 0.3 where the scale tucks under the one above, rising
    /// to about 1 at its free edge, and bevelled at the rim down onto the
    /// scale beneath.
    pub height: f32,
    /// Gradient of `height` (per lattice unit).
    pub grad: Vec3,
    /// Distance from the scale's centre over its radius (1 at the rim).
    pub rim: f32,
    /// How lifted the scale is here, in [0, 1]: 1 at its free lower edge,
    /// falling toward where it tucks under the one above.
    pub lift: f32,
    /// The scale's identity, for its color.
    pub id: u32,
}

/// Where one scale's ball meets a surface's tangent plane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ScaleDisk {
    center: Vec3,
    radius: f32,
    /// How high the disk's lowest point is, up the surface: the disk with
    /// the highest lies on top.
    key: f32,
    /// Whether the disk contains the point it was found for.
    contains: bool,
    hash: i32,
}

/// The surface's frame for its scales: down the surface (toward −Z) with
/// the length of its tangent part (0 where the surface faces ±Z).
fn down_the_surface(n: Vec3) -> (Vec3, f32) {
    let down = n * n.z - Vec3::Z;
    (down, down.length())
}

/// The disks the lattice points around `q` (lattice units) that may reach
/// it make in the tangent plane of a surface with unit normal `n` at `q`.
/// Disks that do not contain `q` come with only their centre's squared
/// distance from `q` (`key` is then that distance).
pub(crate) fn scale_disks(q: Vec3, seed: i32, n: Vec3) -> impl Iterator<Item = ScaleDisk> {
    let (down, slope) = down_the_surface(n);
    let base = [floor_to_int(q.x), floor_to_int(q.y), floor_to_int(q.z)];
    // How near a lattice point of the cell at offset -1, 0, +1 along each
    // axis can come to q: jitter keeps each point (1 − JITTER)/2 inside
    // its cell. Cells whose every point is a radius away are skipped
    // unhashed (about a third of them).
    let margin = (1.0 - JITTER) * 0.5;
    let reach = |a: usize| {
        let f = q[a] - base[a] as f32;
        [(f + margin).max(0.0), 0.0, (1.0 + margin - f).max(0.0)].map(|g| g * g)
    };
    let (rx, ry, rz) = (reach(0), reach(1), reach(2));
    (0..27usize).filter_map(move |k| {
        let (ox, oy, oz) = (k % 3, (k / 3) % 3, k / 9);
        if rx[ox] + ry[oy] + rz[oz] >= RADIUS * RADIUS {
            return None;
        }
        let cell = [base[0] + ox as i32 - 1, base[1] + oy as i32 - 1, base[2] + oz as i32 - 1];
        let (site, hash) = cell_site::<3>(seed, cell, JITTER);
        let c = Vec3::from_array(site);
        let d2 = (q - c).length_squared();
        if d2 >= RADIUS * RADIUS {
            return Some(ScaleDisk { center: c, radius: 0.0, key: d2, contains: false, hash });
        }
        let depth = (c - q).dot(n);
        let radius = (RADIUS * RADIUS - depth * depth).max(0.0).sqrt();
        // Outermost on top where the surface faces up, breaking ties.
        let key = -c.dot(down) - radius * slope + 0.1 * depth;
        Some(ScaleDisk { center: c - n * depth, radius, key, contains: true, hash })
    })
}

/// The scale on top at `q` (lattice units) on a surface with unit normal
/// `n`. Each lattice point's ball of [`RADIUS`] meets the surface's tangent
/// plane in a disk; of the disks that contain `q`, the one whose lowest
/// point (down the surface, toward −Z) is highest lies on top, so every
/// scale shows its free lower edge, as in rows of roof tiles. Where the
/// surface faces straight up or down, the outermost disk lies on top.
pub(crate) fn top_scale(q: Vec3, seed: i32, n: Vec3) -> TopScale {
    let frame = SurfaceFrame::new(n);
    let (mut top, mut top_shape): (Option<ScaleDisk>, Option<Shape>) = (None, None);
    // The highest of the scales the top one covers here: its edge rounds
    // down onto that one's surface and never below it.
    let mut beneath: Option<Shape> = None;
    let mut nearest: Option<(ScaleDisk, f32)> = None;
    for disk in scale_disks(q, seed, n) {
        if !disk.contains {
            if top.is_none() && nearest.is_none_or(|(_, best)| disk.key < best) {
                nearest = Some((disk, disk.key));
            }
            continue;
        }
        let shape = scale_shape(q, &frame, &disk);
        if top.is_none_or(|t| disk.key > t.key) {
            if let Some(covered) = top_shape {
                beneath = Some(higher(beneath, covered));
            }
            (top, top_shape) = (Some(disk), Some(shape));
        } else {
            beneath = Some(higher(beneath, shape));
        }
    }
    // The rare point in no ball shows the rim of the nearest ball's scale.
    let top = top.unwrap_or_else(|| {
        // The own cell's point is never skipped.
        let (ball, _) = nearest.expect("the point of q's own cell");
        let depth = (ball.center - q).dot(n);
        ScaleDisk { center: ball.center - n * depth, radius: RADIUS, key: 0.0, contains: false, hash: ball.hash }
    });
    let shape = top_shape.unwrap_or_else(|| scale_shape(q, &frame, &top));
    let (floor, grad_floor) = beneath.map_or((0.0, Vec3::ZERO), |b| (b.height, b.grad));
    let (raw, grad_raw) = if shape.height >= floor { (shape.height, shape.grad) } else { (floor, grad_floor) };
    // A rounded bevel over the rim's last stretch, from the scale's own
    // surface down to the floor.
    let b = ((shape.rim - RIM) / (1.0 - RIM)).clamp(0.0, 1.0);
    let edge = 1.0 - b * b;
    let grad_edge = if b > 0.0 && b < 1.0 { shape.grad_rim * (-2.0 * b / (1.0 - RIM)) } else { Vec3::ZERO };
    TopScale {
        height: floor + (raw - floor) * edge,
        grad: grad_floor + (grad_raw - grad_floor) * edge + grad_edge * (raw - floor),
        rim: shape.rim,
        lift: shape.lift,
        id: top.hash as u32,
    }
}

/// Of `best` (if any) and `shape`, the one standing higher.
fn higher(best: Option<Shape>, shape: Shape) -> Shape {
    match best {
        Some(b) if b.height >= shape.height => b,
        _ => shape,
    }
}

/// The directions a surface's scales are laid out by: down the surface
/// (toward −Z) with the length of its tangent part (0 where the surface
/// faces ±Z), and across the rows.
#[derive(Clone, Copy)]
struct SurfaceFrame {
    down_raw: Vec3,
    slope: f32,
    side: Vec3,
}

impl SurfaceFrame {
    fn new(n: Vec3) -> Self {
        let (down_raw, slope) = down_the_surface(n);
        let down = if slope > 1e-4 { down_raw / slope } else { Vec3::ZERO };
        Self { down_raw, slope, side: down.cross(n) }
    }
}

/// One scale's surface before its rim's bevel.
#[derive(Debug, Clone, Copy)]
struct Shape {
    height: f32,
    grad: Vec3,
    rim: f32,
    grad_rim: Vec3,
    lift: f32,
}

/// The surface of the scale of `disk` at `q`: rising toward its free edge,
/// with a ridge down its middle.
fn scale_shape(q: Vec3, frame: &SurfaceFrame, disk: &ScaleDisk) -> Shape {
    let SurfaceFrame { down_raw, slope, side } = *frame;
    let radius = disk.radius.max(1e-3);
    let d = q - disk.center;
    let len = d.length().max(1e-6);
    let rim = (len / radius).min(1.0);
    let grad_rim = if len < radius { d / (len * radius) } else { Vec3::ZERO };
    // The height falls with the distance u above the disk's lowest point.
    // Where A lies on B, B's lowest point is below A's (that is what put A
    // on top), so u is larger on B and B is lower there: the free edge
    // stands over the scale beneath.
    let above_bottom = d.dot(-down_raw) + radius * slope;
    let rest = (1.0 - above_bottom / 2.0).clamp(0.0, 1.0);
    let lift = rest * rest;
    let grad_lift = if rest > 0.0 && rest < 1.0 { down_raw * rest } else { Vec3::ZERO };
    let across = d.dot(side) / (RIDGE_WIDTH * radius);
    let ridge_t = (1.0 - across.abs()).max(0.0);
    let ridge = RIDGE_HEIGHT * ridge_t * ridge_t;
    let grad_ridge = side * (-2.0 * RIDGE_HEIGHT * ridge_t * across.signum() / (RIDGE_WIDTH * radius));
    Shape { height: 0.3 + 0.7 * lift + ridge, grad: grad_lift * 0.7 + grad_ridge, rim, grad_rim, lift }
}

impl Prepared {
    /// Color, height and height gradient of the scales of one size level.
    fn scales_at(&self, ctx: &ShadingContext, level: u32) -> (Vec3, f32, Vec3) {
        let size = self.level_size(level);
        let scale = top_scale(ctx.p / size, spread_seed(self.seed.wrapping_add(level)), ctx.n);
        let rim = ((scale.rim - 0.7) / 0.3).clamp(0.0, 1.0);
        let tucked = 0.55 + 0.45 * scale.lift.sqrt();
        let color = vary(self.center, scale.id, self.variation).lerp(self.edge, rim * rim) * tucked;
        (color, scale.height, scale.grad / size)
    }

    /// The scale size at `level`.
    fn level_size(&self, level: u32) -> f32 {
        self.size / (1u32 << level.min(16)) as f32
    }

    /// The id of the scale under `p` at the level its curvature picks.
    #[cfg(test)]
    fn scale_id(&self, p: Vec3, curvature: Option<f32>) -> u32 {
        let level = size_level(self.size, self.response, curvature).round() as u32;
        let size = self.level_size(level);
        top_scale(p / size, spread_seed(self.seed.wrapping_add(level)), Vec3::Y).id
    }
}

impl Shader for Prepared {
    fn shade(&self, ctx: &ShadingContext, s: &mut Surface) {
        let level = size_level(self.size, self.response, ctx.curvature);
        let base = level.floor();
        let t = level_blend(level - base);
        let (color, h, g) = if t <= 0.0 {
            self.scales_at(ctx, base as u32)
        } else if t >= 1.0 {
            self.scales_at(ctx, base as u32 + 1)
        } else {
            let (c0, h0, g0) = self.scales_at(ctx, base as u32);
            let (c1, h1, g1) = self.scales_at(ctx, base as u32 + 1);
            (c0.lerp(c1, t), h0 + t * (h1 - h0), g0.lerp(g1, t))
        };
        s.color = color;
        s.bump(ctx, h, g, self.bump);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scale_height_gradient_matches_finite_differences_along_the_surface() {
        let mut rng = crate::hash::SplitMix64::new(5);
        let mut checked = 0;
        for _ in 0..3000 {
            let q = Vec3::new(rng.range(-5.0, 5.0), rng.range(-5.0, 5.0), rng.range(-5.0, 5.0));
            let n = Vec3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)).normalize();
            let at = top_scale(q, 3, n);
            let (t1, t2) = n.any_orthonormal_pair();
            let h = 1e-3;
            for t in [t1, t2] {
                let (a, b) = (top_scale(q + t * h, 3, n), top_scale(q - t * h, 3, n));
                // Where the scale on top changes the height jumps: skip.
                if a.id != at.id || b.id != at.id {
                    continue;
                }
                let numeric = (a.height - b.height) / (2.0 * h);
                // Off the few points within h of a kink (ridge crest, the
                // lift's and bevel's ends), where one-sided slopes differ.
                if (numeric - at.grad.dot(t)).abs() > 0.02 {
                    let (ga, gb) = (a.grad.dot(t), b.grad.dot(t));
                    assert!((ga - gb).abs() > 0.05, "at {q} along {t}: {numeric} vs {}", at.grad.dot(t));
                }
                checked += 1;
            }
        }
        assert!(checked > 5000, "{checked} derivatives checked");
    }

    #[test]
    fn the_scale_on_top_stands_above_every_scale_it_covers() {
        // At any point, every other scale reaching there is beneath the top
        // one; its surface there must be lower, or the top scale's edge
        // would sink into it.
        let mut rng = crate::hash::SplitMix64::new(6);
        let (mut covered, mut sunk) = (0, 0);
        for _ in 0..20_000 {
            let q = Vec3::new(rng.range(-20.0, 20.0), rng.range(-20.0, 20.0), rng.range(-20.0, 20.0));
            let n = Vec3::new(1.0, rng.range(-0.7, 0.7), rng.range(-0.7, 0.7)).normalize();
            let top = top_scale(q, 1, n);
            for disk in scale_disks(q, 1, n).filter(|d| d.contains && d.hash as u32 != top.id) {
                covered += 1;
                if scale_shape(q, &SurfaceFrame::new(n), &disk).height > top.height + 1e-5 {
                    sunk += 1;
                }
            }
        }
        assert!(covered > 20_000 && sunk == 0, "{sunk} of {covered} covered scales stand above the one on top");
    }
    #[test]
    fn free_edges_face_down_the_surface() {
        // Walking down a wall, the height steps down where it leaves a
        // scale's free edge far more often than it steps up onto one.
        let mut rng = crate::hash::SplitMix64::new(7);
        let (mut down_steps, mut up_steps) = (0, 0);
        for _ in 0..200 {
            let (y, mut z) = (rng.range(-20.0, 20.0), 10.0);
            let mut above = top_scale(Vec3::new(0.0, y, z), 1, Vec3::X);
            while z > -10.0 {
                z -= 0.01;
                let here = top_scale(Vec3::new(0.0, y, z), 1, Vec3::X);
                let step = here.height - above.height;
                if here.id != above.id && step < -0.05 {
                    down_steps += 1;
                } else if here.id != above.id && step > 0.05 {
                    up_steps += 1;
                }
                above = here;
            }
        }
        assert!(down_steps > 2 * up_steps, "{down_steps} steps down, {up_steps} up");
    }

    #[test]
    fn scales_shrink_where_curvature_is_high() {
        let t = DragonScales::new();
        let p = ParamSet::defaults(&t.specs);
        let s = &t.specs;
        let shader = Prepared {
            size: p.read(s, SIZE),
            response: p.read(s, CURVATURE_RESPONSE),
            center: Vec3::ONE,
            edge: Vec3::ZERO,
            variation: 0.0,
            bump: 0.0,
            seed: 0,
        };
        // Count scale changes along a line: more (smaller scales) when curved.
        let changes = |curvature: Option<f32>| {
            let ids: Vec<u32> =
                (0..2000).map(|i| shader.scale_id(Vec3::new(i as f32 * 0.002, 0.1, 0.0), curvature)).collect();
            ids.windows(2).filter(|w| w[0] != w[1]).count()
        };
        let flat = changes(None);
        let gentle = changes(Some(2.0));
        let sharp = changes(Some(30.0));
        assert!(flat < gentle && gentle < sharp, "{flat} {gentle} {sharp}");
        assert!(sharp as f32 > 3.0 * flat as f32);
        assert_eq!(size_level(0.25, 2.0, None), 0.0);
        // One size over most of an octave, cross-fading in its middle.
        assert_eq!((level_blend(0.0), level_blend(0.39), level_blend(0.61), level_blend(0.99)), (0.0, 0.0, 1.0, 1.0));
        assert!((level_blend(0.5) - 0.5).abs() < 1e-6);
        assert!(size_level(0.25, 2.0, Some(10.0)) > size_level(0.25, 2.0, Some(1.0)));
    }
}
