//! Model variables: `ModelVariables/ScalarVariable` (FMI 2.0.4, section 2.2.7).
//!
//! A variable has a causality (who computes it), a variability (when it may change), an
//! optional `initial` (how its start value is treated) and exactly one type element (Real,
//! Integer, Boolean, String, Enumeration) carrying the type-specific attributes.

use serde::{Deserialize, Serialize};

/// Who computes the variable and who may see it (FMI 2.0.4, section 2.2.7, `causality`).
///
/// The XML attribute is optional; when absent the standard's default is [`Causality::Local`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Causality {
    /// Independent parameter, set by the environment before initialization (or while
    /// simulating when tunable).
    Parameter,
    /// A parameter the FMU computes from other parameters.
    CalculatedParameter,
    /// Set by the environment; may change during simulation.
    Input,
    /// Computed by the FMU and visible to the environment.
    Output,
    /// Internal to the FMU, exposed for inspection only (the default).
    #[default]
    Local,
    /// The independent variable (usually time); at most one, Real, without start.
    Independent,
}

/// When the variable's value may change (FMI 2.0.4, section 2.2.7, `variability`).
///
/// The XML attribute is optional; when absent the standard's default is
/// [`Variability::Continuous`] (which only Real variables may have).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Variability {
    /// The value never changes: it is the start value of the description (outputs and locals
    /// only).
    Constant,
    /// Fixed after initialization.
    Fixed,
    /// Constant between external events (set by the environment while simulating).
    Tunable,
    /// Changes only at events.
    Discrete,
    /// May change at any time (Real only; the default).
    #[default]
    Continuous,
}

/// How the start value is treated at initialization (FMI 2.0.4, section 2.2.7, `initial`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Initial {
    /// Initialized with the start value.
    Exact,
    /// Iteration variable of the initialization, start value is a guess.
    Approx,
    /// Computed from other variables during initialization.
    Calculated,
}

/// The four FMI base types whose value references are separate name spaces.
///
/// Enumeration variables are read and written with `fmi2GetInteger`/`fmi2SetInteger`, so they
/// share Integer's value references (FMI 2.0.4, section 2.2.7, `valueReference`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum ValueKind {
    /// `fmi2Real`.
    Real,
    /// `fmi2Integer` (also Enumeration variables).
    Integer,
    /// `fmi2Boolean`.
    Boolean,
    /// `fmi2String`.
    String,
}

/// Attributes of a `<Real>` type element of a variable (FMI 2.0.4, section 2.2.7).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RealAttributes {
    /// `declaredType`: name of a `SimpleType` of kind Real supplying defaults.
    pub declared_type: Option<String>,
    /// `quantity`, e.g. "Force".
    pub quantity: Option<String>,
    /// `unit`: name of a `UnitDefinitions/Unit`.
    pub unit: Option<String>,
    /// `displayUnit`: name of a `DisplayUnit` of `unit`.
    pub display_unit: Option<String>,
    /// `relativeQuantity` (default false): the value is a difference, so unit offsets do not apply.
    pub relative_quantity: bool,
    /// `min`, in `unit`.
    pub min: Option<f64>,
    /// `max`, in `unit`.
    pub max: Option<f64>,
    /// `nominal`, in `unit` (scaling hint).
    pub nominal: Option<f64>,
    /// `unbounded` (default false): no error control on this state.
    pub unbounded: bool,
    /// `start`, in `unit`.
    pub start: Option<f64>,
    /// `derivative`: 1-based index of the variable whose derivative this one is.
    pub derivative: Option<u32>,
    /// `reinit` (default false; Model Exchange): the state may be reinitialized at events.
    pub reinit: bool,
}

/// Attributes of an `<Integer>` type element of a variable.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct IntegerAttributes {
    /// `declaredType`: name of a `SimpleType` of kind Integer.
    pub declared_type: Option<String>,
    /// `quantity`.
    pub quantity: Option<String>,
    /// `min`.
    pub min: Option<i32>,
    /// `max`.
    pub max: Option<i32>,
    /// `start`.
    pub start: Option<i32>,
}

/// Attributes of an `<Enumeration>` type element of a variable.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct EnumerationAttributes {
    /// `declaredType` (required): name of a `SimpleType` of kind Enumeration.
    pub declared_type: String,
    /// `quantity`.
    pub quantity: Option<String>,
    /// `min` (an item value).
    pub min: Option<i32>,
    /// `max` (an item value).
    pub max: Option<i32>,
    /// `start` (an item value).
    pub start: Option<i32>,
}

/// The type element of a `ScalarVariable` and its attributes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum VariableKind {
    /// `<Real .../>`.
    Real(RealAttributes),
    /// `<Integer .../>`.
    Integer(IntegerAttributes),
    /// `<Boolean declaredType=".." start=".."/>`.
    Boolean {
        /// `declaredType`: name of a `SimpleType` of kind Boolean.
        declared_type: Option<String>,
        /// `start`.
        start: Option<bool>,
    },
    /// `<String declaredType=".." start=".."/>`.
    String {
        /// `declaredType`: name of a `SimpleType` of kind String.
        declared_type: Option<String>,
        /// `start`.
        start: Option<String>,
    },
    /// `<Enumeration .../>`.
    Enumeration(EnumerationAttributes),
}

impl VariableKind {
    /// The XML element name of this type element ("Real", "Integer", ...).
    pub fn element_name(&self) -> &'static str {
        match self {
            VariableKind::Real(_) => "Real",
            VariableKind::Integer(_) => "Integer",
            VariableKind::Boolean { .. } => "Boolean",
            VariableKind::String { .. } => "String",
            VariableKind::Enumeration(_) => "Enumeration",
        }
    }

    /// The `declaredType` attribute, if any.
    pub fn declared_type(&self) -> Option<&str> {
        match self {
            VariableKind::Real(a) => a.declared_type.as_deref(),
            VariableKind::Integer(a) => a.declared_type.as_deref(),
            VariableKind::Boolean { declared_type, .. }
            | VariableKind::String { declared_type, .. } => declared_type.as_deref(),
            VariableKind::Enumeration(a) => Some(a.declared_type.as_str()),
        }
    }

    /// Whether a `start` attribute is present.
    pub fn has_start(&self) -> bool {
        match self {
            VariableKind::Real(a) => a.start.is_some(),
            VariableKind::Integer(a) => a.start.is_some(),
            VariableKind::Boolean { start, .. } => start.is_some(),
            VariableKind::String { start, .. } => start.is_some(),
            VariableKind::Enumeration(a) => a.start.is_some(),
        }
    }
}

/// One `ModelVariables/ScalarVariable` element (FMI 2.0.4, section 2.2.7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScalarVariable {
    /// `name`, unique in the model (structured names like `Fx[1,12]` or `wing.semi_span`).
    pub name: String,
    /// `valueReference`, the handle used by `fmi2Get*`/`fmi2Set*`; unique per base type
    /// unless the variables are aliases.
    pub value_reference: u32,
    /// `description`.
    pub description: Option<String>,
    /// `causality` (default [`Causality::Local`]).
    pub causality: Causality,
    /// `variability` (default [`Variability::Continuous`]).
    pub variability: Variability,
    /// `initial`, when given explicitly; see [`ScalarVariable::effective_initial`].
    pub initial: Option<Initial>,
    /// `canHandleMultipleSetPerTimeInstant` (Model Exchange inputs only).
    pub can_handle_multiple_set_per_time_instant: Option<bool>,
    /// The type element and its attributes.
    pub kind: VariableKind,
}

impl ScalarVariable {
    /// A local, continuous variable of the given kind, with nothing else set.
    pub fn new(name: impl Into<String>, value_reference: u32, kind: VariableKind) -> Self {
        ScalarVariable {
            name: name.into(),
            value_reference,
            description: None,
            causality: Causality::Local,
            variability: Variability::Continuous,
            initial: None,
            can_handle_multiple_set_per_time_instant: None,
            kind,
        }
    }

    /// The same variable with `causality` and `variability` set.
    pub fn with(mut self, causality: Causality, variability: Variability) -> Self {
        self.causality = causality;
        self.variability = variability;
        self
    }

    /// The same variable with an explicit `initial`.
    pub fn with_initial(mut self, initial: Option<Initial>) -> Self {
        self.initial = initial;
        self
    }

    /// The same variable with a description.
    pub fn with_description(mut self, description: impl Into<String>) -> Self {
        self.description = Some(description.into());
        self
    }

    /// The base type whose value references this variable uses (Enumeration → Integer).
    pub fn value_kind(&self) -> ValueKind {
        match self.kind {
            VariableKind::Real(_) => ValueKind::Real,
            VariableKind::Integer(_) | VariableKind::Enumeration(_) => ValueKind::Integer,
            VariableKind::Boolean { .. } => ValueKind::Boolean,
            VariableKind::String { .. } => ValueKind::String,
        }
    }

    /// The variable's own `unit` attribute (Real only). A unit inherited from the declared
    /// type is resolved by [`crate::ModelDescription::effective_unit`].
    pub fn unit(&self) -> Option<&str> {
        match &self.kind {
            VariableKind::Real(a) => a.unit.as_deref(),
            _ => None,
        }
    }

    /// The explicit `initial`, or the default of FMI 2.0.4 section 2.2.7 for this
    /// causality and variability; `None` where `initial` is not allowed (inputs, the
    /// independent variable, and the combinations the standard forbids).
    pub fn effective_initial(&self) -> Option<Initial> {
        self.initial
            .or_else(|| initial_rule(self.causality, self.variability).and_then(|r| r.default))
    }
}

/// The `initial` rule of one legal causality/variability combination: the cases (A) to (F)
/// of the second table in FMI 2.0.4 section 2.2.7.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct InitialRule {
    /// The case letter of the standard, 'A' to 'F'.
    pub case: char,
    /// The default when `initial` is absent (`None`: the attribute is not allowed).
    pub default: Option<Initial>,
    /// The values `initial` may take (empty: the attribute must be absent).
    pub allowed: &'static [Initial],
}

pub(crate) const CASE_A: InitialRule = InitialRule {
    case: 'A',
    default: Some(Initial::Exact),
    allowed: &[Initial::Exact],
};
pub(crate) const CASE_B: InitialRule = InitialRule {
    case: 'B',
    default: Some(Initial::Exact),
    allowed: &[Initial::Exact],
};
pub(crate) const CASE_C: InitialRule = InitialRule {
    case: 'C',
    default: Some(Initial::Calculated),
    allowed: &[Initial::Approx, Initial::Calculated],
};
pub(crate) const CASE_D: InitialRule = InitialRule {
    case: 'D',
    default: None,
    allowed: &[],
};
pub(crate) const CASE_E: InitialRule = InitialRule {
    case: 'E',
    default: Some(Initial::Calculated),
    allowed: &[Initial::Exact, Initial::Approx, Initial::Calculated],
};
pub(crate) const CASE_F: InitialRule = InitialRule {
    case: 'F',
    default: None,
    allowed: &[],
};

/// The causality x variability table of FMI 2.0.4 section 2.2.7: `None` for the combinations
/// the standard forbids (its cases (a) to (e)), otherwise the `initial` rule (A) to (F).
pub fn initial_rule(causality: Causality, variability: Variability) -> Option<InitialRule> {
    use Causality as C;
    use Variability as V;
    match (variability, causality) {
        (V::Constant, C::Output | C::Local) => Some(CASE_A),
        (V::Fixed | V::Tunable, C::Parameter) => Some(CASE_B),
        (V::Fixed | V::Tunable, C::CalculatedParameter | C::Local) => Some(CASE_C),
        (V::Discrete | V::Continuous, C::Input) => Some(CASE_D),
        (V::Discrete | V::Continuous, C::Output | C::Local) => Some(CASE_E),
        (V::Continuous, C::Independent) => Some(CASE_F),
        _ => None,
    }
}

/// Why the standard forbids a causality/variability combination: the footnotes (a) to (e)
/// of the table in FMI 2.0.4 section 2.2.7. `None` for legal combinations.
pub fn forbidden_reason(causality: Causality, variability: Variability) -> Option<&'static str> {
    use Causality as C;
    use Variability as V;
    if initial_rule(causality, variability).is_some() {
        return None;
    }
    Some(match (variability, causality) {
        (V::Constant, C::Parameter | C::CalculatedParameter | C::Input) => {
            "(a) a constant cannot be a parameter or an input: use causality=\"local\" or \"output\""
        }
        (V::Discrete | V::Continuous, C::Parameter | C::CalculatedParameter) => {
            "(b) a parameter is fixed or tunable, never discrete or continuous"
        }
        (_, C::Independent) => "(c) the independent variable must be continuous",
        (V::Fixed | V::Tunable, C::Input) => "(d) an input that does not change is a parameter",
        (V::Fixed | V::Tunable, C::Output) => "(e) an output that does not change is a calculatedParameter",
        _ => "not allowed by the causality/variability table",
    })
}
