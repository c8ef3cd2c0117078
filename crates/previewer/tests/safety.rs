//! The editor never loses work: the document model, the dialogs, the
//! session and the export, driven as a user would through egui_kittest
//! (widgets found by role and label), with the data folder in a temporary
//! directory.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use eframe::egui::{self, Key, Modifiers, ViewportCommand, ViewportEvent, ViewportId, accesskit::Role};
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use previewer::{Paths, PatinaApp};
use texcore::{Layer, Material, ParamValue};

/// A temporary world: shipped presets (copies of two real ones) and a data
/// folder.
struct World {
    _dir: tempfile::TempDir,
    paths: Paths,
}

impl World {
    fn new() -> Self {
        let dir = tempfile::tempdir().unwrap();
        let shipped = dir.path().join("shipped");
        std::fs::create_dir(&shipped).unwrap();
        for name in ["marble.toml", "granite.toml"] {
            std::fs::copy(previewer::shipped_presets_dir().join(name), shipped.join(name)).unwrap();
        }
        let paths = Paths { shipped, data: Some(dir.path().join("data")) };
        Self { _dir: dir, paths }
    }

    fn user_preset(&self, name: &str) -> PathBuf {
        self.paths.user_presets().unwrap().join(format!("{name}.toml"))
    }

    fn app(&self, file: Option<PathBuf>) -> Harness<'static, PatinaApp> {
        let app = PatinaApp::start(self.paths.clone(), file, None);
        Harness::builder()
            .with_size(egui::vec2(1500.0, 1400.0))
            .build_ui_state(|ui, app: &mut PatinaApp| app.ui(ui), app)
    }
}

fn step_until(h: &mut Harness<'_, PatinaApp>, what: &str, done: impl Fn(&mut Harness<'_, PatinaApp>) -> bool) {
    let start = Instant::now();
    while !done(h) {
        assert!(start.elapsed() < Duration::from_secs(60), "timed out waiting for {what}");
        h.step();
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Viewport commands sent to the window over `steps` frames.
fn commands_over(h: &mut Harness<'_, PatinaApp>, steps: usize) -> Vec<ViewportCommand> {
    let mut all = Vec::new();
    for _ in 0..steps {
        h.step();
        if let Some(v) = h.output().viewport_output.get(&ViewportId::ROOT) {
            all.extend(v.commands.iter().cloned());
        }
    }
    all
}

fn set_scale(h: &mut Harness<'_, PatinaApp>, value: f64) {
    h.get_by_role_and_label(Role::Slider, "Scale").set_value_accesskit(value);
    h.run_steps(2);
}

fn save_as_through_the_dialog(h: &mut Harness<'_, PatinaApp>, name: &str, description: &str) {
    h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::S);
    h.run_steps(2);
    let field = h.get_by_role_and_label(Role::TextInput, "Name");
    field.focus();
    field.set_text_value_accesskit(name);
    h.run_steps(1);
    h.get_by_role_and_label(Role::MultilineTextInput, "Description: what is it for?")
        .set_text_value_accesskit(description);
    h.run_steps(1);
    h.get_by_role_and_label(Role::Button, "Save").click();
    h.run_steps(2);
}

#[test]
fn save_as_is_a_dialog_that_names_describes_and_asks_before_replacing() {
    let world = World::new();
    let mut h = world.app(None);
    h.run_steps(2);
    set_scale(&mut h, 2.0);
    save_as_through_the_dialog(&mut h, "Cloudy marble", "Marble with soft veins");
    let path = world.user_preset("cloudy-marble");
    let saved = texcore::load_preset(&path).expect("saved into the user's folder").material;
    assert_eq!(saved.name, "Cloudy marble");
    assert_eq!(saved.description, "Marble with soft veins", "no stale description from the shipped preset");
    assert!(h.query_by_role_and_label(Role::TextInput, "Name").is_none(), "the dialog closed");
    assert!(!h.state().editor().is_dirty());
    // The same name again: asked first, and "Keep it" keeps the file.
    set_scale(&mut h, 3.0);
    save_as_through_the_dialog(&mut h, "Cloudy marble", "changed");
    assert!(h.query_by_label_contains("Replace it?").is_some(), "asks before replacing");
    h.get_by_role_and_label(Role::Button, "Keep it").click();
    h.run_steps(2);
    assert_eq!(texcore::load_preset(&path).unwrap().material, saved, "kept");
    // Escape closes the dialog.
    h.key_press(Key::Escape);
    h.run_steps(2);
    assert!(h.query_by_role_and_label(Role::TextInput, "Name").is_none(), "Escape closes Save as");
}

#[test]
fn shipped_presets_are_never_written_even_opened_by_a_relative_path() {
    let world = World::new();
    let granite = world.paths.shipped.join("granite.toml");
    let before = std::fs::read(&granite).unwrap();
    let relative = relative_to_cwd(&granite);
    let mut h = world.app(Some(relative));
    h.run_steps(2);
    assert!(h.state().editor().doc().shipped, "recognized as shipped");
    h.get_by_role_and_label(Role::Slider, "Scale").set_value_accesskit(0.9);
    h.run_steps(2);
    h.key_press_modifiers(Modifiers::COMMAND, Key::S);
    h.run_steps(2);
    assert!(h.query_by_role_and_label(Role::TextInput, "Name").is_some(), "Save on a shipped preset asks for a name");
    assert_eq!(std::fs::read(&granite).unwrap(), before, "the shipped file is untouched");
}

fn relative_to_cwd(path: &Path) -> PathBuf {
    let cwd = std::env::current_dir().unwrap();
    let (mut up, mut base) = (PathBuf::new(), cwd.as_path());
    loop {
        if let Ok(rest) = path.strip_prefix(base) {
            return up.join(rest);
        }
        up.push("..");
        base = base.parent().expect("a common root");
    }
}

#[test]
fn undo_across_save_as_and_loads_restores_the_file_with_the_material() {
    let world = World::new();
    let mut h = world.app(None);
    h.run_steps(2);
    save_as_through_the_dialog(&mut h, "X", "");
    let x = world.user_preset("x");
    let x_material = texcore::load_preset(&x).unwrap().material;
    h.state_mut().open(&world.paths.shipped.join("granite.toml"));
    h.run_steps(2);
    h.state_mut().open(&x);
    h.run_steps(2);
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run_steps(2);
    assert!(h.state().editor().doc().shipped, "undo went back to granite, with its file");
    h.key_press_modifiers(Modifiers::COMMAND, Key::S);
    h.run_steps(2);
    assert_eq!(texcore::load_preset(&x).unwrap().material, x_material, "X.toml keeps X's material");
}

#[test]
fn the_title_shows_the_name_and_an_unsaved_marker() {
    let world = World::new();
    let mut h = world.app(None);
    h.run_steps(2);
    assert_eq!(h.state().editor().title(), "White marble (marble.toml, shipped) — Patina");
    h.get_by_role_and_label(Role::Slider, "Scale").set_value_accesskit(2.0);
    let titles: Vec<String> = commands_over(&mut h, 3)
        .into_iter()
        .filter_map(|c| match c {
            ViewportCommand::Title(t) => Some(t),
            _ => None,
        })
        .collect();
    assert_eq!(titles, ["● White marble (marble.toml, shipped) — Patina"], "the window's title follows");
}

#[test]
fn closing_or_opening_with_unsaved_changes_asks_first() {
    let world = World::new();
    let mut h = world.app(None);
    h.run_steps(2);
    set_scale(&mut h, 2.0);
    // The window's close button.
    h.input_mut().viewports.entry(ViewportId::ROOT).or_default().events.push(ViewportEvent::Close);
    let cmds = commands_over(&mut h, 3);
    assert!(cmds.contains(&ViewportCommand::CancelClose), "the close waits for an answer");
    assert!(h.query_by_label_contains("Unsaved changes").is_some(), "the question is asked");
    h.get_by_role_and_label(Role::Button, "Cancel").click();
    h.run_steps(2);
    assert!(!h.state().closing() && h.query_by_label_contains("Unsaved changes").is_none());
    // Opening another preset asks too; Cancel keeps the edit.
    h.state_mut().open(&world.paths.shipped.join("granite.toml"));
    h.run_steps(2);
    h.get_by_role_and_label(Role::Button, "Cancel").click();
    h.run_steps(2);
    assert_eq!(h.state().material().layers[0].params.get("scale"), Some(&ParamValue::Float(2.0)));
    // Quit with Ctrl+Q, discard: the app closes.
    h.key_press_modifiers(Modifiers::COMMAND, Key::Q);
    h.run_steps(2);
    h.get_by_role_and_label(Role::Button, "Discard changes").click();
    h.run_steps(2);
    assert!(h.state().closing());
}

#[test]
fn a_clean_document_quits_at_once_and_menus_show_shortcuts() {
    let world = World::new();
    let mut h = world.app(None);
    h.run_steps(2);
    h.get_by_role_and_label(Role::Button, "File").click();
    h.run_steps(2);
    let save = h.get_by_label_contains("Save as...");
    let label = save.accesskit_node().label().unwrap_or_default();
    assert!(label.contains("Shift") && label.contains('S'), "the shortcut shows: {label:?}");
    h.get_by_label_contains("Quit").click();
    let cmds = commands_over(&mut h, 2);
    assert!(h.state().closing());
    let _ = cmds;
}

#[test]
fn a_broken_session_is_reported_kept_and_never_crashes_the_start() {
    let world = World::new();
    let data = world.paths.data.clone().unwrap();
    std::fs::create_dir_all(&data).unwrap();
    let broken = "preset_text = \"format = 1\\nname = 'x'\\n[[layers]]\\ntexture = 'nope'\\n\"\n\
                  zoom = 0.0\nselected = 40\ntime = 1e39\n";
    std::fs::write(data.join("session.toml"), broken).unwrap();
    let mut h = world.app(None);
    h.run_steps(2);
    let messages = h.state().messages().join("\n");
    assert!(messages.contains("could not be restored") && messages.contains("kept as"), "{messages}");
    assert_eq!(h.state().session().zoom, 1.0);
    assert_eq!(h.state().session().time, 0.0);
    let backups = std::fs::read_dir(&data)
        .unwrap()
        .filter(|e| e.as_ref().unwrap().file_name().to_string_lossy().starts_with("session-unrestored-"))
        .count();
    assert_eq!(backups, 1);
    // A good session with its unsaved edit and an index past the stack.
    set_scale(&mut h, 2.5);
    let mut session = h.state().session();
    session.selected = 99;
    session.save(&data).unwrap();
    let h = world.app(None);
    assert_eq!(h.state().material().layers[0].params.get("scale"), Some(&ParamValue::Float(2.5)));
    assert!(h.state().editor().is_dirty(), "the unsaved edit is still marked unsaved");
    assert!(h.state().editor().doc().selected_layer().is_some(), "the selection exists");
}

/// Saves the session of an editor whose preview scene `change` set up.
fn save_session_with(world: &World, change: impl FnOnce(&mut texcore::render::Scene)) {
    let mut h = world.app(None);
    h.run_steps(2);
    change(h.state_mut().scene_mut());
    h.state().session().save(world.paths.data.as_deref().unwrap()).unwrap();
}

#[test]
fn the_preview_s_view_and_channel_come_back_with_the_session() {
    use texcore::MapChannel;
    use texcore::render::{Channel, MapView, View};
    let world = World::new();
    save_session_with(&world, |scene| {
        scene.view = View::Map(MapView { tiled: true, ..MapView::default() });
        scene.channel = Channel::Map(MapChannel::Normal);
    });
    let mut again = world.app(None);
    let scene = again.state_mut().scene_mut();
    assert!(matches!(scene.view, View::Map(m) if m.tiled), "{:?}", scene.view);
    assert_eq!(scene.channel, Channel::Map(MapChannel::Normal));
}

#[test]
fn a_preset_opened_by_name_shows_on_its_own_shape_not_the_session_s() {
    use texcore::render::Geometry;
    let world = World::new();
    save_session_with(&world, |scene| scene.geometry = Geometry::Torus);
    // Granite asks for no shape: the session's stays.
    let granite = world.paths.shipped.join("granite.toml");
    assert_eq!(world.app(Some(granite)).state_mut().scene_mut().geometry, Geometry::Torus);
    // A preset that names its shape opens on it.
    let boxed = world.user_preset("boxed");
    std::fs::create_dir_all(boxed.parent().unwrap()).unwrap();
    let text = std::fs::read_to_string(world.paths.shipped.join("marble.toml")).unwrap();
    std::fs::write(&boxed, text.replacen("[[layers]]", "preview = \"box\"\n\n[[layers]]", 1)).unwrap();
    assert_eq!(world.app(Some(boxed)).state_mut().scene_mut().geometry, Geometry::Box);
}

#[test]
fn edits_that_change_nothing_in_the_image_do_not_restart_it_and_are_greyed() {
    let mut m = Material { name: "n".into(), layers: vec![Layer::new("noise_color").unwrap()], ..Material::default() };
    m.layers[0].params.set("mapping", ParamValue::Choice(1)); // spline: the levels' color does nothing
    let app = PatinaApp::new(m, None, None);
    let mut h = Harness::builder()
        .with_size(egui::vec2(1500.0, 2400.0))
        .build_ui_state(|ui, app: &mut PatinaApp| app.ui(ui), app);
    h.run_steps(3);
    let before = h.state().generation();
    let levels = h
        .get_all_by(|n| n.role() == Role::SpinButton && n.label().is_some_and(|l| l.starts_with("Levels")))
        .next()
        .unwrap();
    assert!(levels.accesskit_node().is_disabled(), "levels are greyed with the spline mapping");
    h.state_mut().editor_mut().edit("color", false, |d| {
        d.material.layers[0].params.set("color", ParamValue::Color(texcore::glam::Vec3::X));
    });
    h.run_steps(3);
    assert!(h.state().editor().can_undo(), "the edit happened");
    assert_eq!(h.state().generation(), before, "no new render without a change");
}

#[test]
fn undo_of_add_layer_and_reorder_keeps_a_real_selection() {
    let world = World::new();
    let mut h = world.app(None);
    h.run_steps(2);
    h.get_by_label("Add layer").click();
    h.run_steps(2);
    h.get_by_role_and_label(Role::Button, "Weathering").click();
    h.run_steps(2);
    assert_eq!(h.state().material().layers.len(), 2);
    // Move the new top layer down: the same layer stays selected.
    h.get_by_label("Move Weathering down").click();
    h.run_steps(2);
    assert_eq!(h.state().editor().doc().selected, 0);
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run_steps(2);
    let doc = h.state().editor().doc();
    assert_eq!(doc.material.layers[doc.selected].texture, "weathering", "undoing the move keeps Weathering selected");
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run_steps(2);
    assert_eq!(h.state().material().layers.len(), 1);
    assert!(h.query_by_label_contains("Add a layer to begin").is_none(), "a layer is selected");
}

#[test]
fn typing_a_value_is_one_undo_step() {
    let world = World::new();
    let mut h = world.app(None);
    h.run_steps(2);
    let original = h.state().material().layers[0].params.get("scale").cloned();
    // The slider's number box, clicked and typed into as a user does.
    type_scale(&mut h, "2.5");
    assert_eq!(h.state().material().layers[0].params.get("scale"), Some(&ParamValue::Float(2.5)));
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run_steps(2);
    assert_eq!(h.state().material().layers[0].params.get("scale").cloned(), original, "one undo takes it all back");
}

/// The Scale slider's number box: clicked, everything selected, `text`
/// typed a character per frame, and Enter.
fn type_scale(h: &mut Harness<'_, PatinaApp>, text: &str) {
    let slider = h.get_by_role_and_label(Role::Slider, "Scale").rect();
    let field = h
        .get_all_by_role(Role::SpinButton)
        .filter(|n| (slider.top()..=slider.bottom()).contains(&n.rect().center().y) && n.rect().left() >= slider.left())
        .min_by(|a, b| a.rect().left().total_cmp(&b.rect().left()))
        .expect("the number box beside the slider");
    field.click();
    h.run_steps(2);
    h.key_press_modifiers(Modifiers::COMMAND, Key::A);
    h.run_steps(1);
    for c in text.chars() {
        h.event(egui::Event::Text(c.to_string()));
        h.run_steps(1);
    }
    h.key_press(Key::Enter);
    h.run_steps(2);
}

/// Drags the Scale slider's bar from fraction `from` of its width to `to`,
/// with the pointer moving over a few frames, then lets go.
fn drag_scale(h: &mut Harness<'_, PatinaApp>, from: f32, to: f32) {
    let bar = h.get_by_role_and_label(Role::Slider, "Scale").rect();
    let at = |t: f32| egui::pos2(bar.left() + t * bar.width(), bar.center().y);
    let button = |pos, pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: Modifiers::NONE,
    };
    h.event(egui::Event::PointerMoved(at(from)));
    h.run_steps(1);
    h.event(button(at(from), true));
    h.run_steps(1);
    for k in 1..=4 {
        h.event(egui::Event::PointerMoved(at(from + (to - from) * k as f32 / 4.0)));
        h.run_steps(1);
    }
    h.event(button(at(to), false));
    h.run_steps(2);
}

#[test]
fn each_drag_and_each_typed_value_is_an_undo_step_of_its_own() {
    let world = World::new();
    let mut h = world.app(None);
    h.run_steps(2);
    let scale = |h: &Harness<'_, PatinaApp>| h.state().material().layers[0].params.get("scale").cloned();
    let undo = |h: &mut Harness<'_, PatinaApp>| {
        h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
        h.run_steps(2);
    };
    let original = scale(&h);
    drag_scale(&mut h, 0.2, 0.4);
    let first = scale(&h);
    assert_ne!(first, original, "the drag moved the slider");
    drag_scale(&mut h, 0.6, 0.8);
    let second = scale(&h);
    assert_ne!(second, first);
    undo(&mut h);
    assert_eq!(scale(&h), first, "the second drag of the same slider is a step of its own");
    undo(&mut h);
    assert_eq!(scale(&h), original, "the first drag is one step");

    type_scale(&mut h, "2.5");
    type_scale(&mut h, "3");
    assert_eq!(scale(&h), Some(ParamValue::Float(3.0)));
    undo(&mut h);
    assert_eq!(scale(&h), Some(ParamValue::Float(2.5)), "the second typed value is a step of its own");
}

/// Opens the combo box labelled `label` and clicks its option `option`
/// (the one just under the box: other widgets may carry the same name).
fn choose(h: &mut Harness<'_, PatinaApp>, label: &str, option: &str) {
    let combo = h.get_by_label(label);
    let below = combo.rect().center_bottom();
    combo.click();
    h.run_steps(2);
    let item = h
        .get_all_by_role_and_label(Role::Button, option)
        .filter(|n| n.rect().top() >= below.y - 1.0)
        .min_by(|a, b| (a.rect().top() - below.y).total_cmp(&(b.rect().top() - below.y)))
        .unwrap_or_else(|| panic!("no option {option} under {label}"));
    item.click();
    h.run_steps(2);
}

/// In the open Export window: the size, samples and output typed in, then
/// Export clicked.
fn start_export(h: &mut Harness<'_, PatinaApp>, out: &Path, size: (usize, usize), samples: usize) {
    let window = h.state_mut().export_window();
    window.settings.size = size;
    window.settings.samples = samples;
    h.get_by_role_and_label(Role::TextInput, "Output file").set_text_value_accesskit(out.to_str().unwrap());
    h.run_steps(2);
    h.get_by_role_and_label(Role::Button, "Export").click();
}

#[test]
fn export_is_a_window_with_every_setting_progress_and_a_result() {
    let world = World::new();
    let out_dir = tempfile::tempdir().unwrap();
    let out = out_dir.path().join("marble_n.png");
    let mut h = world.app(None);
    h.run_steps(2);
    h.key_press_modifiers(Modifiers::COMMAND, Key::E);
    h.run_steps(2);
    // Choices inside the window work (they did not inside a menu).
    choose(&mut h, "Mapping", "plane");
    choose(&mut h, "Channel", "normal");
    let s = &h.state_mut().export_window().settings;
    assert_eq!((s.mapping.name(), s.channel.name()), ("plane", "normal"));
    start_export(&mut h, &out, (64, 32), 1);
    step_until(&mut h, "the export", |h| h.state_mut().export_window().outcome().is_some());
    assert!(out.is_file(), "written");
    assert!(h.state().messages().iter().any(|m| m.contains("exported")), "{:?}", h.state().messages());
    assert!(!h.state().messages().iter().any(|m| m.contains("flat")), "marble's normal map is not flat");
    assert!(h.query_by_role_and_label(Role::Button, "Open folder").is_some());
    // Again: the existing file is not replaced without asking.
    let before = std::fs::read(&out).unwrap();
    h.state_mut().export_window().settings.channel = bake::Channel::Color;
    h.get_by_role_and_label(Role::Button, "Export").click();
    h.run_steps(2);
    assert!(h.query_by_label_contains("already exists").is_some());
    h.get_by_role_and_label(Role::Button, "Keep it").click();
    h.run_steps(2);
    assert_eq!(std::fs::read(&out).unwrap(), before);
}

#[test]
fn an_export_that_misses_the_look_says_where_it_is() {
    // The gas giant is all emission: its color map is one flat color.
    let world = World::new();
    let out_dir = tempfile::tempdir().unwrap();
    let out = out_dir.path().join("gas_color.png");
    let mut h = world.app(Some(previewer::shipped_presets_dir().join("gas-giant.toml")));
    h.run_steps(2);
    h.key_press_modifiers(Modifiers::COMMAND, Key::E);
    h.run_steps(2);
    h.state_mut().export_window().settings.channel = bake::Channel::Color;
    start_export(&mut h, &out, (32, 16), 1);
    step_until(&mut h, "the export", |h| h.state_mut().export_window().outcome().is_some());
    assert!(out.is_file(), "written all the same");
    let said = h.state().messages().iter().find(|m| m.contains("exported")).cloned().unwrap_or_default();
    assert!(said.contains("flat") && said.contains("emission"), "{said}");
    h.run_steps(2);
    assert!(h.query_all_by_label_contains("its look is in emission").next().is_some(), "shown beside the result");
}

#[test]
fn a_cancelled_export_writes_nothing() {
    let world = World::new();
    let out_dir = tempfile::tempdir().unwrap();
    let out = out_dir.path().join("huge.exr");
    let mut h = world.app(None);
    h.run_steps(2);
    h.key_press_modifiers(Modifiers::COMMAND, Key::E);
    h.run_steps(2);
    start_export(&mut h, &out, (8192, 4096), 4);
    h.run_steps(3);
    h.get_by_role_and_label(Role::Button, "Cancel").click();
    step_until(&mut h, "the cancelled export", |h| h.state_mut().export_window().outcome().is_some());
    assert_eq!(h.state_mut().export_window().outcome(), Some(&previewer::export::Outcome::Cancelled));
    assert_eq!(std::fs::read_dir(out_dir.path()).unwrap().count(), 0, "no file, no temporary file");
}

#[test]
fn the_suggested_export_file_follows_the_channel_and_the_preset_until_one_is_typed() {
    let world = World::new();
    let mut h = world.app(Some(world.paths.shipped.join("marble.toml")));
    h.run_steps(2);
    h.key_press_modifiers(Modifiers::COMMAND, Key::E);
    h.run_steps(2);
    let output = |h: &mut Harness<'_, PatinaApp>| h.state_mut().export_window().settings.output.path();
    let file = |h: &mut Harness<'_, PatinaApp>| output(h).file_name().unwrap().to_string_lossy().into_owned();
    assert_eq!(file(&mut h), "white-marble.png");
    let folder = output(&mut h).parent().unwrap().to_path_buf();
    // Another channel: its own file beside the color map, named as the
    // bake names a material set's maps.
    choose(&mut h, "Channel", "emission");
    h.run_steps(2);
    assert_eq!(file(&mut h), "white-marble_emission.png");
    assert_eq!(output(&mut h).parent().unwrap(), folder);
    // Another preset, loaded with the window open.
    h.state_mut().open(&world.paths.shipped.join("granite.toml"));
    h.run_steps(2);
    assert_eq!(file(&mut h), "granite_emission.png");
    // A file the user typed stays, whatever they choose next.
    let typed = folder.join("mine.png");
    h.get_by_role_and_label(Role::TextInput, "Output file").set_text_value_accesskit(typed.to_str().unwrap());
    h.run_steps(2);
    choose(&mut h, "Channel", "normal");
    h.run_steps(2);
    assert_eq!(output(&mut h), typed);
}
