//! The rules of the FMI 3.0 standard (FMI 3.0.2, Modelica Association, 2024) that the
//! schema alone does not enforce, checked over a whole [`ModelDescription3`]. Every
//! violation is reported, not just the first, each naming the variable (when there is one)
//! and the rule. All checks are linear in the number of variables and model-structure
//! entries (hash maps for names, value references, units and types).

mod arrays;
mod header;
mod structure;
mod variables;

use std::collections::HashMap;
use std::fmt;

use serde::{Deserialize, Serialize};

use super::model::{ModelDescription3, Variable3};

/// A rule of the FMI 3.0 standard (section numbers of FMI 3.0.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Rule3 {
    /// `fmiVersion` must be "3.0" or a later 3.x (section 2.4.1).
    FmiVersion,
    /// `modelName` and `instantiationToken` must not be empty (section 2.4.1): the token is
    /// passed to `fmi3Instantiate*` and checked by the FMU against its binary.
    Header,
    /// At least one of `ModelExchange`, `CoSimulation`, `ScheduledExecution` (section 2.4.1).
    MissingInterface,
    /// `modelIdentifier` must be a valid C identifier: it names the shared library and
    /// prefixes the functions of a source-code FMU (section 2.4.2).
    ModelIdentifier,
    /// `DefaultExperiment`: startTime < stopTime, tolerance > 0, stepSize > 0, all finite
    /// (section 2.4.5).
    DefaultExperiment,
    /// Units, display units, type definitions, log categories and enumeration items have
    /// unique names, enumeration items unique values (sections 2.4.2 to 2.4.4).
    DuplicateDefinition,
    /// Variable names are not empty and unique (section 2.4.7).
    DuplicateName,
    /// Names follow the naming convention: flat names contain no CR, LF or tab; structured
    /// names follow the grammar of section 2.4.7.2.
    VariableName,
    /// Value references are unique across all variables of all types (section 2.4.7).
    DuplicateValueReference,
    /// Exactly one variable is `independent`; it is Float32 or Float64, has no `start`, no
    /// `initial` and no `<Dimension>` (section 2.4.7.4).
    IndependentVariable,
    /// The causality/variability combination is one the table of section 2.4.7.4 allows
    /// (only floats may be continuous).
    CausalityVariability,
    /// `initial` takes a value the table of section 2.4.7.5 allows for the variable's
    /// causality and variability.
    InitialNotAllowed,
    /// A start value is required: `initial` exact or approx, causality input or
    /// structuralParameter, or variability constant (sections 2.4.7.4, 2.4.7.5).
    StartRequired,
    /// A start value is forbidden: `initial` calculated, or causality independent, or a
    /// Clock (section 2.4.7.5).
    StartForbidden,
    /// A structural parameter has no `<Dimension>` itself (section 2.4.7.4).
    StructuralParameter,
    /// Every `<Dimension valueReference>` names an existing variable that is a UInt64
    /// constant or structural parameter (fixed or tunable) with a single start value, larger
    /// than 0 for a structural parameter (sections 2.4.7.3, 2.4.7.4).
    ArrayDimension,
    /// An array's start gives one value (for every element) or one per element; a scalar's
    /// at most one (section 2.4.7.3).
    StartCount,
    /// A `declaredType` names a type definition of the variable's own type (section 2.4.3).
    DeclaredType,
    /// A `unit` is declared in `UnitDefinitions`, a `displayUnit` is a `DisplayUnit` of it
    /// (section 2.4.2).
    Unit,
    /// `derivative` references a float variable other than itself (section 2.4.7.5).
    Derivative,
    /// `previous` references another variable of the same type (section 2.4.7.4).
    Previous,
    /// `clocks` references Clock variables (section 2.4.7.4).
    Clocks,
    /// `min <= max` and `min <= start <= max` where both are numeric; no NaN bounds
    /// (section 2.4.7.5).
    Bounds,
    /// Binary start values are not longer than `maxSize` (section 2.4.7.5).
    BinaryStart,
    /// `ModelStructure` entries reference existing variables: `Output` exactly the outputs,
    /// each once; `ContinuousStateDerivative` floats with a `derivative`; `ClockedState`
    /// variables with `previous`; `EventIndicator` floats; `InitialUnknown` each once
    /// (section 2.4.8).
    ModelStructure,
    /// `dependencies` reference existing variables; `dependenciesKind` needs `dependencies`
    /// and has one entry per dependency (section 2.4.8).
    Dependencies,
}

impl fmt::Display for Rule3 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self, f)
    }
}

/// One violation of a rule of FMI 3.0: which rule, the variable (when the rule is about
/// one) and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Violation3 {
    /// Which of the standard's rules is broken (its section is in the variant's doc).
    pub rule: Rule3,
    /// The name of the offending variable, if the rule is about a variable.
    pub variable: Option<String>,
    /// What is wrong, with the offending values.
    pub message: String,
}

impl fmt::Display for Violation3 {
    /// `variable `x`: message`, or just the message when no variable is concerned.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.variable {
            Some(v) => write!(f, "variable `{v}`: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for Violation3 {}

/// The violations found so far, and the variables by value reference (first of each).
pub(crate) struct Report<'a> {
    violations: Vec<Violation3>,
    by_ref: HashMap<u32, &'a Variable3>,
}

impl<'a> Report<'a> {
    /// A violation about variable `v`.
    fn variable(&mut self, v: &Variable3, rule: Rule3, message: impl Into<String>) {
        self.violations.push(Violation3 {
            rule,
            variable: Some(v.name.clone()),
            message: message.into(),
        });
    }

    /// A violation not about a single variable.
    fn general(&mut self, rule: Rule3, message: impl Into<String>) {
        self.violations.push(Violation3 {
            rule,
            variable: None,
            message: message.into(),
        });
    }

    /// The variable with value reference `vr` (the first, when several share it).
    fn get(&self, vr: u32) -> Option<&'a Variable3> {
        self.by_ref.get(&vr).copied()
    }
}

impl ModelDescription3 {
    /// Checks the description against the rules of FMI 3.0 (see [`Rule3`]) and returns all
    /// violations found, in the order: header and definitions, variables, arrays, model
    /// structure.
    ///
    /// ```
    /// use model_description::{ModelDescription3, Rule3};
    ///
    /// let md = ModelDescription3::from_xml(r#"<fmiModelDescription fmiVersion="3.0"
    ///     modelName="m" instantiationToken="">
    ///   <CoSimulation modelIdentifier="m"/>
    ///   <ModelVariables>
    ///     <Float64 name="time" valueReference="0" causality="independent"/>
    ///   </ModelVariables>
    ///   <ModelStructure/>
    /// </fmiModelDescription>"#).unwrap();
    /// let violations = md.validate().unwrap_err();
    /// assert_eq!(violations.len(), 1);
    /// assert_eq!(violations[0].rule, Rule3::Header);
    /// assert_eq!(violations[0].to_string(), "instantiationToken is empty");
    /// ```
    pub fn validate(&self) -> Result<(), Vec<Violation3>> {
        let mut by_ref = HashMap::with_capacity(self.model_variables.len());
        for v in &self.model_variables {
            by_ref.entry(v.value_reference).or_insert(v);
        }
        let mut report = Report {
            violations: Vec::new(),
            by_ref,
        };
        header::check(self, &mut report);
        variables::check(self, &mut report);
        arrays::check(self, &mut report);
        structure::check(self, &mut report);
        if report.violations.is_empty() {
            Ok(())
        } else {
            Err(report.violations)
        }
    }
}
