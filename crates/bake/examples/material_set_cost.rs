//! Where a material set's extra time goes, on the bake benchmark's workload
//! (`benches/support/workload.rs`). First the whole cost, as the "files"
//! benchmark measures it (every map written, PNG and EXR for height):
//! color map and material set baked in alternation, 15 pairs, the median
//! of the pairs' ratios, which a machine whose speed drifts between runs
//! (shared cloud cores) does not move as it moves criterion's means. Then
//! shading and summing every channel against the color map alone (in
//! memory, fastest of 10 alternating runs), and the time to encode each
//! map from baked bands (one thread).
//!
//! cargo run --release -p bake --example material_set_cost
//! RAYON_NUM_THREADS=1 cargo run --release -p bake --example material_set_cost

#[path = "../benches/support/workload.rs"]
#[allow(dead_code)]
mod workload;

use std::time::Instant;

use bake::{Channel, Texel};

fn main() {
    let (spec, material) = workload::workload();
    files_ratio(&spec, &material);
    let bands = || (0..spec.height).step_by(bake::BAND).map(|start| start..(start + bake::BAND).min(spec.height));
    let sets = [vec![Channel::Color], Channel::ALL.to_vec()];
    // Tables are measured on first use: once before timing.
    let _ = spec.rows_of(&material, &sets[1], 0..bake::BAND);
    let mut best = [f64::MAX; 2];
    for _ in 0..10 {
        for (k, channels) in sets.iter().enumerate() {
            let t = Instant::now();
            for rows in bands() {
                std::hint::black_box(spec.rows_of(&material, channels, rows));
            }
            best[k] = best[k].min(t.elapsed().as_secs_f64());
        }
    }
    println!(
        "shading and summing: color {:.0} ms, all six channels {:.0} ms ({:.2}x)",
        best[0] * 1e3,
        best[1] * 1e3,
        best[1] / best[0]
    );

    // What each map adds to the color map's shading and summing.
    for channel in Channel::ALL.into_iter().skip(1) {
        let pair = [Channel::Color, channel];
        let mut best_pair = f64::MAX;
        for _ in 0..5 {
            let t = Instant::now();
            for rows in bands() {
                std::hint::black_box(spec.rows_of(&material, &pair, rows));
            }
            best_pair = best_pair.min(t.elapsed().as_secs_f64());
        }
        println!("  color + {:9}: {:.0} ms (+{:.0} ms)", channel.name(), best_pair * 1e3, (best_pair - best[0]) * 1e3);
    }

    let baked: Vec<Vec<Vec<Texel>>> = bands().map(|rows| spec.rows_of(&material, &Channel::ALL, rows)).collect();
    let dir = tempfile::tempdir().expect("a temporary folder");
    for (c, channel) in Channel::ALL.into_iter().enumerate() {
        let png = dir.path().join(format!("{}.png", channel.name()));
        let t = Instant::now();
        let mut stream = bake::write::PngStream::create(&png, spec.width, spec.height, channel, 8).expect("writable");
        for (b, band) in baked.iter().enumerate() {
            let mut bytes = Vec::new();
            for (k, row) in band[c].chunks(spec.width).enumerate() {
                bake::write::png_row_into(channel, 8, b * bake::BAND + k, row, &mut bytes);
            }
            stream.write_rows(&bytes).expect("written");
        }
        stream.finish().expect("finished");
        let png_ms = t.elapsed().as_secs_f64() * 1e3;
        let exr = dir.path().join(format!("{}.exr", channel.name()));
        let t = Instant::now();
        let map = bake::write::ExrMap::new(spec.width, spec.height, channel, None);
        let band = |rows: std::ops::Range<usize>| map.compress(rows.start, &baked[rows.start / bake::BAND][c]);
        map.write_pending(&exr, bake::BAND, &band).expect("written").commit().expect("renamed");
        let exr_ms = t.elapsed().as_secs_f64() * 1e3;
        println!("encoding {:9}: 8-bit PNG {png_ms:4.0} ms, EXR {exr_ms:4.0} ms", channel.name());
    }
}

/// The material set's cost over the color map's, both written to files
/// as `benches/bake.rs` "files" writes them: the median ratio of 15
/// alternating pairs, with the fastest of each.
fn files_ratio(spec: &bake::BakeSpec, material: &texcore::PreparedMaterial) {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let path =
        |c: Channel| dir.path().join(format!("sky_{}.{}", c.name(), if c == Channel::Height { "exr" } else { "png" }));
    let paths: Vec<_> = Channel::ALL.iter().map(|&c| path(c)).collect();
    let color = [map_file(&paths[0], Channel::Color)];
    let set: Vec<_> = Channel::ALL.iter().zip(&paths).map(|(&c, p)| map_file(p, c)).collect();
    let pngs: Vec<_> = set.iter().filter(|m| m.channel != Channel::Height).cloned().collect();
    pair_ratio(spec, material, &color, &set, "material set");
    pair_ratio(spec, material, &color, &pngs, "the set's five PNGs");
}

/// `maps` against `color` baked in alternation: the fastest of each and
/// the median of 15 pairs' ratios.
fn pair_ratio(
    spec: &bake::BakeSpec,
    material: &texcore::PreparedMaterial,
    color: &[bake::MapFile<'_>],
    set: &[bake::MapFile<'_>],
    name: &str,
) {
    let time = |maps: &[bake::MapFile<'_>]| {
        let t = Instant::now();
        bake::bake_set_to_files(material, spec, 0..spec.height, maps, 0, &()).expect("written");
        t.elapsed().as_secs_f64()
    };
    time(set);
    let (mut ratios, mut best) = (Vec::new(), [f64::MAX; 2]);
    for _ in 0..15 {
        let (c, s) = (time(color), time(set));
        ratios.push(s / c);
        best = [best[0].min(c), best[1].min(s)];
    }
    ratios.sort_by(f64::total_cmp);
    println!(
        "written to files: color {:.0} ms, {name} {:.0} ms (fastest); median ratio {:.2}x",
        best[0] * 1e3,
        best[1] * 1e3,
        ratios[ratios.len() / 2]
    );
}

/// The 8-bit map of `channel` at `path`.
fn map_file(path: &std::path::Path, channel: Channel) -> bake::MapFile<'_> {
    bake::MapFile { path, channel, format: bake::write::Format::of(path).expect("png or exr"), bits: 8 }
}
