//! Image map: a picture (PNG, JPEG or EXR) laid on the surface, as the
//! chapter lays its utility textures (gamma, fade, weathering, hue) over
//! image maps. The picture is mapped by the surface's own UVs (a mesh's,
//! or each preview shape's map), or projected: planar onto XY, cylindrical
//! around Z, spherical from the origin (the maps of [`crate::uv`]). It
//! repeats or clamps at its edges, and is filtered by the footprint through
//! its mip levels (see [`crate::picture`]). Its alpha multiplies the
//! surface's opacity.

use std::path::Path;
use std::sync::Arc;

use glam::{Vec2, Vec3};

use super::{Shader, Texture, texture_info};
use crate::choice::choice;
use crate::handle::{Choose, File, Float};
use crate::param::{ParamSet, ParamSpec};
use crate::picture::{Picture, Wrap};
use crate::shading::{ShadingContext, Surface};
use crate::uv;

// The parameters, each id written once: a handle declares the spec and
// reads the value back.
const FILE: File = File::new("file");
const PROJECTION: Choose<Projection> = Choose::new("projection");
const SIZE: Float = Float::new("size");
const WRAP: Choose<Wrap> = Choose::new("wrap");

choice! {
    /// How the picture is laid on the surface.
    enum Projection {
        /// The surface's own map (a mesh's UVs).
        Uv = "uv",
        /// Onto XY.
        Planar = "planar",
        /// Around Z.
        Cylindrical = "cylindrical",
        /// From the origin.
        Spherical = "spherical",
    }
}

pub(crate) struct ImageMap {
    specs: Vec<ParamSpec>,
}

impl ImageMap {
    pub(crate) fn new() -> Self {
        Self {
            specs: vec![
                FILE.spec("Picture file", "PNG, JPEG or EXR; in a preset, relative to the preset's folder (none: mid gray)", ),
                PROJECTION.spec("Projection", "uv: the surface's own map (a mesh's UVs); planar onto XY; cylindrical around Z; spherical from the origin", Projection::Uv, ),
                SIZE.spec("Size", "World size of one repeat of the picture (planar)", 2.0, (0.05, 10.0))
                    .limited(1e-4, f32::INFINITY)
                    .with_unit("world units")
                    .only_when(PROJECTION, &[Projection::Planar]),
                WRAP.spec("Wrap at the edges", "Past its edges the picture repeats or its edge extends", Wrap::Tile, ),
            ],
        }
    }
}

struct Prepared {
    picture: Option<Arc<Picture>>,
    projection: Projection,
    size: f32,
    wrap: Wrap,
}

impl Texture for ImageMap {
    texture_info!(
        "image_map",
        "Image map",
        "A picture laid on the surface by its UVs or a projection, filtered by mip levels"
    );

    fn prepare(&self, params: &ParamSet) -> Box<dyn Shader> {
        let s = &self.specs;
        let file = params.read(s, FILE);
        Box::new(Prepared {
            // A picture that cannot be read shows mid gray; presets report
            // it when they load.
            picture: (!file.is_empty()).then(|| Picture::load(Path::new(&file)).ok()).flatten(),
            projection: params.read(s, PROJECTION),
            size: params.read(s, SIZE).abs().max(1e-4),
            wrap: params.read(s, WRAP),
        })
    }
}

impl Prepared {
    /// Where `ctx` is on the picture, and the world length of one unit of
    /// its u and of its v there (for the footprint).
    fn locate(&self, ctx: &ShadingContext) -> (Vec2, Vec2) {
        let (tau, pi) = (std::f32::consts::TAU, std::f32::consts::PI);
        match self.projection {
            Projection::Planar => {
                (Vec2::new(ctx.p.x / self.size + 0.5, 0.5 - ctx.p.y / self.size), Vec2::splat(self.size))
            }
            Projection::Cylindrical => {
                let r = ctx.p.truncate().length().max(1e-3);
                (uv::cylinder_uv(ctx.p), Vec2::new(tau * r, 2.0))
            }
            Projection::Spherical => {
                let (around, r) = (ctx.p.truncate().length().max(1e-3), ctx.p.length().max(1e-3));
                (uv::sphere_uv(ctx.p), Vec2::new(tau * around, pi * r))
            }
            // The surface's own map, at the size the geometry says it has.
            Projection::Uv => (ctx.uv, ctx.uv_scale),
        }
    }
}

impl Shader for Prepared {
    fn shade(&self, ctx: &ShadingContext, s: &mut Surface) {
        let Some(picture) = &self.picture else {
            s.color = Vec3::splat(0.5);
            return;
        };
        let (at, world) = self.locate(ctx);
        // The footprint in full-resolution texels, along the finer of the
        // picture's two directions (near a pole its u texels crowd
        // together; the v ones keep their size).
        let size = Vec2::new(picture.width() as f32, picture.height() as f32);
        let texels = (ctx.footprint * size / world.max(Vec2::splat(1e-6))).min_element();
        let c = picture.sample(at, texels, self.wrap);
        s.color = c.truncate().max(Vec3::ZERO);
        s.opacity *= c.w.clamp(0.0, 1.0);
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec4;

    use super::*;
    use crate::param::ParamValue;

    #[test]
    fn uv_and_planar_lookups_show_the_picture_s_texels() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("quad.png");
        let mut img = image::RgbaImage::new(2, 2);
        for (x, y, c) in [(0, 0, [255, 0, 0]), (1, 0, [0, 255, 0]), (0, 1, [0, 0, 255]), (1, 1, [255, 255, 255])] {
            img.put_pixel(x, y, image::Rgba([c[0], c[1], c[2], 255]));
        }
        img.save(&path).unwrap();
        let t = ImageMap::new();
        let mut params = ParamSet::defaults(&t.specs);
        params.set("file", ParamValue::File(path.display().to_string()));
        let shader = t.prepare(&params);
        let shade = |ctx: ShadingContext| {
            let mut s = Surface::base(&ctx);
            shader.shade(&ctx, &mut s);
            s.color
        };
        // Texel centres of the surface's UVs, at a tiny footprint.
        let mut ctx = ShadingContext::at(Vec3::ZERO, Vec3::Z);
        ctx.footprint = 1e-4;
        for (uv, color) in [((0.25, 0.25), Vec3::X), ((0.75, 0.25), Vec3::Y), ((0.25, 0.75), Vec3::Z)] {
            ctx.uv = Vec2::new(uv.0, uv.1);
            assert_eq!(shade(ctx), color, "{uv:?}");
        }
        // Planar: the picture's top left quarter is at (−½, ½) of a size-2 square.
        params.set("projection", ParamValue::of_choice(Projection::Planar));
        let planar = t.prepare(&params);
        let mut ctx = ShadingContext::at(Vec3::new(-0.5, 0.5, 0.0), Vec3::Z);
        ctx.footprint = 1e-4;
        let mut s = Surface::base(&ctx);
        planar.shade(&ctx, &mut s);
        assert_eq!(s.color, Vec3::X);
        // Far away, the picture's mean.
        ctx.footprint = 100.0;
        let mut s = Surface::base(&ctx);
        planar.shade(&ctx, &mut s);
        let mean = Vec4::new(0.5, 0.5, 0.5, 1.0).truncate();
        assert!((s.color - mean).abs().max_element() < 1e-6, "{}", s.color);
    }

    #[test]
    fn without_a_picture_it_is_mid_gray() {
        let t = ImageMap::new();
        let shader = t.prepare(&ParamSet::defaults(&t.specs));
        let ctx = ShadingContext::at(Vec3::ZERO, Vec3::Z);
        let mut s = Surface::base(&ctx);
        shader.shade(&ctx, &mut s);
        assert_eq!(s.color, Vec3::splat(0.5));
    }
}
