//! Bad input at the C ABI: every kind gets its own error code, the planner
//! is unchanged by a refused call (its later poses equal those of a planner
//! that never saw the bad calls), and nothing is written outside the
//! caller's buffers (guard bytes around them stay intact).

use core::ptr::{null, null_mut};
use mtr_capi::*;
use std::path::PathBuf;

fn bars() -> Vec<u8> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/golden/bars.mtr");
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e} (the committed golden map)", p.display()))
}

fn load(bytes: &[u8]) -> MtrMap {
    let mut map = MtrMap {
        opaque: [0; MTR_MAP_WORDS],
    };
    let e = unsafe { mtr_map_load(bytes.as_ptr(), bytes.len(), &mut map, null_mut()) };
    assert_eq!(e, MtrError::Ok);
    map
}

fn cfg(map: &MtrMap) -> MtrPlannerConfig {
    let mut c = MtrPlannerConfig::default();
    let mut info = MtrMapInfo::default();
    unsafe {
        assert_eq!(mtr_planner_config_default(&mut c), MtrError::Ok);
        assert_eq!(mtr_map_info(map, &mut info), MtrError::Ok);
    }
    c.view.r_far = 25.0 * info.cell_size;
    c
}

const GUARD: u8 = 0xA5;

/// A buffer of `bytes` for a planner, 64-aligned, with 64 guard bytes on each side.
struct Guarded {
    raw: Vec<u64>,
    bytes: usize,
}

impl Guarded {
    fn new(bytes: usize) -> Self {
        let mut raw = vec![0u64; (bytes + 128).div_ceil(8) + 8];
        let b: &mut [u8] = bytemuck_bytes(&mut raw);
        b.fill(GUARD);
        Guarded { raw, bytes }
    }
    fn front(&mut self) -> usize {
        let base = self.raw.as_ptr() as usize;
        (base + 64).next_multiple_of(64) - base
    }
    fn mem(&mut self) -> *mut core::ffi::c_void {
        let off = self.front();
        unsafe { self.raw.as_mut_ptr().cast::<u8>().add(off).cast() }
    }
    fn guards_intact(&mut self) -> bool {
        let off = self.front();
        let bytes = self.bytes;
        let b: &[u8] = bytemuck_bytes(&mut self.raw);
        b[..off].iter().all(|&x| x == GUARD) && b[off + bytes..].iter().all(|&x| x == GUARD)
    }
}

fn bytemuck_bytes(v: &mut [u64]) -> &mut [u8] {
    unsafe { core::slice::from_raw_parts_mut(v.as_mut_ptr().cast::<u8>(), v.len() * 8) }
}

fn make(map: &MtrMap, c: &MtrPlannerConfig, capacity: u32, g: &mut Guarded) -> *mut MtrPlanner {
    let start = MtrPose {
        x: 30.0,
        y: 10.0,
        heading: 0.0,
    };
    let mut p = null_mut();
    let e = unsafe { mtr_planner_create(map, c, &start, capacity, g.mem(), g.bytes, &mut p) };
    assert_eq!(e, MtrError::Ok);
    p
}

fn layout(capacity: u32, horizon: u32) -> MtrPlannerLayout {
    let mut l = MtrPlannerLayout::default();
    assert_eq!(
        unsafe { mtr_planner_layout(capacity, horizon, &mut l) },
        MtrError::Ok
    );
    l
}

#[test]
fn api_version_and_messages() {
    assert_eq!(mtr_api_version(), MTR_API_VERSION);
    for code in -1..=12 {
        let s = unsafe { core::ffi::CStr::from_ptr(mtr_error_message(code)) };
        assert!(!s.to_bytes().is_empty());
    }
    let ok = unsafe { core::ffi::CStr::from_ptr(mtr_error_message(0)) };
    assert_eq!(ok.to_str().unwrap(), "ok");
    let unknown = unsafe { core::ffi::CStr::from_ptr(mtr_error_message(99)) };
    assert_eq!(unknown.to_str().unwrap(), "unknown error code");
}

#[test]
fn map_load_errors() {
    let bytes = bars();
    let mut map = MtrMap {
        opaque: [7; MTR_MAP_WORDS],
    };
    let before = map.opaque;
    let mut why = MtrLoadFailure {
        offset: 0,
        message: null(),
    };
    unsafe {
        assert_eq!(
            mtr_map_load(null(), 10, &mut map, &mut why),
            MtrError::NullPointer
        );
        assert_eq!(
            mtr_map_load(bytes.as_ptr(), bytes.len(), null_mut(), &mut why),
            MtrError::NullPointer
        );
        let mis = (&mut map as *mut MtrMap)
            .cast::<u8>()
            .add(1)
            .cast::<MtrMap>();
        assert_eq!(
            mtr_map_load(bytes.as_ptr(), bytes.len(), mis, &mut why),
            MtrError::Misaligned
        );
        assert_eq!(
            mtr_map_load(bytes.as_ptr(), usize::MAX, &mut map, &mut why),
            MtrError::BadLength
        );
        // A truncated file and a flipped byte: validation fails, the handle is untouched.
        assert_eq!(
            mtr_map_load(bytes.as_ptr(), bytes.len() - 1, &mut map, &mut why),
            MtrError::InvalidMap
        );
        assert!(!why.message.is_null());
        let mut bad = bytes.clone();
        bad[bytes.len() / 2] ^= 0x40;
        why.message = null();
        assert_eq!(
            mtr_map_load(bad.as_ptr(), bad.len(), &mut map, &mut why),
            MtrError::InvalidMap
        );
        let msg = core::ffi::CStr::from_ptr(why.message).to_str().unwrap();
        assert!(msg.contains("checksum"), "{msg}");
        // `why` may be NULL.
        assert_eq!(
            mtr_map_load(bad.as_ptr(), bad.len(), &mut map, null_mut()),
            MtrError::InvalidMap
        );
    }
    assert_eq!(map.opaque, before);
    // A handle never loaded is refused everywhere.
    let zero = MtrMap {
        opaque: [0; MTR_MAP_WORDS],
    };
    let mut info = MtrMapInfo::default();
    let mut cell = 0u32;
    unsafe {
        assert_eq!(mtr_map_info(&zero, &mut info), MtrError::BadHandle);
        assert_eq!(
            mtr_map_cell_at(&map, 1.0, 1.0, &mut cell),
            MtrError::BadHandle
        );
        assert_eq!(mtr_map_info(null(), &mut info), MtrError::NullPointer);
    }
}

#[test]
fn lookup_errors() {
    let bytes = bars();
    let map = load(&bytes);
    let mut info = MtrMapInfo::default();
    unsafe { assert_eq!(mtr_map_info(&map, &mut info), MtrError::Ok) };
    let cells = info.width * info.height;
    let mut u = 0u32;
    let mut b = 0u8;
    let mut f = 0.0f32;
    let mut v = MtrVec2::default();
    let mut n = 0usize;
    unsafe {
        assert_eq!(
            mtr_map_cell_at(&map, f32::NAN, 1.0, &mut u),
            MtrError::NotFinite
        );
        assert_eq!(mtr_map_cell_at(&map, -1e9, 1.0, &mut u), MtrError::Ok);
        assert_eq!(u, MTR_NONE);
        assert_eq!(
            mtr_map_cell_at(&map, 1.0, 1.0, null_mut()),
            MtrError::NullPointer
        );
        let mis = (&mut u as *mut u32).cast::<u8>().add(1).cast::<u32>();
        assert_eq!(mtr_map_cell_at(&map, 1.0, 1.0, mis), MtrError::Misaligned);
        assert_eq!(
            mtr_map_cell_is_free(&map, cells, &mut b),
            MtrError::OutOfRange
        );
        assert_eq!(
            mtr_map_cell_center(&map, u32::MAX, &mut v),
            MtrError::OutOfRange
        );
        assert_eq!(
            mtr_map_cell_entries(&map, cells, null_mut(), 0, &mut n),
            MtrError::OutOfRange
        );
        assert_eq!(
            mtr_path_length(&map, info.mtr_count, &mut f),
            MtrError::OutOfRange
        );
        assert_eq!(
            mtr_path_point(&map, 0, f32::INFINITY, &mut v),
            MtrError::NotFinite
        );
        assert_eq!(
            mtr_path_param(&map, 0, f32::NAN, 0.0, &mut f),
            MtrError::NotFinite
        );
        assert_eq!(
            mtr_map_line_of_sight(&map, 0.0, 0.0, f32::NAN, 0.0, &mut b),
            MtrError::NotFinite
        );
        assert_eq!(
            mtr_clip_speed(1.0, f32::NAN, 1.0, &mut v),
            MtrError::NotFinite
        );
        let t = MtrTarget {
            x: 1.0,
            y: f32::NEG_INFINITY,
            vx: 0.0,
            vy: 0.0,
        };
        let mut o = MtrTarget::default();
        assert_eq!(mtr_advance(&map, &t, 0.1, &mut o), MtrError::NotFinite);
        let pose = MtrPose {
            x: f32::NAN,
            y: 0.0,
            heading: 0.0,
        };
        let view = MtrView {
            angle: 1.0,
            r_near: 0.0,
            r_far: 10.0,
        };
        assert_eq!(
            mtr_sees(&map, &pose, &view, 1.0, 1.0, &mut b),
            MtrError::NotFinite
        );
        assert_eq!(
            mtr_sees(&map, null(), &view, 1.0, 1.0, &mut b),
            MtrError::NullPointer
        );
        // A list: count query with NULL, then a non-zero capacity with NULL.
        let busy = (0..cells).find(|&c| {
            let mut k = 0usize;
            mtr_map_cell_entries(&map, c, null_mut(), 0, &mut k);
            k >= 2
        });
        let cell = busy.expect("bars has cells seen by two MTRs");
        assert_eq!(
            mtr_map_cell_entries(&map, cell, null_mut(), 0, &mut n),
            MtrError::Ok
        );
        assert!(n >= 2);
        assert_eq!(
            mtr_map_cell_entries(&map, cell, null_mut(), 3, &mut n),
            MtrError::BadLength
        );
        assert_eq!(
            mtr_map_cell_entries(&map, cell, null_mut(), usize::MAX, &mut n),
            MtrError::BadLength
        );
        // Capacity 1 writes one entry and nothing past it, and reports the total.
        let mut out = [MtrEntry {
            mtr: 999,
            s: 9.0,
            t: 9.0,
        }; 3];
        assert_eq!(
            mtr_map_cell_entries(&map, cell, out.as_mut_ptr(), 1, &mut n),
            MtrError::Ok
        );
        assert!(n >= 2);
        assert_ne!(out[0].mtr, 999);
        assert_eq!(
            out[1],
            MtrEntry {
                mtr: 999,
                s: 9.0,
                t: 9.0
            }
        );
    }
}

#[test]
fn planner_create_errors() {
    let bytes = bars();
    let map = load(&bytes);
    let c = cfg(&map);
    let l = layout(256, 20);
    assert!(l.align.is_power_of_two() && l.align <= 64);
    let mut g = Guarded::new(l.bytes);
    let start = MtrPose {
        x: 30.0,
        y: 10.0,
        heading: 0.0,
    };
    let mut p = null_mut();
    let mut out = MtrPlannerLayout::default();
    unsafe {
        assert_eq!(mtr_planner_layout(0, 20, &mut out), MtrError::BadCapacity);
        assert_eq!(
            mtr_planner_layout(MTR_MAX_CAPACITY + 1, 20, &mut out),
            MtrError::BadCapacity
        );
        assert_eq!(mtr_planner_layout(16, 0, &mut out), MtrError::BadCapacity);
        assert_eq!(
            mtr_planner_layout(16, MTR_MAX_HORIZON + 1, &mut out),
            MtrError::BadCapacity
        );
        assert_eq!(
            mtr_planner_layout(MTR_MAX_CAPACITY, MTR_MAX_HORIZON, &mut out),
            MtrError::Ok
        );
        let mem = g.mem();
        assert_eq!(
            mtr_planner_create(&map, &c, &start, 256, mem, l.bytes - 1, &mut p),
            MtrError::BufferTooSmall
        );
        assert_eq!(
            mtr_planner_create(
                &map,
                &c,
                &start,
                256,
                mem.cast::<u8>().add(1).cast(),
                l.bytes,
                &mut p
            ),
            MtrError::Misaligned
        );
        assert_eq!(
            mtr_planner_create(&map, &c, &start, 256, null_mut(), l.bytes, &mut p),
            MtrError::NullPointer
        );
        assert_eq!(
            mtr_planner_create(&map, &c, &start, 0, mem, l.bytes, &mut p),
            MtrError::BadCapacity
        );
        assert_eq!(
            mtr_planner_create(&map, &c, &start, 256, mem, l.bytes, null_mut()),
            MtrError::NullPointer
        );
        let mut nan = c;
        nan.dt = f32::NAN;
        assert_eq!(
            mtr_planner_create(&map, &nan, &start, 256, mem, l.bytes, &mut p),
            MtrError::NotFinite
        );
        let far = MtrPose {
            x: 1.0,
            y: f32::INFINITY,
            heading: 0.0,
        };
        assert_eq!(
            mtr_planner_create(&map, &c, &far, 256, mem, l.bytes, &mut p),
            MtrError::NotFinite
        );
        let mut long = c;
        long.horizon = 21;
        assert_eq!(
            mtr_planner_create(&map, &long, &start, 256, mem, l.bytes, &mut p),
            MtrError::BadCapacity
        );
        let zero = MtrMap {
            opaque: [0; MTR_MAP_WORDS],
        };
        assert_eq!(
            mtr_planner_create(&zero, &c, &start, 256, mem, l.bytes, &mut p),
            MtrError::BadHandle
        );
    }
    assert!(p.is_null(), "a refused create wrote its handle");
    assert!(g.guards_intact());
    // Exactly the layout's size works, and a planner's reads refuse a non-planner.
    let p = make(&map, &c, 256, &mut g);
    assert_eq!(p.cast::<core::ffi::c_void>(), g.mem());
    assert!(g.guards_intact());
    let junk = [0u64; 16];
    let mut pose = MtrPose::default();
    unsafe {
        assert_eq!(
            mtr_planner_pose(junk.as_ptr().cast(), &mut pose),
            MtrError::BadHandle
        );
        assert_eq!(mtr_planner_pose(null(), &mut pose), MtrError::NullPointer);
        assert_eq!(mtr_planner_pose(p, &mut pose), MtrError::Ok);
    }
    assert_eq!(pose, start);
}

/// Steps a planner through the golden-like walk; `bad` interleaves refused calls.
fn walk(map: &MtrMap, c: &MtrPlannerConfig, bad: bool) -> (Vec<MtrPose>, bool) {
    let l = layout(16, c.horizon);
    let mut g = Guarded::new(l.bytes);
    let p = make(map, c, 16, &mut g);
    let mut poses = Vec::new();
    for f in 0..120 {
        let t = f as f32 * 0.3;
        let seen: Vec<MtrTarget> = (0..12)
            .map(|k| MtrTarget {
                x: 30.0 + t + (k % 4) as f32,
                y: 10.0 + (k / 4) as f32,
                vx: 3.0,
                vy: 0.0,
            })
            .collect();
        let mut out = MtrStepOutput::default();
        if bad {
            let mut sentinel = MtrStepOutput {
                plan_len: 777,
                ..Default::default()
            };
            let mut nan = seen.clone();
            nan[3].vx = f32::NAN;
            unsafe {
                assert_eq!(
                    mtr_planner_step(p, nan.as_ptr(), nan.len(), 20, &mut sentinel),
                    MtrError::NotFinite
                );
                assert_eq!(
                    mtr_planner_step(p, seen.as_ptr(), seen.len(), 11, &mut sentinel),
                    MtrError::GroupTooSmall
                );
                assert_eq!(
                    mtr_planner_step(p, null(), 3, 20, &mut sentinel),
                    MtrError::BadLength
                );
                assert_eq!(
                    mtr_planner_step(p, seen.as_ptr(), seen.len(), 20, null_mut()),
                    MtrError::NullPointer
                );
                let mis = seen.as_ptr().cast::<u8>().add(2).cast::<MtrTarget>();
                assert_eq!(
                    mtr_planner_step(p, mis, 2, 20, &mut sentinel),
                    MtrError::Misaligned
                );
                assert_eq!(
                    mtr_planner_step(null_mut(), seen.as_ptr(), seen.len(), 20, &mut sentinel),
                    MtrError::NullPointer
                );
            }
            assert_eq!(sentinel.plan_len, 777, "a refused step wrote its output");
        }
        // 12 seen, a group of 20: more than the capacity of 16 with ghosts.
        unsafe {
            assert_eq!(
                mtr_planner_step(p, seen.as_ptr(), seen.len(), 20, &mut out),
                MtrError::Ok
            )
        };
        poses.push(out.pose);
    }
    // Reads with small capacities stay within them.
    let mut pts = [MtrVec2 { x: -1.0, y: -1.0 }; 4];
    let mut n = 0usize;
    unsafe {
        assert_eq!(
            mtr_planner_targets(p, pts.as_mut_ptr(), 2, &mut n),
            MtrError::Ok
        );
        assert!(n >= 2);
        assert_eq!(pts[2], MtrVec2 { x: -1.0, y: -1.0 });
        assert_eq!(
            mtr_planner_plan(p, null_mut(), 1, &mut n),
            MtrError::BadLength
        );
        assert_eq!(mtr_planner_ghosts(p, null_mut(), 0, &mut n), MtrError::Ok);
        assert!(n <= 16);
    }
    (poses, g.guards_intact())
}

#[test]
fn refused_steps_change_nothing_and_write_nothing() {
    let bytes = bars();
    let map = load(&bytes);
    let c = cfg(&map);
    let (clean, ok1) = walk(&map, &c, false);
    let (noisy, ok2) = walk(&map, &c, true);
    assert!(
        ok1 && ok2,
        "a guard byte around the planner buffer was overwritten"
    );
    assert_eq!(clean, noisy, "refused calls changed the planner's state");
    assert!(
        clean.iter().any(|p| (p.x - 30.0).abs() > 1.0),
        "the camera never moved"
    );
}

#[test]
fn off_map_and_over_capacity_targets_match_the_runtime() {
    // The ABI's conversion (off-map dropped, then the first `capacity`) must
    // give the runtime planner's own result on the raw list.
    let bytes = bars();
    let map = load(&bytes);
    let rt = mtr_runtime::MtrMap::from_bytes(&bytes).unwrap();
    let c = cfg(&map);
    let l = layout(8, c.horizon);
    let mut g = Guarded::new(l.bytes);
    let p = make(&map, &c, 8, &mut g);
    let start = MtrPose {
        x: 30.0,
        y: 10.0,
        heading: 0.0,
    };
    let mut native: mtr_runtime::Planner<8, 20> =
        mtr_runtime::Planner::new(rt, c_rt(&c), start_rt(start));
    for f in 0..60 {
        let t = f as f32 * 0.25;
        let seen: Vec<MtrTarget> = (0..14)
            .map(|k| {
                let off = if k % 5 == 1 { -1e4 } else { 0.0 };
                MtrTarget {
                    x: 30.0 + t + (k % 4) as f32 + off,
                    y: 10.0 + (k / 4) as f32,
                    vx: 2.5,
                    vy: 0.5,
                }
            })
            .collect();
        let obs: Vec<mtr_runtime::TargetObs> = seen
            .iter()
            .map(|s| mtr_runtime::TargetObs {
                pos: [s.x, s.y],
                vel: [s.vx, s.vy],
            })
            .collect();
        let mut out = MtrStepOutput::default();
        unsafe {
            assert_eq!(
                mtr_planner_step(p, seen.as_ptr(), seen.len(), 14, &mut out),
                MtrError::Ok
            )
        };
        let want = native.step(&obs, 14);
        assert_eq!(out.status, want.status.0, "frame {f}");
        assert_eq!(
            (out.pose.x, out.pose.y, out.pose.heading),
            (want.pose.pos[0], want.pose.pos[1], want.pose.heading),
            "frame {f}"
        );
        assert!(
            out.status & MTR_STATUS_INVALID_INPUT != 0
                && out.status & MTR_STATUS_CAPACITY_EXCEEDED != 0
        );
    }
    assert!(g.guards_intact());
}

fn c_rt(c: &MtrPlannerConfig) -> mtr_runtime::PlannerConfig {
    mtr_runtime::PlannerConfig {
        horizon: c.horizon,
        dt: c.dt,
        camera_speed: c.camera_speed,
        target_speed: c.target_speed,
        view: mtr_runtime::View {
            angle: c.view.angle,
            r_near: c.view.r_near,
            r_far: c.view.r_far,
        },
        ghosts: c.ghosts != 0,
        unlimited_speed: c.unlimited_speed != 0,
        standoff: c.standoff != 0,
        search: c.search != 0,
    }
}

fn start_rt(p: MtrPose) -> mtr_runtime::CameraPose {
    mtr_runtime::CameraPose {
        pos: [p.x, p.y],
        heading: p.heading,
    }
}
