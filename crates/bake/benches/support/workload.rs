//! The bake throughput workload, shared by the criterion benchmark and the
//! `throughput` example: a 2048×1024 color map of an 8-octave preset (the
//! sky with its clouds at 8 octaves) with 4 samples per texel, baked in the
//! 64-row bands the bake command streams.

use std::path::Path;

use bake::{BakeSpec, Channel, Filter, Green, Mapping, NormalSpace};
use texcore::PreparedMaterial;

/// The map's specification and its prepared material.
pub fn workload() -> (BakeSpec, PreparedMaterial) {
    let preset = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/sky-20-percent-clouds.toml");
    let mut material = texcore::load_preset(&preset).expect("shipped preset").material;
    bake::cli::apply_set(&mut material, "noise_color.octaves=8").expect("valid override");
    let spec = BakeSpec {
        mapping: Mapping::Sphere,
        channel: Channel::Color,
        width: 2048,
        height: 1024,
        samples: 2,
        time: 0.0,
        filter: Filter::Box,
        normal_space: NormalSpace::Tangent,
        green: Green::Opengl,
    };
    (spec, material.prepare())
}

/// Subsamples in the map.
pub fn samples(spec: &BakeSpec) -> usize {
    spec.width * spec.height * spec.samples * spec.samples
}

/// Bakes the whole map in the streaming bands the bake command writes.
pub fn bake_in_bands(spec: &BakeSpec, material: &PreparedMaterial) {
    for start in (0..spec.height).step_by(bake::BAND) {
        let rows = start..(start + bake::BAND).min(spec.height);
        std::hint::black_box(bake::finished_rows(material, spec, rows, 0));
    }
}
