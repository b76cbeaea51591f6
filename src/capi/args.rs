//! Pointers across the boundary: string, handle and array arguments, output handle slots,
//! copies into caller buffers (the length-query protocol of the module docs), boxed handles and
//! their release.

use std::ffi::{CStr, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::ptr;

use super::KpStatus;
use super::labels::{kind, label};
use super::status::Failure;

/// Reads a NUL-terminated UTF-8 string argument.
///
/// # Safety
/// `p` is NULL or points to a NUL-terminated string that lives for `'a`.
pub(super) unsafe fn str_arg<'a>(p: *const c_char, arg: &str) -> Result<&'a str, Failure> {
    if p.is_null() {
        return Err(Failure::null(arg));
    }
    // SAFETY: non-null and NUL-terminated by the caller's contract.
    let c = unsafe { CStr::from_ptr(p) };
    c.to_str().map_err(|e| {
        Failure::invalid(
            kind::INVALID_UTF8,
            format!("argument `{arg}` is not UTF-8: {e}"),
        )
    })
}

/// Borrows a handle argument.
///
/// # Safety
/// `p` is NULL or a live handle of type `T` created by this library.
pub(super) unsafe fn handle<'a, T>(p: *const T, arg: &str) -> Result<&'a T, Failure> {
    // SAFETY: by the caller's contract a non-null `p` is a live `T`.
    unsafe { p.as_ref() }.ok_or_else(|| Failure::null(arg))
}

/// Clears an output handle slot and returns it.
///
/// # Safety
/// `out` is NULL or valid for one pointer write.
pub(super) unsafe fn out_slot<'a, T>(
    out: *mut *mut T,
    arg: &str,
) -> Result<&'a mut *mut T, Failure> {
    // SAFETY: by the caller's contract a non-null `out` is writable.
    let slot = unsafe { out.as_mut() }.ok_or_else(|| Failure::null(arg))?;
    *slot = ptr::null_mut();
    Ok(slot)
}

/// Borrows `n` elements from a caller array.
///
/// # Safety
/// `p` is NULL or valid for reading `n` elements of `T`.
pub(super) unsafe fn slice_arg<'a, T>(
    p: *const T,
    n: usize,
    arg: &str,
) -> Result<&'a [T], Failure> {
    if p.is_null() {
        return Err(Failure::null(arg));
    }
    if n.checked_mul(size_of::<T>())
        .is_none_or(|bytes| bytes > isize::MAX as usize)
    {
        return Err(Failure::invalid(
            kind::BAD_SIZE,
            format!("argument `{arg}`: {n} elements is not a valid array size"),
        ));
    }
    if !(p as usize).is_multiple_of(align_of::<T>()) {
        return Err(Failure::invalid(
            kind::BAD_ALIGNMENT,
            format!("argument `{arg}` is not aligned for its element type"),
        ));
    }
    // SAFETY: non-null, aligned, size checked; readable by the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// Copies `items` into a caller buffer following the length-query protocol of the module docs.
///
/// # Safety
/// `out` is NULL or valid for writing `capacity` elements; `len` is NULL or writable.
pub(super) unsafe fn copy_out<T: Copy>(
    items: &[T],
    out: *mut T,
    capacity: usize,
    len: *mut usize,
) -> Result<(), Failure> {
    // SAFETY: by the caller's contract a non-null `len` is writable.
    let len = unsafe { len.as_mut() }.ok_or_else(|| Failure::null("len"))?;
    *len = items.len();
    if out.is_null() {
        if capacity == 0 {
            return Ok(());
        }
        return Err(Failure::null("out"));
    }
    if capacity < items.len() {
        return Err(Failure::new(
            KpStatus::KP_ERR_BUFFER_TOO_SMALL,
            label::INVALID_INPUT,
            kind::BUFFER_TOO_SMALL,
            format!(
                "the buffer holds {capacity} elements but {} are needed",
                items.len()
            ),
        ));
    }
    if !(out as usize).is_multiple_of(align_of::<T>()) {
        return Err(Failure::invalid(
            kind::BAD_ALIGNMENT,
            "argument `out` is not aligned for its element type".to_string(),
        ));
    }
    // SAFETY: `out` is valid for `capacity >= items.len()` writes; the regions cannot overlap
    // (`items` is library-owned).
    unsafe { ptr::copy_nonoverlapping(items.as_ptr(), out, items.len()) };
    Ok(())
}

pub(super) fn boxed<T>(slot: &mut *mut T, value: T) {
    *slot = Box::into_raw(Box::new(value));
}

pub(super) fn free_handle<T>(p: *mut T) {
    if p.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `p` came from `Box::into_raw` in this module and is freed once (caller's
        // contract).
        drop(unsafe { Box::from_raw(p) });
    }));
}
