//! Large zeroed `f64` buffers whose pages are cheap to touch the first time.
//!
//! A run's biggest buffers (the track synthesis' node elevations and slopes, 2 MB each at
//! 300 km/h, and each synthesis task's sub-spectrum and sub-transform, 2 MB) are fresh memory,
//! written once. Each 4-KiB page then costs the kernel a fault on its first write (about 2200
//! faults for the coach at 300 km/h, a large share of the sub-transform phase: the numbers are
//! in docs/performance.md). Backed by 2-MiB transparent huge pages the same memory takes one
//! fault per 2 MiB.
//!
//! So on Linux a [`PageBuffer`] of at least half a huge page (1 MiB) is an anonymous mapping
//! of its own (zero-filled by the kernel, nothing written before the first use), 2-MiB aligned,
//! advised `MADV_HUGEPAGE` over the huge pages it spans (`madvise`: honoured when transparent
//! huge pages are `always` or `madvise`, ignored otherwise). The last huge page may reach past
//! the data: zeroing 2 MiB at once costs less than the 256 or more faults of the 4-KiB pages it
//! replaces, at the price of up to 2 MiB more resident memory per buffer (the synthesis' are
//! 2.07 MB, just under one huge page). Smaller buffers, and every buffer elsewhere, are an
//! ordinary zeroed `Vec`. Only the placement changes: the values, and so every result, are the
//! same bits either way.
//!
//! **Reuse.** A buffer is made from a [`PagePool`], an explicit workspace that a run or a
//! sweep owns and passes down (to the track synthesis): a dropped mapping goes back to its
//! pool, which keeps up to its capacity of them and hands them to the next buffer that fits,
//! zeroed again (its pages are already there: a `memset`, no faults). A sweep, whose runs make
//! the same buffers over and over, so faults once per buffer its threads hold at a time, as the
//! heap allocator's reuse of freed memory did before; unmapping and faulting afresh every run
//! made the 145-run sweep 12 % slower (docs/performance.md). Nothing is kept outside a pool:
//! when the last handle to a pool goes, so do its mappings.

use std::ops::{Deref, DerefMut};
use std::sync::{Arc, Mutex};

/// Dropped mappings kept for reuse by the buffers made from this pool (a handle: clones share
/// one pool, across threads). A run or a sweep owns one and passes it down.
#[derive(Clone)]
pub struct PagePool {
    #[cfg(target_os = "linux")]
    spare: Arc<Mutex<Vec<mapped::Mapping>>>,
    #[cfg(not(target_os = "linux"))]
    spare: Arc<Mutex<Vec<()>>>,
    capacity: usize,
}

impl PagePool {
    /// A pool keeping up to `capacity` dropped mappings.
    pub fn with_capacity(capacity: usize) -> PagePool {
        PagePool {
            spare: Arc::new(Mutex::new(Vec::new())),
            capacity,
        }
    }

    /// Mappings kept now.
    pub fn kept(&self) -> usize {
        self.spare.lock().map_or(0, |s| s.len())
    }
}

impl Default for PagePool {
    /// [`SPARE`] mappings for each thread of the current rayon pool (each runs a run, or a
    /// synthesis task, at a time).
    fn default() -> PagePool {
        PagePool::with_capacity(SPARE * rayon::current_num_threads().max(1))
    }
}

impl std::fmt::Debug for PagePool {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PagePool")
            .field("kept", &self.kept())
            .field("capacity", &self.capacity)
            .finish()
    }
}

/// A fixed-length, zero-initialised `f64` buffer (see the [module docs](self)); dereferences
/// to a slice.
pub struct PageBuffer(Repr);

enum Repr {
    Heap(Vec<f64>),
    /// A mapping and the pool it goes back to.
    #[cfg(target_os = "linux")]
    Mapped(mapped::Mapping, PagePool),
}

impl PageBuffer {
    /// `len` zeros, in a mapping from `pool` when it has one that fits.
    pub fn zeroed(len: usize, pool: &PagePool) -> PageBuffer {
        #[cfg(target_os = "linux")]
        if let Some(m) = mapped::Mapping::zeroed(len, pool) {
            return PageBuffer(Repr::Mapped(m, pool.clone()));
        }
        #[cfg(not(target_os = "linux"))]
        let _ = pool;
        PageBuffer(Repr::Heap(vec![0.0; len]))
    }

    /// Whether the buffer is a mapping of its own, advised for huge pages (Linux, ≥ 1 MiB).
    pub fn is_mapped(&self) -> bool {
        !matches!(self.0, Repr::Heap(_))
    }
}

impl From<Vec<f64>> for PageBuffer {
    /// The vector itself (no copy).
    fn from(v: Vec<f64>) -> PageBuffer {
        PageBuffer(Repr::Heap(v))
    }
}

impl Deref for PageBuffer {
    type Target = [f64];
    #[inline]
    fn deref(&self) -> &[f64] {
        match &self.0 {
            Repr::Heap(v) => v,
            #[cfg(target_os = "linux")]
            Repr::Mapped(m, _) => m.as_slice(),
        }
    }
}

impl DerefMut for PageBuffer {
    #[inline]
    fn deref_mut(&mut self) -> &mut [f64] {
        match &mut self.0 {
            Repr::Heap(v) => v,
            #[cfg(target_os = "linux")]
            Repr::Mapped(m, _) => m.as_mut_slice(),
        }
    }
}

impl Drop for PageBuffer {
    fn drop(&mut self) {
        #[cfg(target_os = "linux")]
        if let Repr::Mapped(m, pool) = std::mem::replace(&mut self.0, Repr::Heap(Vec::new())) {
            mapped::keep(m, &pool);
        }
    }
}

/// Dropped mappings a pool keeps per thread by default.
pub const SPARE: usize = 4;

impl Clone for PageBuffer {
    /// A copy, from the same pool.
    fn clone(&self) -> PageBuffer {
        let mut copy = match &self.0 {
            Repr::Heap(v) => PageBuffer(Repr::Heap(vec![0.0; v.len()])),
            #[cfg(target_os = "linux")]
            Repr::Mapped(_, pool) => PageBuffer::zeroed(self.len(), pool),
        };
        copy.copy_from_slice(self);
        copy
    }
}

impl std::fmt::Debug for PageBuffer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.deref().fmt(f)
    }
}

impl PartialEq for PageBuffer {
    fn eq(&self, other: &PageBuffer) -> bool {
        self.deref() == other.deref()
    }
}

#[cfg(target_os = "linux")]
mod mapped {
    use std::ptr::NonNull;

    /// The transparent huge page size of x86_64 and of aarch64 with 4-KiB base pages.
    pub(super) const HUGE: usize = 2 << 20;

    /// An anonymous private mapping holding `len` `f64`s from a 2-MiB boundary.
    pub(super) struct Mapping {
        base: NonNull<libc::c_void>,
        map_len: usize,
        data: NonNull<f64>,
        /// Bytes from `data` advised for huge pages: room for up to this many bytes.
        spanned: usize,
        len: usize,
    }

    /// Keeps `m` in `pool` for its next buffer, up to its capacity (unmapped beyond).
    pub(super) fn keep(m: Mapping, pool: &super::PagePool) {
        if let Ok(mut spare) = pool.spare.lock()
            && spare.len() < pool.capacity
        {
            spare.push(m);
        }
    }

    // SAFETY: the mapping is owned by this value alone (like a `Vec`'s allocation): shared
    // references only read it, and writing needs `&mut`.
    unsafe impl Send for Mapping {}
    unsafe impl Sync for Mapping {}

    impl Mapping {
        /// `None` below half a huge page, or when the kernel refuses the mapping (the caller
        /// then allocates on the heap).
        pub(super) fn zeroed(len: usize, pool: &super::PagePool) -> Option<Mapping> {
            let bytes = len.checked_mul(size_of::<f64>())?;
            if bytes < HUGE / 2 {
                return None;
            }
            // The huge pages the data spans, and one more so that it can start on a boundary.
            let spanned = bytes.checked_next_multiple_of(HUGE)?;
            let map_len = spanned.checked_add(HUGE)?;
            // A kept mapping with room (the smallest), zeroed again.
            let reused = pool.spare.lock().ok().and_then(|mut spare| {
                let best = (0..spare.len())
                    .filter(|&i| spare[i].spanned >= spanned)
                    .min_by_key(|&i| spare[i].spanned)?;
                Some(spare.swap_remove(best))
            });
            if let Some(mut m) = reused {
                m.len = len;
                m.as_mut_slice().fill(0.0);
                return Some(m);
            }
            // SAFETY: a new anonymous private mapping (no address hint, no file): it aliases
            // nothing; the kernel fills it with zeros when it is first touched.
            let base = unsafe {
                libc::mmap(
                    std::ptr::null_mut(),
                    map_len,
                    libc::PROT_READ | libc::PROT_WRITE,
                    libc::MAP_PRIVATE | libc::MAP_ANONYMOUS,
                    -1,
                    0,
                )
            };
            if base == libc::MAP_FAILED {
                return None;
            }
            let base = NonNull::new(base)?;
            let skip = base.as_ptr().cast::<u8>().align_offset(HUGE);
            // SAFETY: skip < HUGE, so `spanned` bytes from there lie inside the mapping.
            let data = unsafe { base.cast::<u8>().add(skip) };
            // Advice only: an error (e.g. a kernel without THP) leaves ordinary pages.
            // SAFETY: the range lies inside the mapping this value owns.
            unsafe {
                libc::madvise(data.as_ptr().cast(), spanned, libc::MADV_HUGEPAGE);
            }
            Some(Mapping {
                base,
                map_len,
                data: data.cast(),
                spanned,
                len,
            })
        }

        #[inline]
        pub(super) fn as_slice(&self) -> &[f64] {
            // SAFETY: `len` initialised (zero-filled, then only written as f64) values, aligned
            // (2-MiB boundary), inside the mapping owned by `self`.
            unsafe { std::slice::from_raw_parts(self.data.as_ptr(), self.len) }
        }

        #[inline]
        pub(super) fn as_mut_slice(&mut self) -> &mut [f64] {
            // SAFETY: as `as_slice`, borrowed mutably through `&mut self`.
            unsafe { std::slice::from_raw_parts_mut(self.data.as_ptr(), self.len) }
        }
    }

    impl Drop for Mapping {
        fn drop(&mut self) {
            // SAFETY: the mapping made in `zeroed`, unmapped once; no slice of it outlives
            // `self`.
            unsafe {
                libc::munmap(self.base.as_ptr(), self.map_len);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Zeros, writable, cloned and compared by value, small and large; a large one on Linux is
    /// its own mapping starting on a huge-page boundary.
    #[test]
    fn buffers_are_zeroed_writable_and_compare_by_value() {
        let pool = PagePool::with_capacity(SPARE);
        for len in [
            0usize,
            1,
            1000,
            (1 << 20) / 8 - 1,
            (1 << 20) / 8,
            259_200,
            600_000,
        ] {
            let mut b = PageBuffer::zeroed(len, &pool);
            assert_eq!(b.len(), len);
            assert!(b.iter().all(|&x| x == 0.0));
            for (i, x) in b.iter_mut().enumerate() {
                *x = i as f64 * 0.5;
            }
            let c = b.clone();
            assert_eq!(b, c);
            assert_eq!(
                c.last().copied(),
                len.checked_sub(1).map(|i| i as f64 * 0.5)
            );
            let large = len * 8 >= 1 << 20;
            #[cfg(target_os = "linux")]
            {
                assert_eq!(b.is_mapped(), large, "{len}");
                if large {
                    assert_eq!(b.as_ptr() as usize % (2 << 20), 0);
                }
            }
            #[cfg(not(target_os = "linux"))]
            let _ = large;
        }
        // A dropped mapping goes back to its pool and comes to the pool's next buffer that
        // fits, zeroed, on any thread; another pool does not see it; a pool keeps at most its
        // capacity.
        #[cfg(target_os = "linux")]
        {
            let pool = PagePool::with_capacity(1);
            let mut a = PageBuffer::zeroed(300_000, &pool);
            a.fill(1.0);
            let ptr = a.as_ptr();
            drop(a);
            assert_eq!(pool.kept(), 1);
            let other = PagePool::with_capacity(1);
            let elsewhere = PageBuffer::zeroed(200_000, &other);
            assert_ne!(elsewhere.as_ptr(), ptr);
            let shared = pool.clone();
            let b = std::thread::spawn(move || PageBuffer::zeroed(200_000, &shared))
                .join()
                .unwrap();
            assert_eq!(b.as_ptr(), ptr);
            assert!(b.iter().all(|&x| x == 0.0));
            assert_eq!(pool.kept(), 0);
            // Too large for the kept one: a new mapping.
            let c = PageBuffer::zeroed(600_000, &pool);
            assert_ne!(c.as_ptr(), ptr);
            assert_eq!(c.len(), 600_000);
            drop(b);
            drop(c);
            assert_eq!(pool.kept(), 1, "capacity 1");
        }
        let v = PageBuffer::from(vec![1.0, 2.0]);
        assert!(!v.is_mapped());
        assert_eq!(&v[..], &[1.0, 2.0]);
    }
}
