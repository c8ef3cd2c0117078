//! Keyframed parameters: a float, color or levels parameter that changes
//! with time through keys (time → value), as the chapter animates a bevel
//! "morphing its shape" by changing its slopes over time, or fades a
//! texture in. Between two keys the value moves linearly or smoothly (an
//! ease in and out, which never leaves the range of the two keys, so hard
//! limits hold); before the first key and after the last it stays put.
//!
//! ```
//! use texcore::keys::{Interpolation, Keys};
//! use texcore::ParamValue;
//! let keys = Keys::new(
//!     Interpolation::Linear,
//!     vec![(0.0, ParamValue::Float(1.0)), (2.0, ParamValue::Float(-1.0))],
//! )
//! .unwrap();
//! assert_eq!(keys.at(1.0), ParamValue::Float(0.0));
//! assert_eq!(keys.at(5.0), ParamValue::Float(-1.0));
//! ```

use crate::param::{ParamKind, ParamValue};

/// How a keyed value moves between two keys.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Interpolation {
    /// At a constant rate.
    #[default]
    Linear,
    /// Easing out of one key and into the next (smoothstep): no jump in
    /// the rate of change at a key, and no overshoot.
    Smooth,
}

impl Interpolation {
    /// Every interpolation, for menus and presets.
    pub const ALL: [Interpolation; 2] = [Interpolation::Linear, Interpolation::Smooth];

    /// Its name in presets.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Interpolation::Linear => "linear",
            Interpolation::Smooth => "smooth",
        }
    }

    /// The interpolation called `name`.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|i| i.name() == name)
    }
}

/// Whether parameters of `kind` can carry keys (numbers that blend).
#[must_use]
pub fn keyable(kind: ParamKind) -> bool {
    matches!(kind, ParamKind::Float | ParamKind::Color | ParamKind::Levels)
}

/// Keys two times closer than this are the same key.
pub const SAME_TIME: f32 = 1e-4;

/// Why (time, value) pairs make no [`Keys`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum KeysError {
    /// No keys at all.
    #[error("keys need at least one key")]
    NoKeys,
    /// A NaN or infinite time.
    #[error("key time {time} is not a finite number of seconds")]
    TimeNotFinite {
        /// The time.
        time: f32,
    },
    /// Values of different kinds.
    #[error("keys of one parameter hold values of one kind")]
    MixedKinds,
    /// Values that cannot move between keys (choices, switches, files).
    #[error("only numbers, colors and levels can be keyed")]
    NotKeyable,
    /// Two keys closer than [`SAME_TIME`].
    #[error("two keys at {time} s")]
    SameTime {
        /// The earlier key's time.
        time: f32,
    },
}

/// A parameter's keys, in time order.
#[derive(Clone, Debug, PartialEq)]
pub struct Keys {
    /// How values move between keys.
    pub interpolation: Interpolation,
    keys: Vec<(f32, ParamValue)>,
}

impl Keys {
    /// Keys from (time, value) pairs in any order.
    ///
    /// # Errors
    /// When there are none, a time is not finite, two keys share a time,
    /// or the values are not all floats, all colors or all levels.
    pub fn new(interpolation: Interpolation, mut keys: Vec<(f32, ParamValue)>) -> Result<Self, KeysError> {
        let Some((_, first)) = keys.first() else { return Err(KeysError::NoKeys) };
        let kind = std::mem::discriminant(first);
        for &(time, ref value) in &keys {
            if !time.is_finite() {
                return Err(KeysError::TimeNotFinite { time });
            }
            if std::mem::discriminant(value) != kind {
                return Err(KeysError::MixedKinds);
            }
            if !matches!(value, ParamValue::Float(_) | ParamValue::Color(_) | ParamValue::Levels(_)) {
                return Err(KeysError::NotKeyable);
            }
        }
        keys.sort_by(|a, b| a.0.total_cmp(&b.0));
        if let Some(w) = keys.windows(2).find(|w| w[1].0 - w[0].0 < SAME_TIME) {
            return Err(KeysError::SameTime { time: w[0].0 });
        }
        Ok(Self { interpolation, keys })
    }

    /// The keys, (time in seconds, value), in time order.
    #[must_use]
    pub fn keys(&self) -> &[(f32, ParamValue)] {
        &self.keys
    }

    /// The value at `time`.
    #[must_use]
    pub fn at(&self, time: f32) -> ParamValue {
        let after = self.keys.partition_point(|(t, _)| *t <= time);
        match (after.checked_sub(1).map(|i| &self.keys[i]), self.keys.get(after)) {
            (Some((t0, a)), Some((t1, b))) => {
                let s = ((time - t0) / (t1 - t0)).clamp(0.0, 1.0);
                let s = match self.interpolation {
                    Interpolation::Linear => s,
                    Interpolation::Smooth => s * s * (3.0 - 2.0 * s),
                };
                blend(a, b, s)
            }
            (Some((_, a)), None) => a.clone(),
            (None, Some((_, b))) => b.clone(),
            (None, None) => unreachable!("keys are never empty"),
        }
    }

    /// Sets the key at `time` (replacing one within [`SAME_TIME`]) to
    /// `value`; a value of another kind than the keys' is ignored.
    pub fn insert(&mut self, time: f32, value: ParamValue) {
        if !time.is_finite() || std::mem::discriminant(&value) != std::mem::discriminant(&self.keys[0].1) {
            return;
        }
        match self.keys.iter_mut().find(|(t, _)| (*t - time).abs() < SAME_TIME) {
            Some(key) => key.1 = value,
            None => {
                let at = self.keys.partition_point(|(t, _)| *t < time);
                self.keys.insert(at, (time, value));
            }
        }
    }

    /// Removes the key at `time` (within [`SAME_TIME`]); returns the keys
    /// left, or None when that was the last one.
    #[must_use]
    pub fn without(mut self, time: f32) -> Option<Self> {
        self.keys.retain(|(t, _)| (*t - time).abs() >= SAME_TIME);
        (!self.keys.is_empty()).then_some(self)
    }

    /// Whether a key sits at `time`.
    #[must_use]
    pub fn has_key_at(&self, time: f32) -> bool {
        self.keys.iter().any(|(t, _)| (*t - time).abs() < SAME_TIME)
    }

    /// The time of the last key before `time`, if any.
    #[must_use]
    pub fn previous(&self, time: f32) -> Option<f32> {
        self.keys.iter().rev().map(|(t, _)| *t).find(|t| *t < time - SAME_TIME)
    }

    /// The time of the first key after `time`, if any.
    #[must_use]
    pub fn next(&self, time: f32) -> Option<f32> {
        self.keys.iter().map(|(t, _)| *t).find(|t| *t > time + SAME_TIME)
    }
}

/// `a` moved fraction `s` of the way to `b` (values of one kind).
fn blend(a: &ParamValue, b: &ParamValue, s: f32) -> ParamValue {
    match (a, b) {
        (ParamValue::Float(x), ParamValue::Float(y)) => ParamValue::Float(x + (y - x) * s),
        (ParamValue::Color(x), ParamValue::Color(y)) => ParamValue::Color(x.lerp(*y, s)),
        (ParamValue::Levels(x), ParamValue::Levels(y)) => {
            let mut l = [0.0; 4];
            for (i, v) in l.iter_mut().enumerate() {
                *v = x[i] + (y[i] - x[i]) * s;
            }
            ParamValue::Levels(l)
        }
        _ => a.clone(),
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;

    fn float(v: &ParamValue) -> f32 {
        match v {
            ParamValue::Float(x) => *x,
            _ => panic!("{v:?}"),
        }
    }

    #[test]
    fn values_pass_through_their_keys_and_hold_beyond_them() {
        let keys = [(1.0, 2.0), (3.0, -2.0), (4.0, 5.0)].map(|(t, v)| (t, ParamValue::Float(v)));
        for interpolation in Interpolation::ALL {
            let k = Keys::new(interpolation, keys.to_vec()).unwrap();
            for (t, v) in &keys {
                assert_eq!(k.at(*t), *v, "{interpolation:?} at its key {t}");
            }
            assert_eq!(float(&k.at(-10.0)), 2.0, "before the first key");
            assert_eq!(float(&k.at(10.0)), 5.0, "after the last");
            // Between keys: inside their range (no overshoot).
            for i in 0..=100 {
                let t = 1.0 + i as f32 * 0.03;
                let v = float(&k.at(t));
                assert!((-2.0..=5.0).contains(&v), "{interpolation:?} {t}: {v}");
            }
        }
        let linear = Keys::new(Interpolation::Linear, keys.to_vec()).unwrap();
        assert_eq!(float(&linear.at(2.0)), 0.0, "half way from 2 to −2");
        let smooth = Keys::new(Interpolation::Smooth, keys.to_vec()).unwrap();
        assert_eq!(float(&smooth.at(2.0)), 0.0, "smoothstep is ½ half way");
        assert!(float(&smooth.at(1.2)) > float(&linear.at(1.2)), "eases out of the first key");
        // Smooth keys have no jump in the rate of change at a key: the
        // slope on both sides of t = 3 is 0 (finite differences).
        let h = 1e-3;
        let left = (float(&smooth.at(3.0)) - float(&smooth.at(3.0 - h))) / h;
        let right = (float(&smooth.at(3.0 + h)) - float(&smooth.at(3.0))) / h;
        assert!(left.abs() < 0.05 && right.abs() < 0.05, "slopes {left} and {right}");
    }

    #[test]
    fn colors_and_levels_blend_and_bad_keys_are_refused() {
        let colors = Keys::new(
            Interpolation::Linear,
            vec![(0.0, ParamValue::Color(Vec3::ZERO)), (1.0, ParamValue::Color(Vec3::new(1.0, 0.5, 0.0)))],
        )
        .unwrap();
        assert_eq!(colors.at(0.5), ParamValue::Color(Vec3::new(0.5, 0.25, 0.0)));
        let levels = Keys::new(
            Interpolation::Linear,
            vec![(0.0, ParamValue::Levels([0.0, 0.2, 0.4, 0.6])), (2.0, ParamValue::Levels([0.2, 0.4, 0.6, 1.0]))],
        )
        .unwrap();
        let ParamValue::Levels(mid) = levels.at(1.0) else { panic!("levels") };
        for (got, want) in mid.iter().zip([0.1, 0.3, 0.5, 0.8]) {
            assert!((got - want).abs() < 1e-6, "{mid:?}");
        }
        let refused = |keys: Vec<(f32, ParamValue)>| Keys::new(Interpolation::Linear, keys).err();
        assert_eq!(refused(vec![]), Some(KeysError::NoKeys));
        assert!(matches!(
            refused(vec![(f32::NAN, ParamValue::Float(0.0))]),
            Some(KeysError::TimeNotFinite { time }) if time.is_nan()
        ));
        let mixed = vec![(0.0, ParamValue::Float(0.0)), (1.0, ParamValue::Color(Vec3::ONE))];
        assert_eq!(refused(mixed), Some(KeysError::MixedKinds));
        let twice = vec![(1.0, ParamValue::Float(0.0)), (1.0, ParamValue::Float(1.0))];
        assert_eq!(refused(twice), Some(KeysError::SameTime { time: 1.0 }));
        assert_eq!(refused(vec![(0.0, ParamValue::Bool(true))]), Some(KeysError::NotKeyable));
        assert_eq!(KeysError::SameTime { time: 1.0 }.to_string(), "two keys at 1 s");
    }

    #[test]
    fn keys_are_set_replaced_removed_and_stepped_through() {
        let mut k = Keys::new(Interpolation::Linear, vec![(2.0, ParamValue::Float(0.0))]).unwrap();
        k.insert(0.0, ParamValue::Float(1.0));
        k.insert(2.00001, ParamValue::Float(3.0));
        k.insert(1.0, ParamValue::Bool(true));
        assert_eq!(k.keys(), [(0.0, ParamValue::Float(1.0)), (2.0, ParamValue::Float(3.0))]);
        assert_eq!((k.previous(2.0), k.next(0.0), k.next(2.0)), (Some(0.0), Some(2.0), None));
        assert!(k.has_key_at(2.0) && !k.has_key_at(1.0));
        let k = k.without(2.0).unwrap();
        assert_eq!(k.keys().len(), 1);
        assert!(k.without(0.0).is_none());
    }
}
