//! Importing an FMU (FMI 2.0.2 section 2.3): unpack the archive safely into a temporary
//! folder, read and check `modelDescription.xml`, require the Co-Simulation interface, load
//! `binaries/linux64/<modelIdentifier>.so` and resolve all 34 functions before any call.
//!
//! An [`Fmu`] is loaded once and instantiated any number of times, from any thread: it is a
//! cheap handle (`Clone`, `Send + Sync`) to the unpacked folder and the bound library, both
//! released when the last handle and the last [`Instance`] are gone.

use crate::archive::{self, ExtractLimits};
use crate::binding::{BindError, Binding};
use crate::error::{FmiError, ImportError};
use crate::instance::{Instance, InstanceOptions};
use model_description::ModelDescription;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;

/// The platform folder of the binaries this master loads (FMI 2.0.2 section 2.3).
pub const PLATFORM: &str = "linux64";

/// A loaded FMU: its description and its bound binary.
#[derive(Clone)]
pub struct Fmu {
    inner: Arc<Loaded>,
}

pub(crate) struct Loaded {
    /// The bound library; declared before `dir` so it is unloaded before the folder goes.
    pub binding: Binding,
    pub description: ModelDescription,
    pub model_identifier: String,
    pub archive: PathBuf,
    pub resource_uri: String,
    /// Set once any instance returned `fmi2Fatal`: the standard then forbids every further
    /// call into any instance of this FMU (FMI 2.0.2 section 2.1.3).
    pub fatal: AtomicBool,
    /// Live instances (for `canBeInstantiatedOnlyOncePerProcess`).
    pub live: AtomicUsize,
    dir: tempfile::TempDir,
}

impl std::fmt::Debug for Fmu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fmu")
            .field("archive", &self.inner.archive)
            .field("model_identifier", &self.inner.model_identifier)
            .finish()
    }
}

impl Fmu {
    /// Loads the `.fmu` archive at `path` with the default [`ExtractLimits`].
    pub fn load(path: &Path) -> Result<Fmu, ImportError> {
        Self::load_with_limits(path, &ExtractLimits::default())
    }

    /// Loads the `.fmu` archive at `path`, refusing archives beyond `limits`.
    pub fn load_with_limits(path: &Path, limits: &ExtractLimits) -> Result<Fmu, ImportError> {
        let fmu = path.to_path_buf();
        let dir = tempfile::Builder::new()
            .prefix("gust-fmu-")
            .tempdir()
            .map_err(|source| ImportError::TempDir {
                fmu: fmu.clone(),
                source,
            })?;
        archive::extract(path, dir.path(), limits)?;
        let (description, model_identifier) = read_description(&fmu, dir.path())?;
        let binary_rel = format!("binaries/{PLATFORM}/{model_identifier}.so");
        let binary = dir.path().join(&binary_rel);
        if !binary.is_file() {
            let present = list_dir(&dir.path().join("binaries"));
            let hint = if present.is_empty() {
                " (the archive has no binaries/ folder)".to_string()
            } else {
                format!(" (binaries/ holds: {})", present.join(", "))
            };
            return Err(ImportError::MissingEntry {
                fmu,
                entry: binary_rel,
                hint,
            });
        }
        // SAFETY: loading native code is what importing an FMU means; see Binding::load.
        let binding = unsafe { Binding::load(&binary) }.map_err(|e| match e {
            BindError::Load(why) => ImportError::Load {
                fmu: fmu.clone(),
                binary: binary_rel.clone(),
                why,
            },
            BindError::Missing(symbols) => ImportError::MissingSymbols {
                fmu: fmu.clone(),
                binary: binary_rel.clone(),
                symbols,
            },
        })?;
        let resources = dir.path().join("resources");
        if !resources.exists() {
            std::fs::create_dir_all(&resources).map_err(|source| ImportError::TempDir {
                fmu: fmu.clone(),
                source,
            })?;
        }
        let resource_uri = fmi_export::resource::path_to_uri(&resources);
        Ok(Fmu {
            inner: Arc::new(Loaded {
                binding,
                description,
                model_identifier,
                archive: fmu,
                resource_uri,
                fatal: AtomicBool::new(false),
                live: AtomicUsize::new(0),
                dir,
            }),
        })
    }

    /// The FMU's `modelDescription.xml`, parsed and checked against the FMI 2.0 rules on import.
    pub fn description(&self) -> &ModelDescription {
        &self.inner.description
    }

    /// `CoSimulation/@modelIdentifier`.
    pub fn model_identifier(&self) -> &str {
        &self.inner.model_identifier
    }

    /// The archive this FMU was loaded from.
    pub fn archive(&self) -> &Path {
        &self.inner.archive
    }

    /// The folder the archive was unpacked into (removed when the FMU is dropped).
    pub fn unpacked(&self) -> &Path {
        self.inner.dir.path()
    }

    /// The `file:///` URI of the unpacked `resources/` folder passed to `fmi2Instantiate`.
    pub fn resource_uri(&self) -> &str {
        &self.inner.resource_uri
    }

    /// `fmi2GetTypesPlatform()` and `fmi2GetVersion()` of the binary.
    pub fn platform_and_version(&self) -> (String, String) {
        self.inner.binding.platform_and_version()
    }

    /// Instantiates the FMU as Co-Simulation slave `name`, with the description's GUID and
    /// the resource URI.
    pub fn instantiate(&self, name: &str, options: &InstanceOptions) -> Result<Instance, FmiError> {
        Instance::new(self.inner.clone(), name, options)
    }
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

fn list_dir(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if let Ok(rel) = p.strip_prefix(dir) {
                out.push(format!("binaries/{}", rel.display()));
            }
        }
    }
    out.sort();
    out
}

/// Largest `modelDescription.xml` read (64 MiB, the description parser's own limit), checked
/// before the file is read so that a hostile archive cannot make the importer allocate more.
pub const MAX_DESCRIPTION_BYTES: u64 = 64 << 20;

/// Reads, parses and checks `modelDescription.xml` of an unpacked FMU; returns it with the
/// Co-Simulation model identifier.
pub fn read_description(fmu: &Path, dir: &Path) -> Result<(ModelDescription, String), ImportError> {
    let path = dir.join("modelDescription.xml");
    if !path.is_file() {
        return Err(ImportError::MissingEntry {
            fmu: fmu.into(),
            entry: "modelDescription.xml".into(),
            hint: String::new(),
        });
    }
    let size = std::fs::metadata(&path)
        .map(|m| m.len())
        .map_err(|e| ImportError::Description {
            fmu: fmu.into(),
            why: e.to_string(),
        })?;
    if size > MAX_DESCRIPTION_BYTES {
        return Err(ImportError::Description { fmu: fmu.into(), why: format!("modelDescription.xml is {size} bytes, more than the {MAX_DESCRIPTION_BYTES} accepted") });
    }
    let bytes = std::fs::read(&path).map_err(|e| ImportError::Description {
        fmu: fmu.into(),
        why: e.to_string(),
    })?;
    let xml = String::from_utf8(bytes).map_err(|e| ImportError::Description {
        fmu: fmu.into(),
        why: format!("not UTF-8: {e}"),
    })?;
    let description = ModelDescription::from_xml(&xml).map_err(|e| ImportError::Description {
        fmu: fmu.into(),
        why: e.to_string(),
    })?;
    if let Err(violations) = description.validate() {
        return Err(ImportError::Rules {
            fmu: fmu.into(),
            violations: violations.iter().map(|v| v.to_string()).collect(),
        });
    }
    let Some(cs) = description.co_simulation.as_ref() else {
        return Err(ImportError::NotCoSimulation { fmu: fmu.into() });
    };
    let id = cs.model_identifier.clone();
    if id.is_empty() || id.contains(['/', '\\', '\0']) || id == ".." || id == "." {
        return Err(ImportError::Description {
            fmu: fmu.into(),
            why: format!("modelIdentifier {id:?} is not a valid file name"),
        });
    }
    Ok((description, id))
}
