//! The causality x variability table of FMI 3.0 section 2.4.7.4 and the `initial` table of
//! section 2.4.7.5: FMI 2.0's tables with a row for `structuralParameter` (as `parameter`)
//! and inputs that may state `initial="exact"`.

use crate::fmi3::model::Causality3;
use crate::variable::{Initial, InitialRule, Variability};

const EXACT_ONLY: &[Initial] = &[Initial::Exact];

/// (A) constants, (B) parameters and structural parameters, (D) inputs: exact, the default.
const EXACT: InitialRule = InitialRule {
    case: 'A',
    default: Some(Initial::Exact),
    allowed: EXACT_ONLY,
};
/// (C) calculated parameters and fixed or tunable locals: calculated (default) or approx.
const CASE_C: InitialRule = InitialRule {
    case: 'C',
    default: Some(Initial::Calculated),
    allowed: &[Initial::Approx, Initial::Calculated],
};
/// (E) discrete or continuous outputs and locals: any, calculated by default.
const CASE_E: InitialRule = InitialRule {
    case: 'E',
    default: Some(Initial::Calculated),
    allowed: &[Initial::Exact, Initial::Approx, Initial::Calculated],
};
/// (F) the independent variable: no `initial`.
const CASE_F: InitialRule = InitialRule {
    case: 'F',
    default: None,
    allowed: &[],
};

/// The `initial` rule of a legal causality/variability combination of FMI 3.0 (the cases
/// (A) to (F) of the table in section 2.4.7.5), `None` for the combinations section 2.4.7.4
/// forbids.
pub fn initial_rule3(causality: Causality3, variability: Variability) -> Option<InitialRule> {
    use Causality3 as C;
    use Variability as V;
    match (variability, causality) {
        (V::Constant, C::Output | C::Local) => Some(EXACT),
        (V::Fixed | V::Tunable, C::Parameter | C::StructuralParameter) => {
            Some(InitialRule { case: 'B', ..EXACT })
        }
        (V::Fixed | V::Tunable, C::CalculatedParameter | C::Local) => Some(CASE_C),
        (V::Discrete | V::Continuous, C::Input) => Some(InitialRule { case: 'D', ..EXACT }),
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
