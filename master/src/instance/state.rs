//! FMU state of one instance (FMI 2.0.2 section 2.1.8, FMI 3.0 section 2.3.7): save and
//! restore in memory (`fmi2GetFMUstate`, `fmi2SetFMUstate`, `fmi2FreeFMUstate` and their
//! FMI 3.0 namesakes) and as bytes (serialized size, serialize, deserialize), for
//! rollback, warm starts and checkpoints. Each call is refused before it is made when the
//! FMU's model description does not declare the capability.

use super::Instance;
use crate::error::FmiError;
use std::ffi::c_void;

/// A state saved by [`Instance::save_state`]: valid for the instance that saved it until
/// [`Instance::free_state`] (the instance frees the states left when it is dropped).
#[derive(Debug)]
pub struct SavedState {
    ptr: *mut c_void,
    owner: u64,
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

    /// Saves the instance's current state (`fmi2GetFMUstate` / `fmi3GetFMUState`).
    pub fn save_state(&mut self) -> Result<SavedState, FmiError> {
        let [get, ..] = self.slave.state_names();
        self.require_capability(get, false)?;
        let ptr = self.slave.get_state().map_err(|e| self.fail(e))?;
        if ptr.is_null() {
            return Err(self.refused(get, "the FMU returned OK but no state".into()));
        }
        self.saved.push(ptr as usize);
        Ok(SavedState {
            ptr,
            owner: self.id,
            time: self.time,
        })
    }

    fn own(&self, function: &'static str, s: &SavedState) -> Result<(), FmiError> {
        if s.owner == self.id && self.saved.contains(&(s.ptr as usize)) {
            Ok(())
        } else {
            Err(self.refused(
                function,
                "the state was saved by another instance or already freed".into(),
            ))
        }
    }

    /// Makes a state saved by this instance its current state again (`fmi2SetFMUstate` /
    /// `fmi3SetFMUState`).
    pub fn restore_state(&mut self, s: &SavedState) -> Result<(), FmiError> {
        let [_, set, ..] = self.slave.state_names();
        self.require_capability(set, false)?;
        self.own(set, s)?;
        self.slave.set_state(s.ptr).map_err(|e| self.fail(e))?;
        self.time = s.time;
        Ok(())
    }

    /// Frees a saved state (`fmi2FreeFMUstate` / `fmi3FreeFMUState`).
    pub fn free_state(&mut self, s: SavedState) -> Result<(), FmiError> {
        let [_, _, free, ..] = self.slave.state_names();
        self.require_capability(free, false)?;
        self.own(free, &s)?;
        self.saved.retain(|&p| p != s.ptr as usize);
        self.slave.free_state(s.ptr).map_err(|e| self.fail(e))
    }

    /// Frees every state still saved (on drop; failures cannot be reported any more).
    pub(super) fn free_saved_states(&mut self) {
        for p in std::mem::take(&mut self.saved) {
            let _ = self.slave.free_state(p as *mut c_void);
        }
    }

    /// The current state as bytes (get, serialize and free a state), for a checkpoint.
    pub fn serialize_state(&mut self) -> Result<Vec<u8>, FmiError> {
        let [.., serialize, _] = self.slave.state_names();
        self.require_capability(serialize, true)?;
        let s = self.save_state()?;
        let bytes = self.serialize_saved(&s, serialize);
        let freed = self.free_state(s);
        let bytes = bytes?;
        freed?;
        Ok(bytes)
    }

    /// The bytes of a saved state, refusing an announced size over [`MAX_STATE_BYTES`].
    fn serialize_saved(
        &mut self,
        s: &SavedState,
        function: &'static str,
    ) -> Result<Vec<u8>, FmiError> {
        let size = self.slave.state_size(s.ptr).map_err(|e| self.fail(e))?;
        if size > MAX_STATE_BYTES {
            return Err(self.refused(
                function,
                format!("the FMU announces a state of {size} bytes (limit {MAX_STATE_BYTES})"),
            ));
        }
        let mut bytes = vec![0u8; size];
        self.slave
            .serialize_state(s.ptr, &mut bytes)
            .map_err(|e| self.fail(e))?;
        Ok(bytes)
    }

    /// Makes the serialized state `bytes` (saved at `time` \[s\]) the current state
    /// (deserialize, set and free a state).
    pub fn restore_serialized_state(&mut self, bytes: &[u8], time: f64) -> Result<(), FmiError> {
        let [.., deserialize] = self.slave.state_names();
        self.require_capability(deserialize, true)?;
        let ptr = self
            .slave
            .deserialize_state(bytes)
            .map_err(|e| self.fail(e))?;
        if ptr.is_null() {
            return Err(self.refused(deserialize, "the FMU returned OK but no state".into()));
        }
        self.saved.push(ptr as usize);
        let s = SavedState {
            ptr,
            owner: self.id,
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
