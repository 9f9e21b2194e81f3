//! The checks of a system's connections, connectors and parameter values against its
//! components' model descriptions (docs/design.md section 7): what [`super::System`] resolves
//! into links and settings once its FMUs are imported, and what `master pack` checks before
//! it writes an archive, with the descriptions alone (no binary is loaded).

use super::{Link, Setting, SystemError, VarRef};
use crate::fmi3::view::View;
use crate::kinds::{kind_name, typed_value};
use crate::ssp::{self, Connection, ConnectorKind, ConnectorType, SystemStructure, Value};
use crate::{arrays, units};
use model_description::xml_writer::causality_str;
use model_description::{Causality, ModelDescription, ScalarVariable, ValueKind};
use std::collections::HashMap;
use std::path::Path;

/// The scalars a connector stands for: one variable, or the elements of an array.
type Elements = Vec<(ScalarVariable, VarRef)>;

/// Whether an SSD connector type declares the base type `k` (Enumeration counts as Integer).
fn connector_kind_matches(ty: &ConnectorType, k: ValueKind) -> bool {
    matches!(
        (ty, k),
        (ConnectorType::Real { .. }, ValueKind::Real)
            | (
                ConnectorType::Integer | ConnectorType::Enumeration,
                ValueKind::Integer
            )
            | (ConnectorType::Boolean, ValueKind::Boolean)
            | (ConnectorType::String, ValueKind::String)
    )
}

/// What the checks know of one component.
#[derive(Clone, Copy)]
pub(crate) struct Part<'a> {
    /// Instance name (`ssd:Component/@name`).
    pub name: &'a str,
    /// Its model description (for an FMI 3.0 FMU its scalar view, [`crate::fmi3::view`]).
    pub description: &'a ModelDescription,
    /// The FMI 3.0 view, which knows the structural parameters.
    pub view: Option<&'a View>,
    /// The `.fmu` archive, for the messages.
    pub archive: &'a Path,
}

/// The components of one system file, in file order, and what checking its connections and
/// parameter bindings resolves.
pub(crate) struct Wiring<'a> {
    file: &'a Path,
    parts: Vec<Part<'a>>,
    links: Vec<Link>,
    settings: Vec<Setting>,
}

impl<'a> Wiring<'a> {
    /// The components `parts` of the system file `file` (named in the errors).
    pub(crate) fn new(file: &'a Path, parts: Vec<Part<'a>>) -> Self {
        Wiring {
            file,
            parts,
            links: Vec::new(),
            settings: Vec::new(),
        }
    }

    /// Checks the SSD connectors, the connections and the parameter bindings of `s` (whose
    /// components are `self`'s, in order); returns the links and the settings.
    pub(crate) fn wire(
        mut self,
        s: &SystemStructure,
    ) -> Result<(Vec<Link>, Vec<Setting>), SystemError> {
        self.check_connectors(s)?;
        self.resolve_connections(s)?;
        self.resolve_parameters(s)?;
        Ok((self.links, self.settings))
    }

    /// Index of the component called `name`.
    fn index(&self, name: &str) -> Option<usize> {
        self.parts.iter().position(|c| c.name == name)
    }

    fn md(&self, k: usize) -> &ModelDescription {
        self.parts[k].description
    }

    /// The variable `variable` of component `k`, or an UnknownVariable error.
    fn variable(
        &self,
        k: usize,
        variable: &str,
        line: usize,
        context: &str,
    ) -> Result<(&ScalarVariable, VarRef), SystemError> {
        let c = &self.parts[k];
        let v = c
            .description
            .variable(variable)
            .ok_or_else(|| SystemError::UnknownVariable {
                file: self.file.to_path_buf(),
                line,
                context: context.to_string(),
                component: c.name.to_string(),
                fmu: c.archive.to_path_buf(),
                variable: variable.to_string(),
            })?;
        Ok((
            v,
            VarRef {
                component: k,
                kind: v.value_kind(),
                vr: v.value_reference,
            },
        ))
    }

    /// The variable `name` of component `k`, or the elements of the array `name`
    /// ([`crate::arrays`]) with its shape (empty for a scalar); an UnknownVariable error when
    /// it is neither.
    fn elements(
        &self,
        k: usize,
        name: &str,
        line: usize,
        context: &str,
    ) -> Result<(Elements, Vec<u64>), SystemError> {
        let missing = match self.variable(k, name, line, context) {
            Ok((v, r)) => return Ok((vec![(v.clone(), r)], Vec::new())),
            Err(e) => e,
        };
        let md = self.md(k);
        let (idx, shape) = arrays::array_elements(md, name).ok_or(missing)?;
        let els = idx
            .into_iter()
            .map(|i| {
                let v = &md.model_variables[i];
                let r = VarRef {
                    component: k,
                    kind: v.value_kind(),
                    vr: v.value_reference,
                };
                (v.clone(), r)
            })
            .collect();
        Ok((els, shape))
    }

    fn check_connectors(&self, s: &SystemStructure) -> Result<(), SystemError> {
        for (k, c) in s.system.components.iter().enumerate() {
            for con in &c.connectors {
                let context = format!("connector `{}.{}`", c.name, con.name);
                let (els, _) = self.elements(k, &con.name, con.line, &context)?;
                for (v, _) in &els {
                    let expected = match con.kind {
                        ConnectorKind::Input => {
                            Some((Causality::Input, "the SSD declares an input connector"))
                        }
                        ConnectorKind::Output => {
                            Some((Causality::Output, "the SSD declares an output connector"))
                        }
                        ConnectorKind::Parameter => Some((
                            Causality::Parameter,
                            "the SSD declares a parameter connector",
                        )),
                        ConnectorKind::CalculatedParameter => Some((
                            Causality::CalculatedParameter,
                            "the SSD declares a calculatedParameter connector",
                        )),
                        ConnectorKind::Inout | ConnectorKind::Unspecified => None,
                    };
                    if let Some((_, why)) = expected.filter(|(want, _)| *want != v.causality) {
                        return Err(SystemError::Causality {
                            file: self.file.to_path_buf(),
                            line: con.line,
                            connection: context,
                            variable: format!("{}.{}", c.name, v.name),
                            causality: v.causality,
                            expected: why,
                        });
                    }
                    if let Some(ty) = &con.ty {
                        if !connector_kind_matches(ty, v.value_kind()) {
                            return Err(SystemError::TypeMismatch {
                                file: self.file.to_path_buf(),
                                line: con.line,
                                context,
                                start: format!("{}.{} (SSD connector)", c.name, con.name),
                                start_type: ty.name(),
                                end: format!("{}.{} (FMU variable)", c.name, v.name),
                                end_type: kind_name(v.value_kind()),
                            });
                        }
                        if let ConnectorType::Real { unit } = ty {
                            let md = self.md(k);
                            units::same_unit(md, unit.as_deref(), md, md.effective_unit(v))
                                .map_err(|why| SystemError::UnitMismatch {
                                    file: self.file.to_path_buf(),
                                    line: con.line,
                                    context: context.clone(),
                                    start: format!("{}.{} (SSD connector)", c.name, con.name),
                                    end: format!("{}.{} (FMU variable)", c.name, v.name),
                                    why,
                                })?;
                        }
                    }
                }
            }
        }
        Ok(())
    }

    fn element(&self, name: &str, line: usize, context: &str) -> Result<usize, SystemError> {
        self.index(name)
            .ok_or_else(|| SystemError::UnknownComponent {
                file: self.file.to_path_buf(),
                line,
                context: context.into(),
                component: name.into(),
            })
    }

    fn resolve_connections(&mut self, s: &SystemStructure) -> Result<(), SystemError> {
        let mut fed: HashMap<VarRef, String> = HashMap::new();
        let system_values: HashMap<&str, &ssp::ParameterValue> = s
            .system
            .parameters
            .iter()
            .map(|p| (p.name.as_str(), p))
            .collect();
        for c in &s.system.connections {
            let text = format!("connection {}", c.describe());
            let line = c.line;
            let Some(end_el) = &c.end_element else {
                // Ends at a system output: only the start is checked.
                if let Some(se) = &c.start_element {
                    let k = self.element(se, line, &text)?;
                    self.variable(k, &c.start_connector, line, &text)?;
                }
                continue;
            };
            let ke = self.element(end_el, line, &text)?;
            let (ends, end_shape) = self.elements(ke, &c.end_connector, line, &text)?;
            let starts = match &c.start_element {
                Some(se) => {
                    let ks = self.element(se, line, &text)?;
                    let (starts, start_shape) =
                        self.elements(ks, &c.start_connector, line, &text)?;
                    if start_shape != end_shape || starts.len() != ends.len() {
                        return Err(SystemError::ShapeMismatch {
                            file: self.file.to_path_buf(),
                            line,
                            connection: c.describe(),
                            start: format!("{se}.{}", c.start_connector),
                            start_shape: arrays::shape_text(&start_shape),
                            end: format!("{end_el}.{}", c.end_connector),
                            end_shape: arrays::shape_text(&end_shape),
                        });
                    }
                    Some((ks, se, starts))
                }
                None => None,
            };
            for (n, (ve, to)) in ends.iter().enumerate() {
                let describe = if end_shape.is_empty() {
                    c.describe()
                } else {
                    format!("{} (element {end_el}.{})", c.describe(), ve.name)
                };
                if ve.causality != Causality::Input {
                    return Err(SystemError::Causality {
                        file: self.file.to_path_buf(),
                        line,
                        connection: describe,
                        variable: format!("{end_el}.{}", ve.name),
                        causality: ve.causality,
                        expected: "the end of a connection must be an input",
                    });
                }
                if let Some(first) = fed.insert(*to, describe.clone()) {
                    return Err(SystemError::DoubleInput {
                        file: self.file.to_path_buf(),
                        line,
                        connection: describe,
                        variable: format!("{end_el}.{}", ve.name),
                        first,
                    });
                }
                match &starts {
                    Some((ks, se, starts)) => {
                        let (vs, from) = &starts[n];
                        if vs.causality != Causality::Output {
                            return Err(SystemError::Causality {
                                file: self.file.to_path_buf(),
                                line,
                                connection: describe,
                                variable: format!("{se}.{}", vs.name),
                                causality: vs.causality,
                                expected: "the start of a connection must be an output (or a \
                                           system input)",
                            });
                        }
                        self.check_pair(c, *ks, vs, ke, ve)?;
                        self.links.push(Link {
                            from: *from,
                            to: *to,
                            text: describe,
                        });
                    }
                    None => self.system_input(s, c, &system_values, ke, ve, *to)?,
                }
            }
        }
        Ok(())
    }

    /// A connection from a system connector: its value (a system-level parameter binding of
    /// that name) becomes a setting of the input.
    fn system_input(
        &mut self,
        s: &SystemStructure,
        c: &Connection,
        values: &HashMap<&str, &ssp::ParameterValue>,
        ke: usize,
        ve: &ScalarVariable,
        to: VarRef,
    ) -> Result<(), SystemError> {
        let con = s
            .system
            .connectors
            .iter()
            .find(|k| k.name == c.start_connector)
            .ok_or_else(|| SystemError::UnknownComponent {
                file: self.file.to_path_buf(),
                line: c.line,
                context: format!("connection {}", c.describe()),
                component: format!("(system connector `{}`)", c.start_connector),
            })?;
        if !matches!(
            con.kind,
            ConnectorKind::Input | ConnectorKind::Parameter | ConnectorKind::Inout
        ) {
            return Err(SystemError::Causality {
                file: self.file.to_path_buf(),
                line: c.line,
                connection: c.describe(),
                variable: con.name.clone(),
                causality: Causality::Output,
                expected:
                    "a system connector that starts a connection must be an input or a parameter",
            });
        }
        if let Some(ty) = &con.ty {
            if !connector_kind_matches(ty, ve.value_kind()) {
                return Err(SystemError::TypeMismatch {
                    file: self.file.to_path_buf(),
                    line: c.line,
                    context: format!("connection {}", c.describe()),
                    start: con.name.clone(),
                    start_type: ty.name(),
                    end: format!("{}.{}", self.parts[ke].name, ve.name),
                    end_type: kind_name(ve.value_kind()),
                });
            }
        }
        if let Some(p) = values.get(con.name.as_str()) {
            let name = format!("{}.{}", self.parts[ke].name, ve.name);
            let value = typed_value(ve, &p.value).map_err(|why| SystemError::Parameter {
                origin: p.origin.clone(),
                name: name.clone(),
                why,
            })?;
            self.settings.push(Setting {
                var: to,
                name,
                value,
                origin: p.origin.clone(),
            });
        }
        Ok(())
    }

    fn check_pair(
        &self,
        c: &Connection,
        ks: usize,
        vs: &ScalarVariable,
        ke: usize,
        ve: &ScalarVariable,
    ) -> Result<(), SystemError> {
        let start = format!("{}.{}", self.parts[ks].name, vs.name);
        let end = format!("{}.{}", self.parts[ke].name, ve.name);
        let context = format!("connection {}", c.describe());
        if vs.value_kind() != ve.value_kind() {
            return Err(SystemError::TypeMismatch {
                file: self.file.to_path_buf(),
                line: c.line,
                context,
                start,
                start_type: vs.kind.element_name(),
                end,
                end_type: ve.kind.element_name(),
            });
        }
        if vs.value_kind() == ValueKind::Real {
            let (ms, me) = (self.md(ks), self.md(ke));
            units::same_unit(ms, ms.effective_unit(vs), me, me.effective_unit(ve)).map_err(
                |why| SystemError::UnitMismatch {
                    file: self.file.to_path_buf(),
                    line: c.line,
                    context,
                    start,
                    end,
                    why,
                },
            )?;
        }
        Ok(())
    }

    fn resolve_parameters(&mut self, s: &SystemStructure) -> Result<(), SystemError> {
        for (k, c) in s.system.components.iter().enumerate() {
            for p in &c.parameters {
                let setting = self.setting(k, &p.name, &p.value, &p.origin)?;
                self.settings.push(setting);
            }
        }
        let connectors: Vec<&str> = s
            .system
            .connectors
            .iter()
            .map(|c| c.name.as_str())
            .collect();
        for p in &s.system.parameters {
            if connectors.contains(&p.name.as_str()) {
                continue; // a system connector's value, applied through its connections
            }
            let (k, var) = self.split_name(&p.name).ok_or_else(|| SystemError::Parameter { origin: p.origin.clone(), name: p.name.clone(), why: "a system-level parameter must be named `component.variable` after an existing component".into() })?;
            let setting = self.setting(k, var, &p.value, &p.origin)?;
            self.settings.push(setting);
        }
        Ok(())
    }

    /// Splits `component.variable` at the first dot after which the rest is a variable of
    /// that component (variable names may contain dots themselves).
    pub(crate) fn split_name<'n>(&self, name: &'n str) -> Option<(usize, &'n str)> {
        name.match_indices('.').find_map(|(i, _)| {
            let k = self.index(&name[..i])?;
            Some((k, &name[i + 1..]))
        })
    }

    /// A setting of variable `variable` of component `k` to `value` (converted to its type).
    pub(crate) fn setting(
        &self,
        k: usize,
        variable: &str,
        value: &Value,
        origin: &str,
    ) -> Result<Setting, SystemError> {
        let c = &self.parts[k];
        let name = format!("{}.{variable}", c.name);
        let v = c
            .description
            .variable(variable)
            .ok_or_else(|| SystemError::Parameter {
                origin: origin.into(),
                name: name.clone(),
                why: format!(
                    "component `{}` ({}) has no such variable",
                    c.name,
                    c.archive.display()
                ),
            })?;
        if c.view
            .is_some_and(|w| w.is_structural(c.description, variable))
        {
            return Err(SystemError::Parameter {
                origin: origin.into(),
                name,
                why: "it is a structural parameter of an FMI 3.0 FMU (it sizes arrays); this \
                      master keeps structural parameters at their start values"
                    .into(),
            });
        }
        if !matches!(v.causality, Causality::Parameter | Causality::Input) {
            return Err(SystemError::Parameter {
                origin: origin.into(),
                name,
                why: format!(
                    "the variable has causality {}; only parameters and inputs can be set",
                    causality_str(v.causality)
                ),
            });
        }
        let value = typed_value(v, value).map_err(|why| SystemError::Parameter {
            origin: origin.into(),
            name: name.clone(),
            why,
        })?;
        Ok(Setting {
            var: VarRef {
                component: k,
                kind: v.value_kind(),
                vr: v.value_reference,
            },
            name,
            value,
            origin: origin.into(),
        })
    }
}
