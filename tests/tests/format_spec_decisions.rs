//! One test per rule that `formats/FORMAT.md` (version 2) decides and a
//! reader must check: each builds a valid file with the writer, breaks the
//! one rule (fixing the CRC afterwards so that the rule itself is what
//! fails), and expects the error kind the spec's §6 names.
use mtr_format::write::{FileInput, MtrInput, WriteError, write};
use mtr_format::{Check, MtrFile};

/// FNV-1a 64, written from FORMAT.md §3 (not the crate's function).
fn fnv(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h = (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// A 6 × 4 free grid, two MTRs along rows 1 and 2 sharing the cells of
/// columns 2..=3 (so they overlap), cell size 0.5, origin (-1, 2).
/// Path, cumulative lengths, cells of MTR 0, cells of MTR 1.
type Parts = (
    Vec<[f64; 2]>,
    Vec<f64>,
    Vec<(u32, f64, f64)>,
    Vec<(u32, f64, f64)>,
);

fn input_parts() -> Parts {
    let path = vec![[-1.0, 2.75], [2.0, 2.75]];
    let cum = vec![0.0, 3.0];
    let a: Vec<(u32, f64, f64)> = (6..12)
        .map(|c| (c, 0.0, 1.0))
        .chain([(14, 0.25, 0.5)])
        .collect();
    let b: Vec<(u32, f64, f64)> =
        [(8, 0.0, 0.5), (9, 0.5, 1.0), (14, 0.0, 1.0), (15, 0.1, 0.9)].to_vec();
    (path, cum, a, b)
}

fn build(
    origin: [f64; 2],
    overlaps: &[(u32, u32)],
    cum: Option<&[f64]>,
) -> Result<Vec<u8>, WriteError> {
    let (path, c0, a, b) = input_parts();
    let cum = cum.unwrap_or(&c0);
    let mtrs = [
        MtrInput {
            edge: 0,
            path: &path,
            cum_length: cum,
            cells: &a,
        },
        MtrInput {
            edge: 1,
            path: &path,
            cum_length: cum,
            cells: &b,
        },
    ];
    write(&FileInput {
        name: "spec",
        source_hash: 1,
        lambda: 1.5,
        width: 6,
        height: 4,
        cell_size: 0.5,
        origin,
        blocked: &[false; 24],
        mtrs: &mtrs,
        overlaps,
    })
}

fn valid() -> Vec<u8> {
    build([-1.0, 2.0], &[(0, 1)], None).unwrap()
}

fn recrc(b: &mut [u8]) {
    let c = mtr_format::crc32::crc32(&b[20..]);
    b[16..20].copy_from_slice(&c.to_le_bytes());
}

fn check_of(b: &[u8]) -> Check {
    MtrFile::parse(b).map(|_| ()).unwrap_err().check
}

fn section(b: &[u8], kind: usize) -> (usize, usize) {
    let s = MtrFile::parse(b).unwrap().sections()[kind - 1];
    (s.0 as usize, s.1 as usize)
}

fn put_u32(b: &mut [u8], at: usize, v: u32) {
    b[at..at + 4].copy_from_slice(&v.to_le_bytes());
}

#[test]
fn version_1_is_refused_with_a_message_to_recompile() {
    let mut b = valid();
    put_u32(&mut b, 8, 1);
    let e = MtrFile::parse(&b).map(|_| ()).unwrap_err();
    assert_eq!(e.check, Check::OldVersion);
    assert!(e.to_string().contains("recompile"), "{e}");
    put_u32(&mut b, 8, 3);
    assert_eq!(check_of(&b), Check::Version);
}

#[test]
fn params_hash_is_fnv1a_of_the_parameters_section_as_the_spec_defines() {
    let b = valid();
    let f = MtrFile::parse(&b).unwrap();
    let (off, len) = section(&b, 11);
    assert_eq!(len, 16);
    let mut want = 1.5f64.to_le_bytes().to_vec();
    want.extend_from_slice(&0.5f64.to_le_bytes());
    assert_eq!(&b[off..off + 16], &want[..]);
    assert_eq!(f.params_hash(), fnv(&want));
    assert_eq!(
        u64::from_le_bytes(b[40..48].try_into().unwrap()),
        fnv(&want)
    );
    assert_eq!((f.lambda(), f.params_cell_size()), (1.5, 0.5));
    assert_eq!(fnv(b"123456789"), 0x06d5_5739_23c6_cdfc);
}

#[test]
fn parameters_out_of_range_or_not_matching_the_hash_are_refused() {
    let good = valid();
    let (off, _) = section(&good, 11);
    // Hash mismatch.
    let mut b = good.clone();
    b[40] ^= 1;
    recrc(&mut b);
    assert_eq!(check_of(&b), Check::Params);
    // λ = 0 with a matching hash.
    let mut b = good.clone();
    b[off..off + 8].copy_from_slice(&0.0f64.to_le_bytes());
    let h = fnv(&b[off..off + 16]);
    b[40..48].copy_from_slice(&h.to_le_bytes());
    recrc(&mut b);
    assert_eq!(check_of(&b), Check::Params);
    // A cell size whose f32 rounding is not the header's.
    let mut b = good.clone();
    b[off + 8..off + 16].copy_from_slice(&0.25f64.to_le_bytes());
    let h = fnv(&b[off..off + 16]);
    b[40..48].copy_from_slice(&h.to_le_bytes());
    recrc(&mut b);
    assert_eq!(check_of(&b), Check::Params);
    // The writer refuses λ = NaN rather than write it.
    let (path, cum, a, _) = input_parts();
    let m = [MtrInput {
        edge: 0,
        path: &path,
        cum_length: &cum,
        cells: &a,
    }];
    let r = write(&FileInput {
        name: "x",
        source_hash: 0,
        lambda: f64::NAN,
        width: 6,
        height: 4,
        cell_size: 0.5,
        origin: [0.0, 0.0],
        blocked: &[false; 24],
        mtrs: &m,
        overlaps: &[],
    });
    assert_eq!(r.unwrap_err(), WriteError::Params);
}

#[test]
fn negative_zero_is_not_canonical_and_the_writer_never_stores_it() {
    // The writer turns −0.0 into +0.0 (origin, vertices, lengths).
    let b = build([-0.0, 2.0], &[(0, 1)], None).unwrap();
    assert_eq!(&b[60..64], &[0, 0, 0, 0]);
    // A −0.0 origin, vertex or first cumulative length is refused.
    let mut o = b.clone();
    o[60..64].copy_from_slice(&(-0.0f32).to_le_bytes());
    recrc(&mut o);
    assert_eq!(check_of(&o), Check::NonCanonical);
    let zero_x = build([-1.0, 2.0], &[(0, 1)], None).unwrap();
    let (voff, _) = section(&zero_x, 7);
    let mut v = zero_x.clone();
    // Vertex 0 of MTR 0 is (-1, 2.75): set its x to +0.0, then to -0.0.
    v[voff..voff + 4].copy_from_slice(&0.0f32.to_le_bytes());
    recrc(&mut v);
    // (A plain 0 breaks the path length rule, not canonical form.)
    assert_eq!(check_of(&v), Check::PathLength);
    v[voff..voff + 4].copy_from_slice(&(-0.0f32).to_le_bytes());
    recrc(&mut v);
    assert_eq!(check_of(&v), Check::NonCanonical);
    // §5.8 "the first is exactly 0": +0.0 only.
    let (coff, _) = section(&zero_x, 8);
    let mut c = zero_x.clone();
    c[coff..coff + 4].copy_from_slice(&(-0.0f32).to_le_bytes());
    recrc(&mut c);
    assert_eq!(check_of(&c), Check::NonCanonical);
}

/// Re-encodes a valid file with another offset index `(block_shift, wide)`
/// (everything else copied), as a writer that ignored §5.4's choice would.
fn reencode(b: &[u8], shift: u32, wide: bool) -> Vec<u8> {
    let f = MtrFile::parse(b).unwrap();
    let starts: Vec<u32> = (0..f.cell_count())
        .filter(|&c| !f.is_blocked(c))
        .map(|c| f.cell_range(c).0)
        .collect();
    let nf = starts.len();
    let bsz = 1usize << shift;
    let (_, elen) = section(b, 5);
    let mut blocks = Vec::new();
    for k in (0..nf).step_by(bsz) {
        blocks.extend_from_slice(&starts[k].to_le_bytes());
    }
    blocks.extend_from_slice(&(elen as u32).to_le_bytes());
    let mut deltas = Vec::new();
    for (k, &s) in starts.iter().enumerate() {
        let d = s - starts[k / bsz * bsz];
        if wide {
            deltas.extend_from_slice(&(d as u16).to_le_bytes());
        } else {
            deltas.push(u8::try_from(d).unwrap());
        }
    }
    let secs: Vec<Vec<u8>> = (1..=11)
        .map(|k| match k {
            3 => blocks.clone(),
            4 => deltas.clone(),
            _ => {
                let (o, l) = section(b, k);
                b[o..o + l].to_vec()
            }
        })
        .collect();
    let mut out = b[..96 + 11 * 12].to_vec();
    for (i, s) in secs.iter().enumerate() {
        while !out.len().is_multiple_of(4) {
            out.push(0);
        }
        let at = 96 + i * 12;
        let off = out.len() as u32;
        put_u32(&mut out, at + 4, off);
        put_u32(&mut out, at + 8, s.len() as u32);
        out.extend_from_slice(s);
    }
    while !out.len().is_multiple_of(4) {
        out.push(0);
    }
    let len = out.len() as u32;
    put_u32(&mut out, 20, len);
    put_u32(&mut out, 24, u32::from(wide));
    put_u32(&mut out, 84, shift);
    recrc(&mut out);
    out
}

#[test]
fn only_the_smallest_offset_index_is_valid() {
    let b = valid();
    let f = MtrFile::parse(&b).unwrap();
    let (shift, wide) = (f.block_shift(), f.flags() & 1 != 0);
    // The re-encoder reproduces the writer's file with the writer's choice.
    assert_eq!(reencode(&b, shift, wide), b);
    // u16 deltas where u8 would do.
    assert!(!wide);
    assert_eq!(check_of(&reencode(&b, shift, true)), Check::NonCanonical);
    // Every other block size (all fit u8 here).
    for s in 3..=7 {
        if s != shift {
            let e = MtrFile::parse(&reencode(&b, s, false))
                .map(|_| ())
                .unwrap_err();
            assert_eq!(e.check, Check::NonCanonical, "block shift {s}");
            assert!(e.field.contains("block_shift"), "{e}");
        }
    }
}

#[test]
fn mtrs_sharing_a_cell_must_list_each_other() {
    // MTRs 0 and 1 share cells 8, 9 and 14; without the pair in the
    // overlap lists the writer's own re-parse refuses the file.
    match build([-1.0, 2.0], &[], None) {
        Err(WriteError::Invalid(e)) => assert_eq!(e.check, Check::Consistency, "{e}"),
        other => panic!("expected a refused file, got {other:?}"),
    }
}

#[test]
fn path_tolerance_is_the_f64_formula_of_section_5_8() {
    // Path (-1, 2.75) -> (2, 2.75): distance 3. tol = (L + 1 + 2.75) · 2^-14
    // with L the stored last cumulative length, all in f64.
    let accept = |cum1: f64| build([-1.0, 2.0], &[(0, 1)], Some(&[0.0, cum1])).is_ok();
    let l = |d: f64| f64::from((3.0 + d) as f32);
    let tol = |d: f64| (l(d) + 1.0 + 2.75) * (1.0 / 16384.0);
    // Just inside and just outside the slack (f32 steps at 3 are 2.4e-7).
    let inside = 0.9 * tol(0.0);
    let outside = 1.1 * tol(0.0);
    assert!(l(inside) - 3.0 <= tol(inside) && l(outside) - 3.0 > tol(outside));
    assert!(accept(3.0 + inside));
    assert!(!accept(3.0 + outside));
    assert!(accept(3.0 - inside));
    assert!(!accept(3.0 - outside));
}

#[test]
fn dequantization_is_one_correctly_rounded_f32_division() {
    for q in 0..=u16::MAX {
        // f64 division then rounding to f32 is correctly rounded here
        // (53 ≥ 2·24 + 2 bits), an independent computation of q / 65535.
        let want = (f64::from(q) / 65535.0) as f32;
        assert_eq!(mtr_format::dequantize(q).to_bits(), want.to_bits(), "{q}");
    }
}

#[test]
fn the_first_failing_check_in_section_6_order_is_reported() {
    // Two faults: a −0.0 origin (step 2) and a wrong params hash (step 3).
    let mut b = valid();
    b[60..64].copy_from_slice(&(-0.0f32).to_le_bytes());
    b[40] ^= 1;
    recrc(&mut b);
    assert_eq!(check_of(&b), Check::NonCanonical);
    // A bad CRC (step 1) wins over both.
    b[17] ^= 1;
    assert_eq!(check_of(&b), Check::Checksum);
    // An unknown version (step 1, before the CRC) wins over that.
    put_u32(&mut b, 8, 7);
    assert_eq!(check_of(&b), Check::Version);
}
