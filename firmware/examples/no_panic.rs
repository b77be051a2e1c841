//! Link-time proof (not run) that the runtime has no panic path: every
//! public entry point is called on opaque inputs (the compiler can assume
//! nothing about them), and the panic handler calls a function that exists
//! nowhere. If any panic — an index out of bounds, an overflow check, an
//! `unwrap` — survives optimisation anywhere in what these calls reach, the
//! handler is reachable and the link fails naming that symbol, so
//! `.ci/firmware.sh` fails. Built with the firmware's release profile
//! (opt-level s, LTO), the build a firmware ships.
#![no_std]
#![no_main]

use core::hint::black_box;
use cortex_m_rt::entry;
use mtr_runtime::chain::{Direction, solve_chain};
use mtr_runtime::ghost::{ghost_radius, place_ghosts};
use mtr_runtime::lp::Lp;
use mtr_runtime::predict::{advance, clip_speed};
use mtr_runtime::route::Router;
use mtr_runtime::{BufPlanner, CameraPose, MtrMap, Planner, PlannerConfig, TargetObs, View, sees};

static MAP: &[u8] = include_bytes!("../data/map.mtr");

unsafe extern "C" {
    /// Defined nowhere: referenced only if a panic can happen.
    fn mtr_runtime_can_panic() -> !;
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    // SAFETY: never called — the link fails if this is reachable at all.
    unsafe { mtr_runtime_can_panic() }
}

static mut MEM: [u32; 4096] = [0; 4096];
static mut ROUTER: Router = Router::new();
static mut LP: Lp<20, 20> = Lp::new();
static mut PLANNER: Option<Planner<'static, 16, 20>> = None;

#[entry]
fn main() -> ! {
    let bytes: &'static [u8] = black_box(MAP);
    let mut acc = 0u32;
    let n: usize = black_box(7);
    let u: u32 = black_box(3);
    let f: f32 = black_box(0.25);
    let p: [f32; 2] = black_box([1.5, 2.5]);
    let q: [f32; 2] = black_box([4.5, 0.5]);
    if let Ok(m) = MtrMap::from_bytes(bytes) {
        if let Some(c) = m.cell_at(p) {
            acc ^= u32::from(m.is_free(c));
            for e in m.entries(c) {
                acc ^= e.mtr ^ e.s.to_bits() ^ e.t.to_bits();
            }
            acc ^= m.cell_center(c)[0].to_bits();
        }
        acc ^= m.cell_center(u)[1].to_bits() ^ u32::from(m.is_free(u));
        if let Some((c, r)) = m.cell_xy(q) {
            acc ^= m.cell_index(c, r) ^ m.cell_center_xy(c, r)[0].to_bits();
        }
        acc ^= m.cell_center_xy(u, n as u32)[1].to_bits();
        acc ^= m.entries(u).count() as u32;
        acc ^= m.path_point(u, f)[1].to_bits() ^ m.path_param(u, q).to_bits();
        acc ^= m.path_length(u).to_bits();
        acc ^= m.path_vertices(u).count() as u32 ^ m.overlapping(u).count() as u32;
        acc ^= u32::from(m.line_of_sight(p, q)) ^ m.mtr_count();
        let view: View = black_box(View::default());
        let pose = CameraPose {
            pos: p,
            heading: f,
        };
        acc ^= u32::from(sees(&m, &pose, &view, q));
        let (a, v) = advance(&m, p, q, f);
        acc ^= a[0].to_bits() ^ v[1].to_bits() ^ clip_speed(q, f)[0].to_bits();
        let mut ghosts = [[0.0f32; 2]; 8];
        let r = ghost_radius(&m, f);
        let k = place_ghosts(&m, &pose, &view, p, &[q], r, &mut ghosts[..n.min(8)]);
        acc ^= k as u32;
        // SAFETY: `main` runs once, single-threaded; nothing else touches
        // these statics.
        let (router, lp, planner, mem) = unsafe {
            (
                &mut *core::ptr::addr_of_mut!(ROUTER),
                &mut *core::ptr::addr_of_mut!(LP),
                &mut *core::ptr::addr_of_mut!(PLANNER),
                &mut *core::ptr::addr_of_mut!(MEM),
            )
        };
        acc ^= router.next_waypoint(&m, p, q).map_or(0, |w| w[0].to_bits());
        lp.reset(n, n);
        lp.set_var(n, f64::from(f), 0.0, 1.0);
        lp.set_row(u as usize, 0.0, f64::from(f));
        lp.set_coef(u as usize, n, 1.0);
        acc ^= lp.solve() as u32 ^ lp.iterations() ^ lp.x().len() as u32;
        acc ^= lp.objective().to_bits() as u32;
        let iv = [(0.0f64, 0.5f64); 20];
        let mut out = [0.0f64; 20];
        let dir = if u & 1 == 0 { Direction::Forward } else { Direction::Backward };
        acc ^= solve_chain(f64::from(f), &iv[..n.min(20)], 0.1, dir, &mut out[..u as usize % 21]) as u32;
        let cfg: PlannerConfig = black_box(PlannerConfig::default());
        let obs = [TargetObs { pos: p, vel: q }; 16];
        let seen = &obs[..n.min(16)];
        let pl = planner.insert(Planner::new(m, cfg, pose));
        let out = pl.step(seen, u);
        acc ^= out.pose.pos[0].to_bits() ^ out.status.0 ^ out.score;
        acc ^= pl.plan().len() as u32 ^ pl.ghosts().len() as u32 ^ pl.targets().len() as u32;
        acc ^= pl.current_mtr().unwrap_or(0) ^ u32::from(pl.maybe_in(u));
        acc ^= pl.search_info().and_then(|s| s.goal).unwrap_or(0);
        let mem: &mut [u8] = {
            // SAFETY: a `u32` array viewed as its bytes (any bit pattern is
            // a valid `u8`); the view lives no longer than the borrow.
            unsafe { core::slice::from_raw_parts_mut(mem.as_mut_ptr().cast::<u8>(), mem.len() * 4) }
        };
        let cap = black_box(12usize);
        if let Ok(mut bp) = BufPlanner::new(m, cfg, pose, cap, mem) {
            let out = bp.step(seen, u);
            acc ^= out.pose.pos[1].to_bits() ^ bp.capacity() as u32 ^ bp.plan().len() as u32;
        }
    }
    black_box(acc);
    loop {
        cortex_m::asm::wfi();
    }
}
