//! Pictures where people would rather look than read: the transition
//! mapping curve, the ridge profile's cross-section, and the noise
//! histogram with its equalization curve (the chapter's Figs. 6.6 and 6.7).

use eframe::egui::Ui;
use egui_plot::{Bar, BarChart, Line, Plot, PlotPoints};
use texcore::{DistributionKey, EqualizationCache, Layer};

use crate::background::Job;

fn small_plot(id: &str) -> Plot<'static> {
    Plot::new(id.to_string())
        .height(110.0)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .show_axes([true, true])
}

/// The plots' one piece of state: the noise distribution being measured in
/// the background for the histogram, if any.
#[derive(Default)]
pub struct Plots {
    measuring: Option<(DistributionKey, Job<(), ()>)>,
}

impl Plots {
    /// Plots for the selected layer, whichever apply.
    pub fn show(&mut self, ui: &mut Ui, layer: &Layer) {
        layer_plots(ui, layer, self);
    }

    /// Measures `fractal`'s table in the background, so the histogram
    /// appears without the UI waiting: one job for the fractal on screen,
    /// replaced (and the old one cancelled) when another is shown.
    fn measure(&mut self, fractal: texcore::Fractal, ctx: &eframe::egui::Context) {
        let key = DistributionKey::of(&fractal);
        if self.measuring.as_ref().is_some_and(|(k, _)| *k == key) {
            return;
        }
        let job = Job::start("equalize", Some(ctx.clone()), move |_| {
            let _ = EqualizationCache::global().get(&fractal);
        });
        self.measuring = Some((key, job));
    }
}

fn layer_plots(ui: &mut Ui, layer: &Layer, plots: &mut Plots) {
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
                plots.measure(fractal, ui.ctx());
                ui.label("Measuring the noise distribution...");
            }
        }
    }
}
