//! The causality x variability table of FMI 3.0 section 2.4.7.4 and the `initial` table of
//! section 2.4.7.5: FMI 2.0's tables (and its cases (A) to (F)) with a row for
//! `structuralParameter` (as `parameter`) and inputs that may state `initial="exact"`; and
//! the causality they are indexed by. Beneath both the model types ([`super::model`], whose
//! `effective_initial` reads the `initial` table) and the checks ([`super::validate`]).

use crate::variable::{Initial, InitialRule, Variability, CASE_A, CASE_B, CASE_C, CASE_E, CASE_F};
use serde::{Deserialize, Serialize};

/// `causality` of an FMI 3.0 variable (section 2.4.7.4); absent means `local`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Causality3 {
    /// Independent parameter.
    Parameter,
    /// Computed from other parameters.
    CalculatedParameter,
    /// A parameter that changes the structure (array sizes) of the model; set only in
    /// configuration mode.
    StructuralParameter,
    /// Set by the environment.
    Input,
    /// Computed by the FMU, visible to the environment.
    Output,
    /// Internal (the default).
    #[default]
    Local,
    /// The independent variable (time): exactly one, Float32 or Float64.
    Independent,
}

impl Causality3 {
    /// The FMI spelling, e.g. "structuralParameter".
    pub fn as_str(self) -> &'static str {
        match self {
            Causality3::Parameter => "parameter",
            Causality3::CalculatedParameter => "calculatedParameter",
            Causality3::StructuralParameter => "structuralParameter",
            Causality3::Input => "input",
            Causality3::Output => "output",
            Causality3::Local => "local",
            Causality3::Independent => "independent",
        }
    }
}

/// (D) inputs: exact, the default (FMI 2.0 allowed no `initial` on inputs).
const CASE_D: InitialRule = InitialRule {
    case: 'D',
    default: Some(Initial::Exact),
    allowed: &[Initial::Exact],
};

/// The `initial` rule of a legal causality/variability combination of FMI 3.0 (the cases
/// (A) to (F) of the table in section 2.4.7.5), `None` for the combinations section 2.4.7.4
/// forbids.
pub fn initial_rule3(causality: Causality3, variability: Variability) -> Option<InitialRule> {
    use Causality3 as C;
    use Variability as V;
    match (variability, causality) {
        (V::Constant, C::Output | C::Local) => Some(CASE_A),
        (V::Fixed | V::Tunable, C::Parameter | C::StructuralParameter) => Some(CASE_B),
        (V::Fixed | V::Tunable, C::CalculatedParameter | C::Local) => Some(CASE_C),
        (V::Discrete | V::Continuous, C::Input) => Some(CASE_D),
        (V::Discrete | V::Continuous, C::Output | C::Local) => Some(CASE_E),
        (V::Continuous, C::Independent) => Some(CASE_F),
        _ => None,
    }
}

/// Why FMI 3.0 forbids a causality/variability combination (section 2.4.7.4); `None` for
/// legal combinations.
pub fn forbidden_reason3(causality: Causality3, variability: Variability) -> Option<&'static str> {
    use Causality3 as C;
    use Variability as V;
    if initial_rule3(causality, variability).is_some() {
        return None;
    }
    Some(match (variability, causality) {
        (
            V::Constant,
            C::Parameter | C::CalculatedParameter | C::StructuralParameter | C::Input,
        ) => "a constant cannot be a parameter or an input: use causality=\"local\" or \"output\"",
        (
            V::Discrete | V::Continuous,
            C::Parameter | C::CalculatedParameter | C::StructuralParameter,
        ) => "a parameter is fixed or tunable, never discrete or continuous",
        (_, C::Independent) => "the independent variable must be continuous",
        (V::Fixed | V::Tunable, C::Input) => "an input that does not change is a parameter",
        _ => "an output that does not change is a calculatedParameter",
    })
}
