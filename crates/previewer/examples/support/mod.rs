//! What the previewer's timing examples share: driving the render worker
//! as the app does, and nudging a material as a slider drag would.

// Each example compiles its own copy and reads only some of it.
#![allow(dead_code)]

use std::time::{Duration, Instant};

use previewer::RenderWorker;
use texcore::render::PassReport;
use texcore::{Material, ParamValue};

/// The passes of one request, as they arrived.
pub struct Passes {
    /// When the first pass arrived, from the start given.
    pub first: Duration,
    /// When the last pass arrived.
    pub last: Duration,
    /// The first pass's report.
    pub first_report: PassReport,
    /// The cost per sample the worker had measured by the last pass.
    pub ns_per_sample: Option<f64>,
}

/// Waits for the passes of `generation`, timed from `start`.
pub fn passes(worker: &RenderWorker, generation: u64, start: Instant) -> Passes {
    let mut first = None;
    loop {
        if let Some(pass) = worker.latest().filter(|p| p.generation == generation) {
            let at = start.elapsed();
            let (first_at, first_report) = *first.get_or_insert((at, pass.report));
            if pass.report.last {
                return Passes { first: first_at, last: at, first_report, ns_per_sample: pass.ns_per_sample };
            }
        }
        std::thread::sleep(Duration::from_micros(200));
    }
}

/// The material with its first layer's first float parameter scaled by
/// `factor`: what a small slider drag does.
pub fn nudged(material: &Material, factor: f32) -> Material {
    let mut m = material.clone();
    if let Some(layer) = m.layers.first_mut()
        && let Some(texture) = texcore::find_texture(&layer.texture)
        && let Some(spec) = texture.params().iter().find(|s| matches!(s.default, ParamValue::Float(_)))
    {
        let v = layer.params.float(texture.params(), spec.id);
        layer.params.set(spec.id, ParamValue::Float(v * factor));
    }
    m
}

/// The median of `v` (the upper one of an even count); `v` is not empty.
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}
