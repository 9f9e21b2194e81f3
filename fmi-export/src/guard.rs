//! The guards every entry point of both layers (FMI 2.0 and FMI 3.0) runs under: the live
//! instance check, panic catching, logging of refused calls, and the null and length checks
//! of the C array and string arguments.

use crate::abi::{Fmi2Component, Fmi2Status};
use crate::instance::{self, CallError, CallResult, Instance, State};
use crate::logging::Logger;
use crate::Unit;
use std::ffi::{c_char, c_int, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Text of a caught panic payload.
pub(crate) fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_string()
    }
}

/// Runs `f` on the live instance behind `c`, turning errors and panics into a logged status.
pub(crate) fn with_instance<U: Unit>(
    c: Fmi2Component,
    func: &str,
    f: impl FnOnce(&mut Instance<U>) -> CallResult,
) -> c_int {
    if c.is_null() || !instance::is_live(c as usize) {
        // No instance, so no logger to report through.
        return Fmi2Status::Error as c_int;
    }
    // SAFETY: `c` is in the registry of live instances created by `instantiate::<U>` (each
    // library exports exactly one unit type), and FMI forbids concurrent calls on one instance.
    let inst = unsafe { &mut *(c as *mut Instance<U>) };
    if inst.state == State::Fatal && func != "fmi2FreeInstance" {
        return Fmi2Status::Error as c_int;
    }
    let outcome = catch_unwind(AssertUnwindSafe(|| f(inst)));
    let status = match outcome {
        Ok(Ok(s)) => s,
        Ok(Err(e)) => {
            log_guarded(
                &inst.ctx.logger,
                e.status,
                &format!("{func}: {}", e.message),
            );
            e.status
        }
        Err(p) => {
            let msg = panic_text(p.as_ref());
            log_guarded(
                &inst.ctx.logger,
                Fmi2Status::Error,
                &format!("{func}: internal error (panic caught): {msg}"),
            );
            inst.state = State::Error;
            Fmi2Status::Error
        }
    };
    status as c_int
}

pub(crate) fn log_guarded(logger: &Logger, status: Fmi2Status, msg: &str) {
    let _ = catch_unwind(AssertUnwindSafe(|| logger.log(status, msg)));
}

/// Borrows `n` elements behind `p`; `None` if `p` is null while `n > 0`.
///
/// # Safety
/// A non-null `p` must point to `n` initialised, properly aligned elements that stay valid
/// and unmodified for `'a` (the FMI array arguments during one call).
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: `p` is non-null here and, by this function's contract, points to `n`
        // valid elements for `'a`.
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// Borrows `n` elements behind `p` mutably; `None` if `p` is null while `n > 0`.
///
/// # Safety
/// A non-null `p` must point to `n` properly aligned elements, writable and not accessed
/// through any other pointer for `'a` (the FMI output arrays during one call).
pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: `p` is non-null here and, by this function's contract, points to `n`
        // writable elements that nothing else accesses for `'a`.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

pub(crate) fn null_arg(what: &str, n: usize) -> CallError {
    CallError::error(format!(
        "`{what}` is a null pointer, but {n} element(s) are expected"
    ))
}

/// Borrows the arguments of a get call: `nvr` value references behind `vr` and `n_values`
/// output elements behind `values` (FMI 2.0: `n_values` = `nvr`); a null pointer with a
/// non-zero length is refused.
///
/// # Safety
/// Non-null pointers must point to that many valid elements for `'a`, the output ones
/// writable and accessed through nothing else (the FMI arrays during one call).
pub(crate) unsafe fn get_args<'a, T>(
    vr: *const u32,
    nvr: usize,
    values: *mut T,
    n_values: usize,
) -> Result<(&'a [u32], &'a mut [T]), CallError> {
    // SAFETY: by this function's contract, `vr` holds `nvr` value references for `'a`.
    let vrs = unsafe { slice(vr, nvr) }.ok_or_else(|| null_arg("valueReferences", nvr))?;
    // SAFETY: by this function's contract, `values` holds `n_values` writable elements that
    // nothing else accesses for `'a`.
    let out = unsafe { slice_mut(values, n_values) }.ok_or_else(|| null_arg("values", n_values))?;
    Ok((vrs, out))
}

/// Borrows the arguments of a set call: `nvr` value references and `n_values` values.
///
/// # Safety
/// Non-null pointers must point to that many valid elements for `'a`.
pub(crate) unsafe fn set_args<'a, T>(
    vr: *const u32,
    nvr: usize,
    values: *const T,
    n_values: usize,
) -> Result<(&'a [u32], &'a [T]), CallError> {
    // SAFETY: by this function's contract, `vr` holds `nvr` value references for `'a`.
    let vrs = unsafe { slice(vr, nvr) }.ok_or_else(|| null_arg("valueReferences", nvr))?;
    // SAFETY: by this function's contract, `values` holds `n_values` values for `'a`.
    let vals = unsafe { slice(values, n_values) }.ok_or_else(|| null_arg("values", n_values))?;
    Ok((vrs, vals))
}

/// The UTF-8 text behind a C string; `None` if `p` is null or the text is not UTF-8.
///
/// # Safety
/// A non-null `p` must point to a NUL-terminated string that stays valid and unmodified
/// for `'a` (an `fmi2String` argument during one call).
pub(crate) unsafe fn opt_str<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        // SAFETY: `p` is non-null here and, by this function's contract, NUL-terminated and
        // valid for `'a`.
        unsafe { CStr::from_ptr(p) }.to_str().ok()
    }
}
