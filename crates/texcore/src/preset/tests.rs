use proptest::prelude::*;

use super::*;
use crate::hash::SplitMix64;

fn random_material(rng: &mut SplitMix64) -> Material {
    let layers = registry()
        .iter()
        .map(|t| {
            let params = ParamSet::random(t.params(), rng, 0.5);
            Layer {
                texture: t.id().to_string(),
                params,
                opacity: rng.next_f32(),
                enabled: !rng.next_u64().is_multiple_of(3),
                roughness: rng.next_u64().is_multiple_of(2).then(|| rng.next_f32()),
                specular: rng.next_u64().is_multiple_of(2).then(|| rng.next_f32()),
            }
        })
        .collect();
    Material {
        name: "Round trip \"quoted\" ünïcode".into(),
        description: "line one\nline two".into(),
        tags: vec!["a".into(), "b c".into()],
        layers,
        preview: rng.next_u64().is_multiple_of(2).then_some(crate::shape::Geometry::Plane),
    }
}

#[test]
fn every_parameter_of_every_texture_round_trips() {
    let mut rng = SplitMix64::new(1);
    for _ in 0..20 {
        let m = random_material(&mut rng);
        let text = preset_to_toml(&m);
        let back = parse_preset(&text, "round-trip.toml").unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(back.material, m, "{text}");
    }
}

fn error_of(text: &str) -> PresetError {
    parse_preset(text, "bad.toml").expect_err("must be rejected")
}

const GOOD: &str = "format = 1\nname = \"x\"\n\n[[layers]]\ntexture = \"marble\"\n[layers.params]\nscale = 0.5\n";

#[test]
fn malformed_presets_name_file_line_and_column() {
    assert!(parse_preset(GOOD, "good.toml").is_ok());
    let cases: [(&str, usize, usize, &str); 10] = [
        ("format = 1\nname = \"x\n", 2, 10, "string"),
        ("format = 1\nname = \"x\"\n[[layers]]\ntexture = \"marbel\"\n", 4, 11, "valid: noise_color, marble"),
        (
            "format = 1\nname = \"x\"\n[[layers]]\ntexture = \"marble\"\n[layers.params]\nsclae = 0.5\n",
            6,
            1,
            "valid: basis",
        ),
        (
            "format = 1\nname = \"x\"\n[[layers]]\ntexture = \"marble\"\n[layers.params]\nscale = \"big\"\n",
            6,
            9,
            "must be a number",
        ),
        ("format = 1\nname = \"x\"\n[[layers]]\ntexture = \"marble\"\n[layers.params]\nscale = nan\n", 6, 9, "finite"),
        (
            "format = 1\nname = \"x\"\n[[layers]]\ntexture = \"marble\"\n[layers.params]\nbasis = \"perlin\"\n",
            6,
            9,
            "valid: gradient, value",
        ),
        ("format = 2\nname = \"x\"\n", 1, 10, "format 1"),
        ("format = 1\nname = \"x\"\n[[layers]]\ntexture = \"marble\"\nopacity = 3.0\n", 5, 11, "0 to 1"),
        ("format = 1\nname = \"x\"\n[[layers]]\ntexture = \"marble\"\nroughness = -1.0\n", 5, 13, "0 (glossy)"),
        ("format = 1\nname = \"x\"\n[[layers]]\ntexture = \"marble\"\nspecular = 1.5\n", 5, 12, "0 (no highlight)"),
    ];
    for (text, line, column, needle) in cases {
        let e = error_of(text);
        assert_eq!((e.line, e.column), (Some(line), Some(column)), "{e}");
        assert!(e.to_string().starts_with(&format!("bad.toml:{line}:{column}: ")), "{e}");
        assert!(e.message.contains(needle), "{e} should mention {needle:?}");
    }
}

#[test]
fn out_of_range_values_are_allowed_and_noted() {
    let text = GOOD.replace("scale = 0.5", "scale = 9.0");
    let parsed = parse_preset(&text, "note.toml").unwrap();
    assert_eq!(parsed.notes.len(), 1);
    assert!(parsed.notes[0].starts_with("note.toml:7:9: scale = 9"), "{}", parsed.notes[0]);
}

#[test]
fn colors_read_as_hex_srgb_or_linear_arrays() {
    let hex = GOOD.replace("scale = 0.5", "colors = { knots = [[0.0, 0.0, 0.0, 0.0]] }\n");
    assert!(parse_preset(&hex, "x").is_ok());
    let t = find_texture("checker_tiles").unwrap();
    let spec = t.params().iter().find(|s| s.id == "color_a").unwrap();
    let white = value_from_toml(spec, &toml::Value::String("#ffffff".into())).unwrap();
    assert_eq!(white, ParamValue::Color(Vec3::ONE));
    assert!(value_from_toml(spec, &toml::Value::String("#fffff".into())).is_err());
}

#[test]
fn saving_is_atomic_and_a_failed_save_keeps_the_old_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("stone.toml");
    let mut m = parse_preset(GOOD, "good.toml").unwrap().material;
    save_preset(&m, &path).unwrap();
    assert_eq!(load_preset(&path).unwrap().material, m);
    m.name = "second".into();
    save_preset(&m, &path).unwrap();
    assert_eq!(load_preset(&path).unwrap().material.name, "second");
    // A target that cannot be replaced (a directory) fails and leaves the
    // folder with no stray temporary files.
    let blocked = dir.path().join("blocked");
    std::fs::create_dir(&blocked).unwrap();
    assert!(save_preset(&m, &blocked).is_err());
    let missing = dir.path().join("no/such/dir/x.toml");
    let e = save_preset(&m, &missing).unwrap_err();
    assert!(e.to_string().contains("x.toml"), "{e}");
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(names.len(), 2, "{names:?}");
    assert_eq!(load_preset(&path).unwrap().material.name, "second");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn random_text_never_panics(text in "\\PC{0,200}") {
        let _ = parse_preset(&text, "random.toml");
    }

    #[test]
    fn mutated_presets_never_panic(cut in 0usize..400, insert in "[\\[\\]=\",.a-z0-9 \\n#{}-]{0,12}") {
        let mut rng = SplitMix64::new(cut as u64);
        let base = preset_to_toml(&random_material(&mut rng));
        let at = base.char_indices().map(|(i, _)| i).nth(cut % base.chars().count().max(1)).unwrap_or(0);
        let mut text = base.clone();
        text.insert_str(at, &insert);
        let _ = parse_preset(&text, "mutated.toml");
        let end = (at + insert.len() * 2).min(base.len());
        if base.is_char_boundary(end) {
            let cut_text = format!("{}{}", &base[..at], &base[end..]);
            let _ = parse_preset(&cut_text, "cut.toml");
        }
    }
}

#[test]
fn a_named_joint_shape_fills_the_slopes_the_preset_leaves_out() {
    let layer = |extra: &str| {
        let text = format!(
            "format = 1\nname = \"t\"\n[[layers]]\ntexture = \"checker_tiles\"\n[layers.params]\nprofile = \"cove\"\nridge_width = 0.1\n{extra}"
        );
        let material = parse_preset(&text, "t.toml").unwrap_or_else(|e| panic!("{e}")).material;
        let specs = crate::texture::find_texture("checker_tiles").unwrap().params();
        let params = material.layers[0].params.clone();
        (params.float(specs, "bottom_slope"), params.float(specs, "top_slope"), params.float(specs, "plateau_width"))
    };
    // Cove is Fig. 6.4's third row: slopes 0 and 1, a floor 0.3 of the joint.
    let (bottom, top, floor) = layer("");
    assert_eq!((bottom, top), (0.0, 1.0));
    assert!((floor - 0.03).abs() < 1e-6, "{floor}");
    // What the preset says itself wins.
    let (bottom, top, floor) = layer("top_slope = 2.5\nplateau_width = 0.0\n");
    assert_eq!((bottom, top, floor), (0.0, 2.5, 0.0));
}

#[test]
fn keyed_parameters_round_trip_and_evaluate_through_their_keys() {
    use crate::keys::{Interpolation, Keys};
    let mut layer = Layer::new("checker_tiles").unwrap();
    let floats = vec![(0.0, ParamValue::Float(1.0)), (2.0, ParamValue::Float(-1.0))];
    layer.params.set_keys("top_slope", Some(Keys::new(Interpolation::Smooth, floats).unwrap()));
    let colors = vec![(0.5, ParamValue::Color(Vec3::new(0.1, 0.2, 0.3))), (1.5, ParamValue::Color(Vec3::ONE))];
    layer.params.set_keys("joint_color", Some(Keys::new(Interpolation::Linear, colors).unwrap()));
    let mut fade = Layer::new("solid_fade").unwrap();
    fade.params.key("fade", 0.0, ParamValue::Float(0.0));
    fade.params.key("fade", 3.0, ParamValue::Float(1.0));
    let m = Material { name: "keys".into(), layers: vec![layer, fade], ..Material::default() };
    let text = preset_to_toml(&m);
    let back = parse_preset(&text, "keys.toml").unwrap_or_else(|e| panic!("{e}\n{text}")).material;
    assert_eq!(back.layers[0].params.keys("top_slope"), m.layers[0].params.keys("top_slope"), "{text}");
    assert_eq!(back.layers[0].params.keys("joint_color"), m.layers[0].params.keys("joint_color"));
    assert_eq!(back.layers[1].params.keys("fade"), m.layers[1].params.keys("fade"));
    assert!(back.animated() && back.is_keyed());
    // The material at a time is its keys' values there.
    let specs = crate::texture::find_texture("checker_tiles").unwrap().params();
    let at = |t: f32| back.at(t).layers[0].params.float(specs, "top_slope");
    assert_eq!((at(0.0), at(1.0), at(9.0)), (1.0, 0.0, -1.0));
    assert!(!back.at(1.0).is_keyed());
}

#[test]
fn broken_keys_are_located_errors() {
    let keyed = |value: &str| GOOD.replace("scale = 0.5", &format!("scale = {value}"));
    let cases = [
        ("{ keys = [] }", "at least one key"),
        ("{ keys = [{ time = 0.0, value = \"x\" }] }", "key 1"),
        ("{ keys = [{ time = 0.0 }] }", "key 1 is not"),
        ("{ keys = [{ time = 1.0, value = 0.1 }, { time = 1.0, value = 0.2 }] }", "two keys"),
        ("{ interpolation = \"cubic\", keys = [{ time = 0.0, value = 0.1 }] }", "linear"),
        ("{ frames = 3 }", "no field"),
    ];
    for (value, needle) in cases {
        let e = error_of(&keyed(value));
        assert_eq!((e.line, e.column), (Some(7), Some(9)), "{e}");
        assert!(e.message.contains(needle), "{e} should mention {needle:?}");
    }
    // Each key's value is checked like a plain value: out of range is noted.
    let parsed =
        parse_preset(&keyed("{ keys = [{ time = 0.0, value = 0.5 }, { time = 1.0, value = 9.0 }] }"), "k.toml");
    assert_eq!(parsed.unwrap().notes.len(), 1);
}

#[test]
fn pictures_are_relative_to_the_preset_and_bad_ones_are_located_errors() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("images")).unwrap();
    image::RgbaImage::from_pixel(2, 2, image::Rgba([10, 20, 30, 255])).save(dir.path().join("images/p.png")).unwrap();
    let text = |file: &str| {
        format!("format = 1\nname = \"x\"\n[[layers]]\ntexture = \"image_map\"\n[layers.params]\nfile = \"{file}\"\n")
    };
    let preset = dir.path().join("pic.toml");
    std::fs::write(&preset, text("images/p.png")).unwrap();
    let m = load_preset(&preset).unwrap().material;
    let specs = crate::texture::find_texture("image_map").unwrap().params();
    let file = m.layers[0].params.file(specs, "file");
    assert!(Path::new(&file).is_absolute() && file.ends_with("p.png"), "{file}");
    // Saved beside it, the path is relative again.
    let copy = dir.path().join("copy.toml");
    save_preset(&m, &copy).unwrap();
    assert!(std::fs::read_to_string(&copy).unwrap().contains("file = \"images/p.png\""));
    assert_eq!(load_preset(&copy).unwrap().material.layers, m.layers);
    // A missing or broken picture is an error at the value.
    std::fs::write(dir.path().join("images/broken.png"), b"not a png").unwrap();
    for file in ["images/missing.png", "images/broken.png"] {
        std::fs::write(&preset, text(file)).unwrap();
        let e = load_preset(&preset).unwrap_err();
        assert_eq!((e.line, e.column), (Some(6), Some(8)), "{e}");
        assert!(e.message.contains("cannot read the picture"), "{e}");
    }
}

#[test]
fn value_errors_are_typed_and_say_what_the_parameter_takes() {
    // Each way a value can be wrong is its own variant, which a caller can
    // match; its message is the one a preset or `--set` user reads.
    let spec_of =
        |texture: &str, id: &str| find_texture(texture).unwrap().params().iter().find(|s| s.id == id).unwrap().clone();
    let value = |text: &str| text.parse::<toml::Table>().unwrap()["v"].clone();
    let scale = spec_of("marble", "scale");
    let basis = spec_of("marble", "basis");
    let color = spec_of("checker_tiles", "color_a");
    let colors = spec_of("marble", "colors");
    // The parameter, the value, whether the error is the right variant, its message's start.
    type Case<'a> = (&'a ParamSpec, &'a str, fn(&ValueError) -> bool, &'a str);
    let cases: [Case; 6] = [
        (&scale, "v = \"big\"", |e| matches!(e, ValueError::WrongForm { .. }), "scale must be a number"),
        (
            &scale,
            "v = nan",
            |e| matches!(e, ValueError::Param(ParamError::NotFinite { .. })),
            "scale must be a finite number",
        ),
        (
            &basis,
            "v = \"perlin\"",
            |e| matches!(e, ValueError::Param(ParamError::UnknownChoice { .. })),
            "basis has no option \"perlin\"; valid: gradient",
        ),
        (&color, "v = \"#fffff\"", |e| matches!(e, ValueError::NotAColor { .. }), "color_a: \"#fffff\" is not a color"),
        (
            &colors,
            "v = { knot = [] }",
            |e| matches!(e, ValueError::UnknownField { .. }),
            "colors has no field \"knot\"; valid: interpolation",
        ),
        (
            &colors,
            "v = { knots = [1] }",
            |e| matches!(e, ValueError::WrongForm { .. }),
            "colors.knots entry must be an array of 4 numbers",
        ),
    ];
    for (spec, text, is_variant, message) in cases {
        let e = value_from_toml(spec, &value(text)).expect_err(text);
        assert!(is_variant(&e), "{text}: {e:?}");
        assert!(e.to_string().starts_with(message), "{text}: {e}");
    }
    let keyed = |text: &str| {
        let table = text.parse::<toml::Table>().unwrap();
        keys_from_toml(&scale, table["v"].as_table().unwrap()).expect_err(text)
    };
    assert!(matches!(keyed("v = { keys = [{ time = 0.0 }] }"), ValueError::KeyForm { key: 1, .. }));
    assert!(matches!(keyed("v = { keys = [{ time = nan, value = 1.0 }] }"), ValueError::KeyTime { key: 1, .. }));
    let e = keyed("v = { keys = [{ time = 0.0, value = 1.0 }, { time = 1.0, value = \"x\" }] }");
    assert!(matches!(&e, ValueError::KeyValue { key: 2, source } if matches!(**source, ValueError::WrongForm { .. })));
    assert_eq!(e.to_string(), "key 2: scale must be a number");
    let e = keyed("v = { keys = [{ time = 1.0, value = 1.0 }, { time = 1.0, value = 2.0 }] }");
    assert!(matches!(e, ValueError::Keys { source: crate::keys::KeysError::SameTime { .. }, .. }));
    assert_eq!(e.to_string(), "scale: two keys at 1 s");
}
