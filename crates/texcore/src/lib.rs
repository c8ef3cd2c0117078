//! # texcore
//!
//! The library behind Patina, a procedural-texture workbench after Steven
//! Worley's chapter *Practical Methods for Texture Design*: noise bases with
//! analytic gradients, normalized fractal sums with rotated octaves and
//! footprint clamping, and (in later modules) mappings, equalization, bump
//! and ridge profiles, textures, presets and a progressive renderer.
//!
//! ## Conventions
//! - **Axes**: right-handed, **Z is up**. Object space is where textures are
//!   evaluated; one world unit is one lattice cell of a basis at scale 1.
//! - **Angles** are radians unless a name says degrees.
//! - **Values**: noise bases return values in [-1, 1] (cellular noise
//!   returns distances ≥ 0); fractal sums are normalized so their spread does
//!   not change with octave count, amplitude ratio or size ratio (standard
//!   deviation ≈ 0.26 for gradient-noise fBm), and their extremes stay
//!   within about ±1.2.
//! - **Gradients** come with values in one call ([`Sample3`], [`Sample4`]),
//!   analytic, never by finite differences.
//! - **Colors** are linear RGB inside texcore; sRGB only at the edges.
//! - **Determinism**: the same parameters and seed give bit-identical results
//!   on every x86-64 processor, whichever instruction set a batch runs on
//!   (see [`simd_level`]).
//! - **Footprint**: the world size of one pixel at a point; 0 means "no
//!   antialiasing". Octaves finer than it fade out and are not evaluated.
//!
//! ## Example
//! ```
//! use texcore::{Basis, Footprint, Fractal, FractalKind, glam::Vec3};
//!
//! // Eight octaves of rotated gradient-noise fBm, features about 2 units across.
//! let fbm = Fractal { scale: 2.0, octaves: 8.0, ..Fractal::default() }.prepare();
//! let s = fbm.sample3(Vec3::new(0.5, -1.0, 2.0), 0.0);
//! assert!(s.value.abs() < 1.5 && s.grad.is_finite());
//!
//! // The same field for many points at once (structure of arrays), vectorized.
//! let (x, y, z) = (vec![0.5, 1.0], vec![-1.0, 0.0], vec![2.0, 3.0]);
//! let mut out = vec![0.0; 2];
//! fbm.values3_batch([&x, &y, &z], Footprint::None, &mut out);
//! assert_eq!(out[0], s.value);
//!
//! // Ridged multifractal over cellular noise.
//! let ridged = Fractal {
//!     basis: Basis::Cellular(Default::default()),
//!     kind: FractalKind::RIDGED,
//!     ..Fractal::default()
//! };
//! assert!(ridged.prepare().value3(Vec3::ZERO, 0.0).is_finite());
//! ```
//!
//! ## A preset, shaded
//! A preset is a TOML material: layers of textures from [`registry`], each
//! with its parameters. Parsed and prepared once, it shades any point of a
//! surface (what the renderer and the bake do for every sample):
//! ```
//! use texcore::{ShadingContext, glam::Vec3, parse_preset};
//!
//! let preset = r#"
//!     format = 1
//!     name = "Veined stone"
//!     [[layers]]
//!     texture = "marble"
//!     [layers.params]
//!     turbulence = 1.2
//!     grain = "z"
//! "#;
//! let parsed = parse_preset(preset, "stone.toml").expect("a valid preset");
//! let material = parsed.material.prepare();
//! // The point (0, 0, 1) of a unit sphere, its normal pointing out.
//! let surface = material.shade(&ShadingContext::at(Vec3::Z, Vec3::Z));
//! assert!(surface.color.min_element() >= 0.0 && surface.normal.is_normalized());
//! ```
//! `cargo run --release -p texcore --example shade` writes such a sphere
//! to a PNG.
#![deny(missing_docs)]
// Batch kernels index several same-length arrays by one lane counter, the
// shape LLVM vectorizes; iterator chains over four or more arrays are not.
#![allow(clippy::needless_range_loop)]

pub mod bump;
mod choice;
pub mod color;
mod equalize;
pub mod evolve;
pub mod fastmath;
pub mod file;
mod filtered;
mod fractal;
mod hash;
pub mod keys;
mod mapping;
mod material;
mod noise;
mod param;
pub mod pattern;
pub mod picture;
mod preset;
pub mod render;
mod rotation;
mod shading;
mod shape;
mod simd;
mod texture;
pub mod tile;
pub mod uv;

pub use bump::{BumpMethod, FieldRidge, RidgeProfile, bump_normal};
pub use choice::Choice;
pub use equalize::{
    DEFAULT_SAMPLES, DistributionKey, EqualizationCache, Equalizer, Gaussian, PROVISIONAL_SAMPLES, Space,
};
pub use filtered::{Filtered, FilteredEqualizer};
pub use fractal::{DEFAULT_SIZE_RATIO, Footprint, Fractal, FractalKind, MAX_OCTAVES, PreparedFractal, Resolution};
pub use glam;
pub use hash::{SplitMix64, jitter_from_seed, jitter_seed};
pub use mapping::{
    ColorSpace, ColorSpline, Interpolation, Knot, Prefiltered, PreparedColorSpline, Ramp, Remap, Spline, Transition,
};
pub use material::{Edit, Layer, Material, PreparedMaterial};
pub use noise::{
    Basis, CellSample3, CellSample4, CellularConfig, CellularOutput, Metric, Noise, Sample3, Sample4, WaveTable,
    WaveTableError, cellular3, cellular3_batch, cellular4,
};
pub use param::handle;
pub use param::{ChoiceSets, Gate, ParamError, ParamKind, ParamSet, ParamSpec, ParamValue};
pub use preset::{
    FORMAT_VERSION, Parsed, PresetError, ValueError, keys_from_toml, keys_to_toml, load_preset, parse_preset,
    parse_preset_in, preset_to_toml, save_preset, value_from_toml, value_to_toml,
};
pub use rotation::{MIN_SEPARATION_DEGREES, RotationTable, lattice_separation_degrees};
pub use shading::{MapChannel, ShadingContext, Surface};
pub use simd::{SimdLevel, available_levels, avx512_active, simd_level};
pub use texture::{Shader, Texture, find_texture, registry};
/// The TOML crate texcore reads and writes presets with, so that the
/// values of [`value_from_toml`] and [`value_to_toml`] can be named
/// (`texcore::toml::Value`) without depending on a matching version.
pub use toml;

/// The README's Rust snippet, compiled and run as a doc test: a crate
/// outside texcore, using only its public API.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeSnippets;
