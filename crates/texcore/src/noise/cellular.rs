//! Cellular (Worley) noise: distances to the nearest feature points, one
//! jittered point per lattice cell.
//!
//! Besides F1, F2 and F2 − F1 it reports the id of the nearest point's cell
//! and the distance to the border of its Voronoi cell, which is what stones,
//! paving and scales put their ridged gaps on.

use glam::{Vec3, Vec4};

use crate::hash::{PRIME_W, PRIME_X, PRIME_Y, PRIME_Z, bits_to_unit, floor_to_int, mix};

/// How distance to a feature point is measured.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Metric {
    /// Straight-line distance: round cells with planar borders.
    #[default]
    Euclidean,
    /// |dx| + |dy| + |dz|: diamond-shaped cells.
    Manhattan,
    /// max(|dx|, |dy|, |dz|): boxy cells.
    Chebyshev,
}

impl Metric {
    /// An upper bound of F1, F2 and F2 − F1 in this metric at jitter ≤ 1
    /// (measured maxima: Euclidean 1.27, Manhattan 2.01, Chebyshev 1.06).
    #[must_use]
    pub const fn max_distance(self) -> f32 {
        match self {
            Metric::Euclidean => 1.5,
            Metric::Manhattan => 2.5,
            Metric::Chebyshev => 1.25,
        }
    }
}

/// Which distance cellular noise returns as its value.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum CellularOutput {
    /// Distance to the nearest point: bright spots darkening outward.
    #[default]
    F1,
    /// Distance to the second nearest point.
    F2,
    /// F2 − F1: zero on cell borders, a network of cracks.
    F2MinusF1,
}

/// Everything about cellular noise except the seed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellularConfig {
    /// Distance measure.
    pub metric: Metric,
    /// The value returned by the basis in fractal sums.
    pub output: CellularOutput,
    /// How far points wander from their cell centres, 0 (a regular grid) to
    /// 1 (anywhere in the cell).
    pub jitter: f32,
}

impl Default for CellularConfig {
    fn default() -> Self {
        Self { metric: Metric::Euclidean, output: CellularOutput::F1, jitter: 0.9 }
    }
}

/// Everything cellular noise knows at one point (3D).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellSample3 {
    /// Distance to the nearest feature point.
    pub f1: f32,
    /// Distance to the second nearest feature point.
    pub f2: f32,
    /// Gradient of F1.
    pub grad_f1: Vec3,
    /// Gradient of F2.
    pub grad_f2: Vec3,
    /// The nearest feature point.
    pub site: Vec3,
    /// A random id of the nearest point's cell (stable per seed).
    pub cell_id: u32,
    /// Distance to the border of the nearest point's Voronoi cell: exact for
    /// the Euclidean metric; for the others (F2 − F1) / 2, a lower bound in
    /// that metric.
    pub border: f32,
    /// Gradient of `border`: the unit normal of the nearest border, pointing
    /// into the cell (for Manhattan and Chebyshev, (∇F2 − ∇F1) / 2).
    pub border_grad: Vec3,
}

/// Everything cellular noise knows at one point (4D).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellSample4 {
    /// Distance to the nearest feature point.
    pub f1: f32,
    /// Distance to the second nearest feature point.
    pub f2: f32,
    /// Gradient of F1.
    pub grad_f1: Vec4,
    /// Gradient of F2.
    pub grad_f2: Vec4,
    /// The nearest feature point.
    pub site: Vec4,
    /// A random id of the nearest point's cell.
    pub cell_id: u32,
    /// Distance to the border of the nearest point's cell (see [`CellSample3::border`]).
    pub border: f32,
    /// Gradient of `border` (see [`CellSample3::border_grad`]).
    pub border_grad: Vec4,
}

struct Raw<const N: usize> {
    f1: f32,
    f2: f32,
    grad_f1: [f32; N],
    grad_f2: [f32; N],
    site: [f32; N],
    cell_id: u32,
    border: f32,
    border_grad: [f32; N],
}

#[inline(always)]
fn distance<const N: usize>(metric: Metric, d: [f32; N]) -> (f32, [f32; N]) {
    // d = p - site; the gradient is with respect to p.
    match metric {
        Metric::Euclidean => {
            let len = d.iter().map(|c| c * c).sum::<f32>().sqrt();
            let inv = if len > 0.0 { 1.0 / len } else { 0.0 };
            (len, d.map(|c| c * inv))
        }
        Metric::Manhattan => (d.iter().map(|c| c.abs()).sum(), d.map(|c| c.signum())),
        Metric::Chebyshev => {
            let mut axis = 0;
            for k in 1..N {
                if d[k].abs() > d[axis].abs() {
                    axis = k;
                }
            }
            let mut g = [0.0; N];
            g[axis] = d[axis].signum();
            (d[axis].abs(), g)
        }
    }
}

const PRIMES: [i32; 4] = [PRIME_X, PRIME_Y, PRIME_Z, PRIME_W];

/// The offset (−1, 0 or 1 per axis) of neighbour `n` of the 3^N cells
/// around a point's own; axis 0 varies fastest.
#[inline(always)]
fn offsets<const N: usize>(n: usize) -> [i32; N] {
    let mut rest = n;
    std::array::from_fn(|_| {
        let o = (rest % 3) as i32 - 1;
        rest /= 3;
        o
    })
}

/// The feature point of lattice cell `cell` and the cell's hash.
#[inline(always)]
pub(crate) fn site<const N: usize>(seed: i32, cell: [i32; N], jitter: f32) -> ([f32; N], i32) {
    let mut hp = 0i32;
    for a in 0..N {
        hp ^= cell[a].wrapping_mul(PRIMES[a]);
    }
    let h = mix(seed, hp);
    // 4D takes its fourth coordinate from a second hash.
    let h2 = if N > 3 { mix(h, PRIME_W) } else { 0 };
    let site = std::array::from_fn(|a| {
        let r = if a < 3 { bits_to_unit(h, 10 * a as u32) } else { bits_to_unit(h2, 0) };
        cell[a] as f32 + 0.5 + (r - 0.5) * jitter
    });
    (site, h)
}

#[inline(always)]
fn cellular<const N: usize, const CELLS: usize, const BORDER: bool>(
    seed: i32,
    p: [f32; N],
    cfg: &CellularConfig,
) -> Raw<N> {
    match cfg.metric {
        Metric::Euclidean => cellular_in::<N, CELLS, EUCLIDEAN, BORDER>(seed, p, cfg),
        Metric::Manhattan => cellular_in::<N, CELLS, MANHATTAN, BORDER>(seed, p, cfg),
        Metric::Chebyshev => cellular_in::<N, CELLS, CHEBYSHEV, BORDER>(seed, p, cfg),
    }
}

/// The search at one point; `BORDER` computes the exact distance to the
/// cell's border (Euclidean), which needs every neighbour's bisector and
/// which the fractal basis never reads.
#[inline(always)]
fn cellular_in<const N: usize, const CELLS: usize, const M: u8, const BORDER: bool>(
    seed: i32,
    p: [f32; N],
    cfg: &CellularConfig,
) -> Raw<N> {
    let base: [i32; N] = std::array::from_fn(|a| floor_to_int(p[a]));
    let jitter = cfg.jitter.clamp(0.0, 1.0);
    let mut sites = [[0.0f32; N]; CELLS];
    let mut nearness_of = [0.0f32; CELLS];
    let mut hashes = [0i32; CELLS];
    // Nearness (squared distance for Euclidean) and index of the two nearest,
    // updated with selects rather than branches that would mispredict.
    let (mut near1, mut near2, mut which1, mut which2) = (f32::INFINITY, f32::INFINITY, 0usize, 0usize);
    for n in 0..CELLS {
        let off = offsets::<N>(n);
        let (site, h) = site::<N>(seed, std::array::from_fn(|a| base[a] + off[a]), jitter);
        let d = nearness::<N, M>(std::array::from_fn(|a| p[a] - site[a]));
        (sites[n], nearness_of[n], hashes[n]) = (site, d, h);
        let (closest, second) = (d < near1, d < near2);
        near2 = if closest {
            near1
        } else if second {
            d
        } else {
            near2
        };
        which2 = if closest {
            which1
        } else if second {
            n
        } else {
            which2
        };
        near1 = if closest { d } else { near1 };
        which1 = if closest { n } else { which1 };
    }
    // Distances and gradients for the two winners only; none found (NaN
    // input) reads as infinitely far.
    let winner = |which: usize, near: f32| {
        if near < f32::INFINITY {
            distance(cfg.metric, std::array::from_fn(|a| p[a] - sites[which][a]))
        } else {
            (f32::INFINITY, [0.0; N])
        }
    };
    let ((f1, grad_f1), (f2, grad_f2)) = (winner(which1, near1), winner(which2, near2));
    let nearest = sites[which1];
    let (border, border_grad) = if !BORDER {
        (0.0, [0.0; N])
    } else if M == EUCLIDEAN {
        // Distance to the cell's boundary = distance to the nearest bisector
        // plane with any other site (the cell is their intersection). Its
        // gradient is that plane's unit normal, from the other site toward
        // the nearest one.
        let (mut border, mut grad) = (f32::INFINITY, [0.0; N]);
        let plane_to = |j: usize, border: &mut f32, grad: &mut [f32; N]| {
            let s = sites[j];
            // Squares as products (what powi(2) is), which vectorize.
            let sep: f32 = (0..N).map(|a| (s[a] - nearest[a]) * (s[a] - nearest[a])).sum::<f32>().sqrt();
            if sep > 0.0 {
                let plane = (nearness_of[j] - near1) / (2.0 * sep);
                if plane < *border {
                    *border = plane;
                    *grad = std::array::from_fn(|a| (nearest[a] - s[a]) / sep);
                }
            }
        };
        // The second nearest site usually owns the nearest bisector; after
        // it, a site at distance b can only be nearer if its plane, which is
        // at least (b − F1) / 2 away (the triangle inequality bounds the
        // sites' separation by b + F1), beats the border found so far: most
        // are skipped without a square root.
        plane_to(which2, &mut border, &mut grad);
        for j in 0..CELLS {
            let reach = 2.0 * border + f1;
            if j == which1 || j == which2 || nearness_of[j] >= reach * reach {
                continue;
            }
            plane_to(j, &mut border, &mut grad);
        }
        (border, grad)
    } else {
        (0.5 * (f2 - f1), std::array::from_fn(|a| 0.5 * (grad_f2[a] - grad_f1[a])))
    };
    Raw { f1, f2, grad_f1, grad_f2, site: nearest, cell_id: hashes[which1] as u32, border, border_grad }
}

/// Cellular noise at a 3D point.
///
/// ```
/// use texcore::{CellularConfig, cellular3};
/// use glam::Vec3;
/// let s = cellular3(Vec3::new(0.3, 1.7, -2.2), 7, &CellularConfig::default());
/// assert!(s.f1 <= s.f2 && s.border >= 0.0);
/// ```
#[must_use]
pub fn cellular3(p: Vec3, seed: u32, cfg: &CellularConfig) -> CellSample3 {
    let r = cellular::<3, 27, true>(crate::hash::spread_seed(seed), p.to_array(), cfg);
    CellSample3 {
        f1: r.f1,
        f2: r.f2,
        grad_f1: Vec3::from_array(r.grad_f1),
        grad_f2: Vec3::from_array(r.grad_f2),
        site: Vec3::from_array(r.site),
        cell_id: r.cell_id,
        border: r.border,
        border_grad: Vec3::from_array(r.border_grad),
    }
}

/// Cellular noise at a 4D point (for animated cells).
#[must_use]
pub fn cellular4(p: Vec4, seed: u32, cfg: &CellularConfig) -> CellSample4 {
    let r = cellular::<4, 81, true>(crate::hash::spread_seed(seed), p.to_array(), cfg);
    CellSample4 {
        f1: r.f1,
        f2: r.f2,
        grad_f1: Vec4::from_array(r.grad_f1),
        grad_f2: Vec4::from_array(r.grad_f2),
        site: Vec4::from_array(r.site),
        cell_id: r.cell_id,
        border: r.border,
        border_grad: Vec4::from_array(r.border_grad),
    }
}

/// Points searched together: one AVX-512 register of f32 per coordinate.
/// Fixed-size blocks let every lane loop vectorize with no epilogue.
const LANES: usize = 16;

/// Metrics as constants, so each gets its own branch-free inner loop.
const EUCLIDEAN: u8 = 0;
const MANHATTAN: u8 = 1;
const CHEBYSHEV: u8 = 2;

/// Outputs as constants, so a search tracks only what its output reads.
const OUT_F1: u8 = 0;
const OUT_F2: u8 = 1;
const OUT_F2_MINUS_F1: u8 = 2;

/// What orders feature points by nearness in metric `M`: the distance
/// itself, squared for Euclidean (the square root is taken for the two
/// nearest only).
#[inline(always)]
fn nearness<const N: usize, const M: u8>(d: [f32; N]) -> f32 {
    match M {
        EUCLIDEAN => d.iter().map(|c| c * c).sum(),
        MANHATTAN => d.iter().map(|c| c.abs()).sum(),
        _ => d.iter().fold(0.0, |m, c| m.max(c.abs())),
    }
}

/// The fractal basis value (and, when `G`, `back` of its gradient) at every
/// lane of `q`, bit for bit [`cellular_basis3`] / [`cellular_basis4`]
/// there. Points are searched [`LANES`] at a time with the neighbour loop
/// outside and the lane loop inside, so the search is branch-free and
/// vectorizes; a values-only F1 tracks the nearest distance alone, and only
/// the winners get their distance and gradient computed.
#[inline(always)]
pub(crate) fn cellular_lanes<const N: usize, const CELLS: usize, const G: bool>(
    seed: i32,
    cfg: &CellularConfig,
    q: [&[f32]; N],
    value: &mut [f32],
    grad: [&mut [f32]; N],
    back: impl Fn([f32; N]) -> [f32; N],
) {
    macro_rules! run {
        ($m:expr, $o:expr) => {
            lanes_in::<N, CELLS, G, { $m }, { $o }>(seed, cfg.jitter, q, value, grad, back)
        };
    }
    match (cfg.metric, cfg.output) {
        (Metric::Euclidean, CellularOutput::F1) => run!(EUCLIDEAN, OUT_F1),
        (Metric::Euclidean, CellularOutput::F2) => run!(EUCLIDEAN, OUT_F2),
        (Metric::Euclidean, CellularOutput::F2MinusF1) => run!(EUCLIDEAN, OUT_F2_MINUS_F1),
        (Metric::Manhattan, CellularOutput::F1) => run!(MANHATTAN, OUT_F1),
        (Metric::Manhattan, CellularOutput::F2) => run!(MANHATTAN, OUT_F2),
        (Metric::Manhattan, CellularOutput::F2MinusF1) => run!(MANHATTAN, OUT_F2_MINUS_F1),
        (Metric::Chebyshev, CellularOutput::F1) => run!(CHEBYSHEV, OUT_F1),
        (Metric::Chebyshev, CellularOutput::F2) => run!(CHEBYSHEV, OUT_F2),
        (Metric::Chebyshev, CellularOutput::F2MinusF1) => run!(CHEBYSHEV, OUT_F2_MINUS_F1),
    }
}

/// [`cellular_lanes`] for one metric and output: whole blocks in place, the
/// last partial block through a padded copy.
#[inline(always)]
fn lanes_in<const N: usize, const CELLS: usize, const G: bool, const M: u8, const O: u8>(
    seed: i32,
    jitter: f32,
    q: [&[f32]; N],
    value: &mut [f32],
    grad: [&mut [f32]; N],
    back: impl Fn([f32; N]) -> [f32; N],
) {
    let jitter = jitter.clamp(0.0, 1.0);
    let total = value.len();
    let mut start = 0;
    while start < total {
        let k = (total - start).min(LANES);
        let mut p = [[0.0f32; LANES]; N];
        for a in 0..N {
            p[a][..k].copy_from_slice(&q[a][start..start + k]);
        }
        let mut v = [0.0f32; LANES];
        let mut g = [[0.0f32; LANES]; N];
        search_block::<N, CELLS, G, M, O>(seed, jitter, &p, &mut v, &mut g);
        value[start..start + k].copy_from_slice(&v[..k]);
        if G {
            for l in 0..k {
                let gl = back(std::array::from_fn(|a| g[a][l]));
                for a in 0..N {
                    grad[a][start + l] = gl[a];
                }
            }
        }
        start += k;
    }
}

/// One block's search: the value of output `O` (and its gradient when `G`)
/// at each of the [`LANES`] points `p`.
#[inline(always)]
fn search_block<const N: usize, const CELLS: usize, const G: bool, const M: u8, const O: u8>(
    seed: i32,
    jitter: f32,
    p: &[[f32; LANES]; N],
    value: &mut [f32; LANES],
    grad: &mut [[f32; LANES]; N],
) {
    // Per axis and neighbour offset (−1, 0, 1): the cell coordinate times
    // its prime (what the hash mixes) and the cell's centre (what the
    // jittered point is placed from), as `site` computes them.
    let mut hashed = [[[0i32; LANES]; 3]; N];
    let mut centre = [[[0.0f32; LANES]; 3]; N];
    for a in 0..N {
        for l in 0..LANES {
            let base = floor_to_int(p[a][l]);
            for o in 0..3 {
                let cell = base + o as i32 - 1;
                hashed[a][o][l] = cell.wrapping_mul(PRIMES[a]);
                centre[a][o][l] = cell as f32 + 0.5;
            }
        }
    }
    // The F2 search also keeps the second nearest; gradients need to know
    // which neighbours won.
    let second = O != OUT_F1;
    let (mut near1, mut near2) = ([f32::INFINITY; LANES], [f32::INFINITY; LANES]);
    // With gradients, the winners' offsets p − site ride along (selects are
    // cheaper than finding the winners' points again after the search).
    let (mut to1, mut to2) = ([[0.0f32; LANES]; N], [[0.0f32; LANES]; N]);
    for n in 0..CELLS {
        let off = offsets::<N>(n).map(|o| (o + 1) as usize);
        for l in 0..LANES {
            let to = site_offset::<N>(seed, jitter, p, &hashed, &centre, off, l);
            let d = nearness::<N, M>(to);
            let closest = d < near1[l];
            if second {
                let nearer = d < near2[l];
                near2[l] = if closest {
                    near1[l]
                } else if nearer {
                    d
                } else {
                    near2[l]
                };
                if G {
                    // Axis by axis rather than in a loop over axes, which
                    // LLVM would vectorize instead of the lanes.
                    let pick = |a: usize, to2: &mut [[f32; LANES]; N]| {
                        to2[a][l] = if closest {
                            to1[a][l]
                        } else if nearer {
                            to[a]
                        } else {
                            to2[a][l]
                        };
                    };
                    pick(0, &mut to2);
                    pick(1, &mut to2);
                    pick(2, &mut to2);
                    if N > 3 {
                        pick(N - 1, &mut to2);
                    }
                }
            }
            if G {
                let pick = |a: usize, to1: &mut [[f32; LANES]; N]| {
                    to1[a][l] = if closest { to[a] } else { to1[a][l] };
                };
                pick(0, &mut to1);
                pick(1, &mut to1);
                pick(2, &mut to1);
                if N > 3 {
                    pick(N - 1, &mut to1);
                }
            }
            near1[l] = if closest { d } else { near1[l] };
        }
    }
    // The distance from the ordering value: the same operations `distance`
    // does (for Chebyshev the largest |component| is that component's).
    let dist = |near: f32| if M == EUCLIDEAN { near.sqrt() } else { near };
    if !G {
        for l in 0..LANES {
            value[l] = match O {
                OUT_F1 => dist(near1[l]),
                OUT_F2 => dist(near2[l]),
                _ => dist(near2[l]) - dist(near1[l]),
            };
        }
        return;
    }
    let metric = match M {
        EUCLIDEAN => Metric::Euclidean,
        MANHATTAN => Metric::Manhattan,
        _ => Metric::Chebyshev,
    };
    for l in 0..LANES {
        // A winner's distance and gradient, as the per-point search
        // computes them; none found (NaN input) reads as infinitely far.
        let winner = |to: &[[f32; LANES]; N], near: f32| {
            let (dist, g) = distance(metric, std::array::from_fn(|a| to[a][l]));
            if near < f32::INFINITY { (dist, g) } else { (f32::INFINITY, [0.0; N]) }
        };
        let (f1, g1) = winner(&to1, near1[l]);
        let (v, g) = match O {
            OUT_F1 => (f1, g1),
            _ => {
                let (f2, g2) = winner(&to2, near2[l]);
                if O == OUT_F2 { (f2, g2) } else { (f2 - f1, std::array::from_fn(|a| g2[a] - g1[a])) }
            }
        };
        value[l] = v;
        for a in 0..N {
            grad[a][l] = g[a];
        }
    }
}

/// Point `l` minus the feature point of its neighbour cell at offset
/// `off` (0..3 per axis): the same operations as [`site`], from the
/// block's per-axis cell products and centres.
#[inline(always)]
fn site_offset<const N: usize>(
    seed: i32,
    jitter: f32,
    p: &[[f32; LANES]; N],
    hashed: &[[[i32; LANES]; 3]; N],
    centre: &[[[f32; LANES]; 3]; N],
    off: [usize; N],
    l: usize,
) -> [f32; N] {
    let mut hp = 0i32;
    for a in 0..N {
        hp ^= hashed[a][off[a]][l];
    }
    let h = mix(seed, hp);
    let h2 = if N > 3 { mix(h, PRIME_W) } else { 0 };
    std::array::from_fn(|a| {
        let r = if a < 3 { bits_to_unit(h, 10 * a as u32) } else { bits_to_unit(h2, 0) };
        p[a][l] - (centre[a][off[a]][l] + (r - 0.5) * jitter)
    })
}

#[inline(always)]
fn pick<const N: usize>(r: &Raw<N>, output: CellularOutput) -> (f32, [f32; N]) {
    match output {
        CellularOutput::F1 => (r.f1, r.grad_f1),
        CellularOutput::F2 => (r.f2, r.grad_f2),
        CellularOutput::F2MinusF1 => (r.f2 - r.f1, std::array::from_fn(|a| r.grad_f2[a] - r.grad_f1[a])),
    }
}

/// The value and gradient cellular noise gives as a fractal basis (3D).
#[inline(always)]
pub(crate) fn cellular_basis3(seed: i32, p: [f32; 3], cfg: &CellularConfig) -> (f32, [f32; 3]) {
    pick(&cellular::<3, 27, false>(seed, p, cfg), cfg.output)
}

/// The value and gradient cellular noise gives as a fractal basis (4D).
#[inline(always)]
pub(crate) fn cellular_basis4(seed: i32, p: [f32; 4], cfg: &CellularConfig) -> (f32, [f32; 4]) {
    pick(&cellular::<4, 81, false>(seed, p, cfg), cfg.output)
}

/// [`cellular3`] at many points (structure of arrays) into `out`, equal to
/// it per point bit for bit, exact border distance included: the
/// Euclidean search and border run 16 points at a time with the per-point
/// search's operations, in its order, as masked updates instead of
/// branches; the other metrics (whose border is (F2 − F1) / 2) take the
/// per-point search.
///
/// ```
/// use texcore::glam::Vec3;
/// use texcore::{CellularConfig, cellular3, cellular3_batch};
/// let (x, y, z) = ([0.3, 5.5], [1.7, -2.0], [-2.2, 0.25]);
/// let cfg = CellularConfig::default();
/// let mut out = [cellular3(Vec3::ZERO, 0, &cfg); 2];
/// cellular3_batch([&x, &y, &z], 7, &cfg, &mut out);
/// assert_eq!(out[1], cellular3(Vec3::new(5.5, -2.0, 0.25), 7, &cfg));
/// ```
///
/// # Panics
/// When the slices differ in length.
pub fn cellular3_batch(p: [&[f32]; 3], seed: u32, cfg: &CellularConfig, out: &mut [CellSample3]) {
    assert!(
        p.iter().all(|c| c.len() == out.len()),
        "batch slices must all have the same length ({:?} points, {} outputs)",
        p.map(<[f32]>::len),
        out.len()
    );
    if cfg.metric != Metric::Euclidean {
        for (l, o) in out.iter_mut().enumerate() {
            *o = cellular3(Vec3::new(p[0][l], p[1][l], p[2][l]), seed, cfg);
        }
        return;
    }
    samples3_euclidean(p, crate::hash::spread_seed(seed), cfg.jitter.clamp(0.0, 1.0), out);
}

crate::simd::multiversion! {
    fn samples3_euclidean<>(p: [&[f32]; 3], seed: i32, jitter: f32, out: &mut [CellSample3]) {
        let mut start = 0;
        while start < out.len() {
            let k = (out.len() - start).min(LANES);
            let mut q = [[0.0f32; LANES]; 3];
            for a in 0..3 {
                q[a][..k].copy_from_slice(&p[a][start..start + k]);
            }
            let block = full_block(seed, jitter, &q);
            out[start..start + k].copy_from_slice(&block[..k]);
            start += k;
        }
    }
}

/// Everything [`cellular_in`] finds (Euclidean, with the border) at
/// [`LANES`] points.
#[inline(always)]
fn full_block(seed: i32, jitter: f32, p: &[[f32; LANES]; 3]) -> [CellSample3; LANES] {
    const CELLS: usize = 27;
    let mut base = [[0i32; LANES]; 3];
    let mut hashed = [[[0i32; LANES]; 3]; 3];
    let mut centre = [[[0.0f32; LANES]; 3]; 3];
    for a in 0..3 {
        for l in 0..LANES {
            base[a][l] = floor_to_int(p[a][l]);
            for o in 0..3 {
                let cell = base[a][l] + o as i32 - 1;
                hashed[a][o][l] = cell.wrapping_mul(PRIMES[a]);
                centre[a][o][l] = cell as f32 + 0.5;
            }
        }
    }
    // The feature points of neighbour `n` at every lane and their cells'
    // hashes, as `site` computes them.
    let sites_of = |n: usize, sites: &mut [[f32; LANES]; 3], hashes: &mut [i32; LANES]| {
        let off = offsets::<3>(n).map(|o| (o + 1) as usize);
        for l in 0..LANES {
            let h = mix(seed, hashed[0][off[0]][l] ^ hashed[1][off[1]][l] ^ hashed[2][off[2]][l]);
            hashes[l] = h;
            sites[0][l] = centre[0][off[0]][l] + (bits_to_unit(h, 0) - 0.5) * jitter;
            sites[1][l] = centre[1][off[1]][l] + (bits_to_unit(h, 10) - 0.5) * jitter;
            sites[2][l] = centre[2][off[2]][l] + (bits_to_unit(h, 20) - 0.5) * jitter;
        }
    };
    let (mut sites, mut hashes) = ([[0.0f32; LANES]; 3], [0i32; LANES]);
    let (mut near1, mut near2) = ([f32::INFINITY; LANES], [f32::INFINITY; LANES]);
    let (mut which1, mut which2) = ([0u32; LANES], [0u32; LANES]);
    // The search keeps the winners' neighbour indices only (few selects,
    // so it vectorizes); their points are found again after it. Where
    // nothing is found (NaN points) both are neighbour 0, as per point.
    for n in 0..CELLS {
        sites_of(n, &mut sites, &mut hashes);
        for l in 0..LANES {
            let to = [p[0][l] - sites[0][l], p[1][l] - sites[1][l], p[2][l] - sites[2][l]];
            let d = nearness::<3, EUCLIDEAN>(to);
            let (closest, second) = (d < near1[l], d < near2[l]);
            near2[l] = if closest {
                near1[l]
            } else if second {
                d
            } else {
                near2[l]
            };
            which2[l] = if closest {
                which1[l]
            } else if second {
                n as u32
            } else {
                which2[l]
            };
            near1[l] = if closest { d } else { near1[l] };
            which1[l] = if closest { n as u32 } else { which1[l] };
        }
    }
    // The point and hash of neighbour `which[l]` at each lane, from its
    // cell (base + offset), with `site`'s operations.
    let winners = |which: &[u32; LANES]| {
        let (mut site, mut hash) = ([[0.0f32; LANES]; 3], [0i32; LANES]);
        for l in 0..LANES {
            let w = which[l] as i32;
            let cell = [base[0][l] + w % 3 - 1, base[1][l] + (w / 3) % 3 - 1, base[2][l] + w / 9 - 1];
            let h = mix(
                seed,
                cell[0].wrapping_mul(PRIMES[0]) ^ cell[1].wrapping_mul(PRIMES[1]) ^ cell[2].wrapping_mul(PRIMES[2]),
            );
            hash[l] = h;
            site[0][l] = cell[0] as f32 + 0.5 + (bits_to_unit(h, 0) - 0.5) * jitter;
            site[1][l] = cell[1] as f32 + 0.5 + (bits_to_unit(h, 10) - 0.5) * jitter;
            site[2][l] = cell[2] as f32 + 0.5 + (bits_to_unit(h, 20) - 0.5) * jitter;
        }
        (site, hash)
    };
    let (site1, hash1) = winners(&which1);
    let (site2, _) = winners(&which2);
    let mut f1 = [0.0f32; LANES];
    for l in 0..LANES {
        f1[l] = if near1[l] < f32::INFINITY { near1[l].sqrt() } else { f32::INFINITY };
    }
    // The border: the second nearest's bisector first, then every other
    // neighbour's that the per-point search does not skip, as masked
    // updates (a skipped plane cannot be nearer, but skipping it exactly
    // where that search does keeps the bits of near-ties).
    let (mut border, mut bgrad) = ([f32::INFINITY; LANES], [[0.0f32; LANES]; 3]);
    // `pruned`: whether the per-point search's skip applies (every plane but
    // the second nearest's): the winners' own, and planes that cannot be
    // nearer than the border found so far.
    let mut plane_to = |l: usize, s: [f32; 3], nearness: f32, pruned: Option<u32>| {
        let reach = 2.0 * border[l] + f1[l];
        let take = pruned.is_none_or(|n| !(n == which1[l] || n == which2[l] || nearness >= reach * reach));
        let gap = [s[0] - site1[0][l], s[1] - site1[1][l], s[2] - site1[2][l]];
        let sep = (gap[0] * gap[0] + gap[1] * gap[1] + gap[2] * gap[2]).sqrt();
        let plane = (nearness - near1[l]) / (2.0 * sep);
        let update = take && sep > 0.0 && plane < border[l];
        border[l] = if update { plane } else { border[l] };
        bgrad[0][l] = if update { (site1[0][l] - s[0]) / sep } else { bgrad[0][l] };
        bgrad[1][l] = if update { (site1[1][l] - s[1]) / sep } else { bgrad[1][l] };
        bgrad[2][l] = if update { (site1[2][l] - s[2]) / sep } else { bgrad[2][l] };
    };
    for l in 0..LANES {
        plane_to(l, [site2[0][l], site2[1][l], site2[2][l]], near2[l], None);
    }
    for n in 0..CELLS {
        sites_of(n, &mut sites, &mut hashes);
        for l in 0..LANES {
            let s = [sites[0][l], sites[1][l], sites[2][l]];
            let nearness = nearness::<3, EUCLIDEAN>([p[0][l] - s[0], p[1][l] - s[1], p[2][l] - s[2]]);
            plane_to(l, s, nearness, Some(n as u32));
        }
    }
    std::array::from_fn(|l| {
        let winner = |site: [f32; 3], near: f32| {
            if near < f32::INFINITY {
                distance(Metric::Euclidean, std::array::from_fn(|a| p[a][l] - site[a]))
            } else {
                (f32::INFINITY, [0.0; 3])
            }
        };
        let s1 = [site1[0][l], site1[1][l], site1[2][l]];
        let (f1, grad_f1) = winner(s1, near1[l]);
        let (f2, grad_f2) = winner([site2[0][l], site2[1][l], site2[2][l]], near2[l]);
        CellSample3 {
            f1,
            f2,
            grad_f1: Vec3::from_array(grad_f1),
            grad_f2: Vec3::from_array(grad_f2),
            site: Vec3::from_array(s1),
            cell_id: hash1[l] as u32,
            border: border[l],
            border_grad: Vec3::from_array([bgrad[0][l], bgrad[1][l], bgrad[2][l]]),
        }
    })
}
