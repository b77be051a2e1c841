//! [`MtrMap`]: the loader and the lookups.
//!
//! In: the bytes of a `.mtr` file (see `formats/FORMAT.md`). Out: a `Copy`
//! handle that borrows them. [`MtrMap::from_bytes`] runs the format crate's
//! single validating pass ([`mtr_format::MtrFile::parse`]); every method
//! afterwards is infallible, allocation-free and O(1) or O(entries of the
//! cell) / O(vertices of the path), and gives a documented neutral value
//! (empty iterator, `false`, NaN) for out-of-range arguments instead of
//! panicking.
//!
//! Coordinates are world units in `f32`; cell `(c, r)` has index
//! `r · width + c` and covers `[x0 + c·cs, x0 + (c+1)·cs) × [y0 + r·cs, y0 + (r+1)·cs)`.
//! Interval ends are stored as `u16` fractions of |π| (`q / 65535`), so an
//! [`Entry`]'s `s`, `t` are within `1/131070` of the compiler's values.
#![deny(
    clippy::indexing_slicing,
    clippy::arithmetic_side_effects,
    clippy::unwrap_used
)]

use mtr_format::{CellEntries, LoadError, MtrFile, dequantize};
use zerocopy::little_endian::F32;

/// One interval entry of a cell: the cell's centre sees the part `[s, t]`
/// of MTR `mtr`'s supporting path (fractions of |π| by arc length).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Entry {
    /// MTR id, `< mtr_count()`.
    pub mtr: u32,
    /// Start of the visible interval, `0 ≤ s ≤ t`. [Unit: fraction of |π|]
    pub s: f32,
    /// End of the visible interval, `t ≤ 1`. [Unit: fraction of |π|]
    pub t: f32,
}

/// Iterator over a cell's entries, in increasing MTR id (decodes the
/// cell's entry stream as it goes; O(1) per entry).
#[derive(Clone, Debug)]
pub struct Entries<'a> {
    inner: CellEntries<'a>,
}

impl Iterator for Entries<'_> {
    type Item = Entry;
    #[inline]
    fn next(&mut self) -> Option<Entry> {
        self.inner.next().map(|e| Entry {
            mtr: e.mtr,
            s: dequantize(e.s),
            t: dequantize(e.t),
        })
    }
    #[inline]
    fn size_hint(&self) -> (usize, Option<usize>) {
        self.inner.size_hint()
    }
}

impl core::iter::FusedIterator for Entries<'_> {}

/// A validated `.mtr` map borrowed from its bytes. Cheap to copy.
#[derive(Clone, Copy, Debug)]
pub struct MtrMap<'a> {
    file: MtrFile<'a>,
}

impl<'a> MtrMap<'a> {
    /// Validates `bytes` completely (magic, version, endianness, checksum,
    /// every offset, length, index and ordering) and borrows them.
    ///
    /// Cost: one pass over the file (CRC) plus one over the cells, entries,
    /// vertices and overlap lists. No allocation.
    ///
    /// # Errors
    /// [`LoadError`] with the failed check, the field and the byte offset.
    ///
    /// # Panics
    /// Never, for any input.
    pub fn from_bytes(bytes: &'a [u8]) -> Result<Self, LoadError> {
        Ok(MtrMap {
            file: MtrFile::parse(bytes)?,
        })
    }

    /// The underlying format view (section sizes, hashes, raw entries).
    pub fn file(&self) -> &MtrFile<'a> {
        &self.file
    }

    /// Grid columns. [Unit: cells]
    #[inline]
    pub fn width(&self) -> u32 {
        self.file.width()
    }
    /// Grid rows. [Unit: cells]
    #[inline]
    pub fn height(&self) -> u32 {
        self.file.height()
    }
    /// Side of one square cell. [Unit: world units]
    #[inline]
    pub fn cell_size(&self) -> f32 {
        self.file.cell_size()
    }
    /// World position of the outer corner of cell (0, 0). [Unit: world units]
    #[inline]
    pub fn origin(&self) -> [f32; 2] {
        self.file.origin()
    }
    /// Hash of the source map the file was compiled from.
    pub fn source_hash(&self) -> u64 {
        self.file.source_hash()
    }
    /// Hash of the compiler parameters.
    pub fn params_hash(&self) -> u64 {
        self.file.params_hash()
    }
    /// The medial-axis pruning parameter λ the file was compiled with.
    /// [Unit: world units]
    pub fn lambda(&self) -> f64 {
        self.file.lambda()
    }
    /// The cell size the map was read with, as the compiler had it (`f64`;
    /// [`Self::cell_size`] is its `f32` rounding). [Unit: world units]
    pub fn params_cell_size(&self) -> f64 {
        self.file.params_cell_size()
    }
    /// The map name stored in the file.
    pub fn name(&self) -> &'a str {
        self.file.name()
    }

    /// The cell containing world point `p`; `None` outside the grid or for
    /// NaN / infinite coordinates. Points on a shared edge belong to the
    /// cell with the larger index along that axis (half-open cells).
    #[inline]
    pub fn cell_at(&self, p: [f32; 2]) -> Option<u32> {
        self.cell_xy(p).map(|(c, r)| self.cell_index(c, r))
    }

    /// Column and row of the cell containing `p` (the cell of
    /// [`Self::cell_at`], without the division to recover them from its
    /// index); `None` where `cell_at` is `None`. [Unit: cells]
    #[inline]
    pub fn cell_xy(&self, p: [f32; 2]) -> Option<(u32, u32)> {
        let o = self.origin();
        let cs = self.cell_size();
        let fx = (p[0] - o[0]) / cs;
        let fy = (p[1] - o[1]) / cs;
        let w = self.width();
        let h = self.height();
        // `w`, `h` ≤ 65536 are exact in f32; the comparisons reject NaN.
        if !(fx >= 0.0 && fy >= 0.0 && fx < w as f32 && fy < h as f32) {
            return None;
        }
        // In range, so the casts do not saturate; `min` guards rounding.
        let c = (fx as u32).min(w.saturating_sub(1));
        let r = (fy as u32).min(h.saturating_sub(1));
        Some((c, r))
    }

    /// Index of the cell in column `c`, row `r` (row-major). [Unit: cells]
    #[inline]
    pub fn cell_index(&self, c: u32, r: u32) -> u32 {
        r.saturating_mul(self.width()).saturating_add(c)
    }

    /// World position of a cell's centre; `[NaN, NaN]` when out of range.
    #[inline]
    pub fn cell_center(&self, cell: u32) -> [f32; 2] {
        if cell >= self.file.cell_count() {
            return [f32::NAN; 2];
        }
        let w = self.width();
        let (c, r) = match (cell.checked_rem(w), cell.checked_div(w)) {
            (Some(c), Some(r)) => (c, r),
            _ => return [f32::NAN; 2],
        };
        self.cell_center_xy(c, r)
    }

    /// World position of the centre of the cell in column `c`, row `r`
    /// (the formula of [`Self::cell_center`], for a caller that has the
    /// column and row already: no division to recover them; no range
    /// check either, so `c`, `r` should come from [`Self::cell_xy`]).
    #[inline]
    pub fn cell_center_xy(&self, c: u32, r: u32) -> [f32; 2] {
        let o = self.origin();
        let cs = self.cell_size();
        [o[0] + (c as f32 + 0.5) * cs, o[1] + (r as f32 + 0.5) * cs]
    }

    /// `true` for a free cell; `false` for a blocked one or out of range.
    #[inline]
    pub fn is_free(&self, cell: u32) -> bool {
        !self.file.is_blocked(cell)
    }

    /// The entries of a cell in increasing MTR id; empty when out of range
    /// or blocked.
    #[inline]
    pub fn entries(&self, cell: u32) -> Entries<'a> {
        Entries {
            inner: self.file.cell_entries(cell),
        }
    }

    /// The entries of a cell as the file stores them (quantized ends,
    /// [`mtr_format::dequantize`] turns them into [`Entry`]'s): for a
    /// pass that needs the ends of only some entries.
    #[inline]
    pub(crate) fn raw_entries(&self, cell: u32) -> CellEntries<'a> {
        self.file.cell_entries(cell)
    }

    /// Number of MTRs.
    #[inline]
    pub fn mtr_count(&self) -> u32 {
        self.file.mtr_count()
    }

    /// |π| of MTR `mtr`; `0.0` when out of range. [Unit: world units]
    #[inline]
    pub fn path_length(&self, mtr: u32) -> f32 {
        self.file.mtr(mtr).map_or(0.0, |r| r.length)
    }

    /// The medial-axis edge id MTR `mtr` was built on; `u32::MAX` when out of range.
    pub fn mtr_edge(&self, mtr: u32) -> u32 {
        self.file.mtr(mtr).map_or(u32::MAX, |r| r.edge)
    }

    /// The point of MTR `mtr`'s supporting path at parameter `s` (fraction
    /// of |π| by arc length, clamped to `[0, 1]`; NaN counts as 0). O(log V)
    /// by binary search on the cumulative lengths. `[NaN, NaN]` when `mtr`
    /// is out of range.
    pub fn path_point(&self, mtr: u32, s: f32) -> [f32; 2] {
        let (v, c) = self.file.path_of(mtr);
        let Some(first) = v.first() else {
            return [f32::NAN; 2];
        };
        let s = if s >= 0.0 { s.min(1.0) } else { 0.0 };
        let total = c.last().map_or(0.0, |x| x.get());
        let target = s * total;
        // First vertex whose cumulative length exceeds `target`.
        let hi = c.partition_point(|x| x.get() <= target);
        if hi == 0 {
            return get2(first);
        }
        let Some(b) = v.get(hi) else {
            return v.last().map_or([f32::NAN; 2], get2);
        };
        let lo = hi.saturating_sub(1);
        let a = v.get(lo).map_or([f32::NAN; 2], get2);
        let b = get2(b);
        let ca = c.get(lo).map_or(0.0, |x| x.get());
        let cb = c.get(hi).map_or(0.0, |x| x.get());
        let span = cb - ca;
        let u = if span > 0.0 {
            ((target - ca) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        [a[0] + (b[0] - a[0]) * u, a[1] + (b[1] - a[1]) * u]
    }

    /// Parameter (fraction of |π|, in `[0, 1]`) of the point of MTR `mtr`'s
    /// path closest to `p`; the smallest such parameter on ties. O(V).
    /// `0.0` when `mtr` is out of range, the path has zero length, or `p`
    /// is not finite.
    pub fn path_param(&self, mtr: u32, p: [f32; 2]) -> f32 {
        let (v, c) = self.file.path_of(mtr);
        let total = c.last().map_or(0.0, |x| x.get());
        if !(total > 0.0 && p[0].is_finite() && p[1].is_finite()) {
            return 0.0;
        }
        let mut best_d2 = f32::INFINITY;
        let mut best_len = 0.0f32;
        for (i, (pa, pb)) in v.iter().zip(v.iter().skip(1)).enumerate() {
            let a = get2(pa);
            let b = get2(pb);
            let ab = [b[0] - a[0], b[1] - a[1]];
            let ap = [p[0] - a[0], p[1] - a[1]];
            let l2 = ab[0] * ab[0] + ab[1] * ab[1];
            let u = if l2 > 0.0 {
                ((ap[0] * ab[0] + ap[1] * ab[1]) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let q = [a[0] + ab[0] * u - p[0], a[1] + ab[1] * u - p[1]];
            let d2 = q[0] * q[0] + q[1] * q[1];
            if d2 < best_d2 {
                best_d2 = d2;
                let ca = c.get(i).map_or(0.0, |x| x.get());
                let cb = c.get(i.saturating_add(1)).map_or(ca, |x| x.get());
                best_len = ca + (cb - ca) * u;
            }
        }
        (best_len / total).clamp(0.0, 1.0)
    }

    /// The vertices of MTR `mtr`'s supporting path, from `s = 0` to `s = 1`;
    /// empty when out of range. [Unit: world units]
    pub fn path_vertices(&self, mtr: u32) -> impl Iterator<Item = [f32; 2]> + 'a {
        self.file.path_of(mtr).0.iter().map(get2)
    }

    /// Cumulative arc length at each vertex of MTR `mtr`'s path (starts at
    /// 0, ends at |π|); empty when out of range. [Unit: world units]
    pub fn path_cum_lengths(&self, mtr: u32) -> impl Iterator<Item = f32> + 'a {
        self.file.path_of(mtr).1.iter().map(|x| x.get())
    }

    /// The MTRs sharing at least one cell with `mtr`, increasing; empty
    /// when out of range.
    pub fn overlapping(&self, mtr: u32) -> impl Iterator<Item = u32> + 'a {
        self.file.overlaps_of(mtr).iter().map(|x| x.get())
    }
}

#[inline]
fn get2(v: &[F32; 2]) -> [f32; 2] {
    [v[0].get(), v[1].get()]
}
