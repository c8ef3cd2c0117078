//! Pictures where people would rather look than read: the transition
//! mapping curve, the ridge profile's cross-section, and the noise
//! histogram with its equalization curve (the chapter's Figs. 6.6 and 6.7).

use eframe::egui::Ui;
use egui_plot::{Bar, BarChart, Line, Plot, PlotPoints};
use texcore::{EqualizationCache, Layer};

fn small_plot(id: &str) -> Plot<'static> {
    Plot::new(id.to_string())
        .height(110.0)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .show_axes([true, true])
}

/// Plots for the selected layer, whichever apply.
pub fn layer_plots(ui: &mut Ui, layer: &Layer) {
    if let Some(t) = layer.transition() {
        let points: Vec<[f64; 2]> =
            t.curve(0.0, 1.0, 200).into_iter().map(|[x, y]| [f64::from(x), f64::from(y)]).collect();
        ui.label("Transition mapping (Fig. 6.2): coverage in % of the surface to strength");
        small_plot("transition").include_y(0.0).include_y(1.0).show(ui, |p| {
            p.line(Line::new("mapping", PlotPoints::from(points)));
        });
    }
    if let Some(profile) = layer.ridge_profile() {
        let w = (profile.ridge_width * 0.5).max(1e-4);
        let points: Vec<[f64; 2]> = (0..=200)
            .map(|i| {
                let d = -1.3 * w + 2.6 * w * i as f32 / 200.0;
                [f64::from(d), f64::from(profile.height(d).0)]
            })
            .collect();
        ui.label("Joint cross-section: height across the seam");
        small_plot("ridge").include_y(0.0).include_y(1.0).data_aspect(0.0).show(ui, |p| {
            p.line(Line::new("profile", PlotPoints::from(points)));
        });
    }
    if let Some(fractal) = layer.fractal() {
        match EqualizationCache::global().peek(&fractal) {
            Some(eq) => {
                let (lo, hi) = eq.range();
                let bins = 48;
                let width = (hi - lo) / bins as f32;
                let bars: Vec<Bar> = eq
                    .histogram(bins)
                    .into_iter()
                    .enumerate()
                    .map(|(i, h)| {
                        Bar::new(f64::from(lo + width * (i as f32 + 0.5)), f64::from(h)).width(f64::from(width))
                    })
                    .collect();
                ui.label("Noise histogram (Fig. 6.6)");
                small_plot("histogram").show(ui, |p| p.bar_chart(BarChart::new("histogram", bars)));
                let curve: Vec<[f64; 2]> = (0..=100)
                    .map(|i| [f64::from(i as f32 / 100.0), f64::from(eq.value_at(i as f32 / 100.0))])
                    .collect();
                ui.label(format!(
                    "Percentage to noise value (Fig. 6.7); Gaussian model off by {:.1}%",
                    eq.gaussian_error() * 100.0
                ));
                small_plot("equalization").show(ui, |p| p.line(Line::new("equalization", PlotPoints::from(curve))));
            }
            None => {
                measure_in_background(fractal);
                ui.label("Measuring the noise distribution...");
                ui.ctx().request_repaint_after(std::time::Duration::from_millis(100));
            }
        }
    }
}

/// Measures `fractal`'s table on a background thread (once per
/// configuration), so the histogram appears without the UI waiting.
fn measure_in_background(fractal: texcore::Fractal) {
    use std::collections::HashSet;
    use std::sync::{Mutex, OnceLock};
    static STARTED: OnceLock<Mutex<HashSet<texcore::DistributionKey>>> = OnceLock::new();
    let key = texcore::DistributionKey::of(&fractal);
    let started = STARTED.get_or_init(Mutex::default);
    let fresh = started.lock().map(|mut s| s.insert(key)).unwrap_or(false);
    if fresh {
        let _ = std::thread::Builder::new().name("patina-equalize".into()).spawn(move || {
            let _ = EqualizationCache::global().get(&fractal);
        });
    }
}
