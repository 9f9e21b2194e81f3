//! The typed FMI 3.0 model description (FMI 3.0.2, Modelica Association, 2024; section 2.4):
//! the root element, the interface elements, the variables with their array dimensions and
//! the model structure. Units, log categories and the default experiment have the same
//! structure as in FMI 2.0 and reuse its types.

use serde::{Deserialize, Serialize};

use crate::model::{Category, DefaultExperiment, NamingConvention, UnitDefinition};
use crate::variable::{Initial, Variability};

use super::rules::{initial_rule3, Causality3};

/// A complete FMI 3.0 model description (`modelDescription.xml` with `fmiVersion="3.0"`).
///
/// Read one with [`ModelDescription3::from_xml`] and check it against the standard's rules
/// with [`ModelDescription3::validate`].
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ModelDescription3 {
    /// `fmiVersion`: "3.0" (or a later 3.x minor version as written).
    pub fmi_version: String,
    /// `modelName`.
    pub model_name: String,
    /// `instantiationToken`: fingerprint tying the XML to the binary (passed to every
    /// `fmi3Instantiate*`, section 2.4.1).
    pub instantiation_token: String,
    /// `description`.
    pub description: Option<String>,
    /// `author`.
    pub author: Option<String>,
    /// `version` (of the model).
    pub version: Option<String>,
    /// `copyright`.
    pub copyright: Option<String>,
    /// `license`.
    pub license: Option<String>,
    /// `generationTool`.
    pub generation_tool: Option<String>,
    /// `generationDateAndTime` (kept as written).
    pub generation_date_and_time: Option<String>,
    /// `variableNamingConvention` (absent means flat).
    pub variable_naming_convention: Option<NamingConvention>,
    /// `ModelExchange` element.
    pub model_exchange: Option<Interface3>,
    /// `CoSimulation` element.
    pub co_simulation: Option<CoSimulation3>,
    /// `ScheduledExecution` element.
    pub scheduled_execution: Option<Interface3>,
    /// `UnitDefinitions/Unit`.
    pub unit_definitions: Vec<UnitDefinition>,
    /// `TypeDefinitions/*Type`.
    pub type_definitions: Vec<TypeDefinition3>,
    /// `LogCategories/Category`.
    pub log_categories: Vec<Category>,
    /// `DefaultExperiment` (its attributes are those of FMI 2.0).
    pub default_experiment: Option<DefaultExperiment>,
    /// `ModelVariables/*`, in document order.
    pub model_variables: Vec<Variable3>,
    /// `ModelStructure`.
    pub model_structure: ModelStructure3,
}

/// The attributes every interface element has (`ModelExchange`, `ScheduledExecution`, and
/// the common part of `CoSimulation`; FMI 3.0 section 2.4.2).
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Interface3 {
    /// `modelIdentifier`: prefix-free name of the shared library (`binaries/<platform>/<id>.so`).
    pub model_identifier: String,
    /// `needsExecutionTool`.
    pub needs_execution_tool: bool,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    pub can_be_instantiated_only_once_per_process: bool,
    /// `canGetAndSetFMUState`.
    pub can_get_and_set_fmu_state: bool,
    /// `canSerializeFMUState`.
    pub can_serialize_fmu_state: bool,
    /// `providesDirectionalDerivatives`.
    pub provides_directional_derivatives: bool,
    /// `providesAdjointDerivatives`.
    pub provides_adjoint_derivatives: bool,
    /// `providesPerElementDependencies`.
    pub provides_per_element_dependencies: bool,
}

/// The `CoSimulation` element (FMI 3.0 section 4.3.1).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct CoSimulation3 {
    /// The attributes shared with the other interface types.
    pub common: Interface3,
    /// `canHandleVariableCommunicationStepSize`.
    pub can_handle_variable_communication_step_size: bool,
    /// `fixedInternalStepSize` \[s\].
    pub fixed_internal_step_size: Option<f64>,
    /// `maxOutputDerivativeOrder`.
    pub max_output_derivative_order: u32,
    /// `recommendedIntermediateInputSmoothness`.
    pub recommended_intermediate_input_smoothness: i32,
    /// `providesIntermediateUpdate`.
    pub provides_intermediate_update: bool,
    /// `mightReturnEarlyFromDoStep`.
    pub might_return_early_from_do_step: bool,
    /// `canReturnEarlyAfterIntermediateUpdate`.
    pub can_return_early_after_intermediate_update: bool,
    /// `hasEventMode`.
    pub has_event_mode: bool,
    /// `providesEvaluateDiscreteStates`.
    pub provides_evaluate_discrete_states: bool,
}

/// The variable types of FMI 3.0 (section 2.4.7): each has its own `fmi3Get*`/`fmi3Set*`
/// pair, and value references are unique across all of them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Type3 {
    /// `<Float32>`.
    Float32,
    /// `<Float64>`.
    Float64,
    /// `<Int8>`.
    Int8,
    /// `<UInt8>`.
    UInt8,
    /// `<Int16>`.
    Int16,
    /// `<UInt16>`.
    UInt16,
    /// `<Int32>`.
    Int32,
    /// `<UInt32>`.
    UInt32,
    /// `<Int64>`.
    Int64,
    /// `<UInt64>`.
    UInt64,
    /// `<Boolean>`.
    Boolean,
    /// `<String>` (start values as `<Start value=".."/>` children).
    String,
    /// `<Binary>` (start values as hexadecimal text).
    Binary,
    /// `<Enumeration>` (read and written with `fmi3GetInt64`/`fmi3SetInt64`).
    Enumeration,
    /// `<Clock>`.
    Clock,
}

impl Type3 {
    /// The element name, e.g. "Float64".
    pub fn element_name(self) -> &'static str {
        match self {
            Type3::Float32 => "Float32",
            Type3::Float64 => "Float64",
            Type3::Int8 => "Int8",
            Type3::UInt8 => "UInt8",
            Type3::Int16 => "Int16",
            Type3::UInt16 => "UInt16",
            Type3::Int32 => "Int32",
            Type3::UInt32 => "UInt32",
            Type3::Int64 => "Int64",
            Type3::UInt64 => "UInt64",
            Type3::Boolean => "Boolean",
            Type3::String => "String",
            Type3::Binary => "Binary",
            Type3::Enumeration => "Enumeration",
            Type3::Clock => "Clock",
        }
    }

    /// Every type, in the order of the standard's tables.
    pub const ALL: [Type3; 15] = [
        Type3::Float32,
        Type3::Float64,
        Type3::Int8,
        Type3::UInt8,
        Type3::Int16,
        Type3::UInt16,
        Type3::Int32,
        Type3::UInt32,
        Type3::Int64,
        Type3::UInt64,
        Type3::Boolean,
        Type3::String,
        Type3::Binary,
        Type3::Enumeration,
        Type3::Clock,
    ];

    /// Float32 or Float64.
    pub fn is_float(self) -> bool {
        matches!(self, Type3::Float32 | Type3::Float64)
    }

    /// One of the eight integer types (not Enumeration).
    pub fn is_integer(self) -> bool {
        matches!(
            self,
            Type3::Int8
                | Type3::UInt8
                | Type3::Int16
                | Type3::UInt16
                | Type3::Int32
                | Type3::UInt32
                | Type3::Int64
                | Type3::UInt64
        )
    }
}

/// One `<Dimension>` of an array variable (section 2.4.7.3): a fixed size, or the value
/// reference of a structural parameter or constant (of type UInt64) holding it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Dimension {
    /// `start`: the size of this dimension.
    Start(u64),
    /// `valueReference`: the size is the value of that variable.
    ValueReference(u32),
}

/// Start values of a variable, in row-major order for arrays (section 2.4.7.3). Integers
/// of every width are held as `i128` (exact for Int64 and UInt64 alike).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Start3 {
    /// Float32 or Float64 start values.
    Float(Vec<f64>),
    /// Integer or Enumeration start values.
    Integer(Vec<i128>),
    /// Boolean start values.
    Boolean(Vec<bool>),
    /// String start values (`<Start value=".."/>` children).
    String(Vec<String>),
    /// Binary start values (decoded from hexadecimal text, or `<Start value=".."/>`
    /// children).
    Binary(Vec<Vec<u8>>),
}

impl Start3 {
    /// How many values are given.
    pub fn len(&self) -> usize {
        match self {
            Start3::Float(v) => v.len(),
            Start3::Integer(v) => v.len(),
            Start3::Boolean(v) => v.len(),
            Start3::String(v) => v.len(),
            Start3::Binary(v) => v.len(),
        }
    }

    /// True when no value is given.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// One variable of `ModelVariables` (section 2.4.7), of any type, scalar or array.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Variable3 {
    /// The type element (`Float64`, `Int8`, ...).
    pub ty: Type3,
    /// `name`.
    pub name: String,
    /// `valueReference`: unique among all variables of the FMU.
    pub value_reference: u32,
    /// `description`.
    pub description: Option<String>,
    /// `causality` (default local).
    pub causality: Causality3,
    /// `variability` as written (None: the default, continuous for floats, discrete else).
    pub variability: Option<Variability>,
    /// `initial`.
    pub initial: Option<Initial>,
    /// `canHandleMultipleSetPerTimeInstant`.
    pub can_handle_multiple_set_per_time_instant: Option<bool>,
    /// `intermediateUpdate`.
    pub intermediate_update: bool,
    /// `previous`: value reference of the variable holding this one's previous value.
    pub previous: Option<u32>,
    /// `clocks`: value references of the clocks this variable belongs to.
    pub clocks: Vec<u32>,
    /// `declaredType`.
    pub declared_type: Option<String>,
    /// `quantity`.
    pub quantity: Option<String>,
    /// `unit` (floats only).
    pub unit: Option<String>,
    /// `displayUnit` (floats only).
    pub display_unit: Option<String>,
    /// `min`, as written (floats, integers, enumerations).
    pub min: Option<String>,
    /// `max`, as written.
    pub max: Option<String>,
    /// `nominal` (floats).
    pub nominal: Option<f64>,
    /// `derivative`: value reference of the variable this one is the derivative of.
    pub derivative: Option<u32>,
    /// `reinit` (floats, Model Exchange).
    pub reinit: bool,
    /// `mimeType` (Binary).
    pub mime_type: Option<String>,
    /// `maxSize` (Binary) \[bytes\].
    pub max_size: Option<u64>,
    /// `start` (attribute, or `<Start>` children for String and Binary).
    pub start: Option<Start3>,
    /// `<Dimension>` children: empty for a scalar.
    pub dimensions: Vec<Dimension>,
}

impl Variable3 {
    /// A scalar variable of type `ty` with everything else at its default.
    pub fn new(name: impl Into<String>, value_reference: u32, ty: Type3) -> Self {
        Variable3 {
            ty,
            name: name.into(),
            value_reference,
            description: None,
            causality: Causality3::Local,
            variability: None,
            initial: None,
            can_handle_multiple_set_per_time_instant: None,
            intermediate_update: false,
            previous: None,
            clocks: Vec::new(),
            declared_type: None,
            quantity: None,
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            nominal: None,
            derivative: None,
            reinit: false,
            mime_type: None,
            max_size: None,
            start: None,
            dimensions: Vec::new(),
        }
    }

    /// The variability in force: as written; else fixed for the three parameter
    /// causalities (the only default the causality table of section 2.4.7.4 allows them,
    /// and the one FMPy and FMI Library apply), continuous for floats and discrete for the
    /// other types (section 2.4.7.4).
    pub fn effective_variability(&self) -> Variability {
        self.variability.unwrap_or(match self.causality {
            Causality3::Parameter
            | Causality3::CalculatedParameter
            | Causality3::StructuralParameter => Variability::Fixed,
            _ if self.ty.is_float() => Variability::Continuous,
            _ => Variability::Discrete,
        })
    }

    /// The `initial` in force: as written, else the default of the table of section
    /// 2.4.7.5 for the variable's causality and variability (None for the independent
    /// variable, Clocks and forbidden combinations).
    pub fn effective_initial(&self) -> Option<Initial> {
        if self.ty == Type3::Clock {
            return None;
        }
        self.initial
            .or_else(|| initial_rule3(self.causality, self.effective_variability())?.default)
    }

    /// True when the variable has `<Dimension>` children.
    pub fn is_array(&self) -> bool {
        !self.dimensions.is_empty()
    }
}

/// A `TypeDefinitions` entry (section 2.4.6): a named type of one base type supplying
/// defaults of `quantity`, `unit`, `displayUnit`, `min`, `max`, `nominal`, and the items
/// of an enumeration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TypeDefinition3 {
    /// `name`, as referenced by `declaredType`.
    pub name: String,
    /// The base type (`Float64Type` → Float64, `EnumerationType` → Enumeration, ...).
    pub ty: Type3,
    /// `description`.
    pub description: Option<String>,
    /// `quantity`.
    pub quantity: Option<String>,
    /// `unit`.
    pub unit: Option<String>,
    /// `displayUnit`.
    pub display_unit: Option<String>,
    /// `min`, as written.
    pub min: Option<String>,
    /// `max`, as written.
    pub max: Option<String>,
    /// `nominal`.
    pub nominal: Option<f64>,
    /// `Item`s of an enumeration type: (name, value, description).
    pub items: Vec<(String, i64, Option<String>)>,
}

/// One entry of `ModelStructure` (section 2.4.8): the value reference of an unknown and,
/// when given, the value references it depends on.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Unknown3 {
    /// `valueReference`.
    pub value_reference: u32,
    /// `dependencies` (None: not given, meaning it may depend on everything).
    pub dependencies: Option<Vec<u32>>,
    /// `dependenciesKind`, as written (one per dependency).
    pub dependencies_kind: Option<Vec<String>>,
}

/// `ModelStructure` (section 2.4.8).
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct ModelStructure3 {
    /// `Output`.
    pub outputs: Vec<Unknown3>,
    /// `ContinuousStateDerivative`.
    pub continuous_state_derivatives: Vec<Unknown3>,
    /// `ClockedState`.
    pub clocked_states: Vec<Unknown3>,
    /// `InitialUnknown`.
    pub initial_unknowns: Vec<Unknown3>,
    /// `EventIndicator`.
    pub event_indicators: Vec<Unknown3>,
}

impl ModelDescription3 {
    /// The variable called `name` (linear search).
    pub fn variable(&self, name: &str) -> Option<&Variable3> {
        self.model_variables.iter().find(|v| v.name == name)
    }

    /// The variable with value reference `vr` (linear search).
    pub fn variable_by_ref(&self, vr: u32) -> Option<&Variable3> {
        self.model_variables
            .iter()
            .find(|v| v.value_reference == vr)
    }

    /// The size of every dimension of `var`, resolving `valueReference` dimensions to the
    /// start value of the structural parameter or constant they name; `None` when a
    /// dimension cannot be resolved (see [`ModelDescription3::validate`] for why).
    pub fn shape(&self, var: &Variable3) -> Option<Vec<u64>> {
        var.dimensions
            .iter()
            .map(|d| match *d {
                Dimension::Start(n) => Some(n),
                Dimension::ValueReference(vr) => match &self.variable_by_ref(vr)?.start {
                    Some(Start3::Integer(v)) if v.len() == 1 => u64::try_from(v[0]).ok(),
                    _ => None,
                },
            })
            .collect()
    }

    /// The unit of a float variable: its own, else its declared type's.
    pub fn effective_unit<'a>(&'a self, var: &'a Variable3) -> Option<&'a str> {
        var.unit.as_deref().or_else(|| {
            let t = var.declared_type.as_deref()?;
            self.type_definitions
                .iter()
                .find(|d| d.name == t)?
                .unit
                .as_deref()
        })
    }
}
