//! Inputs the fuzzer (`.ci/fuzz.sh`) found, kept as regression tests. Each
//! file in `tests/fuzz_regressions/` is run through the fuzz target's
//! checks (raw and with `file_len`/CRC patched to match); its name says
//! what it caught.
use mtr_runtime::MtrMap;
use std::path::PathBuf;

fn patched(data: &[u8]) -> Vec<u8> {
    let mut v = data.to_vec();
    if v.len() >= 96 {
        // The artifacts were found with format version 1; mark them with the
        // current version so that the checks they once got past still run
        // (the header checks of §6 steps 1-2 come before any section).
        v[8..12].copy_from_slice(&mtr_format::layout::VERSION.to_le_bytes());
        let len = (v.len() as u32).to_le_bytes();
        v[20..24].copy_from_slice(&len);
        let crc = mtr_format::crc32::crc32(&v[20..]);
        v[16..20].copy_from_slice(&crc.to_le_bytes());
    }
    v
}

/// The fuzz target's invariants for a file that loads.
fn invariants(m: &MtrMap<'_>) {
    for cell in 0..m.width() * m.height() {
        assert_eq!(
            m.cell_at(m.cell_center(cell)),
            Some(cell),
            "cell centre round trip, cell {cell}"
        );
        for e in m.entries(cell) {
            assert!(e.mtr < m.mtr_count() && e.s <= e.t);
        }
    }
}

fn load(name: &str) -> Vec<u8> {
    std::fs::read(
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("fuzz_regressions")
            .join(name),
    )
    .unwrap()
}

/// A denormal cell size (1.4e-45) with a huge origin (3.7e19) loaded, and
/// then `cell_at(cell_center(c))` missed `c`. Now rejected by the geometry
/// resolution rule (FORMAT.md §3).
#[test]
fn denormal_cell_size_huge_origin() {
    let v = patched(&load("denormal_cell_size_huge_origin.mtr"));
    let e = MtrMap::from_bytes(&v).unwrap_err();
    assert_eq!(e.check, mtr_runtime::Check::HeaderValue);
    assert_eq!(e.offset, 56);
}

/// Every regression file: never a panic; if it loads, the invariants hold.
#[test]
fn all_regression_files() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fuzz_regressions");
    for f in std::fs::read_dir(dir).unwrap() {
        let data = std::fs::read(f.unwrap().path()).unwrap();
        for v in [data.clone(), patched(&data)] {
            if let Ok(m) = MtrMap::from_bytes(&v) {
                invariants(&m);
            }
        }
    }
}
