//! Run-time choice of the instruction set for batch loops.
//!
//! Batch loops are written once as plain scalar Rust over slices, with every
//! per-point kernel `#[inline(always)]` and branch-free, and `multiversion!`
//! compiles them into functions for AVX-512 and AVX2 as well, chosen at run
//! time, so LLVM vectorizes the same code 16 or 8 points at a time.
//!
//! Rust never fuses `a * b + c` into an FMA on its own, so every path rounds
//! identically: the scalar, AVX2 and AVX-512 paths give bit-identical results
//! and a preset renders the same pixels on any x86-64 machine.

use std::sync::atomic::{AtomicU8, Ordering};

pub(crate) mod gather;

/// The instruction sets batch loops are compiled for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum SimdLevel {
    /// Baseline code for any processor.
    Scalar = 1,
    /// 8 lanes of f32.
    Avx2 = 2,
    /// 16 lanes of f32.
    Avx512 = 3,
}

static LEVEL: AtomicU8 = AtomicU8::new(0);

/// The level batch loops run at: the best the processor supports, lowered by
/// the environment variable `PATINA_SIMD` (`scalar`, `avx2` or `avx512`).
///
/// Inlined, so a hot loop that asks (the relight, once per chunk) reads
/// one byte instead of calling out, which would spill its vector
/// registers around the call.
#[inline]
#[must_use]
pub fn simd_level() -> SimdLevel {
    match LEVEL.load(Ordering::Relaxed) {
        1 => SimdLevel::Scalar,
        2 => SimdLevel::Avx2,
        3 => SimdLevel::Avx512,
        _ => first_simd_level(),
    }
}

/// [`simd_level`]'s first call: detects the level and remembers it.
#[cold]
#[inline(never)]
fn first_simd_level() -> SimdLevel {
    let level = detect().min(requested());
    LEVEL.store(level as u8, Ordering::Relaxed);
    level
}

fn requested() -> SimdLevel {
    match std::env::var("PATINA_SIMD").as_deref() {
        Ok("scalar") => SimdLevel::Scalar,
        Ok("avx2") => SimdLevel::Avx2,
        _ => SimdLevel::Avx512,
    }
}

/// The features each level's functions are compiled with: exactly the
/// lists in [`multiversion!`]'s and the AVX-512 kernels'
/// `#[target_feature(enable = ...)]` attributes (an attribute takes only a
/// literal), all checked before the level is chosen.
const AVX512_FEATURES: [&str; 8] = ["avx512f", "avx512vl", "avx512bw", "avx512dq", "avx2", "fma", "bmi1", "bmi2"];
const AVX2_FEATURES: [&str; 4] = ["avx2", "fma", "bmi1", "bmi2"];

fn detect() -> SimdLevel {
    if AVX512_FEATURES.iter().all(|f| has_feature(f)) {
        return SimdLevel::Avx512;
    }
    if AVX2_FEATURES.iter().all(|f| has_feature(f)) {
        return SimdLevel::Avx2;
    }
    SimdLevel::Scalar
}

/// Whether the processor has feature `name` (one of the lists above).
fn has_feature(name: &str) -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        match name {
            "avx512f" => is_x86_feature_detected!("avx512f"),
            "avx512vl" => is_x86_feature_detected!("avx512vl"),
            "avx512bw" => is_x86_feature_detected!("avx512bw"),
            "avx512dq" => is_x86_feature_detected!("avx512dq"),
            "avx2" => is_x86_feature_detected!("avx2"),
            "fma" => is_x86_feature_detected!("fma"),
            "bmi1" => is_x86_feature_detected!("bmi1"),
            "bmi2" => is_x86_feature_detected!("bmi2"),
            _ => false,
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = name;
        false
    }
}

/// Whether batch calls run their AVX-512 code right now: the one test
/// every hand-written AVX-512 entry point (texcore's and the bake's)
/// makes before its `unsafe` call. It is true only when the processor has
/// every feature those functions enable (the `AVX512_FEATURES` list).
#[inline]
#[must_use]
pub fn avx512_active() -> bool {
    current_level() == SimdLevel::Avx512
}

/// The level batch calls run at right now: [`simd_level`], or in tests the
/// level a test pinned for its thread.
#[inline]
pub(crate) fn current_level() -> SimdLevel {
    #[cfg(test)]
    if let Some(level) = FORCED.with(std::cell::Cell::get) {
        return level.min(detect());
    }
    simd_level()
}

#[cfg(test)]
thread_local! {
    static FORCED: std::cell::Cell<Option<SimdLevel>> = const { std::cell::Cell::new(None) };
}

/// Runs `job` with every batch call on this thread pinned to `level`.
#[cfg(test)]
pub(crate) fn with_forced_level<R>(level: SimdLevel, job: impl FnOnce() -> R) -> R {
    FORCED.with(|f| f.set(Some(level)));
    let r = job();
    FORCED.with(|f| f.set(None));
    r
}

/// Defines a generic batch function whose body is compiled three times: for
/// AVX-512, for AVX2 and for the baseline, and picks one at run time.
///
/// The body becomes an `#[inline(always)]` function called from inside each
/// `#[target_feature]` wrapper, so it and every `#[inline(always)]` kernel it
/// calls are compiled, and their loops vectorized, for that instruction set.
macro_rules! multiversion {
    (
        $(#[$meta:meta])*
        $vis:vis fn $name:ident<$($g:ident: $bound:path),*>($($arg:ident: $ty:ty),* $(,)?) $body:block
    ) => {
        $(#[$meta])*
        $vis fn $name<$($g: $bound),*>($($arg: $ty),*) {
            #[inline(always)]
            fn body<$($g: $bound),*>($($arg: $ty),*) $body
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx512f,avx512vl,avx512bw,avx512dq,avx2,fma,bmi1,bmi2")]
            fn avx512<$($g: $bound),*>($($arg: $ty),*) {
                body($($arg),*)
            }
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx2,fma,bmi1,bmi2")]
            fn avx2<$($g: $bound),*>($($arg: $ty),*) {
                body($($arg),*)
            }
            match $crate::simd::current_level() {
                #[cfg(target_arch = "x86_64")]
                // SAFETY: current_level never exceeds what the processor has.
                $crate::simd::SimdLevel::Avx512 => unsafe { avx512($($arg),*) },
                #[cfg(target_arch = "x86_64")]
                // SAFETY: as above.
                $crate::simd::SimdLevel::Avx2 => unsafe { avx2($($arg),*) },
                _ => body($($arg),*),
            }
        }
    };
}
pub(crate) use multiversion;

/// Every level this processor can run, lowest first (for tests that compare
/// the paths).
#[must_use]
pub fn available_levels() -> Vec<SimdLevel> {
    [SimdLevel::Scalar, SimdLevel::Avx2, SimdLevel::Avx512].into_iter().filter(|&l| l <= detect()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The features listed in every target-feature attribute of `source`
    /// (its comma-separated literal).
    fn enabled_features(source: &str) -> Vec<Vec<String>> {
        // Built from pieces so that this line is not itself a match.
        let marker = ["#[", "target_feature(enable = \""].concat();
        source
            .match_indices(&marker)
            .map(|(at, _)| {
                let rest = &source[at + marker.len()..];
                rest[..rest.find('"').expect("a closing quote")].split(',').map(str::to_owned).collect()
            })
            .collect()
    }

    #[test]
    fn every_multiversioned_function_enables_only_checked_features() {
        // An AVX-512 function that enabled a feature `detect` does not
        // check could run, and fault, on a processor without it.
        let sources = [
            include_str!("simd.rs"),
            include_str!("noise/gradient_avx512.rs"),
            include_str!("equalize.rs"),
            include_str!("../../bake/src/spec.rs"),
        ];
        let mut attributes = 0;
        for source in sources {
            for features in enabled_features(source) {
                attributes += 1;
                let checked: &[&str] =
                    if features.iter().any(|f| f.starts_with("avx512")) { &AVX512_FEATURES } else { &AVX2_FEATURES };
                for f in &features {
                    assert!(checked.contains(&f.as_str()), "{f} is enabled but not checked ({features:?})");
                }
            }
        }
        assert!(attributes >= 10, "found {attributes} attributes");
    }
}
