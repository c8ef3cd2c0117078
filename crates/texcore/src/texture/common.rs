//! Parameter blocks shared by several textures: a fractal noise and a ridge
//! profile, each declared once and read back once.

use glam::Vec3;

use crate::bump::RidgeProfile;
use crate::choice::{Choice, choice};
use crate::equalize::Space;
use crate::filtered::FilteredEqualizer;
use crate::fractal::{DEFAULT_SIZE_RATIO, Fractal, FractalKind, MAX_OCTAVES, PreparedFractal};
use crate::handle::{Choose, Flag, Float, Int};
use crate::noise::{Basis, CellularConfig, WaveTable};
use crate::param::{ChoiceSets, ParamSet, ParamSpec};

// The parameters, each id written once: a handle declares the spec and
// reads the value back.
pub(crate) const AMPLITUDE_RATIO: Float = Float::new("amplitude_ratio");
pub(crate) const BASIS: Choose<BasisChoice> = Choose::new("basis");
pub(crate) const BOTTOM_SLOPE: Float = Float::new("bottom_slope");
pub(crate) const BUMP: Float = Float::new("bump");
pub(crate) const FRACTAL: Choose<FractalChoice> = Choose::new("fractal");
pub(crate) const OCTAVES: Float = Float::new("octaves");
pub(crate) const PLATEAU_WIDTH: Float = Float::new("plateau_width");
pub(crate) const PROFILE: Choose<JointShape> = Choose::new("profile");
pub(crate) const RIDGE_WIDTH: Float = Float::new("ridge_width");
pub(crate) const RIPPLES: Int = Int::new("ripples");
pub(crate) const ROTATE: Flag = Flag::new("rotate");
pub(crate) const SCALE: Float = Float::new("scale");
pub(crate) const SEED: Int = Int::new("seed");
pub(crate) const SIZE_RATIO: Float = Float::new("size_ratio");
pub(crate) const TOP_SLOPE: Float = Float::new("top_slope");

choice! {
    /// The noise basis a fractal sums.
    pub(crate) enum BasisChoice {
        /// Perlin's gradient noise.
        Gradient = "gradient",
        /// Value noise.
        Value = "value",
        /// Simplex noise.
        Simplex = "simplex",
        /// Worley's cellular noise, F1 Euclidean.
        Cellular = "cellular",
        /// Sums of sine waves.
        Wave = "wave",
    }
}

impl BasisChoice {
    /// The basis, at its default settings; a wave basis runs `ripples`
    /// periods of its sine across each lattice cell.
    pub(crate) fn basis(self, ripples: u32) -> Basis {
        match self {
            BasisChoice::Gradient => Basis::Gradient,
            BasisChoice::Value => Basis::Value,
            BasisChoice::Simplex => Basis::Simplex,
            BasisChoice::Cellular => Basis::Cellular(CellularConfig::default()),
            BasisChoice::Wave => Basis::Wave(WaveTable::sine_periods(ripples)),
        }
    }
}

choice! {
    /// How the octaves are summed.
    pub(crate) enum FractalChoice {
        /// Plain sum.
        Fbm = "fbm",
        /// Sum of |N|.
        Turbulence = "turbulence",
        /// Sharp crests.
        Ridged = "ridged",
    }
}

impl FractalChoice {
    /// The fractal kind.
    pub(crate) fn kind(self) -> FractalKind {
        match self {
            FractalChoice::Fbm => FractalKind::Fbm,
            FractalChoice::Turbulence => FractalKind::Turbulence,
            FractalChoice::Ridged => FractalKind::RIDGED,
        }
    }
}

/// The parameters of a fractal noise: basis, kind, scale, octaves, ratios,
/// seed and rotation.
pub(crate) fn noise_specs(scale: f32, octaves: f32) -> Vec<ParamSpec> {
    vec![
        BASIS.spec("Noise basis", "The function summed in every octave", BasisChoice::Gradient),
        RIPPLES
            .spec(
                "Ripples per cell",
                "Wave crests each lattice cell's waves carry: 1 wanders, more reads as ripples",
                1,
                (1, 8),
            )
            .limited(1.0, 32.0)
            .only_when(BASIS, &[BasisChoice::Wave]),
        FRACTAL.spec("Fractal", "fbm: plain sum; turbulence: sum of |N|; ridged: sharp crests", FractalChoice::Fbm),
        SCALE.spec("Scale", "Size of the largest features", scale, (0.05, 4.0)).with_unit("world units"),
        OCTAVES
            .spec("Octaves", "How many scales of detail are summed (fractions blend in)", octaves, (1.0, 10.0))
            .limited(1.0, MAX_OCTAVES as f32),
        AMPLITUDE_RATIO
            .spec("Amplitude ratio", "Each octave's strength relative to the last: higher is rougher", 0.5, (0.3, 0.7))
            .limited(0.05, 0.95),
        SIZE_RATIO
            .spec("Size ratio", "Each octave's size relative to the last", DEFAULT_SIZE_RATIO, (0.4, 0.6))
            .limited(0.05, 0.95),
        SEED.spec("Seed", "Different seeds give unrelated patterns", 0, (0, 1000)).limited(0.0, u32::MAX as f32),
        ROTATE.spec("Rotate octaves", "Rotate each octave to hide lattice artifacts", true),
    ]
}

/// The fractal the [`noise_specs`] block describes.
pub(crate) fn fractal(params: &ParamSet, specs: &[ParamSpec]) -> Fractal {
    Fractal {
        basis: params.read(specs, BASIS).basis(params.read(specs, RIPPLES).clamp(1, 32) as u32),
        kind: params.read(specs, FRACTAL).kind(),
        scale: params.read(specs, SCALE),
        size_ratio: params.read(specs, SIZE_RATIO),
        amplitude_ratio: params.read(specs, AMPLITUDE_RATIO),
        octaves: params.read(specs, OCTAVES),
        seed: params.read(specs, SEED) as u32,
        rotate: params.read(specs, ROTATE),
    }
}

/// The [`noise_specs`] fractal ready to shade, with its filtered
/// equalization table in `space` (the percentiles its colors follow).
pub(crate) fn equalized_fractal(
    params: &ParamSet,
    specs: &[ParamSpec],
    space: Space,
) -> (PreparedFractal, FilteredEqualizer) {
    let f = fractal(params, specs);
    (f.prepare(), FilteredEqualizer::new(&f, space))
}

choice! {
    /// The ridge shapes: custom keeps the slopes as they are, the others
    /// are starting points that set the slopes and the floor width (Fig.
    /// 6.4's five rows, then the mortar and the caulk bead), named as in
    /// [`RidgeProfile::PRESETS`].
    pub(crate) enum JointShape {
        /// The sliders as they are.
        Custom = "custom",
        /// Fig. 6.4, first row.
        StraightBevel = "straight bevel",
        /// Fig. 6.4, second row.
        SoftBevel = "soft bevel",
        /// Fig. 6.4, third row.
        Cove = "cove",
        /// Fig. 6.4, fourth row.
        Lipped = "lipped",
        /// Fig. 6.4, fifth row.
        SmoothStep = "smooth step",
        /// Recessed mortar.
        Mortar = "mortar",
        /// A raised bead of caulk.
        CaulkBead = "caulk bead",
    }
}

impl JointShape {
    /// The named profile this shape starts from (None for custom).
    pub(crate) fn profile(self) -> Option<RidgeProfile> {
        RidgeProfile::PRESETS.iter().find(|(name, _)| *name == self.name()).map(|&(_, p)| p)
    }
}

/// What choosing each [`JointShape`] sets (NaN: custom leaves it): the
/// slopes, and the floor as the same fraction of the joint's width as the
/// named shape has (`the_profile_choices_set_the_named_shapes` checks them
/// against [`RidgeProfile::PRESETS`]).
const PROFILE_SETS: &[ChoiceSets] = &[
    ChoiceSets { param: BOTTOM_SLOPE.id(), values: &[f32::NAN, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 2.0], times: None },
    ChoiceSets { param: TOP_SLOPE.id(), values: &[f32::NAN, 1.0, 0.0, 1.0, -1.0, 0.0, 2.0, 0.0], times: None },
    ChoiceSets {
        param: PLATEAU_WIDTH.id(),
        values: &[f32::NAN, 0.3, 0.3, 0.3, 0.3, 0.0, 0.3, 0.0],
        times: Some(RIDGE_WIDTH.id()),
    },
];

/// The parameters of a ridge profile along figure edges; `shape` is the
/// named shape whose slopes and floor are the defaults, and `plateau` the
/// default floor width.
pub(crate) fn ridge_specs(width: f32, plateau: f32, shape: JointShape) -> Vec<ParamSpec> {
    let named = shape.profile().unwrap_or(RidgeProfile::BEVEL);
    vec![
        PROFILE
            .spec(
                "Profile",
                "A starting point (Fig. 6.4's rows, mortar, caulk bead) that sets the slopes and floor width below",
                shape,
            )
            .sets(PROFILE_SETS),
        RIDGE_WIDTH
            .spec("Ridge width", "Width of the whole joint, both sides of the edge", width, (0.0, 0.3))
            .with_unit("world units"),
        PLATEAU_WIDTH
            .spec("Plateau width", "Flat band at the joint's centre (narrower than the joint)", plateau, (0.0, 0.2))
            .with_unit("world units"),
        BOTTOM_SLOPE
            .spec(
                "Bottom slope",
                "Slope where the bevel leaves the joint floor: 1 straight, 0 soft, negative dips below it",
                named.bottom_slope,
                (-1.0, 3.0),
            )
            .unlimited(),
        TOP_SLOPE
            .spec(
                "Top slope",
                "Slope where the bevel meets the tile: 1 straight, 0 soft, negative overshoots the top",
                named.top_slope,
                (-1.0, 3.0),
            )
            .unlimited(),
        BUMP.spec("Bump height", "Depth of the joints; 0 turns bump off, negative raises them", 0.02, (-0.1, 0.1))
            .with_unit("world units"),
    ]
}

/// The ridge profile the [`ridge_specs`] block describes: its sliders, as
/// the plot shows them (a named shape only set their starting values).
pub(crate) fn ridge(params: &ParamSet, specs: &[ParamSpec]) -> RidgeProfile {
    RidgeProfile {
        ridge_width: params.read(specs, RIDGE_WIDTH),
        plateau_width: params.read(specs, PLATEAU_WIDTH),
        bottom_slope: params.read(specs, BOTTOM_SLOPE),
        top_slope: params.read(specs, TOP_SLOPE),
    }
}

/// A small random variation of a color by a cell id: brightness and a
/// little hue, `amount` 0 (none) to 1 (strong).
pub(crate) fn vary(color: Vec3, id: u32, amount: f32) -> Vec3 {
    let r = |shift: u32| ((id >> shift) & 0xff) as f32 / 255.0 - 0.5;
    let brightness = 1.0 + amount * r(0);
    let tint = Vec3::new(r(8), r(16), r(24)) * (0.3 * amount);
    (color * brightness + tint * color).max(Vec3::ZERO)
}

#[cfg(test)]
mod profile_tests {
    use super::*;
    use crate::texture::find_texture;

    #[test]
    fn the_profile_choices_set_the_named_shapes() {
        let specs = find_texture("checker_tiles").unwrap().params();
        for (name, shape) in RidgeProfile::PRESETS {
            let named = JointShape::from_name(name).unwrap_or_else(|| panic!("{name} is a joint shape"));
            assert_eq!(named.profile(), Some(shape));
            let mut params = ParamSet::defaults(specs);
            params.set("ridge_width", crate::param::ParamValue::Float(shape.ridge_width));
            params.choose(specs, "profile", named.index());
            let chosen = ridge(&params, specs);
            assert!((chosen.plateau_width - shape.plateau_width).abs() < 1e-6, "{name}");
            assert_eq!((chosen.bottom_slope, chosen.top_slope), (shape.bottom_slope, shape.top_slope), "{name}");
            // The sliders stay in charge: a floor set after the choice is used.
            params.set("plateau_width", crate::param::ParamValue::Float(0.05));
            assert_eq!(ridge(&params, specs).plateau_width, 0.05, "{name}");
        }
        // Custom leaves the sliders alone.
        let mut params = ParamSet::defaults(specs);
        params.set("bottom_slope", crate::param::ParamValue::Float(0.4));
        params.choose(specs, "profile", JointShape::Custom.index());
        assert_eq!(ridge(&params, specs).bottom_slope, 0.4);
        assert_eq!(JointShape::Custom.profile(), None);
    }

    #[test]
    fn editing_a_slope_by_hand_makes_the_shape_custom() {
        let specs = find_texture("checker_tiles").unwrap().params();
        let cove = JointShape::Cove;
        let mut params = ParamSet::defaults(specs);
        params.choose(specs, "profile", cove.index());
        // The joint's width is not the shape's: the choice stays.
        params.set("ridge_width", crate::param::ParamValue::Float(0.2));
        params.edited(specs, "ridge_width");
        assert_eq!(params.read(specs, PROFILE), cove);
        // A slope set to the shape's own value keeps it too.
        params.set("top_slope", crate::param::ParamValue::Float(1.0));
        params.edited(specs, "top_slope");
        assert_eq!(params.read(specs, PROFILE), cove);
        // Another value is no longer a cove.
        params.set("top_slope", crate::param::ParamValue::Float(0.5));
        params.edited(specs, "top_slope");
        assert_eq!(params.read(specs, PROFILE), JointShape::Custom);
        assert_eq!(ridge(&params, specs).top_slope, 0.5);
    }
}
