//! Allocation of the large dense matrices of the hydrodynamic solves (the RSS matrix and its
//! filament blocks).
//!
//! A fresh `3N x 3N` matrix is memory the process has never touched: with the kernel's 4 KiB
//! pages each page costs one page fault on its first write. On the benchmark VM (2 vCPUs,
//! Linux 6.18) touching a fresh 75 MB buffer page by page took 64-71 ms, about 1.1 GB/s, a
//! third of the iterative path's assembly of the 2048-node NumPy peer problem (four such
//! matrices; 77,000 faults and 0.31 s of system time in a 1.48 s run). On Linux the memory of
//! a large matrix is therefore populated in one call, `madvise(MADV_POPULATE_WRITE)` (Linux
//! 5.14), before it is zeroed: the kernel allocates the pages in a loop without a fault per
//! page, 35-39 ms for the same buffer. The advice changes when the pages are allocated,
//! never their contents; where the kernel does not know it (older kernels, other systems)
//! it fails and nothing changes. (Transparent huge pages, `MADV_HUGEPAGE`, were measured
//! too and removed: in one-shot runs the first advised matrix waited for the kernel's memory
//! compaction, docs/benchmarks.md.)

use faer::Mat;
#[cfg(target_os = "linux")]
use rayon::prelude::*;

/// Matrices smaller than this are allocated as usual (the faults are cheap next to their
/// assembly, and small buffers may reuse memory the allocator already holds).
pub(crate) const POPULATE_MIN_BYTES: usize = 8 << 20;

/// A `rows x cols` matrix of zeros, its memory populated in one call when it is large.
pub fn zeroed_matrix(rows: usize, cols: usize) -> Mat<f64> {
    let mut matrix = Mat::<f64>::with_capacity(rows, cols);
    let bytes = matrix.col_stride().unsigned_abs() * cols * std::mem::size_of::<f64>();
    if bytes >= POPULATE_MIN_BYTES {
        populate(matrix.as_ptr_mut().cast(), bytes);
    }
    matrix.resize_with(rows, cols, |_, _| 0.0);
    matrix
}

/// Asks the kernel to allocate the whole 4 KiB pages of `[start, start + bytes)` now, in
/// parallel pieces.
#[cfg(target_os = "linux")]
fn populate(start: *mut u8, bytes: usize) {
    const PAGE: usize = 4096;
    let first = (start as usize).next_multiple_of(PAGE);
    let end = (start as usize + bytes) / PAGE * PAGE;
    if end <= first {
        return;
    }
    // One piece per thread of rayon's current pool, populated in parallel (as the threads'
    // first writes would fault the pages in parallel).
    let pages = (end - first) / PAGE;
    let pieces = rayon::current_num_threads().clamp(1, pages);
    (0..pieces).into_par_iter().for_each(|p| {
        let from = first + p * pages / pieces * PAGE;
        let to = first + (p + 1) * pages / pieces * PAGE;
        // SAFETY: `[from, to)` lies inside one live allocation owned by the caller (the
        // matrix's buffer of `bytes` bytes from `start`), and MADV_POPULATE_WRITE neither
        // frees, moves nor changes the contents of memory: it only makes the kernel back the
        // pages now instead of at their first write (as a write fault would, so private
        // anonymous pages read as zero and allocated pages keep their data). A failure (an
        // older kernel, memory short) leaves the memory as it was; it is ignored.
        unsafe {
            libc::madvise(from as *mut libc::c_void, to - from, libc::MADV_POPULATE_WRITE);
        }
    });
}

/// Elsewhere the pages are allocated at their first write, as usual.
#[cfg(not(target_os = "linux"))]
fn populate(_start: *mut u8, _bytes: usize) {}
