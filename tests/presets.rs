//! Every shipped preset loads, covers the texture library, and renders a
//! non-constant, deterministic image.

use std::collections::BTreeSet;

use patina_tests::workspace_root;
use texcore::render::{RenderSettings, Scene, render, render_once};
use texcore::{load_preset, registry};

fn presets() -> Vec<std::path::PathBuf> {
    let mut files: Vec<_> = std::fs::read_dir(workspace_root().join("presets"))
        .expect("presets/ exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

#[test]
fn at_least_24_presets_cover_every_texture() {
    let files = presets();
    assert!(files.len() >= 24, "{} presets", files.len());
    let mut used = BTreeSet::new();
    for f in &files {
        let parsed = load_preset(f).unwrap_or_else(|e| panic!("{e}"));
        assert!(parsed.notes.is_empty(), "{}: {:?}", f.display(), parsed.notes);
        assert!(!parsed.material.name.is_empty() && !parsed.material.description.is_empty());
        for layer in &parsed.material.layers {
            used.insert(layer.texture.clone());
        }
    }
    for t in registry() {
        assert!(used.contains(t.id()), "no preset uses {}", t.id());
    }
}

#[test]
fn every_preset_renders_a_non_constant_deterministic_image() {
    for f in presets() {
        let material = load_preset(&f).unwrap().material;
        let prepared = material.prepare();
        let scene = Scene { geometry: material.preview.unwrap_or_default(), time: 1.5, ..Scene::default() };
        let a = render_once(&prepared, &scene, 64, 64);
        assert!(!a.is_constant(), "{} renders a constant image", f.display());
        assert!(a.luminance_spread() > 0.01, "{}: spread {}", f.display(), a.luminance_spread());
        // A fresh preparation and the progressive path give the same pixels.
        let settings = RenderSettings { width: 64, height: 64, ..RenderSettings::default() };
        let b = render(&material.prepare(), &scene, &settings, None, &mut |_, _| {}).unwrap();
        assert_eq!(a, b, "{} is not deterministic", f.display());
    }
}

/// Surfaces of `material` at the points a `size`² preview of the sphere
/// sees, with the preview's footprints.
fn sphere_surfaces(material: &texcore::Material, size: usize) -> Vec<texcore::Surface> {
    sphere_points_and_surfaces(material, size).into_iter().map(|(_, s)| s).collect()
}

/// [`sphere_surfaces`] with the point each surface is at.
fn sphere_points_and_surfaces(
    material: &texcore::Material,
    size: usize,
) -> Vec<(texcore::glam::Vec3, texcore::Surface)> {
    use texcore::ShadingContext;
    use texcore::glam::Vec3;
    let mut ctxs = Vec::new();
    for y in 0..size {
        for x in 0..size {
            let (u, v) = (2.0 * (x as f32 + 0.5) / size as f32 - 1.0, 1.0 - 2.0 * (y as f32 + 0.5) / size as f32);
            if u * u + v * v < 0.98 {
                let p = Vec3::new(u, -(1.0 - u * u - v * v).sqrt(), v);
                let mut ctx = ShadingContext::at(p, p);
                ctx.footprint = 2.0 / size as f32;
                ctxs.push(ctx);
            }
        }
    }
    let surfaces = material.prepare().shade_batch(&ctxs);
    ctxs.iter().map(|c| c.p).zip(surfaces).collect()
}

/// How banded `preset` is across `axis` on the sphere's visible side: the
/// variance of the mean luminance (of color and emission) of 48 slices
/// across the axis over the mean variance within a slice (about 0 for a
/// look with no direction).
fn banding(preset: &str, axis: texcore::glam::Vec3) -> f32 {
    let material = load_preset(&workspace_root().join("presets").join(preset)).unwrap().material;
    let mut slices = vec![Vec::new(); 48];
    for (p, s) in sphere_points_and_surfaces(&material, 256) {
        let k = (((p.dot(axis) + 1.0) * 0.5 * 48.0) as usize).min(47);
        slices[k].push(luminance(s.color + s.emission));
    }
    let stats = |v: &[f32]| {
        let mean = v.iter().sum::<f32>() / v.len() as f32;
        (mean, v.iter().map(|x| (x - mean).powi(2)).sum::<f32>() / v.len() as f32)
    };
    let filled: Vec<(f32, f32)> = slices.iter().filter(|v| v.len() > 20).map(|v| stats(v)).collect();
    let means: Vec<f32> = filled.iter().map(|m| m.0).collect();
    let between = stats(&means).1;
    let within = filled.iter().map(|m| m.1).sum::<f32>() / filled.len() as f32;
    between / within
}

#[test]
fn strata_dunes_and_grain_run_across_their_axis() {
    use texcore::glam::Vec3;
    // Rock strata are horizontal bands: they change with height, not
    // around the sphere; dunes and wood grain change along x.
    for (preset, across, along) in [
        ("rock-strata.toml", Vec3::Z, Vec3::X),
        ("sand-dunes.toml", Vec3::X, Vec3::Z),
        ("weathered-wood.toml", Vec3::X, Vec3::Z),
    ] {
        let (a, b) = (banding(preset, across), banding(preset, along));
        assert!(a > 8.0 * b, "{preset}: banding {a} across its grain, {b} along it");
        // A look without a direction is banded about as much either way.
        let (c, d) = (banding("granite.toml", across), banding("granite.toml", along));
        assert!(c < 3.0 * d && d < 3.0 * c, "granite: {c} across {across}, {d} along {along}");
    }
}

#[test]
fn the_gas_giant_is_banded_by_latitude_and_has_a_red_storm() {
    use texcore::glam::Vec3;
    let (across, along) = (banding("gas-giant.toml", Vec3::Z), banding("gas-giant.toml", Vec3::X));
    assert!(across > 8.0 * along, "banding {across} across latitude, {along} along it");
    // The storm: a patch far redder than any band (red over green above
    // 2.2, where the band spline stays below 2), a few percent of the disc.
    let material = load_preset(&workspace_root().join("presets/gas-giant.toml")).unwrap().material;
    let surfaces = sphere_surfaces(&material, 256);
    let red = surfaces.iter().filter(|s| s.emission.x > 2.2 * s.emission.y.max(1e-3)).count();
    let share = red as f32 / surfaces.len() as f32;
    assert!((0.003..0.08).contains(&share), "the storm covers {share} of the disc");
}

#[test]
fn bricks_vary_brick_by_brick_over_recessed_mortar() {
    use texcore::ParamValue;
    for preset in ["brick-wall.toml", "tinted-bricks.toml"] {
        let full = load_preset(&workspace_root().join("presets").join(preset)).unwrap().material;
        // The bricks layer alone, as the preset sets it and with no variation.
        let bricks = texcore::Material { layers: full.layers[..1].to_vec(), ..full.clone() };
        let mut uniform = bricks.clone();
        uniform.layers[0].params.set("variation", ParamValue::Float(0.0));
        let specs = texcore::find_texture("bricks").unwrap().params();
        let brick = bricks.layers[0].params.color(specs, "brick_color");
        let joint = bricks.layers[0].params.color(specs, "joint_color");
        // Mortar is where the color is nearer the joint's than the brick's;
        // brick faces are the rest that stand at the full height (off the
        // bevels, where the two colors blend).
        let bump = bricks.layers[0].params.float(specs, "bump");
        let split = |m: &texcore::Material| {
            let surfaces = sphere_surfaces(m, 192);
            let top = surfaces.iter().map(|s| s.height).fold(f32::MIN, f32::max);
            let (mut faces, mut mortar) = (Vec::new(), Vec::new());
            for s in surfaces {
                if (s.color - brick).length() >= (s.color - joint).length() {
                    mortar.push(s);
                } else if s.height > top - 0.05 * bump {
                    faces.push(s);
                }
            }
            (faces, mortar)
        };
        let spread = |faces: &[texcore::Surface]| {
            let lum: Vec<f32> = faces.iter().map(|s| luminance(s.color)).collect();
            let mean = lum.iter().sum::<f32>() / lum.len() as f32;
            (lum.iter().map(|l| (l - mean).powi(2)).sum::<f32>() / lum.len() as f32).sqrt() / mean
        };
        let (faces, mortar) = split(&bricks);
        let (varied, even) = (spread(&faces), spread(&split(&uniform).0));
        assert!(varied > 0.1 && even < 0.03, "{preset}: brick colors spread {varied} (without variation {even})");
        let mean_height = |v: &[texcore::Surface]| v.iter().map(|s| s.height).sum::<f32>() / v.len() as f32;
        let (top, joints) = (mean_height(&faces), mean_height(&mortar));
        assert!(mortar.len() > faces.len() / 20, "{preset}: mortar shows");
        assert!(top - joints > 0.3 * bump, "{preset}: mortar at {joints}, brick faces at {top} (bump {bump})");
    }
}

#[test]
fn the_sky_is_a_fifth_cloud_with_soft_edges() {
    // Each point's cloud cover, from its red channel between the sky's
    // blue and the clouds' white.
    let material = load_preset(&workspace_root().join("presets/sky-20-percent-clouds.toml")).unwrap().material;
    let specs = texcore::find_texture("solid_fade").unwrap().params();
    let blue = material.layers[0].params.color(specs, "color").x;
    let cover: Vec<f32> = sphere_surfaces(&material, 256).iter().map(|s| (s.color.x - blue) / (1.0 - blue)).collect();
    let mean = cover.iter().sum::<f32>() / cover.len() as f32;
    assert!((mean - 0.2).abs() < 0.03, "clouds cover {mean} of the sky");
    // Soft edges, not clip art: of the clouded points, many are partly so.
    let clouded = cover.iter().filter(|&&c| c > 0.05).count() as f32;
    let partly = cover.iter().filter(|&&c| c > 0.05 && c < 0.8).count() as f32;
    assert!(partly > 0.45 * clouded, "{partly} of {clouded} clouded points are partly clouded");
}

#[test]
fn the_planet_is_mostly_ocean_with_land_and_snow() {
    let material = load_preset(&workspace_root().join("presets/planet-surface.toml")).unwrap().material;
    let surfaces = sphere_surfaces(&material, 256);
    let n = surfaces.len() as f32;
    let share = |f: &dyn Fn(texcore::glam::Vec3) -> bool| surfaces.iter().filter(|s| f(s.color)).count() as f32 / n;
    let ocean = share(&|c| c.z > 2.0 * c.x && c.z > c.y);
    let land = share(&|c| c.z < c.y && luminance(c) < 0.4);
    let snow = share(&|c| luminance(c) > 0.6);
    assert!((0.5..0.85).contains(&ocean), "ocean covers {ocean}");
    assert!(land > 0.1, "land covers {land}");
    assert!(snow > 0.005, "snow covers {snow}");
}

fn luminance(c: texcore::glam::Vec3) -> f32 {
    c.dot(texcore::glam::Vec3::new(0.2126, 0.7152, 0.0722))
}

#[test]
fn lava_shows_its_dark_crust_and_its_brightest_colors() {
    let material = load_preset(&workspace_root().join("presets/lava.toml")).unwrap().material;
    let layer = &material.layers[0];
    let Some(texcore::ParamValue::Spline(spline)) = layer.params.get("colors") else { panic!("lava has a spline") };
    let spline = spline.prepare();
    let mut lum: Vec<f32> = sphere_surfaces(&material, 512).iter().map(|s| luminance(s.color)).collect();
    lum.sort_by(f32::total_cmp);
    let (darkest, brightest) = (luminance(spline.eval(0.1)), luminance(spline.eval(0.9)));
    let share_below = lum.partition_point(|&l| l <= darkest) as f32 / lum.len() as f32;
    let share_above = 1.0 - lum.partition_point(|&l| l < brightest) as f32 / lum.len() as f32;
    assert!(share_below > 0.05, "the darkest tenth of the spline covers {share_below} of the render");
    assert!(share_above > 0.05, "the brightest tenth of the spline covers {share_above} of the render");
}

#[test]
fn the_ship_hull_weathering_darkens_and_brightens_the_plates() {
    // The plates alone against the plates weathered by a turbulence sum:
    // 1 + αF with F centred lowers the color about as often as it raises it.
    let hull = load_preset(&workspace_root().join("presets/ship-hull.toml")).unwrap().material;
    let plates = texcore::Material { layers: hull.layers[..1].to_vec(), ..hull.clone() };
    let weathered = texcore::Material { layers: hull.layers[..2].to_vec(), ..hull.clone() };
    let (a, b) = (sphere_surfaces(&plates, 256), sphere_surfaces(&weathered, 256));
    let darker = a.iter().zip(&b).filter(|(a, b)| luminance(b.color) < luminance(a.color) * 0.98).count();
    let lighter = a.iter().zip(&b).filter(|(a, b)| luminance(b.color) > luminance(a.color) * 1.02).count();
    let n = a.len() as f32;
    assert!(darker as f32 > 0.3 * n && lighter as f32 > 0.3 * n, "darker {darker}, lighter {lighter} of {n}");
}

/// The largest mean step between neighbouring pixel columns or rows of
/// `image` among `lines` (a step at line k is between k − 1 and k).
fn line_steps(image: &texcore::render::Image, lines: impl Iterator<Item = usize> + Clone) -> f32 {
    let (w, h) = (image.width, image.height);
    let px = |x: usize, y: usize| image.pixels[y * w + x];
    let column = |x: usize| (0..h).map(|y| (px(x, y) - px(x - 1, y)).abs().element_sum()).sum::<f32>() / h as f32;
    let row = |y: usize| (0..w).map(|x| (px(x, y) - px(x, y - 1)).abs().element_sum()).sum::<f32>() / w as f32;
    lines.map(|k| column(k).max(row(k))).fold(0.0, f32::max)
}

#[test]
fn the_tiling_views_show_no_seam_where_tiles_meet() {
    use texcore::MapChannel;
    use texcore::render::{Channel, Geometry, MapView, View};
    // The map view tiled 2 × 2 at 256 px shows 128-px copies of the tile
    // map; the 3D tile shape shows four copies over its square. Where the
    // copies meet, pixels change no more than across any line inside a
    // copy, for textures, figures and bumps (color and normal channels).
    for name in ["granite", "brick-wall", "marble", "mortared-tiles", "canyon-lands"] {
        let material = load_preset(&workspace_root().join(format!("presets/{name}.toml"))).unwrap().material.prepare();
        for channel in [Channel::Map(MapChannel::Color), Channel::Map(MapChannel::Normal)] {
            let map = View::Map(MapView { tiled: true, ..MapView::default() });
            let scene = Scene { geometry: Geometry::Tile, view: map, channel, ..Scene::default() };
            let image = render_once(&material, &scene, 256, 256);
            let meet = line_steps(&image, [128].into_iter());
            let inner = line_steps(&image, (1..256).filter(|k| k % 128 != 0));
            assert!(meet <= inner * 1.05 + 1e-4, "{name} {channel:?} map: {meet} where copies meet, {inner} inside");
        }
        // The 3D square spans the whole square image; its copies meet in
        // the middle.
        let scene = Scene { geometry: Geometry::Tile, channel: Channel::Map(MapChannel::Color), ..Scene::default() };
        let image = render_once(&material, &scene, 256, 256);
        let meet = line_steps(&image, [128].into_iter());
        let inner = line_steps(&image, (40..216usize).filter(|k| k.abs_diff(128) > 2));
        assert!(meet <= inner * 1.05 + 1e-4, "{name} 3D: {meet} where copies meet, {inner} inside");
    }
    // The plane's own square, repeated the same way, does show its seam.
    let granite = load_preset(&workspace_root().join("presets/granite.toml")).unwrap().material.prepare();
    let map = View::Map(MapView { tiled: true, ..MapView::default() });
    let plane =
        Scene { geometry: Geometry::Plane, view: map, channel: Channel::Map(MapChannel::Color), ..Scene::default() };
    let image = render_once(&granite, &plane, 256, 256);
    let (meet, inner) = (line_steps(&image, [128].into_iter()), line_steps(&image, (1..256).filter(|k| k % 128 != 0)));
    assert!(meet > inner * 1.5, "the plane's seam: {meet} vs {inner}");
}

/// Surfaces of `material` over the whole unit sphere, as a `width` ×
/// `width / 2` latitude-longitude map (rows from the north pole down).
fn equirect_surfaces(material: &texcore::Material, width: usize) -> Vec<texcore::Surface> {
    use std::f32::consts::PI;
    use texcore::ShadingContext;
    use texcore::glam::Vec3;
    let height = width / 2;
    let mut ctxs = Vec::with_capacity(width * height);
    for y in 0..height {
        let theta = PI * (y as f32 + 0.5) / height as f32;
        for x in 0..width {
            let phi = 2.0 * PI * (x as f32 + 0.5) / width as f32;
            let p = Vec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos());
            let mut ctx = ShadingContext::at(p, p);
            ctx.footprint = 2.0 * PI / width as f32 * theta.sin().max(0.05);
            ctxs.push(ctx);
        }
    }
    material.prepare().shade_batch(&ctxs)
}

/// The number of 4-connected regions of a `width`-wide latitude-longitude
/// map where `inside` holds (longitude wraps around), ignoring specks
/// smaller than `min_pixels`.
fn regions(inside: &[bool], width: usize, min_pixels: usize) -> usize {
    let height = inside.len() / width;
    let mut seen = vec![false; inside.len()];
    let mut count = 0;
    for start in 0..inside.len() {
        if !inside[start] || seen[start] {
            continue;
        }
        let (mut stack, mut size) = (vec![start], 0);
        seen[start] = true;
        while let Some(i) = stack.pop() {
            size += 1;
            let (x, y) = (i % width, i / width);
            let mut next = vec![y * width + (x + 1) % width, y * width + (x + width - 1) % width];
            if y > 0 {
                next.push(i - width);
            }
            if y + 1 < height {
                next.push(i + width);
            }
            for j in next {
                if inside[j] && !seen[j] {
                    seen[j] = true;
                    stack.push(j);
                }
            }
        }
        if size >= min_pixels {
            count += 1;
        }
    }
    count
}

#[test]
fn the_basketball_has_eight_panels_and_over_1500_pips() {
    let material = load_preset(&workspace_root().join("presets/basketball.toml")).unwrap().material;
    let specs = texcore::find_texture("basketball").unwrap().params();
    let params = &material.layers[0].params;
    let (ball, stripe, bump) =
        (params.color(specs, "ball_color"), params.color(specs, "stripe_color"), params.float(specs, "bump"));
    let width = 1536;
    let surfaces = equirect_surfaces(&material, width);
    // Leather is where the color is nearer the ball's than the seams'.
    let leather: Vec<bool> = surfaces.iter().map(|s| (s.color - ball).length() < (s.color - stripe).length()).collect();
    assert_eq!(regions(&leather, width, 2000), 8, "leather panels between the seams");
    // Pips stand above the leather (which sits at height 0).
    let pips: Vec<bool> = surfaces.iter().map(|s| s.height > 0.05 * bump).collect();
    let count = regions(&pips, width, 3);
    assert!(count > 1500, "{count} pips");
}

#[test]
fn dragon_scales_overlap_with_their_free_edges_down() {
    // Down each column of the sphere's visible side, the height drops
    // sharply off a scale's free edge onto the scale below far more often
    // than it climbs (cells that only abut would climb as often as drop).
    let material = load_preset(&workspace_root().join("presets/dragon-scales.toml")).unwrap().material;
    let bump = material.layers[0].params.float(texcore::find_texture("dragon_scales").unwrap().params(), "bump");
    let size = 256;
    let mut column: Vec<Vec<(f32, f32)>> = vec![Vec::new(); size];
    for (p, s) in sphere_points_and_surfaces(&material, size) {
        // Points come in rows from the top; keep each column's in order.
        let x = (((p.x + 1.0) * 0.5 * size as f32) as usize).min(size - 1);
        column[x].push((p.z, s.height));
    }
    let (mut drops, mut climbs) = (0, 0);
    for points in &column {
        for pair in points.windows(2) {
            let step = pair[1].1 - pair[0].1;
            if step < -0.15 * bump {
                drops += 1;
            } else if step > 0.15 * bump {
                climbs += 1;
            }
        }
    }
    assert!(drops > 300 && drops > 2 * climbs, "{drops} drops off free edges, {climbs} climbs");
}

#[test]
fn canyon_walls_cut_through_colored_strata_between_floor_and_plateau() {
    let material = load_preset(&workspace_root().join("presets/canyon-lands.toml")).unwrap().material;
    let depth = material.layers[0].params.float(texcore::find_texture("canyons").unwrap().params(), "depth");
    // Each point's height up the canyon (0 on the floor to 1 on the
    // plateau), luminance and redness (red's share of the color).
    let points: Vec<(f32, f32, f32)> = sphere_surfaces(&material, 256)
        .iter()
        .map(|s| (s.height / depth, luminance(s.color), s.color.x / s.color.element_sum().max(1e-6)))
        .collect();
    let share = |f: &dyn Fn(f32) -> bool| points.iter().filter(|p| f(p.0)).count() as f32 / points.len() as f32;
    let (floor, walls, plateau) = (share(&|h| h < 0.05), share(&|h| h > 0.1 && h < 0.9), share(&|h| h > 0.95));
    assert!(floor > 0.01 && walls > 0.08 && plateau > 0.4, "floor {floor}, walls {walls}, plateau {plateau}");
    // Up the walls, layers of different rock alternate: the mean luminance
    // and the mean redness by height each turn from rising to falling (or
    // back) several times. Bands of one color only darkened would keep
    // the redness monotonic.
    let bins = 16;
    let mut sums = vec![(0.0f32, 0.0f32, 0usize); bins];
    for &(h, lum, red) in points.iter().filter(|p| p.0 > 0.05 && p.0 < 0.95) {
        let k = (((h - 0.05) / 0.9 * bins as f32) as usize).min(bins - 1);
        sums[k] = (sums[k].0 + lum, sums[k].1 + red, sums[k].2 + 1);
    }
    let turns = |means: &[f32], step: f32| {
        let steps: Vec<f32> = means.windows(2).map(|w| w[1] - w[0]).filter(|d| d.abs() > step).collect();
        steps.windows(2).filter(|w| w[0].signum() != w[1].signum()).count()
    };
    let lum: Vec<f32> = sums.iter().map(|(l, _, n)| l / (*n).max(1) as f32).collect();
    let red: Vec<f32> = sums.iter().map(|(_, r, n)| r / (*n).max(1) as f32).collect();
    assert!(turns(&lum, 0.01) >= 4, "the walls' luminance by height {lum:?}");
    assert!(turns(&red, 0.005) >= 4, "the walls' redness by height {red:?}");
}

#[test]
fn the_ripple_glaze_ripples() {
    // Ripples are regular swings of the glaze's color a few pixels long:
    // along the rows and columns of a 256² render of the sphere's visible
    // side, most of the color's variance is left after taking away its
    // moving average over a ripple's length. Blotchy noise varies slowly,
    // and its moving average keeps most of it.
    let material = load_preset(&workspace_root().join("presets/ripple-glaze.toml")).unwrap().material;
    let size = 256;
    let mut image = vec![f32::NAN; size * size];
    for (p, s) in sphere_points_and_surfaces(&material, size) {
        let x = (((p.x + 1.0) * 0.5 * size as f32) as usize).min(size - 1);
        let y = (((1.0 - p.z) * 0.5 * size as f32) as usize).min(size - 1);
        image[y * size + x] = luminance(s.color);
    }
    let half = 8; // a ripple is about 16 px long here
    let (mut total, mut residual) = (0.0f64, 0.0f64);
    let lines = (0..size).map(|k| (0..size).map(|i| k * size + i).collect::<Vec<_>>());
    let columns = (0..size).map(|k| (0..size).map(|i| i * size + k).collect::<Vec<_>>());
    for line in lines.chain(columns) {
        let values: Vec<f32> = line.iter().map(|&i| image[i]).filter(|v| !v.is_nan()).collect();
        if values.len() < 64 {
            continue;
        }
        let mean = values.iter().sum::<f32>() / values.len() as f32;
        for i in half..values.len() - half {
            let local = values[i - half..=i + half].iter().sum::<f32>() / (2 * half + 1) as f32;
            total += f64::from((values[i] - mean).powi(2));
            residual += f64::from((values[i] - local).powi(2));
        }
    }
    let share = residual / total;
    assert!(share > 0.3, "{share} of the variance is in ripple-length swings");
}

#[test]
fn rusty_metal_rust_is_layered_and_the_paint_weathered() {
    // Not flat cartoon patches: the rust (where red outweighs blue) spans
    // dark undercreep to bright orange, and the paint is mottled too.
    let material = load_preset(&workspace_root().join("presets/rusty-metal.toml")).unwrap().material;
    let surfaces = sphere_surfaces(&material, 256);
    let spread = |v: &[f32]| {
        let mean = v.iter().sum::<f32>() / v.len() as f32;
        (v.iter().map(|x| (x - mean).powi(2)).sum::<f32>() / v.len() as f32).sqrt() / mean
    };
    let (rust, paint): (Vec<&texcore::Surface>, Vec<_>) = surfaces.iter().partition(|s| s.color.x > s.color.z);
    let rust_share = rust.len() as f32 / surfaces.len() as f32;
    assert!((0.2..0.65).contains(&rust_share), "rust covers {rust_share}");
    let rust: Vec<f32> = rust.iter().map(|s| luminance(s.color)).collect();
    let paint: Vec<f32> = paint.iter().map(|s| luminance(s.color)).collect();
    let (rust_spread, paint_spread) = (spread(&rust), spread(&paint));
    assert!(rust_spread > 0.45, "the rust's luminance spreads {rust_spread}");
    assert!(paint_spread > 0.1, "the paint's luminance spreads {paint_spread}");
}

#[test]
fn the_ocean_is_deep_blue_with_rare_whitecaps_and_choppy_waves() {
    let ocean = load_preset(&workspace_root().join("presets/ocean.toml")).unwrap().material;
    let surfaces = sphere_surfaces(&ocean, 256);
    let n = surfaces.len() as f32;
    let blue = surfaces.iter().filter(|s| s.color.z > 2.0 * s.color.x).count() as f32 / n;
    let foam = surfaces.iter().filter(|s| luminance(s.color) > 0.3).count() as f32 / n;
    assert!(blue > 0.9, "blue water covers {blue}");
    assert!((0.002..0.05).contains(&foam), "whitecaps cover {foam}");
    // The fine waves roughen the normals from pixel to pixel well beyond
    // what the swell alone does.
    let swell = texcore::Material { layers: ocean.layers[..1].to_vec(), ..ocean.clone() };
    let roughness = |m: &texcore::Material| {
        let s = sphere_surfaces(m, 256);
        s.windows(2).map(|w| (w[1].normal - w[0].normal).length()).sum::<f32>() / s.len() as f32
    };
    let (choppy, smooth) = (roughness(&ocean), roughness(&swell));
    assert!(choppy > 1.5 * smooth, "normals change {choppy} per pixel with the fine waves, {smooth} without");
}
