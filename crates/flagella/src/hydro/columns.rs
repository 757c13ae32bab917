//! Writing the segment kernel's blocks into the columns of a column-major matrix.
//!
//! Column `3k + j` of the RSS matrix holds, for every target `m`, in rows `3m, 3m + 1, 3m + 2`,
//! column `j` of the symmetric 3x3 block `A1` of segment `k` plus `A2` of segment `k - 1`
//! (docs/model.md section 2). The kernel ([`super::kernel::batch`]) returns each of the six
//! entries of a block as an array over the targets, so a column is a stride-3 interleave of
//! three of those arrays (or of the sums of two pairs of them).
//!
//! Two ways of writing it, chosen by the assembly ([`Stores`]):
//! * [`Stores::Cached`]: plain stores, vectorised by the compiler where they are inlined into
//!   the SIMD dispatch of the assembly.
//! * [`Stores::Streaming`] (x86-64 with AVX-512): eight targets' 24 rows interleaved by two
//!   permutes per vector and written with non-temporal stores, which go to memory without
//!   first reading each cache line for ownership and without evicting the caches' contents.
//!   A matrix larger than the caches is written once here and read back only by the
//!   factorisation or the Krylov products that follow, so the read for ownership of a plain
//!   store is wasted traffic. Measured on the benchmark VM (docs/benchmarks.md, "Streaming
//!   column stores"), alternating runs on one core: a reused 1024-node matrix (75 MB)
//!   assembled at 44-73 M pairs/s against 31-55 M/s with plain stores, a 4096-node one at
//!   49-84 against 39-59 M/s.
//!
//! Both write every entry as the same sum of the same two terms: the matrix is bit-identical
//! whichever is used (tested).

/// How the assembled columns are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stores {
    /// Plain stores: the matrix stays in the caches (small matrices, read back soon).
    Cached,
    /// Non-temporal stores on x86-64 processors with AVX-512; plain stores elsewhere.
    Streaming,
}

/// Matrices of at least this many bytes are written with [`Stores::Streaming`] (the size from
/// which [`super::dense`] populates pages up front). Smaller ones keep plain stores: they fit
/// the caches, where the factorisation that follows finds them.
pub const STREAMING_MIN_BYTES: usize = super::dense::POPULATE_MIN_BYTES;

impl Stores {
    /// The stores for a matrix of `bytes` bytes.
    pub fn for_matrix_bytes(bytes: usize) -> Self {
        if bytes >= STREAMING_MIN_BYTES {
            Stores::Streaming
        } else {
            Stores::Cached
        }
    }
}

/// Writes columns of symmetric blocks (entries by [`super::kernel::batch::entry`]).
pub(crate) trait ColumnStores: Copy {
    /// Writes column `j` of the blocks `first` (plus `second`, when given) into `column`,
    /// three rows per target.
    fn write(self, column: &mut [f64], j: usize, first: &[Vec<f64>; 6], second: Option<&[Vec<f64>; 6]>);

    /// Orders the writes before whatever this thread does next (another thread may read the
    /// matrix once this thread's work is joined).
    fn finish(self) {}
}

/// The rows of column `j` of a symmetric block: the entry indices of `(0, j), (1, j), (2, j)`.
fn column_entries(j: usize) -> [usize; 3] {
    use super::kernel::batch::entry;
    [entry(0, j), entry(1, j), entry(2, j)]
}

/// Plain stores.
#[derive(Debug, Clone, Copy)]
pub(crate) struct CachedStores;

impl ColumnStores for CachedStores {
    #[inline(always)]
    fn write(self, column: &mut [f64], j: usize, first: &[Vec<f64>; 6], second: Option<&[Vec<f64>; 6]>) {
        let [e0, e1, e2] = column_entries(j);
        // Zipped iterators, no indices: without bounds checks the compiler vectorises the
        // stride-3 stores.
        let rows = column.chunks_exact_mut(3);
        let blocks = first[e0].iter().zip(&first[e1]).zip(&first[e2]);
        match second {
            None => {
                for (node_rows, ((x, y), z)) in rows.zip(blocks) {
                    node_rows[0] = *x;
                    node_rows[1] = *y;
                    node_rows[2] = *z;
                }
            }
            Some(second) => {
                let seconds = second[e0].iter().zip(&second[e1]).zip(&second[e2]);
                for (node_rows, (((x, y), z), ((sx, sy), sz))) in rows.zip(blocks.zip(seconds)) {
                    node_rows[0] = x + sx;
                    node_rows[1] = y + sy;
                    node_rows[2] = z + sz;
                }
            }
        }
    }
}

/// Non-temporal stores of interleaved vectors (x86-64 with AVX-512).
#[cfg(target_arch = "x86_64")]
#[derive(Debug, Clone, Copy)]
pub(crate) struct StreamingStores(pub(crate) pulp::x86::V4);

/// The permutes that interleave eight targets' `x, y, z` rows (three vectors of eight lanes)
/// into three vectors of consecutive rows: lane `p` of output vector `o` is row `r = 8 o + p`,
/// component `r % 3` of target `r / 3`. Per output vector: the lanes it takes from the pair
/// `(x, y)` (indices 0-7 pick `x`, 8-15 `y`), the lanes it takes from `z`, and the mask of
/// the lanes that take `z`.
#[cfg(target_arch = "x86_64")]
const XY_INDEX: [[i64; 8]; 3] = interleave_indices(true);
#[cfg(target_arch = "x86_64")]
const Z_INDEX: [[i64; 8]; 3] = interleave_indices(false);
#[cfg(target_arch = "x86_64")]
const Z_MASK: [u8; 3] = [z_mask(0), z_mask(1), z_mask(2)];

/// [`XY_INDEX`] (`xy`) or [`Z_INDEX`].
#[cfg(target_arch = "x86_64")]
const fn interleave_indices(xy: bool) -> [[i64; 8]; 3] {
    let mut index = [[0i64; 8]; 3];
    let mut row = 0;
    while row < 24 {
        let (target, component) = (row / 3, row % 3);
        let lane = if xy && component == 1 { target + 8 } else { target };
        index[row / 8][row % 8] = lane as i64;
        row += 1;
    }
    index
}

/// [`Z_MASK`] of output vector `o`.
#[cfg(target_arch = "x86_64")]
const fn z_mask(o: usize) -> u8 {
    let mut mask = 0u8;
    let mut p = 0;
    while p < 8 {
        if (8 * o + p) % 3 == 2 {
            mask |= 1 << p;
        }
        p += 1;
    }
    mask
}

#[cfg(target_arch = "x86_64")]
impl ColumnStores for StreamingStores {
    #[inline(always)]
    fn write(self, column: &mut [f64], j: usize, first: &[Vec<f64>; 6], second: Option<&[Vec<f64>; 6]>) {
        use core::arch::x86_64::{__m512d, __m512i};
        use pulp::x86::V4;
        use pulp::Simd;
        let StreamingStores(v4) = self;
        let avx = v4.avx512f;
        let entries = column_entries(j);
        let targets = column.len() / 3;
        let groups = targets / 8;
        let xy_index: [__m512i; 3] = XY_INDEX.map(pulp::cast);
        let z_index: [__m512i; 3] = Z_INDEX.map(pulp::cast);
        // Each group of eight targets fills three whole vectors; a column starting on a cache
        // line keeps every vector on one (streaming stores need 64-byte alignment).
        let aligned = column.as_ptr().align_offset(64) == 0;
        {
            let (out, _) = V4::as_mut_simd_f64s(column);
            let x = V4::as_simd_f64s(&first[entries[0]]).0;
            let y = V4::as_simd_f64s(&first[entries[1]]).0;
            let z = V4::as_simd_f64s(&first[entries[2]]).0;
            let second = second.map(|second| {
                [
                    V4::as_simd_f64s(&second[entries[0]]).0,
                    V4::as_simd_f64s(&second[entries[1]]).0,
                    V4::as_simd_f64s(&second[entries[2]]).0,
                ]
            });
            for group in 0..groups {
                let mut rows = [x[group], y[group], z[group]];
                if let Some(second) = &second {
                    for (c, value) in rows.iter_mut().enumerate() {
                        *value = v4.add_f64s(*value, second[c][group]);
                    }
                }
                let [x, y, z]: [__m512d; 3] = rows.map(pulp::cast);
                for o in 0..3 {
                    let interleaved = avx._mm512_permutex2var_pd(x, xy_index[o], y);
                    let interleaved = avx._mm512_mask_permutexvar_pd(interleaved, Z_MASK[o], z_index[o], z);
                    let slot = &mut out[3 * group + o];
                    if aligned {
                        // SAFETY: `slot` is a live, exclusively borrowed 64-byte vector of the
                        // column, and its address is a multiple of 64 (the column starts on a
                        // cache line and every vector before it is 64 bytes), as the
                        // non-temporal store requires. `finish` fences the stores.
                        unsafe {
                            avx._mm512_stream_pd((slot as *mut pulp::f64x8).cast::<f64>(), interleaved)
                        };
                    } else {
                        *slot = pulp::cast(interleaved);
                    }
                }
            }
        }
        // The last targets (fewer than eight), row by row.
        for m in 8 * groups..targets {
            for (c, &e) in entries.iter().enumerate() {
                column[3 * m + c] = match second {
                    Some(second) => first[e][m] + second[e][m],
                    None => first[e][m],
                };
            }
        }
    }

    fn finish(self) {
        // Non-temporal stores are weakly ordered: fence them before the thread's later stores
        // (the release that hands the columns to the thread that joins this one).
        self.0.sse._mm_sfence();
    }
}

/// Adds column `j` of the symmetric 3x3 blocks `entries` (one block per target, entries by
/// [`super::kernel::batch::entry`]) into `column` (three rows per target).
#[inline]
pub(crate) fn add_block_column(column: &mut [f64], j: usize, entries: &[Vec<f64>; 6]) {
    let [e0, e1, e2] = column_entries(j);
    for (m, node_rows) in column.chunks_exact_mut(3).enumerate() {
        node_rows[0] += entries[e0][m];
        node_rows[1] += entries[e1][m];
        node_rows[2] += entries[e2][m];
    }
}
