use std::sync::atomic::AtomicUsize;

use super::*;
use crate::shading::{MapChannel, Surface};
use crate::texture::Shader;

/// Counts its evaluations; optionally slow.
struct Counting {
    calls: Arc<AtomicUsize>,
    delay: Duration,
}

impl Shader for Counting {
    fn shade(&self, ctx: &ShadingContext, s: &mut Surface) {
        self.calls.fetch_add(1, Ordering::Relaxed);
        if !self.delay.is_zero() {
            let until = Instant::now() + self.delay;
            while Instant::now() < until {
                std::hint::spin_loop();
            }
        }
        s.color = Vec3::new(ctx.p.x.abs(), ctx.p.y.abs(), ctx.p.z.abs());
    }
}

fn counting(delay: Duration) -> (PreparedMaterial, Arc<AtomicUsize>) {
    let calls = Arc::new(AtomicUsize::new(0));
    let m = PreparedMaterial::from_shaders(vec![(Box::new(Counting { calls: Arc::clone(&calls), delay }), 1.0)]);
    (m, calls)
}

/// The plane fills a square frame.
fn plane() -> Scene {
    Scene { geometry: Geometry::Plane, ..Scene::default() }
}

#[test]
fn every_pixel_is_evaluated_exactly_once() {
    for (w, h) in [(64, 64), (100, 37), (1, 1), (33, 70)] {
        let square = w == h;
        let (m, calls) = counting(Duration::ZERO);
        let settings = RenderSettings {
            width: w,
            height: h,
            first_step: 16,
            antialias_passes: 0,
            max_passes: None,
            fill_coarse_passes: true,
        };
        let mut total = 0;
        let mut steps = vec![];
        render(&m, &plane(), &settings, None, &mut |r, _| {
            total += r.new_samples;
            steps.push(r.step);
        })
        .unwrap();
        // Every pixel once: as many texture evaluations as a one-pass render
        // makes (pixels that miss the shape evaluate nothing).
        let progressive_calls = calls.swap(0, Ordering::Relaxed);
        let _ = render_once(&m, &plane(), w, h);
        assert_eq!(progressive_calls, calls.load(Ordering::Relaxed), "{w}x{h}");
        assert_eq!(total, w * h);
        if square {
            assert_eq!(progressive_calls, w * h, "the plane fills a square frame");
        }
        assert_eq!(*steps.last().unwrap(), 1);
        assert!(steps.windows(2).all(|s| s[1] * 2 == s[0]), "steps halve: {steps:?}");
    }
}

#[test]
fn the_final_image_equals_a_one_pass_render() {
    let mut material = crate::material::Material::default();
    material.layers.push(crate::material::Layer::new("marble").unwrap());
    material.layers.push(crate::material::Layer::new("weathering").unwrap());
    let m = material.prepare();
    for geometry in Geometry::ALL {
        let scene = Scene { geometry, ..Scene::default() };
        let settings = RenderSettings {
            width: 96,
            height: 80,
            first_step: 32,
            antialias_passes: 0,
            max_passes: None,
            fill_coarse_passes: true,
        };
        let progressive = render(&m, &scene, &settings, None, &mut |_, _| {}).unwrap();
        let once = render_once(&m, &scene, 96, 80);
        let same = progressive
            .pixels
            .iter()
            .zip(&once.pixels)
            .all(|(a, b)| a.to_array().map(f32::to_bits) == b.to_array().map(f32::to_bits));
        assert!(same, "{geometry:?}");
        assert!(!once.is_constant());
    }
}

#[test]
fn coarse_passes_show_the_nearest_sample() {
    let (m, _) = counting(Duration::ZERO);
    let settings = RenderSettings {
        width: 64,
        height: 64,
        first_step: 16,
        antialias_passes: 0,
        max_passes: None,
        fill_coarse_passes: true,
    };
    let mut first: Option<Image> = None;
    render(&m, &plane(), &settings, None, &mut |r, img| {
        if r.pass == 0 {
            first = Some(img.clone());
        }
    })
    .unwrap();
    let img = first.unwrap();
    let once = render_once(&m, &plane(), 64, 64);
    // Pixel (5, 9) is nearest to the sample at (0, 16); (7, 7) to (0, 0).
    assert_eq!(img.get(5, 9), once.get(0, 16));
    assert_eq!(img.get(7, 7), once.get(0, 0));
    assert_eq!(img.get(60, 60), once.get(48, 48), "no sample beyond the image");
}

#[test]
fn cancellation_abandons_a_slow_render_within_one_tile() {
    // 20 µs per sample: a 16×16 tile is 5 ms of work. After the generation
    // moves on, each worker finishes at most the tile it is in, so the
    // samples evaluated after the change are bounded by one tile per worker
    // (counted, not timed, so a loaded machine cannot fail the test).
    let (m, calls) = counting(Duration::from_micros(20));
    let generation = Generation::new();
    let mine = generation.current();
    let settings = RenderSettings {
        width: 256,
        height: 256,
        first_step: 8,
        antialias_passes: 0,
        max_passes: None,
        fill_coarse_passes: true,
    };
    std::thread::scope(|s| {
        let g = generation.clone();
        let worker = s.spawn(move || render(&m, &plane(), &settings, Some((&g, mine)), &mut |_, _| {}).is_err());
        // Wait until the render is well under way.
        while calls.load(Ordering::Relaxed) < 2000 {
            std::thread::sleep(Duration::from_millis(1));
        }
        let at_change = calls.load(Ordering::Relaxed);
        let changed = Instant::now();
        generation.advance();
        assert!(worker.join().unwrap(), "a stale render must report Cancelled");
        let after = calls.load(Ordering::Relaxed) - at_change;
        let tile = 16 * 16;
        assert!(after <= tile * rayon::current_num_threads(), "{after} samples after the change");
        assert!(calls.load(Ordering::Relaxed) < 256 * 256 / 2, "most of the work was skipped");
        // A generous bound against hangs only.
        assert!(changed.elapsed() < Duration::from_secs(5));
    });
}

/// Paints every point one color.
struct Flat;

impl Shader for Flat {
    fn shade(&self, _: &ShadingContext, s: &mut Surface) {
        s.color = Vec3::new(0.8, 0.3, 0.1);
    }
}

#[test]
fn antialiasing_stops_where_samples_agree_but_not_on_the_silhouette() {
    // A sphere of one color, unlit: its rim and the checkerboard's squares
    // are the only visible steps, and off the rim a pixel's samples agree.
    let m = PreparedMaterial::from_shaders(vec![(Box::new(Flat), 1.0)]);
    let (w, h) = (64, 64);
    let scene = Scene { channel: Channel::Map(MapChannel::Color), ..Scene::default() };
    let settings = RenderSettings {
        width: w,
        height: h,
        first_step: 8,
        antialias_passes: 3,
        max_passes: None,
        fill_coarse_passes: true,
    };
    let mut reports = vec![];
    render(&m, &scene, &settings, None, &mut |r, _| reports.push(*r)).unwrap();
    let plain = render_once(&m, &scene, w, h);
    let needs = needs_more_samples(&plain.pixels, w, h);
    let frame = Frame::new(&m, &scene, w, h);
    let covered: Vec<bool> =
        (0..w * h).map(|i| frame.context((i % w) as f32 + 0.5, (i / w) as f32 + 0.5).is_some()).collect();
    let crossed = on_silhouette(&covered, &needs, w);
    // The pixels on the silhouette form a ring, a pixel or two wide, about
    // the disc's circumference.
    let disc = covered.iter().filter(|&&c| c).count();
    let circumference = 2.0 * (std::f32::consts::PI * disc as f32).sqrt();
    let rim = crossed.iter().filter(|&&s| s).count();
    assert!(
        (circumference..3.0 * circumference).contains(&(rim as f32)),
        "{rim} rim pixels, circumference {circumference}"
    );
    assert!(crossed.iter().zip(&needs).all(|(&s, &n)| !s || n), "only marked pixels are looked at");
    // The first antialiasing pass samples every marked pixel; after it only
    // the rim's are sampled again, however their samples fell.
    let resampled: Vec<usize> =
        reports.iter().filter(|r| r.step == 1 && r.pass > 0).skip(1).map(|r| r.new_samples).collect();
    let marked = needs.iter().filter(|&&n| n).count();
    assert_eq!(resampled, [marked, rim, rim]);
    assert!(rim < marked, "the squares' edges converge: {rim} of {marked}");
}

#[test]
fn antialiasing_passes_add_jittered_samples() {
    let mut material = crate::material::Material::default();
    material.layers.push(crate::material::Layer::new("checker_tiles").unwrap());
    let m = material.prepare();
    let settings = RenderSettings {
        width: 48,
        height: 48,
        first_step: 8,
        antialias_passes: 3,
        max_passes: None,
        fill_coarse_passes: true,
    };
    let mut reports = vec![];
    let aa = render(&m, &Scene::default(), &settings, None, &mut |r, _| reports.push(*r)).unwrap();
    let plain = render_once(&m, &Scene::default(), 48, 48);
    assert_eq!(reports.iter().filter(|r| r.step == 1).count(), 4);
    assert!(reports.last().unwrap().last);
    assert_ne!(aa, plain);
    let again = render(&m, &Scene::default(), &settings, None, &mut |_, _| {}).unwrap();
    assert_eq!(aa, again, "antialiasing is deterministic");
    // Only pixels beside a visible step are sampled again (the silhouette
    // and the joints here); every other keeps its one centre sample.
    let needs = crate::render::needs_more_samples(&plain.pixels, 48, 48);
    let marked = needs.iter().filter(|&&n| n).count();
    assert!(marked > 0 && marked < 48 * 48, "{marked} pixels marked");
    let resampled: Vec<usize> =
        reports.iter().filter(|r| r.pass > 0 && r.step == 1).skip(1).map(|r| r.new_samples).collect();
    assert_eq!(resampled[0], marked, "the first antialiasing pass samples every marked pixel");
    assert!(resampled.windows(2).all(|w| w[1] <= w[0]), "a converged pixel is not sampled again: {resampled:?}");
    for (i, need) in needs.iter().enumerate() {
        if !need {
            assert_eq!(aa.pixels[i], plain.pixels[i], "pixel {i} is unmarked");
        }
    }
    assert!(needs.iter().zip(aa.pixels.iter().zip(&plain.pixels)).any(|(&n, (a, p))| n && a != p));
}

#[test]
fn thumbnails_render_in_parallel() {
    let mats: Vec<PreparedMaterial> = ["marble", "checker_tiles", "radar"]
        .iter()
        .map(|id| {
            crate::material::Material { layers: vec![crate::material::Layer::new(id).unwrap()], ..Default::default() }
                .prepare()
        })
        .collect();
    let jobs: Vec<(&PreparedMaterial, Scene)> = mats.iter().map(|m| (m, Scene::default())).collect();
    let thumbs = render_thumbnails(&jobs, 32, 32);
    assert_eq!(thumbs.len(), 3);
    for (t, (m, s)) in thumbs.iter().zip(&jobs) {
        assert_eq!(*t, render_once(m, s, 32, 32));
    }
}

#[test]
fn max_passes_stops_early() {
    let (m, calls) = counting(Duration::ZERO);
    let settings = RenderSettings {
        width: 64,
        height: 64,
        first_step: 16,
        antialias_passes: 0,
        max_passes: Some(1),
        fill_coarse_passes: true,
    };
    let mut reports = vec![];
    render(&m, &plane(), &settings, None, &mut |r, _| reports.push(*r)).unwrap();
    assert_eq!(reports.len(), 1);
    assert!(reports[0].last);
    assert_eq!(calls.load(Ordering::Relaxed), 16, "only the coarse grid");
}

#[test]
fn relighting_kept_surfaces_equals_rendering_with_the_new_light() {
    let mut m = crate::material::Material::default();
    m.layers.push(crate::material::Layer::new("marble").unwrap());
    m.layers[0].roughness = Some(0.2);
    let material = m.prepare();
    let scene = Scene::default();
    let settings = RenderSettings { width: 64, height: 48, first_step: 8, ..RenderSettings::default() };
    let (image, shaded) = render_keeping(&material, &scene, &settings, None, &mut |_, _| {}, true).unwrap();
    let shaded = shaded.expect("a pixel-level render keeps its surfaces");
    let frame = Frame::new(&material, &scene, 64, 48);
    let hits = (0..64 * 48).filter(|i| frame.context((i % 64) as f32 + 0.5, (i / 64) as f32 + 0.5).is_some()).count();
    assert_eq!(shaded.covered(), hits, "every covered pixel kept once");
    let centres: Vec<bool> =
        (0..64 * 48).map(|i| frame.context((i % 64) as f32 + 0.5, (i / 64) as f32 + 0.5).is_some()).collect();
    assert_eq!(shaded.coverage(), centres);
    let bits = |i: &Image| i.pixels.iter().flat_map(|p| p.to_array().map(f32::to_bits)).collect::<Vec<_>>();
    assert_eq!(bits(&shaded.relight(&scene.light)), bits(&image), "the same light gives the same image");
    let moved = Scene { light: Light { direction: Vec3::new(0.6, 0.3, 0.75).normalize(), ..scene.light }, ..scene };
    let rendered = render(&material, &moved, &settings, None, &mut |_, _| {}).unwrap();
    assert_eq!(bits(&shaded.relight(&moved.light)), bits(&rendered), "a new light, without shading again");
    assert_ne!(bits(&rendered), bits(&image));
    // At every SIMD level, into a reused buffer of another size.
    for level in crate::simd::available_levels() {
        crate::simd::with_forced_level(level, || {
            let rendered = render(&material, &moved, &settings, None, &mut |_, _| {}).unwrap();
            let mut reused = Image::new(7, 3);
            shaded.relight_into(&moved.light, &mut reused);
            assert_eq!(bits(&reused), bits(&rendered), "{level:?}");
            assert_eq!((reused.width, reused.height), (64, 48));
            // Straight to the screen's bytes: what converting the image gives.
            let mut screen = vec![[0u8; 4]; 64 * 48];
            shaded.relight_srgba8_into(&moved.light, &mut screen);
            assert_eq!(screen.into_flattened(), rendered.to_srgba8(), "{level:?}");
        });
    }
    // A half-transparent surface: the checkerboard behind it shows through
    // the relit image as it does through the render.
    let mut glass = m.clone();
    let mut fade = crate::material::Layer::new("solid_fade").unwrap();
    fade.params.set("opacity", crate::param::ParamValue::Float(0.5));
    glass.layers.push(fade);
    let glass = glass.prepare();
    let (_, see_through) = render_keeping(&glass, &scene, &settings, None, &mut |_, _| {}, true).unwrap();
    let rendered = render(&glass, &moved, &settings, None, &mut |_, _| {}).unwrap();
    let mut screen = vec![[0u8; 4]; 64 * 48];
    see_through.expect("kept").relight_srgba8_into(&moved.light, &mut screen);
    assert_eq!(screen.into_flattened(), rendered.to_srgba8(), "the background behind a transparent surface");
    // Antialiased after the relight: what the whole render ends with.
    let antialiased = RenderSettings { antialias_passes: 2, ..settings };
    let full = render(&material, &moved, &antialiased, None, &mut |_, _| {}).unwrap();
    let mut reports = Vec::new();
    let relit = shaded.relight(&moved.light);
    let smooth =
        antialias(&material, &moved, &antialiased, &shaded, Instant::now(), None, &mut |r, _| reports.push(*r))
            .unwrap();
    assert_eq!(bits(&smooth), bits(&full), "a relit image antialiased is the render");
    assert_eq!(reports.iter().map(|r| (r.pass, r.last)).collect::<Vec<_>>(), [(1, false), (2, true)]);
    assert_ne!(bits(&smooth), bits(&relit), "antialiasing changes the rim");
    // A channel view does not change with the light: it keeps nothing.
    let normals = Scene { channel: Channel::Map(MapChannel::Normal), ..scene };
    assert!(render_keeping(&material, &normals, &settings, None, &mut |_, _| {}, true).unwrap().1.is_none());
    // A render stopped before pixel level keeps nothing.
    let coarse = RenderSettings { max_passes: Some(1), ..settings };
    assert!(render_keeping(&material, &scene, &coarse, None, &mut |_, _| {}, true).unwrap().1.is_none());
}

#[test]
fn the_frame_casts_the_cameras_rays() {
    // The frame keeps the camera's basis; its rays are Camera::ray's, bit
    // for bit.
    let (m, _) = counting(Duration::ZERO);
    for geometry in Geometry::ALL {
        let scene = Scene { geometry, ..Scene::default() };
        let frame = Frame::new(&m, &scene, 64, 48);
        for (px, py) in [(32.5, 24.5), (3.5, 40.5), (60.5, 2.5), (20.25, 30.75)] {
            let Some((ctx, _)) = frame.context(px, py) else { continue };
            let s = 48.0;
            let (_, dir) = frame.camera.ray((2.0 * px - 64.0) / s, (48.0 - 2.0 * py) / s);
            assert_eq!(ctx.ray_dir.to_array().map(f32::to_bits), dir.to_array().map(f32::to_bits), "{geometry:?}");
        }
    }
}

#[test]
fn a_batch_of_rays_hits_the_sphere_as_each_ray_does_at_every_simd_level() {
    // The sphere's hits are found sixteen rays at a time: the same
    // samples hit, with the same contexts bit for bit, as one ray at a
    // time, a short last chunk and the rim included.
    let (m, _) = counting(Duration::ZERO);
    let scene = Scene::default();
    let frame = Frame::new(&m, &scene, 61, 47);
    let points: Vec<(f32, f32)> =
        (0..61 * 47 + 5).map(|i| ((i % 61) as f32 + 0.37, (i / 61 % 47) as f32 + 0.61)).collect();
    let bits = |c: &ShadingContext| {
        [c.p, c.n, c.ray_origin, c.ray_dir]
            .iter()
            .flat_map(|v| v.to_array())
            .chain(c.uv.to_array())
            .chain(c.uv_scale.to_array())
            .chain([c.footprint, c.curvature.unwrap_or(-1.0)])
            .map(f32::to_bits)
            .collect::<Vec<_>>()
    };
    let one_by_one: Vec<(usize, Vec<u32>)> =
        points.iter().enumerate().filter_map(|(k, &(x, y))| frame.context(x, y).map(|(c, _)| (k, bits(&c)))).collect();
    assert!(one_by_one.len() > 1000 && one_by_one.len() < points.len(), "some rays hit, some miss");
    for level in crate::simd::available_levels() {
        let found = crate::simd::with_forced_level(level, || frame.contexts(points.iter().copied()));
        let batched: Vec<(usize, Vec<u32>)> = found.which.iter().zip(&found.ctxs).map(|(&k, c)| (k, bits(c))).collect();
        assert!(batched == one_by_one, "{level:?}");
    }
}

#[test]
fn a_render_that_does_not_fill_coarse_passes_sends_the_same_samples() {
    let mut m = crate::material::Material::default();
    m.layers.push(crate::material::Layer::new("marble").unwrap());
    let material = m.prepare();
    let filled =
        RenderSettings { width: 72, height: 40, first_step: 8, antialias_passes: 2, ..RenderSettings::default() };
    let bare = RenderSettings { fill_coarse_passes: false, ..filled };
    let passes = |settings: &RenderSettings| {
        let mut seen = Vec::new();
        let image =
            render(&material, &Scene::default(), settings, None, &mut |r, i| seen.push((*r, i.clone()))).unwrap();
        (seen, image)
    };
    let ((with_blocks, image), (samples_only, same)) = (passes(&filled), passes(&bare));
    assert_eq!(same, image, "the finished image does not depend on it");
    assert_eq!(with_blocks.len(), samples_only.len());
    for ((report, blocks), (same_report, samples)) in with_blocks.iter().zip(&samples_only) {
        assert_eq!(report.new_samples, same_report.new_samples);
        let step = report.step;
        for (i, (b, s)) in blocks.pixels.iter().zip(&samples.pixels).enumerate() {
            let (x, y) = (i % 72, i / 72);
            if x % step == 0 && y % step == 0 {
                assert_eq!(b, s, "pass {} pixel ({x}, {y}): a sample", report.pass);
            } else {
                // Between the samples: a block of the filled image, black in
                // the other.
                assert_eq!(*s, Vec3::ZERO, "pass {} pixel ({x}, {y})", report.pass);
            }
        }
    }
    assert!(with_blocks.iter().any(|(r, _)| r.step > 1), "coarse passes were compared");
}
