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
#[must_use]
pub fn simd_level() -> SimdLevel {
    match LEVEL.load(Ordering::Relaxed) {
        1 => SimdLevel::Scalar,
        2 => SimdLevel::Avx2,
        3 => SimdLevel::Avx512,
        _ => {
            let level = detect().min(requested());
            LEVEL.store(level as u8, Ordering::Relaxed);
            level
        }
    }
}

fn requested() -> SimdLevel {
    match std::env::var("PATINA_SIMD").as_deref() {
        Ok("scalar") => SimdLevel::Scalar,
        Ok("avx2") => SimdLevel::Avx2,
        _ => SimdLevel::Avx512,
    }
}

fn detect() -> SimdLevel {
    #[cfg(target_arch = "x86_64")]
    {
        if is_x86_feature_detected!("avx512f")
            && is_x86_feature_detected!("avx512vl")
            && is_x86_feature_detected!("avx512bw")
            && is_x86_feature_detected!("avx512dq")
            && is_x86_feature_detected!("avx2")
            && is_x86_feature_detected!("fma")
        {
            return SimdLevel::Avx512;
        }
        if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") {
            return SimdLevel::Avx2;
        }
    }
    SimdLevel::Scalar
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
