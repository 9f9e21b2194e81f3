//! The loaded library of an imported FMU: its bound C API by FMI version ([`Api`]) and
//! everything its instances share ([`Loaded`]: the description, the resource location, the
//! fatal flag and the count of live instances). Beneath both [`crate::fmu`], which builds it,
//! and [`crate::instance`], whose instances hold it.

use crate::fmi2::binding::Binding2;
use crate::fmi3::binding::Binding3;
use crate::fmi3::view::View;
use model_description::ModelDescription;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;

/// The bound C API of an FMU, by FMI version.
pub(crate) enum Api {
    /// FMI 2.0: the 34 functions.
    V2(Arc<Binding2>),
    /// FMI 3.0: the functions this master calls, and the scalar view of the description.
    V3(Arc<Binding3>, Arc<View>),
}

impl Api {
    /// "2.0" or "3.0".
    pub fn version(&self) -> &'static str {
        match self {
            Api::V2(_) => "2.0",
            Api::V3(..) => "3.0",
        }
    }

    /// The instantiation function's name.
    pub fn instantiate_name(&self) -> &'static str {
        match self {
            Api::V2(_) => "fmi2Instantiate",
            Api::V3(..) => "fmi3InstantiateCoSimulation",
        }
    }
}

/// What the instances of one loaded FMU share.
pub(crate) struct Loaded {
    /// The bound library; declared before `dir` so it is unloaded before the folder goes.
    pub api: Api,
    /// The description (FMI 3.0: its scalar view).
    pub description: ModelDescription,
    pub model_identifier: String,
    pub archive: PathBuf,
    /// FMI 2.0: the `file:///` URI of `resources/`; FMI 3.0: its absolute path with a
    /// trailing separator (FMI 3.0 section 2.3.1, `resourcePath`).
    pub resource_uri: String,
    /// Set once any instance returned `fmi2Fatal`: the standard then forbids every further
    /// call into any instance of this FMU (FMI 2.0.2 section 2.1.3).
    pub fatal: AtomicBool,
    /// Live instances (for `canBeInstantiatedOnlyOncePerProcess`).
    pub live: AtomicUsize,
    /// What the import accepted but is worth saying (duplicate archive entries).
    pub warnings: Vec<String>,
    /// The unpacked archive, removed when the last handle goes.
    pub dir: tempfile::TempDir,
}

impl Loaded {
    /// The archive path (for error messages).
    pub fn fmu_path(&self) -> PathBuf {
        self.archive.clone()
    }

    /// Marks every instance of this FMU unusable after an `fmi2Fatal`.
    pub fn set_fatal(&self) {
        self.fatal.store(true, Ordering::SeqCst);
    }
}
