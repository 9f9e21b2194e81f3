//! FMU state of one instance (FMI 2.0.2 section 2.1.8): save and restore in memory
//! (`fmi2GetFMUstate`, `fmi2SetFMUstate`, `fmi2FreeFMUstate`) and as bytes
//! (`fmi2SerializedFMUstateSize`, `fmi2SerializeFMUstate`, `fmi2DeSerializeFMUstate`), for
//! rollback, warm starts and checkpoints. Each call is refused before it is made when the
//! FMU's model description does not declare the capability.

use super::Instance;
use crate::error::FmiError;
use fmi_export::abi::{Fmi2Byte, Fmi2FmuState};

/// A state saved by [`Instance::save_state`]: valid for the instance that saved it until
/// [`Instance::free_state`] (the instance frees the states left when it is dropped).
#[derive(Debug)]
pub struct SavedState {
    ptr: Fmi2FmuState,
    owner: usize,
    time: f64,
}

impl SavedState {
    /// The communication point at which the state was saved \[s\].
    pub fn time(&self) -> f64 {
        self.time
    }
}

impl Instance {
    /// Whether the FMU declares `canGetAndSetFMUstate="true"`.
    pub fn can_save_state(&self) -> bool {
        self.fmu
            .description
            .co_simulation
            .as_ref()
            .is_some_and(|cs| cs.can_get_and_set_fmu_state)
    }

    /// Whether the FMU declares `canSerializeFMUstate="true"` (and can get and set states).
    pub fn can_serialize_state(&self) -> bool {
        self.can_save_state()
            && self
                .fmu
                .description
                .co_simulation
                .as_ref()
                .is_some_and(|cs| cs.can_serialize_fmu_state)
    }

    fn require_capability(&self, function: &'static str, serialize: bool) -> Result<(), FmiError> {
        self.guard(function)?;
        let (ok, flag) = if serialize {
            (self.can_serialize_state(), "canSerializeFMUstate")
        } else {
            (self.can_save_state(), "canGetAndSetFMUstate")
        };
        if ok {
            Ok(())
        } else {
            Err(self.refused(
                function,
                format!("the FMU declares {flag}=\"false\" (or does not declare it)"),
            ))
        }
    }

    /// `fmi2GetFMUstate`: saves the instance's current state.
    pub fn save_state(&mut self) -> Result<SavedState, FmiError> {
        self.require_capability("fmi2GetFMUstate", false)?;
        let mut ptr: Fmi2FmuState = std::ptr::null_mut();
        // SAFETY: `self.component` is the live handle from fmi2Instantiate (freed only on drop);
        // `ptr` is a local, null on entry, so the FMU allocates a new state.
        let raw = unsafe { (self.fmu.binding.get_fmu_state)(self.component, &mut ptr) };
        self.check("fmi2GetFMUstate", raw)?;
        if ptr.is_null() {
            return Err(self.refused(
                "fmi2GetFMUstate",
                "the FMU returned fmi2OK but no state".into(),
            ));
        }
        self.saved.push(ptr as usize);
        Ok(SavedState {
            ptr,
            owner: self.component as usize,
            time: self.time,
        })
    }

    fn own(&self, function: &'static str, s: &SavedState) -> Result<(), FmiError> {
        if s.owner == self.component as usize && self.saved.contains(&(s.ptr as usize)) {
            Ok(())
        } else {
            Err(self.refused(
                function,
                "the state was saved by another instance or already freed".into(),
            ))
        }
    }

    /// `fmi2SetFMUstate`: makes a state saved by this instance its current state again.
    pub fn restore_state(&mut self, s: &SavedState) -> Result<(), FmiError> {
        self.require_capability("fmi2SetFMUstate", false)?;
        self.own("fmi2SetFMUstate", s)?;
        // SAFETY: `self.component` is the live handle; `s.ptr` is a state this instance got
        // from fmi2GetFMUstate and has not freed (checked by `own`).
        let raw = unsafe { (self.fmu.binding.set_fmu_state)(self.component, s.ptr) };
        self.check("fmi2SetFMUstate", raw)?;
        self.time = s.time;
        Ok(())
    }

    /// `fmi2FreeFMUstate`.
    pub fn free_state(&mut self, s: SavedState) -> Result<(), FmiError> {
        self.require_capability("fmi2FreeFMUstate", false)?;
        self.own("fmi2FreeFMUstate", &s)?;
        self.saved.retain(|&p| p != s.ptr as usize);
        let mut ptr = s.ptr;
        // SAFETY: `self.component` is the live handle; `ptr` is a live state of this instance
        // (checked by `own`), removed from the list above so it is freed once.
        let raw = unsafe { (self.fmu.binding.free_fmu_state)(self.component, &mut ptr) };
        self.check("fmi2FreeFMUstate", raw)
    }

    /// Frees every state still saved (on drop; failures cannot be reported any more).
    pub(super) fn free_saved_states(&mut self) {
        for p in std::mem::take(&mut self.saved) {
            let mut ptr = p as Fmi2FmuState;
            // SAFETY: `p` is a live state this instance got from fmi2GetFMUstate; the list was
            // taken, so each is freed once, before fmi2FreeInstance.
            let _ = unsafe { (self.fmu.binding.free_fmu_state)(self.component, &mut ptr) };
        }
    }

    /// The current state as bytes (`fmi2GetFMUstate`, `fmi2SerializedFMUstateSize`,
    /// `fmi2SerializeFMUstate`, `fmi2FreeFMUstate`), for a checkpoint.
    pub fn serialize_state(&mut self) -> Result<Vec<u8>, FmiError> {
        self.require_capability("fmi2SerializeFMUstate", true)?;
        let s = self.save_state()?;
        let bytes = self.serialize_saved(&s);
        let freed = self.free_state(s);
        let bytes = bytes?;
        freed?;
        Ok(bytes)
    }

    fn serialize_saved(&mut self, s: &SavedState) -> Result<Vec<u8>, FmiError> {
        let mut size = 0usize;
        // SAFETY: `self.component` is the live handle; `s.ptr` a live state of this instance;
        // `size` a local the FMU writes to.
        let raw = unsafe {
            (self.fmu.binding.serialized_fmu_state_size)(self.component, s.ptr, &mut size)
        };
        self.check("fmi2SerializedFMUstateSize", raw)?;
        if size > MAX_STATE_BYTES {
            return Err(self.refused(
                "fmi2SerializeFMUstate",
                format!("the FMU announces a state of {size} bytes (limit {MAX_STATE_BYTES})"),
            ));
        }
        let mut bytes = vec![0u8; size];
        // SAFETY: as above; `bytes` holds `size` writable bytes for the call.
        let raw = unsafe {
            (self.fmu.binding.serialize_fmu_state)(
                self.component,
                s.ptr,
                bytes.as_mut_ptr().cast::<Fmi2Byte>(),
                size,
            )
        };
        self.check("fmi2SerializeFMUstate", raw)?;
        Ok(bytes)
    }

    /// Makes the serialized state `bytes` (saved at `time` \[s\]) the current state
    /// (`fmi2DeSerializeFMUstate`, `fmi2SetFMUstate`, `fmi2FreeFMUstate`).
    pub fn restore_serialized_state(&mut self, bytes: &[u8], time: f64) -> Result<(), FmiError> {
        self.require_capability("fmi2DeSerializeFMUstate", true)?;
        let mut ptr: Fmi2FmuState = std::ptr::null_mut();
        // SAFETY: `self.component` is the live handle; `bytes` holds `bytes.len()` readable
        // bytes for the call; `ptr` is a local, null on entry, so the FMU allocates a state.
        let raw = unsafe {
            (self.fmu.binding.deserialize_fmu_state)(
                self.component,
                bytes.as_ptr().cast::<Fmi2Byte>(),
                bytes.len(),
                &mut ptr,
            )
        };
        self.check("fmi2DeSerializeFMUstate", raw)?;
        if ptr.is_null() {
            return Err(self.refused(
                "fmi2DeSerializeFMUstate",
                "the FMU returned fmi2OK but no state".into(),
            ));
        }
        self.saved.push(ptr as usize);
        let s = SavedState {
            ptr,
            owner: self.component as usize,
            time,
        };
        let restored = self.restore_state(&s);
        let freed = self.free_state(s);
        restored?;
        freed
    }
}

/// Largest serialized state accepted from an FMU (1 GiB): a bigger announcement is a broken
/// FMU, not a state to allocate for.
const MAX_STATE_BYTES: usize = 1 << 30;
