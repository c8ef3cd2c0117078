//! Parameter blocks shared by several textures: a fractal noise and a ridge
//! profile, each declared once and read back once.

use glam::Vec3;

use crate::bump::RidgeProfile;
use crate::fractal::{DEFAULT_SIZE_RATIO, Fractal, FractalKind, MAX_OCTAVES};
use crate::noise::{Basis, CellularConfig, WaveTable};
use crate::param::{ChoiceSets, ParamSet, ParamSpec};

/// Basis names, in the order of [`basis_of`].
pub(crate) const BASES: &[&str] = &["gradient", "value", "simplex", "cellular", "wave"];
/// Fractal kinds, in the order of [`fractal_of`].
pub(crate) const FRACTALS: &[&str] = &["fbm", "turbulence", "ridged"];

/// The parameters of a fractal noise: basis, kind, scale, octaves, ratios,
/// seed and rotation.
pub(crate) fn noise_specs(scale: f32, octaves: f32) -> Vec<ParamSpec> {
    vec![
        ParamSpec::choice("basis", "Noise basis", "The function summed in every octave", BASES, 0),
        ParamSpec::choice(
            "fractal",
            "Fractal",
            "fbm: plain sum; turbulence: sum of |N|; ridged: sharp crests",
            FRACTALS,
            0,
        ),
        ParamSpec::float("scale", "Scale", "Size of the largest features", scale, (0.05, 4.0)).with_unit("world units"),
        ParamSpec::float(
            "octaves",
            "Octaves",
            "How many scales of detail are summed (fractions blend in)",
            octaves,
            (1.0, 10.0),
        )
        .limited(1.0, MAX_OCTAVES as f32),
        ParamSpec::float(
            "amplitude_ratio",
            "Amplitude ratio",
            "Each octave's strength relative to the last: higher is rougher",
            0.5,
            (0.3, 0.7),
        )
        .limited(0.05, 0.95),
        ParamSpec::float(
            "size_ratio",
            "Size ratio",
            "Each octave's size relative to the last",
            DEFAULT_SIZE_RATIO,
            (0.4, 0.6),
        )
        .limited(0.05, 0.95),
        ParamSpec::int("seed", "Seed", "Different seeds give unrelated patterns", 0, (0, 1000))
            .limited(0.0, u32::MAX as f32),
        ParamSpec::bool("rotate", "Rotate octaves", "Rotate each octave to hide lattice artifacts", true),
    ]
}

/// The basis chosen by index.
pub(crate) fn basis_of(index: usize) -> Basis {
    match index {
        1 => Basis::Value,
        2 => Basis::Simplex,
        3 => Basis::Cellular(CellularConfig::default()),
        4 => Basis::Wave(WaveTable::sine()),
        _ => Basis::Gradient,
    }
}

/// The fractal kind chosen by index.
pub(crate) fn fractal_of(index: usize) -> FractalKind {
    match index {
        1 => FractalKind::Turbulence,
        2 => FractalKind::RIDGED,
        _ => FractalKind::Fbm,
    }
}

/// The fractal the [`noise_specs`] block describes.
pub(crate) fn fractal(params: &ParamSet, specs: &[ParamSpec]) -> Fractal {
    Fractal {
        basis: basis_of(params.choice(specs, "basis")),
        kind: fractal_of(params.choice(specs, "fractal")),
        scale: params.float(specs, "scale"),
        size_ratio: params.float(specs, "size_ratio"),
        amplitude_ratio: params.float(specs, "amplitude_ratio"),
        octaves: params.float(specs, "octaves"),
        seed: params.int(specs, "seed") as u32,
        rotate: params.bool(specs, "rotate"),
    }
}

/// Names of the ridge shapes: "custom" keeps the slopes as they are, the
/// others are starting points that set the slopes and the floor width
/// (Fig. 6.4's five rows, then the mortar and the caulk bead).
pub(crate) const PROFILES: &[&str] =
    &["custom", "straight bevel", "soft bevel", "cove", "lipped", "smooth step", "mortar", "caulk bead"];

/// What choosing each of [`PROFILES`] sets (NaN: custom leaves it): the
/// slopes, and the floor as the same fraction of the joint's width as the
/// named shape has (`the_profile_choices_set_the_named_shapes` checks them
/// against [`RidgeProfile::PRESETS`]).
const PROFILE_SETS: &[ChoiceSets] = &[
    ChoiceSets { param: "bottom_slope", values: &[f32::NAN, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 2.0], times: None },
    ChoiceSets { param: "top_slope", values: &[f32::NAN, 1.0, 0.0, 1.0, -1.0, 0.0, 2.0, 0.0], times: None },
    ChoiceSets {
        param: "plateau_width",
        values: &[f32::NAN, 0.3, 0.3, 0.3, 0.3, 0.0, 0.3, 0.0],
        times: Some("ridge_width"),
    },
];

/// The parameters of a ridge profile along figure edges; `shape` is the
/// index in [`PROFILES`] whose slopes and floor are the defaults, and
/// `plateau` the default floor width.
pub(crate) fn ridge_specs(width: f32, plateau: f32, shape: usize) -> Vec<ParamSpec> {
    let named = RidgeProfile::PRESETS[shape.clamp(1, 7) - 1].1;
    vec![
        ParamSpec::choice(
            "profile",
            "Joint shape",
            "A starting point (Fig. 6.4's rows, mortar, caulk bead) that sets the slopes and floor width below",
            PROFILES,
            shape,
        )
        .sets(PROFILE_SETS),
        ParamSpec::float(
            "ridge_width",
            "Joint width",
            "Width of the whole joint, both sides of the edge",
            width,
            (0.0, 0.3),
        )
        .with_unit("world units"),
        ParamSpec::float(
            "plateau_width",
            "Floor width",
            "Flat band at the joint's centre (narrower than the joint)",
            plateau,
            (0.0, 0.2),
        )
        .with_unit("world units"),
        ParamSpec::float(
            "bottom_slope",
            "Bottom slope",
            "Slope where the bevel leaves the joint floor: 1 straight, 0 soft, negative dips below it",
            named.bottom_slope,
            (-1.0, 3.0),
        )
        .unlimited(),
        ParamSpec::float(
            "top_slope",
            "Top slope",
            "Slope where the bevel meets the tile: 1 straight, 0 soft, negative overshoots the top",
            named.top_slope,
            (-1.0, 3.0),
        )
        .unlimited(),
        ParamSpec::float(
            "bump",
            "Bump height",
            "Depth of the joints; 0 turns bump off, negative raises them",
            0.02,
            (-0.1, 0.1),
        )
        .with_unit("world units"),
    ]
}

/// The ridge profile the [`ridge_specs`] block describes: its sliders, as
/// the plot shows them (a named shape only set their starting values).
pub(crate) fn ridge(params: &ParamSet, specs: &[ParamSpec]) -> RidgeProfile {
    RidgeProfile {
        ridge_width: params.float(specs, "ridge_width"),
        plateau_width: params.float(specs, "plateau_width"),
        bottom_slope: params.float(specs, "bottom_slope"),
        top_slope: params.float(specs, "top_slope"),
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
    use crate::find_texture;

    #[test]
    fn the_profile_choices_set_the_named_shapes() {
        let specs = find_texture("checker_tiles").unwrap().params();
        for (i, (name, shape)) in RidgeProfile::PRESETS.iter().enumerate() {
            assert_eq!(PROFILES[i + 1], *name);
            let mut params = ParamSet::defaults(specs);
            params.set("ridge_width", crate::ParamValue::Float(shape.ridge_width));
            params.choose(specs, "profile", i + 1);
            let chosen = ridge(&params, specs);
            assert!((chosen.plateau_width - shape.plateau_width).abs() < 1e-6, "{name}");
            assert_eq!((chosen.bottom_slope, chosen.top_slope), (shape.bottom_slope, shape.top_slope), "{name}");
            // The sliders stay in charge: a floor set after the choice is used.
            params.set("plateau_width", crate::ParamValue::Float(0.05));
            assert_eq!(ridge(&params, specs).plateau_width, 0.05, "{name}");
        }
        // Custom leaves the sliders alone.
        let mut params = ParamSet::defaults(specs);
        params.set("bottom_slope", crate::ParamValue::Float(0.4));
        params.choose(specs, "profile", 0);
        assert_eq!(ridge(&params, specs).bottom_slope, 0.4);
    }

    #[test]
    fn editing_a_slope_by_hand_makes_the_shape_custom() {
        let specs = find_texture("checker_tiles").unwrap().params();
        let cove = 3;
        let mut params = ParamSet::defaults(specs);
        params.choose(specs, "profile", cove);
        // The joint's width is not the shape's: the choice stays.
        params.set("ridge_width", crate::ParamValue::Float(0.2));
        params.edited(specs, "ridge_width");
        assert_eq!(params.choice(specs, "profile"), cove);
        // A slope set to the shape's own value keeps it too.
        params.set("top_slope", crate::ParamValue::Float(1.0));
        params.edited(specs, "top_slope");
        assert_eq!(params.choice(specs, "profile"), cove);
        // Another value is no longer a cove.
        params.set("top_slope", crate::ParamValue::Float(0.5));
        params.edited(specs, "top_slope");
        assert_eq!(PROFILES[params.choice(specs, "profile")], "custom");
        assert_eq!(ridge(&params, specs).top_slope, 0.5);
    }
}
