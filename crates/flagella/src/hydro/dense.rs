//! Allocation of the large dense matrices of the hydrodynamic solves (the RSS matrix).
//!
//! A fresh `3N x 3N` matrix is memory the process has never touched: with the kernel's
//! default 4 KiB pages each page costs one page fault on its first write, and at 1024 nodes
//! (a 75 MB matrix, 18,000 pages) the faults took about two thirds of the assembly
//! (`cargo bench --workspace --bench hydrodynamics -- assemble/`, docs/benchmarks.md). On
//! Linux the matrix's memory is therefore advised for transparent huge pages
//! (`madvise(MADV_HUGEPAGE)`, 2 MiB pages: 38 faults for the same matrix) before it is
//! zeroed. The advice changes how the kernel backs the memory, never its contents; where
//! the kernel ignores it (huge pages disabled, other systems) nothing changes.

use faer::Mat;

/// Matrices smaller than this are allocated as usual (a few huge pages at most).
const HUGE_PAGE_MIN_BYTES: usize = 8 << 20;

/// A `rows x cols` matrix of zeros, its memory advised for huge pages when it is large.
pub fn zeroed_matrix(rows: usize, cols: usize) -> Mat<f64> {
    let mut matrix = Mat::<f64>::with_capacity(rows, cols);
    let bytes = matrix.col_stride().unsigned_abs() * cols * std::mem::size_of::<f64>();
    if bytes >= HUGE_PAGE_MIN_BYTES {
        advise_huge_pages(matrix.as_ptr_mut().cast(), bytes);
    }
    matrix.resize_with(rows, cols, |_, _| 0.0);
    matrix
}

/// Asks the kernel to back the whole 4 KiB pages of `[start, start + bytes)` with huge pages.
#[cfg(target_os = "linux")]
fn advise_huge_pages(start: *mut u8, bytes: usize) {
    const PAGE: usize = 4096;
    let first = (start as usize).next_multiple_of(PAGE);
    let end = (start as usize + bytes) / PAGE * PAGE;
    if end > first {
        // SAFETY: `[first, end)` lies inside one live allocation owned by the caller (the
        // matrix's buffer of `bytes` bytes from `start`), and MADV_HUGEPAGE neither frees,
        // moves nor changes the contents of memory: it only selects the page size that backs
        // it. A failure (e.g. huge pages disabled) leaves the memory as it was; it is ignored.
        unsafe {
            libc::madvise(first as *mut libc::c_void, end - first, libc::MADV_HUGEPAGE);
        }
    }
}

/// Elsewhere the allocation stays as the system makes it.
#[cfg(not(target_os = "linux"))]
fn advise_huge_pages(_start: *mut u8, _bytes: usize) {}
