//! A loaded system: the SSD with every component's FMU imported, every connection and
//! parameter resolved to value references and checked, and the stepping schedule.
//!
//! Checks (each failure names the system file, the line, the connection and the variable):
//! the start of a connection is an output of a component (or a connector of the system), its
//! end an input of a component; both have the same base type (Enumeration counts as
//! Integer); Real units agree ([`crate::units::same_unit`]); an input is fed by at most one
//! connection; SSD connector declarations match the FMU's variables; parameter values have
//! the variable's type.

mod wiring;

pub(crate) use wiring::{Part, Wiring};

use crate::archive::ExtractLimits;
use crate::error::ImportError;
use crate::fmu::Fmu;
use crate::graph::{self, Schedule};
use crate::ssp::{self, Experiment, SspError, SystemStructure, Value};
use model_description::xml_writer::causality_str;
use model_description::{Causality, ValueKind};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// A variable of one component, by value reference.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct VarRef {
    /// Index of the component in [`System::components`].
    pub component: usize,
    /// Base type of the variable: selects the `fmi2Get*`/`fmi2Set*` functions `vr` is for.
    pub kind: ValueKind,
    /// Value reference, unique only within its base type (FMI 2.0).
    pub vr: u32,
}

/// A value to set before initialisation.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    /// The variable to set.
    pub var: VarRef,
    /// `component.variable`.
    pub name: String,
    /// The value, of the variable's type.
    pub value: Value,
    /// Where it came from (file and line, or `--set`).
    pub origin: String,
}

/// A connection from a component's output to another's input, checked for causality, base
/// type and units.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// The output whose value is passed on.
    pub from: VarRef,
    /// The input it feeds.
    pub to: VarRef,
    /// `a.y -> b.u`.
    pub text: String,
}

/// One component: its name and its FMU (shared by components with the same source).
#[derive(Debug, Clone)]
pub struct Component {
    /// Instance name (`ssd:Component/@name`).
    pub name: String,
    /// The loaded FMU.
    pub fmu: Fmu,
}

/// A system ready to run.
#[derive(Debug)]
pub struct System {
    /// The file the system was loaded from (`.ssd`, `.ssp` or a single `.fmu`).
    pub file: PathBuf,
    /// The system's name.
    pub name: String,
    /// Components in file order.
    pub components: Vec<Component>,
    /// Connections between components.
    pub links: Vec<Link>,
    /// Parameter and input values from the system file (and from system connectors).
    pub settings: Vec<Setting>,
    /// The order in which the components step: topological over the links, cycles grouped
    /// (docs/design.md section 7).
    pub schedule: Schedule,
    /// DefaultExperiment (and step size annotation) of the system file.
    pub experiment: Experiment,
    /// Keeps an unpacked `.ssp` alive.
    _structure: Option<SystemStructure>,
}

/// Why a system cannot be run.
#[derive(Debug, thiserror::Error)]
pub enum SystemError {
    /// The system file cannot be read.
    #[error(transparent)]
    Ssp(#[from] SspError),
    /// A single-FMU "system" whose FMU cannot be imported.
    #[error(transparent)]
    Fmu(Box<ImportError>),
    /// A component's FMU cannot be imported.
    #[error("{file}:{line}: component `{component}` ({source_path}): {error}")]
    Import {
        /// The system file (the `.ssd`, or `<archive>.ssp!/SystemStructure.ssd`).
        file: PathBuf,
        /// 1-based line of the element's start tag in that file.
        line: usize,
        /// The component's name.
        component: String,
        /// The FMU its `source` attribute names, resolved against the system file (inside an
        /// `.ssp`: `ARCHIVE.ssp!/entry`).
        source_path: PathBuf,
        /// Why the import failed.
        error: Box<ImportError>,
    },
    /// A connection names a component the system does not have.
    #[error("{file}:{line}: {context}: there is no component `{component}`")]
    UnknownComponent {
        /// The system file (the `.ssd`, or `<archive>.ssp!/SystemStructure.ssd`).
        file: PathBuf,
        /// 1-based line of the element's start tag in that file.
        line: usize,
        /// The connection (`a.y -> b.u`) or connector the check was on.
        context: String,
        /// The component name (or system connector) that was not found.
        component: String,
    },
    /// A connection or connector names a variable the FMU does not have.
    #[error(
        "{file}:{line}: {context}: component `{component}` ({fmu}) has no variable `{variable}`"
    )]
    UnknownVariable {
        /// The system file (the `.ssd`, or `<archive>.ssp!/SystemStructure.ssd`).
        file: PathBuf,
        /// 1-based line of the element's start tag in that file.
        line: usize,
        /// The connection (`a.y -> b.u`) or connector the check was on.
        context: String,
        /// The component's name.
        component: String,
        /// The component's `.fmu` archive.
        fmu: PathBuf,
        /// The variable name that its model description does not declare.
        variable: String,
    },
    /// A connection starts at a non-output or ends at a non-input.
    #[error("{file}:{line}: connection {connection}: `{variable}` has causality {}; {expected}", causality_str(*.causality))]
    Causality {
        /// The system file (the `.ssd`, or `<archive>.ssp!/SystemStructure.ssd`).
        file: PathBuf,
        /// 1-based line of the element's start tag in that file.
        line: usize,
        /// The connection (`a.y -> b.u`) or connector the check was on.
        connection: String,
        /// The offending end, `component.variable`.
        variable: String,
        /// Its causality in the model description.
        causality: Causality,
        /// What the end must be, in words.
        expected: &'static str,
    },
    /// The two ends have different base types.
    #[error("{file}:{line}: {context}: type mismatch: `{start}` is {start_type} but `{end}` is {end_type}")]
    TypeMismatch {
        /// The system file (the `.ssd`, or `<archive>.ssp!/SystemStructure.ssd`).
        file: PathBuf,
        /// 1-based line of the element's start tag in that file.
        line: usize,
        /// The connection (`a.y -> b.u`) or connector the check was on.
        context: String,
        /// The start of the connection (or the SSD connector).
        start: String,
        /// Its base type (`Real`, `Integer`, `Boolean`, `String`).
        start_type: &'static str,
        /// The end of the connection (or the FMU variable).
        end: String,
        /// The end's base type, named the same way.
        end_type: &'static str,
    },
    /// The two ends have different units.
    #[error("{file}:{line}: {context}: unit mismatch between `{start}` and `{end}`: {why}")]
    UnitMismatch {
        /// The system file (the `.ssd`, or `<archive>.ssp!/SystemStructure.ssd`).
        file: PathBuf,
        /// 1-based line of the element's start tag in that file.
        line: usize,
        /// The connection (`a.y -> b.u`) or connector the check was on.
        context: String,
        /// The start of the connection (or the SSD connector).
        start: String,
        /// The end of the connection (or the FMU variable).
        end: String,
        /// How the units differ (see [`crate::units::same_unit`]).
        why: String,
    },
    /// The two ends of a connection are arrays (or an array and a scalar) of different
    /// shapes.
    #[error("{file}:{line}: connection {connection}: `{start}` is {start_shape} but `{end}` is {end_shape}; an array connects only to an array of the same shape (docs/design.md section 7.1)")]
    ShapeMismatch {
        /// The system file (the `.ssd`, or `<archive>.ssp!/SystemStructure.ssd`).
        file: PathBuf,
        /// 1-based line of the element's start tag in that file.
        line: usize,
        /// The connection, `a.y -> b.u`.
        connection: String,
        /// The start, `component.variable`.
        start: String,
        /// Its shape, e.g. `6 x 24` or `scalar`.
        start_shape: String,
        /// The end, `component.variable`.
        end: String,
        /// Its shape.
        end_shape: String,
    },
    /// An input fed by two connections.
    #[error(
        "{file}:{line}: connection {connection}: input `{variable}` is already fed by {first}"
    )]
    DoubleInput {
        /// The system file (the `.ssd`, or `<archive>.ssp!/SystemStructure.ssd`).
        file: PathBuf,
        /// 1-based line of the element's start tag in that file.
        line: usize,
        /// The second connection into the input, `a.y -> b.u`.
        connection: String,
        /// The input, `component.variable`.
        variable: String,
        /// The connection that already feeds it.
        first: String,
    },
    /// The connections form a cycle (members in order, first repeated at the end).
    #[error("{file}: the connections form a cycle through {}; run with --jacobi to step it Jacobi-style", .members.join(" -> "))]
    Cycle {
        /// The system file (the `.ssd`, or `<archive>.ssp!/SystemStructure.ssd`).
        file: PathBuf,
        /// The components of the cycle in order, the first repeated at the end.
        members: Vec<String>,
    },
    /// A parameter value that cannot be applied.
    #[error("{origin}: parameter `{name}`: {why}")]
    Parameter {
        /// Where the value came from (file and line, or `--set text`).
        origin: String,
        /// The parameter, `component.variable`.
        name: String,
        /// Why it cannot be applied.
        why: String,
    },
}

impl System {
    /// Loads a system file: `.ssd`, `.ssp`, or a single `.fmu` (a system of one component
    /// named after its model identifier, without connections).
    pub fn load(path: &Path) -> Result<System, SystemError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        match ext.as_str() {
            "ssp" => Self::from_structure(ssp::load_ssp(path)?),
            "fmu" => {
                let fmu = Fmu::load(path).map_err(|e| SystemError::Fmu(Box::new(e)))?;
                let name = fmu.model_identifier().to_string();
                let experiment = fmu
                    .description()
                    .default_experiment
                    .as_ref()
                    .map(|d| Experiment {
                        start: d.start_time,
                        stop: d.stop_time,
                        step: d.step_size,
                        ..Experiment::default()
                    })
                    .unwrap_or_default();
                Ok(System {
                    file: path.into(),
                    name: name.clone(),
                    components: vec![Component { name, fmu }],
                    links: Vec::new(),
                    settings: Vec::new(),
                    schedule: graph::schedule(1, &[]),
                    experiment,
                    _structure: None,
                })
            }
            _ => Self::from_structure(ssp::load_ssd(path)?),
        }
    }

    /// Imports the FMUs of a parsed SSD and checks it. Components with the same source file
    /// share one loaded [`Fmu`].
    pub fn from_structure(s: SystemStructure) -> Result<System, SystemError> {
        let file = s.file.clone();
        let mut loaded: HashMap<PathBuf, Fmu> = HashMap::new();
        let mut components = Vec::new();
        for c in &s.system.components {
            let key = c.path.canonicalize().unwrap_or_else(|_| c.path.clone());
            let fmu = match loaded.get(&key) {
                Some(f) => f.clone(),
                None => {
                    // Inside an `.ssp`, the FMU is named `ARCHIVE.ssp!/resources/unit.fmu`.
                    let shown = s.shown(&c.path);
                    let f =
                        Fmu::load_as(&c.path, &shown, &ExtractLimits::default()).map_err(|e| {
                            SystemError::Import {
                                file: file.clone(),
                                line: c.line,
                                component: c.name.clone(),
                                source_path: shown.clone(),
                                error: Box::new(e),
                            }
                        })?;
                    loaded.insert(key, f.clone());
                    f
                }
            };
            components.push(Component {
                name: c.name.clone(),
                fmu,
            });
        }
        let mut sys = System {
            file: file.clone(),
            name: s.name.clone(),
            components,
            links: Vec::new(),
            settings: Vec::new(),
            schedule: graph::schedule(0, &[]),
            experiment: s.experiment.clone(),
            _structure: None,
        };
        let (links, settings) = sys.wiring().wire(&s)?;
        sys.links = links;
        sys.settings = settings;
        let edges: Vec<(usize, usize)> = sys
            .links
            .iter()
            .map(|l| (l.from.component, l.to.component))
            .collect();
        sys.schedule = graph::schedule(sys.components.len(), &edges);
        if sys.experiment.step.is_none() {
            sys.experiment.step = sys
                .components
                .first()
                .and_then(|c| c.fmu.description().default_experiment.as_ref())
                .and_then(|d| d.step_size);
        }
        sys._structure = Some(s);
        Ok(sys)
    }

    /// What loading accepted but is worth saying, one sentence each: duplicate entries with
    /// byte-identical contents in the `.ssp` and in each FMU archive (each archive once).
    pub fn warnings(&self) -> Vec<String> {
        let mut out: Vec<String> = self
            ._structure
            .as_ref()
            .map(|s| s.warnings.clone())
            .unwrap_or_default();
        for c in &self.components {
            for w in c.fmu.warnings() {
                if !out.contains(w) {
                    out.push(w.clone());
                }
            }
        }
        out
    }

    /// Index of the component called `name`.
    pub fn component_index(&self, name: &str) -> Option<usize> {
        self.components.iter().position(|c| c.name == name)
    }

    /// The checks' view of this system's components.
    fn wiring(&self) -> Wiring<'_> {
        Wiring::new(
            &self.file,
            self.components
                .iter()
                .map(|c| Part {
                    name: &c.name,
                    description: c.fmu.description(),
                    view: c.fmu.view(),
                    archive: c.fmu.archive(),
                })
                .collect(),
        )
    }

    /// Splits `component.variable` at the first dot after which the rest is a variable of
    /// that component (variable names may contain dots themselves).
    pub fn split_name<'a>(&self, name: &'a str) -> Option<(usize, &'a str)> {
        self.wiring().split_name(name)
    }

    /// A setting of variable `variable` of component `k` to `value` (converted to its type).
    pub fn setting(
        &self,
        k: usize,
        variable: &str,
        value: &Value,
        origin: &str,
    ) -> Result<Setting, SystemError> {
        self.wiring().setting(k, variable, value, origin)
    }

    /// A setting from `comp.var=value` text (the CLI's `--set`).
    pub fn parse_setting(&self, text: &str) -> Result<Setting, SystemError> {
        let origin = format!("--set {text}");
        let (name, value) = text.split_once('=').ok_or_else(|| SystemError::Parameter {
            origin: origin.clone(),
            name: text.into(),
            why: "expected component.variable=value".into(),
        })?;
        let (k, var) = self
            .split_name(name.trim())
            .ok_or_else(|| SystemError::Parameter {
                origin: origin.clone(),
                name: name.into(),
                why: format!(
                    "no component of {} starts this name (components: {})",
                    self.file.display(),
                    self.components
                        .iter()
                        .map(|c| c.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            })?;
        self.setting(k, var, &Value::String(value.to_string()), &origin)
    }

    /// The cycles of the connection graph, as component names.
    pub fn cycles(&self) -> Vec<Vec<String>> {
        self.schedule
            .cycles()
            .map(|g| g.iter().map(|&k| self.components[k].name.clone()).collect())
            .collect()
    }

    /// Fails with [`SystemError::Cycle`] naming the members when the graph has a cycle.
    pub fn require_acyclic(&self) -> Result<(), SystemError> {
        match self.cycles().into_iter().next() {
            None => Ok(()),
            Some(mut members) => {
                members.push(members[0].clone());
                Err(SystemError::Cycle {
                    file: self.file.clone(),
                    members,
                })
            }
        }
    }

    /// `component.variable` of a variable reference.
    pub fn var_name(&self, v: VarRef) -> String {
        let c = &self.components[v.component];
        let name = c
            .fmu
            .description()
            .variable_by_ref(v.kind, v.vr)
            .map(|x| x.name.as_str())
            .unwrap_or("?");
        format!("{}.{name}", c.name)
    }
}
