//! The tile mapping repeats seamlessly: across the wrap (last column to
//! first, last row to first) a map changes no more than between ordinary
//! neighbouring texels, for every shipped preset, in color and in normals.

use std::path::Path;

use bake::{BakeSpec, Channel, Mapping, Texel};
use texcore::glam::{Vec2, Vec4};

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

#[test]
fn snapped_figures_repeat_by_themselves() {
    // Prepared for the tile, a figure layer alone repeats exactly, with no
    // crossfade: one tile over (2 world units along x, y or both) every
    // point has the same joints, colors and variation, so the tile's
    // crossfade mixes it with itself and shows no doubled joints. Prepared
    // as usual, it does not (bathroom tiles already fit 8 squares per tile;
    // there only the squares' color variation differs).
    let presets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets");
    let spec = BakeSpec { mapping: Mapping::Plane, width: 256, height: 256, samples: 1, ..BakeSpec::default() };
    let channels = [Channel::Color, Channel::Normal];
    let mut rng = texcore::SplitMix64::new(5);
    let points: Vec<Vec2> = (0..2000).map(|_| Vec2::new(rng.range(0.0, 1.0), rng.range(0.0, 1.0))).collect();
    for name in ["brick-wall", "tinted-bricks", "hexagon-mesh", "bathroom-tiles", "mortared-tiles"] {
        let mut material = texcore::load_preset(&presets.join(format!("{name}.toml"))).unwrap().material;
        let figure = ["bricks", "checker_tiles", "hex_tiles"];
        for layer in &mut material.layers {
            layer.enabled &= figure.contains(&layer.texture.as_str());
        }
        assert!(material.layers.iter().any(|l| l.enabled), "{name} has a figure layer");
        let (tiled, notes) = material.prepare_tiled_at(0.0, texcore::tile::SIDE);
        assert!(!notes.is_empty(), "{name}: the snap is reported");
        // The largest difference between a point and its copies a tile over.
        let worst = |prepared: &texcore::PreparedMaterial| {
            let at = |shift: Vec2| {
                let sps: Vec<_> = points.iter().map(|&uv| texcore::uv::plane(uv + shift)).collect();
                spec.texels_at(prepared, &channels, &sps, &points)
            };
            let here = at(Vec2::ZERO);
            [Vec2::new(-1.0, 0.0), Vec2::new(0.0, -1.0), Vec2::new(1.0, 1.0)]
                .into_iter()
                .flat_map(|shift| {
                    let there = at(shift);
                    here.iter()
                        .zip(there)
                        .flat_map(|(a, b)| {
                            a.iter()
                                .zip(b)
                                .map(|(x, y)| (Vec4::from(*x) - Vec4::from(y)).abs().max_element())
                                .collect::<Vec<_>>()
                        })
                        .collect::<Vec<_>>()
                })
                .fold(0.0f32, f32::max)
        };
        let snapped = worst(&tiled);
        assert!(snapped < 2e-3, "{name}: snapped figures differ by {snapped} a tile over");
        let usual = worst(&material.prepare());
        assert!(usual > 0.01, "{name}: unsnapped figures repeat by chance ({usual})");
    }
}

#[test]
fn the_bake_reports_how_figures_were_snapped() {
    let dir = tempfile::tempdir().unwrap();
    let preset = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../presets/brick-wall.toml");
    let out = dir.path().join("bricks.png");
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_bake"))
        .args([preset.to_str().unwrap(), "-o", out.to_str().unwrap(), "--mapping", "tile", "--size", "64x64"])
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let said = String::from_utf8_lossy(&run.stderr);
    assert!(
        said.contains("bake: tile: layer 1 bricks: 5 per course, 14 courses per tile (brick length 0.420 -> 0.400"),
        "{said}"
    );
    assert!(out.is_file());
}
