//! Importing an FMU (FMI 2.0.2 section 2.3, FMI 3.0 section 2.5): unpack the archive safely
//! into a temporary folder, read `modelDescription.xml` and check it against the rules of
//! its FMI version (2.0 or 3.0, from the root's `fmiVersion`), require the Co-Simulation
//! interface, load `binaries/linux64/<modelIdentifier>.so` (FMI 2.0) or
//! `binaries/x86_64-linux/<modelIdentifier>.so` (FMI 3.0) and resolve the functions before
//! any call. An FMI 3.0 FMU is seen by the rest of the master through its scalar view
//! ([`crate::fmi3::view`]).
//!
//! An [`Fmu`] is loaded once and instantiated any number of times, from any thread: it is a
//! cheap handle (`Clone`, `Send + Sync`) to the unpacked folder and the bound library, both
//! released when the last handle and the last [`Instance`] are gone.

use crate::archive::{self, ExtractLimits};
use crate::error::BindError;
use crate::error::{FmiError, ImportError};
use crate::fmi2::binding::Binding2;
use crate::fmi3::binding::Binding3;
use crate::fmi3::view::View;
use crate::instance::{Instance, InstanceOptions};
use crate::library::{Api, Loaded};
use model_description::fmi3::ModelDescription3;
use model_description::ModelDescription;
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize};
use std::sync::Arc;

/// The platform folder of the FMI 2.0 binaries this master loads (FMI 2.0.2 section 2.3).
pub const PLATFORM: &str = "linux64";

/// The platform tuple of the FMI 3.0 binaries this master loads (FMI 3.0 section 2.5.1.1).
pub const PLATFORM3: &str = "x86_64-linux";

/// A loaded FMU: its description and its bound binary.
#[derive(Clone)]
pub struct Fmu {
    inner: Arc<Loaded>,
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
        Self::load_as(path, path, limits)
    }

    /// Loads the `.fmu` archive at `path`, named `shown` in errors, warnings and
    /// [`Fmu::archive`]: an FMU unpacked from an `.ssp` is `SYSTEM.ssp!/resources/unit.fmu`
    /// to the reader, not the temporary file it was unpacked to.
    pub fn load_as(path: &Path, shown: &Path, limits: &ExtractLimits) -> Result<Fmu, ImportError> {
        let fmu = shown.to_path_buf();
        let dir = tempfile::Builder::new()
            .prefix("gust-fmu-")
            .tempdir()
            .map_err(|source| ImportError::TempDir {
                fmu: fmu.clone(),
                source,
            })?;
        let warnings = archive::extract_as(path, shown, dir.path(), limits)?.warnings;
        let (description, model_identifier, view) = read_any_description(&fmu, dir.path())?;
        let (platform, version) = match view {
            None => (PLATFORM, "2.0"),
            Some(_) => (PLATFORM3, "3.0"),
        };
        let binary_rel = format!("binaries/{platform}/{model_identifier}.so");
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
        let bind_error = |e: BindError| match e {
            BindError::Load(why) => ImportError::Load {
                fmu: fmu.clone(),
                binary: binary_rel.clone(),
                why,
            },
            BindError::Missing(symbols) => ImportError::MissingSymbols {
                fmu: fmu.clone(),
                version,
                binary: binary_rel.clone(),
                symbols,
            },
        };
        let api = match view {
            None => {
                // SAFETY: loading native code is what importing an FMU means; see
                // Binding2::load.
                let binding = unsafe { Binding2::load(&binary) }.map_err(bind_error)?;
                Api::V2(Arc::new(binding))
            }
            Some(view) => {
                // SAFETY: as above; see Binding3::load.
                let binding = unsafe { Binding3::load(&binary) }.map_err(bind_error)?;
                Api::V3(Arc::new(binding), Arc::new(view))
            }
        };
        let resources = dir.path().join("resources");
        if !resources.exists() {
            std::fs::create_dir_all(&resources).map_err(|source| ImportError::TempDir {
                fmu: fmu.clone(),
                source,
            })?;
        }
        let resource_uri = match api {
            Api::V2(_) => fmi_export::resource::path_to_uri(&resources),
            Api::V3(..) => format!("{}/", resources.display()),
        };
        Ok(Fmu {
            inner: Arc::new(Loaded {
                api,
                description,
                model_identifier,
                archive: fmu,
                resource_uri,
                fatal: AtomicBool::new(false),
                live: AtomicUsize::new(0),
                warnings,
                dir,
            }),
        })
    }

    /// What the import accepted but is worth saying, one sentence each naming the archive:
    /// entries listed more than once with byte-identical contents (docs/design.md section 11).
    pub fn warnings(&self) -> &[String] {
        &self.inner.warnings
    }

    /// The FMU's `modelDescription.xml`, parsed and checked against the rules of its FMI
    /// version on import; for an FMI 3.0 FMU its scalar view ([`crate::fmi3::view`]).
    pub fn description(&self) -> &ModelDescription {
        &self.inner.description
    }

    /// The FMI 3.0 description of an FMI 3.0 FMU (None for FMI 2.0).
    pub fn description3(&self) -> Option<&ModelDescription3> {
        match &self.inner.api {
            Api::V3(_, view) => Some(&view.description),
            Api::V2(_) => None,
        }
    }

    /// The scalar view of an FMI 3.0 FMU (None for FMI 2.0).
    pub fn view(&self) -> Option<&View> {
        match &self.inner.api {
            Api::V3(_, view) => Some(view),
            Api::V2(_) => None,
        }
    }

    /// "2.0" or "3.0".
    pub fn fmi_version(&self) -> &'static str {
        self.inner.api.version()
    }

    /// `CoSimulation/@modelIdentifier`.
    pub fn model_identifier(&self) -> &str {
        &self.inner.model_identifier
    }

    /// The archive this FMU was loaded from, as messages name it (for an FMU of an `.ssp`,
    /// `SYSTEM.ssp!/resources/unit.fmu`; see [`Fmu::load_as`]).
    pub fn archive(&self) -> &Path {
        &self.inner.archive
    }

    /// The folder the archive was unpacked into (removed when the FMU is dropped).
    pub fn unpacked(&self) -> &Path {
        self.inner.dir.path()
    }

    /// Where the unpacked `resources/` folder is, as passed to the instantiation function:
    /// a `file:///` URI for FMI 2.0, a path with a trailing `/` for FMI 3.0.
    pub fn resource_uri(&self) -> &str {
        &self.inner.resource_uri
    }

    /// `fmi2GetTypesPlatform()` and `fmi2GetVersion()` of the binary (FMI 3.0: the
    /// platform tuple and `fmi3GetVersion()`).
    pub fn platform_and_version(&self) -> (String, String) {
        match &self.inner.api {
            Api::V2(b) => b.platform_and_version(),
            Api::V3(b, _) => (PLATFORM3.to_string(), b.version()),
        }
    }

    /// Instantiates the FMU as Co-Simulation slave `name`, with the description's GUID and
    /// the resource URI.
    pub fn instantiate(&self, name: &str, options: &InstanceOptions) -> Result<Instance, FmiError> {
        Instance::new(self.inner.clone(), name, options)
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

/// Reads `modelDescription.xml` of an unpacked FMU, of either FMI version, checks it
/// against the rules of that version; returns the description (FMI 3.0: its scalar view),
/// the Co-Simulation model identifier and, for FMI 3.0, the view's map.
pub fn read_any_description(
    fmu: &Path,
    dir: &Path,
) -> Result<(ModelDescription, String, Option<View>), ImportError> {
    let xml = read_text(fmu, dir)?;
    let version =
        model_description::sniff_fmi_version(&xml).map_err(|e| ImportError::Description {
            fmu: fmu.into(),
            why: e.to_string(),
        })?;
    if !version.starts_with("3.") {
        let (md, id) = parse_description(fmu, &xml)?;
        return Ok((md, id, None));
    }
    let md3 = ModelDescription3::from_xml(&xml).map_err(|e| ImportError::Description {
        fmu: fmu.into(),
        why: e.to_string(),
    })?;
    if let Err(violations) = md3.validate() {
        return Err(ImportError::Rules {
            fmu: fmu.into(),
            version: "3.0",
            violations: violations.iter().map(|v| v.to_string()).collect(),
        });
    }
    let (view, map) = View::new(md3).map_err(|why| ImportError::Unsupported {
        fmu: fmu.into(),
        why,
    })?;
    let id = view
        .co_simulation
        .as_ref()
        .map(|cs| cs.model_identifier.clone())
        .unwrap_or_default();
    check_identifier(fmu, &id)?;
    Ok((view, id, Some(map)))
}

/// Reads, parses and checks the FMI 2.0 `modelDescription.xml` of an unpacked FMU; returns
/// it with the Co-Simulation model identifier.
pub fn read_description(fmu: &Path, dir: &Path) -> Result<(ModelDescription, String), ImportError> {
    parse_description(fmu, &read_text(fmu, dir)?)
}

/// The text of `modelDescription.xml` of an unpacked FMU (size-limited, UTF-8).
pub fn read_text(fmu: &Path, dir: &Path) -> Result<String, ImportError> {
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
    String::from_utf8(bytes).map_err(|e| ImportError::Description {
        fmu: fmu.into(),
        why: format!("not UTF-8: {e}"),
    })
}

/// Parses and checks an FMI 2.0 description.
fn parse_description(fmu: &Path, xml: &str) -> Result<(ModelDescription, String), ImportError> {
    let description = ModelDescription::from_xml(xml).map_err(|e| ImportError::Description {
        fmu: fmu.into(),
        why: e.to_string(),
    })?;
    if let Err(violations) = description.validate() {
        return Err(ImportError::Rules {
            fmu: fmu.into(),
            version: "2.0",
            violations: violations.iter().map(|v| v.to_string()).collect(),
        });
    }
    let Some(cs) = description.co_simulation.as_ref() else {
        return Err(ImportError::NotCoSimulation { fmu: fmu.into() });
    };
    let id = cs.model_identifier.clone();
    check_identifier(fmu, &id)?;
    Ok((description, id))
}

/// Refuses a model identifier that is not a plain file name.
fn check_identifier(fmu: &Path, id: &str) -> Result<(), ImportError> {
    if id.is_empty() || id.contains(['/', '\\', '\0']) || id == ".." || id == "." {
        return Err(ImportError::Description {
            fmu: fmu.into(),
            why: format!("modelIdentifier {id:?} is not a valid file name"),
        });
    }
    Ok(())
}
