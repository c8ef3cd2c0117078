//! Parameter blocks shared by several textures: a fractal noise and a ridge
//! profile, each declared once and read back once.

use glam::Vec3;

use crate::bump::RidgeProfile;
use crate::fractal::{DEFAULT_SIZE_RATIO, Fractal, FractalKind, MAX_OCTAVES};
use crate::noise::{Basis, CellularConfig, WaveTable};
use crate::param::{ParamSet, ParamSpec};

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

/// Names of the ridge shapes: "custom" uses the slopes, the others are
/// Fig. 6.4's named shapes.
pub(crate) const PROFILES: &[&str] = &["custom", "bevel", "smooth", "mortar", "bead", "groove"];

/// The parameters of a ridge profile along figure edges.
pub(crate) fn ridge_specs(width: f32, plateau: f32, shape: usize) -> Vec<ParamSpec> {
    vec![
        ParamSpec::choice(
            "profile",
            "Joint shape",
            "A Fig. 6.4 shape, or custom to use the slopes below",
            PROFILES,
            shape,
        ),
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
            "Slope where the bevel leaves the joint floor (custom shape)",
            1.0,
            (0.0, 3.0),
        )
        .only_when("profile", &["custom"])
        .unlimited(),
        ParamSpec::float(
            "top_slope",
            "Top slope",
            "Slope where the bevel meets the tile (custom shape)",
            1.0,
            (0.0, 3.0),
        )
        .only_when("profile", &["custom"])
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

/// The ridge profile the [`ridge_specs`] block describes.
pub(crate) fn ridge(params: &ParamSet, specs: &[ParamSpec]) -> RidgeProfile {
    let mut profile = match params.choice(specs, "profile") {
        0 => RidgeProfile {
            bottom_slope: params.float(specs, "bottom_slope"),
            top_slope: params.float(specs, "top_slope"),
            ..RidgeProfile::BEVEL
        },
        i => RidgeProfile::PRESETS[(i - 1).min(4)].1,
    };
    profile.ridge_width = params.float(specs, "ridge_width");
    profile.plateau_width = params.float(specs, "plateau_width");
    profile
}

/// A small random variation of a color by a cell id: brightness and a
/// little hue, `amount` 0 (none) to 1 (strong).
pub(crate) fn vary(color: Vec3, id: u32, amount: f32) -> Vec3 {
    let r = |shift: u32| ((id >> shift) & 0xff) as f32 / 255.0 - 0.5;
    let brightness = 1.0 + amount * r(0);
    let tint = Vec3::new(r(8), r(16), r(24)) * (0.3 * amount);
    (color * brightness + tint * color).max(Vec3::ZERO)
}
