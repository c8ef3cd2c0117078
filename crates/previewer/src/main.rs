//! `previewer [PRESET.toml]`: opens Patina's texture editor, on the given
//! preset, else the last session, else a shipped preset.

use std::path::PathBuf;

fn main() -> eframe::Result {
    let path = std::env::args_os().nth(1).map(PathBuf::from);
    let options = eframe::NativeOptions {
        renderer: eframe::Renderer::Glow,
        viewport: eframe::egui::ViewportBuilder::default().with_inner_size([1400.0, 860.0]).with_title("Patina"),
        ..Default::default()
    };
    eframe::run_native(
        "Patina",
        options,
        Box::new(move |cc| Ok(Box::new(previewer::PatinaApp::from_creation_context(cc, path)))),
    )
}
