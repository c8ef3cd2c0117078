//! The texture library: stateless texture kinds that declare their
//! parameters as data and prepare a shader from a parameter set.
//!
//! Each texture lives in its own file; [`registry`] lists them all. Their
//! default color splines are data, in `palettes.toml`, written as presets
//! write them.

mod basketball;
mod batch;
mod brick_wall;
mod canyons;
mod cellular_stones;
mod checker_tiles;
mod common;
mod dragon_scales;
mod gamma;
mod gas_sphere;
mod hex_tiles;
mod hue_rotate;
mod image_map;
mod led_display;
mod mandelbrot;
mod marble;
mod noise_color;
mod palettes;
mod radar;
mod solid_fade;
mod tiles;
mod time_noise;
mod weathering;

#[cfg(test)]
mod tests;

/// The identity half of a [`Texture`] impl: id, label, doc and the spec
/// table kept in the texture's `specs` field.
macro_rules! texture_info {
    ($id:literal, $label:literal, $doc:literal) => {
        fn id(&self) -> &'static str {
            $id
        }
        fn label(&self) -> &'static str {
            $label
        }
        fn doc(&self) -> &'static str {
            $doc
        }
        fn params(&self) -> &[crate::param::ParamSpec] {
            &self.specs
        }
    };
    // A texture built on the common noise parameters (`common::noise_specs`)
    // also says which fractal they describe, for the plots.
    ($id:literal, $label:literal, $doc:literal, with fractal) => {
        texture_info!($id, $label, $doc);
        fn fractal(&self, params: &crate::param::ParamSet) -> Option<crate::fractal::Fractal> {
            Some(crate::texture::common::fractal(params, &self.specs))
        }
    };
}
use texture_info;

use std::sync::OnceLock;

use crate::param::{ParamSet, ParamSpec};
use crate::shading::{ShadingContext, Surface};

#[cfg(test)]
pub(crate) use common::{BasisChoice, FractalChoice};

/// A kind of texture: its identity, its parameter table, and how to turn
/// parameter values into a shader.
pub trait Texture: Send + Sync {
    /// Stable id used in presets and on the command line.
    fn id(&self) -> &'static str;
    /// Human name for menus.
    fn label(&self) -> &'static str;
    /// One line saying what it does.
    fn doc(&self) -> &'static str;
    /// The parameter table.
    fn params(&self) -> &[ParamSpec];
    /// Derives everything needed to shade (tables, rotations, spatial
    /// indices) once from `params`.
    fn prepare(&self, params: &ParamSet) -> Box<dyn Shader>;
    /// The shader for the tile mapping's square, `tile` world units on a
    /// side ([`crate::tile`]), and what it changed for it: textures made
    /// of figures snap them to a whole number per tile, so they repeat
    /// exactly. Others are prepared as always.
    fn prepare_tiled(&self, params: &ParamSet, tile: f32) -> (Box<dyn Shader>, Option<String>) {
        let _ = tile;
        (self.prepare(params), None)
    }
    /// Whether the texture changes with time (the previewer offers play).
    fn animated(&self) -> bool {
        false
    }
    /// The fractal noise `params` make this texture sum, for textures built
    /// on one (the histogram and equalization plots show it).
    fn fractal(&self, params: &ParamSet) -> Option<crate::fractal::Fractal> {
        let _ = params;
        None
    }
    /// The profile of the joints `params` give, for textures with ridged
    /// joints (the profile plot).
    fn ridge_profile(&self, params: &ParamSet) -> Option<crate::bump::RidgeProfile> {
        let _ = params;
        None
    }
    /// The transition mapping `params` apply, for textures that use one
    /// (the transition plot).
    fn transition(&self, params: &ParamSet) -> Option<crate::mapping::Transition> {
        let _ = params;
        None
    }
}

/// A prepared texture, shared by every thread that shades with it.
pub trait Shader: Send + Sync {
    /// Modifies `surface` at `ctx`.
    fn shade(&self, ctx: &ShadingContext, surface: &mut Surface);

    /// Modifies many surfaces at once; must equal [`Shader::shade`] per
    /// point, bit for bit. Textures built on fractal noise override it to
    /// evaluate the noise for the whole batch with the vectorized fractal
    /// sums.
    fn shade_batch(&self, ctxs: &[ShadingContext], surfaces: &mut [Surface]) {
        for (ctx, s) in ctxs.iter().zip(surfaces) {
            self.shade(ctx, s);
        }
    }
}

/// Every texture, in menu order.
#[must_use]
pub fn registry() -> &'static [Box<dyn Texture>] {
    static REGISTRY: OnceLock<Vec<Box<dyn Texture>>> = OnceLock::new();
    REGISTRY.get_or_init(|| {
        vec![
            Box::new(noise_color::NoiseColor::new()),
            Box::new(marble::Marble::new()),
            Box::new(canyons::Canyons::new()),
            Box::new(checker_tiles::CheckerTiles::new()),
            Box::new(hex_tiles::HexTiles::new()),
            Box::new(brick_wall::BrickWall::new()),
            Box::new(cellular_stones::CellularStones::new()),
            Box::new(weathering::Weathering::new()),
            Box::new(gamma::Gamma::new()),
            Box::new(solid_fade::SolidFade::new()),
            Box::new(hue_rotate::HueRotate::new()),
            Box::new(led_display::LedDisplay::new()),
            Box::new(radar::Radar::new()),
            Box::new(mandelbrot::Mandelbrot::new()),
            Box::new(gas_sphere::GasSphere::new()),
            Box::new(basketball::Basketball::new()),
            Box::new(time_noise::TimeNoise::new()),
            Box::new(dragon_scales::DragonScales::new()),
            Box::new(image_map::ImageMap::new()),
        ]
    })
}

/// The texture with `id`.
#[must_use]
pub fn find_texture(id: &str) -> Option<&'static dyn Texture> {
    registry().iter().find(|t| t.id() == id).map(AsRef::as_ref)
}
