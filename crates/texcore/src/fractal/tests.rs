use glam::{Vec3, Vec4};

use super::*;
use crate::hash::SplitMix64;
use crate::simd::{available_levels, with_forced_level};

fn kinds() -> [FractalKind; 3] {
    [FractalKind::Fbm, FractalKind::Turbulence, FractalKind::RIDGED]
}

fn config(basis: Basis, kind: FractalKind) -> Fractal {
    Fractal { basis, kind, scale: 2.0, octaves: 6.5, seed: 3, ..Fractal::default() }
}

fn random_point(rng: &mut SplitMix64) -> Vec3 {
    Vec3::new(rng.range(-10.0, 10.0), rng.range(-10.0, 10.0), rng.range(-10.0, 10.0))
}

/// Whether `analytic` is the derivative of `f` at 0 along one axis: it must
/// match the central difference, or, where a crease of |N| (turbulence,
/// ridged) or of the ridged weight's clamp lies within h, one of the
/// one-sided differences — the side the point is on.
fn matches_derivative(f: impl Fn(f32) -> f32, analytic: f32, h: f32) -> bool {
    let (left, mid, right) = (f(-h), f(0.0), f(h));
    let tol = 2e-2 * (1.0 + analytic.abs());
    let central = (right - left) / (2.0 * h);
    let forward = (right - mid) / h;
    let backward = (mid - left) / h;
    [central, forward, backward].iter().any(|d| (d - analytic).abs() < tol)
}

#[test]
fn fractal_gradients_match_finite_differences_with_rotation_and_clamping() {
    // A footprint that fades the finest octaves partly and drops the rest.
    let footprint = 2.0 * DEFAULT_SIZE_RATIO.powi(4) * 0.7;
    for basis in [Basis::Gradient, Basis::Simplex, Basis::Value] {
        for kind in kinds() {
            let f = config(basis.clone(), kind).prepare();
            assert!(f.octaves_at(footprint) < f.octave_count());
            let mut rng = SplitMix64::new(21);
            let (h, samples) = (5e-4, 1000);
            let (mut bad3, mut bad4) = (0, 0);
            for _ in 0..samples {
                // Near the origin, where f32 lattice coordinates of the fine
                // octaves still resolve the small steps.
                let p = random_point(&mut rng) * 0.2;
                let s = f.sample3(p, footprint);
                let ok = [Vec3::X, Vec3::Y, Vec3::Z]
                    .iter()
                    .enumerate()
                    .all(|(a, &axis)| matches_derivative(|t| f.value3(p + axis * t, footprint), s.grad[a], h));
                bad3 += usize::from(!ok);
                let q = p.extend(rng.range(-2.0, 2.0));
                let s4 = f.sample4(q, footprint);
                let ok = [Vec4::X, Vec4::Y, Vec4::Z, Vec4::W]
                    .iter()
                    .enumerate()
                    .all(|(a, &axis)| matches_derivative(|t| f.value4(q + axis * t, footprint), s4.grad[a], h));
                bad4 += usize::from(!ok);
            }
            // Two creases within h of one point are rare but possible.
            let allowed = if kind == FractalKind::Fbm { 0 } else { samples / 200 };
            assert!(bad3 <= allowed, "{basis:?} {kind:?}: {bad3} of {samples} 3D gradients off");
            assert!(bad4 <= allowed, "{basis:?} {kind:?}: {bad4} of {samples} 4D gradients off");
        }
    }
}

fn std_dev(f: &PreparedFractal, rng: &mut SplitMix64, samples: usize) -> f64 {
    let (mut sum, mut sum2) = (0.0f64, 0.0f64);
    for _ in 0..samples {
        let p = Vec3::new(rng.range(-500.0, 500.0), rng.range(-500.0, 500.0), rng.range(-500.0, 500.0));
        let v = f64::from(f.value3(p, 0.0));
        sum += v;
        sum2 += v * v;
    }
    let mean = sum / samples as f64;
    (sum2 / samples as f64 - mean * mean).sqrt()
}

#[test]
fn normalization_keeps_the_spread_within_ten_percent() {
    let mut rng = SplitMix64::new(4);
    let reference = std_dev(&Fractal { octaves: 6.0, ..Fractal::default() }.prepare(), &mut rng, 40_000);
    for octaves in [3.0, 4.5, 6.0, 8.0, 10.0] {
        for amplitude_ratio in [0.3, 0.5, 0.7] {
            for size_ratio in [0.4, 0.485_743, 0.6] {
                let f = Fractal { octaves, amplitude_ratio, size_ratio, ..Fractal::default() }.prepare();
                let sd = std_dev(&f, &mut rng, 40_000);
                assert!(
                    (sd / reference - 1.0).abs() < 0.10,
                    "n {octaves} a {amplitude_ratio} s {size_ratio}: std {sd:.4} vs {reference:.4}"
                );
            }
        }
    }
}

#[test]
fn batches_equal_per_point_results_at_every_level() {
    let mut rng = SplitMix64::new(6);
    let n = 150;
    let pts: Vec<Vec4> = (0..n).map(|_| random_point(&mut rng).extend(rng.range(-3.0, 3.0))).collect();
    let fps: Vec<f32> = (0..n).map(|_| rng.range(0.0, 0.2)).collect();
    let axis = |k: usize| pts.iter().map(|p| p[k]).collect::<Vec<f32>>();
    let (x, y, z, w) = (axis(0), axis(1), axis(2), axis(3));
    for basis in [Basis::Gradient, Basis::Cellular(Default::default()), Basis::Wave(Default::default())] {
        for kind in kinds() {
            let f = config(basis.clone(), kind).prepare();
            for level in available_levels() {
                with_forced_level(level, || {
                    let mut v = vec![0.0; n];
                    let mut g = [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]];
                    f.values3_batch([&x, &y, &z], Footprint::PerPoint(&fps), &mut v);
                    for i in 0..n {
                        assert_eq!(v[i], f.value3(pts[i].truncate(), fps[i]), "{kind:?} {level:?}");
                    }
                    let [gx, gy, gz, gw] = &mut g;
                    f.samples3_batch([&x, &y, &z], Footprint::PerPoint(&fps), &mut v, [gx, gy, gz]);
                    for i in 0..n {
                        let s = f.sample3(pts[i].truncate(), fps[i]);
                        assert_eq!((v[i], Vec3::new(gx[i], gy[i], gz[i])), (s.value, s.grad));
                    }
                    f.values4_batch([&x, &y, &z, &w], Footprint::Uniform(0.01), &mut v);
                    for i in 0..n {
                        assert_eq!(v[i], f.value4(pts[i], 0.01));
                    }
                    f.samples4_batch([&x, &y, &z, &w], Footprint::None, &mut v, [gx, gy, gz, gw]);
                    for i in 0..n {
                        let s = f.sample4(pts[i], 0.0);
                        assert_eq!((v[i], Vec4::new(gx[i], gy[i], gz[i], gw[i])), (s.value, s.grad));
                    }
                });
            }
        }
    }
}

#[test]
fn a_batch_reads_nothing_its_kept_buffers_held_before() {
    // The thread's chunk buffers are kept between batches: poisoned with
    // NaN, every batch (short, ragged, with and without gradients, every
    // kind, 3D and 4D) must still equal the per-point results.
    let mut rng = SplitMix64::new(9);
    for n in [1, 7, 16, 37] {
        let pts: Vec<Vec4> = (0..n).map(|_| random_point(&mut rng).extend(rng.range(-3.0, 3.0))).collect();
        let fps: Vec<f32> = (0..n).map(|_| rng.range(0.0, 0.1)).collect();
        let axis = |k: usize| pts.iter().map(|p| p[k]).collect::<Vec<f32>>();
        let (x, y, z, w) = (axis(0), axis(1), axis(2), axis(3));
        for basis in [Basis::Value, Basis::Cellular(Default::default())] {
            for kind in kinds() {
                let f = config(basis.clone(), kind).prepare();
                let poison = || CHUNK_BUFFERS.with(|kept| kept.set(vec![f32::NAN; 30 * CHUNK]));
                let mut v = vec![0.0; n];
                let mut g = [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]];
                let [gx, gy, gz, gw] = &mut g;
                poison();
                f.values3_batch([&x, &y, &z], Footprint::PerPoint(&fps), &mut v);
                for i in 0..n {
                    assert_eq!(v[i].to_bits(), f.value3(pts[i].truncate(), fps[i]).to_bits(), "{basis:?} {kind:?} {n}");
                }
                poison();
                f.samples3_batch([&x, &y, &z], Footprint::PerPoint(&fps), &mut v, [gx, gy, gz]);
                for i in 0..n {
                    let s = f.sample3(pts[i].truncate(), fps[i]);
                    assert_eq!((v[i], Vec3::new(gx[i], gy[i], gz[i])), (s.value, s.grad), "{basis:?} {kind:?} {n}");
                }
                poison();
                f.samples4_batch([&x, &y, &z, &w], Footprint::PerPoint(&fps), &mut v, [gx, gy, gz, gw]);
                for i in 0..n {
                    let s = f.sample4(pts[i], fps[i]);
                    assert_eq!(
                        (v[i], Vec4::new(gx[i], gy[i], gz[i], gw[i])),
                        (s.value, s.grad),
                        "{basis:?} {kind:?} {n}"
                    );
                }
            }
        }
    }
}

#[test]
fn footprint_drops_fine_octaves_smoothly() {
    let f = Fractal { octaves: 10.0, ..Fractal::default() }.prepare();
    assert_eq!(f.octaves_at(0.0), 10);
    // Wavelengths are s^i; at footprint s^4 octaves 0..=3 remain (λ > footprint).
    assert_eq!(f.octaves_at(DEFAULT_SIZE_RATIO.powi(4) * 1.001), 4);
    assert_eq!(f.octaves_at(10.0), 0);
    let p = Vec3::new(0.3, 0.7, -1.1);
    // Continuous in the footprint: no jump as an octave fades out.
    let mut prev = f.value3(p, 0.01);
    for i in 1..=200 {
        let fp = 0.01 + i as f32 * 0.001;
        let v = f.value3(p, fp);
        assert!((v - prev).abs() < 0.02, "jump of {} at footprint {fp}", v - prev);
        prev = v;
    }
    // A footprint below the finest wavelength changes nothing.
    assert_eq!(f.value3(p, 1e-6), f.value3(p, 0.0));
}

#[test]
fn fractional_octaves_blend_continuously() {
    let p = Vec3::new(1.3, -0.2, 4.0);
    let at = |n: f32| Fractal { octaves: n, ..Fractal::default() }.prepare().value3(p, 0.0);
    assert!((at(4.0) - at(3.999)).abs() < 1e-3);
    assert!((at(4.001) - at(4.0)).abs() < 1e-3);
    assert_ne!(at(4.0), at(4.5));
}

#[test]
fn deterministic_and_seeded() {
    let a = Fractal { seed: 1, ..Fractal::default() }.prepare();
    let b = Fractal { seed: 1, ..Fractal::default() }.prepare();
    let c = Fractal { seed: 2, ..Fractal::default() }.prepare();
    let p = Vec3::new(0.5, 0.25, 0.125);
    assert_eq!(a.value3(p, 0.0).to_bits(), b.value3(p, 0.0).to_bits());
    assert_ne!(a.value3(p, 0.0), c.value3(p, 0.0));
}

#[test]
fn bad_settings_are_clamped_not_panicking() {
    let f = Fractal {
        octaves: f32::NAN,
        scale: -1.0,
        size_ratio: 7.0,
        amplitude_ratio: f32::INFINITY,
        ..Fractal::default()
    }
    .prepare();
    assert!(f.value3(Vec3::ONE, 0.0).is_finite());
    let f = Fractal { octaves: 100.0, ..Fractal::default() }.prepare();
    assert_eq!(f.octave_count(), MAX_OCTAVES);
}

#[test]
fn every_level_gives_the_same_bits_over_many_chunks() {
    // Several 512-point chunks and a ragged tail, footprints from none to
    // coarser than every octave: the AVX-512 fBm kernels (values, and values
    // with gradients), the AVX2 and the scalar loops must agree bit for bit.
    let mut rng = SplitMix64::new(41);
    let n = 3 * 512 + 37;
    let mut pts: Vec<Vec3> = (0..n).map(|_| random_point(&mut rng) * 7.0).collect();
    // Far and non-finite coordinates, alone in a vector of ordinary points
    // and filling whole vectors: the kernels skip the lattice's coordinate
    // clamp only where it changes nothing.
    let far = [3.0e8, -5.4e8, 6.0e8, 1.2e9, -1.5e9, -1.0e12, f32::MAX, f32::INFINITY, f32::NEG_INFINITY, f32::NAN];
    for (i, &c) in far.iter().enumerate() {
        pts[40 * i + 3][i % 3] = c;
        for lane in 0..16 {
            pts[1024 + 16 * i + lane][(i + lane) % 3] = c;
        }
    }
    // And a whole run of coordinates around the limit, 2^30.
    for (i, p) in pts[1200..1500].iter_mut().enumerate() {
        p[i % 3] = (0.5 + i as f32 / 100.0) * 1.0e9;
    }
    let fps: Vec<f32> = (0..n).map(|i| if i % 5 == 0 { 0.0 } else { rng.range(0.0, 0.5) }).collect();
    let axis = |k: usize| pts.iter().map(|p| p[k]).collect::<Vec<f32>>();
    let (x, y, z) = (axis(0), axis(1), axis(2));
    // One octave too: there a far coordinate's result is not hidden by the
    // NaN of a finer octave beyond every limit.
    for (kind, octaves) in kinds().into_iter().map(|k| (k, 7.5)).chain([(FractalKind::Fbm, 1.0)]) {
        let f = Fractal { octaves, kind, ..Fractal::default() }.prepare();
        // Values alone, then values and gradients, as bits (every NaN as
        // one: a NaN coordinate gives NaN, whose payload may differ).
        let bits = |v: &f32| if v.is_nan() { u32::MAX } else { v.to_bits() };
        let at = |level, footprint: Footprint<'_>| {
            with_forced_level(level, || {
                let mut v = vec![0.0; n];
                f.values3_batch([&x, &y, &z], footprint, &mut v);
                let mut out: Vec<u32> = v.iter().map(bits).collect();
                let mut g = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
                let [gx, gy, gz] = &mut g;
                f.samples3_batch([&x, &y, &z], footprint, &mut v, [gx, gy, gz]);
                out.extend(v.iter().chain(&g[0]).chain(&g[1]).chain(&g[2]).map(bits));
                out
            })
        };
        for footprint in [Footprint::PerPoint(&fps), Footprint::Uniform(0.02), Footprint::None] {
            let reference = at(crate::simd::SimdLevel::Scalar, footprint);
            for level in available_levels() {
                assert_eq!(at(level, footprint), reference, "{kind:?} at {level:?}");
            }
        }
    }
}
