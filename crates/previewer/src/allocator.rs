//! The previewer's memory allocator: mimalloc, keeping what it frees.
//!
//! A render allocates and frees some twenty small buffers for every 16 × 16
//! tile it shades, from both of the pool's threads, and every render
//! allocates its full-size frame buffers again (12 MB each at 1024²).
//! glibc's malloc spent a tenth of a granite render on the small buffers
//! (`malloc`, `free`, and `calloc`'s memset), and handed the big ones back to
//! the system, whose fresh pages cost a 1024² first pass about 10 ms to
//! touch. mimalloc's thread-local free lists take the small ones in a few
//! instructions; told never to purge, it keeps the big ones for the next
//! render, at the cost of holding the largest render's memory while the
//! previewer runs.
//!
//! Declared in the library, so the app, its examples and its tests all run
//! on the allocator the figures were measured with.

use libmimalloc_sys::mi_option_t;

#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// mimalloc's `mi_option_purge_delay`: how long freed memory stays with the
/// process before it is returned to the system, in ms, -1 for never. Its
/// place in mimalloc's option enum, which keeps every place stable
/// (retired options stay as `deprecated_` entries); the sys crate names
/// only older options.
const PURGE_DELAY: mi_option_t = 15;

/// Asks the allocator to keep freed memory for the next render rather than
/// return it to the system (see the module's doc).
pub(crate) fn keep_freed_memory() {
    // SAFETY: sets one integer option of the allocator, which reads it
    // whenever it decides whether to purge; any value is valid.
    unsafe { libmimalloc_sys::mi_option_set(PURGE_DELAY, -1) };
}

/// The allocator's purge delay, as [`keep_freed_memory`] sets it.
#[cfg(test)]
fn purge_delay() -> std::ffi::c_long {
    // SAFETY: reads one integer option.
    unsafe { libmimalloc_sys::mi_option_get(PURGE_DELAY) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_option_set_is_mimallocs_purge_delay() {
        // The place was read from the headers of mimalloc 2 and 3; another
        // major version must be checked again before this passes.
        // SAFETY: reads a constant.
        let version = unsafe { libmimalloc_sys::mi_version() };
        // 30302 for 3.3.2; older releases said 219 for 2.1.9.
        let major = if version >= 10_000 { version / 10_000 } else { version / 100 };
        assert!((2..=3).contains(&major), "mimalloc {version}: check PURGE_DELAY's place");
        // The default delay is 1000 ms in version 3, 10 in version 2, or
        // already never if a worker started in this test process first.
        let before = purge_delay();
        assert!(before == 1000 || before == 10 || before == -1, "purge delay {before}");
        keep_freed_memory();
        assert_eq!(purge_delay(), -1);
    }

    #[test]
    fn the_global_allocator_is_mimalloc() {
        let b = Box::new([7u8; 64]);
        // SAFETY: asks whether a live pointer is in mimalloc's heap.
        assert!(unsafe { libmimalloc_sys::mi_is_in_heap_region(b.as_ptr().cast()) });
    }
}
