//! The golden scenario driven through the C ABI (as `examples/follow.c`
//! drives it) gives the same poses, bit for bit, as the runtime's own
//! `mtr_runtime::scenario::run`: the ABI adds no arithmetic of its own.
//! And the ABI's lookups agree with the runtime's on every cell.

use mtr_capi::*;
use std::path::PathBuf;

fn bars() -> Vec<u8> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/golden/bars.mtr");
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e} (the committed golden map)", p.display()))
}

/// 8-aligned planner memory.
fn buffer(bytes: usize) -> Vec<u64> {
    vec![0u64; bytes.div_ceil(8)]
}

/// The scenario of `mtr_runtime::scenario`, written against the ABI only.
fn abi_poses(bytes: &[u8], frames: u32, capacity: u32) -> Vec<[u32; 3]> {
    const GROUP: usize = 8;
    let mut map = MtrMap {
        opaque: [0; MTR_MAP_WORDS],
    };
    let mut info = MtrMapInfo::default();
    let mut layout = MtrPlannerLayout::default();
    unsafe {
        assert_eq!(
            mtr_map_load(bytes.as_ptr(), bytes.len(), &mut map, core::ptr::null_mut()),
            MtrError::Ok
        );
        assert_eq!(mtr_map_info(&map, &mut info), MtrError::Ok);
    }
    let cs = info.cell_size;
    let cfg = MtrPlannerConfig {
        horizon: 20,
        dt: 0.1,
        camera_speed: 20.0 * cs,
        target_speed: 10.0 * cs,
        view: MtrView {
            angle: 1.6,
            r_near: 0.0,
            r_far: 25.0 * cs,
        },
        ghosts: 1,
        unlimited_speed: 0,
        standoff: 1,
        search: 1,
    };
    let mut len = 0.0f32;
    if info.mtr_count > 0 {
        unsafe { assert_eq!(mtr_path_length(&map, 0, &mut len), MtrError::Ok) };
    }
    let has_path = info.mtr_count > 0 && len > 0.0;
    let centre_at = |s: f32| -> [f32; 2] {
        if has_path {
            let mut p = MtrVec2::default();
            unsafe { assert_eq!(mtr_path_point(&map, 0, s, &mut p), MtrError::Ok) };
            [p.x, p.y]
        } else {
            [
                info.origin_x + 0.5 * cs * info.width as f32,
                info.origin_y + 0.5 * cs * info.height as f32,
            ]
        }
    };
    let ds = if has_path {
        0.9 * cfg.target_speed * cfg.dt / len
    } else {
        0.0
    };
    let offs: Vec<[f32; 2]> = (0..GROUP)
        .map(|k| {
            [
                ((k % 3) as f32 - 1.0) * 0.8 * cs,
                ((k / 3) as f32 - 1.0) * 0.8 * cs,
            ]
        })
        .collect();
    let c0 = centre_at(0.0);
    let mut tg = [MtrTarget {
        x: c0[0],
        y: c0[1],
        vx: 0.0,
        vy: 0.0,
    }; GROUP];
    let start = MtrPose {
        x: c0[0],
        y: c0[1],
        heading: 0.0,
    };
    unsafe { assert_eq!(mtr_planner_layout(capacity, 20, &mut layout), MtrError::Ok) };
    let mut mem = buffer(layout.bytes);
    let mut planner: *mut MtrPlanner = core::ptr::null_mut();
    unsafe {
        assert_eq!(
            mtr_planner_create(
                &map,
                &cfg,
                &start,
                capacity,
                mem.as_mut_ptr().cast(),
                layout.bytes,
                &mut planner
            ),
            MtrError::Ok
        );
    }
    let mut pose = start;
    let (mut s, mut dir) = (0.0f32, 1.0f32);
    let mut out = Vec::new();
    for _ in 0..frames {
        let mut seen = Vec::new();
        for t in &tg {
            let mut v = 0u8;
            unsafe {
                assert_eq!(
                    mtr_sees(&map, &pose, &cfg.view, t.x, t.y, &mut v),
                    MtrError::Ok
                )
            };
            if v != 0 {
                seen.push(*t);
            }
        }
        let mut o = MtrStepOutput::default();
        unsafe {
            assert_eq!(
                mtr_planner_step(planner, seen.as_ptr(), seen.len(), GROUP as u32, &mut o),
                MtrError::Ok
            );
        }
        pose = o.pose;
        out.push([pose.x.to_bits(), pose.y.to_bits(), pose.heading.to_bits()]);
        s += dir * ds;
        if s >= 1.0 {
            s = 1.0;
            dir = -1.0;
        } else if s <= 0.0 {
            s = 0.0;
            dir = 1.0;
        }
        let c = centre_at(s);
        for (t, off) in tg.iter_mut().zip(&offs) {
            let goal = [c[0] + off[0], c[1] + off[1]];
            let mut v = MtrVec2::default();
            unsafe {
                assert_eq!(
                    mtr_clip_speed(
                        (goal[0] - t.x) / cfg.dt,
                        (goal[1] - t.y) / cfg.dt,
                        cfg.target_speed,
                        &mut v
                    ),
                    MtrError::Ok
                );
                let moving = MtrTarget {
                    x: t.x,
                    y: t.y,
                    vx: v.x,
                    vy: v.y,
                };
                assert_eq!(mtr_advance(&map, &moving, cfg.dt, t), MtrError::Ok);
            }
        }
    }
    out
}

fn native_poses(bytes: &[u8], frames: u32) -> Vec<[u32; 3]> {
    let map = mtr_runtime::MtrMap::from_bytes(bytes).unwrap();
    let mut v = Vec::new();
    mtr_runtime::scenario::run(map, frames, |_, o| {
        v.push([
            o.pose.pos[0].to_bits(),
            o.pose.pos[1].to_bits(),
            o.pose.heading.to_bits(),
        ]);
    });
    v
}

#[test]
fn abi_scenario_is_bit_identical_to_the_runtime() {
    let bytes = bars();
    let native = native_poses(&bytes, 300);
    // The camera must actually travel, or the comparison says little.
    let first = f32::from_bits(native[0][0]);
    assert!(
        native
            .iter()
            .any(|p| (f32::from_bits(p[0]) - first).abs() > 10.0),
        "camera hardly moves"
    );
    for capacity in [8, 16, 256, MTR_MAX_CAPACITY] {
        let abi = abi_poses(&bytes, 300, capacity);
        for (f, (a, n)) in abi.iter().zip(&native).enumerate() {
            assert_eq!(
                a, n,
                "capacity {capacity}, frame {f}: ABI pose differs from the runtime's"
            );
        }
        assert_eq!(abi.len(), native.len());
    }
}

#[test]
fn lookups_agree_with_the_runtime_on_every_cell() {
    let bytes = bars();
    let rt = mtr_runtime::MtrMap::from_bytes(&bytes).unwrap();
    let mut map = MtrMap {
        opaque: [0; MTR_MAP_WORDS],
    };
    unsafe {
        assert_eq!(
            mtr_map_load(bytes.as_ptr(), bytes.len(), &mut map, core::ptr::null_mut()),
            MtrError::Ok
        )
    };
    let cells = rt.width() * rt.height();
    let mut buf = [MtrEntry::default(); 64];
    for cell in 0..cells {
        let mut free = 9u8;
        let mut n = usize::MAX;
        unsafe {
            assert_eq!(mtr_map_cell_is_free(&map, cell, &mut free), MtrError::Ok);
            assert_eq!(
                mtr_map_cell_entries(&map, cell, buf.as_mut_ptr(), buf.len(), &mut n),
                MtrError::Ok
            );
        }
        assert_eq!(free != 0, rt.is_free(cell));
        let want: Vec<MtrEntry> = rt
            .entries(cell)
            .map(|e| MtrEntry {
                mtr: e.mtr,
                s: e.s,
                t: e.t,
            })
            .collect();
        assert_eq!(&buf[..n], &want[..], "cell {cell}");
    }
    for mtr in 0..rt.mtr_count() {
        let mut n = 0usize;
        let mut v = vec![MtrVec2::default(); 4096];
        unsafe {
            assert_eq!(
                mtr_path_vertices(&map, mtr, v.as_mut_ptr(), v.len(), &mut n),
                MtrError::Ok
            )
        };
        let want: Vec<MtrVec2> = rt
            .path_vertices(mtr)
            .map(|p| MtrVec2 { x: p[0], y: p[1] })
            .collect();
        assert_eq!(&v[..n], &want[..]);
    }
}

#[test]
fn search_read_outs_match_the_runtime() {
    // A group seen for 30 frames, then gone: the camera searches, and the
    // ABI's goal, belief size and per-MTR belief equal the runtime's.
    let bytes = bars();
    let rt = mtr_runtime::MtrMap::from_bytes(&bytes).unwrap();
    let mut map = MtrMap {
        opaque: [0; MTR_MAP_WORDS],
    };
    let mut cfg = MtrPlannerConfig::default();
    let mut layout = MtrPlannerLayout::default();
    unsafe {
        assert_eq!(
            mtr_map_load(bytes.as_ptr(), bytes.len(), &mut map, core::ptr::null_mut()),
            MtrError::Ok
        );
        assert_eq!(mtr_planner_config_default(&mut cfg), MtrError::Ok);
        assert_eq!(
            mtr_planner_layout(32, cfg.horizon, &mut layout),
            MtrError::Ok
        );
    }
    let start = MtrPose {
        x: 30.0,
        y: 10.0,
        heading: 0.0,
    };
    let mut mem = buffer(layout.bytes);
    let mut p: *mut MtrPlanner = core::ptr::null_mut();
    unsafe {
        assert_eq!(
            mtr_planner_create(
                &map,
                &cfg,
                &start,
                32,
                mem.as_mut_ptr().cast(),
                layout.bytes,
                &mut p
            ),
            MtrError::Ok
        );
    }
    let rt_cfg = mtr_runtime::PlannerConfig::default();
    let mut native: mtr_runtime::Planner<32, 20> = mtr_runtime::Planner::new(
        rt,
        rt_cfg,
        mtr_runtime::CameraPose {
            pos: [30.0, 10.0],
            heading: 0.0,
        },
    );
    let mut searched = 0;
    for f in 0..120 {
        let seen: Vec<MtrTarget> = if f < 30 {
            (0..6)
                .map(|k| MtrTarget {
                    x: 30.0 + 0.2 * f as f32 + k as f32,
                    y: 10.0,
                    vx: 2.0,
                    vy: 0.0,
                })
                .collect()
        } else {
            Vec::new()
        };
        let obs: Vec<mtr_runtime::TargetObs> = seen
            .iter()
            .map(|t| mtr_runtime::TargetObs {
                pos: [t.x, t.y],
                vel: [t.vx, t.vy],
            })
            .collect();
        let mut out = MtrStepOutput::default();
        unsafe {
            assert_eq!(
                mtr_planner_step(p, seen.as_ptr(), seen.len(), 6, &mut out),
                MtrError::Ok
            )
        };
        let want = native.step(&obs, 6);
        assert_eq!(out.status, want.status.0, "frame {f}");
        let (mut goal, mut possible) = (0u32, 0u32);
        unsafe {
            assert_eq!(
                mtr_planner_search(p, &mut goal, &mut possible),
                MtrError::Ok
            )
        };
        match native.search_info() {
            Some(i) => {
                assert_eq!(
                    (goal, possible),
                    (i.goal.unwrap_or(MTR_NONE), i.possible),
                    "frame {f}"
                );
                searched += 1;
            }
            None => assert_eq!((goal, possible), (MTR_NONE, MTR_NONE), "frame {f}"),
        }
        for m in 0..rt.mtr_count() {
            let mut b = 9u8;
            unsafe { assert_eq!(mtr_planner_maybe_in(p, m, &mut b), MtrError::Ok) };
            assert_eq!(b != 0, native.maybe_in(m), "frame {f}, MTR {m}");
        }
    }
    assert!(searched > 0, "the camera never searched");
    let mut b = 0u8;
    unsafe {
        assert_eq!(
            mtr_planner_maybe_in(p, rt.mtr_count(), &mut b),
            MtrError::OutOfRange
        )
    };
}
