//! The Hermite blending functions of the chapter (Fig. 6.5): the unique
//! cubic with F(0), F(1), F'(0), F'(1) given is
//! F(0)·P1 + F(1)·P4 + F'(0)·R1 + F'(1)·R4.

/// P1(t) = 2t³ − 3t² + 1: weight of the start value.
#[must_use]
pub fn p1(t: f32) -> f32 {
    2.0 * t * t * t - 3.0 * t * t + 1.0
}

/// P4(t) = −2t³ + 3t²: weight of the end value.
#[must_use]
pub fn p4(t: f32) -> f32 {
    -2.0 * t * t * t + 3.0 * t * t
}

/// R1(t) = t³ − 2t² + t: weight of the start slope.
#[must_use]
pub fn r1(t: f32) -> f32 {
    t * t * t - 2.0 * t * t + t
}

/// R4(t) = t³ − t²: weight of the end slope.
#[must_use]
pub fn r4(t: f32) -> f32 {
    t * t * t - t * t
}

/// P1'(t) = 6t² − 6t.
#[must_use]
pub fn dp1(t: f32) -> f32 {
    6.0 * t * t - 6.0 * t
}

/// P4'(t) = −6t² + 6t.
#[must_use]
pub fn dp4(t: f32) -> f32 {
    -6.0 * t * t + 6.0 * t
}

/// R1'(t) = 3t² − 4t + 1.
#[must_use]
pub fn dr1(t: f32) -> f32 {
    3.0 * t * t - 4.0 * t + 1.0
}

/// R4'(t) = 3t² − 2t.
#[must_use]
pub fn dr4(t: f32) -> f32 {
    3.0 * t * t - 2.0 * t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identities_and_end_conditions() {
        for i in 0..=100 {
            let t = i as f32 / 100.0;
            assert!((p1(t) + p4(t) - 1.0).abs() < 1e-6, "P1 + P4 = 1 at {t}");
            assert!((dp1(t) + dp4(t)).abs() < 1e-5);
            for (f, df) in [(p1 as fn(f32) -> f32, dp1 as fn(f32) -> f32), (p4, dp4), (r1, dr1), (r4, dr4)] {
                let h = 1e-3;
                let fd = (f(t + h) - f(t - h)) / (2.0 * h);
                assert!((fd - df(t)).abs() < 1e-3);
            }
        }
        // Values and slopes at 0 and 1: each function owns one of the four.
        let at = |f: fn(f32) -> f32, df: fn(f32) -> f32| [f(0.0), f(1.0), df(0.0), df(1.0)];
        assert_eq!(at(p1, dp1), [1.0, 0.0, 0.0, 0.0]);
        assert_eq!(at(p4, dp4), [0.0, 1.0, 0.0, 0.0]);
        assert_eq!(at(r1, dr1), [0.0, 0.0, 1.0, 0.0]);
        assert_eq!(at(r4, dr4), [0.0, 0.0, 0.0, 1.0]);
    }
}
