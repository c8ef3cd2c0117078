//! What a texture is given at a sample and what it may change.

use glam::{Vec2, Vec3};

use crate::bump::BumpMethod;

/// Everything a texture knows about one shading sample. Passed by value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadingContext {
    /// Object-space point being shaded.
    pub p: Vec3,
    /// Unit geometric normal there.
    pub n: Vec3,
    /// Where the viewing ray starts (object space).
    pub ray_origin: Vec3,
    /// Unit direction of the viewing ray.
    pub ray_dir: Vec3,
    /// Surface parameterization, when the geometry has one.
    pub uv: Vec2,
    /// World length of one unit of `uv`'s u and of its v there (1 where
    /// unknown): a texture that reads `uv` sees `footprint / uv_scale` of
    /// its map per pixel.
    pub uv_scale: Vec2,
    /// Animation time in seconds.
    pub time: f32,
    /// World size of one final pixel at `p` (0: no antialiasing).
    pub footprint: f32,
    /// Mean curvature (1/radius) where the geometry knows it.
    pub curvature: Option<f32>,
    /// How bump-mapping textures tilt the normal.
    pub bump: BumpMethod,
}

impl ShadingContext {
    /// A context at `p` with normal `n`, seen head-on from 4 units away,
    /// at time 0, with no footprint.
    #[must_use]
    pub fn at(p: Vec3, n: Vec3) -> Self {
        let n = n.try_normalize().unwrap_or(Vec3::Z);
        Self {
            p,
            n,
            ray_origin: p + n * 4.0,
            ray_dir: -n,
            uv: Vec2::ZERO,
            uv_scale: Vec2::ONE,
            time: 0.0,
            footprint: 0.0,
            curvature: None,
            bump: BumpMethod::SurfaceGradient,
        }
    }
}

/// The attributes textures modify ("color" in the chapter means any of them).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surface {
    /// Diffuse color, linear RGB.
    pub color: Vec3,
    /// Shading normal (unit).
    pub normal: Vec3,
    /// Emitted light, linear RGB, added without shading.
    pub emission: Vec3,
    /// 1 opaque, 0 fully transparent.
    pub opacity: f32,
    /// The height field bump mapping used, in world units (a displacement
    /// map baked from it matches the bump shading).
    pub height: f32,
    /// Specular roughness, 0 (mirror-like highlight) to 1 (matte).
    pub roughness: f32,
    /// Specular reflectance, 0 (none) to 1, where 0.5 is the 4% of
    /// glass, stone and paint seen head-on (Blender's convention: the
    /// reflectance at normal incidence is 0.08 × specular).
    pub specular: f32,
}

/// One quantity of a [`Surface`] as a map stores it: what `bake` writes
/// and what the previewer shows beside the lit surface.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MapChannel {
    /// Diffuse color (linear RGB; sRGB in PNG) and opacity.
    Color,
    /// The shading normal (object or tangent space).
    Normal,
    /// The bump height field, world units.
    Height,
    /// Specular roughness, 0 (glossy) to 1 (matte).
    Roughness,
    /// Specular level, 0 (no reflection) to 1; 0.5 reflects 4% head-on
    /// (Blender's convention: F0 = 0.08 · specular).
    Specular,
    /// Emitted light.
    Emission,
    /// Opacity.
    Opacity,
}

impl MapChannel {
    /// Every channel, in menu order (and the order of a material set).
    pub const ALL: [MapChannel; 7] = [
        MapChannel::Color,
        MapChannel::Normal,
        MapChannel::Height,
        MapChannel::Roughness,
        MapChannel::Specular,
        MapChannel::Emission,
        MapChannel::Opacity,
    ];

    /// Its lowercase name, as the command line and saved sessions spell it.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            MapChannel::Color => "color",
            MapChannel::Normal => "normal",
            MapChannel::Height => "height",
            MapChannel::Roughness => "roughness",
            MapChannel::Specular => "specular",
            MapChannel::Emission => "emission",
            MapChannel::Opacity => "opacity",
        }
    }

    /// The channel called `name`.
    ///
    /// ```
    /// use texcore::MapChannel;
    /// for c in MapChannel::ALL {
    ///     assert_eq!(MapChannel::from_name(c.name()), Some(c));
    /// }
    /// assert_eq!(MapChannel::from_name("lit"), None);
    /// ```
    #[must_use]
    pub fn from_name(name: &str) -> Option<MapChannel> {
        MapChannel::ALL.into_iter().find(|c| c.name() == name)
    }

    /// Values per texel in a map (1 gray, 3 RGB).
    #[must_use]
    pub fn components(self) -> usize {
        match self {
            MapChannel::Height | MapChannel::Opacity | MapChannel::Roughness | MapChannel::Specular => 1,
            MapChannel::Color | MapChannel::Normal | MapChannel::Emission => 3,
        }
    }
}

impl Surface {
    /// The surface before any layer: mid gray, the geometric normal, opaque.
    #[must_use]
    pub fn base(ctx: &ShadingContext) -> Self {
        Self {
            color: Vec3::splat(0.5),
            normal: ctx.n,
            emission: Vec3::ZERO,
            opacity: 1.0,
            height: 0.0,
            roughness: 0.5,
            specular: 0.5,
        }
    }

    /// This surface bumped by a height field: `height` and its 3D gradient
    /// `grad`, scaled by `amplitude` (world units; 0 turns it off, negative
    /// inverts).
    pub fn bump(&mut self, ctx: &ShadingContext, height: f32, grad: Vec3, amplitude: f32) {
        if amplitude == 0.0 {
            return;
        }
        self.height += amplitude * height;
        self.normal = crate::bump::bump_normal(self.normal, grad, amplitude, ctx.bump);
    }

    /// `self` blended toward `over` by `t` (0 keeps self, 1 takes over).
    #[must_use]
    pub fn mix(&self, over: &Surface, t: f32) -> Surface {
        if t >= 1.0 {
            return *over;
        }
        if t <= 0.0 {
            return *self;
        }
        Surface {
            color: self.color.lerp(over.color, t),
            normal: self.normal.lerp(over.normal, t).try_normalize().unwrap_or(over.normal),
            emission: self.emission.lerp(over.emission, t),
            opacity: self.opacity + t * (over.opacity - self.opacity),
            height: self.height + t * (over.height - self.height),
            roughness: self.roughness + t * (over.roughness - self.roughness),
            specular: self.specular + t * (over.specular - self.specular),
        }
    }
}
