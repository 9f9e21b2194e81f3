//! The six FMU-state functions of FMI 2.0.2 section 2.1.8 over [`crate::state`]:
//! `fmi2GetFMUstate`, `fmi2SetFMUstate`, `fmi2FreeFMUstate`, `fmi2SerializedFMUstateSize`,
//! `fmi2SerializeFMUstate` and `fmi2DeSerializeFMUstate`, which are also the FMI 3.0 ones
//! (`fmi3GetFMUState` ... `fmi3DeserializeFMUState`, FMI 3.0 section 2.3.6: the same
//! arguments). Each takes the name of the C function it serves as `func`, for the messages.
//!
//! A unit without [`UnitInfo::can_save_state`](crate::UnitInfo::can_save_state) refuses all
//! six with `fmi2Error` and a logged reason. State pointers are checked against the registry
//! of live states of this library before any use, like instance handles.

use crate::abi::{Fmi2Byte, Fmi2Component, Fmi2FmuState, Fmi2Status};
use crate::entry::with_instance;
use crate::instance::{CallError, CallResult, Instance, State};
use crate::state::{self, Snapshot};
use crate::Unit;
use std::ffi::c_int;

/// States in which a state may be saved or restored (FMI 2.0.2 section 4.2.4, the table of
/// allowed calls; never after an error).
const ALLOWED: [State; 5] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete,
    State::StepFailed,
    State::Terminated,
];

fn capable<U: Unit>(inst: &Instance<U>, func: &str) -> Result<(), CallError> {
    if !inst.desc.info.can_save_state {
        return Err(CallError::error(format!(
            "not supported: canGetAndSetFMUstate=\"false\" ({func})"
        )));
    }
    inst.require(func, &ALLOWED)
}

/// The snapshot behind a live state pointer.
fn live_snapshot<'a>(s: Fmi2FmuState, func: &str) -> Result<&'a mut Snapshot, CallError> {
    let p = s as *mut Snapshot;
    if p.is_null() || !state::is_live(p) {
        return Err(CallError::error(format!(
            "{func}: the FMU state pointer is null or not a live state of this FMU"
        )));
    }
    // SAFETY: `p` is in the registry of live states, so it points to a `Snapshot` boxed by
    // `state::register` and not yet released; FMI forbids concurrent calls on the instance
    // that passes it, and a state is only reached through such calls.
    Ok(unsafe { &mut *p })
}

impl<U: Unit> Instance<U> {
    /// A snapshot of this instance (the unit's part from [`Unit::save_state`]).
    fn snapshot(&self) -> Result<Snapshot, CallError> {
        Ok(Snapshot {
            machine: self.state,
            time: self.time,
            terminated: self.terminated,
            dirty: self.dirty,
            values: self.values.clone(),
            built_from: self.built_from.clone(),
            unit: state::unit_bytes(self.unit.as_ref())?,
            start_time: self.ctx.start_time,
            stop_time: self.ctx.stop_time,
            tolerance: self.ctx.tolerance,
        })
    }

    /// Makes `s` this instance's state: rebuilds the model from the snapshot's build values
    /// unless it was built from exactly those, then restores the unit's part.
    fn restore(&mut self, s: &Snapshot) -> Result<(), CallError> {
        if !s.fits(&self.desc.table.start_values()) {
            return Err(CallError::error(
                "the FMU state's value store does not match this FMU's variables",
            ));
        }
        self.ctx.start_time = s.start_time;
        self.ctx.stop_time = s.stop_time;
        self.ctx.tolerance = s.tolerance;
        let unit = match (&s.unit, &s.built_from) {
            (Some(bytes), Some(built)) => {
                let mut unit = match self.unit.take() {
                    Some(u) if self.built_from.as_ref() == Some(built) => u,
                    _ => {
                        let mut values = built.clone();
                        U::initialize(&self.desc.vars, &mut values, &self.ctx)?
                    }
                };
                unit.restore_state(&self.desc.vars, bytes)?;
                Some(unit)
            }
            _ => None,
        };
        self.unit = unit;
        self.values = s.values.clone();
        self.built_from = s.built_from.clone();
        self.state = s.machine;
        self.time = s.time;
        self.terminated = s.terminated;
        self.dirty = s.dirty;
        Ok(())
    }
}

/// `fmi2GetFMUstate`: saves the instance's state into a new state (`*state` null on entry)
/// or into the live state `*state` points to.
///
/// # Safety
/// `c` must meet the [handle contract](crate::entry#handles); `state` must be null or point
/// to an `fmi2FMUstate` variable the caller owns for the call (its value null or a state
/// pointer from this FMU).
pub unsafe fn get_fmu_state<U: Unit>(
    c: Fmi2Component,
    state: *mut Fmi2FmuState,
    func: &str,
) -> c_int {
    with_instance::<U>(c, func, |inst| {
        capable(inst, func)?;
        if state.is_null() {
            return Err(CallError::error("`FMUstate` is a null pointer"));
        }
        let snapshot = inst.snapshot()?;
        // SAFETY: `state` is non-null (checked above) and points to the caller's variable,
        // valid for reads and writes during the call (this function's contract).
        let slot = unsafe { &mut *state };
        if slot.is_null() {
            *slot = state::register(snapshot) as Fmi2FmuState;
        } else {
            *live_snapshot(*slot, func)? = snapshot;
        }
        Ok(Fmi2Status::Ok)
    })
}

/// `fmi2SetFMUstate`: makes the saved `state` the instance's state.
///
/// # Safety
/// `c` must meet the [handle contract](crate::entry#handles); `state` is checked against the
/// live states of this FMU before use (any value is safe).
pub unsafe fn set_fmu_state<U: Unit>(c: Fmi2Component, state: Fmi2FmuState, func: &str) -> c_int {
    with_instance::<U>(c, func, |inst| {
        capable(inst, func)?;
        let snapshot = live_snapshot(state, func)?.clone();
        restore(inst, &snapshot)
    })
}

/// Restores `s`, leaving the instance in the error state if the unit refuses it half-way.
fn restore<U: Unit>(inst: &mut Instance<U>, s: &Snapshot) -> CallResult {
    // A panic inside the unit is caught by the caller and marks the instance failed too.
    if let Err(e) = inst.restore(s) {
        inst.state = State::Error;
        return Err(e);
    }
    Ok(Fmi2Status::Ok)
}

/// `fmi2FreeFMUstate`: releases `*state` and sets it to null (nothing to do when it is null).
///
/// # Safety
/// `c` must meet the [handle contract](crate::entry#handles); `state` must be null or point
/// to an `fmi2FMUstate` variable the caller owns for the call.
pub unsafe fn free_fmu_state<U: Unit>(
    c: Fmi2Component,
    state: *mut Fmi2FmuState,
    func: &str,
) -> c_int {
    with_instance::<U>(c, func, |inst| {
        capable(inst, func)?;
        if state.is_null() {
            return Ok(Fmi2Status::Ok);
        }
        // SAFETY: `state` is non-null and points to the caller's variable for the call.
        let slot = unsafe { &mut *state };
        if slot.is_null() {
            return Ok(Fmi2Status::Ok);
        }
        if !state::release(*slot as *mut Snapshot) {
            return Err(CallError::error(format!(
                "{func}: the pointer is not a live state of this FMU"
            )));
        }
        *slot = std::ptr::null_mut();
        Ok(Fmi2Status::Ok)
    })
}

/// `fmi2SerializedFMUstateSize`: the number of bytes [`serialize_fmu_state`] writes.
///
/// # Safety
/// `c` must meet the [handle contract](crate::entry#handles); `state` is checked before use;
/// `size` must be null or point to a `size_t` the caller owns for the call.
pub unsafe fn serialized_fmu_state_size<U: Unit>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
    func: &str,
) -> c_int {
    with_instance::<U>(c, func, |inst| {
        capable(inst, func)?;
        let bytes = live_snapshot(state, func)?.serialize(inst.desc.guid())?;
        if size.is_null() {
            return Err(CallError::error("`size` is a null pointer"));
        }
        // SAFETY: `size` is non-null and points to the caller's `size_t` for the call.
        unsafe { *size = bytes.len() };
        Ok(Fmi2Status::Ok)
    })
}

/// `fmi2SerializeFMUstate`: writes the serialized `state` (module docs of
/// [`crate::state`]) into `buffer`, which must hold at least its size.
///
/// # Safety
/// `c` must meet the [handle contract](crate::entry#handles); `state` is checked before use;
/// `buffer` must be null or point to `size` writable bytes the caller owns for the call.
pub unsafe fn serialize_fmu_state<U: Unit>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    buffer: *mut Fmi2Byte,
    size: usize,
    func: &str,
) -> c_int {
    with_instance::<U>(c, func, |inst| {
        capable(inst, func)?;
        let bytes = live_snapshot(state, func)?.serialize(inst.desc.guid())?;
        if bytes.len() > size {
            return Err(CallError::error(format!(
                "the buffer holds {size} bytes but the state needs {} \
                 (ask for the serialized size first)",
                bytes.len()
            )));
        }
        if buffer.is_null() {
            return Err(CallError::error("`serializedState` is a null pointer"));
        }
        // SAFETY: `buffer` is non-null and holds `size` >= bytes.len() writable bytes
        // (checked above and this function's contract); the regions cannot overlap, `bytes`
        // being a fresh allocation.
        unsafe { std::ptr::copy_nonoverlapping(bytes.as_ptr(), buffer.cast::<u8>(), bytes.len()) };
        Ok(Fmi2Status::Ok)
    })
}

/// `fmi2DeSerializeFMUstate`: reads a serialized state into a new state (`*state` null on
/// entry) or into the live state `*state` points to; a state of another FMU (GUID) or format
/// version is refused with the reason.
///
/// # Safety
/// `c` must meet the [handle contract](crate::entry#handles); `buffer` must be null or point
/// to `size` readable bytes; `state` must be null or point to an `fmi2FMUstate` variable the
/// caller owns for the call (its value null or a state pointer from this FMU).
pub unsafe fn deserialize_fmu_state<U: Unit>(
    c: Fmi2Component,
    buffer: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
    func: &str,
) -> c_int {
    with_instance::<U>(c, func, |inst| {
        capable(inst, func)?;
        if state.is_null() || (buffer.is_null() && size > 0) {
            return Err(CallError::error(
                "`serializedState` or `FMUstate` is a null pointer",
            ));
        }
        let bytes: &[u8] = if size == 0 {
            &[]
        } else {
            // SAFETY: `buffer` is non-null and holds `size` readable bytes for the call.
            unsafe { std::slice::from_raw_parts(buffer.cast::<u8>(), size) }
        };
        let snapshot = Snapshot::deserialize(bytes, inst.desc.guid())
            .map_err(|e| CallError::error(e.to_string()))?;
        // SAFETY: `state` is non-null and points to the caller's variable for the call.
        let slot = unsafe { &mut *state };
        if slot.is_null() {
            *slot = state::register(snapshot) as Fmi2FmuState;
        } else {
            *live_snapshot(*slot, func)? = snapshot;
        }
        Ok(Fmi2Status::Ok)
    })
}
