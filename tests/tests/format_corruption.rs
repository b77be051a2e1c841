//! Every single-byte corruption and every truncation of a small valid
//! `.mtr` file is rejected with an error (never a panic, never accepted);
//! and with the checksum check bypassed, mutated files either fail a
//! structural check or load and answer every lookup without panicking.
use mtr_format::{Check, MtrFile};
use mtr_runtime::MtrMap;
use mtrc::mtrfile::{sample_compiled, to_bytes};

fn exercise(m: &MtrMap<'_>) -> u64 {
    // Touch every lookup on every cell and MTR (plus out-of-range ids).
    let mut acc = 0u64;
    let n = m.width() * m.height();
    for cell in 0..n + 2 {
        acc += u64::from(m.is_free(cell));
        for e in m.entries(cell) {
            acc += u64::from(e.mtr) + (e.s * 7.0) as u64 + (e.t * 3.0) as u64;
        }
        let c = m.cell_center(cell);
        acc += u64::from(m.cell_at(c).is_some());
    }
    for mtr in 0..m.mtr_count() + 2 {
        let p = m.path_point(mtr, 0.37);
        acc += m.path_vertices(mtr).count() as u64 + m.overlapping(mtr).count() as u64;
        acc += (m.path_param(mtr, [1.0, 2.0]) * 10.0) as u64 + u64::from(p[0].is_nan());
        acc += m.path_length(mtr) as u64;
    }
    acc += u64::from(m.line_of_sight([0.5, 0.5], [6.5, 4.5]));
    acc
}

#[test]
fn every_byte_flip_is_rejected() {
    let good = to_bytes(&sample_compiled());
    assert!(MtrMap::from_bytes(&good).is_ok());
    let mut bad = good.clone();
    for i in 0..good.len() {
        for mask in [0x01u8, 0x80, 0xFF] {
            bad[i] ^= mask;
            let r = MtrMap::from_bytes(&bad);
            assert!(r.is_err(), "flip {mask:#x} at byte {i} accepted");
            bad[i] ^= mask;
        }
    }
}

#[test]
fn every_truncation_and_extension_is_rejected() {
    let good = to_bytes(&sample_compiled());
    for len in 0..good.len() {
        assert!(
            MtrMap::from_bytes(&good[..len]).is_err(),
            "truncated to {len} accepted"
        );
    }
    let mut longer = good.clone();
    longer.extend_from_slice(&[0, 0, 0, 0]);
    assert!(MtrMap::from_bytes(&longer).is_err());
}

#[test]
fn structural_checks_without_checksum_never_panic() {
    let good = to_bytes(&sample_compiled());
    let mut bad = good.clone();
    let mut accepted = 0;
    let mut rejected = 0;
    for i in 0..good.len() {
        for v in [
            0u8,
            1,
            0x7F,
            0x80,
            0xFF,
            good[i].wrapping_add(1),
            good[i].wrapping_sub(1),
        ] {
            bad[i] = v;
            match MtrFile::parse_ignoring_checksum(&bad) {
                Ok(_) => {
                    // Accepted structurally: it is a valid file with other
                    // values; every lookup must still be fine.
                    let mut fixed = bad.clone();
                    let crc = mtr_format::crc32::crc32(&fixed[20..]);
                    fixed[16..20].copy_from_slice(&crc.to_le_bytes());
                    if let Ok(m) = MtrMap::from_bytes(&fixed) {
                        core::hint::black_box(exercise(&m));
                    }
                    accepted += 1;
                }
                Err(_) => rejected += 1,
            }
        }
        bad[i] = good[i];
    }
    assert!(
        rejected > accepted,
        "structural checks catch most mutations: {rejected} vs {accepted}"
    );
}

#[test]
fn errors_name_the_check() {
    let good = to_bytes(&sample_compiled());
    let mut b = good.clone();
    b[0] = b'X';
    assert_eq!(MtrMap::from_bytes(&b).unwrap_err().check, Check::Magic);
    let mut b = good.clone();
    b[8] = 3;
    assert_eq!(MtrMap::from_bytes(&b).unwrap_err().check, Check::Version);
    b[8] = 1;
    assert_eq!(MtrMap::from_bytes(&b).unwrap_err().check, Check::OldVersion);
    let mut b = good.clone();
    b[12..16].copy_from_slice(&0x0102_0304u32.to_be_bytes());
    let e = MtrMap::from_bytes(&b).unwrap_err();
    assert_eq!(e.check, Check::Endianness);
    assert_eq!(e.offset, 12);
    let mut b = good.clone();
    let last = b.len() - 1;
    b[last - 8] ^= 1;
    assert_eq!(MtrMap::from_bytes(&b).unwrap_err().check, Check::Checksum);
    let s = MtrMap::from_bytes(&good[..10]).unwrap_err().to_string();
    assert!(s.contains("truncated"), "{s}");
}

#[test]
fn sample_lookups_match_compiled() {
    let c = sample_compiled();
    let b = to_bytes(&c);
    let m = MtrMap::from_bytes(&b).unwrap();
    assert!(exercise(&m) > 0);
    for mtr in &c.mtrs {
        for cell in &mtr.cells {
            let e = m
                .entries(cell.cell)
                .find(|e| e.mtr == mtr.id)
                .expect("entry present");
            assert!((f64::from(e.s) - cell.s).abs() <= 0.5 / 65535.0 + 1e-6);
            assert!((f64::from(e.t) - cell.t).abs() <= 0.5 / 65535.0 + 1e-6);
        }
    }
}
