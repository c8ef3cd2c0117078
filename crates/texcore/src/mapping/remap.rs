//! The chapter's parameter remapping: the user works on a friendly range
//! (usually 0 to 1) and the texture sees its internal range [L, H].

/// A linear map from the user's value x to L + x(H − L).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Remap {
    /// Internal value at user value 0.
    pub low: f32,
    /// Internal value at user value 1.
    pub high: f32,
}

impl Remap {
    /// The remap taking 0 to `low` and 1 to `high`.
    #[must_use]
    pub const fn new(low: f32, high: f32) -> Self {
        Self { low, high }
    }

    /// The internal value of user value `x`: L + x(H − L). Values outside
    /// [0, 1] extrapolate, as the chapter allows (users try −0.2 and 1.1).
    ///
    /// ```
    /// let squigginess = texcore::Remap::new(55.0, 107.0);
    /// assert_eq!(squigginess.apply(0.5), 81.0);
    /// ```
    #[must_use]
    pub fn apply(&self, x: f32) -> f32 {
        self.low + x * (self.high - self.low)
    }

    /// The user value of internal value `y` (the inverse of [`Remap::apply`]);
    /// a degenerate range (L = H) maps everything to 0.
    #[must_use]
    pub fn invert(&self, y: f32) -> f32 {
        let span = self.high - self.low;
        if span == 0.0 { 0.0 } else { (y - self.low) / span }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn knots_and_round_trip() {
        let r = Remap::new(55.0, 107.0);
        assert_eq!(r.apply(0.0), 55.0);
        assert_eq!(r.apply(1.0), 107.0);
        assert!((r.apply(-0.2) - 44.6).abs() < 1e-4);
        for i in -10..=20 {
            let x = i as f32 / 10.0;
            assert!((r.invert(r.apply(x)) - x).abs() < 1e-5);
        }
        assert_eq!(Remap::new(2.0, 2.0).invert(5.0), 0.0);
    }
}
