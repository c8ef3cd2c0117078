//! The render worker: a named thread fed by a channel of jobs, with the
//! shared generation counter. A new job makes every older one stale; the
//! worker drops stale work between tiles and starts the new render at once.
//! After each pass it sends the image back and asks egui for a repaint; the
//! UI only drains what has arrived and never waits.

use std::sync::mpsc::{Receiver, Sender, channel};

use texcore::Material;
use texcore::render::{Generation, PassReport, RenderSettings, Scene, render};

/// A pass the worker finished.
pub struct RenderedPass {
    /// The generation the pass belongs to.
    pub generation: u64,
    /// Its report (step, samples, time).
    pub report: PassReport,
    /// The image so far, sRGB.
    pub image: eframe::egui::ColorImage,
}

struct Job {
    generation: u64,
    material: Material,
    scene: Scene,
    size: usize,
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
    #[must_use]
    pub fn spawn(repaint: Option<eframe::egui::Context>) -> Self {
        let (job_tx, job_rx) = channel::<Job>();
        let (pass_tx, pass_rx) = channel();
        let generation = Generation::new();
        let shared = generation.clone();
        let spawned = std::thread::Builder::new().name("patina-render".into()).spawn(move || {
            while let Ok(mut job) = job_rx.recv() {
                // Only the newest request matters.
                while let Ok(newer) = job_rx.try_recv() {
                    job = newer;
                }
                if job.generation != shared.current() {
                    continue;
                }
                let settings = RenderSettings { width: job.size, height: job.size, ..RenderSettings::default() };
                let cancel = Some((&shared, job.generation));
                let mut send = |report: &PassReport, image: &texcore::render::Image| {
                    let bytes = image.to_srgba8();
                    let image = eframe::egui::ColorImage::from_rgba_unmultiplied([image.width, image.height], &bytes);
                    let _ = pass_tx.send(RenderedPass { generation: job.generation, report: *report, image });
                    if let Some(ctx) = &repaint {
                        ctx.request_repaint();
                    }
                };
                // A noise configuration never measured before: show a coarse
                // pass from quick provisional tables at once, then measure
                // the real ones and render from them (the image that stays
                // never depends on a provisional table).
                if let Some(quick) = job.material.prepare_provisional() {
                    let coarse = RenderSettings { max_passes: Some(1), ..settings };
                    let _ = render(&quick, &job.scene, &coarse, cancel, &mut |report, image| {
                        send(&PassReport { last: false, ..*report }, image);
                    });
                }
                let prepared = job.material.prepare();
                let _ = render(&prepared, &job.scene, &settings, cancel, &mut send);
            }
        });
        // Without a thread the app still runs, it just shows no preview.
        let jobs = spawned.is_ok().then_some(job_tx);
        Self { jobs, passes: pass_rx, generation }
    }

    /// Asks for a new render; returns its generation. Older renders stop.
    pub fn request(&self, material: &Material, scene: Scene, size: usize) -> u64 {
        let generation = self.generation.advance();
        if let Some(jobs) = &self.jobs {
            let _ = jobs.send(Job { generation, material: material.clone(), scene, size });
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
