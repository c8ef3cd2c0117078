//! A gas sphere: the chapter's volume trick. Knowing the ray and assuming
//! the surface is a sphere, the texture integrates a 3D fractal density
//! along the ray's chord through the sphere and returns the result as
//! emission, a true volume seen from any angle.
//!
//! The density is bias + contrast · F with F centred (see
//! [`crate::FilteredEqualizer::centered`]), so its level is the bias whatever
//! the octaves, the kind of sum or the distance.
//!
//! A gas giant's gas is banded: with `bands` above 0 every sample of the
//! chord takes its color from a spline by latitude, the band edges bent
//! by the same noise (`band_warp`), and oval storms swirl the bands
//! around their centres. The chord then composites front to back, each
//! sample glowing with its own color and hiding those behind it: with one
//! color everywhere this is exactly the plain gas's 1 − e^(−τ).

use glam::Vec3;

use super::common::{equalized_fractal, noise_specs};
use super::palettes::palette;
use super::{Shader, Texture, batch, texture_info};
use crate::equalize::Space;
use crate::filtered::FilteredEqualizer;
use crate::fractal::PreparedFractal;
use crate::handle::{Flag, Float, Int, Rgb, Spline};
use crate::mapping::PreparedColorSpline;
use crate::param::{ParamSet, ParamSpec};
use crate::shading::{ShadingContext, Surface};
use crate::simd::gather::gather16_pairs;

// The parameters, each id written once: a handle declares the spec and
// reads the value back.
const BAND_COLORS: Spline = Spline::new("band_colors");
const BAND_WARP: Float = Float::new("band_warp");
const BANDS: Float = Float::new("bands");
const BIAS: Float = Float::new("bias");
const CONTRAST: Float = Float::new("contrast");
const DENSITY: Float = Float::new("density");
const GAS_COLOR: Rgb = Rgb::new("gas_color");
const INTENSITY: Float = Float::new("intensity");
const RADIUS: Float = Float::new("radius");
const SEE_THROUGH: Flag = Flag::new("see_through");
const STEPS: Int = Int::new("steps");
const STORM_COLOR: Rgb = Rgb::new("storm_color");
const STORM_SIZE: Float = Float::new("storm_size");
const STORMS: Int = Int::new("storms");

pub(crate) struct GasSphere {
    specs: Vec<ParamSpec>,
}

impl GasSphere {
    pub(crate) fn new() -> Self {
        let mut specs = noise_specs(0.6, 5.0);
        specs.extend([
            RADIUS
                .spec("Sphere radius", "Radius of the sphere the gas fills (centred on the origin)", 1.0, (0.1, 4.0))
                .with_unit("world units"),
            DENSITY.spec("Density", "Optical density per world unit", 1.5, (0.0, 8.0)),
            CONTRAST.spec("Contrast", "How much the noise varies the density", 1.5, (0.0, 4.0)),
            BIAS.spec("Bias", "Density where the noise is 0", 0.4, (-1.0, 1.0)),
            STEPS.spec("Steps", "Samples along each chord", 24, (4, 128)).limited(1.0, 512.0),
            GAS_COLOR
                .spec("Gas color", "Color of the glowing gas", Vec3::new(1.0, 0.55, 0.2))
                .only_when_number(BANDS, false),
            INTENSITY.spec("Intensity", "Brightness of the gas", 1.5, (0.0, 8.0)),
            SEE_THROUGH.spec("See-through", "Thin gas lets the background through", false),
            BANDS
                .spec(
                    "Bands",
                    "Latitude bands from pole to pole, colored by the band spline (0: one gas color)",
                    0.0,
                    (0.0, 24.0),
                )
                .limited(0.0, 256.0),
            BAND_WARP
                .spec("Band warp", "How far the noise bends the band edges, in band widths", 0.6, (0.0, 3.0))
                .only_when_number(BANDS, true),
            BAND_COLORS
                .spec(
                    "Band colors",
                    "Color across each pair of bands: light zones at 0, dark belts at 1",
                    palette("gas_sphere", BAND_COLORS),
                )
                .only_when_number(BANDS, true),
            STORMS.spec("Storms", "Oval vortices that swirl the bands", 0, (0, 4)).limited(0.0, 8.0),
            STORM_SIZE
                .spec("Storm size", "Half the height of a storm's oval", 0.16, (0.02, 0.6))
                .with_unit("radii")
                .only_when_number(STORMS, true),
            STORM_COLOR
                .spec("Storm color", "The color at a storm's eye", Vec3::new(0.75, 0.3, 0.16))
                .only_when_number(STORMS, true),
        ]);
        Self { specs }
    }
}

struct Prepared {
    noise: PreparedFractal,
    table: FilteredEqualizer,
    radius: f32,
    density: f32,
    contrast: f32,
    bias: f32,
    steps: u32,
    color: Vec3,
    intensity: f32,
    see_through: bool,
    /// The banded look, when there are bands or storms.
    bands: Option<Bands>,
}

/// Color by latitude, bent by the noise and swirled by storms.
struct Bands {
    count: f32,
    warp: f32,
    /// [`Bands::pair_table`], channel by channel, as intervals.
    pairs: Box<[Intervals; 3]>,
    /// [`Bands::uneven_table`], as intervals.
    uneven: Box<Intervals>,
    storms: Vec<Storm>,
    storm_color: Vec3,
}

/// An oval vortex on the sphere.
struct Storm {
    /// Unit direction of its eye.
    centre: Vec3,
    /// Unit east and north directions at the eye.
    east: Vec3,
    north: Vec3,
    /// The reciprocal of half its height (radii): it is twice as wide.
    inverse_size: f32,
}

/// How far a storm's eye turns the bands (radians).
const STORM_TWIST: f32 = 4.0;

impl Storm {
    /// Storm `k` of those a banded gas sphere has: its eye between bands
    /// in one hemisphere or the other, the first facing the preview
    /// camera a little to the right, the others a golden angle apart.
    fn nth(k: usize, size: f32) -> Self {
        const LATITUDES: [f32; 8] = [-0.36, 0.28, -0.12, 0.5, -0.58, 0.08, 0.4, -0.25];
        let latitude = LATITUDES[k % LATITUDES.len()];
        let longitude = -std::f32::consts::FRAC_PI_2 + 0.45 + 2.399_963 * k as f32;
        let (sl, cl) = latitude.sin_cos();
        let (so, co) = longitude.sin_cos();
        let centre = Vec3::new(cl * co, cl * so, sl);
        let east = Vec3::new(-so, co, 0.0);
        Self { centre, east, north: centre.cross(east), inverse_size: 1.0 / size }
    }

    /// 1 inside the oval, falling to 0 across its rim (e^(−r⁴), r the
    /// oval's radius), for the unit direction `q`.
    fn weight(&self, q: Vec3) -> f32 {
        // East-west twice as wide as north-south; the depth term keeps the
        // far side of the sphere (where the tangent offsets are small
        // again) out of the storm.
        let (x, y) = (q.dot(self.east) * (0.5 * self.inverse_size), q.dot(self.north) * self.inverse_size);
        let z = (1.0 - q.dot(self.centre)) * self.inverse_size;
        let r2 = x * x + y * y + z * z;
        // Beyond r² = 4.5 the weight is below 2e-9: call it 0 (a select,
        // so the lane loop stays vectorized).
        let w = crate::fastmath::exp(-r2 * r2);
        if r2 > 4.5 { 0.0 } else { w }
    }
}

/// Entries of the band tables: fine enough that their linear
/// interpolation is within 1e-4 of the spline and the sine.
const BAND_TABLE: usize = 512;

/// A band table: entries at 0, 1/[`BAND_TABLE`], …, 1. Its length is in
/// its type, so a lookup needs no bounds check and a lane loop of them
/// vectorizes.
type BandTable<T> = [T; BAND_TABLE + 1];

/// A band table of colors, one table per channel, each read as its
/// [`Intervals`] (LLVM left a loop reading a table of `Vec3`s scalar).
type ColorTable = [BandTable<f32>; 3];

/// A band table as its intervals: entry i holds entries i and i + 1, so
/// one lookup (a gather of pairs) reads both ends of an interpolation.
type Intervals = [[f32; 2]; BAND_TABLE];

/// The intervals of `table`.
fn intervals(table: &BandTable<f32>) -> Box<Intervals> {
    Box::new(std::array::from_fn(|i| [table[i], table[i + 1]]))
}

impl Bands {
    /// The colors of a band pair, tabulated over its phase u in [0, 1]:
    /// the spline at ½ − ½ cos 2πu, light zones at u = 0 and dark belts at
    /// u = ½ (a spline and a cosine per sample cost more than the noise).
    fn pair_table(colors: &PreparedColorSpline) -> Box<ColorTable> {
        let table: BandTable<Vec3> = std::array::from_fn(|i| {
            colors.eval(0.5 - 0.5 * (std::f32::consts::TAU * i as f32 / BAND_TABLE as f32).cos())
        });
        Box::new(std::array::from_fn(|c| table.map(|color| color[c])))
    }

    /// How much the bands' widths vary with latitude (0 to 1), tabulated:
    /// bands of unequal width, as a real planet's are.
    fn uneven_table() -> Box<BandTable<f32>> {
        Box::new(std::array::from_fn(|i| 0.18 * (std::f32::consts::TAU * 1.7 * i as f32 / BAND_TABLE as f32).sin()))
    }

    /// The gas's colors at `points` (relative to the sphere's centre)
    /// where the centred noise is `noise`, into `colors`: all of a chord's
    /// samples at once, [`LANES`] at a time, branch-free so that the loops
    /// vectorize (per sample, the storms' swirl and two table lookups cost
    /// more than the noise did).
    fn colors(&self, points: &[Vec3], noise: &[f32], colors: &mut [Vec3]) {
        band_colors(self, points, noise, colors);
    }
}

/// Samples per pass of [`band_colors`]: one AVX-512 register of each
/// coordinate.
const LANES: usize = 16;

crate::simd::multiversion! {
    fn band_colors<>(bands: &Bands, points: &[Vec3], noise: &[f32], colors: &mut [Vec3]) {
        for ((points, noise), colors) in points.chunks(LANES).zip(noise.chunks(LANES)).zip(colors.chunks_mut(LANES)) {
            let (mut x, mut y, mut z) = ([0.0f32; LANES], [0.0f32; LANES], [1.0f32; LANES]);
            for (k, p) in points.iter().enumerate() {
                (x[k], y[k], z[k]) = (p.x, p.y, p.z);
            }
            // The direction from the centre (rotations keep it unit).
            for k in 0..LANES {
                let rcp = 1.0 / (x[k] * x[k] + y[k] * y[k] + z[k] * z[k]).sqrt();
                let ok = rcp.is_finite() && rcp > 0.0;
                (x[k], y[k], z[k]) = if ok { (x[k] * rcp, y[k] * rcp, z[k] * rcp) } else { (0.0, 0.0, 1.0) };
            }
            // Each storm turns the directions around its eye by an angle
            // that fades over its rim (Rodrigues' rotation; a turn of 0 is
            // exactly the identity), and tints its eye.
            let mut eye = [0.0f32; LANES];
            for storm in &bands.storms {
                let a = storm.centre;
                for k in 0..LANES {
                    let q = Vec3::new(x[k], y[k], z[k]);
                    let w = storm.weight(q);
                    let inside = w > 1e-4;
                    let (sin, cos) = crate::uv::sin_cos(if inside { STORM_TWIST * w } else { 0.0 });
                    let turned = q * cos + a.cross(q) * sin + a * (a.dot(q) * (1.0 - cos));
                    (x[k], y[k], z[k]) = (turned.x, turned.y, turned.z);
                    eye[k] = if inside { eye[k].max(w) } else { eye[k] };
                }
            }
            // Loops of exactly LANES lanes, the table lookups gathers
            // between them: a loop reading the tables ran scalar, all of it.
            let mut f = [0.0f32; LANES];
            f[..noise.len()].copy_from_slice(noise);
            // Latitude as the height on the axis, from 0 at the south pole
            // to 1 at the north; a band pair runs 0 → 1 → 0 along the
            // spline.
            let mut latitude = [0.0f32; LANES];
            for k in 0..LANES {
                latitude[k] = (0.5 + 0.5 * z[k]).clamp(0.0, 1.0);
            }
            let uneven = lerp_lanes(&bands.uneven, &latitude);
            let mut u = [0.0f32; LANES];
            for k in 0..LANES {
                let phase = bands.count * (latitude[k] + uneven[k] / bands.count.max(1.0)) + bands.warp * f[k];
                let half = 0.5 * phase;
                u[k] = half - half.floor();
            }
            // Called one by one: an array's `map` kept the lookups in a
            // closure compiled apart from this kernel, without its
            // instruction set.
            let band = [lerp_lanes(&bands.pairs[0], &u), lerp_lanes(&bands.pairs[1], &u), lerp_lanes(&bands.pairs[2], &u)];
            let mut shown = [[0.0f32; LANES]; 3];
            for k in 0..LANES {
                let color = Vec3::new(band[0][k], band[1][k], band[2][k]).lerp(bands.storm_color, eye[k].min(1.0));
                (shown[0][k], shown[1][k], shown[2][k]) = (color.x, color.y, color.z);
            }
            for (k, color) in colors.iter_mut().enumerate() {
                *color = Vec3::new(shown[0][k], shown[1][k], shown[2][k]);
            }
        }
    }
}

/// The table of `intervals` read at each of sixteen `u` in [0, 1] by
/// linear interpolation (NaN reads the first entry), both ends of each
/// interval in one gather of pairs.
#[inline(always)]
fn lerp_lanes(intervals: &Intervals, u: &[f32; LANES]) -> [f32; LANES] {
    let (mut i, mut t) = ([0u32; LANES], [0.0f32; LANES]);
    for k in 0..LANES {
        (i[k], t[k]) = table_position(u[k]);
    }
    let (below, above) = gather16_pairs(intervals, &i);
    let mut out = [0.0f32; LANES];
    for k in 0..LANES {
        out[k] = below[k] + (above[k] - below[k]) * t[k];
    }
    out
}

/// Where `u` in [0, 1] falls in a band table: the entry below it (at most
/// the last but one) and the fraction of the way to the next. In 32-bit
/// words, so sixteen lanes of it are one vector.
#[inline(always)]
fn table_position(u: f32) -> (u32, f32) {
    const LAST: f32 = BAND_TABLE as f32;
    // max and min drop NaN, so x is a number in [0, LAST].
    #[allow(clippy::manual_clamp)] // clamp would pass NaN through
    let x = (u * LAST).max(0.0).min(LAST);
    // SAFETY: x is finite and within [0, BAND_TABLE]. Unlike `as`, which
    // saturates and keeps the loop scalar, this converts a whole vector.
    let whole: u32 = unsafe { x.to_int_unchecked() };
    let i = whole.min(BAND_TABLE as u32 - 1);
    (i, x - i as f32)
}

impl Texture for GasSphere {
    texture_info!(
        "gas_sphere",
        "Gas sphere",
        "Integrates a fractal density along the ray's chord through a sphere, as emission"
    , with fractal);

    fn prepare(&self, params: &ParamSet) -> Box<dyn Shader> {
        let s = &self.specs;
        let (noise, table) = equalized_fractal(params, s, Space::Three);
        Box::new(Prepared {
            noise,
            table,
            radius: params.read(s, RADIUS).abs().max(1e-4),
            density: params.read(s, DENSITY).max(0.0),
            contrast: params.read(s, CONTRAST),
            bias: params.read(s, BIAS),
            steps: params.read(s, STEPS).clamp(1, 1024) as u32,
            color: params.read(s, GAS_COLOR),
            intensity: params.read(s, INTENSITY),
            see_through: params.read(s, SEE_THROUGH),
            bands: {
                let count = params.read(s, BANDS).max(0.0);
                let storms = params.read(s, STORMS).clamp(0, 8) as usize;
                let size = params.read(s, STORM_SIZE).clamp(1e-3, 2.0);
                (count > 0.0 || storms > 0).then(|| Bands {
                    count,
                    warp: params.read(s, BAND_WARP),
                    // Storms without bands swirl the one gas color.
                    pairs: {
                        let table = if count > 0.0 {
                            Bands::pair_table(&params.read(s, BAND_COLORS).prepare())
                        } else {
                            Box::new(params.read(s, GAS_COLOR).to_array().map(|c| [c; BAND_TABLE + 1]))
                        };
                        Box::new(std::array::from_fn(|c| *intervals(&table[c])))
                    },
                    uneven: intervals(&Bands::uneven_table()),
                    storms: (0..storms).map(|k| Storm::nth(k, size)).collect(),
                    storm_color: params.read(s, STORM_COLOR),
                })
            },
        })
    }
}

impl Prepared {
    /// The ray's entry and exit distances through the sphere, if it hits.
    fn chord(&self, origin: Vec3, dir: Vec3) -> Option<(f32, f32)> {
        let b = origin.dot(dir);
        let c = origin.length_squared() - self.radius * self.radius;
        let disc = b * b - c;
        if disc <= 0.0 {
            return None;
        }
        let root = disc.sqrt();
        let (t0, t1) = ((-b - root).max(0.0), -b + root);
        (t1 > t0).then_some((t0, t1))
    }

    /// Appends the midpoint-rule sample points along the ray's chord to
    /// `points` and returns the step; None, appending nothing, where the
    /// ray misses. A batch appends every chord to one list: no list per
    /// pixel.
    fn march_into(&self, ctx: &ShadingContext, points: &mut Vec<Vec3>) -> Option<f32> {
        let dir = ctx.ray_dir.try_normalize().unwrap_or(-ctx.n);
        let (t0, t1) = self.chord(ctx.ray_origin, dir)?;
        let dt = (t1 - t0) / self.steps as f32;
        points.extend((0..self.steps).map(|i| ctx.ray_origin + dir * (t0 + (i as f32 + 0.5) * dt)));
        Some(dt)
    }

    /// The optical depth of a step `dt` through gas of centred noise
    /// `centred`.
    fn step_depth(&self, centred: f32, dt: f32) -> f32 {
        let sigma = (self.bias + self.contrast * centred).max(0.0) * self.density;
        sigma * dt
    }

    /// Optical depth from the noise values along a chord: ∫ density ds by
    /// the midpoint rule, summed in march order.
    fn depth_from(&self, values: impl Iterator<Item = f32>, dt: f32, footprint: f32) -> f32 {
        let mean = self.table.mean_at_footprint(&self.noise, footprint);
        values.map(|v| self.step_depth(v - mean, dt)).sum()
    }

    /// The banded gas along a chord: its samples `points` with noise
    /// values `values`, composited front to back (each glows with its
    /// color, attenuated by the gas in front of it). Returns the glow and
    /// the optical depth.
    fn banded(&self, bands: &Bands, points: &[Vec3], values: &[f32], dt: f32, footprint: f32) -> (Vec3, f32) {
        let mean = self.table.mean_at_footprint(&self.noise, footprint);
        let centred: Vec<f32> = values.iter().map(|&v| v - mean).collect();
        let mut colors = vec![Vec3::ZERO; points.len()];
        bands.colors(points, &centred, &mut colors);
        let mut passed: Vec<f32> = centred.iter().map(|&c| self.step_depth(c, dt)).collect();
        let_through(&mut passed);
        composite(&colors, &passed)
    }

    /// The banded gas's look for its glow and the share of light its
    /// chord lets through.
    fn apply_banded(&self, s: &mut Surface, glow: Vec3, passed: f32) {
        s.color = Vec3::ZERO;
        if self.see_through {
            let absorbed = 1.0 - passed;
            s.opacity = absorbed;
            // The glow's average color over the gas that is there.
            s.emission = if absorbed > 1e-6 { glow * (self.intensity / absorbed) } else { Vec3::ZERO };
        } else {
            s.emission = glow * self.intensity;
        }
    }

    /// The gas's look for optical depth `tau`.
    fn apply(&self, s: &mut Surface, tau: f32) {
        let absorbed = 1.0 - (-tau).exp();
        s.color = Vec3::ZERO; // no shading: all the light is the gas's own
        if self.see_through {
            s.opacity = absorbed;
            s.emission = self.color * self.intensity;
        } else {
            s.emission = self.color * (self.intensity * absorbed);
        }
    }
}

/// A chord's samples of `colors`, each letting through the share
/// `passed` of the light behind it, composited front to back: each glows
/// by the light it absorbs, dimmed by all the gas in front of it. Returns
/// the glow and the share the whole chord lets through.
fn composite(colors: &[Vec3], passed: &[f32]) -> (Vec3, f32) {
    let (mut glow, mut through) = (Vec3::ZERO, 1.0f32);
    for (&color, &passed) in colors.iter().zip(passed) {
        glow += color * (through * (1.0 - passed));
        through *= passed;
    }
    (glow, through)
}

crate::simd::multiversion! {
    /// Each sample's optical depth in `depths` replaced by the share of
    /// light it lets through, e^(−depth): one vectorized pass for all the
    /// chords of a batch.
    fn let_through<>(depths: &mut [f32]) {
        for d in depths {
            *d = crate::fastmath::exp(-*d);
        }
    }
}

impl Shader for Prepared {
    fn shade(&self, ctx: &ShadingContext, s: &mut Surface) {
        if let Some(bands) = &self.bands {
            let mut points = Vec::new();
            let (glow, passed) = match self.march_into(ctx, &mut points) {
                Some(dt) => {
                    let values: Vec<f32> = points.iter().map(|&p| self.noise.value3(p, ctx.footprint)).collect();
                    self.banded(bands, &points, &values, dt, ctx.footprint)
                }
                None => (Vec3::ZERO, 1.0),
            };
            self.apply_banded(s, glow, passed);
            return;
        }
        let mut points = Vec::new();
        let tau = match self.march_into(ctx, &mut points) {
            Some(dt) => self.depth_from(points.iter().map(|&p| self.noise.value3(p, ctx.footprint)), dt, ctx.footprint),
            None => 0.0,
        };
        self.apply(s, tau);
    }

    fn shade_batch(&self, ctxs: &[ShadingContext], surfaces: &mut [Surface]) {
        // Every sample of every chord in one vectorized batch.
        // Sized for every chord at once: grown by doubling, the lists were
        // copied again and again.
        let most = ctxs.len() * self.steps as usize;
        let (mut points, mut footprints) = (Vec::with_capacity(most), Vec::with_capacity(most));
        let mut spans = Vec::with_capacity(ctxs.len());
        for ctx in ctxs {
            let start = points.len();
            let dt = self.march_into(ctx, &mut points).unwrap_or(0.0);
            footprints.resize(points.len(), ctx.footprint);
            spans.push((start, points.len(), dt));
        }
        let values = batch::fractal3_values_at(&self.noise, &points, &footprints);
        let Some(bands) = &self.bands else {
            for ((s, (start, end, dt)), ctx) in surfaces.iter_mut().zip(spans).zip(ctxs) {
                let tau = if end > start {
                    self.depth_from(values[start..end].iter().copied(), dt, ctx.footprint)
                } else {
                    0.0
                };
                self.apply(s, tau);
            }
            return;
        };
        // Centred with one mean per pixel (its samples share a footprint),
        // as `banded` centres one chord.
        // Written in place, chord by chord: pushing them, the lists'
        // lengths went through memory at every sample.
        let (mut centred, mut passed) = (vec![0.0; points.len()], vec![0.0; points.len()]);
        for (&(start, end, dt), ctx) in spans.iter().zip(ctxs) {
            let mean = self.table.mean_at_footprint(&self.noise, ctx.footprint);
            let chord = centred[start..end].iter_mut().zip(&mut passed[start..end]).zip(&values[start..end]);
            for ((c, p), n) in chord {
                *c = n - mean;
                *p = self.step_depth(*c, dt);
            }
        }
        let_through(&mut passed);
        let mut colors = vec![Vec3::ZERO; points.len()];
        bands.colors(&points, &centred, &mut colors);
        for (s, (start, end, _)) in surfaces.iter_mut().zip(spans) {
            let (glow, through) = composite(&colors[start..end], &passed[start..end]);
            self.apply_banded(s, glow, through);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mapping::{ColorSpace, ColorSpline, Interpolation};
    use crate::param::ParamValue;
    use crate::texture::tests::params_with;

    /// One lookup at a time: what each lane of [`lerp_lanes`] gives.
    fn lerp_table(table: &BandTable<f32>, u: f32) -> f32 {
        let (i, t) = table_position(u);
        let i = i as usize;
        table[i] + (table[i + 1] - table[i]) * t
    }

    /// A color table read at `u` in [0, 1], channel by channel as
    /// [`lerp_table`] reads one.
    fn lerp_color(table: &ColorTable, u: f32) -> Vec3 {
        Vec3::new(lerp_table(&table[0], u), lerp_table(&table[1], u), lerp_table(&table[2], u))
    }

    #[test]
    fn emission_grows_with_chord_length_for_a_constant_density() {
        let t = GasSphere::new();
        let p = params_with(&t.specs, "contrast = 0, bias = 1, density = 0.5");
        let shader = t.prepare(&p);
        // Rays along -Y at increasing distance from the centre: shorter chords.
        let mut last = f32::INFINITY;
        for offset in [0.0, 0.3, 0.6, 0.9, 0.99] {
            let origin = Vec3::new(offset, 5.0, 0.0);
            let hit = Vec3::new(offset, (1.0f32 - offset * offset).sqrt(), 0.0);
            let mut ctx = ShadingContext::at(hit, hit.normalize());
            ctx.ray_origin = origin;
            ctx.ray_dir = Vec3::NEG_Y;
            let mut s = Surface::base(&ctx);
            shader.shade(&ctx, &mut s);
            let chord = 2.0 * (1.0f32 - offset * offset).sqrt();
            // Constant density: optical depth = density · chord exactly.
            let expected = 1.5 * (1.0 - (-0.5 * chord).exp());
            assert!((s.emission.x - expected).abs() < 1e-4, "offset {offset}: {} vs {expected}", s.emission.x);
            assert!(s.emission.x < last);
            last = s.emission.x;
        }
    }

    #[test]
    fn the_density_keeps_its_level_when_octaves_or_the_kind_of_sum_change() {
        // The mean emission over the disc, for fBm and a (positive)
        // turbulence sum at few and many octaves: F is centred, so the
        // density's level is the bias in each case.
        let t = GasSphere::new();
        let mean_emission = |fractal: usize, octaves: f32| {
            let mut p = ParamSet::defaults(&t.specs);
            p.set("fractal", ParamValue::Choice(fractal));
            p.set("octaves", ParamValue::Float(octaves));
            let shader = t.prepare(&p);
            let mut sum = 0.0;
            for i in 0..400 {
                let (x, z) = ((i % 20) as f32 / 20.0 - 0.475, (i / 20) as f32 / 20.0 - 0.475);
                let mut ctx = ShadingContext::at(Vec3::new(x, -1.0, z), -Vec3::Y);
                ctx.ray_origin = Vec3::new(x, -4.0, z);
                ctx.ray_dir = Vec3::Y;
                let mut s = Surface::base(&ctx);
                shader.shade(&ctx, &mut s);
                sum += s.emission.x;
            }
            sum / 400.0
        };
        let reference = mean_emission(0, 5.0);
        for (fractal, octaves) in [(0, 2.0), (0, 9.0), (1, 3.0), (1, 8.0)] {
            let m = mean_emission(fractal, octaves);
            assert!(
                (m - reference).abs() < 0.12 * reference,
                "fractal {fractal}, {octaves} octaves: {m} vs {reference}"
            );
        }
    }

    /// A ray toward the sphere's centre from `dir` (unit), 5 radii out.
    fn toward_centre(dir: Vec3) -> ShadingContext {
        let mut ctx = ShadingContext::at(dir, dir);
        ctx.ray_origin = dir * 5.0;
        ctx.ray_dir = -dir;
        ctx
    }

    #[test]
    fn one_band_color_composites_to_the_plain_gas() {
        // Front-to-back compositing of one color is the plain gas's
        // color · (1 − e^(−τ)): the sum telescopes.
        let t = GasSphere::new();
        let plain = ParamSet::defaults(&t.specs);
        let mut banded = plain.clone();
        banded.set("bands", ParamValue::Float(7.0));
        let gas = plain.read(&t.specs, GAS_COLOR);
        let flat = ColorSpline::new(&[(0.0, gas), (1.0, gas)], Interpolation::Linear, ColorSpace::LinearRgb);
        banded.set("band_colors", ParamValue::Spline(flat));
        for see_through in [false, true] {
            let (mut a, mut b) = (plain.clone(), banded.clone());
            a.set("see_through", ParamValue::Bool(see_through));
            b.set("see_through", ParamValue::Bool(see_through));
            let (a, b) = (t.prepare(&a), t.prepare(&b));
            for k in 0..50 {
                let dir = Vec3::new((k as f32 * 0.7).sin(), -1.0, (k as f32 * 0.3).cos() - 0.5).normalize();
                let ctx = toward_centre(dir);
                let (mut x, mut y) = (Surface::base(&ctx), Surface::base(&ctx));
                a.shade(&ctx, &mut x);
                b.shade(&ctx, &mut y);
                assert!((x.emission - y.emission).abs().max_element() < 2e-4, "{} vs {}", x.emission, y.emission);
                assert!((x.opacity - y.opacity).abs() < 1e-5);
            }
        }
    }

    #[test]
    fn bands_change_with_latitude_and_storms_tint_their_eye() {
        let t = GasSphere::new();
        let mut p = params_with(&t.specs, "contrast = 0, bias = 2, density = 8, band_warp = 0, bands = 6");
        let shader = t.prepare(&p);
        let glow = |dir: Vec3| {
            let ctx = toward_centre(dir.normalize());
            let mut s = Surface::base(&ctx);
            shader.shade(&ctx, &mut s);
            s.emission
        };
        // Around a parallel nothing changes; along a meridian it does.
        let (mut around, mut along) = (0.0f32, 0.0f32);
        for k in 0..36 {
            let a = k as f32 * std::f32::consts::TAU / 36.0;
            around = around.max((glow(Vec3::new(a.cos(), a.sin(), 0.3)) - glow(Vec3::new(1.0, 0.0, 0.3))).length());
            along = along.max((glow(Vec3::new(1.0, 0.0, a.sin() * 0.9)) - glow(Vec3::new(1.0, 0.0, 0.0))).length());
        }
        assert!(around < 1e-3 && along > 0.2, "around a parallel {around}, along a meridian {along}");
        // A storm's eye takes the storm color; far from it the bands stay.
        p.set("storms", ParamValue::Int(1));
        let stormy = t.prepare(&p);
        let eye = Storm::nth(0, 0.16).centre;
        let ctx = toward_centre(eye);
        let mut s = Surface::base(&ctx);
        stormy.shade(&ctx, &mut s);
        let storm_color = p.read(&t.specs, STORM_COLOR);
        let intensity = p.read(&t.specs, INTENSITY);
        assert!((s.emission - storm_color * intensity).abs().max_element() < 0.02, "{} at the eye", s.emission);
        let far = -eye;
        let ctx = toward_centre(far);
        let (mut x, mut y) = (Surface::base(&ctx), Surface::base(&ctx));
        stormy.shade(&ctx, &mut x);
        shader.shade(&ctx, &mut y);
        assert!((x.emission - y.emission).abs().max_element() < 1e-4, "the far side is untouched");
        // Storms without bands swirl the one gas color: away from the eye
        // the gas glows as with neither.
        p.set("bands", ParamValue::Float(0.0));
        let (storms_only, plain) = (t.prepare(&p), {
            let mut q = p.clone();
            q.set("storms", ParamValue::Int(0));
            t.prepare(&q)
        });
        let (mut x, mut y) = (Surface::base(&ctx), Surface::base(&ctx));
        storms_only.shade(&ctx, &mut x);
        plain.shade(&ctx, &mut y);
        assert!(
            (x.emission - y.emission).abs().max_element() < 1e-3,
            "{} against the plain {}",
            x.emission,
            y.emission
        );
    }

    #[test]
    fn sixteen_lane_lookups_equal_one_at_a_time_at_every_level() {
        let table = Bands::uneven_table();
        let u: [f32; LANES] = std::array::from_fn(|k| k as f32 / 13.0 - 0.1);
        let u = [
            u,
            [
                f32::NAN,
                -0.0,
                1.0,
                1.0 + 1e-7,
                0.999_999,
                f32::INFINITY,
                0.5,
                0.25,
                0.0,
                1e-9,
                2.0,
                0.3,
                0.7,
                0.9,
                0.1,
                0.6,
            ],
        ];
        for level in crate::simd::available_levels() {
            crate::simd::with_forced_level(level, || {
                for u in &u {
                    let one_at_a_time = u.map(|u| lerp_table(&table, u).to_bits());
                    assert_eq!(lerp_lanes(&intervals(&table), u).map(f32::to_bits), one_at_a_time, "{level:?} {u:?}");
                }
            });
        }
    }

    #[test]
    fn the_band_tables_follow_the_spline_and_the_sine() {
        let t = GasSphere::new();
        let p = ParamSet::defaults(&t.specs);
        let spline = p.read(&t.specs, BAND_COLORS).prepare();
        let (pairs, uneven) = (Bands::pair_table(&spline), Bands::uneven_table());
        for i in 0..=1000 {
            let u = i as f32 / 1000.0;
            let exact = spline.eval(0.5 - 0.5 * (std::f32::consts::TAU * u).cos());
            assert!((lerp_color(&pairs, u) - exact).abs().max_element() < 2e-4, "u {u}");
            let wave = 0.18 * (std::f32::consts::TAU * 1.7 * u).sin();
            assert!((lerp_table(&uneven, u) - wave).abs() < 1e-4, "u {u}");
        }
        // At the knots, exactly.
        assert_eq!(lerp_table(&uneven, 0.0), uneven[0]);
        assert_eq!(
            lerp_color(&pairs, 1.0),
            Vec3::new(pairs[0][BAND_TABLE], pairs[1][BAND_TABLE], pairs[2][BAND_TABLE])
        );
        assert_eq!(lerp_color(&pairs, 0.0), spline.eval(0.0));
    }
}
