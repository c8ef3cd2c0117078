//! Tests of every basis against its definition: analytic gradients against
//! central differences, documented ranges, determinism, batch equality.

use glam::{Vec3, Vec4};

use super::*;
use crate::hash::{SplitMix64, spread_seed};
use crate::simd::available_levels;

fn all_bases() -> Vec<Basis> {
    let mut bases = vec![Basis::Gradient, Basis::Value, Basis::Simplex, Basis::Wave(WaveTable::sine())];
    for metric in [Metric::Euclidean, Metric::Manhattan, Metric::Chebyshev] {
        for output in [CellularOutput::F1, CellularOutput::F2, CellularOutput::F2MinusF1] {
            bases.push(Basis::Cellular(CellularConfig { metric, output, jitter: 0.9 }));
        }
    }
    bases
}

fn random_point3(rng: &mut SplitMix64, extent: f32) -> Vec3 {
    Vec3::new(rng.range(-extent, extent), rng.range(-extent, extent), rng.range(-extent, extent))
}

/// Cellular distances have creases on cell borders (F1) and where the second
/// and third nearest points swap (F2); Manhattan and Chebyshev distances also
/// crease where a coordinate difference changes sign or the largest axis
/// changes. A central difference straddling a crease disagrees with the
/// one-sided analytic gradient; such points are a few percent at h = 1e-3.
fn allowed_failures(basis: &Basis, samples: usize) -> usize {
    match basis {
        Basis::Cellular(CellularConfig { metric: Metric::Euclidean, .. }) => samples / 50,
        Basis::Cellular(_) => samples / 20,
        _ => 0,
    }
}

#[test]
fn gradients3_match_central_differences() {
    for basis in all_bases() {
        let noise = Noise::new(basis.clone(), 11);
        let mut rng = SplitMix64::new(5);
        let h = 1e-3;
        let samples = 4000;
        let mut failures = 0;
        for _ in 0..samples {
            let p = random_point3(&mut rng, 20.0);
            let s = noise.sample3(p);
            let fd = Vec3::new(
                noise.value3(p + Vec3::X * h) - noise.value3(p - Vec3::X * h),
                noise.value3(p + Vec3::Y * h) - noise.value3(p - Vec3::Y * h),
                noise.value3(p + Vec3::Z * h) - noise.value3(p - Vec3::Z * h),
            ) / (2.0 * h);
            // f32 round-off in the differences is about 1e-7 / 1e-3 = 1e-4 per unit value.
            if (fd - s.grad).length() > 2e-2 * (1.0 + s.grad.length()) {
                failures += 1;
                assert!(fd.length() < 4.5, "{basis:?}: value jumps at {p}: {fd}");
            }
        }
        assert!(
            failures <= allowed_failures(&basis, samples),
            "{basis:?}: {failures} of {samples} gradients differ from central differences"
        );
    }
}

#[test]
fn gradients4_match_central_differences() {
    for basis in all_bases() {
        let noise = Noise::new(basis.clone(), 12);
        let mut rng = SplitMix64::new(6);
        let h = 1e-3;
        let samples = 3000;
        let mut failures = 0;
        for _ in 0..samples {
            let p = random_point3(&mut rng, 20.0).extend(rng.range(-20.0, 20.0));
            let s = noise.sample4(p);
            let axes = [Vec4::X, Vec4::Y, Vec4::Z, Vec4::W];
            let fd = Vec4::from_array(axes.map(|a| (noise.value4(p + a * h) - noise.value4(p - a * h)) / (2.0 * h)));
            if (fd - s.grad).length() > 2e-2 * (1.0 + s.grad.length()) {
                failures += 1;
                // A crease averages two one-sided gradients (at most 4 long for
                // Manhattan F2 - F1 in 4D); a jump (a missed
                // feature point) would show as a huge difference quotient.
                assert!(fd.length() < 4.5, "{basis:?}: value jumps at {p}: {fd}");
            }
        }
        assert!(
            failures <= allowed_failures(&basis, samples),
            "{basis:?}: {failures} of {samples} 4D gradients differ from central differences"
        );
    }
}

#[test]
fn values_stay_in_documented_ranges() {
    let mut rng = SplitMix64::new(8);
    for basis in all_bases() {
        let noise = Noise::new(basis.clone(), 1);
        let (lo, hi) = match &basis {
            Basis::Cellular(c) => (0.0, c.metric.max_distance()),
            _ => (-1.0, 1.0),
        };
        for _ in 0..100_000 {
            let p = random_point3(&mut rng, 1000.0);
            let v3 = noise.value3(p);
            let v4 = noise.value4(p.extend(rng.range(-1000.0, 1000.0)));
            assert!((lo..=hi).contains(&v3), "{basis:?} 3D value {v3} at {p}");
            assert!((lo..=hi).contains(&v4), "{basis:?} 4D value {v4}");
        }
    }
}

#[test]
fn deterministic_per_seed_and_seeds_differ() {
    for basis in all_bases() {
        let a = Noise::new(basis.clone(), 3);
        let b = Noise::new(basis.clone(), 3);
        let c = Noise::new(basis.clone(), 4);
        let mut rng = SplitMix64::new(9);
        let mut differ = 0;
        for _ in 0..200 {
            let p = random_point3(&mut rng, 50.0);
            assert_eq!(a.value3(p).to_bits(), b.value3(p).to_bits());
            assert_eq!(a.value4(p.extend(0.5)).to_bits(), b.value4(p.extend(0.5)).to_bits());
            if (a.value3(p) - c.value3(p)).abs() > 1e-3 {
                differ += 1;
            }
        }
        assert!(differ > 150, "{basis:?}: seeds 3 and 4 agree at {} of 200 points", 200 - differ);
    }
}

#[test]
fn batches_equal_per_point_results_at_every_simd_level() {
    let mut rng = SplitMix64::new(10);
    let n = 203; // not a multiple of any vector width
    let pts: Vec<Vec4> = (0..n).map(|_| random_point3(&mut rng, 30.0).extend(rng.range(-5.0, 5.0))).collect();
    let (x, y, z, w): (Vec<f32>, Vec<f32>, Vec<f32>, Vec<f32>) = (
        pts.iter().map(|p| p.x).collect(),
        pts.iter().map(|p| p.y).collect(),
        pts.iter().map(|p| p.z).collect(),
        pts.iter().map(|p| p.w).collect(),
    );
    for basis in all_bases() {
        let noise = Noise::new(basis.clone(), 77);
        for level in available_levels() {
            let mut v = vec![0.0; n];
            let mut g = [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]];
            let [gx, gy, gz, gw] = &mut g;
            super::batch_at(level, || {
                noise.values3_batch(&x, &y, &z, &mut v);
            });
            for i in 0..n {
                assert_eq!(v[i].to_bits(), noise.value3(pts[i].truncate()).to_bits(), "{basis:?} {level:?}");
            }
            super::batch_at(level, || {
                noise.samples3_batch(&x, &y, &z, &mut v, [gx, gy, gz]);
            });
            for i in 0..n {
                let s = noise.sample3(pts[i].truncate());
                assert_eq!(v[i], s.value);
                assert_eq!(Vec3::new(gx[i], gy[i], gz[i]), s.grad, "{basis:?} {level:?}");
            }
            super::batch_at(level, || {
                noise.values4_batch(&x, &y, &z, &w, &mut v);
            });
            for i in 0..n {
                assert_eq!(v[i], noise.value4(pts[i]), "{basis:?} {level:?}");
            }
            super::batch_at(level, || {
                noise.samples4_batch([&x, &y, &z, &w], &mut v, [gx, gy, gz, gw]);
            });
            for i in 0..n {
                let s = noise.sample4(pts[i]);
                assert_eq!(v[i], s.value);
                assert_eq!(Vec4::new(gx[i], gy[i], gz[i], gw[i]), s.grad, "{basis:?} {level:?}");
            }
        }
    }
}

/// Jump of the second derivative along x across the lattice plane x = k:
/// second differences on each side, each extrapolated linearly to the plane
/// from two stencils that stay on that side.
fn second_derivative_jump(f: impl Fn(f32) -> f32, k: f32) -> f32 {
    // Small enough that the O(h²) extrapolation error is below f32 round-off.
    let h = 0.005;
    let at = |x: f32| (f(x + h) - 2.0 * f(x) + f(x - h)) / (h * h);
    let left = 2.0 * at(k - 1.5 * h) - at(k - 3.0 * h);
    let right = 2.0 * at(k + 1.5 * h) - at(k + 3.0 * h);
    (right - left).abs()
}

#[test]
fn quintic_fade_leaves_no_creases_on_lattice_planes() {
    let cubic = |t: f32| (t * t * (3.0 - 2.0 * t), 6.0 * t * (1.0 - t));
    let seed = spread_seed(21);
    let mut rng = SplitMix64::new(12);
    let (mut worst_quintic, mut mean_cubic) = (0.0f32, 0.0f32);
    let trials = 400;
    for _ in 0..trials {
        // Near the origin, where f32 coordinates are finest.
        let (y, z) = (rng.range(-2.0, 2.0), rng.range(-2.0, 2.0));
        let k = (rng.range(-2.0, 2.0)).floor();
        let quintic = |x: f32| gradient::gradient3::<false>(seed, x, y, z).value;
        let cubic_noise = |x: f32| gradient::gradient3_with_fade::<false>(seed, x, y, z, cubic).value;
        worst_quintic = worst_quintic.max(second_derivative_jump(quintic, k));
        mean_cubic += second_derivative_jump(cubic_noise, k) / trials as f32;
    }
    // The quintic's second derivative is continuous: what is left is O(h²)
    // and round-off (≈0.2 here). The cubic's jumps by a finite amount (its
    // fade's second derivative goes from -6 to +6 across the plane): ≈4.
    assert!(worst_quintic < 0.3, "quintic second derivative jumps by {worst_quintic}");
    assert!(
        worst_quintic < 0.1 * mean_cubic,
        "quintic worst jump {worst_quintic} is not small beside the cubic's mean {mean_cubic}"
    );
}

/// Simplex kernels must not reach past the simplex that owns their corner,
/// or the noise jumps where the simplex changes. Brute force: sum the kernels
/// of every lattice corner near the point and compare with the four-corner
/// (five in 4D) sum.
#[test]
fn simplex_kernels_stay_inside_their_simplices() {
    let seed = spread_seed(4);
    let mut rng = SplitMix64::new(13);
    for _ in 0..2000 {
        let p = random_point3(&mut rng, 10.0);
        let fast = simplex::simplex3::<false>(seed, p.x, p.y, p.z).value;
        let slow = simplex::brute_force3(seed, p.to_array());
        assert!((fast - slow).abs() < 1e-5, "3D at {p}: {fast} vs {slow}");
        let q = p.extend(rng.range(-10.0, 10.0));
        let fast = simplex::simplex4::<false>(seed, q.x, q.y, q.z, q.w).value;
        let slow = simplex::brute_force4(seed, q.to_array());
        assert!((fast - slow).abs() < 1e-5, "4D at {q}: {fast} vs {slow}");
    }
}

#[test]
fn cellular_border_is_the_distance_to_the_voronoi_boundary() {
    // Walk from the point in many directions; the first point whose nearest
    // site changes is on the boundary. The exact border distance is the
    // shortest such walk.
    let cfg = CellularConfig::default();
    let mut rng = SplitMix64::new(14);
    for _ in 0..100 {
        let p = random_point3(&mut rng, 20.0);
        let s = cellular3(p, 2, &cfg);
        let mut shortest = f32::INFINITY;
        for _ in 0..400 {
            let dir = random_point3(&mut rng, 1.0).normalize_or_zero();
            if dir == Vec3::ZERO {
                continue;
            }
            let (mut lo, mut hi) = (0.0f32, 3.0f32);
            if cellular3(p + dir * hi, 2, &cfg).cell_id == s.cell_id {
                continue;
            }
            for _ in 0..30 {
                let mid = 0.5 * (lo + hi);
                if cellular3(p + dir * mid, 2, &cfg).cell_id == s.cell_id {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            shortest = shortest.min(hi);
        }
        // Sampled directions never undercut the exact distance, and the best of
        // 400 comes close to it.
        assert!(shortest >= s.border - 1e-4, "walk {shortest} < border {}", s.border);
        assert!(shortest <= s.border + 0.05 + 0.1 * s.border, "walk {shortest} vs border {}", s.border);
    }
}

#[test]
fn cellular_f1_is_the_nearest_site_and_ids_are_stable() {
    let cfg = CellularConfig::default();
    let mut rng = SplitMix64::new(15);
    for _ in 0..500 {
        let p = random_point3(&mut rng, 30.0);
        let s = cellular3(p, 9, &cfg);
        assert!((s.f1 - (p - s.site).length()).abs() < 1e-5);
        assert!(s.f1 <= s.f2);
        // A point a little toward the site stays in the same cell.
        let q = p + (s.site - p) * 0.1;
        assert_eq!(cellular3(q, 9, &cfg).cell_id, s.cell_id);
    }
}

#[test]
fn cellular_batches_equal_the_per_point_search_with_its_border() {
    let n = 16 * 26 + 7;
    let p = hard_points(31, n, 30.0);
    for metric in [Metric::Euclidean, Metric::Manhattan, Metric::Chebyshev] {
        for jitter in [0.0, 0.9, 1.0] {
            let cfg = CellularConfig { metric, jitter, ..CellularConfig::default() };
            for level in available_levels() {
                let mut out = vec![cellular3(Vec3::ZERO, 0, &cfg); n];
                super::batch_at(level, || cellular3_batch([&p[0], &p[1], &p[2]], 5, &cfg, &mut out));
                for (l, o) in out.iter().enumerate() {
                    let e = cellular3(Vec3::new(p[0][l], p[1][l], p[2][l]), 5, &cfg);
                    let bits = |s: &CellSample3| {
                        [s.f1, s.f2, s.border]
                            .into_iter()
                            .chain(s.grad_f1.to_array())
                            .chain(s.grad_f2.to_array())
                            .chain(s.site.to_array())
                            .chain(s.border_grad.to_array())
                            .map(f32::to_bits)
                            .collect::<Vec<_>>()
                    };
                    assert!(
                        bits(o) == bits(&e) && o.cell_id == e.cell_id,
                        "{metric:?} {jitter} {level:?} lane {l}: {o:?} vs {e:?}"
                    );
                }
            }
        }
    }
}
