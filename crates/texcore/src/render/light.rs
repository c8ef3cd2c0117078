//! How the preview lights a surface: a key light the user drags, a soft
//! sky-and-ground environment so the side away from the key still reads,
//! highlights whose size and strength follow the surface's roughness and
//! specular reflectance, and a tone map that rolls bright light off
//! instead of clipping it to white.
//!
//! This is the preview's look only: bakes write the surface's channels
//! linear and unlit.

use glam::Vec3;

use crate::fastmath;
use crate::shading::Surface;

/// The lights of a preview scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// Unit direction toward the key light.
    pub direction: Vec3,
    /// The key light's strength: a white matte surface facing it reflects
    /// this much (linear).
    pub key: f32,
    /// Light from the sky, arriving from +Z (linear RGB).
    pub sky: Vec3,
    /// Light from the ground, arriving from −Z (linear RGB).
    pub ground: Vec3,
    /// Scale of every highlight: 1 shows the surfaces' specular
    /// reflectance as it is, 0 turns highlights off.
    pub specular: f32,
}

impl Default for Light {
    /// A white key from the upper left and in front, a cool sky, a warm
    /// dark ground: the classic studio of a material preview.
    fn default() -> Self {
        Self {
            direction: Vec3::new(-0.5, -0.8, 0.6).normalize(),
            key: 0.9,
            sky: Vec3::new(0.30, 0.34, 0.42),
            ground: Vec3::new(0.13, 0.115, 0.10),
            specular: 1.0,
        }
    }
}

impl Light {
    /// The environment's light reaching a surface of unit normal `n`
    /// (the irradiance of a sky over a ground, each uniform): the two
    /// blended by how far `n` faces up.
    #[inline(always)]
    #[must_use]
    pub fn environment(&self, n: Vec3) -> Vec3 {
        self.ground.lerp(self.sky, (0.5 + 0.5 * n.z).clamp(0.0, 1.0))
    }

    /// The light `surface` sends back along `-ray_dir`, before the tone
    /// map: diffuse from the key and the environment, the key's highlight
    /// and the environment's reflection, and the surface's emission.
    #[inline(always)]
    #[must_use]
    pub fn radiance(&self, ray_dir: Vec3, surface: &Surface) -> Vec3 {
        let n = surface.normal;
        let to_eye = -ray_dir;
        let n_dot_l = n.dot(self.direction).max(0.0);
        let diffuse = surface.color * (self.environment(n) + Vec3::splat(self.key * n_dot_l));
        let specular = surface.specular.clamp(0.0, 1.0);
        let (f0, grazing) = (reflectance(specular), (2.0 * specular).min(1.0));
        let roughness = surface.roughness.clamp(0.0, 1.0);
        // Normalized Blinn-Phong: the lobe narrows and brightens as the
        // surface gets glossier, reflecting the same energy. Branch-free
        // (a batch of pixels vectorizes): where the key is behind the
        // surface, n·l = 0 zeroes the highlight.
        let half = (self.direction + to_eye).normalize_or_zero();
        let s = blinn_phong_exponent(roughness);
        let lobe = (s + 8.0) / 8.0 * fastmath::pow(n.dot(half).max(0.0), s);
        let highlight = self.key * n_dot_l * fresnel(f0, grazing, half.dot(to_eye).max(0.0)) * lobe;
        // The environment seen in the surface: strongest at grazing angles
        // (Fresnel), gone as the surface turns matte.
        let reflected = to_eye.reflect(n);
        let gloss = (1.0 - roughness) * (1.0 - roughness);
        let sheen = self.environment(reflected) * (fresnel(f0, grazing, n.dot(to_eye).max(0.0)) * gloss);
        diffuse + (Vec3::splat(highlight) + sheen) * self.specular + surface.emission
    }

    /// What the eye sees of `surface` along `ray_dir` over the background
    /// `bg`: its [`Light::radiance`] composited by opacity, then
    /// [`tone_map`]ped for the screen.
    #[inline(always)]
    #[must_use]
    pub fn lit(&self, ray_dir: Vec3, surface: &Surface, bg: Vec3) -> Vec3 {
        tone_map(self.composite(ray_dir, surface, bg))
    }

    /// The light reaching the eye from `surface` along `ray_dir` over the
    /// background `bg`, before the tone map: its [`Light::radiance`]
    /// composited by opacity.
    #[inline(always)]
    #[must_use]
    pub fn composite(&self, ray_dir: Vec3, surface: &Surface, bg: Vec3) -> Vec3 {
        let alpha = surface.opacity.clamp(0.0, 1.0);
        bg * (1.0 - alpha) + self.radiance(ray_dir, surface) * alpha
    }

    /// [`Light::lit`] of many pixels at once: `out[i]` holds the
    /// background of pixel `i` of `pixels` and receives what the eye sees
    /// there, bit for bit what `lit` gives, computed [`LANES`] pixels at a
    /// time with the instruction set the processor has.
    pub fn lit_batch<P: Pixels>(&self, pixels: &P, out: &mut [Vec3]) {
        lit_lanes(self, pixels, out);
    }
}

/// Pixels a batch is lit in: a pixel's view direction and its surface.
pub trait Pixels {
    /// The primary ray's direction at pixel `i`.
    fn ray_dir(&self, i: usize) -> Vec3;
    /// The surface at pixel `i`.
    fn surface(&self, i: usize) -> &Surface;
}

/// Pixels from two parallel slices.
pub struct RaysAndSurfaces<'a> {
    /// Each pixel's ray direction.
    pub rays: &'a [Vec3],
    /// Each pixel's surface.
    pub surfaces: &'a [Surface],
}

impl Pixels for RaysAndSurfaces<'_> {
    #[inline(always)]
    fn ray_dir(&self, i: usize) -> Vec3 {
        self.rays[i]
    }
    #[inline(always)]
    fn surface(&self, i: usize) -> &Surface {
        &self.surfaces[i]
    }
}

/// Pixels lit together: a multiple of every vector width.
pub const LANES: usize = 16;

/// The surfaces of [`LANES`] pixels and their view directions,
/// lane-major: each field one array, so the loop over lanes reads and
/// writes contiguous memory and vectorizes. A relight keeps a finished
/// render's surfaces in this form, so lighting them again needs no
/// transposition.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct SurfaceLanes {
    rays: [[f32; LANES]; 3],
    normals: [[f32; LANES]; 3],
    colors: [[f32; LANES]; 3],
    emissions: [[f32; LANES]; 3],
    opacities: [f32; LANES],
    roughnesses: [f32; LANES],
    speculars: [f32; LANES],
}

/// Three channels of [`LANES`] pixels, lane-major.
pub(crate) type ColorLanes = [[f32; LANES]; 3];

impl SurfaceLanes {
    /// Puts the pixel seen along `ray_dir` with `surface` in lane `k`.
    #[inline(always)]
    pub(crate) fn set(&mut self, k: usize, ray_dir: Vec3, surface: &Surface) {
        put(&mut self.rays, k, ray_dir);
        put(&mut self.normals, k, surface.normal);
        put(&mut self.colors, k, surface.color);
        put(&mut self.emissions, k, surface.emission);
        self.opacities[k] = surface.opacity;
        self.roughnesses[k] = surface.roughness;
        self.speculars[k] = surface.specular;
    }

    /// [`Light::lit`] of every lane over its background, the unused lanes
    /// of a short chunk included (they light zeros, harmlessly).
    #[inline(always)]
    pub(crate) fn lit(&self, light: &Light, backgrounds: &ColorLanes) -> ColorLanes {
        let mut shown = [[0.0f32; LANES]; 3];
        for k in 0..LANES {
            let surface = Surface {
                color: get(&self.colors, k),
                normal: get(&self.normals, k),
                emission: get(&self.emissions, k),
                opacity: self.opacities[k],
                height: 0.0,
                roughness: self.roughnesses[k],
                specular: self.speculars[k],
            };
            put(&mut shown, k, light.composite(get(&self.rays, k), &surface, get(backgrounds, k)));
        }
        tone_map_lanes(&mut shown);
        shown
    }
}

/// [`tone_map`] of every lane of `colors`, in place. Most chunks of a
/// preview lie below the tone map's knee in every lane, where the curve
/// only clamps negatives: those skip it (the same bits; a chunk with one
/// bright lane takes the curve in every lane).
#[inline(always)]
fn tone_map_lanes(colors: &mut ColorLanes) {
    // Whether a lane's brightest channel, as tone_map finds it (negatives
    // and NaN count as 0), passes the knee or is infinite.
    let bright = (0..LANES).fold(0u32, |any, k| {
        let peak = get(colors, k).max(Vec3::ZERO).max_element();
        any | u32::from(peak > TONE_KNEE)
    });
    for k in 0..LANES {
        let c = get(colors, k);
        put(colors, k, if bright == 0 { c.max(Vec3::ZERO) } else { tone_map(c) });
    }
}

/// Sets lane `k` of `arrays` to `v`.
#[inline(always)]
pub(crate) fn put(arrays: &mut ColorLanes, k: usize, v: Vec3) {
    (arrays[0][k], arrays[1][k], arrays[2][k]) = (v.x, v.y, v.z);
}

/// Lane `k` of `arrays`.
#[inline(always)]
pub(crate) fn get(arrays: &ColorLanes, k: usize) -> Vec3 {
    Vec3::new(arrays[0][k], arrays[1][k], arrays[2][k])
}

crate::simd::multiversion! {
    fn lit_lanes<P: Pixels>(light: &Light, pixels: &P, out: &mut [Vec3]) {
        for (c, chunk) in out.chunks_mut(LANES).enumerate() {
            let (mut lanes, mut backgrounds) = (SurfaceLanes::default(), [[0.0f32; LANES]; 3]);
            for (k, bg) in chunk.iter().enumerate() {
                let i = c * LANES + k;
                lanes.set(k, pixels.ray_dir(i), pixels.surface(i));
                put(&mut backgrounds, k, *bg);
            }
            let shown = lanes.lit(light, &backgrounds);
            for (k, px) in chunk.iter_mut().enumerate() {
                *px = get(&shown, k);
            }
        }
    }
}

/// The reflectance at normal incidence of a surface of `specular` (see
/// [`Surface::specular`]): 0.08 × specular, so 0.5 gives the 4% of
/// common dielectrics.
#[inline(always)]
#[must_use]
pub fn reflectance(specular: f32) -> f32 {
    0.08 * specular.clamp(0.0, 1.0)
}

/// Schlick's approximation of Fresnel reflectance at `cos` from the
/// normal, for reflectance `f0` head-on, its rise toward grazing angles
/// scaled by `grazing` (1 for Schlick's curve; a layer's specular below
/// 0.5 fades it, so specular 0 reflects nothing).
#[inline(always)]
#[must_use]
pub fn fresnel(f0: f32, grazing: f32, cos: f32) -> f32 {
    let m = (1.0 - cos).clamp(0.0, 1.0);
    let m2 = m * m;
    f0 + (1.0 - f0) * grazing * m2 * m2 * m
}

/// The Blinn-Phong exponent that matches a microfacet roughness:
/// α = roughness² and s = 2/α² − 2 (Walter et al. 2007), kept between
/// 1 (matte) and 2048 so glossy highlights stay a few pixels wide.
#[inline(always)]
#[must_use]
pub fn blinn_phong_exponent(roughness: f32) -> f32 {
    let alpha = roughness.clamp(0.0, 1.0).powi(2).max(1e-3);
    (2.0 / (alpha * alpha) - 2.0).clamp(1.0, 2048.0)
}

/// Where the tone map's shoulder starts: colors whose brightest channel
/// is below it are shown as they are.
pub const TONE_KNEE: f32 = 0.8;

/// The screen color of linear color `c`: unchanged while its brightest
/// channel is at most [`TONE_KNEE`]; above, that channel rolls off along
/// `knee + (1 − knee)(1 − e^(−t))` (t its excess over the shoulder's
/// width), which meets the identity with the same slope and approaches
/// 1 without passing it, and the other channels are scaled with it, so a bright
/// emission keeps its hue instead of clipping to white. Negative
/// channels become 0.
///
/// ```
/// use texcore::glam::Vec3;
/// use texcore::render::tone_map;
/// assert_eq!(tone_map(Vec3::new(0.5, 0.2, 0.1)), Vec3::new(0.5, 0.2, 0.1));
/// let hot = tone_map(Vec3::new(6.0, 2.0, 0.5));
/// assert!(hot.x <= 1.0 && (hot.y / hot.x - 1.0 / 3.0).abs() < 1e-6);
/// ```
#[inline(always)]
#[must_use]
pub fn tone_map(c: Vec3) -> Vec3 {
    // max() takes 0 over NaN, so peak is a number. Branch-free, for
    // batches: both sides are computed and one is kept.
    let c = c.max(Vec3::ZERO);
    let peak = c.max_element();
    let width = 1.0 - TONE_KNEE;
    // e^(−t) as 2^(−t log₂ e), the division by the width folded into
    // the constant.
    let shown = TONE_KNEE + width * (1.0 - fastmath::exp2((TONE_KNEE - peak) * (std::f32::consts::LOG2_E / width)));
    // The brightest channel exactly on the curve (a product rounds), the
    // others scaled with it.
    let rolled = Vec3::select(c.cmpeq(Vec3::splat(peak)), Vec3::splat(shown), c * (shown / peak));
    let rolled = if peak.is_finite() { rolled } else { Vec3::ONE };
    if peak <= TONE_KNEE { c } else { rolled }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shading::ShadingContext;

    fn surface(normal: Vec3) -> Surface {
        let mut s = Surface::base(&ShadingContext::at(Vec3::ZERO, normal));
        s.color = Vec3::splat(0.8);
        s
    }

    #[test]
    fn the_tone_map_is_the_identity_below_its_knee_and_rolls_off_smoothly_above() {
        for i in 0..=80 {
            let v = i as f32 / 100.0;
            assert_eq!(tone_map(Vec3::new(v, v * 0.5, 0.0)), Vec3::new(v, v * 0.5, 0.0));
        }
        // Slope 1 on both sides of the knee, monotone, never above 1.
        let curve = |x: f32| tone_map(Vec3::splat(x)).x;
        let e = 1e-3;
        let left = (curve(TONE_KNEE) - curve(TONE_KNEE - e)) / e;
        let right = (curve(TONE_KNEE + e) - curve(TONE_KNEE)) / e;
        assert!((left - 1.0).abs() < 1e-2 && (right - 1.0).abs() < 1e-2, "{left} {right}");
        let mut last = curve(TONE_KNEE);
        for i in 1..2000 {
            let x = TONE_KNEE + i as f32 * 0.01;
            let y = curve(x);
            assert!(y >= last && y <= 1.0, "{x}: {y}");
            last = y;
        }
        assert!(curve(1.0) > 0.9 && curve(2.0) > 0.99, "bright surfaces stay bright");
        // Hue kept: the channels keep their ratios.
        let hot = tone_map(Vec3::new(6.0, 2.0, 0.5));
        assert!((hot.y / hot.x - 1.0 / 3.0).abs() < 1e-6 && (hot.z / hot.x - 1.0 / 12.0).abs() < 1e-6, "{hot}");
        assert_eq!(tone_map(Vec3::new(-1.0, 0.2, f32::NAN)).x, 0.0);
        assert_eq!(tone_map(Vec3::splat(f32::INFINITY)), Vec3::ONE);
    }

    #[test]
    fn fresnel_and_the_exponent_meet_their_definitions() {
        assert_eq!(fresnel(0.04, 1.0, 1.0), 0.04);
        assert_eq!(fresnel(0.04, 1.0, 0.0), 1.0);
        assert!((fresnel(0.04, 1.0, 0.5) - (0.04 + 0.96 * 0.5f32.powi(5))).abs() < 1e-7);
        assert_eq!(fresnel(0.0, 0.0, 0.0), 0.0, "no reflectance, nothing at grazing either");
        assert_eq!(reflectance(0.5), 0.04);
        // s = 2/α² − 2 with α = r²: r = 0.5 gives α = 1/4, s = 30.
        assert!((blinn_phong_exponent(0.5) - 30.0).abs() < 1e-4);
        assert_eq!(blinn_phong_exponent(1.0), 1.0);
        assert_eq!(blinn_phong_exponent(0.0), 2048.0);
        let mut last = f32::INFINITY;
        for i in 0..=100 {
            let s = blinn_phong_exponent(i as f32 / 100.0);
            assert!(s <= last, "glossier is sharper");
            last = s;
        }
    }

    #[test]
    fn the_environment_lights_what_the_key_does_not() {
        let light = Light::default();
        let up = light.radiance(-Vec3::Z, &surface(Vec3::Z));
        let down = light.radiance(Vec3::Z, &surface(-Vec3::Z));
        let away = surface(-light.direction);
        let shadow = light.radiance(light.direction, &away);
        assert!(shadow.min_element() > 0.05, "the side away from the key is not black: {shadow}");
        assert!(up.z > down.z && up.z / up.x > down.z / down.x, "the sky is above and bluer: {up} {down}");
    }

    #[test]
    fn highlights_follow_roughness_and_specular() {
        let light = Light { direction: Vec3::Z, ..Light::default() };
        // Seen along the mirror direction of the key, and a little off it.
        let peak = |roughness: f32, specular: f32, tilt: f32| {
            let mut s = surface(Vec3::Z);
            s.color = Vec3::ZERO;
            (s.roughness, s.specular) = (roughness, specular);
            let view = Vec3::new(tilt.sin(), 0.0, -tilt.cos());
            light.radiance(view, &s).x
        };
        assert!(peak(0.2, 0.5, 0.0) > 4.0 * peak(0.7, 0.5, 0.0), "glossy highlights are brighter");
        assert!(peak(0.2, 0.5, 0.3) < 0.1 * peak(0.2, 0.5, 0.0), "and narrower");
        assert!(peak(0.7, 0.5, 0.3) > 0.3 * peak(0.7, 0.5, 0.0), "rough ones spread");
        assert!((peak(0.5, 1.0, 0.0) / peak(0.5, 0.5, 0.0) - 2.0).abs() < 0.05, "reflectance scales them");
        assert_eq!(peak(0.5, 0.0, 0.0), 0.0, "no specular, no highlight");
        let off = Light { specular: 0.0, ..light };
        let mut s = surface(Vec3::Z);
        s.color = Vec3::ZERO;
        assert_eq!(off.radiance(-Vec3::Z, &s), Vec3::ZERO);
    }

    #[test]
    fn bright_emission_keeps_its_hue_on_screen() {
        let mut s = surface(Vec3::Z);
        (s.color, s.specular, s.emission) = (Vec3::ZERO, 0.0, Vec3::new(8.0, 3.0, 0.5));
        let shown = Light::default().lit(-Vec3::Z, &s, Vec3::ZERO);
        assert!(shown.x <= 1.0 && shown.x > 0.99, "{shown}");
        assert!((shown.y / shown.x - 3.0 / 8.0).abs() < 1e-3, "orange stays orange: {shown}");
    }

    #[test]
    fn specular_zero_reflects_nothing_even_at_grazing_angles() {
        let light = Light::default();
        let mut s = surface(Vec3::Z);
        (s.color, s.specular, s.roughness) = (Vec3::ZERO, 0.0, 0.1);
        let grazing = Vec3::new(0.0, 0.999, -0.045).normalize();
        assert_eq!(light.radiance(grazing, &s), Vec3::ZERO);
        s.specular = 0.5;
        assert!(light.radiance(grazing, &s).x > 0.1, "a glossy surface mirrors the sky at grazing angles");
    }

    #[test]
    fn batches_light_every_pixel_as_lit_does_at_every_simd_level() {
        let mut rng = crate::hash::SplitMix64::new(7);
        let unit = |rng: &mut crate::hash::SplitMix64| {
            Vec3::new(rng.next_f32() - 0.5, rng.next_f32() - 0.5, rng.next_f32() - 0.5).normalize_or(Vec3::Z)
        };
        let (mut rays, mut surfaces, mut backgrounds) = (Vec::new(), Vec::new(), Vec::new());
        for i in 0..1000 {
            let mut s = surface(unit(&mut rng));
            // The first half dim (whole chunks below the tone map's knee),
            // the second bright (chunks that roll off).
            let (scale, glow) = if i < 500 { (0.4, 0.02) } else { (1.5, if i % 7 == 0 { 9.0 } else { 0.1 }) };
            s.color = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * scale;
            s.emission = Vec3::splat(rng.next_f32() * glow);
            (s.opacity, s.roughness, s.specular) = (rng.next_f32() * 1.2, rng.next_f32(), rng.next_f32());
            if i % 97 == 0 {
                s.color.x = f32::NAN;
            }
            rays.push(unit(&mut rng));
            surfaces.push(s);
            backgrounds.push(Vec3::splat(rng.next_f32() * 0.1));
        }
        let light = Light::default();
        let one_by_one: Vec<Vec3> =
            rays.iter().zip(&surfaces).zip(&backgrounds).map(|((r, s), bg)| light.lit(*r, s, *bg)).collect();
        // Both kinds of chunk, as the tone map sees them: none of whose
        // pixels passes the knee, and some.
        let dim = one_by_one.chunks(LANES).filter(|c| c.iter().all(|p| p.max_element() <= TONE_KNEE)).count();
        assert!(dim > 5 && dim < 50, "{dim} dim chunks of 63");
        for level in crate::simd::available_levels() {
            for len in [1000, 999, 17, 1] {
                let mut out = backgrounds[..len].to_vec();
                let pixels = RaysAndSurfaces { rays: &rays[..len], surfaces: &surfaces[..len] };
                crate::simd::with_forced_level(level, || light.lit_batch(&pixels, &mut out));
                for (i, (a, b)) in out.iter().zip(&one_by_one).enumerate() {
                    assert_eq!(a.to_array().map(f32::to_bits), b.to_array().map(f32::to_bits), "{level:?} pixel {i}");
                }
            }
        }
    }
}
