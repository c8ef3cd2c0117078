//! The render worker: a named thread fed by a channel of jobs, with the
//! shared generation counter. A new job makes every older one stale; the
//! worker drops stale work between tiles and starts the new render at once.
//! After each pass it sends the image back and asks egui for a repaint; the
//! UI only drains what has arrived and never waits. A request that differs
//! from the last finished one only in its light is relit from that render's
//! kept surfaces, in milliseconds, without evaluating the material, and
//! antialiased after that unless the light moves again.

use std::cell::Cell;
use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender, channel};
use std::time::Duration;

use eframe::egui::{Color32, ColorImage};

use texcore::render::{
    Generation, Light, PassReport, RenderSettings, Scene, Shaded, antialias, render, render_keeping,
};
use texcore::{Material, PreparedMaterial};

/// A pass the worker finished.
pub struct RenderedPass {
    /// The generation the pass belongs to.
    pub generation: u64,
    /// Its report (step, samples, time).
    pub report: PassReport,
    /// The cost of a sample the worker has measured so far (ns), from the
    /// largest pass of the newest render: what the next render's first
    /// pass is chosen by ([`first_step_for`]). None before any render.
    pub ns_per_sample: Option<f64>,
    /// The image so far, sRGB. Shared: a relit image's buffer goes back
    /// to the worker for the next relight once the screen has taken it.
    pub image: Arc<ColorImage>,
}

struct Job {
    generation: u64,
    material: Material,
    scene: Scene,
    size: usize,
    mode: Mode,
}

/// How much of the refinement a request wants.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// The whole refinement, antialiased at the end.
    Still,
    /// One pass that fits a frame of playback.
    Playing,
}

/// Time for the first pass of a still render: short enough that a drag
/// shows fresh detail every frame.
pub const FIRST_PASS_BUDGET: Duration = Duration::from_millis(8);
/// Time for a frame of playback (a little under 1/24 s, leaving room for
/// the upload and the UI).
pub const PLAYBACK_BUDGET: Duration = Duration::from_millis(30);
/// Antialiasing passes after pixel level.
pub const ANTIALIAS_PASSES: usize = 2;

/// The finest first step (a power of two) whose pass over a `width` ×
/// `height` image fits `budget` at `ns_per_sample`; with no measurement
/// yet, a coarse 16.
#[must_use]
pub fn first_step_for(ns_per_sample: Option<f64>, width: usize, height: usize, budget: Duration) -> usize {
    let Some(ns) = ns_per_sample.filter(|ns| ns.is_finite() && *ns > 0.0) else { return 16 };
    let mut step = 1;
    while step < 64 {
        let samples = width.div_ceil(step) * height.div_ceil(step);
        if samples as f64 * ns <= budget.as_secs_f64() * 1e9 {
            break;
        }
        step *= 2;
    }
    step
}

/// The samples of a coarse pass of `step`: pixel (x·step, y·step) of
/// `image` for every block, one pixel per block.
fn samples_of(image: &texcore::render::Image, step: usize) -> texcore::render::Image {
    let (w, h) = (image.width.div_ceil(step), image.height.div_ceil(step));
    let pixels = (0..h).flat_map(|y| (0..w).map(move |x| image.get(x * step, y * step))).collect();
    texcore::render::Image { width: w, height: h, pixels }
}

/// The shaded surfaces of the last finished still render, with what they
/// depend on: a job that differs only in its light is relit from them
/// (and antialiased with the prepared material) instead of rendered again.
struct Kept {
    /// The material, as [`Material::effective`] gives it.
    material: Material,
    /// The scene with the default light (the light does not matter).
    scene: Scene,
    size: usize,
    shaded: Shaded,
    prepared: PreparedMaterial,
}

/// `image` made ready to be written at `size`: the same buffer when no
/// one else holds it any more (the screen has uploaded it) and its size
/// fits, otherwise a new one.
fn writable_image(image: &mut Option<Arc<ColorImage>>, size: [usize; 2]) -> &mut ColorImage {
    let blank = || Arc::new(ColorImage::filled(size, Color32::BLACK));
    if image.as_mut().is_none_or(|i| i.size != size || Arc::get_mut(i).is_none()) {
        *image = Some(blank());
    }
    // Held here alone now: make_mut does not copy.
    Arc::make_mut(image.get_or_insert_with(blank))
}

/// Handle to the render thread. Dropping it stops the thread without
/// waiting for it.
pub struct RenderWorker {
    jobs: Option<Sender<Job>>,
    passes: Receiver<RenderedPass>,
    generation: Generation,
}

impl RenderWorker {
    /// Starts the worker; `repaint` is asked to repaint after every pass.
    /// Freed frame buffers stay with the process for the next render (see
    /// the allocator module).
    #[must_use]
    pub fn spawn(repaint: Option<eframe::egui::Context>) -> Self {
        crate::allocator::keep_freed_memory();
        let (job_tx, job_rx) = channel::<Job>();
        let (pass_tx, pass_rx) = channel();
        let generation = Generation::new();
        let shared = generation.clone();
        let spawned = std::thread::Builder::new().name("patina-render".into()).spawn(move || {
            // The measured cost of a sample, from the largest pass of the
            // last render: it sets the next first pass.
            let mut ns_per_sample: Option<f64> = None;
            // The last finished still render's surfaces.
            let mut kept: Option<Kept> = None;
            // The last relit image: the next relight writes into it again
            // once the screen has uploaded it (a fresh 1024² buffer is 4 MB
            // of memory touched for the first time, a few ms of the relight).
            let mut relit: Option<Arc<ColorImage>> = None;
            while let Ok(mut job) = job_rx.recv() {
                // Only the newest request matters.
                while let Ok(newer) = job_rx.try_recv() {
                    job = newer;
                }
                if job.generation != shared.current() {
                    continue;
                }
                // Keyed parameters at the scene's time.
                if job.material.is_keyed() {
                    job.material = job.material.at(job.scene.time);
                }
                let budget = if job.mode == Mode::Playing { PLAYBACK_BUDGET } else { FIRST_PASS_BUDGET };
                let settings = RenderSettings {
                    width: job.size,
                    height: job.size,
                    first_step: first_step_for(ns_per_sample, job.size, job.size, budget),
                    antialias_passes: if job.mode == Mode::Still { ANTIALIAS_PASSES } else { 0 },
                    max_passes: (job.mode == Mode::Playing).then_some(1),
                    // A coarse pass is sent as its samples alone (below).
                    fill_coarse_passes: false,
                };
                let cancel = Some((&shared, job.generation));
                // The last still render's surfaces once they describe another
                // material: freed as soon as this render's first pass is on
                // its way (freeing 64 MB took 2–6 ms, which a drag waited
                // for), not after the render (where it delayed the first
                // relight).
                let retired: Cell<Option<Kept>> = Cell::new(None);
                // What a relight reports (it measures no samples).
                let measured = ns_per_sample;
                let mut previous = Duration::ZERO;
                let mut largest = 0;
                let mut send = |report: &PassReport, image: &texcore::render::Image| {
                    // Each render (the provisional one, then the real one)
                    // counts from its own start.
                    let since = if report.pass == 0 { Duration::ZERO } else { previous };
                    let spent = report.elapsed.saturating_sub(since);
                    previous = report.elapsed;
                    if report.new_samples >= largest && report.new_samples > 0 {
                        largest = report.new_samples;
                        ns_per_sample = Some(spent.as_secs_f64() * 1e9 / report.new_samples as f64);
                    }
                    // A coarse pass holds one sample per step × step block:
                    // send just those samples (the texture shows them as
                    // blocks), not the full-size image, whose conversion
                    // cost more than the pass at 1024².
                    let coarse;
                    let image = if report.step > 1 {
                        coarse = samples_of(image, report.step);
                        &coarse
                    } else {
                        image
                    };
                    // Opaque colors, straight into the texture's pixels.
                    let pixels = image.map_srgb8(|[r, g, b]| Color32::from_rgb(r, g, b));
                    let image = Arc::new(ColorImage::new([image.width, image.height], pixels));
                    let _ = pass_tx.send(RenderedPass {
                        generation: job.generation,
                        report: *report,
                        ns_per_sample,
                        image,
                    });
                    if let Some(ctx) = &repaint {
                        ctx.request_repaint();
                    }
                    drop(retired.take());
                };
                // A noise configuration never measured before: show a coarse
                // pass from quick provisional tables at once, then measure
                // the real ones and render from them (the image that stays
                // never depends on a provisional table).
                if let Some(quick) = job.material.prepare_provisional() {
                    let coarse = RenderSettings { max_passes: Some(1), antialias_passes: 0, ..settings };
                    let _ = render(&quick, &job.scene, &coarse, cancel, &mut |report, image| {
                        send(&PassReport { last: false, ..*report }, image);
                    });
                }
                let effective = job.material.effective();
                let unlit = Scene { light: Light::default(), ..job.scene };
                if job.mode == Mode::Still
                    && let Some(Kept { shaded, prepared, .. }) =
                        kept.as_ref().filter(|k| k.material == effective && k.scene == unlit && k.size == job.size)
                {
                    let start = std::time::Instant::now();
                    let image = writable_image(&mut relit, [shaded.width, shaded.height]);
                    shaded.relight_srgba8_into(&job.scene.light, bytemuck::cast_slice_mut(&mut image.pixels));
                    let last = settings.antialias_passes == 0;
                    let report = PassReport { pass: 0, step: 1, new_samples: 0, elapsed: start.elapsed(), last };
                    if let Some(image) = &relit {
                        let pass = RenderedPass {
                            generation: job.generation,
                            report,
                            ns_per_sample: measured,
                            image: image.clone(),
                        };
                        let _ = pass_tx.send(pass);
                    }
                    if let Some(ctx) = &repaint {
                        ctx.request_repaint();
                    }
                    // Once the light rests (no newer request came while it
                    // was relit), the relit image is antialiased as a render
                    // would have been; the next light move cancels it.
                    if !last && job.generation == shared.current() {
                        let start = std::time::Instant::now();
                        let _ = antialias(prepared, &job.scene, &settings, shaded, start, cancel, &mut send);
                    }
                    continue;
                }
                // The tile shape shows what `bake --mapping tile` writes:
                // figures snapped to a whole number per tile.
                let prepared = if job.scene.geometry == texcore::render::Geometry::Tile {
                    job.material.prepare_tiled_at(0.0, texcore::tile::SIDE).0
                } else {
                    job.material.prepare()
                };
                let keep = job.mode == Mode::Still;
                retired.set(kept.take());
                if let Ok((_, Some(shaded))) = render_keeping(&prepared, &job.scene, &settings, cancel, &mut send, keep)
                {
                    kept = Some(Kept { material: effective, scene: unlit, size: job.size, shaded, prepared });
                }
            }
        });
        // Without a thread the app still runs, it just shows no preview.
        let jobs = spawned.is_ok().then_some(job_tx);
        Self { jobs, passes: pass_rx, generation }
    }

    /// Asks for a new render of `size` × `size` pixels; returns its
    /// generation. Older renders stop.
    pub fn request(&self, material: &Material, scene: Scene, size: usize, mode: Mode) -> u64 {
        let generation = self.generation.advance();
        if let Some(jobs) = &self.jobs {
            let _ = jobs.send(Job { generation, material: material.clone(), scene, size, mode });
        }
        generation
    }

    /// The current generation.
    #[must_use]
    pub fn generation(&self) -> u64 {
        self.generation.current()
    }

    /// The newest finished pass of the current generation, if any arrived.
    pub fn latest(&self) -> Option<RenderedPass> {
        let current = self.generation.current();
        self.passes.try_iter().filter(|p| p.generation == current).last()
    }
}

impl Drop for RenderWorker {
    fn drop(&mut self) {
        // Make the running render stale and close the job channel: the
        // thread finishes its tile and exits on its own.
        self.generation.advance();
        self.jobs = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_coarse_pass_is_sent_as_its_samples() {
        let mut image = texcore::render::Image::new(5, 3);
        for (i, p) in image.pixels.iter_mut().enumerate() {
            *p = texcore::glam::Vec3::splat(i as f32);
        }
        let small = samples_of(&image, 2);
        assert_eq!((small.width, small.height), (3, 2));
        let values: Vec<f32> = small.pixels.iter().map(|p| p.x).collect();
        assert_eq!(values, [0.0, 2.0, 4.0, 10.0, 12.0, 14.0]);
    }

    #[test]
    fn the_first_pass_is_the_finest_that_fits_its_budget() {
        let budget = Duration::from_millis(8);
        // 100 ns a sample: 80,000 samples fit, so a 1024² image starts at
        // step 4 (65,536 samples) and a 256² one at pixel level.
        assert_eq!(first_step_for(Some(100.0), 1024, 1024, budget), 4);
        assert_eq!(first_step_for(Some(100.0), 256, 256, budget), 1);
        // A slow material starts coarser; none ever starts coarser than 64.
        assert_eq!(first_step_for(Some(1000.0), 1024, 1024, budget), 16);
        assert_eq!(first_step_for(Some(1e9), 1024, 1024, budget), 64);
        // Before any measurement, or with a broken one.
        assert_eq!(first_step_for(None, 1024, 1024, budget), 16);
        assert_eq!(first_step_for(Some(f64::NAN), 1024, 1024, budget), 16);
    }

    #[test]
    fn each_pass_reports_the_cost_that_sets_the_next_first_pass() {
        let wait = |worker: &RenderWorker, generation: u64| {
            let (mut passes, deadline) = (Vec::new(), std::time::Instant::now() + Duration::from_secs(60));
            while passes.last().is_none_or(|p: &RenderedPass| !p.report.last) {
                assert!(std::time::Instant::now() < deadline, "the render never finished");
                passes.extend(worker.passes.try_iter().filter(|p| p.generation == generation));
                std::thread::sleep(Duration::from_millis(1));
            }
            passes
        };
        let mut material = Material::default();
        material.layers.push(texcore::Layer::new("marble").expect("marble"));
        let worker = RenderWorker::spawn(None);
        let first = wait(&worker, worker.request(&material, Scene::default(), 512, Mode::Still));
        let ns = first.last().and_then(|p| p.ns_per_sample).expect("a render measures its cost");
        assert!(ns.is_finite() && ns > 0.0, "{ns}");
        // Another time: rendered again, not relit.
        let later = Scene { time: 1.0, ..Scene::default() };
        let next = wait(&worker, worker.request(&material, later, 512, Mode::Still));
        assert!(next[0].report.new_samples > 0, "rendered");
        let step = first_step_for(Some(ns), 512, 512, FIRST_PASS_BUDGET);
        assert_eq!(next[0].report.step, step, "the first pass chosen by the cost reported");
    }
}
