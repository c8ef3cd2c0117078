//! Choice parameters as Rust enums.
//!
//! A choice parameter (a noise basis, a joint shape, a projection) is stored
//! in presets by name and in a [`ParamSet`](crate::ParamSet) by index. The
//! [`choice!`] macro declares the enum and its names in one list, so the
//! names, their order and the variants cannot drift apart;
//! [`ParamSpec::choice`](crate::param::ParamSpec::choice) builds the parameter from
//! the enum and [`ParamSet::choice`](crate::ParamSet::choice) reads it back as
//! the enum. Code then `match`es on variants, and a new variant is a compile
//! error wherever it is not handled.

/// The options of a choice parameter, as an enum.
///
/// Implemented by texcore's `choice!` macro; the variants, in order, are the
/// options, and [`Choice::NAMES`] their names in presets and `--set`.
///
/// ```
/// use texcore::{Choice, ParamSet, Ramp, find_texture};
/// let specs = find_texture("noise_color").unwrap().params();
/// let params = ParamSet::defaults(specs);
/// assert_eq!(params.choice::<Ramp>(specs, "ramp"), Ramp::Smooth);
/// assert_eq!(Ramp::from_name("linear"), Some(Ramp::Linear));
/// assert_eq!(Ramp::Linear.name(), "linear");
/// ```
pub trait Choice: Copy + Eq + std::fmt::Debug + Send + Sync + 'static {
    /// Every option, in the order of [`Choice::NAMES`].
    const ALL: &'static [Self];
    /// The options' names, as presets and the command line spell them.
    const NAMES: &'static [&'static str];

    /// The option's position in [`Choice::ALL`], which a parameter set stores.
    fn index(self) -> usize;

    /// The option's name.
    fn name(self) -> &'static str {
        Self::NAMES[self.index()]
    }

    /// The option at `index`, if there is one.
    fn from_index(index: usize) -> Option<Self> {
        Self::ALL.get(index).copied()
    }

    /// The option named `name`, if there is one.
    fn from_name(name: &str) -> Option<Self> {
        Self::NAMES.iter().position(|&n| n == name).map(|i| Self::ALL[i])
    }
}

/// Declares a fieldless enum whose variants are the options of a choice
/// parameter, each with its name, and implements [`Choice`] for it.
///
/// ```ignore
/// choice! {
///     /// How a flat pattern is laid on the shape.
///     pub enum Projection {
///         /// The plane facing each point.
///         Box = "box",
///         /// Onto XY.
///         Xy = "xy",
///     }
/// }
/// ```
macro_rules! choice {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident {
            $( $(#[$variant_meta:meta])* $variant:ident = $label:literal ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        $vis enum $name {
            $( $(#[$variant_meta])* $variant ),+
        }

        impl $crate::choice::Choice for $name {
            const ALL: &'static [Self] = &[$(Self::$variant),+];
            const NAMES: &'static [&'static str] = &[$($label),+];

            fn index(self) -> usize {
                self as usize
            }
        }
    };
}
pub(crate) use choice;

#[cfg(test)]
mod tests {
    use super::Choice;
    use crate::mapping::Ramp;
    use crate::picture::Wrap;

    fn round_trips<C: Choice>() {
        assert_eq!(C::ALL.len(), C::NAMES.len());
        for (i, &option) in C::ALL.iter().enumerate() {
            assert_eq!(option.index(), i);
            assert_eq!(C::from_index(i), Some(option));
            assert_eq!(C::from_name(option.name()), Some(option));
        }
        assert_eq!(C::from_index(C::ALL.len()), None);
        assert_eq!(C::from_name(""), None);
    }

    #[test]
    fn names_indices_and_variants_round_trip() {
        round_trips::<Ramp>();
        round_trips::<Wrap>();
        assert_eq!(Ramp::NAMES, ["smooth", "linear"]);
        assert_eq!(Wrap::from_name("clamp"), Some(Wrap::Clamp));
        assert_eq!(Wrap::from_name("Clamp"), None, "names are exact");
    }
}
