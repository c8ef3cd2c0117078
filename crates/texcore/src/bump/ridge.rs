//! Ridge profiles: the chapter's four-parameter bevel (ridge width, plateau
//! width, bottom and top slope) as a height and slope at a distance from an
//! edge, exactly as DESIGN.md corrects it.
//!
//! Heights run from 0 (the seam floor) to 1 (the tile top). The seam is
//! centred on the edge: its `ridge_width` is the whole seam, so each side
//! gets half; the plateau is a flat band of `plateau_width` at the seam
//! centre. With d the distance from the edge and t = (d − p/2)/(w/2 − p/2)
//! running from the low side (0) to the high side (1) of the bevel,
//! h(t) = P4(t) + s_b R1(t) + s_t R4(t): h(0) = 0, h(1) = 1, h'(0) = s_b,
//! h'(1) = s_t.
//!
//! Two slips of the printed text are corrected: it writes P1 for P4, and
//! its t = 1 − (d − plateau)/(ridge − plateau) runs from the high side, which
//! with P1 gives the right heights but attaches s_b to the top and flips the
//! sign of both slopes.

use super::hermite::{dp4, dr1, dr4, p4, r1, r4};

/// A bevel shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RidgeProfile {
    /// Width of the whole seam, both sides of the edge (world units).
    pub ridge_width: f32,
    /// Width of the flat floor at the seam centre; must be narrower than the
    /// ridge (it is clamped to 99% of it).
    pub plateau_width: f32,
    /// Slope of the height curve where it leaves the floor (in units of
    /// rise over the bevel's run).
    pub bottom_slope: f32,
    /// Slope where it meets the tile top.
    pub top_slope: f32,
}

impl Default for RidgeProfile {
    fn default() -> Self {
        Self::BEVEL
    }
}

impl RidgeProfile {
    /// The floor Fig. 6.4's first four shapes have.
    pub const FIGURE_PLATEAU: f32 = 0.03;

    /// Fig. 6.4, row 1: slopes 1 and 1 with a plateau, the classic
    /// straight-line bevel.
    pub const BEVEL: Self =
        Self { ridge_width: 0.1, plateau_width: Self::FIGURE_PLATEAU, bottom_slope: 1.0, top_slope: 1.0 };
    /// Row 2: slopes 0 and 0 with a plateau, a soft bevel that blends into
    /// floor and top.
    pub const SOFT: Self = Self { bottom_slope: 0.0, top_slope: 0.0, ..Self::BEVEL };
    /// Row 3: slopes 0 and 1 with a plateau, a cove that leaves the floor
    /// gently and meets the top at an edge.
    pub const COVE: Self = Self { bottom_slope: 0.0, top_slope: 1.0, ..Self::BEVEL };
    /// Row 4: slopes −1 and −1 with a plateau: the curve dips below the
    /// floor and overshoots the top, a lipped rim.
    pub const LIPPED: Self = Self { bottom_slope: -1.0, top_slope: -1.0, ..Self::BEVEL };
    /// Row 5: slopes 0 and 0 without a plateau, a smooth S step.
    pub const SMOOTH: Self = Self { plateau_width: 0.0, ..Self::SOFT };
    /// Not in the figure: a mortared joint, a concave rounded depression
    /// with a flat bottom (slopes 0 and 2: h = t², a parabola).
    pub const MORTAR: Self = Self { bottom_slope: 0.0, top_slope: 2.0, ..Self::BEVEL };
    /// Not in the figure: a convex caulk bead, steep at the floor and flat
    /// on top (slopes 2 and 0: h = 2t − t²), without a floor.
    pub const BEAD: Self = Self { ridge_width: 0.1, plateau_width: 0.0, bottom_slope: 2.0, top_slope: 0.0 };

    /// Fig. 6.4's five rows, top to bottom, with their names.
    pub const FIG_6_4: [(&'static str, Self); 5] = [
        ("straight bevel", Self::BEVEL),
        ("soft bevel", Self::SOFT),
        ("cove", Self::COVE),
        ("lipped", Self::LIPPED),
        ("smooth step", Self::SMOOTH),
    ];

    /// Every named starting point: the figure's rows, then the mortar and
    /// the caulk bead.
    pub const PRESETS: [(&'static str, Self); 7] = [
        Self::FIG_6_4[0],
        Self::FIG_6_4[1],
        Self::FIG_6_4[2],
        Self::FIG_6_4[3],
        Self::FIG_6_4[4],
        ("mortar", Self::MORTAR),
        ("caulk bead", Self::BEAD),
    ];

    /// The curve alone: h(t) and h'(t) for t in [0, 1].
    #[must_use]
    pub fn curve(&self, t: f32) -> (f32, f32) {
        let (sb, st) = (self.bottom_slope, self.top_slope);
        (p4(t) + sb * r1(t) + st * r4(t), dp4(t) + sb * dr1(t) + st * dr4(t))
    }

    /// Half-widths of the seam and its plateau, sanitized.
    fn half_widths(&self) -> (f32, f32) {
        let w = if self.ridge_width.is_finite() { self.ridge_width.max(0.0) * 0.5 } else { 0.0 };
        let p = if self.plateau_width.is_finite() { self.plateau_width.max(0.0) * 0.5 } else { 0.0 };
        (w, p.min(w * 0.99))
    }

    /// Height (0 on the floor, 1 on the tile top) at distance `d` from the
    /// edge, and its slope dh/dd. Flat (slope 0) on the plateau and on the
    /// tile top.
    ///
    /// ```
    /// use texcore::RidgeProfile;
    /// let bevel = RidgeProfile { ridge_width: 0.2, plateau_width: 0.0, ..RidgeProfile::BEVEL };
    /// assert_eq!(bevel.height(0.0), (0.0, 0.0)); // on the edge: the floor
    /// let (h, slope) = bevel.height(0.05); // half-way up the 0.1 bevel
    /// assert!((h - 0.5).abs() < 1e-6 && (slope - 10.0).abs() < 1e-4);
    /// assert_eq!(bevel.height(0.3), (1.0, 0.0)); // the tile top
    /// ```
    #[must_use]
    pub fn height(&self, d: f32) -> (f32, f32) {
        let (w, p) = self.half_widths();
        let d = d.abs();
        if d >= w {
            return (1.0, 0.0);
        }
        if d <= p {
            return (0.0, 0.0);
        }
        let run = w - p;
        let (h, dh) = self.curve((d - p) / run);
        (h, dh / run)
    }
}

impl RidgeProfile {
    /// ∫₀ᵈ h: the area under the height from the edge out to distance `d`
    /// (d ≥ 0), in closed form (the Hermite cubic integrates exactly).
    #[must_use]
    pub fn integral(&self, d: f32) -> f32 {
        let (w, p) = self.half_widths();
        let d = d.max(0.0);
        if d <= p {
            return 0.0;
        }
        let run = w - p;
        let (sb, st) = (self.bottom_slope, self.top_slope);
        // ∫₀ᵗ P4, R1, R4.
        let area = |t: f32| {
            let (t2, t3, t4) = (t * t, t * t * t, t * t * t * t);
            (t3 - 0.5 * t4) + sb * (0.25 * t4 - 2.0 / 3.0 * t3 + 0.5 * t2) + st * (0.25 * t4 - t3 / 3.0)
        };
        if d >= w { run * area(1.0) + (d - w) } else { run * area((d - p) / run) }
    }

    /// The height averaged over a window `width` wide centred at distance
    /// `d` from the edge (the window may reach across the edge into the
    /// neighbour's seam, which mirrors this one), and that average's slope
    /// with `d`: the ridge as a pixel `width` across sees it. A zero width
    /// gives [`RidgeProfile::height`].
    ///
    /// ```
    /// use texcore::RidgeProfile;
    /// let bevel = RidgeProfile { ridge_width: 0.2, plateau_width: 0.0, ..RidgeProfile::BEVEL };
    /// assert_eq!(bevel.filtered(0.05, 0.0), bevel.height(0.05));
    /// // A window over the whole seam sees its mean: half joint, half top.
    /// let (h, _) = bevel.filtered(0.0, 0.4);
    /// assert!((h - 0.75).abs() < 1e-5, "{h}");
    /// ```
    #[must_use]
    pub fn filtered(&self, d: f32, width: f32) -> (f32, f32) {
        if width.is_nan() || width <= 0.0 {
            return self.height(d);
        }
        let (a, b) = (d - 0.5 * width, d + 0.5 * width);
        // Most pixels of a tiled surface see only tile top or only joint
        // floor, where the height is constant.
        let (w, p) = self.half_widths();
        if a >= w || (a >= 0.0 && b <= p) {
            return self.height(d);
        }
        // h is even in the signed distance; its antiderivative is odd.
        let odd = |x: f32| self.integral(x.abs()).copysign(x);
        let mean = (odd(b) - odd(a)) / width;
        let slope = (self.height(b).0 - self.height(a).0) / width;
        (mean, slope)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_integral_and_the_filtered_height_agree_with_sums() {
        let profiles = RidgeProfile::PRESETS.map(|(_, p)| p);
        for profile in profiles.map(|p| RidgeProfile { bottom_slope: 0.7, ..p }) {
            let n = 20_000;
            let d_max = 0.2;
            let (mut sum, dx) = (0.0f64, d_max / n as f32);
            for i in 0..n {
                sum += f64::from(profile.height((i as f32 + 0.5) * dx).0 * dx);
            }
            assert!((sum as f32 - profile.integral(d_max)).abs() < 1e-5, "{profile:?}");
            // The filtered height is the mean of the heights in its window.
            for (d, width) in [(0.01, 0.03), (0.04, 0.1), (0.3, 0.02), (0.0, 0.5)] {
                let k = 4000;
                let mean = (0..k)
                    .map(|i| profile.height(d - width / 2.0 + (i as f32 + 0.5) * width / k as f32).0)
                    .sum::<f32>()
                    / k as f32;
                let (h, slope) = profile.filtered(d, width);
                assert!((h - mean).abs() < 1e-4, "{profile:?} at {d}, {width}: {h} vs {mean}");
                let e = 1e-3;
                let fd = (profile.filtered(d + e, width).0 - profile.filtered(d - e, width).0) / (2.0 * e);
                assert!((fd - slope).abs() < 2e-2 * (1.0 + slope.abs()), "slope {slope} vs {fd}");
            }
        }
    }

    #[test]
    fn straight_bevel_has_slope_exactly_one() {
        let b = RidgeProfile::BEVEL;
        for i in 0..=100 {
            let t = i as f32 / 100.0;
            let (h, dh) = b.curve(t);
            assert!((h - t).abs() < 1e-6, "h({t}) = {h}");
            assert!((dh - 1.0).abs() < 1e-5, "h'({t}) = {dh}");
        }
    }

    #[test]
    fn plateau_and_top_are_flat_and_the_ends_meet_them() {
        for (name, shape) in RidgeProfile::PRESETS {
            let (w, p) = (shape.ridge_width / 2.0, shape.plateau_width / 2.0);
            for i in 0..=20 {
                let d = p * i as f32 / 20.0;
                assert_eq!(shape.height(d), (0.0, 0.0), "{name}: plateau at {d}");
                let beyond = w + i as f32 * 0.01;
                assert_eq!(shape.height(beyond), (1.0, 0.0), "{name}: top at {beyond}");
            }
            // Continuous at both ends of the bevel.
            let eps = 1e-5;
            assert!(shape.height(p + eps).0 < 1e-3, "{name} leaves the floor at 0");
            assert!((shape.height(w - eps).0 - 1.0).abs() < 1e-3, "{name} reaches the top at 1");
        }
    }

    #[test]
    fn the_named_shapes_are_the_rows_of_figure_6_4() {
        // (bottom slope, top slope, has a plateau), top row first.
        let figure = [(1.0, 1.0, true), (0.0, 0.0, true), (0.0, 1.0, true), (-1.0, -1.0, true), (0.0, 0.0, false)];
        for ((name, shape), (sb, st, plateau)) in RidgeProfile::FIG_6_4.into_iter().zip(figure) {
            assert_eq!((shape.bottom_slope, shape.top_slope, shape.plateau_width > 0.0), (sb, st, plateau), "{name}");
            let (_, d0) = shape.curve(0.0);
            let (_, d1) = shape.curve(1.0);
            assert!((d0 - sb).abs() < 1e-6 && (d1 - st).abs() < 1e-6, "{name}: {d0}, {d1}");
            assert_eq!(shape.curve(0.0).0, 0.0);
            assert!((shape.curve(1.0).0 - 1.0).abs() < 1e-6);
        }
        // Row 4's negative slopes dip below the floor and overshoot the top.
        let lipped = RidgeProfile::LIPPED;
        assert!(lipped.curve(0.1).0 < 0.0 && lipped.curve(0.9).0 > 1.0);
        // Mortar is the parabola t², the caulk bead 2t − t².
        for i in 0..=10 {
            let t = i as f32 / 10.0;
            assert!((RidgeProfile::MORTAR.curve(t).0 - t * t).abs() < 1e-6);
            assert!((RidgeProfile::BEAD.curve(t).0 - (2.0 * t - t * t)).abs() < 1e-6);
        }
    }

    #[test]
    fn slope_is_the_derivative_of_height_in_distance() {
        for (name, shape) in RidgeProfile::PRESETS {
            let (w, p) = (shape.ridge_width / 2.0, shape.plateau_width / 2.0);
            for i in 1..50 {
                let d = p + (w - p) * i as f32 / 50.0;
                let h = 1e-5;
                let fd = (shape.height(d + h).0 - shape.height(d - h).0) / (2.0 * h);
                let (_, slope) = shape.height(d);
                assert!((fd - slope).abs() < 1e-2 * (1.0 + slope.abs()), "{name} at {d}: {fd} vs {slope}");
            }
        }
    }

    #[test]
    fn a_plateau_wider_than_the_ridge_is_clamped() {
        let odd = RidgeProfile { ridge_width: 0.1, plateau_width: 0.5, ..RidgeProfile::BEVEL };
        let (h, s) = odd.height(0.0499);
        assert!(h.is_finite() && s.is_finite());
        assert_eq!(odd.height(0.2), (1.0, 0.0));
        let nan = RidgeProfile { ridge_width: f32::NAN, ..RidgeProfile::BEVEL };
        assert_eq!(nan.height(0.0), (1.0, 0.0));
    }
}
