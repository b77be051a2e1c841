//! Fuzz `MtrMap::from_bytes` and then every lookup on whatever loads.
//!
//! Two passes per input: the raw bytes (reaches the header checks), and a
//! copy whose `file_len` and CRC-32 are patched to match (so the fuzzer gets
//! past the checksum into the section, CSR, entry, path and overlap
//! validation). Anything that loads must answer every lookup without
//! panicking: this is the "never panics for any input" promise.
#![no_main]
use libfuzzer_sys::fuzz_target;
use mtr_runtime::MtrMap;

fn exercise(m: &MtrMap<'_>, data: &[u8]) {
    let n = m.width().saturating_mul(m.height());
    // Bounded work per input: at most 512 cells, 16 MTRs, 4 sight lines.
    for cell in (0..n.saturating_add(2)).take(512) {
        let _ = m.is_free(cell);
        for e in m.entries(cell) {
            assert!(e.mtr < m.mtr_count());
            assert!(e.s <= e.t && e.s >= 0.0 && e.t <= 1.0);
        }
        let c = m.cell_center(cell);
        if cell < n {
            assert_eq!(m.cell_at(c), Some(cell));
        }
    }
    let w = m.width() as f32 * m.cell_size();
    let h = m.height() as f32 * m.cell_size();
    let o = m.origin();
    for (i, mtr) in (0..m.mtr_count().saturating_add(1)).take(16).enumerate() {
        let s = data.get(i).map_or(0.5, |b| f32::from(*b) / 255.0);
        let p = m.path_point(mtr, s);
        let _ = m.path_param(mtr, p);
        let _ = m.path_length(mtr);
        for v in m.path_vertices(mtr).take(1000) {
            let _ = m.path_param(mtr, v);
        }
        for j in m.overlapping(mtr) {
            assert!(j < m.mtr_count());
        }
    }
    for k in 0..4usize {
        let b = |i: usize| data.get(i).map_or(0.0, |x| f32::from(*x) / 255.0);
        let a = [o[0] + b(k) * w, o[1] + b(k + 1) * h];
        let c = [o[0] + b(k + 2) * w, o[1] + b(k + 3) * h];
        let _ = m.line_of_sight(a, c);
    }
}

/// On a file that parses, the planner's lazy walk of each cell reads what
/// the decoder reads.
fn lazy_walk(bytes: &[u8]) {
    let Ok(f) = mtr_format::read::MtrFile::parse(bytes) else {
        return;
    };
    for cell in (0..f.cell_count().saturating_add(2)).take(512) {
        let mut lazy = f.cell_entries(cell);
        let mut full = f.cell_entries(cell);
        while let Some((mtr, ends)) = lazy.next_lazy() {
            let e = full.next().expect("the decoder stops first");
            assert_eq!((mtr, ends.get()), (e.mtr, (e.s, e.t)));
        }
        assert!(full.next().is_none(), "the lazy walk stops first");
    }
}

fuzz_target!(|data: &[u8]| {
    if let Ok(m) = MtrMap::from_bytes(data) {
        exercise(&m, data);
        lazy_walk(data);
    }
    if data.len() >= 96 {
        let mut v = data.to_vec();
        let len = (v.len() as u32).to_le_bytes();
        v[20..24].copy_from_slice(&len);
        let crc = mtr_format::crc32::crc32(&v[20..]);
        v[16..20].copy_from_slice(&crc.to_le_bytes());
        if let Ok(m) = MtrMap::from_bytes(&v) {
            exercise(&m, data);
            lazy_walk(&v);
        }
    }
});
