//! The root element `fmiModelDescription` and everything but the variables and the model
//! structure (FMI 2.0.4, sections 2.2.1 to 2.2.6, 3.3, 4.3.1).

use serde::{Deserialize, Serialize};

use crate::structure::ModelStructure;
use crate::variable::{Causality, ScalarVariable, ValueKind, VariableKind};

/// A complete FMI 2.0 model description (`modelDescription.xml`, FMI 2.0.4 section 2.2).
///
/// Read one with [`ModelDescription::from_xml`], write with [`ModelDescription::to_xml`] and
/// check it against the standard's rules with [`ModelDescription::validate`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelDescription {
    /// `fmiVersion`, "2.0" for every FMI 2.0.x file.
    pub fmi_version: String,
    /// `modelName`.
    pub model_name: String,
    /// `guid`: fingerprint tying the XML to the binary (checked by `fmi2Instantiate`).
    pub guid: String,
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
    /// `generationDateAndTime` (xs:dateTime, kept as written).
    pub generation_date_and_time: Option<String>,
    /// `variableNamingConvention` (absent means flat).
    pub variable_naming_convention: Option<NamingConvention>,
    /// `numberOfEventIndicators`.
    pub number_of_event_indicators: Option<u32>,
    /// `ModelExchange` element: the FMU can be used for Model Exchange.
    pub model_exchange: Option<ModelExchange>,
    /// `CoSimulation` element: the FMU can be used for Co-Simulation.
    pub co_simulation: Option<CoSimulation>,
    /// `UnitDefinitions/Unit`.
    pub unit_definitions: Vec<UnitDefinition>,
    /// `TypeDefinitions/SimpleType`.
    pub type_definitions: Vec<SimpleType>,
    /// `LogCategories/Category`.
    pub log_categories: Vec<Category>,
    /// `DefaultExperiment`.
    pub default_experiment: Option<DefaultExperiment>,
    /// `ModelVariables/ScalarVariable`, in document order (ModelStructure indices are 1-based
    /// positions in this list).
    pub model_variables: Vec<ScalarVariable>,
    /// `ModelStructure`.
    pub model_structure: ModelStructure,
}

impl Default for ModelDescription {
    /// An empty FMI 2.0 description (`fmiVersion="2.0"`, everything else empty).
    fn default() -> Self {
        ModelDescription {
            fmi_version: "2.0".to_string(),
            model_name: String::new(),
            guid: String::new(),
            description: None,
            author: None,
            version: None,
            copyright: None,
            license: None,
            generation_tool: None,
            generation_date_and_time: None,
            variable_naming_convention: None,
            number_of_event_indicators: None,
            model_exchange: None,
            co_simulation: None,
            unit_definitions: Vec::new(),
            type_definitions: Vec::new(),
            log_categories: Vec::new(),
            default_experiment: None,
            model_variables: Vec::new(),
            model_structure: ModelStructure::default(),
        }
    }
}

/// `variableNamingConvention` (FMI 2.0.4 section 2.2.9).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum NamingConvention {
    /// Any non-empty name (the default).
    #[default]
    Flat,
    /// Names follow the grammar of section 2.2.9 (`a.b[1,2]`, `der(x)`, `'quoted name'`).
    Structured,
}

/// The `CoSimulation` element (FMI 2.0.4 section 4.3.1).
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct CoSimulation {
    /// `modelIdentifier`: prefix of the C functions and name of the shared library.
    pub model_identifier: String,
    /// `needsExecutionTool`.
    pub needs_execution_tool: bool,
    /// `canHandleVariableCommunicationStepSize`.
    pub can_handle_variable_communication_step_size: bool,
    /// `canInterpolateInputs`.
    pub can_interpolate_inputs: bool,
    /// `maxOutputDerivativeOrder`.
    pub max_output_derivative_order: u32,
    /// `canRunAsynchronuously` (the standard's spelling).
    pub can_run_asynchronuously: bool,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    pub can_be_instantiated_only_once_per_process: bool,
    /// `canNotUseMemoryManagementFunctions`.
    pub can_not_use_memory_management_functions: bool,
    /// `canGetAndSetFMUstate`.
    pub can_get_and_set_fmu_state: bool,
    /// `canSerializeFMUstate`.
    pub can_serialize_fmu_state: bool,
    /// `providesDirectionalDerivative`.
    pub provides_directional_derivative: bool,
    /// `SourceFiles/File@name`.
    pub source_files: Vec<String>,
}

/// The `ModelExchange` element (FMI 2.0.4 section 3.3.1).
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct ModelExchange {
    /// `modelIdentifier`.
    pub model_identifier: String,
    /// `needsExecutionTool`.
    pub needs_execution_tool: bool,
    /// `completedIntegratorStepNotNeeded`.
    pub completed_integrator_step_not_needed: bool,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    pub can_be_instantiated_only_once_per_process: bool,
    /// `canNotUseMemoryManagementFunctions`.
    pub can_not_use_memory_management_functions: bool,
    /// `canGetAndSetFMUstate`.
    pub can_get_and_set_fmu_state: bool,
    /// `canSerializeFMUstate`.
    pub can_serialize_fmu_state: bool,
    /// `providesDirectionalDerivative`.
    pub provides_directional_derivative: bool,
    /// `SourceFiles/File@name`.
    pub source_files: Vec<String>,
}

/// `UnitDefinitions/Unit` (FMI 2.0.4 section 2.2.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UnitDefinition {
    /// `name`, as referenced by `unit` attributes, e.g. "N.m".
    pub name: String,
    /// `BaseUnit`: the unit in SI base units.
    pub base_unit: Option<BaseUnit>,
    /// `DisplayUnit` elements.
    pub display_units: Vec<DisplayUnit>,
}

/// `Unit/BaseUnit`: `value_SI = factor * value_unit + offset`, with the SI unit
/// kg^kg m^m s^s A^a K^k mol^mol cd^cd rad^rad (FMI 2.0.4 section 2.2.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BaseUnit {
    /// Exponent of kilogram (`kg`).
    pub kg: i32,
    /// Exponent of metre (`m`).
    pub m: i32,
    /// Exponent of second (`s`).
    pub s: i32,
    /// Exponent of ampere (`A`).
    pub a: i32,
    /// Exponent of kelvin (`K`).
    pub k: i32,
    /// Exponent of mole (`mol`).
    pub mol: i32,
    /// Exponent of candela (`cd`).
    pub cd: i32,
    /// Exponent of radian (`rad`).
    pub rad: i32,
    /// `factor` (default 1).
    pub factor: f64,
    /// `offset` (default 0), in SI units.
    pub offset: f64,
}

impl Default for BaseUnit {
    /// The dimensionless unit "1": all exponents zero, factor 1, offset 0.
    fn default() -> Self {
        BaseUnit {
            kg: 0,
            m: 0,
            s: 0,
            a: 0,
            k: 0,
            mol: 0,
            cd: 0,
            rad: 0,
            factor: 1.0,
            offset: 0.0,
        }
    }
}

/// `Unit/DisplayUnit`: `value_display = factor * value_unit + offset` (FMI 2.0.4 section 2.2.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DisplayUnit {
    /// `name`, e.g. "deg".
    pub name: String,
    /// `factor` (default 1).
    pub factor: f64,
    /// `offset` (default 0), in the display unit.
    pub offset: f64,
}

impl DisplayUnit {
    /// A display unit with factor 1 and offset 0.
    pub fn new(name: impl Into<String>) -> Self {
        DisplayUnit {
            name: name.into(),
            factor: 1.0,
            offset: 0.0,
        }
    }
}

/// `TypeDefinitions/SimpleType` (FMI 2.0.4 section 2.2.3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimpleType {
    /// `name`, as referenced by `declaredType`.
    pub name: String,
    /// `description`.
    pub description: Option<String>,
    /// The type element and its defaults.
    pub kind: SimpleTypeKind,
}

/// The type element of a `SimpleType`, with the defaults it gives to variables declaring it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum SimpleTypeKind {
    /// `<Real .../>`.
    Real {
        /// `quantity`.
        quantity: Option<String>,
        /// `unit`.
        unit: Option<String>,
        /// `displayUnit`.
        display_unit: Option<String>,
        /// `relativeQuantity` (default false).
        relative_quantity: bool,
        /// `min`.
        min: Option<f64>,
        /// `max`.
        max: Option<f64>,
        /// `nominal`.
        nominal: Option<f64>,
        /// `unbounded` (default false).
        unbounded: bool,
    },
    /// `<Integer .../>`.
    Integer {
        /// `quantity`.
        quantity: Option<String>,
        /// `min`.
        min: Option<i32>,
        /// `max`.
        max: Option<i32>,
    },
    /// `<Boolean/>`.
    Boolean,
    /// `<String/>`.
    String,
    /// `<Enumeration>` with its `Item`s.
    Enumeration {
        /// `quantity`.
        quantity: Option<String>,
        /// `Item` elements (at least one).
        items: Vec<EnumItem>,
    },
}

impl SimpleTypeKind {
    /// The XML element name ("Real", "Integer", ...).
    pub fn element_name(&self) -> &'static str {
        match self {
            SimpleTypeKind::Real { .. } => "Real",
            SimpleTypeKind::Integer { .. } => "Integer",
            SimpleTypeKind::Boolean => "Boolean",
            SimpleTypeKind::String => "String",
            SimpleTypeKind::Enumeration { .. } => "Enumeration",
        }
    }
}

/// `SimpleType/Enumeration/Item`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct EnumItem {
    /// `name`.
    pub name: String,
    /// `value`.
    pub value: i32,
    /// `description`.
    pub description: Option<String>,
}

/// `LogCategories/Category` (FMI 2.0.4 section 2.2.4).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Category {
    /// `name`, as passed to `fmi2SetDebugLogging`.
    pub name: String,
    /// `description`.
    pub description: Option<String>,
}

/// `DefaultExperiment` (FMI 2.0.4 section 2.2.5); all times in seconds of the independent
/// variable.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct DefaultExperiment {
    /// `startTime`, in s.
    pub start_time: Option<f64>,
    /// `stopTime`, in s.
    pub stop_time: Option<f64>,
    /// `tolerance` (relative, dimensionless).
    pub tolerance: Option<f64>,
    /// `stepSize`, in s.
    pub step_size: Option<f64>,
}

impl ModelDescription {
    /// The variable called `name` (linear search; see [`ModelDescription::lookup`] for many).
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.model_variables.iter().find(|v| v.name == name)
    }

    /// The 1-based ModelStructure index of the variable called `name`.
    pub fn index_of(&self, name: &str) -> Option<u32> {
        self.model_variables
            .iter()
            .position(|v| v.name == name)
            .map(|i| i as u32 + 1)
    }

    /// The first variable (in document order) with base type `kind` and value reference
    /// `vr`; aliases share a value reference, and the first of them is returned.
    pub fn variable_by_ref(&self, kind: ValueKind, vr: u32) -> Option<&ScalarVariable> {
        self.model_variables
            .iter()
            .find(|v| v.value_reference == vr && v.value_kind() == kind)
    }

    /// The variables with causality output, in document order.
    pub fn outputs(&self) -> impl Iterator<Item = &ScalarVariable> {
        self.with_causality(Causality::Output)
    }

    /// The variables with causality input, in document order.
    pub fn inputs(&self) -> impl Iterator<Item = &ScalarVariable> {
        self.with_causality(Causality::Input)
    }

    /// The variables with causality parameter, in document order.
    pub fn parameters(&self) -> impl Iterator<Item = &ScalarVariable> {
        self.with_causality(Causality::Parameter)
    }

    /// The variables with the given causality, in document order.
    pub fn with_causality(&self, causality: Causality) -> impl Iterator<Item = &ScalarVariable> {
        self.model_variables
            .iter()
            .filter(move |v| v.causality == causality)
    }

    /// The `SimpleType` called `name`.
    pub fn simple_type(&self, name: &str) -> Option<&SimpleType> {
        self.type_definitions.iter().find(|t| t.name == name)
    }

    /// The `Unit` called `name`.
    pub fn unit_definition(&self, name: &str) -> Option<&UnitDefinition> {
        self.unit_definitions.iter().find(|u| u.name == name)
    }

    /// The unit of a Real variable: its own `unit`, else that of its declared type.
    pub fn effective_unit<'a>(&'a self, var: &'a ScalarVariable) -> Option<&'a str> {
        let VariableKind::Real(a) = &var.kind else {
            return None;
        };
        a.unit.as_deref().or_else(|| {
            let t = self.simple_type(a.declared_type.as_deref()?)?;
            match &t.kind {
                SimpleTypeKind::Real { unit, .. } => unit.as_deref(),
                _ => None,
            }
        })
    }

    /// Hash maps from names and from (base type, value reference) to variables, built once
    /// in linear time, for importers that look up many variables.
    pub fn lookup(&self) -> Lookup<'_> {
        let mut by_name = std::collections::HashMap::with_capacity(self.model_variables.len());
        let mut by_ref = std::collections::HashMap::with_capacity(self.model_variables.len());
        for (i, v) in self.model_variables.iter().enumerate() {
            by_name.entry(v.name.as_str()).or_insert(i);
            by_ref
                .entry((v.value_kind(), v.value_reference))
                .or_insert(i);
        }
        Lookup {
            vars: &self.model_variables,
            by_name,
            by_ref,
        }
    }
}

/// Constant-time variable look-up over a [`ModelDescription`] (see [`ModelDescription::lookup`]).
#[derive(Debug, Clone)]
pub struct Lookup<'a> {
    vars: &'a [ScalarVariable],
    by_name: std::collections::HashMap<&'a str, usize>,
    by_ref: std::collections::HashMap<(ValueKind, u32), usize>,
}

impl<'a> Lookup<'a> {
    /// The variable called `name` (the first one, if names are duplicated).
    pub fn variable(&self, name: &str) -> Option<&'a ScalarVariable> {
        self.by_name.get(name).map(|&i| &self.vars[i])
    }

    /// The 1-based ModelStructure index of the variable called `name`.
    pub fn index_of(&self, name: &str) -> Option<u32> {
        self.by_name.get(name).map(|&i| i as u32 + 1)
    }

    /// The first variable with base type `kind` and value reference `vr`.
    pub fn variable_by_ref(&self, kind: ValueKind, vr: u32) -> Option<&'a ScalarVariable> {
        self.by_ref.get(&(kind, vr)).map(|&i| &self.vars[i])
    }
}
