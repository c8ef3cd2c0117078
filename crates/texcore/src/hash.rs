//! Integer hashing for lattice noise and a small seeded generator for
//! precomputed tables.
//!
//! Lattice cells are hashed by multiplying their integer coordinates by large
//! primes and mixing (as FastNoise2 does) instead of indexing a permutation
//! table: there are no table gathers, so the batch loops vectorize, and every
//! seed is a different noise rather than one of 256.

/// Per-axis primes; consecutive lattice coordinates differ by one prime, so
/// `(x + 1) * P == x * P + P` saves a multiply per neighbour.
pub(crate) const PRIME_X: i32 = 501_125_321;
pub(crate) const PRIME_Y: i32 = 1_136_930_381;
pub(crate) const PRIME_Z: i32 = 1_720_413_743;
pub(crate) const PRIME_W: i32 = 1_066_037_191;

/// The odd multiplier [`mix`] spreads the bits with.
pub(crate) const MIX_MULTIPLIER: i32 = 0x27d4_eb2d;

/// Mixes pre-multiplied lattice coordinates with the seed into 32 random bits.
#[inline(always)]
pub(crate) fn mix(seed: i32, hashed_coords: i32) -> i32 {
    let h = (seed ^ hashed_coords).wrapping_mul(MIX_MULTIPLIER);
    // Logical shift: an arithmetic one would copy the sign bit and the xor
    // would then always clear it.
    h ^ ((h as u32) >> 15) as i32
}

/// Hash of a 3D lattice point whose coordinates are already multiplied by the
/// primes.
#[inline(always)]
pub(crate) fn hash3(seed: i32, xp: i32, yp: i32, zp: i32) -> i32 {
    mix(seed, xp ^ yp ^ zp)
}

/// Hash of a 4D lattice point whose coordinates are already multiplied by the
/// primes.
#[inline(always)]
pub(crate) fn hash4(seed: i32, xp: i32, yp: i32, zp: i32, wp: i32) -> i32 {
    mix(seed, xp ^ yp ^ zp ^ wp)
}

/// Maps 32 hash bits to a float in [-1, 1).
#[inline(always)]
pub(crate) fn to_unit_signed(h: i32) -> f32 {
    // i32 -> f32 rounds to 24 bits, which is all the precision needed here.
    h as f32 * (1.0 / 2_147_483_648.0)
}

/// Maps 10 hash bits (starting at `shift`) to a float in [0, 1].
#[inline(always)]
pub(crate) fn bits_to_unit(h: i32, shift: u32) -> f32 {
    ((h >> shift) & 0x3ff) as f32 * (1.0 / 1023.0)
}

/// Lattice coordinates are clamped to ±2^30; beyond that an f32 has no
/// fractional bits left anyway.
pub(crate) const COORD_LIMIT: f32 = 1_073_741_824.0;

/// `floor(x)` as an integer, without a libm call (the baseline x86-64 target
/// has no rounding instruction) and branch-free so loops vectorize. NaN maps
/// to -2^30.
#[inline(always)]
pub(crate) fn floor_to_int(x: f32) -> i32 {
    // `as i32` saturates, which LLVM scalarizes lane by lane; clamping first
    // (f32::max drops NaN) makes the unchecked conversion sound and one
    // vector instruction.
    #[allow(clippy::manual_clamp)] // clamp would pass NaN through
    let clamped = x.max(-COORD_LIMIT).min(COORD_LIMIT);
    // SAFETY: `clamped` is finite and within i32's range.
    let i: i32 = unsafe { clamped.to_int_unchecked() };
    i - i32::from(clamped < i as f32)
}

/// The seed as the signed integer the hashes mix in; seed 0 and seed 1 must
/// differ after mixing, so the seed is spread by a large odd constant.
#[inline(always)]
pub(crate) fn spread_seed(seed: u32) -> i32 {
    (seed.wrapping_mul(0x9e37_79b9) ^ 0x5bd1_e995) as i32
}

/// The jitter of subsample `k` of pixel or texel (x, y), in [0, 1)²: the
/// same for the same arguments, independent between pixels and
/// subsamples. Preview antialiasing and bake filtering both use it.
#[must_use]
#[inline]
pub fn pixel_jitter(x: usize, y: usize, k: usize) -> (f32, f32) {
    jitter_from_seed(jitter_seed(x, y, k))
}

/// The generator seed `pixel_jitter` (each pixel's antialiasing offsets) starts from; with
/// [`jitter_from_seed`], batches can compute seeds and jitters in separate
/// loops, the second of which vectorizes.
#[must_use]
#[inline]
pub fn jitter_seed(x: usize, y: usize, k: usize) -> u64 {
    ((y as u64) << 32 | x as u64) ^ (k as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15)
}

/// The jitter of a [`jitter_seed`]: the first two floats of its SplitMix64
/// sequence.
#[must_use]
#[inline]
pub fn jitter_from_seed(seed: u64) -> (f32, f32) {
    let mut rng = SplitMix64::new(seed);
    (rng.next_f32(), rng.next_f32())
}

/// SplitMix64: a tiny, high-quality, seedable generator for one-time tables
/// (rotations, sample points, pip positions) and subsample jitter.
#[derive(Clone, Debug)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator whose whole sequence is fixed by `seed`.
    #[must_use]
    #[inline]
    pub const fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// The next 64 random bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// A uniform float in [0, 1).
    #[inline]
    pub fn next_f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 * (1.0 / 16_777_216.0)
    }

    /// A uniform double in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
    }

    /// A uniform float in [lo, hi).
    pub fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.next_f32()
    }

    /// A standard normal deviate (Box-Muller).
    pub fn next_gaussian(&mut self) -> f64 {
        let u1 = self.next_f64().max(1e-300);
        let u2 = self.next_f64();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floor_to_int_matches_floor() {
        for &x in &[-2.5f32, -2.0, -1.0e-7, 0.0, 0.3, 1.0, 7.999, -7.999, 123456.5] {
            assert_eq!(floor_to_int(x), x.floor() as i32, "x = {x}");
        }
        assert_eq!(floor_to_int(f32::NAN), -(1 << 30));
        assert_eq!(floor_to_int(f32::INFINITY), 1 << 30);
        assert_eq!(floor_to_int(-1e20), -(1 << 30));
    }

    #[test]
    fn splitmix_is_deterministic_and_uniformish() {
        let mut a = SplitMix64::new(7);
        let mut b = SplitMix64::new(7);
        let mut sum = 0.0;
        for _ in 0..10_000 {
            let x = a.next_f32();
            assert_eq!(x, b.next_f32());
            assert!((0.0..1.0).contains(&x));
            sum += x;
        }
        assert!((sum / 10_000.0 - 0.5).abs() < 0.02);
    }

    #[test]
    fn hash_bits_are_balanced() {
        // Every bit, the sign bit included, is set about half the time.
        let mut counts = [0u32; 32];
        for i in 0..4096i32 {
            let h = hash3(spread_seed(3), i.wrapping_mul(PRIME_X), (i / 7).wrapping_mul(PRIME_Y), 0);
            for (b, c) in counts.iter_mut().enumerate() {
                *c += ((h as u32) >> b) & 1;
            }
        }
        for (b, &c) in counts.iter().enumerate() {
            assert!((1700..2400).contains(&c), "bit {b} set {c} times of 4096");
        }
    }

    #[test]
    fn nearby_seeds_hash_differently() {
        let h0 = hash3(spread_seed(0), 0, 0, 0);
        let h1 = hash3(spread_seed(1), 0, 0, 0);
        assert_ne!(h0, h1);
    }
}
