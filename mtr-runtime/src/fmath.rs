//! Float operations the planner runs per bin, per interval and per target,
//! in forms that cost a few instructions on every target the runtime
//! supports, with the same result bit for bit everywhere.
//!
//! **Why:** on the Cortex-M4F (ARMv7E-M, single-precision FPU) `f32::max`
//! and `f32::min` are library calls (`fmaxf`, `fminf`: the IEEE `maxNum`
//! the FPU has no instruction for before ARMv8), and `libm::sqrtf` is
//! libm's software square root (on stable Rust libm uses the hardware
//! only on x86 and AArch64; WebAssembly's `f32.sqrt` needs its nightly
//! intrinsics, so wasm32 runs the software one too), some 80 instructions
//! where the FPU's `VSQRT.F32` is one. Counted under QEMU on the firmware check's 16-target
//! group, those calls were about a tenth of `Planner::step`'s instructions.
//!
//! * [`sqrt`]: the FPU's square root on hard-float ARM, `libm::sqrtf`
//!   elsewhere; every square root the runtime takes goes through it. Both
//!   are IEEE 754's correctly rounded square root (libm's generic one is
//!   written to be), so they give the same bits for every
//!   input that is not a NaN; a NaN stays a NaN (its payload may differ).
//!   That needs the FPU in its reset mode — round to nearest, subnormals
//!   kept (FPSCR.FZ = 0) — which the rest of the runtime's float arithmetic
//!   assumes as well (its results on the host are the reference). The
//!   firmware check compares the two on the Cortex-M4F, subnormals
//!   included, so a flush-to-zero FPU there would fail it.
//! * [`max_sel`], [`min_sel`]: `x.max(lo)` and `x.min(hi)` as one
//!   comparison and a select — a NaN `x` gives the bound, as `max`/`min`
//!   do; of two equal values the bound is returned, which for `+0.0` and
//!   `−0.0` fixes what `max`/`min` leave unspecified (so it is also the
//!   same on every target, which `f32::max` does not promise).
//! * [`sort_total`]: the values in `f32::total_cmp` order, as
//!   `sort_unstable_by(f32::total_cmp)` leaves them (values that order
//!   equal have the same bits, so every correct sort leaves the same
//!   array), by insertion sort up to 16 values and heapsort above: a few
//!   hundred bytes of code where the library's
//!   sort is about 6.7 KB in the WebAssembly build, no panic path, and
//!   O(n log n) with no allocation. The planner sorts its targets' bearings
//!   with it once a frame.
//! * [`tan_acute`]: `tan x` for `0 ≤ x < π/2`, bit for bit what
//!   `libm::tanf` returns there — the same polynomial in `f64` on the same
//!   two branches of its range — without libm's general argument reduction
//!   (its Payne–Hanek path and table, about 3.6 KB of the WebAssembly
//!   build), which that range never reaches. The planner takes the tangent
//!   of half its view angle once, when it is created.

/// The correctly rounded square root of `x` (see the module overview):
/// `VSQRT.F32` on hard-float ARM, [`libm::sqrtf`] elsewhere.
#[inline]
pub fn sqrt(x: f32) -> f32 {
    #[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
    {
        // The hard-float ABI implies a VFP unit, and every VFP has
        // VSQRT.F32. Rust hands out FP registers as `asm!` operands only
        // with the `vfp2` target feature declared, so the operand passes
        // through a core register and `s15` is named as clobbered.
        let out: u32;
        // SAFETY: register moves and one FPU instruction on `s15`, which
        // the compiler is told is clobbered; no memory or stack is
        // touched. Not `preserves_flags`: VSQRT may set FPSCR's cumulative
        // exception bits (inexact, invalid), which that option would have
        // to restore; nothing in the runtime reads them.
        unsafe {
            core::arch::asm!(
                "vmov s15, {x}",
                "vsqrt.f32 s15, s15",
                "vmov {out}, s15",
                x = in(reg) x.to_bits(),
                out = lateout(reg) out,
                out("s15") _,
                options(pure, nomem, nostack),
            );
        }
        f32::from_bits(out)
    }
    #[cfg(not(all(target_arch = "arm", target_abi = "eabihf")))]
    {
        libm::sqrtf(x)
    }
}

/// `x.max(lo)` for a `lo` that is not a NaN, as a comparison and a select:
/// `x` when it is above `lo`, else `lo` (a NaN `x` included).
#[inline(always)]
pub fn max_sel(x: f32, lo: f32) -> f32 {
    if x > lo { x } else { lo }
}

/// `x.min(hi)` for a `hi` that is not a NaN, as a comparison and a select:
/// `x` when it is below `hi`, else `hi` (a NaN `x` included).
#[inline(always)]
pub fn min_sel(x: f32, hi: f32) -> f32 {
    if x < hi { x } else { hi }
}

/// `tan x` for `0 ≤ x < π/2` (see the module overview; `−0.0` gives
/// `−0.0`, as libm's does); NaN outside that range (NaN included). A half
/// view angle can be 0: half the smallest subnormal rounds to it.
pub fn tan_acute(x: f32) -> f32 {
    // libm's `tanf` kernel on `[−π/4, π/4]` (the FreeBSD `__kernel_tandf`
    // polynomial), returning `−1/r` for the odd quadrant.
    const T: [f64; 6] = [
        0.333_331_395_030_791_4,
        0.133_392_002_712_976_74,
        0.053_381_237_844_567_04,
        0.024_528_318_116_654_728,
        0.002_974_357_433_599_673,
        0.009_465_647_849_436_732,
    ];
    fn kernel(x: f64, odd: bool) -> f32 {
        let z = x * x;
        let mut r = T[4] + z * T[5];
        let t = T[2] + z * T[3];
        let w = z * z;
        let s = z * x;
        let u = T[0] + z * T[1];
        r = (x + s * u) + (s * w) * (t + w * r);
        (if odd { -1.0 / r } else { r }) as f32
    }
    if !(0.0..core::f32::consts::FRAC_PI_2).contains(&x) {
        return f32::NAN;
    }
    let ix = x.to_bits() & 0x7fff_ffff;
    if ix < 0x3980_0000 {
        // Below 2⁻¹² (zeros included): tan x rounds to x.
        x
    } else if ix <= 0x3f49_0fda {
        // Up to about π/4.
        kernel(f64::from(x), false)
    } else {
        // Up to π/2 (libm's branch for up to 3π/4): tan x = −1/tan(x − π/2).
        kernel(f64::from(x) - core::f64::consts::FRAC_PI_2, true)
    }
}

/// `x`'s place in `f32::total_cmp` order as a signed integer (the map
/// `total_cmp` itself compares by): negative floats' magnitude bits are
/// flipped, so the integers order as the floats do.
#[inline]
fn total_key(x: f32) -> i32 {
    let k = x.to_bits() as i32;
    k ^ (((k >> 31) as u32) >> 1) as i32
}

/// Sorts `a` into `f32::total_cmp` order (see the module overview).
pub fn sort_total(a: &mut [f32]) {
    let n = a.len();
    if n <= 16 {
        // Few values (a small group's bearings): insertion sort.
        for i in 1..n {
            let Some(&x) = a.get(i) else { return };
            let k = total_key(x);
            let mut j = i;
            while let Some(&y) = a.get(j.wrapping_sub(1))
                && total_key(y) > k
            {
                put(a, j, y);
                j -= 1;
            }
            put(a, j, x);
        }
        return;
    }
    // Build a max-heap, then move its top behind the shrinking heap.
    for root in (0..n / 2).rev() {
        sift_down(a, root, n);
    }
    for end in (1..n).rev() {
        if let (Some(&top), Some(&last)) = (a.first(), a.get(end)) {
            put(a, 0, last);
            put(a, end, top);
        }
        sift_down(a, 0, end);
    }
}

/// Restores the max-heap order of `a[..end]` below `root`, whose two
/// subtrees are heaps (`end` ≤ `a.len()`).
fn sift_down(a: &mut [f32], mut root: usize, end: usize) {
    let key = |a: &[f32], i: usize| a.get(i).filter(|_| i < end).map(|&x| (total_key(x), x));
    while let Some((kt, top)) = key(a, root) {
        let Some(mut child) = root.checked_mul(2).and_then(|c| c.checked_add(1)) else {
            return;
        };
        let Some((mut kb, mut big)) = key(a, child) else {
            return;
        };
        if let Some((kr, r)) = key(a, child + 1)
            && kr > kb
        {
            (child, kb, big) = (child + 1, kr, r);
        }
        if kt >= kb {
            return;
        }
        put(a, root, big);
        put(a, child, top);
        root = child;
    }
}

/// `a[i] = x` where `i` is in range (nothing otherwise).
#[inline]
fn put(a: &mut [f32], i: usize, x: f32) {
    if let Some(p) = a.get_mut(i) {
        *p = x;
    }
}

#[cfg(test)]
mod tests {
    //! The selects against `f32::max` / `f32::min` on every class of
    //! float (bounds never NaN), and the square root against libm — the
    //! same function on the host, so that test is of the wrapper; the
    //! firmware check runs the ARM one against libm.
    extern crate std;
    use super::*;
    use crate::planner::test_rng::Rng;
    use std::vec::Vec;

    fn floats() -> Vec<f32> {
        let mut v: Vec<f32> = std::vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            f32::MIN_POSITIVE,
            -f32::MIN_POSITIVE,
            f32::from_bits(1),
            f32::from_bits(0x8000_0001),
            f32::MAX,
            f32::MIN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::EPSILON,
            129.0,
        ];
        let mut rng = Rng(0x9e37_79b9);
        for _ in 0..20_000 {
            let x = f32::from_bits(rng.next() as u32);
            if !x.is_nan() {
                v.push(x);
            }
        }
        v
    }

    #[test]
    fn selects_are_max_and_min_but_for_the_sign_of_equal_zeros() {
        let xs = floats();
        let bounds: Vec<f32> = xs.iter().copied().step_by(97).collect();
        let mut tried = 0;
        for &b in &bounds {
            for x in xs.iter().copied().chain([f32::NAN, -f32::NAN]) {
                let (mx, mn) = (max_sel(x, b), min_sel(x, b));
                if x == b {
                    // Equal (two zeros of either sign, or the same value):
                    // the bound, bit for bit.
                    assert_eq!(mx.to_bits(), b.to_bits(), "max_sel({x:e}, {b:e})");
                    assert_eq!(mn.to_bits(), b.to_bits(), "min_sel({x:e}, {b:e})");
                } else {
                    assert_eq!(mx.to_bits(), x.max(b).to_bits(), "max_sel({x:e}, {b:e})");
                    assert_eq!(mn.to_bits(), x.min(b).to_bits(), "min_sel({x:e}, {b:e})");
                }
                tried += 1;
            }
        }
        assert!(tried > 4_000_000);
    }

    #[test]
    fn sort_total_sorts_as_the_library_does() {
        let xs = floats();
        let mut rng = Rng(0x5eed_0001);
        let mut lens: Vec<usize> = (0..40).collect();
        lens.extend([100, 257, 1000, 4096]);
        for &len in &lens {
            for round in 0..20 {
                // Draws from a few values (ties, both zeros, NaNs of both
                // signs) or from every class of float.
                let few = [0.0, -0.0, 1.0, -1.0, f32::NAN, -f32::NAN, f32::INFINITY];
                let a: Vec<f32> = (0..len)
                    .map(|_| {
                        let r = rng.next() as usize;
                        if round % 2 == 0 {
                            few[r % few.len()]
                        } else {
                            xs[r % xs.len()]
                        }
                    })
                    .collect();
                let mut want = a.clone();
                want.sort_unstable_by(f32::total_cmp);
                let mut got = a.clone();
                sort_total(&mut got);
                let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&got), bits(&want), "len {len}, round {round}");
            }
        }
    }

    /// Every float near the branch points, every 997th in between, and the
    /// range's ends and a stretch outside it, against libm.
    #[test]
    fn tan_acute_is_libm_s_below_half_pi() {
        let top = core::f32::consts::FRAC_PI_2.to_bits();
        let near = |b: u32| b.saturating_sub(20_000)..b.saturating_add(20_000);
        let mut bits: Vec<u32> = (1..top).step_by(997).collect();
        for b in [1, 0x3980_0000, 0x3f49_0fda, top] {
            bits.extend(near(b));
        }
        let mut inside = 0;
        for b in bits {
            let x = f32::from_bits(b);
            let got = tan_acute(x);
            if b < top {
                inside += 1;
                assert_eq!(got.to_bits(), libm::tanf(x).to_bits(), "tan({x:e})");
            } else {
                assert!(got.is_nan(), "tan({x:e}) outside the range");
            }
        }
        assert!(inside > 1_000_000);
        for x in [-f32::from_bits(1), -1.0, f32::NAN, f32::INFINITY, 2.0, 1e30] {
            assert!(tan_acute(x).is_nan(), "{x}");
        }
    }

    /// Regression: a view angle of the smallest subnormal halves to `+0.0`,
    /// where libm's tangent is 0 (the stand-off off) and this one was NaN
    /// (every stand-off weight NaN, and other poses).
    #[test]
    fn tan_acute_of_a_zero_half_angle_is_libm_s_zero() {
        for x in [0.0f32, -0.0, 0.5 * f32::from_bits(1)] {
            assert_eq!(
                tan_acute(x).to_bits(),
                libm::tanf(x).to_bits(),
                "tan({x:e})"
            );
        }
    }

    #[test]
    fn sqrt_is_libm_s() {
        for x in floats() {
            let (a, b) = (sqrt(x), libm::sqrtf(x));
            assert!(
                a.to_bits() == b.to_bits() || a.is_nan() && b.is_nan(),
                "{x:e}"
            );
        }
        assert!(sqrt(-1.0).is_nan() && sqrt(f32::NAN).is_nan());
    }
}
