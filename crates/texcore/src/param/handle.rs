//! Typed handles to a texture's parameters. A texture names each of its
//! parameters once, as a constant handle; the same handle declares the
//! parameter's spec and reads its value back. So an id cannot be misspelt
//! in one place and not the other, and a float cannot be declared and
//! then read as a choice: the handle's type fixes both the spec's kind and
//! the value it reads.
//!
//! ```
//! use texcore::handle::Float;
//! use texcore::{ParamSet, ParamValue};
//!
//! const TURBULENCE: Float = Float::new("turbulence");
//! let specs = [TURBULENCE.spec("Turbulence", "How far the noise bends the veins", 1.5, (0.0, 4.0))];
//! let mut params = ParamSet::defaults(&specs);
//! assert_eq!(params.read(&specs, TURBULENCE), 1.5);
//! params.set(TURBULENCE.id(), ParamValue::Float(2.0));
//! assert_eq!(params.read(&specs, TURBULENCE), 2.0);
//! ```

use std::marker::PhantomData;

use glam::Vec3;

use super::{ParamSet, ParamSpec};
use crate::choice::Choice;
use crate::mapping::ColorSpline;

/// A handle to one parameter: its id, and how its value is read.
pub trait Handle: Copy {
    /// What reading the parameter gives.
    type Value;

    /// The parameter's id, as presets and `--set` spell it.
    fn id(self) -> &'static str;

    /// The parameter's value in `params`, declared in `specs`.
    fn read(self, params: &ParamSet, specs: &[ParamSpec]) -> Self::Value;
}

/// A handle to a number (a float or an integer), which other parameters
/// can be relevant only while it is positive
/// ([`ParamSpec::only_when_number`]).
pub trait Number: Handle {}

/// Declares a handle type whose spec takes a default of `$default` and
/// which reads a `$value` through `ParamSet::$read`.
macro_rules! handle {
    ($(#[$meta:meta])* $name:ident, $value:ty, $read:ident) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub struct $name(&'static str);

        impl $name {
            /// The handle of the parameter `id`.
            #[must_use]
            pub const fn new(id: &'static str) -> Self {
                Self(id)
            }

            /// The parameter's id.
            #[must_use]
            pub const fn id(self) -> &'static str {
                self.0
            }
        }

        impl Handle for $name {
            type Value = $value;

            fn id(self) -> &'static str {
                self.0
            }

            fn read(self, params: &ParamSet, specs: &[ParamSpec]) -> $value {
                params.$read(specs, self.0)
            }
        }
    };
}

handle!(
    /// A float parameter, read after its spec's remap.
    Float,
    f32,
    float
);
handle!(
    /// An integer parameter.
    Int,
    i64,
    int
);
handle!(
    /// An on/off parameter.
    Flag,
    bool,
    bool
);
handle!(
    /// A color parameter, linear RGB.
    Rgb,
    Vec3,
    color
);
handle!(
    /// A color spline parameter.
    Spline,
    ColorSpline,
    spline
);
handle!(
    /// Four transition levels, as fractions of the surface.
    Levels,
    [f32; 4],
    levels
);
handle!(
    /// A file parameter: a path, empty when none is chosen.
    File,
    String,
    file
);

impl Number for Float {}
impl Number for Int {}

impl Float {
    /// The spec of this float, with a suggested range ([`ParamSpec::float`]).
    #[must_use]
    pub fn spec(self, label: &'static str, doc: &'static str, default: f32, range: (f32, f32)) -> ParamSpec {
        ParamSpec::float(self.0, label, doc, default, range)
    }
}

impl Int {
    /// The spec of this integer, with a suggested range ([`ParamSpec::int`]).
    #[must_use]
    pub fn spec(self, label: &'static str, doc: &'static str, default: i64, range: (i64, i64)) -> ParamSpec {
        ParamSpec::int(self.0, label, doc, default, range)
    }
}

impl Flag {
    /// The spec of this switch ([`ParamSpec::bool`]).
    #[must_use]
    pub fn spec(self, label: &'static str, doc: &'static str, default: bool) -> ParamSpec {
        ParamSpec::bool(self.0, label, doc, default)
    }
}

impl Rgb {
    /// The spec of this color ([`ParamSpec::color`]).
    #[must_use]
    pub fn spec(self, label: &'static str, doc: &'static str, default: Vec3) -> ParamSpec {
        ParamSpec::color(self.0, label, doc, default)
    }
}

impl Spline {
    /// The spec of this spline ([`ParamSpec::spline`]).
    #[must_use]
    pub fn spec(self, label: &'static str, doc: &'static str, default: ColorSpline) -> ParamSpec {
        ParamSpec::spline(self.0, label, doc, default)
    }
}

impl Levels {
    /// The spec of these levels ([`ParamSpec::levels`]).
    #[must_use]
    pub fn spec(self, label: &'static str, doc: &'static str, default: [f32; 4]) -> ParamSpec {
        ParamSpec::levels(self.0, label, doc, default)
    }
}

impl File {
    /// The spec of this file ([`ParamSpec::file`]).
    #[must_use]
    pub fn spec(self, label: &'static str, doc: &'static str) -> ParamSpec {
        ParamSpec::file(self.0, label, doc)
    }
}

/// A choice among the options of `C`, read back as `C`.
#[derive(Debug, PartialEq, Eq)]
pub struct Choose<C>(&'static str, PhantomData<C>);

// Derived Clone and Copy would ask the same of `C`; a handle is an id.
impl<C> Clone for Choose<C> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<C> Copy for Choose<C> {}

impl<C: Choice> Choose<C> {
    /// The handle of the choice `id`.
    #[must_use]
    pub const fn new(id: &'static str) -> Self {
        Self(id, PhantomData)
    }

    /// The parameter's id.
    #[must_use]
    pub const fn id(self) -> &'static str {
        self.0
    }

    /// The spec of this choice ([`ParamSpec::choice`]).
    #[must_use]
    pub fn spec(self, label: &'static str, doc: &'static str, default: C) -> ParamSpec {
        ParamSpec::choice(self.0, label, doc, default)
    }
}

impl<C: Choice> Handle for Choose<C> {
    type Value = C;

    fn id(self) -> &'static str {
        self.0
    }

    fn read(self, params: &ParamSet, specs: &[ParamSpec]) -> C {
        params.choice::<C>(specs, self.0)
    }
}

impl ParamSet {
    /// The value of the parameter `handle` names, declared in `specs`: what
    /// a texture's `prepare` reads.
    #[must_use]
    pub fn read<H: Handle>(&self, specs: &[ParamSpec], handle: H) -> H::Value {
        handle.read(self, specs)
    }
}
