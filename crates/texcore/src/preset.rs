//! Presets: one surface per TOML file.
//!
//! ```toml
//! format = 1
//! name = "Sky, 20% clouds"
//! description = "Fair-weather cumulus over blue"
//! tags = ["sky"]
//! preview = "sphere"     # optional: sphere, plane, cylinder, torus, box or tile
//!
//! [[layers]]
//! texture = "noise_color"
//! opacity = 1.0          # optional, default 1
//! roughness = 0.8        # optional: the layer's specular roughness, 0 glossy to 1 matte
//! specular = 0.5         # optional: the layer's specular reflectance, 0 none, 0.5 paint or stone, 1 twice that
//! enabled = true         # optional, default true
//! [layers.params]
//! scale = 2.0
//! basis = "gradient"     # choices by name
//! color = [1.0, 1.0, 1.0]  # linear RGB, or "#rrggbb" in sRGB
//! levels = [0.8, 0.9, 1.0, 1.0]
//! colors = { interpolation = "monotone-cubic", space = "oklab", knots = [[0.0, 0.1, 0.2, 0.3], [1.0, 1.0, 1.0, 1.0]] }
//! ```
//!
//! Every mistake (broken TOML, an unknown texture or parameter, a value of
//! the wrong kind, NaN) is an error naming the file, line and column, and
//! what is valid there. Saving writes a temporary file and renames it, so a
//! failed save never loses the previous file.

use std::collections::BTreeMap;
use std::fmt;
use std::ops::Range;
use std::path::Path;

use glam::Vec3;
use serde::{Deserialize, Serialize};
use toml::Spanned;

use crate::color::srgb_to_linear;
use crate::keys::Keys;
use crate::mapping::{ColorSpace, ColorSpline, Interpolation, Knot, Spline};
use crate::material::{Edit, Layer, Material};
use crate::param::{ParamError, ParamKind, ParamSet, ParamSpec, ParamValue};
use crate::shape::Geometry;
use crate::texture::{find_texture, registry};

/// The preset format this version reads and writes.
pub const FORMAT_VERSION: i64 = 1;

/// A preset that could not be read, with where and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PresetError {
    /// The file (or other origin) of the text.
    pub origin: String,
    /// 1-based line, when the problem has a place.
    pub line: Option<usize>,
    /// 1-based column (in characters).
    pub column: Option<usize>,
    /// What is wrong and what is valid.
    pub message: String,
}

impl fmt::Display for PresetError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.line, self.column) {
            (Some(l), Some(c)) => write!(f, "{}:{l}:{c}: {}", self.origin, self.message),
            _ => write!(f, "{}: {}", self.origin, self.message),
        }
    }
}

impl std::error::Error for PresetError {}

/// A parsed preset and the notes worth showing (values outside their
/// suggested ranges, which are allowed).
#[derive(Clone, Debug, PartialEq)]
pub struct Parsed {
    /// The material.
    pub material: Material,
    /// "file:line:col: note" lines.
    pub notes: Vec<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PresetFile {
    format: Spanned<i64>,
    name: String,
    #[serde(default)]
    description: String,
    #[serde(default)]
    tags: Vec<String>,
    #[serde(default)]
    preview: Option<Spanned<String>>,
    #[serde(default)]
    layers: Vec<LayerFile>,
}

fn one() -> Spanned<f64> {
    Spanned::new(0..0, 1.0)
}

fn yes() -> bool {
    true
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LayerFile {
    texture: Spanned<String>,
    #[serde(default = "one")]
    opacity: Spanned<f64>,
    #[serde(default = "yes")]
    enabled: bool,
    #[serde(default)]
    roughness: Option<Spanned<f64>>,
    #[serde(default)]
    specular: Option<Spanned<f64>>,
    #[serde(default)]
    params: BTreeMap<Spanned<String>, Spanned<toml::Value>>,
}

/// Where in `text` a byte offset is: 1-based line and column.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

struct Context<'a> {
    text: &'a str,
    origin: &'a str,
}

impl Context<'_> {
    fn error(&self, span: Option<Range<usize>>, message: impl Into<String>) -> PresetError {
        let (line, column) = match span {
            Some(s) => {
                let (l, c) = line_col(self.text, s.start);
                (Some(l), Some(c))
            }
            None => (None, None),
        };
        PresetError { origin: self.origin.to_string(), line, column, message: message.into() }
    }

    fn note(&self, span: Range<usize>, message: &str) -> String {
        let (l, c) = line_col(self.text, span.start);
        format!("{}:{l}:{c}: {message}", self.origin)
    }
}

/// Reads a preset from `text`; `origin` names it in messages (a path).
///
/// # Errors
/// A [`PresetError`] naming the line and column of the first problem.
pub fn parse_preset(text: &str, origin: &str) -> Result<Parsed, PresetError> {
    parse_preset_in(text, origin, None)
}

/// [`parse_preset`] for a preset in folder `base`: the paths of its
/// pictures are relative to it (to the working directory without one),
/// and each must be a picture that reads.
///
/// # Errors
/// A [`PresetError`] naming the line and column of the first problem.
pub fn parse_preset_in(text: &str, origin: &str, base: Option<&Path>) -> Result<Parsed, PresetError> {
    let cx = Context { text, origin };
    let file: PresetFile = toml::from_str(text).map_err(|e| cx.error(e.span(), e.message().trim().to_string()))?;
    if *file.format.get_ref() != FORMAT_VERSION {
        return Err(cx.error(
            Some(file.format.span()),
            format!("unsupported preset format {}; this version reads format {FORMAT_VERSION}", file.format.get_ref()),
        ));
    }
    let preview = match &file.preview {
        None => None,
        Some(name) => Some(Geometry::from_name(name.get_ref()).ok_or_else(|| {
            let valid: Vec<&str> = Geometry::ALL.iter().map(|g| g.name()).collect();
            cx.error(
                Some(name.span()),
                format!("unknown preview shape {:?}; valid: {}", name.get_ref(), valid.join(", ")),
            )
        })?),
    };
    let mut notes = Vec::new();
    let mut layers = Vec::with_capacity(file.layers.len());
    for layer in file.layers {
        let id = layer.texture.get_ref();
        let Some(texture) = find_texture(id) else {
            let valid: Vec<&str> = registry().iter().map(|t| t.id()).collect();
            return Err(
                cx.error(Some(layer.texture.span()), format!("unknown texture {id:?}; valid: {}", valid.join(", ")))
            );
        };
        let opacity = *layer.opacity.get_ref();
        if !opacity.is_finite() || !(0.0..=1.0).contains(&opacity) {
            return Err(cx.error(Some(layer.opacity.span()), "opacity must be a number from 0 to 1"));
        }
        let unit = |value: &Option<Spanned<f64>>, message: &str| match value {
            Some(v) if !v.get_ref().is_finite() || !(0.0..=1.0).contains(v.get_ref()) => {
                Err(cx.error(Some(v.span()), message))
            }
            Some(v) => Ok(Some(*v.get_ref() as f32)),
            None => Ok(None),
        };
        let roughness = unit(&layer.roughness, "roughness must be a number from 0 (glossy) to 1 (matte)")?;
        let specular = unit(&layer.specular, "specular must be a number from 0 (no highlight) to 1")?;
        let mut built = Layer {
            texture: id.clone(),
            params: ParamSet::defaults(texture.params()),
            opacity: opacity as f32,
            enabled: layer.enabled,
            roughness,
            specular,
        };
        for (key, value) in &layer.params {
            let spec = ParamSpec::find(texture.params(), texture.id(), key.get_ref())
                .map_err(|e| cx.error(Some(key.span()), e.to_string()))?;
            let keyed = value.get_ref().as_table().filter(|_| crate::keys::keyable(spec.kind));
            let check = |v: &ParamValue| match spec.check(v) {
                Ok(note) => Ok(note.map(|n| cx.note(value.span(), &n))),
                Err(e) => Err(cx.error(Some(value.span()), e.to_string())),
            };
            match keyed {
                Some(table) => {
                    let keys = keys_from_toml(spec, table).map_err(|m| cx.error(Some(value.span()), m.to_string()))?;
                    for (_, v) in keys.keys() {
                        notes.extend(check(v)?);
                    }
                    built.params.set(spec.id, keys.at(0.0));
                    built.params.set_keys(spec.id, Some(keys));
                }
                None => {
                    let mut v = value_from_toml(spec, value.get_ref())
                        .map_err(|m| cx.error(Some(value.span()), m.to_string()))?;
                    if let ParamValue::File(path) = &v
                        && !path.is_empty()
                    {
                        let resolved = base.map_or_else(|| Path::new(path).to_path_buf(), |b| b.join(path));
                        crate::picture::Picture::load(&resolved).map_err(|e| {
                            cx.error(
                                Some(value.span()),
                                format!("{}: cannot read the picture {}: {e}", spec.id, resolved.display()),
                            )
                        })?;
                        v = ParamValue::File(resolved.display().to_string());
                    }
                    // Set as drawn: the named starting points are applied
                    // below, once every value the preset gives is known.
                    let note = built
                        .set_param(spec.id, v, Edit::Drawn)
                        .map_err(|e| cx.error(Some(value.span()), e.to_string()))?;
                    notes.extend(note.map(|n| cx.note(value.span(), &n)));
                }
            }
        }
        let params = &mut built.params;
        // A named starting point (a ridge shape) sets the parameters it is
        // for, except those the preset gives itself.
        for spec in texture.params().iter().filter(|s| !s.sets.is_empty()) {
            let given = |id: &str| layer.params.keys().any(|k| k.get_ref() == id);
            if given(spec.id) {
                let mut chosen = params.clone();
                chosen.choose(texture.params(), spec.id, params.choice_index(texture.params(), spec.id));
                for set in spec.sets.iter().filter(|set| !given(set.param)) {
                    if let Some(v) = chosen.get(set.param) {
                        params.set(set.param, v.clone());
                    }
                }
            }
        }
        layers.push(built);
    }
    Ok(Parsed {
        material: Material { name: file.name, description: file.description, tags: file.tags, layers, preview },
        notes,
    })
}

/// Reads the preset file at `path`.
///
/// # Errors
/// A [`PresetError`] when the file cannot be read or is not a valid preset.
pub fn load_preset(path: &Path) -> Result<Parsed, PresetError> {
    let origin = path.display().to_string();
    let cannot_read = |reason: String| PresetError {
        origin: origin.clone(),
        line: None,
        column: None,
        message: format!("cannot read: {reason}"),
    };
    let bytes =
        crate::file::read_bytes(path, crate::file::PRESET_SIZE_LIMIT).map_err(|e| cannot_read(e.to_string()))?;
    let text = String::from_utf8(bytes).map_err(|_| cannot_read("not UTF-8 text".into()))?;
    // Absolute, so the picture paths it resolves outlive a change of the
    // working directory (a session restored elsewhere).
    let path = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    parse_preset_in(&text, &origin, Some(path.parent().unwrap_or(Path::new(""))))
}

const INTERPOLATIONS: [(&str, Interpolation); 4] = [
    ("constant", Interpolation::Constant),
    ("linear", Interpolation::Linear),
    ("monotone-cubic", Interpolation::MonotoneCubic),
    ("catmull-rom", Interpolation::CatmullRom),
];
const SPACES: [(&str, ColorSpace); 2] = [("linear-rgb", ColorSpace::LinearRgb), ("oklab", ColorSpace::Oklab)];

fn number(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// What is wrong with a parameter's value as a preset or `--set` writes it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ValueError {
    /// Not of the form the parameter takes: `expected` says what it takes
    /// ("must be a number", "takes true or false", ...).
    #[error("{param} {expected}")]
    WrongForm {
        /// The parameter (or its part: "colors.knots entry").
        param: String,
        /// What it takes.
        expected: String,
    },
    /// A value of the right form the parameter refuses, as
    /// [`ParamSpec::check`] would: NaN or infinity
    /// ([`ParamError::NotFinite`]), a choice that is not among the options
    /// ([`ParamError::UnknownChoice`]).
    #[error(transparent)]
    Param(#[from] ParamError),
    /// A string that is not a color.
    #[error("{param}: {given:?} is not a color; write \"#rrggbb\" (sRGB) or [r, g, b] (linear)")]
    NotAColor {
        /// The parameter.
        param: String,
        /// What was given.
        given: String,
    },
    /// A table field the value does not have.
    #[error("{param} has no field {field:?}; {expected}")]
    UnknownField {
        /// The parameter.
        param: String,
        /// The field given.
        field: String,
        /// What the table holds.
        expected: String,
    },
    /// A key of a keyed value that is not `{ time = ..., value = ... }`.
    #[error("{param}: key {key} is not {{ time = ..., value = ... }}")]
    KeyForm {
        /// The parameter.
        param: String,
        /// The key, from 1.
        key: usize,
    },
    /// A key whose time is not a finite number.
    #[error("{param}: key {key} has no finite time")]
    KeyTime {
        /// The parameter.
        param: String,
        /// The key, from 1.
        key: usize,
    },
    /// A key whose value is wrong.
    #[error("key {key}: {source}")]
    KeyValue {
        /// The key, from 1.
        key: usize,
        /// What is wrong with its value.
        source: Box<ValueError>,
    },
    /// Keys that make no [`Keys`].
    #[error("{param}: {source}")]
    Keys {
        /// The parameter.
        param: String,
        /// Why.
        source: crate::keys::KeysError,
    },
}

/// [`ValueError::WrongForm`].
fn wrong(param: &str, expected: impl Into<String>) -> ValueError {
    ValueError::WrongForm { param: param.to_string(), expected: expected.into() }
}

fn finite_f32(v: &toml::Value, what: &str) -> Result<f32, ValueError> {
    let n = number(v).ok_or_else(|| wrong(what, "must be a number"))?;
    if !n.is_finite() {
        return Err(ParamError::NotFinite { param: what.to_string() }.into());
    }
    Ok(n as f32)
}

fn numbers<const N: usize>(v: &toml::Value, what: &str) -> Result<[f32; N], ValueError> {
    let arr =
        v.as_array().filter(|a| a.len() == N).ok_or_else(|| wrong(what, format!("must be an array of {N} numbers")))?;
    let mut out = [0.0; N];
    for (o, x) in out.iter_mut().zip(arr) {
        *o = finite_f32(x, what)?;
    }
    Ok(out)
}

fn parse_hex_color(s: &str) -> Option<Vec3> {
    let hex = s.strip_prefix('#')?;
    if hex.len() != 6 || !hex.chars().all(|c| c.is_ascii_hexdigit()) {
        return None;
    }
    let byte = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).ok();
    Some(Vec3::new(
        srgb_to_linear(f32::from(byte(0)?) / 255.0),
        srgb_to_linear(f32::from(byte(2)?) / 255.0),
        srgb_to_linear(f32::from(byte(4)?) / 255.0),
    ))
}

/// Converts a TOML value to a value of `spec`'s kind.
///
/// # Errors
/// What is wrong, saying what the parameter takes.
pub fn value_from_toml(spec: &ParamSpec, v: &toml::Value) -> Result<ParamValue, ValueError> {
    let id = spec.id;
    match spec.kind {
        ParamKind::Float => finite_f32(v, id).map(ParamValue::Float),
        ParamKind::Int => v.as_integer().map(ParamValue::Int).ok_or_else(|| wrong(id, "takes an integer")),
        ParamKind::Bool => v.as_bool().map(ParamValue::Bool).ok_or_else(|| wrong(id, "takes true or false")),
        ParamKind::Color => match v {
            toml::Value::String(s) => parse_hex_color(s)
                .map(ParamValue::Color)
                .ok_or_else(|| ValueError::NotAColor { param: id.to_string(), given: s.clone() }),
            _ => numbers::<3>(v, id).map(|c| ParamValue::Color(Vec3::from_array(c))),
        },
        ParamKind::Choice(options) => {
            let s = v.as_str().ok_or_else(|| wrong(id, format!("takes one of: {}", options.join(", "))))?;
            let unknown =
                || ParamError::UnknownChoice { param: id.to_string(), given: s.to_string(), valid: options.join(", ") };
            options.iter().position(|o| *o == s).map(ParamValue::Choice).ok_or_else(|| unknown().into())
        }
        ParamKind::Levels => numbers::<4>(v, id).map(ParamValue::Levels),
        ParamKind::File => {
            v.as_str().map(|s| ParamValue::File(s.to_string())).ok_or_else(|| wrong(id, "takes a file path"))
        }
        ParamKind::ColorSpline => spline_from_toml(id, v).map(ParamValue::Spline),
    }
}

/// Reads a color spline written as a preset writes it:
/// `{ interpolation, space, knots = [[position, r, g, b], ...] }`, with
/// monotone cubic and Oklab when the first two are left out.
///
/// # Errors
/// What is wrong, naming `id` (the parameter) and the field.
pub(crate) fn spline_from_toml(id: &str, v: &toml::Value) -> Result<ColorSpline, ValueError> {
    let t = v.as_table().ok_or_else(|| wrong(id, "takes a table { interpolation, space, knots }"))?;
    for key in t.keys() {
        if !["interpolation", "space", "knots"].contains(&key.as_str()) {
            return Err(ValueError::UnknownField {
                param: id.to_string(),
                field: key.clone(),
                expected: "valid: interpolation, space, knots".into(),
            });
        }
    }
    let pick = |field: &str, names: &[&str]| -> Result<Option<usize>, ValueError> {
        t.get(field)
            .map(|x| {
                x.as_str()
                    .and_then(|s| names.iter().position(|n| *n == s))
                    .ok_or_else(|| wrong(&format!("{id}.{field}"), format!("must be one of: {}", names.join(", "))))
            })
            .transpose()
    };
    let interp = pick("interpolation", &INTERPOLATIONS.map(|e| e.0))?;
    let space = pick("space", &SPACES.map(|e| e.0))?;
    let knots_v = t
        .get("knots")
        .and_then(|k| k.as_array())
        .ok_or_else(|| wrong(&format!("{id}.knots"), "must be an array of [position, r, g, b]"))?;
    let mut knots = Vec::with_capacity(knots_v.len());
    for k in knots_v {
        let [position, r, g, b] = numbers::<4>(k, &format!("{id}.knots entry"))?;
        knots.push(Knot { position, value: [r, g, b] });
    }
    Ok(ColorSpline {
        spline: Spline::new(knots, interp.map_or(Interpolation::MonotoneCubic, |i| INTERPOLATIONS[i].1)),
        space: space.map_or(ColorSpace::Oklab, |i| SPACES[i].1),
    })
}

/// A float as TOML writes it: the shortest decimal that reads back as the
/// same f32.
fn float_value(x: f32) -> toml::Value {
    toml::Value::Float(format!("{x}").parse::<f64>().unwrap_or(f64::from(x)))
}

/// The TOML form of a parameter value.
#[must_use]
pub fn value_to_toml(spec: &ParamSpec, v: &ParamValue) -> toml::Value {
    use toml::Value as V;
    let floats = |xs: &[f32]| V::Array(xs.iter().map(|&x| float_value(x)).collect());
    match v {
        ParamValue::Float(x) => float_value(*x),
        ParamValue::Int(i) => V::Integer(*i),
        ParamValue::Bool(b) => V::Boolean(*b),
        ParamValue::Color(c) => floats(&c.to_array()),
        ParamValue::Choice(i) => match spec.kind {
            ParamKind::Choice(options) => V::String(options.get(*i).copied().unwrap_or(options[0]).to_string()),
            _ => V::Integer(*i as i64),
        },
        ParamValue::Levels(l) => floats(l),
        ParamValue::File(path) => V::String(path.clone()),
        ParamValue::Spline(s) => {
            let mut t = toml::Table::new();
            let interp =
                INTERPOLATIONS.iter().find(|e| e.1 == s.spline.interpolation).map_or("monotone-cubic", |e| e.0);
            let space = SPACES.iter().find(|e| e.1 == s.space).map_or("oklab", |e| e.0);
            t.insert("interpolation".into(), V::String(interp.into()));
            t.insert("space".into(), V::String(space.into()));
            let knots =
                s.spline.knots().iter().map(|k| floats(&[k.position, k.value[0], k.value[1], k.value[2]])).collect();
            t.insert("knots".into(), V::Array(knots));
            V::Table(t)
        }
    }
}

/// A keyed parameter's keys from its preset table:
/// `{ interpolation = "smooth", keys = [{ time = 0.0, value = 1.0 }, ...] }`
/// (interpolation optional, linear by default).
///
/// # Errors
/// What is wrong, naming the key.
pub fn keys_from_toml(spec: &ParamSpec, t: &toml::Table) -> Result<Keys, ValueError> {
    let id = spec.id;
    let form = "{ interpolation = \"linear\" or \"smooth\", keys = [{ time = 0.0, value = ... }, ...] }";
    for key in t.keys() {
        if !["interpolation", "keys"].contains(&key.as_str()) {
            return Err(ValueError::UnknownField {
                param: id.to_string(),
                field: key.clone(),
                expected: format!("keyed values are {form}"),
            });
        }
    }
    let interpolation = match t.get("interpolation") {
        None => crate::keys::Interpolation::default(),
        Some(v) => v
            .as_str()
            .and_then(crate::keys::Interpolation::from_name)
            .ok_or_else(|| wrong(&format!("{id}: interpolation"), format!("is \"linear\" or \"smooth\", not {v}")))?,
    };
    let list = t
        .get("keys")
        .and_then(toml::Value::as_array)
        .ok_or_else(|| wrong(&format!("{id}:"), format!("keyed values are {form}")))?;
    let mut keys = Vec::with_capacity(list.len());
    for (i, k) in list.iter().enumerate() {
        let key = i + 1;
        let entry = k.as_table().filter(|e| e.len() == 2 && e.contains_key("time") && e.contains_key("value"));
        let entry = entry.ok_or_else(|| ValueError::KeyForm { param: id.to_string(), key })?;
        let time = finite_f32(&entry["time"], id).map_err(|_| ValueError::KeyTime { param: id.to_string(), key })?;
        let value =
            value_from_toml(spec, &entry["value"]).map_err(|e| ValueError::KeyValue { key, source: Box::new(e) })?;
        keys.push((time, value));
    }
    Keys::new(interpolation, keys).map_err(|source| ValueError::Keys { param: id.to_string(), source })
}

/// A keyed parameter's table, as [`keys_from_toml`] reads it.
#[must_use]
pub fn keys_to_toml(spec: &ParamSpec, keys: &Keys) -> toml::Value {
    let mut t = toml::Table::new();
    t.insert("interpolation".into(), toml::Value::String(keys.interpolation.name().into()));
    let list = keys
        .keys()
        .iter()
        .map(|(time, value)| {
            let mut k = toml::Table::new();
            k.insert("time".into(), float_value(*time));
            k.insert("value".into(), value_to_toml(spec, value));
            toml::Value::Table(k)
        })
        .collect();
    t.insert("keys".into(), toml::Value::Array(list));
    toml::Value::Table(t)
}

#[derive(Serialize)]
struct PresetOut<'a> {
    format: i64,
    name: &'a str,
    description: &'a str,
    tags: &'a [String],
    #[serde(skip_serializing_if = "Option::is_none")]
    preview: Option<&'static str>,
    layers: Vec<LayerOut<'a>>,
}

#[derive(Serialize)]
struct LayerOut<'a> {
    texture: &'a str,
    opacity: toml::Value,
    enabled: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    roughness: Option<toml::Value>,
    #[serde(skip_serializing_if = "Option::is_none")]
    specular: Option<toml::Value>,
    params: toml::Table,
}

/// The TOML text of `material`; [`parse_preset`] reads it back equal.
#[must_use]
pub fn preset_to_toml(material: &Material) -> String {
    let layers = material
        .layers
        .iter()
        .map(|l| {
            let mut params = toml::Table::new();
            if let Some(t) = find_texture(&l.texture) {
                for spec in t.params() {
                    if let Some(keys) = l.params.keys(spec.id) {
                        params.insert(spec.id.to_string(), keys_to_toml(spec, keys));
                    } else if let Some(v) = l.params.get(spec.id) {
                        params.insert(spec.id.to_string(), value_to_toml(spec, v));
                    }
                }
            }
            LayerOut {
                texture: &l.texture,
                opacity: float_value(l.opacity),
                enabled: l.enabled,
                roughness: l.roughness.map(float_value),
                specular: l.specular.map(float_value),
                params,
            }
        })
        .collect();
    let out = PresetOut {
        format: FORMAT_VERSION,
        name: &material.name,
        description: &material.description,
        tags: &material.tags,
        preview: material.preview.map(Geometry::name),
        layers,
    };
    // Serializing plain strings, numbers and tables cannot fail.
    toml::to_string(&out).unwrap_or_default()
}

/// Writes `material` to `path` atomically: into a temporary file in the
/// same folder, flushed to disk, then renamed over the target. A failure at
/// any step leaves the previous file as it was.
///
/// # Errors
/// The I/O error, with the path in its message.
pub fn save_preset(material: &Material, path: &Path) -> std::io::Result<()> {
    // Pictures in the preset's folder (or below) are written relative to
    // it, so the folder moves as a whole.
    let mut material = material.clone();
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let folder = absolute.parent().unwrap_or(Path::new(""));
    for layer in &mut material.layers {
        let files: Vec<(String, String)> = layer
            .params
            .iter()
            .filter_map(|(id, v)| match v {
                ParamValue::File(f) => Path::new(f)
                    .strip_prefix(folder)
                    .ok()
                    .filter(|_| !folder.as_os_str().is_empty())
                    .map(|rel| (id.to_string(), rel.display().to_string())),
                _ => None,
            })
            .collect();
        for (id, rel) in files {
            layer.params.set(&id, ParamValue::File(rel));
        }
    }
    crate::file::write_atomically(path, preset_to_toml(&material).as_bytes())
}

#[cfg(test)]
mod tests;
