//! The checks every entry point runs before touching caller memory: NULL,
//! alignment, and element counts whose byte size must fit an `isize` (what
//! `core::slice::from_raw_parts` requires). They turn raw pointers into
//! references and slices, or into the matching [`MtrError`].

use crate::types::MtrError;

/// `p` is non-NULL and aligned for `T`.
pub(crate) fn ptr<T>(p: *const T) -> Result<(), MtrError> {
    if p.is_null() {
        Err(MtrError::NullPointer)
    } else if !p.is_aligned() {
        Err(MtrError::Misaligned)
    } else {
        Ok(())
    }
}

/// A shared reference to `*p` after [`ptr`].
///
/// # Safety
/// When non-NULL and aligned, `p` must point to a valid, initialised `T`
/// that nothing writes while the reference lives (the C caller's promise).
pub(crate) unsafe fn get<'a, T>(p: *const T) -> Result<&'a T, MtrError> {
    ptr(p)?;
    // SAFETY: non-NULL and aligned (checked); valid and unaliased by the
    // caller's contract above.
    Ok(unsafe { &*p })
}

/// A slice of `n` elements at `p`; `p` may be NULL when `n == 0`.
///
/// # Safety
/// When `n > 0`, `p` must point to `n` valid, initialised `T` that nothing
/// writes while the slice lives.
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize) -> Result<&'a [T], MtrError> {
    if n == 0 {
        return Ok(&[]);
    }
    fits::<T>(n)?;
    if p.is_null() {
        return Err(MtrError::BadLength);
    }
    if !p.is_aligned() {
        return Err(MtrError::Misaligned);
    }
    // SAFETY: non-NULL, aligned, n·size_of::<T>() ≤ isize::MAX (checked);
    // the caller promises `n` valid elements.
    Ok(unsafe { core::slice::from_raw_parts(p, n) })
}

/// `n` elements of `T` fit in `isize::MAX` bytes.
pub(crate) fn fits<T>(n: usize) -> Result<(), MtrError> {
    match n.checked_mul(core::mem::size_of::<T>()) {
        Some(b) if b <= isize::MAX as usize => Ok(()),
        _ => Err(MtrError::BadLength),
    }
}

/// Copies `items` into the caller's array `out` of capacity `cap` (at most
/// `cap` of them) and writes the full count to `*n`. `out` may be NULL when
/// `cap == 0` (a count query).
///
/// # Safety
/// `out` must be valid for `cap` writes of `T` when `cap > 0`; `n` must be
/// valid for one write of `usize` when non-NULL and aligned.
pub(crate) unsafe fn write_list<T: Copy, I: Iterator<Item = T>>(
    items: I,
    out: *mut T,
    cap: usize,
    n: *mut usize,
) -> MtrError {
    if let Err(e) = ptr(n.cast_const()) {
        return e;
    }
    if cap > 0 {
        if let Err(e) = fits::<T>(cap) {
            return e;
        }
        if out.is_null() {
            return MtrError::BadLength;
        }
        if !out.is_aligned() {
            return MtrError::Misaligned;
        }
    }
    let mut count: usize = 0;
    for it in items {
        if count < cap {
            // SAFETY: count < cap, `out` valid for `cap` writes (caller) and
            // checked non-NULL and aligned above.
            unsafe { out.add(count).write(it) };
        }
        count = count.saturating_add(1);
    }
    // SAFETY: `n` checked non-NULL and aligned; valid per the contract.
    unsafe { n.write(count) };
    MtrError::Ok
}

/// Writes `v` to `*out` after [`ptr`].
///
/// # Safety
/// When non-NULL and aligned, `out` must be valid for one write of `T`.
pub(crate) unsafe fn put<T>(out: *mut T, v: T) -> MtrError {
    match ptr(out.cast_const()) {
        // SAFETY: checked non-NULL and aligned; valid per the contract.
        Ok(()) => unsafe {
            out.write(v);
            MtrError::Ok
        },
        Err(e) => e,
    }
}

/// Turns a `Result` of the checks into the code to return.
macro_rules! tri {
    ($e:expr) => {
        match $e {
            Ok(v) => v,
            Err(e) => return e,
        }
    };
}
pub(crate) use tri;
