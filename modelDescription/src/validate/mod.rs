//! The rules of the FMI 2.0 standard that the schema alone does not enforce, checked over a
//! whole [`ModelDescription`]. Every violation is reported, not just the first, each naming
//! the variable (when there is one) and the rule. All checks are linear in the number of
//! variables (hash maps for names, value references, units and types).

pub(crate) mod header;
pub mod names;
mod structure;
mod variables;

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::model::ModelDescription;

/// A rule of the FMI 2.0 standard (section numbers of FMI 2.0.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Rule {
    /// `fmiVersion` must be "2.0" (section 2.2.1).
    FmiVersion,
    /// `modelName` and `guid` must not be empty (section 2.2.1).
    Header,
    /// At least one of `ModelExchange` and `CoSimulation` must be present (section 2.2.1).
    MissingInterface,
    /// `modelIdentifier` must be a valid C identifier: it prefixes the C functions and names
    /// the shared library (sections 3.3.1, 4.3.1).
    ModelIdentifier,
    /// `DefaultExperiment`: startTime < stopTime, tolerance > 0, stepSize > 0, all finite
    /// (section 2.2.5).
    DefaultExperiment,
    /// Units, display units, simple types, categories and enumeration items must have unique
    /// names (and items unique values); a type may not share a variable's name (sections
    /// 2.2.2 to 2.2.4).
    DuplicateDefinition,
    /// Variable names must not be empty (section 2.2.7).
    EmptyName,
    /// Variable names must be unique (section 2.2.7).
    DuplicateName,
    /// With the flat convention (the default), names contain no CR, LF or tab (2.2.9).
    FlatName,
    /// With `variableNamingConvention="structured"`, names follow the grammar of section 2.2.9.
    StructuredName,
    /// The causality/variability combination is forbidden by the table of section 2.2.7.
    CausalityVariability,
    /// The `initial` value is not allowed for this causality/variability (section 2.2.7).
    InitialNotAllowed,
    /// A start value is required: initial exact or approx, causality input, or constant
    /// (section 2.2.7, `start`).
    StartRequired,
    /// A start value is forbidden: initial calculated, or causality independent (section
    /// 2.2.7, `start`).
    StartForbidden,
    /// The independent variable must be Real, and there is at most one (section 2.2.7).
    IndependentVariable,
    /// Only Real variables can be continuous (section 2.2.7, `variability`).
    ContinuousNotReal,
    /// A `unit` must be declared in `UnitDefinitions` (section 2.2.2).
    UndeclaredUnit,
    /// A `displayUnit` must be a `DisplayUnit` of the variable's unit (section 2.2.2).
    UndeclaredDisplayUnit,
    /// A `declaredType` must name a `SimpleType` (section 2.2.3).
    UnknownDeclaredType,
    /// A `declaredType` must be a `SimpleType` of the variable's own type (section 2.2.3).
    DeclaredTypeMismatch,
    /// Two variables of one base type share a value reference (are aliases) in a way that
    /// cannot work: both set by the environment, or a constant with a non-constant (2.2.7).
    ValueReferenceAlias,
    /// `min <= max` (section 2.2.7).
    MinGreaterThanMax,
    /// `min <= start <= max` (section 2.2.7).
    StartOutOfBounds,
    /// NaN anywhere, or an infinite `start` or `nominal`: not a usable value.
    NonFiniteValue,
    /// The start, min and max of an Enumeration variable must be values of its items (2.2.3).
    EnumerationValue,
    /// `derivative` must be the 1-based index of another Real variable (section 2.2.7).
    DerivativeAttribute,
    /// `ModelStructure/Outputs` lists exactly the outputs, each once, in order (2.2.8).
    Outputs,
    /// `ModelStructure/Derivatives` lists only variables with a `derivative`, each once (2.2.8).
    Derivatives,
    /// `ModelStructure/InitialUnknowns` lists exactly the required variables, ascending (2.2.8).
    InitialUnknowns,
    /// An `Unknown@index` is outside 1..=number of variables (2.2.8).
    IndexOutOfRange,
    /// A `dependencies` entry is outside 1..=number of variables (2.2.8).
    DependencyOutOfRange,
    /// `dependenciesKind` needs `dependencies` and has one entry per dependency (2.2.8).
    DependenciesKind,
}

impl fmt::Display for Rule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self, f)
    }
}

/// One violation of a rule: the variable (when the rule is about one), the rule and a
/// message that names both.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct RuleViolation {
    /// The name of the offending variable, if the rule is about a variable.
    pub variable: Option<String>,
    /// Which of the standard's rules is broken (its section is in the variant's doc).
    pub rule: Rule,
    /// What is wrong, naming the variable and the offending values.
    pub message: String,
}

impl fmt::Display for RuleViolation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[{}] {}", self.rule, self.message)
    }
}

impl std::error::Error for RuleViolation {}

/// The violations one `validate` call finds, in the order of its checks; all are returned.
pub(crate) struct Report {
    pub(crate) violations: Vec<RuleViolation>,
}

impl Report {
    /// A violation about variable `name`; the message is prefixed with "variable `name`: ".
    pub(crate) fn variable(&mut self, name: &str, rule: Rule, message: impl fmt::Display) {
        self.violations.push(RuleViolation {
            variable: Some(name.to_string()),
            rule,
            message: format!("variable `{name}`: {message}"),
        });
    }

    /// A violation not about a single variable.
    pub(crate) fn general(&mut self, rule: Rule, message: impl Into<String>) {
        self.violations.push(RuleViolation {
            variable: None,
            rule,
            message: message.into(),
        });
    }
}

impl ModelDescription {
    /// Checks the description against the rules of FMI 2.0 (see [`Rule`]) and returns all
    /// violations found, in the order: header and definitions, variables, model structure.
    pub fn validate(&self) -> Result<(), Vec<RuleViolation>> {
        let mut report = Report {
            violations: Vec::new(),
        };
        header::check(self, &mut report);
        variables::check(self, &mut report);
        structure::check(self, &mut report);
        if report.violations.is_empty() {
            Ok(())
        } else {
            Err(report.violations)
        }
    }
}
