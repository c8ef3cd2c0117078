//! Image maps in bakes: a picture laid by the surface's UVs and baked at
//! its own size through the same mapping comes back texel for texel, from
//! a preset that names it relative to its own folder.

use std::process::Command;

#[test]
fn a_picture_baked_through_its_own_mapping_comes_back_texel_for_texel() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("pictures")).unwrap();
    // A 64 × 32 picture of hashed colors: any blur or shift shows.
    let picture = image::RgbImage::from_fn(64, 32, |x, y| {
        let h = (x * 73 + y * 151).wrapping_mul(2_654_435_761);
        image::Rgb([(h >> 8) as u8, (h >> 16) as u8, (h >> 24) as u8])
    });
    picture.save(dir.path().join("pictures/hash.png")).unwrap();
    let preset = dir.path().join("picture.toml");
    std::fs::write(
        &preset,
        "format = 1\nname = \"p\"\n[[layers]]\ntexture = \"image_map\"\n[layers.params]\nfile = \"pictures/hash.png\"\n",
    )
    .unwrap();
    let out = dir.path().join("out.png");
    // From another working directory: the path is the preset's.
    let run = Command::new(env!("CARGO_BIN_EXE_bake"))
        .current_dir(std::env::temp_dir())
        .args([preset.to_str().unwrap(), "-o", out.to_str().unwrap(), "--size", "64x32"])
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let baked = image::open(&out).unwrap().to_rgb8();
    let worst = picture
        .pixels()
        .zip(baked.pixels())
        .flat_map(|(a, b)| a.0.into_iter().zip(b.0).map(|(x, y)| i32::from(x).abs_diff(i32::from(y))))
        .max()
        .unwrap();
    // 8-bit sRGB to linear and back, with the bake's dither: within one step.
    assert!(worst <= 1, "a texel differs by {worst} of 255");
    // A preset naming a missing picture fails with its line and column.
    std::fs::remove_file(dir.path().join("pictures/hash.png")).unwrap();
    let run = Command::new(env!("CARGO_BIN_EXE_bake"))
        .args([preset.to_str().unwrap(), "-o", out.to_str().unwrap(), "--size", "64x32"])
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(2));
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(err.contains("picture.toml:6:8") && err.contains("cannot read the picture"), "{err}");
}
