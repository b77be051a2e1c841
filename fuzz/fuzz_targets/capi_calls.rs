//! Fuzz the C ABI (`mtr-capi`) with arbitrary call sequences.
//!
//! The input is a little script. First a map: one of the embedded valid
//! `.mtr` files, possibly with one byte flipped, or the raw remaining input
//! (through `mtr_map_load`, which must refuse what is invalid). Then up to
//! 200 calls, each picked by one byte among every entry point, with
//! arguments drawn from the input: pointers NULL, misaligned or valid (all
//! into buffers this harness owns, so the calls themselves stay sound),
//! counts and capacities (also larger than the buffer behind a NULL),
//! floats as raw bits (NaN, infinities, subnormals) or plausible map
//! coordinates, planner memory of arbitrary size and alignment with guard
//! bytes after it, any capacity, horizon and group size.
//!
//! Every call must return without panicking; on
//! `MTR_ERROR_OK` the outputs are sane (finite poses, counts within the
//! capacity asked for, cells and ids in range); no guard byte after a
//! caller buffer may change. Bytes run out → zeros.
#![no_main]
use core::ffi::c_void;
use libfuzzer_sys::fuzz_target;
use mtr_capi::*;
use std::ptr::{null, null_mut};

const MAPS: [&[u8]; 3] = [
    include_bytes!("../seeds/from_bytes/maze-32-32-2.mtr"),
    include_bytes!("../seeds/from_bytes/random-32-32-20.mtr"),
    include_bytes!("../seeds/from_bytes/sample.mtr"),
];
const GUARD: u8 = 0x5A;

struct Bytes<'a> {
    data: &'a [u8],
    origin: [f32; 2],
    size: f32,
}

impl Bytes<'_> {
    fn u8(&mut self) -> u8 {
        match self.data.split_first() {
            Some((b, rest)) => {
                self.data = rest;
                *b
            }
            None => 0,
        }
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    /// Raw bits (1 in 4), a small value, or a point near the map.
    fn f(&mut self, axis: usize) -> f32 {
        match self.u8() % 4 {
            0 => f32::from_bits(self.u32()),
            1 => f32::from(self.u8() as i8) / 8.0,
            _ => {
                let o = self.origin.get(axis).copied().unwrap_or(0.0);
                o + f32::from(self.u8()) / 255.0 * self.size * 1.2 - 0.1 * self.size
            }
        }
    }
    /// A count: small mostly, sometimes huge.
    fn count(&mut self) -> usize {
        match self.u8() % 8 {
            0 => usize::MAX - usize::from(self.u8()),
            1 => self.u32() as usize,
            _ => usize::from(self.u8() % 40),
        }
    }
}

/// Caller memory with guard bytes after `len` usable bytes, 64-aligned.
struct Buf {
    raw: Vec<u64>,
    len: usize,
}

impl Buf {
    fn new(len: usize) -> Buf {
        let mut raw = vec![0u64; (len + 64).div_ceil(8) + 1];
        // SAFETY: the Vec owns raw.len() * 8 bytes.
        unsafe { std::slice::from_raw_parts_mut(raw.as_mut_ptr().cast::<u8>(), raw.len() * 8) }.fill(GUARD);
        Buf { raw, len }
    }
    fn ptr(&mut self) -> *mut u8 {
        self.raw.as_mut_ptr().cast()
    }
    fn guards_ok(&self) -> bool {
        // SAFETY: as in `new`.
        let b = unsafe { std::slice::from_raw_parts(self.raw.as_ptr().cast::<u8>(), self.raw.len() * 8) };
        b[self.len..].iter().all(|&x| x == GUARD)
    }
}

/// A pointer for an out-argument of type T in `buf`: NULL, misaligned, or fine.
fn out_ptr<T>(b: &mut Bytes, buf: &mut Buf) -> *mut T {
    match b.u8() % 8 {
        0 => null_mut(),
        1 if core::mem::align_of::<T>() > 1 => buf.ptr().wrapping_add(1).cast(),
        _ => buf.ptr().cast(),
    }
}

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes { data, origin: [0.0; 2], size: 32.0 };
    let pick = b.u8();
    let owned: Vec<u8> = match pick % 8 {
        7 => b.data.to_vec(),
        k => {
            let mut m = MAPS[usize::from(k) % MAPS.len()].to_vec();
            if pick & 0x80 != 0 && !m.is_empty() {
                let at = b.u32() as usize % m.len();
                m[at] ^= b.u8() | 1;
            }
            m
        }
    };
    let mut map = MtrMap { opaque: [0; MTR_MAP_WORDS] };
    let mut why = MtrLoadFailure { offset: 0, message: null() };
    // SAFETY: `owned` and `map`, `why` are valid for the call.
    let e = unsafe { mtr_map_load(owned.as_ptr(), owned.len(), &mut map, &mut why) };
    assert!(e == MtrError::Ok || e == MtrError::InvalidMap);
    if e == MtrError::InvalidMap {
        assert!(!why.message.is_null());
    }
    let mut info = MtrMapInfo::default();
    // SAFETY: valid pointers.
    let loaded = unsafe { mtr_map_info(&map, &mut info) } == MtrError::Ok;
    if loaded {
        b.origin = [info.origin_x, info.origin_y];
        b.size = info.cell_size * info.width.max(info.height) as f32;
    }
    let cells = u64::from(info.width) * u64::from(info.height);

    let mut out = Buf::new(4096);
    let mut mem: Option<Buf> = None;
    let mut planner: *mut MtrPlanner = null_mut();
    let mut cap_made = 0u32;
    let mut targets = [MtrTarget::default(); 48];
    for _ in 0..200 {
        if b.data.is_empty() {
            break;
        }
        let call = b.u8() % 16;
        // SAFETY (all calls below): every pointer is NULL, or points into
        // `out` (4096 bytes, enough for any output asked for: list
        // capacities are capped to fit), `targets`, `map` or `mem`, with
        // lengths that fit them; misaligned ones point inside `out` too.
        unsafe {
            let e = match call {
                0 => {
                    let p: *mut u32 = out_ptr(&mut b, &mut out);
                    let (x, y) = (b.f(0), b.f(1));
                    let e = mtr_map_cell_at(&map, x, y, p);
                    if e == MtrError::Ok {
                        let c = p.read();
                        assert!(c == MTR_NONE || u64::from(c) < cells);
                    }
                    e
                }
                1 => {
                    let p: *mut u8 = out_ptr(&mut b, &mut out);
                    mtr_map_cell_is_free(&map, b.u32() % (cells as u32).saturating_add(2).max(1), p)
                }
                2 => {
                    let cell = b.u32() % (cells as u32).saturating_add(2).max(1);
                    let cap = b.count();
                    let fits = cap.min(4096 / size_of::<MtrEntry>() - 1);
                    let list: *mut MtrEntry = if b.u8() % 4 == 0 { null_mut() } else { out.ptr().cast() };
                    let mut n = 0usize;
                    let asked = if list.is_null() { cap } else { fits };
                    let e = mtr_map_cell_entries(&map, cell, list, asked, &mut n);
                    if e == MtrError::Ok && !list.is_null() {
                        for k in 0..n.min(asked) {
                            let en = list.add(k).read();
                            assert!(en.mtr < info.mtr_count && en.s <= en.t);
                        }
                    }
                    e
                }
                3 => {
                    let p: *mut MtrVec2 = out_ptr(&mut b, &mut out);
                    let (m, s) = (b.u32() % info.mtr_count.saturating_add(2), b.f(2));
                    mtr_path_point(&map, m, s, p)
                }
                4 => {
                    let cap = b.count().min(4096 / 8 - 1);
                    let mut n = 0usize;
                    mtr_path_vertices(&map, b.u32() % info.mtr_count.saturating_add(2), out.ptr().cast(), cap, &mut n)
                }
                5 => {
                    let p: *mut u8 = out_ptr(&mut b, &mut out);
                    mtr_map_line_of_sight(&map, b.f(0), b.f(1), b.f(0), b.f(1), p)
                }
                6 => {
                    let pose = MtrPose { x: b.f(0), y: b.f(1), heading: b.f(2) };
                    let view = MtrView { angle: b.f(2), r_near: b.f(2), r_far: b.f(2) };
                    let p: *mut u8 = out_ptr(&mut b, &mut out);
                    mtr_sees(&map, &pose, &view, b.f(0), b.f(1), p)
                }
                7 => {
                    let t = MtrTarget { x: b.f(0), y: b.f(1), vx: b.f(2), vy: b.f(2) };
                    let mut o = MtrTarget::default();
                    let e = mtr_advance(&map, &t, b.f(2), &mut o);
                    if e == MtrError::Ok && loaded {
                        assert!(o.x.is_finite() && o.y.is_finite());
                    }
                    e
                }
                8 | 9 => {
                    // Create a planner over fresh memory of some size.
                    let cap = match b.u8() % 4 {
                        0 => b.u32(),
                        _ => u32::from(b.u8()),
                    };
                    let mut cfg = MtrPlannerConfig::default();
                    mtr_planner_config_default(&mut cfg);
                    cfg.horizon = match b.u8() % 4 {
                        0 => b.u32(),
                        _ => u32::from(b.u8() % 22),
                    };
                    if b.u8() % 2 == 0 {
                        cfg.dt = b.f(2);
                        cfg.camera_speed = b.f(2);
                        cfg.target_speed = b.f(2);
                        cfg.view = MtrView { angle: b.f(2), r_near: b.f(2), r_far: b.f(2) };
                    }
                    cfg.ghosts = b.u8();
                    cfg.unlimited_speed = b.u8() % 4;
                    cfg.standoff = b.u8();
                    cfg.search = b.u8() % 4;
                    let start = MtrPose { x: b.f(0), y: b.f(1), heading: b.f(2) };
                    let mut l = MtrPlannerLayout::default();
                    let le = mtr_planner_layout(cap, cfg.horizon, &mut l);
                    let need = if le == MtrError::Ok { l.bytes } else { 1 << 16 };
                    // Right size, a little short, or much too small; sometimes misaligned.
                    let len = match b.u8() % 4 {
                        0 => need.saturating_sub(1 + usize::from(b.u8())),
                        1 => usize::from(b.u8()) * 8,
                        _ => need,
                    }
                    .min(64 << 20);
                    let mut buf = Buf::new(len + 8);
                    let shift = if b.u8() % 5 == 0 { 4 } else { 0 };
                    let mut h = null_mut();
                    let base = buf.ptr().wrapping_add(shift).cast::<c_void>();
                    let e = mtr_planner_create(&map, &cfg, &start, cap, base, len, &mut h);
                    assert!(buf.guards_ok_from(shift + len), "create wrote past the buffer");
                    if e == MtrError::Ok {
                        assert!(le == MtrError::Ok && len >= l.bytes && h.cast::<c_void>() == base);
                        planner = h;
                        cap_made = cap;
                        mem = Some(buf.with_len(shift + len));
                    }
                    e
                }
                10..=12 => {
                    let n = usize::from(b.u8()) % (targets.len() + 1);
                    for t in targets.iter_mut().take(n) {
                        *t = MtrTarget { x: b.f(0), y: b.f(1), vx: b.f(2), vy: b.f(2) };
                    }
                    let group = match b.u8() % 4 {
                        0 => b.u32(),
                        _ => n as u32 + u32::from(b.u8() % 8),
                    };
                    let mut o = MtrStepOutput::default();
                    let seen = if n > 0 && b.u8() % 16 == 0 { null() } else { targets.as_ptr() };
                    let e = mtr_planner_step(planner, seen, n, group, &mut o);
                    if e == MtrError::Ok {
                        assert!(o.pose.x.is_finite() && o.pose.y.is_finite() && o.pose.heading.is_finite());
                        assert!(o.targets <= cap_made && o.ghosts <= o.targets && o.plan_len <= MTR_MAX_HORIZON);
                    }
                    e
                }
                13 => {
                    let mut n = usize::MAX;
                    let cap = b.count().min(4096 / 8 - 1);
                    let which = b.u8() % 3;
                    let e = match which {
                        0 => mtr_planner_plan(planner, out.ptr().cast(), cap, &mut n),
                        1 => mtr_planner_ghosts(planner, out.ptr().cast(), cap, &mut n),
                        _ => mtr_planner_targets(planner, out.ptr().cast(), cap, &mut n),
                    };
                    if e == MtrError::Ok {
                        // The plan is bounded by the horizon, targets and ghosts by the capacity.
                        let bound = if which == 0 { MTR_MAX_HORIZON } else { cap_made };
                        assert!(n <= bound as usize);
                        let pts = out.ptr().cast::<MtrVec2>();
                        for k in 0..n.min(cap) {
                            let p = pts.add(k).read();
                            assert!(p.x.is_finite() && p.y.is_finite());
                        }
                    }
                    e
                }
                14 => {
                    let mut pose = MtrPose::default();
                    let mut m = 0u32;
                    let e = mtr_planner_pose(planner, &mut pose);
                    if e == MtrError::Ok {
                        assert!(pose.x.is_finite() && pose.y.is_finite());
                        assert_eq!(mtr_planner_current_mtr(planner, &mut m), MtrError::Ok);
                        assert!(m == MTR_NONE || m < info.mtr_count);
                        let (mut goal, mut possible) = (0u32, 0u32);
                        assert_eq!(mtr_planner_search(planner, &mut goal, &mut possible), MtrError::Ok);
                        assert!(goal == MTR_NONE || goal < info.mtr_count);
                        assert!(possible == MTR_NONE || possible <= info.mtr_count);
                        let q = m.wrapping_add(u32::from(b.u8()));
                        let mut flag = 0u8;
                        let e2 = mtr_planner_maybe_in(planner, q, &mut flag);
                        assert!(e2 == MtrError::Ok || (e2 == MtrError::OutOfRange && q >= info.mtr_count));
                    }
                    e
                }
                _ => {
                    let p: *mut MtrVec2 = out_ptr(&mut b, &mut out);
                    mtr_clip_speed(b.f(2), b.f(2), b.f(2), p)
                }
            };
            let _ = e;
        }
        assert!(out.guards_ok(), "a call wrote past its output buffer");
        if let Some(m) = &mem {
            assert!(m.guards_ok(), "a planner call wrote past the planner's memory");
        }
    }
});

impl Buf {
    fn with_len(mut self, len: usize) -> Buf {
        self.len = len;
        self
    }
    fn guards_ok_from(&self, from: usize) -> bool {
        // SAFETY: as in `new`.
        let b = unsafe { std::slice::from_raw_parts(self.raw.as_ptr().cast::<u8>(), self.raw.len() * 8) };
        b.get(from..).is_none_or(|r| r.iter().all(|&x| x == GUARD))
    }
}
