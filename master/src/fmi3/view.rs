//! The scalar view of an FMI 3.0 model description: what the rest of the master (systems,
//! connections, stepping, recording) sees of an FMI 3.0 FMU (docs/design.md section 7.1).
//!
//! Every scalar variable becomes one FMI 2.0-style [`ScalarVariable`]; every element of an
//! array variable becomes one too, named `name[i]`, `name[i,j]`, ... (1-based indices, the
//! elements in row-major order, FMI 3.0 section 2.4.7.3), which are exactly the structured
//! names the FMI 2.0 units give their scalars. The 15 types of FMI 3.0 fold onto the four
//! value kinds of the master:
//!
//! | FMI 3.0 type | kind | how values are carried |
//! |---|---|---|
//! | Float64, Float32 | Real | `f64` (a Float32 widened exactly, narrowed by rounding) |
//! | Int8, UInt8, Int16, UInt16, Int32, Enumeration | Integer | `i32`, range-checked when set |
//! | Boolean | Boolean | `bool` |
//! | String | String | the text |
//! | UInt32, Int64, UInt64 | String | decimal text (exact for every value) |
//! | Binary | String | lowercase hexadecimal text of the bytes |
//!
//! View value references are dense per kind (0, 1, 2, ...); [`Element`] maps each back to
//! the FMI 3.0 value reference, type and element index.

use super::values::Held;
use crate::kinds::kind_index;
use model_description::fmi3::{Causality3, ModelDescription3, Type3, Variable3};
use model_description::{
    Causality, CoSimulation, IntegerAttributes, ModelDescription, RealAttributes, ScalarVariable,
    ValueKind, VariableKind,
};

/// Where one view variable lives in the FMI 3.0 FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Element {
    /// The FMI 3.0 value reference of the (scalar or array) variable.
    pub vr: u32,
    /// Its FMI 3.0 type.
    pub ty: Type3,
    /// Position of this element in the variable's values (0 for a scalar).
    pub index: usize,
    /// Number of values of the variable (1 for a scalar).
    pub len: usize,
    /// Index of the variable in [`View::variables`].
    pub variable: usize,
}

/// One FMI 3.0 variable as the importer carries it: its value reference, type, size and
/// start values (the values the master holds for inputs and parameters until it sets them).
#[derive(Debug, Clone, PartialEq)]
pub struct Carried {
    /// The variable's value reference.
    pub vr: u32,
    /// Its type.
    pub ty: Type3,
    /// Number of values (product of its dimensions; 1 for a scalar).
    pub len: usize,
    /// `component`-less name, for messages.
    pub name: String,
    /// Start values, one per element (None: the variable has no start value).
    pub start: Option<Held>,
    /// True for a structural parameter: fixed at its start value by this master.
    pub structural: bool,
    /// True for an input or a (non-structural) parameter: the values the master sets.
    pub settable: bool,
}

/// The FMI 3.0 description of an FMU with its scalar view.
#[derive(Debug, Clone)]
pub struct View {
    /// The FMI 3.0 description, as read and checked.
    pub description: ModelDescription3,
    /// The variables of the description, in document order.
    pub variables: Vec<Carried>,
    /// For each of the four value kinds (Real, Integer, Boolean, String), the element each
    /// view value reference stands for.
    pub elements: [Vec<Element>; 4],
}

/// The value kind an FMI 3.0 type is carried as (see the table of the module).
pub fn kind_of(ty: Type3) -> ValueKind {
    match ty {
        Type3::Float32 | Type3::Float64 => ValueKind::Real,
        Type3::Int8
        | Type3::UInt8
        | Type3::Int16
        | Type3::UInt16
        | Type3::Int32
        | Type3::Enumeration => ValueKind::Integer,
        Type3::Boolean | Type3::Clock => ValueKind::Boolean,
        Type3::UInt32 | Type3::Int64 | Type3::UInt64 | Type3::String | Type3::Binary => {
            ValueKind::String
        }
    }
}

/// The start value of element `k` of a variable of type `ty` as a view variable kind
/// (None where there is no start, or an Enumeration start beyond 32 bits).
fn start_kind(ty: Type3, start: Option<&Held>, k: usize) -> VariableKind {
    match kind_of(ty) {
        ValueKind::Real => VariableKind::Real(RealAttributes {
            start: start.and_then(|h| h.real(k).ok()),
            ..Default::default()
        }),
        ValueKind::Integer => VariableKind::Integer(IntegerAttributes {
            start: start.and_then(|h| h.integer(k).ok()),
            ..Default::default()
        }),
        ValueKind::Boolean => VariableKind::Boolean {
            declared_type: None,
            start: start.and_then(|h| h.boolean(k).ok()),
        },
        ValueKind::String => VariableKind::String {
            declared_type: None,
            start: start.and_then(|h| {
                let mut text = String::new();
                h.text(k, &mut text).ok().map(|()| text)
            }),
        },
    }
}

/// The names of the elements of an array of `shape`, row-major: `x[1,1]`, `x[1,2]`, ...
pub fn element_names(name: &str, shape: &[u64]) -> Vec<String> {
    let total: u64 = shape.iter().product();
    let mut out = Vec::with_capacity(total as usize);
    let mut idx = vec![1u64; shape.len()];
    for _ in 0..total {
        let text: Vec<String> = idx.iter().map(u64::to_string).collect();
        out.push(format!("{name}[{}]", text.join(",")));
        for d in (0..shape.len()).rev() {
            idx[d] += 1;
            if idx[d] <= shape[d] {
                break;
            }
            idx[d] = 1;
        }
    }
    out
}

/// Most elements an imported FMU may have in all (a hostile description cannot make the
/// importer allocate more).
pub const MAX_ELEMENTS: u64 = 50_000_000;

/// Why an FMI 3.0 description cannot be imported by this master (beyond the rules of the
/// standard, which [`ModelDescription3::validate`] checks first).
pub fn unsupported(md: &ModelDescription3) -> Option<String> {
    if md.co_simulation.is_none() {
        return Some(if md.scheduled_execution.is_some() {
            "the FMU offers only Scheduled Execution (ScheduledExecution element): scheduled \
             execution is not supported by this master, which imports Co-Simulation FMUs"
                .into()
        } else {
            "the FMU has no CoSimulation element (Model Exchange only): this master imports \
             Co-Simulation FMUs"
                .into()
        });
    }
    if let Some(c) = md.model_variables.iter().find(|v| v.ty == Type3::Clock) {
        return Some(format!(
            "the FMU declares the Clock variable `{}`: clocks (and the event mode they need) \
             are not supported by this master",
            c.name
        ));
    }
    if let Some(v) = md.model_variables.iter().find(|v| !v.clocks.is_empty()) {
        return Some(format!(
            "variable `{}` belongs to the clocks of valueReference {}: clocked variables are not \
             supported by this master",
            v.name,
            v.clocks
                .iter()
                .map(u32::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    None
}

fn view_causality(c: Causality3) -> Causality {
    match c {
        Causality3::Parameter | Causality3::StructuralParameter => Causality::Parameter,
        Causality3::CalculatedParameter => Causality::CalculatedParameter,
        Causality3::Input => Causality::Input,
        Causality3::Output => Causality::Output,
        Causality3::Local => Causality::Local,
        Causality3::Independent => Causality::Independent,
    }
}

impl Carried {
    /// The values the master holds for this variable before it sets any: its start values,
    /// else zeros (false, empty texts).
    pub fn initial(&self) -> Held {
        self.start
            .clone()
            .unwrap_or_else(|| Held::zeros(self.ty, self.len))
    }
}

impl View {
    /// The scalar view of a checked FMI 3.0 description: the FMI 2.0-shaped description the
    /// master works with, and the map back to the FMI 3.0 variables.
    pub fn new(md: ModelDescription3) -> Result<(ModelDescription, View), String> {
        if let Some(why) = unsupported(&md) {
            return Err(why);
        }
        let cs = md.co_simulation.as_ref().expect("checked by unsupported()");
        let mut view = ModelDescription {
            fmi_version: md.fmi_version.clone(),
            model_name: md.model_name.clone(),
            guid: md.instantiation_token.clone(),
            description: md.description.clone(),
            author: md.author.clone(),
            version: md.version.clone(),
            generation_tool: md.generation_tool.clone(),
            variable_naming_convention: md.variable_naming_convention,
            co_simulation: Some(CoSimulation {
                model_identifier: cs.common.model_identifier.clone(),
                needs_execution_tool: cs.common.needs_execution_tool,
                can_handle_variable_communication_step_size: cs
                    .can_handle_variable_communication_step_size,
                can_be_instantiated_only_once_per_process: cs
                    .common
                    .can_be_instantiated_only_once_per_process,
                can_get_and_set_fmu_state: cs.common.can_get_and_set_fmu_state,
                can_serialize_fmu_state: cs.common.can_serialize_fmu_state,
                max_output_derivative_order: cs.max_output_derivative_order,
                ..Default::default()
            }),
            unit_definitions: md.unit_definitions.clone(),
            log_categories: md.log_categories.clone(),
            default_experiment: md.default_experiment.clone(),
            ..Default::default()
        };
        let mut elements: [Vec<Element>; 4] = Default::default();
        let mut variables = Vec::with_capacity(md.model_variables.len());
        let mut total = 0u64;
        for (i, v) in md.model_variables.iter().enumerate() {
            let shape = md.shape(v).ok_or_else(|| {
                format!(
                    "variable `{}`: an array dimension cannot be resolved",
                    v.name
                )
            })?;
            let len: u64 = shape.iter().product();
            total = total.saturating_add(len);
            if total > MAX_ELEMENTS {
                return Err(format!(
                    "variable `{}`: the arrays have more than {MAX_ELEMENTS} elements in all",
                    v.name
                ));
            }
            let names = if v.is_array() {
                element_names(&v.name, &shape)
            } else {
                vec![v.name.clone()]
            };
            let start = v
                .start
                .as_ref()
                .map(|s| Held::from_start(v.ty, Some(s), len as usize))
                .transpose()
                .map_err(|why| format!("variable `{}`: start values: {why}", v.name))?;
            let slot = kind_index(kind_of(v.ty));
            for (k, name) in names.into_iter().enumerate() {
                let mut kind = start_kind(v.ty, start.as_ref(), k);
                if let VariableKind::Real(a) = &mut kind {
                    a.unit = md.effective_unit(v).map(str::to_string);
                }
                let vr = elements[slot].len() as u32;
                elements[slot].push(Element {
                    vr: v.value_reference,
                    ty: v.ty,
                    index: k,
                    len: len as usize,
                    variable: i,
                });
                view.model_variables.push(ScalarVariable {
                    name,
                    value_reference: vr,
                    description: v.description.clone(),
                    causality: view_causality(v.causality),
                    variability: v.effective_variability(),
                    initial: v.initial,
                    can_handle_multiple_set_per_time_instant: None,
                    kind,
                });
            }
            variables.push(carried(v, len as usize, start));
        }
        Ok((
            view,
            View {
                description: md,
                variables,
                elements,
            },
        ))
    }

    /// The FMI 3.0 variable a view variable of `kind` and view value reference `vr` is an
    /// element of.
    pub fn element(&self, kind: ValueKind, vr: u32) -> Option<&Element> {
        self.elements[kind_index(kind)].get(vr as usize)
    }

    /// True when the view variable `name` is (an element of) a structural parameter.
    pub fn is_structural(&self, view: &ModelDescription, name: &str) -> bool {
        view.variable(name)
            .and_then(|v| self.element(v.value_kind(), v.value_reference))
            .is_some_and(|e| self.variables[e.variable].structural)
    }
}

fn carried(v: &Variable3, len: usize, start: Option<Held>) -> Carried {
    Carried {
        vr: v.value_reference,
        ty: v.ty,
        len,
        name: v.name.clone(),
        start,
        structural: v.causality == Causality3::StructuralParameter,
        settable: matches!(v.causality, Causality3::Input | Causality3::Parameter),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn element_names_are_row_major_and_one_based() {
        assert_eq!(
            element_names("F", &[2, 3]),
            ["F[1,1]", "F[1,2]", "F[1,3]", "F[2,1]", "F[2,2]", "F[2,3]"]
        );
        assert_eq!(element_names("u", &[2]), ["u[1]", "u[2]"]);
        assert!(element_names("e", &[0, 4]).is_empty());
    }
}
