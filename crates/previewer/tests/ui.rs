//! The editor driven through its accessibility tree (egui_kittest): no
//! window or GPU needed.

use std::time::{Duration, Instant};

use eframe::egui::{self, accesskit::Role};
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use previewer::PatinaApp;
use texcore::{Layer, Material, ParamKind, ParamValue, registry};

fn harness_for(material: Material) -> Harness<'static, PatinaApp> {
    let app = PatinaApp::new(material, None, None);
    Harness::builder().with_size(egui::vec2(1500.0, 3200.0)).build_ui_state(|ui, app: &mut PatinaApp| app.ui(ui), app)
}

/// Steps the UI until `done` holds (the render worker runs in real time).
fn step_until(h: &mut Harness<'_, PatinaApp>, what: &str, done: impl Fn(&PatinaApp) -> bool) {
    let start = Instant::now();
    while !done(h.state()) {
        assert!(start.elapsed() < Duration::from_secs(60), "timed out waiting for {what}");
        h.step();
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Nodes whose role is `role` (any, when None) and whose name passes `name`.
fn count(h: &Harness<'_, PatinaApp>, role: Option<Role>, name: impl Fn(&str) -> bool) -> usize {
    h.query_all_by(|n| role.is_none_or(|r| n.role() == r) && n.label().is_some_and(|l| name(&l))).count()
}

fn one_layer(id: &str) -> Material {
    Material { name: id.into(), layers: vec![Layer::new(id).unwrap()], ..Material::default() }
}

#[test]
fn every_parameter_of_every_texture_has_a_labeled_widget() {
    for texture in registry() {
        // The harness itself fails when any input widget has no accessible name.
        let mut h = harness_for(one_layer(texture.id()));
        h.run_steps(3);
        for spec in texture.params() {
            let named = |role: Role| count(&h, Some(role), |l| l == spec.label);
            match spec.kind {
                ParamKind::Float | ParamKind::Int => {
                    assert!(named(Role::Slider) >= 1, "{}.{}: slider", texture.id(), spec.id);
                }
                ParamKind::Bool => assert!(named(Role::CheckBox) >= 1, "{}.{}: checkbox", texture.id(), spec.id),
                ParamKind::Levels => {
                    let fields = count(&h, Some(Role::SpinButton), |l| l.starts_with(spec.label));
                    assert_eq!(fields, 4, "{}.{}", texture.id(), spec.id);
                }
                ParamKind::ColorSpline => {
                    let knots = count(&h, Some(Role::Button), |l| l.starts_with(&format!("{} knot", spec.label)));
                    assert!(knots >= 2, "{}.{}: spline knots", texture.id(), spec.id);
                }
                ParamKind::File => {
                    assert!(named(Role::TextInput) >= 1, "{}.{}: path field", texture.id(), spec.id);
                }
                ParamKind::Color | ParamKind::Choice(_) => {
                    assert!(count(&h, None, |l| l == spec.label) >= 1, "{}.{}", texture.id(), spec.id);
                }
            }
            h.get_by_label(&format!("Reset {} to its default", spec.label));
            assert!(count(&h, None, |l| l.starts_with(&format!("Lock {} ", spec.label))) >= 1);
        }
    }
}

#[test]
fn changing_a_slider_restarts_the_render_and_the_new_image_arrives() {
    let mut h = harness_for(one_layer("marble"));
    step_until(&mut h, "the first image", |a| a.generation() > 0 && a.shown().0 == a.generation());
    let before = h.state().generation();
    h.get_by_role_and_label(Role::Slider, "Scale").set_value_accesskit(2.5);
    h.run_steps(2);
    let after = h.state().generation();
    assert!(after > before, "the generation advances with the change");
    assert_eq!(h.state().material().layers[0].params.get("scale"), Some(&ParamValue::Float(2.5)));
    step_until(&mut h, "the new image", |a| a.shown().0 == after);
    step_until(&mut h, "the final pass", |a| a.shown().1.is_some_and(|r| r.step == 1));
}

#[test]
fn undo_restores_the_previous_value_and_redo_reapplies_it() {
    let mut h = harness_for(one_layer("checker_tiles"));
    h.run_steps(2);
    let original = h.state().material().clone();
    h.get_by_role_and_label(Role::Slider, "Tile size").set_value_accesskit(1.25);
    h.run_steps(2);
    assert_ne!(h.state().material(), &original);
    let edited = h.state().material().clone();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(h.state().material(), &original, "undo");
    h.state_mut().run(previewer::menu::Command::Redo);
    assert_eq!(h.state().material(), &edited, "redo");
}

#[test]
fn randomize_changes_every_unlocked_parameter_and_no_locked_one() {
    let mut h = harness_for(one_layer("noise_color"));
    h.run_steps(2);
    h.get_by_label("Lock Scale (randomize, mutate and evolution leave it alone)").click();
    h.get_by_label("Lock Octaves (randomize, mutate and evolution leave it alone)").click();
    h.run_steps(2);
    let before = h.state().material().clone();
    h.get_by_role_and_label(Role::Button, "Randomize").click();
    h.run_steps(2);
    let after = h.state().material();
    let params = registry().iter().find(|t| t.id() == "noise_color").unwrap().params();
    let (b, a) = (&before.layers[0].params, &after.layers[0].params);
    assert_eq!(b.get("scale"), a.get("scale"));
    assert_eq!(b.get("octaves"), a.get("octaves"));
    for spec in params.iter().filter(|s| s.id != "scale" && s.id != "octaves") {
        assert_ne!(b.get(spec.id), a.get(spec.id), "{} changes", spec.id);
    }
}

#[test]
fn saving_then_loading_a_preset_round_trips_and_a_bad_file_keeps_the_material() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("mine.toml");
    let mut h = harness_for(one_layer("bricks"));
    h.run_steps(1);
    h.state_mut().run(previewer::menu::Command::Randomize);
    let saved = h.state().material().clone();
    h.state_mut().editor_mut().save_as(&path, "bricks", "").unwrap();
    let saved = Material { name: "bricks".into(), ..saved };
    h.state_mut().run(previewer::menu::Command::Randomize);
    assert_ne!(h.state().material(), &saved);
    h.state_mut().open(&path);
    h.run_steps(2);
    h.get_by_role_and_label(Role::Button, "Discard changes").click();
    h.run_steps(2);
    assert_eq!(h.state().material(), &saved);
    std::fs::write(dir.path().join("broken.toml"), "format = 1\nname = \"x\"\n[[layers]]\ntexture = \"nope\"\n")
        .unwrap();
    h.state_mut().open(&dir.path().join("broken.toml"));
    h.run_steps(2);
    assert_eq!(h.state().material(), &saved, "a failed load keeps the current material");
    assert!(h.state().messages().iter().any(|m| m.contains("broken.toml:4:11")), "{:?}", h.state().messages());
}

#[test]
fn the_gallery_takes_picks_and_advances_a_generation() {
    let mut h = harness_for(one_layer("marble"));
    h.run_steps(1);
    h.get_by_role_and_label(Role::Button, "Evolve").click();
    h.run_steps(2);
    assert_eq!(h.state().gallery().map(|g| g.generation_count()), Some(1));
    h.get_by_label("Pick variant 1").click();
    h.run_steps(1);
    h.get_by_label("Pick variant 4").click();
    h.run_steps(1);
    assert_eq!(h.state().gallery().unwrap().picks, vec![0, 3]);
    h.get_by_role_and_label(Role::Button, "Next generation").click();
    h.run_steps(2);
    assert_eq!(h.state().gallery().unwrap().generation_count(), 2);
    let before = h.state().material().clone();
    h.get_by_label("Open variant 2").click();
    h.run_steps(2);
    assert!(h.state().gallery().is_none(), "opening a variant returns to the editor");
    assert_ne!(h.state().material(), &before);
}

#[test]
fn polish_offers_each_parameter_up_and_down_and_keeps_the_pick() {
    let mut h = harness_for(one_layer("checker_tiles"));
    h.run_steps(2);
    let original = h.state().material().clone();
    let number = |m: &Material, id: &str| match m.layers[0].params.get(id) {
        Some(ParamValue::Float(v)) => f64::from(*v),
        Some(ParamValue::Int(v)) => *v as f64,
        other => panic!("{id} is {other:?}"),
    };
    let specs = registry().iter().find(|t| t.id() == "checker_tiles").unwrap().params();
    let numeric: Vec<&str> =
        specs.iter().filter(|s| matches!(s.kind, ParamKind::Float | ParamKind::Int)).map(|s| s.id).collect();
    assert!(numeric.len() >= 2);
    h.get_by_role_and_label(Role::Button, "Polish").click();
    h.run_steps(2);
    // Keeping the higher variant raises the first parameter and nothing else.
    h.get_by_role_and_label(Role::Button, "Keep higher").click();
    h.run_steps(2);
    let polished = h.state().material().clone();
    assert!(number(&polished, numeric[0]) > number(&original, numeric[0]), "{} went up", numeric[0]);
    for spec in specs.iter().filter(|s| s.id != numeric[0]) {
        assert_eq!(polished.layers[0].params.get(spec.id), original.layers[0].params.get(spec.id), "{}", spec.id);
    }
    // Polish moves on to the second parameter; keeping its lower variant
    // lowers it, and each pick is one undo step.
    h.get_by_role_and_label(Role::Button, "Keep lower").click();
    h.run_steps(2);
    let twice = h.state().material().clone();
    assert!(number(&twice, numeric[1]) < number(&polished, numeric[1]), "{} went down", numeric[1]);
    assert_eq!(number(&twice, numeric[0]), number(&polished, numeric[0]));
    // Keeping the current value changes nothing.
    h.get_by_role_and_label(Role::Button, "Keep current").click();
    h.run_steps(2);
    assert_eq!(h.state().material(), &twice);
    h.state_mut().run(previewer::menu::Command::Undo);
    assert_eq!(h.state().material(), &polished, "undo takes the last pick back");
    h.state_mut().run(previewer::menu::Command::Undo);
    assert_eq!(h.state().material(), &original, "and the first");
}

#[test]
fn a_knot_swatch_opens_on_the_first_click_and_escape_closes_it() {
    // egui's own color picker labels its copy button with a glyph its
    // default fonts lack (it shows as a box): allowed here only.
    let app = PatinaApp::new(one_layer("marble"), None, None);
    let mut h = Harness::builder()
        .with_size(egui::vec2(1500.0, 3200.0))
        .allow_missing_glyphs()
        .build_ui_state(|ui, app: &mut PatinaApp| app.ui(ui), app);
    h.run_steps(3);
    h.get_by_label("Stone colors: color of the selected knot").click();
    h.run_steps(3);
    assert!(egui::Popup::is_any_open(&h.ctx), "the color picker is open after one click");
    h.key_press(egui::Key::Escape);
    h.run_steps(2);
    assert!(!egui::Popup::is_any_open(&h.ctx), "Escape closes it");
}

#[test]
fn the_preview_renders_at_the_panels_physical_pixels() {
    for ppp in [1.0f32, 2.0] {
        let app = PatinaApp::new(one_layer("solid_fade"), None, None);
        let mut h = Harness::builder()
            .with_size(egui::vec2(1500.0, 1200.0))
            .with_pixels_per_point(ppp)
            .build_ui_state(|ui, app: &mut PatinaApp| app.ui(ui), app);
        h.run_steps(3);
        let (size, side) = (h.state().preview_size(), h.state().preview_side());
        assert!((600.0..=1100.0).contains(&side), "a panel of about 850 points: {side}");
        // The image has as many pixels as its panel at this scale.
        assert_eq!(size, (side * ppp).round() as usize, "at {ppp} pixels per point");
        // The request carries the size; its passes arrive to the last.
        step_until(&mut h, "the full refinement", |app| {
            let (shown, last) = app.shown();
            shown == app.generation() && last.is_some_and(|r| r.last)
        });
    }
}

#[test]
fn a_layers_roughness_is_switched_on_set_and_undone() {
    let mut h = harness_for(one_layer("solid_fade"));
    h.run_steps(2);
    assert_eq!(h.state().material().layers[0].roughness, None);
    h.get_by_role_and_label(Role::CheckBox, "Layer 1 sets roughness").click();
    h.run_steps(2);
    assert_eq!(h.state().material().layers[0].roughness, Some(0.5), "on, from the bare surface's 0.5");
    h.get_by_role_and_label(Role::Slider, "roughness").set_value_accesskit(0.2);
    h.run_steps(2);
    assert_eq!(h.state().material().layers[0].roughness, Some(0.2));
    h.state_mut().run(previewer::menu::Command::Undo);
    assert_eq!(h.state().material().layers[0].roughness, Some(0.5), "undo the value");
    h.state_mut().run(previewer::menu::Command::Undo);
    assert_eq!(h.state().material().layers[0].roughness, None, "undo the switch");
}

#[test]
fn a_layers_specular_is_switched_on_set_and_undone_apart_from_its_roughness() {
    let mut h = harness_for(one_layer("solid_fade"));
    h.run_steps(2);
    h.get_by_role_and_label(Role::CheckBox, "Layer 1 sets specular").click();
    h.run_steps(2);
    assert_eq!(h.state().material().layers[0].specular, Some(0.5), "on, from the bare surface's 0.5");
    h.get_by_role_and_label(Role::Slider, "specular").set_value_accesskit(0.1);
    h.run_steps(2);
    let layer = &h.state().material().layers[0];
    assert_eq!((layer.specular, layer.roughness), (Some(0.1), None));
    h.state_mut().run(previewer::menu::Command::Undo);
    assert_eq!(h.state().material().layers[0].specular, Some(0.5), "undo the value");
    h.state_mut().run(previewer::menu::Command::Undo);
    assert_eq!(h.state().material().layers[0].specular, None, "undo the switch");
}

#[test]
fn moving_the_light_relights_the_finished_image_without_shading_again() {
    let app = PatinaApp::new(one_layer("marble"), None, None);
    let mut h = Harness::builder()
        .with_size(egui::vec2(1200.0, 800.0))
        .build_ui_state(|ui, app: &mut PatinaApp| app.ui(ui), app);
    let finished = |app: &PatinaApp| {
        let (shown, last) = app.shown();
        shown == app.generation() && last.is_some_and(|r| r.last)
    };
    step_until(&mut h, "the first full refinement", finished);
    let light = &mut h.state_mut().scene_mut().light;
    light.direction = texcore::glam::Vec3::new(0.7, 0.2, 0.7).normalize();
    h.step();
    // Relit at full resolution with no sample evaluated, then antialiased.
    let relit = std::cell::Cell::new(None);
    step_until(&mut h, "the relit image, antialiased", |app: &PatinaApp| {
        let (shown, last) = app.shown();
        if shown == app.generation()
            && let Some(report) = last.filter(|r| r.pass == 0)
        {
            relit.set(Some(report));
        }
        finished(app)
    });
    let report = relit.get().expect("the relit pass was shown before the antialiased ones");
    assert_eq!((report.step, report.new_samples), (1, 0), "relit at full resolution, no sample evaluated: {report:?}");
    assert!(h.state().shown().1.unwrap().new_samples > 0, "then antialiased");
    // A change to the material renders again.
    h.get_by_role_and_label(Role::Slider, "Scale").set_value_accesskit(1.5);
    h.step();
    step_until(&mut h, "the new render", finished);
    assert!(h.state().shown().1.unwrap().new_samples > 0);
}

#[test]
fn the_map_view_tiles_and_shows_each_channel_and_the_box_is_a_shape() {
    use texcore::MapChannel;
    use texcore::render::{Channel, Geometry, View};
    let mut h = harness_for(one_layer("checker_tiles"));
    h.run_steps(2);
    h.get_by_label("box").click();
    h.run_steps(2);
    assert_eq!(h.state_mut().scene_mut().geometry, Geometry::Box);
    h.get_by_label("map").click();
    h.run_steps(2);
    assert!(matches!(h.state_mut().scene_mut().view, View::Map(m) if !m.tiled));
    h.get_by_label("tile 2×2").click();
    h.run_steps(2);
    assert!(matches!(h.state_mut().scene_mut().view, View::Map(m) if m.tiled));
    let combo = h.get_by_label("channel");
    combo.click();
    h.run_steps(2);
    h.get_by_role_and_label(Role::Button, "normal").click();
    h.run_steps(2);
    assert_eq!(h.state_mut().scene_mut().channel, Channel::Map(MapChannel::Normal));
    h.get_by_label("channel").click();
    h.run_steps(2);
    h.get_by_role_and_label(Role::Button, "specular").click();
    h.run_steps(2);
    assert_eq!(
        h.state_mut().scene_mut().channel,
        Channel::Map(MapChannel::Specular),
        "the specular map has its view too"
    );
    step_until(&mut h, "the map's full refinement", |app| {
        let (shown, last) = app.shown();
        shown == app.generation() && last.is_some_and(|r| r.last)
    });
    h.get_by_label("3D").click();
    h.run_steps(2);
    assert_eq!(h.state_mut().scene_mut().view, View::Shape);
}

#[test]
fn a_wide_range_slider_moves_logarithmically() {
    let mut h = harness_for(one_layer("mandelbrot"));
    h.run_steps(2);
    // Press and release at the middle of the Zoom slider's bar (0.1 to 1000).
    let centre = h.get_by_role_and_label(Role::Slider, "Zoom").rect().center();
    let button = |pressed| egui::Event::PointerButton {
        pos: centre,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: egui::Modifiers::NONE,
    };
    h.event(egui::Event::PointerMoved(centre));
    h.run_steps(1);
    h.event(button(true));
    h.run_steps(1);
    h.event(button(false));
    h.run_steps(2);
    let Some(&ParamValue::Float(zoom)) = h.state().material().layers[0].params.get("zoom") else {
        panic!("zoom is a number")
    };
    // The middle of a logarithmic 0.1..1000 is √(0.1 · 1000) = 10; a linear
    // slider would put it at 500.
    assert!((3.0..30.0).contains(&zoom), "zoom {zoom} at the slider's middle");
}

#[test]
fn a_parameter_is_keyed_at_the_current_time_and_stepped_between_keys() {
    let mut h = harness_for(one_layer("solid_fade"));
    h.run_steps(2);
    let fade_keys = |h: &Harness<'_, PatinaApp>| {
        h.state().material().layers[0].params.keys("fade").map(|k| k.keys().to_vec()).unwrap_or_default()
    };
    // Key the fade (1.0) at time 0, then move to 2 s and set it to 0.25:
    // a keyed parameter keys its new value there.
    h.get_by_label("Key Fade at this time (animate it)").click();
    h.run_steps(2);
    assert_eq!(fade_keys(&h), [(0.0, ParamValue::Float(1.0))]);
    h.state_mut().scene_mut().time = 2.0;
    h.run_steps(2);
    h.get_by_role_and_label(Role::Slider, "Fade").set_value_accesskit(0.25);
    h.run_steps(2);
    assert_eq!(fade_keys(&h), [(0.0, ParamValue::Float(1.0)), (2.0, ParamValue::Float(0.25))]);
    assert!(h.state().material().animated(), "a keyed material plays");
    // Half way, the slider shows the keys' value there.
    h.state_mut().scene_mut().time = 1.0;
    h.run_steps(2);
    let shown = h.get_by_role_and_label(Role::Slider, "Fade").accesskit_node().numeric_value();
    assert!(shown.is_some_and(|v| (v - 0.625).abs() < 1e-6), "{shown:?}");
    // The key strip steps between keys.
    h.get_by_label("previous key").click();
    h.run_steps(2);
    assert_eq!(h.state_mut().scene_mut().time, 0.0);
    h.get_by_label("next key").click();
    h.run_steps(2);
    assert_eq!(h.state_mut().scene_mut().time, 2.0);
    // The key there is removed with its button, and undo brings it back.
    h.get_by_label("Remove the key of Fade at this time").click();
    h.run_steps(2);
    assert_eq!(fade_keys(&h).len(), 1);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run_steps(2);
    assert_eq!(fade_keys(&h).len(), 2, "undo restores the key");
}

#[test]
fn a_slope_edited_by_hand_makes_the_joint_shape_custom() {
    // The sliders set parameters the way `bake --set` and presets do: a
    // named joint shape no longer describes slopes moved by hand.
    let mut h = harness_for(one_layer("checker_tiles"));
    h.run_steps(2);
    let profile = |h: &Harness<'_, PatinaApp>| h.state().material().layers[0].params.get("profile").cloned();
    assert_ne!(profile(&h), Some(ParamValue::Choice(0)), "checker tiles start from a named shape");
    h.get_by_role_and_label(Role::Slider, "Top slope").set_value_accesskit(0.5);
    h.run_steps(2);
    assert_eq!(h.state().material().layers[0].params.get("top_slope"), Some(&ParamValue::Float(0.5)));
    assert_eq!(profile(&h), Some(ParamValue::Choice(0)), "the shape is now custom");
}

#[test]
fn polishing_an_animated_parameter_keys_the_pick_at_the_current_time() {
    let mut h = harness_for(one_layer("solid_fade"));
    h.run_steps(2);
    h.get_by_label("Key Fade at this time (animate it)").click();
    h.run_steps(2);
    h.state_mut().scene_mut().time = 2.0;
    h.run_steps(2);
    h.get_by_role_and_label(Role::Button, "Polish").click();
    h.run_steps(2);
    // Fade is at its top (1), so polish offers only the lower value.
    h.get_by_role_and_label(Role::Button, "Keep lower").click();
    h.run_steps(2);
    let keys = h.state().material().layers[0].params.keys("fade").map(|k| k.keys().to_vec()).unwrap_or_default();
    assert_eq!(keys.len(), 2, "{keys:?}");
    assert_eq!(keys[0], (0.0, ParamValue::Float(1.0)), "the key at 0 stays");
    assert!(matches!(keys[1], (2.0, ParamValue::Float(v)) if v < 1.0), "the pick is keyed at 2 s: {keys:?}");
}
