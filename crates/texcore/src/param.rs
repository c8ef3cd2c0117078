//! Parameter metadata: one `ParamSpec` table per texture drives the sliders,
//! presets, randomize, evolution, `bake --list-params` and `--set`.

use std::collections::BTreeMap;
use std::fmt;

use glam::Vec3;

use crate::choice::Choice;
use crate::keys::Keys;
use crate::mapping::{ColorSpace, ColorSpline, Interpolation as SplineInterpolation, Remap};

pub mod handle;

use handle::{Choose, Number};

/// What kind of value a parameter holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamKind {
    /// A real number.
    Float,
    /// An integer (seeds, digit counts).
    Int,
    /// On or off.
    Bool,
    /// A linear RGB color.
    Color,
    /// One of a fixed list of names.
    Choice(&'static [&'static str]),
    /// A color spline.
    ColorSpline,
    /// Four transition levels (Fig. 6.2), as fractions 0 to 1.
    Levels,
    /// A file: an image map's picture. In a preset its path is relative
    /// to the preset's folder.
    File,
}

impl ParamKind {
    /// The kind's name as `bake --list-params` prints it.
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            ParamKind::Float => "float",
            ParamKind::Int => "int",
            ParamKind::Bool => "bool",
            ParamKind::Color => "color",
            ParamKind::Choice(_) => "choice",
            ParamKind::ColorSpline => "color-spline",
            ParamKind::Levels => "levels",
            ParamKind::File => "file",
        }
    }
}

/// A parameter's value.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamValue {
    /// A real number.
    Float(f32),
    /// An integer.
    Int(i64),
    /// On or off.
    Bool(bool),
    /// A linear RGB color.
    Color(Vec3),
    /// The index of the chosen name.
    Choice(usize),
    /// A color spline.
    Spline(ColorSpline),
    /// Four ordered levels.
    Levels([f32; 4]),
    /// A file's path (empty: none chosen).
    File(String),
}

impl ParamValue {
    /// The value choosing option `option` of a choice parameter.
    #[must_use]
    pub fn of_choice<C: Choice>(option: C) -> Self {
        ParamValue::Choice(option.index())
    }
}

impl fmt::Display for ParamValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamValue::Float(v) => write!(f, "{v}"),
            ParamValue::Int(v) => write!(f, "{v}"),
            ParamValue::Bool(v) => write!(f, "{v}"),
            ParamValue::Color(c) => write!(f, "[{}, {}, {}]", c.x, c.y, c.z),
            ParamValue::Choice(i) => write!(f, "#{i}"),
            ParamValue::Spline(s) => write!(f, "spline of {} knots", s.spline.knots().len()),
            ParamValue::File(path) => write!(f, "{path:?}"),
            ParamValue::Levels(l) => write!(f, "[{}, {}, {}, {}]", l[0], l[1], l[2], l[3]),
        }
    }
}

/// When a parameter matters, by the value of another parameter of the
/// same texture.
#[derive(Clone, Debug, PartialEq)]
pub enum Gate {
    /// While the choice `choice` is one of `options` (by name).
    Choice {
        /// The id of the choice parameter.
        choice: &'static str,
        /// The names of the options under which the parameter matters.
        options: Vec<&'static str>,
    },
    /// While the number `number` (a float or an integer) is 0, or with
    /// `positive`, above 0: a count that switches a feature off at 0.
    Number {
        /// The id of the number parameter.
        number: &'static str,
        /// Whether the parameter matters above 0 (true) or at 0 (false).
        positive: bool,
    },
}

/// One parameter of a texture, described as data.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamSpec {
    /// The name in presets, `--set` and code (one word, snake_case).
    pub id: &'static str,
    /// The slider's label.
    pub label: &'static str,
    /// One line for tooltips and `--list-params`.
    pub doc: &'static str,
    /// The kind of value.
    pub kind: ParamKind,
    /// The value a new layer starts with.
    pub default: ParamValue,
    /// The suggested range: the slider's ends. Values outside it are
    /// allowed and reported.
    pub range: Option<(f32, f32)>,
    /// Hard limits of a number: values outside them mean nothing (a
    /// negative size, a blend above 1, more octaves than are summed). Presets
    /// outside them are rejected; randomize, mutate and evolution stay
    /// inside. Wider than the suggested range, which values may leave.
    pub limits: (f32, f32),
    /// The parameter matters only while another parameter has certain
    /// values (the levels only with the levels mapping, the band colors
    /// only with bands); the previewer greys it out otherwise and says why.
    pub only_when: Option<Gate>,
    /// An internal remap of the user's value, L + x(H − L).
    pub remap: Option<Remap>,
    /// The unit shown after the value ("world units", "°", "").
    pub unit: &'static str,
    /// For a choice whose options are named starting points (Fig. 6.4's
    /// ridge shapes): the float parameters choosing an option sets. The
    /// parameters stay editable afterwards.
    pub sets: &'static [ChoiceSets],
}

/// A float parameter that choosing an option of a choice sets: one value
/// per option (NaN leaves the parameter as it is), optionally as a
/// fraction of another float parameter (a floor width relative to its
/// joint's width).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChoiceSets {
    /// The parameter set.
    pub param: &'static str,
    /// Its value for each option.
    pub values: &'static [f32],
    /// The parameter each value is a fraction of, if any.
    pub times: Option<&'static str>,
}

/// The hard limits a number gets unless its texture says otherwise: a
/// suggested range starting at 0 or above is a magnitude (sizes, widths,
/// counts, speeds), so it may not go negative, and one starting above 0 may
/// not reach 0 (a zero scale is an infinite frequency); the lower limit sits
/// two orders of magnitude below the suggested one. No upper limit.
fn default_limits((low, _): (f32, f32)) -> (f32, f32) {
    let lower = if low > 0.0 {
        low / 100.0
    } else if low == 0.0 {
        0.0
    } else {
        f32::NEG_INFINITY
    };
    (lower, f32::INFINITY)
}

/// No limits (non-numeric kinds).
const UNLIMITED: (f32, f32) = (f32::NEG_INFINITY, f32::INFINITY);

impl ParamSpec {
    /// A parameter of `kind` defaulting to `default`: no suggested range,
    /// no limits, always relevant.
    fn of_kind(id: &'static str, label: &'static str, doc: &'static str, kind: ParamKind, default: ParamValue) -> Self {
        Self {
            id,
            label,
            doc,
            kind,
            default,
            range: None,
            limits: UNLIMITED,
            only_when: None,
            sets: &[],
            remap: None,
            unit: "",
        }
    }

    /// A float parameter with a suggested range.
    #[must_use]
    pub fn float(id: &'static str, label: &'static str, doc: &'static str, default: f32, range: (f32, f32)) -> Self {
        Self {
            range: Some(range),
            limits: default_limits(range),
            ..Self::of_kind(id, label, doc, ParamKind::Float, ParamValue::Float(default))
        }
    }

    /// An integer parameter with a suggested range.
    #[must_use]
    pub fn int(id: &'static str, label: &'static str, doc: &'static str, default: i64, range: (i64, i64)) -> Self {
        Self {
            range: Some((range.0 as f32, range.1 as f32)),
            limits: default_limits((range.0 as f32, range.1 as f32)),
            ..Self::of_kind(id, label, doc, ParamKind::Int, ParamValue::Int(default))
        }
    }

    /// An on/off parameter.
    #[must_use]
    pub fn bool(id: &'static str, label: &'static str, doc: &'static str, default: bool) -> Self {
        Self::of_kind(id, label, doc, ParamKind::Bool, ParamValue::Bool(default))
    }

    /// A color parameter (linear RGB default).
    #[must_use]
    pub fn color(id: &'static str, label: &'static str, doc: &'static str, default: Vec3) -> Self {
        Self::of_kind(id, label, doc, ParamKind::Color, ParamValue::Color(default))
    }

    /// A choice among the options of `C` ([`Choice`]), read back as `C`
    /// by [`ParamSet::choice`].
    #[must_use]
    pub fn choice<C: Choice>(id: &'static str, label: &'static str, doc: &'static str, default: C) -> Self {
        Self::of_kind(id, label, doc, ParamKind::Choice(C::NAMES), ParamValue::Choice(default.index()))
    }

    /// A color spline parameter.
    #[must_use]
    pub fn spline(id: &'static str, label: &'static str, doc: &'static str, default: ColorSpline) -> Self {
        Self::of_kind(id, label, doc, ParamKind::ColorSpline, ParamValue::Spline(default))
    }

    /// Four transition levels, as fractions of the surface.
    #[must_use]
    pub fn levels(id: &'static str, label: &'static str, doc: &'static str, default: [f32; 4]) -> Self {
        Self {
            range: Some((0.0, 1.0)),
            limits: (0.0, 1.0),
            ..Self::of_kind(id, label, doc, ParamKind::Levels, ParamValue::Levels(default))
        }
    }

    /// A file parameter (an image map's picture), none chosen by default.
    #[must_use]
    pub fn file(id: &'static str, label: &'static str, doc: &'static str) -> Self {
        Self::of_kind(id, label, doc, ParamKind::File, ParamValue::File(String::new()))
    }

    /// This spec with hard limits `low` to `high` (see [`ParamSpec::limits`]).
    #[must_use]
    pub fn limited(mut self, low: f32, high: f32) -> Self {
        self.limits = (low, high);
        self
    }

    /// This spec with no hard limits.
    #[must_use]
    pub fn unlimited(self) -> Self {
        self.limited(f32::NEG_INFINITY, f32::INFINITY)
    }

    /// This choice, whose options are named starting points: choosing one
    /// sets each parameter of `sets` to that option's value in its list.
    #[must_use]
    pub fn sets(mut self, sets: &'static [ChoiceSets]) -> Self {
        self.sets = sets;
        self
    }

    /// This spec, relevant only while choice `choice` is one of `options`.
    #[must_use]
    pub fn only_when<C: Choice>(mut self, choice: Choose<C>, options: &[C]) -> Self {
        self.only_when =
            Some(Gate::Choice { choice: choice.id(), options: options.iter().map(|o| o.name()).collect() });
        self
    }

    /// This spec, relevant only while the number `number` is above 0
    /// (`positive`) or is 0 (not `positive`).
    #[must_use]
    pub fn only_when_number(mut self, number: impl Number, positive: bool) -> Self {
        self.only_when = Some(Gate::Number { number: number.id(), positive });
        self
    }

    /// Why this parameter does nothing with the other values in `params`
    /// (of the texture whose table is `specs`), or None when it matters.
    #[must_use]
    pub fn inactive_reason(&self, params: &ParamSet, specs: &[ParamSpec]) -> Option<String> {
        match self.only_when.as_ref()? {
            Gate::Choice { choice, options: names } => {
                let gate = specs.iter().find(|s| s.id == *choice)?;
                let ParamKind::Choice(options) = gate.kind else { return None };
                let current = options.get(params.choice_index(specs, choice)).copied().unwrap_or("");
                (!names.contains(&current))
                    .then(|| format!("Used only when {} is {}; it is {current} now", gate.label, names.join(" or ")))
            }
            &Gate::Number { number, positive } => {
                let gate = specs.iter().find(|s| s.id == number)?;
                let value = match gate.kind {
                    ParamKind::Float => params.float(specs, number),
                    ParamKind::Int => params.int(specs, number) as f32,
                    _ => return None,
                };
                let wanted = if positive { "above 0" } else { "0" };
                ((value > 0.0) != positive)
                    .then(|| format!("Used only when {} is {wanted}; it is {value} now", gate.label))
            }
        }
    }

    /// `value` brought inside the hard limits: numbers clamped (integers to
    /// the whole numbers inside), levels clamped to 0..1 and put in order.
    /// Other kinds are returned as they are.
    #[must_use]
    pub fn clamp(&self, value: ParamValue) -> ParamValue {
        let (lo, hi) = self.limits;
        match value {
            ParamValue::Float(v) if v.is_finite() => ParamValue::Float(v.clamp(lo, hi)),
            ParamValue::Int(v) => {
                let lo = if lo.is_finite() { lo.ceil() as i64 } else { i64::MIN };
                let hi = if hi.is_finite() { hi.floor() as i64 } else { i64::MAX };
                ParamValue::Int(v.clamp(lo, hi.max(lo)))
            }
            ParamValue::Levels(l) => {
                let mut l = l.map(|v| if v.is_finite() { v.clamp(0.0, 1.0) } else { 0.0 });
                l.sort_by(f32::total_cmp);
                ParamValue::Levels(l)
            }
            other => other,
        }
    }

    /// Whether a slider for this number should move logarithmically: a
    /// positive suggested range spanning a factor of 100 or more (Mandelbrot
    /// zoom 0.1 to 1000), where a linear slider spends nearly all its travel
    /// on the top decade.
    #[must_use]
    pub fn logarithmic(&self) -> bool {
        matches!(self.kind, ParamKind::Float) && self.range.is_some_and(|(lo, hi)| lo > 0.0 && hi >= 100.0 * lo)
    }

    /// This spec with an internal remap.
    #[must_use]
    pub fn remapped(mut self, low: f32, high: f32) -> Self {
        self.remap = Some(Remap::new(low, high));
        self
    }

    /// This spec with a unit.
    #[must_use]
    pub fn with_unit(mut self, unit: &'static str) -> Self {
        self.unit = unit;
        self
    }

    /// The spec of parameter `id` among `specs`, the table of texture
    /// `texture` (named in the error).
    ///
    /// # Errors
    /// [`ParamError::UnknownParam`], listing the valid ids.
    ///
    /// ```
    /// use texcore::{ParamSpec, find_texture};
    /// let specs = find_texture("marble").unwrap().params();
    /// assert_eq!(ParamSpec::find(specs, "marble", "turbulence").unwrap().label, "Turbulence");
    /// let typo = ParamSpec::find(specs, "marble", "turbulance").unwrap_err().to_string();
    /// assert!(typo.starts_with("marble has no parameter \"turbulance\"; valid: "), "{typo}");
    /// ```
    pub fn find<'a>(specs: &'a [ParamSpec], texture: &str, id: &str) -> Result<&'a ParamSpec, ParamError> {
        specs.iter().find(|s| s.id == id).ok_or_else(|| ParamError::UnknownParam {
            texture: texture.to_string(),
            param: id.to_string(),
            valid: specs.iter().map(|s| s.id).collect::<Vec<_>>().join(", "),
        })
    }

    /// Checks `value` against this spec: the kind must match and numbers
    /// must be finite. Returns a note when a number lies outside the
    /// suggested range (allowed, but the user should know).
    ///
    /// # Errors
    /// A [`ParamError`] saying what is wrong and what is valid.
    pub fn check(&self, value: &ParamValue) -> Result<Option<String>, ParamError> {
        let wrong = || ParamError::WrongKind { param: self.id.to_string(), expected: self.kind.name() };
        let not_finite = || ParamError::NotFinite { param: self.id.to_string() };
        let beyond_limits = |v: f32| {
            let (lo, hi) = self.limits;
            (v < lo || v > hi).then(|| ParamError::OutsideLimits { param: self.id.to_string(), low: lo, high: hi })
        };
        let outside = |v: f32| {
            self.range.and_then(|(lo, hi)| {
                (v < lo || v > hi).then(|| format!("{} = {v} is outside the suggested range {lo} to {hi}", self.id))
            })
        };
        match (&self.kind, value) {
            (ParamKind::Float, ParamValue::Float(v)) => {
                if !v.is_finite() {
                    return Err(not_finite());
                }
                if let Some(e) = beyond_limits(*v) {
                    return Err(e);
                }
                Ok(outside(*v))
            }
            (ParamKind::Int, ParamValue::Int(v)) => {
                if let Some(e) = beyond_limits(*v as f32) {
                    return Err(e);
                }
                Ok(outside(*v as f32))
            }
            (ParamKind::Bool, ParamValue::Bool(_)) => Ok(None),
            (ParamKind::Color, ParamValue::Color(c)) => {
                if !c.is_finite() {
                    return Err(not_finite());
                }
                Ok(None)
            }
            (ParamKind::Choice(options), ParamValue::Choice(i)) => {
                if *i >= options.len() {
                    return Err(ParamError::UnknownChoice {
                        param: self.id.to_string(),
                        given: format!("#{i}"),
                        valid: options.join(", "),
                    });
                }
                Ok(None)
            }
            (ParamKind::ColorSpline, ParamValue::Spline(s)) => {
                let ok =
                    s.spline.knots().iter().all(|k| k.position.is_finite() && k.value.iter().all(|c| c.is_finite()));
                if !ok {
                    return Err(not_finite());
                }
                Ok(None)
            }
            (ParamKind::Levels, ParamValue::Levels(l)) => {
                if !l.iter().all(|v| v.is_finite()) {
                    return Err(not_finite());
                }
                Ok(l.iter().find_map(|&v| outside(v)))
            }
            (ParamKind::File, ParamValue::File(_)) => Ok(None),
            _ => Err(wrong()),
        }
    }

    /// The value's position in the suggested range, 0 to 1 (floats and
    /// ints; others give None). The inverse is [`ParamSpec::from_unit`].
    #[must_use]
    pub fn to_unit(&self, value: &ParamValue) -> Option<f32> {
        let (lo, hi) = self.range?;
        let v = match value {
            ParamValue::Float(v) => *v,
            ParamValue::Int(v) => *v as f32,
            _ => return None,
        };
        Some(if hi > lo { (v - lo) / (hi - lo) } else { 0.0 })
    }

    /// The value at position `u` (0 to 1, or beyond) of the suggested range,
    /// kept inside the hard limits.
    #[must_use]
    pub fn from_unit(&self, u: f32) -> Option<ParamValue> {
        let (lo, hi) = self.range?;
        let v = lo + u * (hi - lo);
        match self.kind {
            ParamKind::Float => Some(self.clamp(ParamValue::Float(v))),
            ParamKind::Int => Some(self.clamp(ParamValue::Int(v.round() as i64))),
            _ => None,
        }
    }
}

impl ParamSpec {
    /// A random value for this parameter: numbers uniform over the suggested
    /// range widened by `beyond` on each side (0 stays inside it), colors
    /// uniform, choices and booleans equally likely, spline knots recolored,
    /// levels four sorted fractions. The chapter's "vary wildly".
    pub fn random(&self, rng: &mut crate::hash::SplitMix64, beyond: f32) -> ParamValue {
        let widen = |(lo, hi): (f32, f32)| {
            let pad = (hi - lo) * beyond.max(0.0);
            (lo - pad, hi + pad)
        };
        match (&self.kind, &self.default) {
            (ParamKind::Float, _) => {
                let (lo, hi) = widen(self.range.unwrap_or((0.0, 1.0)));
                self.clamp(ParamValue::Float(rng.range(lo, hi)))
            }
            (ParamKind::Int, _) => {
                let (lo, hi) = widen(self.range.unwrap_or((0.0, 100.0)));
                self.clamp(ParamValue::Int(rng.range(lo, hi + 1.0).floor().min(hi) as i64))
            }
            (ParamKind::Bool, _) => ParamValue::Bool(rng.next_u64() & 1 == 1),
            (ParamKind::Color, _) => ParamValue::Color(Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32())),
            (ParamKind::Choice(options), _) => {
                ParamValue::Choice((rng.next_u64() % options.len().max(1) as u64) as usize)
            }
            (ParamKind::ColorSpline, ParamValue::Spline(s)) => {
                let mut s = s.clone();
                for i in 0..s.spline.knots().len() {
                    s.spline.set_value(i, [rng.next_f32(), rng.next_f32(), rng.next_f32()]);
                }
                ParamValue::Spline(s)
            }
            (ParamKind::Levels, _) => {
                let mut l = [rng.next_f32(), rng.next_f32(), rng.next_f32(), rng.next_f32()];
                l.sort_by(f32::total_cmp);
                ParamValue::Levels(l)
            }
            _ => self.default.clone(),
        }
    }
}

/// What is wrong with a parameter value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ParamError {
    /// The value is of another kind than the parameter.
    #[error("{param} takes a {expected}")]
    WrongKind {
        /// The parameter.
        param: String,
        /// The kind it takes.
        expected: &'static str,
    },
    /// NaN or infinity.
    #[error("{param} must be a finite number (NaN and infinity are not allowed)")]
    NotFinite {
        /// The parameter.
        param: String,
    },
    /// A choice that is not among the options.
    #[error("{param} has no option {given:?}; valid: {valid}")]
    UnknownChoice {
        /// The parameter.
        param: String,
        /// What was given.
        given: String,
        /// The options.
        valid: String,
    },
    /// A number outside the parameter's hard limits.
    #[error("{param} must be {}", limits_text(*low, *high))]
    OutsideLimits {
        /// The parameter.
        param: String,
        /// The lower limit.
        low: f32,
        /// The upper limit.
        high: f32,
    },
    /// A layer number past the material's layers (numbered from 0).
    #[error("layer {} does not exist; the material has layers 1 to {count}", layer + 1)]
    NoLayer {
        /// The layer, from 0.
        layer: usize,
        /// How many layers there are.
        count: usize,
    },
    /// A layer whose texture is not in the library.
    #[error("unknown texture {texture:?}")]
    UnknownTexture {
        /// The texture id.
        texture: String,
    },
    /// A parameter the texture does not have.
    #[error("{texture} has no parameter {param:?}; valid: {valid}")]
    UnknownParam {
        /// The texture.
        texture: String,
        /// The unknown name.
        param: String,
        /// The texture's parameters.
        valid: String,
    },
}

/// "from 1 to 16", "at least 0", "at most 1".
fn limits_text(low: f32, high: f32) -> String {
    match (low.is_finite(), high.is_finite()) {
        (true, true) => format!("from {low} to {high}"),
        (true, false) => format!("at least {low}"),
        (false, true) => format!("at most {high}"),
        (false, false) => "a number".into(),
    }
}

/// The values of a texture's parameters, by id. Missing values read as the
/// spec's default. A parameter may also carry keys ([`Keys`]): then its
/// value at a time is the keys', and [`ParamSet::at`] gives the set as it
/// is at that time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ParamSet {
    values: BTreeMap<String, ParamValue>,
    keys: BTreeMap<String, Keys>,
}

impl ParamSet {
    /// Every parameter at its default.
    #[must_use]
    pub fn defaults(specs: &[ParamSpec]) -> Self {
        Self { values: specs.iter().map(|s| (s.id.to_string(), s.default.clone())).collect(), keys: BTreeMap::new() }
    }

    /// Every parameter at a random value (see [`ParamSpec::random`]).
    #[must_use]
    pub fn random(specs: &[ParamSpec], rng: &mut crate::hash::SplitMix64, beyond: f32) -> Self {
        Self {
            values: specs.iter().map(|s| (s.id.to_string(), s.random(rng, beyond))).collect(),
            keys: BTreeMap::new(),
        }
    }

    /// The keys of parameter `id`, if it has any.
    #[must_use]
    pub fn keys(&self, id: &str) -> Option<&Keys> {
        self.keys.get(id)
    }

    /// Every keyed parameter with its keys.
    pub fn keyed(&self) -> impl Iterator<Item = (&str, &Keys)> {
        self.keys.iter().map(|(id, k)| (id.as_str(), k))
    }

    /// Whether any parameter has keys (the set changes with time).
    #[must_use]
    pub fn is_keyed(&self) -> bool {
        !self.keys.is_empty()
    }

    /// Gives parameter `id` the keys `keys` (None removes them; its value
    /// is then the one it had at the time they were removed, see
    /// [`ParamSet::set`]).
    pub fn set_keys(&mut self, id: &str, keys: Option<Keys>) {
        match keys {
            Some(k) => {
                self.keys.insert(id.to_string(), k);
            }
            None => {
                self.keys.remove(id);
            }
        }
    }

    /// Keys parameter `id` at `time` to `value`: a key added (or replaced)
    /// among its keys, or its first key.
    pub fn key(&mut self, id: &str, time: f32, value: ParamValue) {
        match self.keys.get_mut(id) {
            Some(keys) => keys.insert(time, value.clone()),
            None => {
                if let Ok(keys) = Keys::new(crate::keys::Interpolation::default(), vec![(time, value.clone())]) {
                    self.keys.insert(id.to_string(), keys);
                }
            }
        }
        self.values.insert(id.to_string(), value);
    }

    /// The set as it is at `time`: each keyed parameter at its keys' value,
    /// and no keys (borrowed as it is when nothing is keyed).
    ///
    /// ```
    /// use texcore::{ParamSet, ParamValue};
    /// let mut params = ParamSet::default();
    /// params.key("fade", 0.0, ParamValue::Float(0.0));
    /// params.key("fade", 2.0, ParamValue::Float(1.0));
    /// assert_eq!(params.at(1.5).get("fade"), Some(&ParamValue::Float(0.75)));
    /// assert!(!params.at(1.5).is_keyed());
    /// ```
    #[must_use]
    pub fn at(&self, time: f32) -> std::borrow::Cow<'_, ParamSet> {
        if self.keys.is_empty() {
            return std::borrow::Cow::Borrowed(self);
        }
        let mut values = self.values.clone();
        for (id, keys) in &self.keys {
            values.insert(id.clone(), keys.at(time));
        }
        std::borrow::Cow::Owned(ParamSet { values, keys: BTreeMap::new() })
    }

    /// Sets `id` to `value` without checking (see [`ParamSpec::check`]).
    pub fn set(&mut self, id: &str, value: ParamValue) {
        self.values.insert(id.to_string(), value);
    }

    /// Chooses option `index` of choice `id` (of the texture whose table
    /// is `specs`) and sets the parameters the option is a starting point
    /// for ([`ParamSpec::sets`]).
    ///
    /// ```
    /// use texcore::{ParamSet, ParamValue, find_texture};
    /// let specs = find_texture("checker_tiles").unwrap().params();
    /// let mut params = ParamSet::defaults(specs);
    /// let lipped = 4; // Fig. 6.4's fourth row: slopes −1 and −1
    /// params.choose(specs, "profile", lipped);
    /// assert_eq!(params.float(specs, "bottom_slope"), -1.0);
    /// assert_eq!(params.float(specs, "top_slope"), -1.0);
    /// ```
    pub fn choose(&mut self, specs: &[ParamSpec], id: &str, index: usize) {
        self.set(id, ParamValue::Choice(index));
        let Some(spec) = specs.iter().find(|s| s.id == id) else { return };
        for set in spec.sets {
            if let Some(&v) = set.values.get(index)
                && !v.is_nan()
            {
                let scale = set.times.map_or(1.0, |other| self.float(specs, other));
                self.set(set.param, ParamValue::Float(v * scale));
            }
        }
    }

    /// After parameter `id` was edited by hand: a choice whose current
    /// option set it to another value ([`ParamSpec::sets`]) no longer
    /// describes the parameters, and switches to its option that sets
    /// nothing ("custom"), so the choice and the sliders always agree.
    pub fn edited(&mut self, specs: &[ParamSpec], id: &str) {
        for spec in specs.iter().filter(|s| s.sets.iter().any(|set| set.param == id)) {
            let option = self.choice_index(specs, spec.id);
            let matches = spec.sets.iter().filter(|set| set.param == id).all(|set| {
                let v = set.values.get(option).copied().unwrap_or(f32::NAN);
                let scale = set.times.map_or(1.0, |other| self.float(specs, other));
                v.is_nan() || (v * scale - self.float(specs, id)).abs() <= 1e-6 * (1.0 + (v * scale).abs())
            });
            let custom = (0..spec.sets.first().map_or(0, |s| s.values.len()))
                .find(|&i| spec.sets.iter().all(|set| set.values.get(i).is_none_or(|v| v.is_nan())));
            if !matches && let Some(custom) = custom {
                self.set(spec.id, ParamValue::Choice(custom));
            }
        }
    }

    /// The value of `id`, if set.
    #[must_use]
    pub fn get(&self, id: &str) -> Option<&ParamValue> {
        self.values.get(id)
    }

    /// Every (id, value) pair, sorted by id.
    pub fn iter(&self) -> impl Iterator<Item = (&str, &ParamValue)> {
        self.values.iter().map(|(k, v)| (k.as_str(), v))
    }

    /// Float `id`, after the spec's remap; the spec's default when unset or
    /// of another kind.
    #[must_use]
    pub fn float(&self, specs: &[ParamSpec], id: &str) -> f32 {
        let spec = find(specs, id);
        let raw = match self.get(id).or(Some(&spec.default)) {
            Some(ParamValue::Float(v)) => *v,
            Some(ParamValue::Int(v)) => *v as f32,
            _ => match spec.default {
                ParamValue::Float(v) => v,
                _ => 0.0,
            },
        };
        spec.remap.map_or(raw, |r| r.apply(raw))
    }

    /// Integer `id`.
    #[must_use]
    pub fn int(&self, specs: &[ParamSpec], id: &str) -> i64 {
        match self.get(id).unwrap_or(&find(specs, id).default) {
            ParamValue::Int(v) => *v,
            ParamValue::Float(v) => *v as i64,
            _ => 0,
        }
    }

    /// Boolean `id`.
    #[must_use]
    pub fn bool(&self, specs: &[ParamSpec], id: &str) -> bool {
        match self.get(id).unwrap_or(&find(specs, id).default) {
            ParamValue::Bool(v) => *v,
            _ => false,
        }
    }

    /// Color `id` (linear RGB).
    #[must_use]
    pub fn color(&self, specs: &[ParamSpec], id: &str) -> Vec3 {
        match self.get(id).unwrap_or(&find(specs, id).default) {
            ParamValue::Color(c) => *c,
            _ => Vec3::splat(0.5),
        }
    }

    /// The chosen option of choice `id`, declared with options `C`
    /// ([`ParamSpec::choice`]).
    #[must_use]
    pub fn choice<C: Choice>(&self, specs: &[ParamSpec], id: &str) -> C {
        debug_assert!(
            matches!(find(specs, id).kind, ParamKind::Choice(names) if names == C::NAMES),
            "choice {id} is not declared with the options of {}",
            std::any::type_name::<C>()
        );
        C::from_index(self.choice_index(specs, id)).unwrap_or(C::ALL[0])
    }

    /// The index of the chosen option of choice `id` (its position among
    /// the spec's option names).
    #[must_use]
    pub fn choice_index(&self, specs: &[ParamSpec], id: &str) -> usize {
        let spec = find(specs, id);
        let n = match spec.kind {
            ParamKind::Choice(o) => o.len(),
            _ => 1,
        };
        match self.get(id).unwrap_or(&spec.default) {
            ParamValue::Choice(i) if *i < n => *i,
            _ => match spec.default {
                ParamValue::Choice(i) => i,
                _ => 0,
            },
        }
    }

    /// Color spline `id`.
    #[must_use]
    pub fn spline(&self, specs: &[ParamSpec], id: &str) -> ColorSpline {
        match self.get(id).unwrap_or(&find(specs, id).default) {
            ParamValue::Spline(s) => s.clone(),
            _ => {
                ColorSpline::new(&[(0.0, Vec3::ZERO), (1.0, Vec3::ONE)], SplineInterpolation::Linear, ColorSpace::Oklab)
            }
        }
    }

    /// Levels `id`, in order.
    #[must_use]
    pub fn levels(&self, specs: &[ParamSpec], id: &str) -> [f32; 4] {
        match self.get(id).unwrap_or(&find(specs, id).default) {
            ParamValue::Levels(l) => *l,
            _ => [0.25, 0.5, 1.0, 1.0],
        }
    }

    /// File parameter `id`'s path (empty when none is chosen).
    #[must_use]
    pub fn file(&self, specs: &[ParamSpec], id: &str) -> String {
        match self.get(id).unwrap_or(&find(specs, id).default) {
            ParamValue::File(path) => path.clone(),
            _ => String::new(),
        }
    }
}

/// The spec `id` of a table. Asking for an id a texture does not declare is
/// a programming error in that texture, caught by its table-walking test.
fn find<'a>(specs: &'a [ParamSpec], id: &str) -> &'a ParamSpec {
    specs.iter().find(|s| s.id == id).unwrap_or_else(|| panic!("texture asks for undeclared parameter {id:?}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::choice::choice;

    choice! {
        /// Two bases for the tests.
        enum TestBasis {
            /// The first.
            Gradient = "gradient",
            /// The second.
            Value = "value",
        }
    }

    choice! {
        /// Two mappings for the tests.
        enum TestMapping {
            /// Gates the color.
            Levels = "levels",
            /// Leaves it unused.
            Spline = "spline",
        }
    }

    fn specs() -> Vec<ParamSpec> {
        vec![
            ParamSpec::float("squigginess", "Squigginess", "How squiggly", 0.5, (0.0, 1.0)).remapped(55.0, 107.0),
            ParamSpec::int("seed", "Seed", "Random seed", 3, (0, 1000)),
            ParamSpec::choice("basis", "Basis", "Noise basis", TestBasis::Value),
            ParamSpec::color("tint", "Tint", "Tint color", Vec3::ONE),
            ParamSpec::levels("levels", "Levels", "Transition levels", [0.1, 0.2, 0.8, 0.9]),
        ]
    }

    #[test]
    fn defaults_and_remap() {
        let s = specs();
        let set = ParamSet::defaults(&s);
        assert_eq!(set.float(&s, "squigginess"), 81.0);
        assert_eq!(set.int(&s, "seed"), 3);
        assert_eq!(set.choice::<TestBasis>(&s, "basis"), TestBasis::Value);
        assert_eq!(set.choice_index(&s, "basis"), 1);
        assert_eq!(set.color(&s, "tint"), Vec3::ONE);
        assert_eq!(ParamSet::default().float(&s, "squigginess"), 81.0, "unset reads the default");
    }

    #[test]
    fn checks_reject_nan_and_wrong_kinds_and_report_out_of_range() {
        let s = specs();
        assert!(matches!(s[0].check(&ParamValue::Float(f32::NAN)), Err(ParamError::NotFinite { .. })));
        assert!(matches!(s[0].check(&ParamValue::Float(f32::INFINITY)), Err(ParamError::NotFinite { .. })));
        assert!(matches!(s[0].check(&ParamValue::Bool(true)), Err(ParamError::WrongKind { .. })));
        assert_eq!(s[0].check(&ParamValue::Float(0.3)), Ok(None));
        let note = s[0].check(&ParamValue::Float(1.1)).unwrap().unwrap();
        assert!(note.contains("outside the suggested range"), "{note}");
        assert!(s[2].check(&ParamValue::Choice(7)).unwrap_err().to_string().contains("gradient, value"));
        assert!(s[3].check(&ParamValue::Color(Vec3::new(f32::NAN, 0.0, 0.0))).is_err());
    }

    #[test]
    fn unit_positions_round_trip() {
        let s = specs();
        let v = ParamValue::Float(0.25);
        assert_eq!(s[0].to_unit(&v), Some(0.25));
        assert_eq!(s[0].from_unit(0.25), Some(v));
        assert_eq!(s[1].from_unit(0.5), Some(ParamValue::Int(500)));
        assert_eq!(s[2].to_unit(&ParamValue::Choice(0)), None);
    }

    #[test]
    fn numbers_have_hard_limits_that_checks_and_draws_respect() {
        let size = ParamSpec::float("size", "Size", "", 0.5, (0.05, 2.0));
        assert_eq!(size.limits, (0.0005, f32::INFINITY), "a magnitude stays positive");
        let slope = ParamSpec::float("slope", "Slope", "", 0.0, (-1.0, 3.0));
        assert_eq!(slope.limits, (f32::NEG_INFINITY, f32::INFINITY));
        let blend = ParamSpec::float("blend", "Blend", "", 1.0, (0.0, 1.0)).limited(0.0, 1.0);
        let err = blend.check(&ParamValue::Float(-0.054)).unwrap_err();
        assert_eq!(err.to_string(), "blend must be from 0 to 1");
        assert!(size.check(&ParamValue::Float(-1.0)).unwrap_err().to_string().contains("at least 0.0005"));
        // Outside the suggested range but inside the limits: a note.
        assert!(size.check(&ParamValue::Float(3.0)).unwrap().is_some());
        assert_eq!(blend.clamp(ParamValue::Float(1.7)), ParamValue::Float(1.0));
        assert_eq!(blend.from_unit(-0.3), Some(ParamValue::Float(0.0)));
        let count = ParamSpec::int("count", "Count", "", 4, (1, 8)).limited(1.0, 16.0);
        assert_eq!(count.clamp(ParamValue::Int(40)), ParamValue::Int(16));
        let levels = ParamSpec::levels("levels", "Levels", "", [0.1, 0.2, 0.8, 0.9]);
        assert_eq!(levels.clamp(ParamValue::Levels([0.5, -1.0, 2.0, 0.2])), ParamValue::Levels([0.0, 0.2, 0.5, 1.0]));
        let mut rng = crate::hash::SplitMix64::new(9);
        for _ in 0..1000 {
            let ParamValue::Float(v) = blend.random(&mut rng, 1.0) else { panic!() };
            assert!((0.0..=1.0).contains(&v), "randomize beyond the range stays inside the limits: {v}");
        }
    }

    #[test]
    fn every_shipped_number_has_limits_around_its_range_and_default() {
        for t in crate::texture::registry() {
            for s in t.params() {
                let (lo, hi) = s.limits;
                assert!(lo <= hi, "{}.{}", t.id(), s.id);
                if let Some((a, b)) = s.range {
                    assert!(lo <= a && b <= hi, "{}.{}: range {a}..{b} outside limits {lo}..{hi}", t.id(), s.id);
                }
                assert_eq!(s.check(&s.default), Ok(None), "{}.{} default", t.id(), s.id);
            }
        }
    }

    #[test]
    fn a_parameter_gated_by_a_choice_says_why_it_is_inactive() {
        let specs = vec![
            ParamSpec::choice("mapping", "Mapping", "", TestMapping::Levels),
            ParamSpec::color("color", "Color", "", Vec3::ONE)
                .only_when(handle::Choose::new("mapping"), &[TestMapping::Levels]),
        ];
        let mut p = ParamSet::defaults(&specs);
        assert_eq!(specs[1].inactive_reason(&p, &specs), None);
        p.set("mapping", ParamValue::of_choice(TestMapping::Spline));
        assert_eq!(
            specs[1].inactive_reason(&p, &specs).as_deref(),
            Some("Used only when Mapping is levels; it is spline now")
        );
        assert_eq!(specs[0].inactive_reason(&p, &specs), None);
    }

    #[test]
    fn a_parameter_gated_by_a_count_says_why_it_is_inactive() {
        let specs = vec![
            ParamSpec::int("storms", "Storms", "", 0, (0, 4)),
            ParamSpec::float("size", "Storm size", "", 0.1, (0.0, 1.0))
                .only_when_number(handle::Int::new("storms"), true),
            ParamSpec::color("plain", "Plain color", "", Vec3::ONE).only_when_number(handle::Int::new("storms"), false),
        ];
        let mut p = ParamSet::defaults(&specs);
        assert_eq!(
            specs[1].inactive_reason(&p, &specs).as_deref(),
            Some("Used only when Storms is above 0; it is 0 now")
        );
        assert_eq!(specs[2].inactive_reason(&p, &specs), None);
        p.set("storms", ParamValue::Int(2));
        assert_eq!(specs[1].inactive_reason(&p, &specs), None);
        assert_eq!(specs[2].inactive_reason(&p, &specs).as_deref(), Some("Used only when Storms is 0; it is 2 now"));
    }
}
