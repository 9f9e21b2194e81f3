//! One unit library as a standard `.fmu`: `modelDescription.xml`, the binary, `resources/`,
//! `documentation/index.html`. Zip entries deflated, forward slashes, no zip64. The same
//! library goes into two archives: `<modelIdentifier>.fmu` (FMI 2.0.2 section 2.3, binary in
//! `binaries/linux64/`) and `<modelIdentifier>.fmi3.fmu` (FMI 3.0 section 2.5, binary in
//! `binaries/x86_64-linux/`).
//!
//! The XML is read from the built library itself (the symbols
//! [`fmi_export::abi::MODEL_DESCRIPTION_SYMBOL`] and
//! [`fmi_export::fmi3::abi::MODEL_DESCRIPTION_SYMBOL`]), so the archive always describes
//! exactly the binary it carries.

use crate::{io, PackageError};
use model_description::ModelDescription;
use std::ffi::{c_char, CStr};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;
use zip::CompressionMethod;

/// Reads the FMI 2.0 model description a unit library carries.
pub fn embedded_description(library: &Path) -> Result<String, PackageError> {
    embedded_text(library, fmi_export::abi::MODEL_DESCRIPTION_SYMBOL)
}

/// Reads the FMI 3.0 model description a unit library carries.
pub fn embedded_description_fmi3(library: &Path) -> Result<String, PackageError> {
    embedded_text(library, fmi_export::fmi3::abi::MODEL_DESCRIPTION_SYMBOL)
}

/// The text the library's description function `symbol` returns.
fn embedded_text(library: &Path, symbol: &'static str) -> Result<String, PackageError> {
    // SAFETY: loading runs the library's initialisers; these are this workspace's own units.
    let lib = unsafe { libloading::Library::new(library) }.map_err(|e| PackageError::Load {
        path: library.to_path_buf(),
        why: e.to_string(),
    })?;
    // SAFETY: the symbol has the signature `extern "C" fn() -> *const c_char` (export_fmu!).
    let f: libloading::Symbol<unsafe extern "C" fn() -> *const c_char> =
        unsafe { lib.get(symbol.as_bytes()) }.map_err(|_| PackageError::NoDescription {
            path: library.to_path_buf(),
            symbol,
        })?;
    // SAFETY: the function (export_fmu!) takes no arguments, catches panics, and returns the
    // library's own description or null (handled below); `lib` stays loaded during the call.
    let ptr = unsafe { f() };
    if ptr.is_null() {
        return Err(PackageError::Description {
            path: library.to_path_buf(),
            why: "describing the unit failed".into(),
        });
    }
    // SAFETY: a NUL-terminated string owned by the still-loaded library; copied before unloading.
    let xml = unsafe { CStr::from_ptr(ptr) }
        .to_string_lossy()
        .into_owned();
    Ok(xml)
}

/// The FMI version of an archive.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    /// FMI 2.0: `<id>.fmu`, `binaries/linux64/`.
    Fmi2,
    /// FMI 3.0: `<id>.fmi3.fmu`, `binaries/x86_64-linux/`.
    Fmi3,
}

impl FmiVersion {
    /// The archive's file name for model identifier `id`.
    pub fn file_name(self, id: &str) -> String {
        match self {
            FmiVersion::Fmi2 => format!("{id}.fmu"),
            FmiVersion::Fmi3 => format!("{id}.fmi3.fmu"),
        }
    }

    /// The folder below `binaries/` of this platform (Linux x86-64).
    fn platform(self) -> &'static str {
        match self {
            FmiVersion::Fmi2 => "linux64",
            FmiVersion::Fmi3 => "x86_64-linux",
        }
    }
}

/// Writes `<out_dir>/<modelIdentifier>.fmu` (FMI 2.0) for one built library and returns its
/// path.
pub fn package_library(
    library: &Path,
    resources: Option<&Path>,
    out_dir: &Path,
) -> Result<PathBuf, PackageError> {
    package_library_as(library, resources, out_dir, FmiVersion::Fmi2)
}

/// Writes the archive of `version` for one built library and returns its path. The 2.0
/// description is parsed and validated in both cases (it names the model identifier and
/// feeds the documentation page); the 3.0 one is the library's own text.
pub fn package_library_as(
    library: &Path,
    resources: Option<&Path>,
    out_dir: &Path,
    version: FmiVersion,
) -> Result<PathBuf, PackageError> {
    let xml = embedded_description(library)?;
    let md = ModelDescription::from_xml(&xml).map_err(|e| PackageError::Description {
        path: library.to_path_buf(),
        why: e.to_string(),
    })?;
    if let Err(violations) = md.validate() {
        let why = violations
            .iter()
            .map(|v| v.to_string())
            .collect::<Vec<_>>()
            .join("; ");
        return Err(PackageError::Description {
            path: library.to_path_buf(),
            why,
        });
    }
    let id = md
        .co_simulation
        .as_ref()
        .map(|cs| cs.model_identifier.clone())
        .ok_or_else(|| PackageError::Description {
            path: library.to_path_buf(),
            why: "no CoSimulation element".into(),
        })?;
    let (xml, doc) = match version {
        FmiVersion::Fmi2 => (xml, documentation_html(&md)),
        FmiVersion::Fmi3 => {
            let xml3 = embedded_description_fmi3(library)?;
            let token = xml3
                .split("instantiationToken=\"")
                .nth(1)
                .and_then(|r| r.split('"').next())
                .filter(|t| !t.is_empty())
                .ok_or_else(|| PackageError::Description {
                    path: library.to_path_buf(),
                    why: "its FMI 3.0 description has no instantiationToken".into(),
                })?
                .to_string();
            (
                xml3,
                documentation_page(&md, "3.0", "instantiation token", &token),
            )
        }
    };
    fs::create_dir_all(out_dir).map_err(io(out_dir))?;
    let fmu = out_dir.join(version.file_name(&id));
    let file = fs::File::create(&fmu).map_err(io(&fmu))?;
    let mut zip = zip::ZipWriter::new(file);
    let deflate = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .large_file(false);
    let zerr = |source| PackageError::Zip {
        path: fmu.clone(),
        source,
    };
    let put = |zip: &mut zip::ZipWriter<fs::File>,
               name: &str,
               bytes: &[u8]|
     -> Result<(), PackageError> {
        zip.start_file(name, deflate).map_err(zerr)?;
        zip.write_all(bytes).map_err(io(&fmu))
    };
    put(&mut zip, "modelDescription.xml", xml.as_bytes())?;
    let so = fs::read(library).map_err(io(library))?;
    put(
        &mut zip,
        &format!("binaries/{}/{id}.so", version.platform()),
        &so,
    )?;
    zip.add_directory("resources/", deflate)
        .map_err(|source| PackageError::Zip {
            path: fmu.clone(),
            source,
        })?;
    if let Some(dir) = resources.filter(|d| d.is_dir()) {
        for (rel, path) in files_below(dir)? {
            let bytes = fs::read(&path).map_err(io(&path))?;
            put(&mut zip, &format!("resources/{rel}"), &bytes)?;
        }
    }
    put(&mut zip, "documentation/index.html", doc.as_bytes())?;
    zip.finish().map_err(|source| PackageError::Zip {
        path: fmu.clone(),
        source,
    })?;
    Ok(fmu)
}

/// Every regular file below `dir`, as (forward-slash relative path, path), sorted.
fn files_below(dir: &Path) -> Result<Vec<(String, PathBuf)>, PackageError> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in fs::read_dir(&d).map_err(io(&d))? {
            let entry = entry.map_err(io(&d))?;
            let path = entry.path();
            let ty = entry.file_type().map_err(io(&path))?;
            if ty.is_dir() {
                stack.push(path);
            } else if ty.is_file() {
                let rel = path
                    .strip_prefix(dir)
                    .unwrap_or(&path)
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy())
                    .collect::<Vec<_>>()
                    .join("/");
                out.push((rel, path));
            }
        }
    }
    out.sort();
    Ok(out)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `documentation/index.html`: the unit's description and its variable table.
pub fn documentation_html(md: &ModelDescription) -> String {
    documentation_page(md, &md.fmi_version, "GUID", &md.guid)
}

/// The documentation page of the archive of FMI version `fmi_version`, whose identity
/// (`id_label`: GUID or instantiation token) is `id`; the variables are listed as scalars
/// (the FMI 3.0 description groups the load grids into arrays).
fn documentation_page(
    md: &ModelDescription,
    fmi_version: &str,
    id_label: &str,
    id: &str,
) -> String {
    let mut h = String::new();
    let title = escape(&md.model_name);
    h.push_str(&format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{title}</title>\n"
    ));
    h.push_str("<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 6px;text-align:left}</style></head><body>\n");
    h.push_str(&format!(
        "<h1>{title}</h1>\n<p>{}</p>\n",
        escape(md.description.as_deref().unwrap_or(""))
    ));
    h.push_str(&format!(
        "<p>FMI {} Co-Simulation, {id_label} <code>{}</code>",
        escape(fmi_version),
        escape(id)
    ));
    if let Some(de) = &md.default_experiment {
        h.push_str(&format!(
            ", default experiment: start {:?} s, stop {:?} s, step {:?} s",
            de.start_time, de.stop_time, de.step_size
        ));
    }
    h.push_str(&format!(", {} variables.</p>\n", md.model_variables.len()));
    h.push_str("<table><tr><th>name</th><th>causality</th><th>variability</th><th>type</th><th>start</th><th>unit</th><th>description</th></tr>\n");
    for v in &md.model_variables {
        let (ty, start) = match &v.kind {
            model_description::VariableKind::Real(a) => ("Real", a.start.map(|s| format!("{s:?}"))),
            model_description::VariableKind::Integer(a) => {
                ("Integer", a.start.map(|s| s.to_string()))
            }
            model_description::VariableKind::Boolean { start, .. } => {
                ("Boolean", start.map(|s| s.to_string()))
            }
            model_description::VariableKind::String { start, .. } => ("String", start.clone()),
            model_description::VariableKind::Enumeration(a) => {
                ("Enumeration", a.start.map(|s| s.to_string()))
            }
        };
        h.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{:?}</td><td>{:?}</td><td>{ty}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&v.name),
            v.causality,
            v.variability,
            escape(&start.unwrap_or_default()),
            escape(v.unit().unwrap_or("")),
            escape(v.description.as_deref().unwrap_or(""))
        ));
    }
    h.push_str("</table></body></html>\n");
    h
}
