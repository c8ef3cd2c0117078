//! The tile mapping repeats seamlessly: across the wrap (last column to
//! first, last row to first) a map changes no more than between ordinary
//! neighbouring texels, for every shipped preset, in color and in normals.

use std::path::Path;

use bake::bake::{BakeSpec, Channel, Mapping, Texel};

/// Mean component difference between texels `a` and `b`.
fn step(a: &Texel, b: &Texel) -> f32 {
    a.0.iter().zip(b.0).map(|(x, y)| (x - y).abs()).sum::<f32>() / 4.0
}

/// (mean step across the wrap, largest mean step across an inner line),
/// over both axes: lines are whole columns (and rows), so a pattern whose
/// joints fall on the tile's edge is compared with its joints inside.
fn wrap_and_inner(texels: &[Texel], size: usize) -> (f32, f32) {
    let at = |x: usize, y: usize| &texels[y * size + x];
    let column = |a: usize, b: usize| (0..size).map(|y| step(at(a, y), at(b, y))).sum::<f32>() / size as f32;
    let row = |a: usize, b: usize| (0..size).map(|x| step(at(x, a), at(x, b))).sum::<f32>() / size as f32;
    let wrap = column(size - 1, 0).max(row(size - 1, 0));
    let inner = (0..size - 1).map(|j| column(j, j + 1).max(row(j, j + 1))).fold(0.0, f32::max);
    (wrap, inner)
}

#[test]
fn every_preset_tiles_in_color_and_normals() {
    let size = 256;
    let presets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets");
    let mut names: Vec<_> = std::fs::read_dir(&presets)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    names.sort();
    assert!(names.len() >= 25, "the shipped presets");
    let mut report = Vec::new();
    for path in &names {
        let material = texcore::load_preset(path).unwrap().material.prepare();
        let spec = BakeSpec { mapping: Mapping::Tile, width: size, height: size, samples: 1, ..BakeSpec::default() };
        let sets = spec.rows_of(&material, &[Channel::Color, Channel::Normal], 0..size);
        for (channel, texels) in ["color", "normal"].iter().zip(&sets) {
            let (wrap, inner) = wrap_and_inner(texels, size);
            let name = path.file_stem().unwrap().to_string_lossy();
            report.push(format!("{name} {channel}: wrap {wrap:.4}, inner {inner:.4}"));
            assert!(
                wrap <= inner * 1.05 + 1e-4,
                "{name} {channel}: the wrap changes by {wrap}, neighbours by {inner}\n{}",
                report.join("\n")
            );
        }
    }
    println!("{}", report.join("\n"));
}

#[test]
fn without_the_crossfade_the_plane_does_not_tile() {
    // The statistic finds seams: the plane mapping of the same square has
    // one, a step larger than any line inside.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/granite.toml");
    let material = texcore::load_preset(&path).unwrap().material.prepare();
    let size = 128;
    let spec = BakeSpec { mapping: Mapping::Plane, width: size, height: size, samples: 1, ..BakeSpec::default() };
    let (wrap, inner) = wrap_and_inner(&spec.rows(&material, 0..size), size);
    assert!(wrap > inner * 1.5, "wrap {wrap}, inner {inner}");
}

#[test]
fn tile_bands_stitch_to_the_whole_map() {
    // Bands baked apart (as `--tile I/N` does) are the whole map's rows,
    // crossfade band included, with antialiasing.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/brick-wall.toml");
    let material = texcore::load_preset(&path).unwrap().material.prepare();
    let size = 96;
    let spec = BakeSpec { mapping: Mapping::Tile, width: size, height: size, samples: 2, ..BakeSpec::default() };
    let whole = spec.rows_of(&material, &[Channel::Color, Channel::Normal], 0..size);
    for (start, end) in [(0, 37), (37, 72), (72, 96)] {
        let band = spec.rows_of(&material, &[Channel::Color, Channel::Normal], start..end);
        for (b, w) in band.iter().zip(&whole) {
            assert!(b[..] == w[start * size..end * size], "rows {start}..{end}");
        }
    }
}
