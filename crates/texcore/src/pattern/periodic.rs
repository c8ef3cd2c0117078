//! Figures that repeat with the tile mapping's square ([`crate::tile`]):
//! snapped to a whole number of cells per tile, each cell's random id taken
//! from its representative in the first period, so sizes, colors and
//! variation all repeat exactly and the tile's crossfade mixes the figure
//! with itself.

use glam::Vec2;

use super::{Brick, Checker, Figure, FigureSample, Hexagon, cell_hash};

/// `figure`, whose pattern repeats every `counts` cells along x and y,
/// sampled with y divided by `stretch` (hexagon rows snapped to the tile
/// are a little taller or shorter than regular ones; 1 for the others).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Periodic<F> {
    /// The snapped figure.
    pub figure: F,
    /// Cells per tile along x and y.
    pub counts: [i32; 2],
    /// Vertical scale of the figure.
    pub stretch: f32,
}

/// The cell that represents `cell` in the first period of a figure that
/// repeats every `counts` cells.
pub trait Representative {
    /// The representative of `cell`.
    fn representative(&self, cell: [i32; 2], counts: [i32; 2]) -> [i32; 2] {
        [cell[0].rem_euclid(counts[0].max(1)), cell[1].rem_euclid(counts[1].max(1))]
    }
}

impl Representative for Brick {}
impl Representative for Checker {}

impl Representative for Hexagon {
    /// Hexagon cells (i, j) are centred at i·(W, 0) + j·(W/2, W√3/2): one
    /// tile up is `counts[1]` rows up and `counts[1] / 2` cells back.
    fn representative(&self, cell: [i32; 2], counts: [i32; 2]) -> [i32; 2] {
        let rows = counts[1].max(1);
        let periods = cell[1].div_euclid(rows);
        let i = cell[0] + periods * (rows / 2);
        [i.rem_euclid(counts[0].max(1)), cell[1] - periods * rows]
    }
}

impl<F: Figure + Representative> Figure for Periodic<F> {
    fn sample(&self, p: Vec2) -> FigureSample {
        let mut s = self.figure.sample(Vec2::new(p.x, p.y / self.stretch));
        // Distance is measured in the figure's own units; its slope along
        // y scales with the stretch.
        s.to_edge.y /= self.stretch;
        let [i, j] = self.figure.representative(s.cell, self.counts);
        s.cell_id = cell_hash(i, j);
        s
    }
}

/// The whole number nearest `x` that is a multiple of `step`, at least `step`.
fn nearest_multiple(x: f32, step: i32) -> i32 {
    ((x / step as f32).round() as i32).max(1) * step
}

/// Bricks of about `width` × `height` snapped to a tile of side `tile`: a
/// whole number of bricks per course and an even number of courses (the
/// bond repeats every two).
#[must_use]
pub fn bricks(width: f32, height: f32, tile: f32) -> Periodic<Brick> {
    let counts =
        [nearest_multiple(tile / width.abs().max(1e-6), 1), nearest_multiple(tile / height.abs().max(1e-6), 2)];
    let figure = Brick { width: tile / counts[0] as f32, height: tile / counts[1] as f32 };
    Periodic { figure, counts, stretch: 1.0 }
}

/// Squares of about `size` snapped to a tile of side `tile`: an even number
/// each way, so the colors alternate across the tile's edges too.
#[must_use]
pub fn checkers(size: f32, tile: f32) -> Periodic<Checker> {
    let n = nearest_multiple(tile / size.abs().max(1e-6), 2);
    Periodic { figure: Checker { size: tile / n as f32 }, counts: [n, n], stretch: 1.0 }
}

/// Hexagons of about `size` across the flats snapped to a tile of side
/// `tile`: a multiple of 3 across (so the three colors repeat) and an even
/// number of rows, the rows stretched to fit. Of the counts near `size`,
/// the one that changes the size and the hexagons' shape least (in ratio)
/// is taken.
#[must_use]
pub fn hexagons(size: f32, tile: f32) -> Periodic<Hexagon> {
    let size = size.abs().max(1e-6);
    let guess = nearest_multiple(tile / size, 3);
    let mut best: Option<(f32, Periodic<Hexagon>)> = None;
    for across in (guess - 6..=guess + 6).step_by(3).filter(|&n| n >= 3) {
        let w = tile / across as f32;
        let row = w * 0.866_025_4;
        let even = (tile / row / 2.0).floor().max(1.0) as i32 * 2;
        for rows in [even, even + 2] {
            let stretch = tile / rows as f32 / row;
            let cost = (w / size).ln().abs() + stretch.ln().abs();
            if best.as_ref().is_none_or(|(c, _)| cost < *c) {
                best = Some((cost, Periodic { figure: Hexagon { size: w }, counts: [across, rows], stretch }));
            }
        }
    }
    best.map(|(_, h)| h).expect("at least one count is tried")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hash::SplitMix64;

    /// A periodic figure is the same one tile over, in x and in y.
    fn repeats<F: Figure + Representative>(f: &Periodic<F>, tile: f32) {
        let mut rng = SplitMix64::new(7);
        for _ in 0..4000 {
            let p = Vec2::new(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0));
            let a = f.sample(p);
            for shift in [Vec2::new(tile, 0.0), Vec2::new(0.0, tile), Vec2::new(-tile, 2.0 * tile)] {
                let b = f.sample(p + shift);
                assert!((a.distance - b.distance).abs() < 1e-4, "{p} + {shift}: {} vs {}", a.distance, b.distance);
                assert_eq!((a.cell_id, a.parity), (b.cell_id, b.parity), "{p} + {shift}");
            }
        }
    }

    #[test]
    fn snapped_figures_repeat_every_tile_with_their_colors() {
        repeats(&bricks(0.42, 0.14, 2.0), 2.0);
        repeats(&checkers(0.3, 2.0), 2.0);
        repeats(&hexagons(0.2, 2.0), 2.0);
        let b = bricks(0.42, 0.14, 2.0);
        assert_eq!(b.counts, [5, 14]);
        assert_eq!(checkers(0.3, 2.0).counts, [6, 6], "even, nearest 6.7");
        let h = hexagons(0.2, 2.0);
        assert_eq!(h.counts[0] % 3, 0);
        assert_eq!(h.counts[1] % 2, 0);
        assert!((h.stretch - 1.0).abs() < 0.1, "hexagons stay nearly regular: {}", h.stretch);
    }

    #[test]
    fn distinct_cells_inside_a_tile_keep_distinct_ids() {
        let f = bricks(0.4, 0.2, 2.0);
        let mut ids = std::collections::BTreeSet::new();
        for r in 0..f.counts[1] {
            for c in 0..f.counts[0] {
                let p = Vec2::new(
                    (c as f32 + 0.5) * f.figure.width + if r % 2 == 1 { 0.5 * f.figure.width } else { 0.0 },
                    (r as f32 + 0.5) * f.figure.height,
                );
                ids.insert(f.sample(p).cell_id);
            }
        }
        assert_eq!(ids.len() as i32, f.counts[0] * f.counts[1]);
    }
}
