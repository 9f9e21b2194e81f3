//! `ModelStructure`: the outputs, state derivatives and initial unknowns, with their
//! dependencies (FMI 2.0.4 section 2.2.8).

use serde::{Deserialize, Serialize};

use crate::variable::{Causality, Initial, ScalarVariable, VariableKind};

/// The `ModelStructure` element (FMI 2.0.4 section 2.2.8).
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct ModelStructure {
    /// `Outputs/Unknown`: every variable with causality output, in document order.
    pub outputs: Vec<Unknown>,
    /// `Derivatives/Unknown`: the state derivatives (variables with a `derivative` attribute).
    pub derivatives: Vec<Unknown>,
    /// `InitialUnknowns/Unknown`: the unknowns of Initialization Mode, ascending by index.
    pub initial_unknowns: Vec<Unknown>,
}

/// One `Unknown` element: a variable of the list and what it depends on.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Unknown {
    /// `index`: 1-based position of the variable in `ModelVariables`.
    pub index: u32,
    /// `dependencies`: 1-based indices of the knowns it depends on. `None` (attribute absent)
    /// means "may depend on all knowns"; `Some(vec![])` means "depends on none".
    pub dependencies: Option<Vec<u32>>,
    /// `dependenciesKind`: one entry per dependency.
    pub dependencies_kind: Option<Vec<DependencyKind>>,
}

impl Unknown {
    /// An unknown at `index` that may depend on all knowns (no `dependencies` attribute).
    pub fn new(index: u32) -> Self {
        Unknown {
            index,
            dependencies: None,
            dependencies_kind: None,
        }
    }
}

/// One entry of `dependenciesKind` (FMI 2.0.4 section 2.2.8).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum DependencyKind {
    /// Depends on the known in a non-linear (or unspecified) way.
    Dependent,
    /// Depends linearly, with a constant factor.
    Constant,
    /// Depends linearly, with a factor fixed after initialization.
    Fixed,
    /// Depends linearly, with a factor that changes only when tunable parameters change.
    Tunable,
    /// Depends linearly, with a factor that changes only at events.
    Discrete,
}

impl ModelStructure {
    /// Builds Outputs (every causality=output, in order) and InitialUnknowns (per FMI 2.0.4
    /// section 2.2.8: outputs with initial approx/calculated, calculatedParameters, and the
    /// derivatives and states with approx/calculated, sorted by index) from a variable list,
    /// dependencies left unspecified (meaning "depends on all").
    ///
    /// Derivatives lists every Real variable with a `derivative` attribute, in order, so
    /// that the states and derivatives of InitialUnknowns are the ones the standard means.
    pub fn derive(vars: &[ScalarVariable]) -> ModelStructure {
        let outputs: Vec<Unknown> = vars
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == Causality::Output)
            .map(|(i, _)| Unknown::new(i as u32 + 1))
            .collect();
        let derivatives: Vec<Unknown> = vars
            .iter()
            .enumerate()
            .filter(|(_, v)| derivative_of(v).is_some())
            .map(|(i, _)| Unknown::new(i as u32 + 1))
            .collect();
        let initial_unknowns = required_initial_unknowns(vars, &derivatives)
            .into_iter()
            .map(Unknown::new)
            .collect();
        ModelStructure {
            outputs,
            derivatives,
            initial_unknowns,
        }
    }
}

/// The `derivative` attribute of a Real variable.
pub(crate) fn derivative_of(v: &ScalarVariable) -> Option<u32> {
    match &v.kind {
        VariableKind::Real(a) => a.derivative,
        _ => None,
    }
}

/// The 1-based indices the standard requires in InitialUnknowns, ascending (FMI 2.0.4
/// section 2.2.8): (1) outputs with initial approx or calculated, (2) calculated parameters,
/// (3) the state derivatives listed in `derivatives` and their states, each when its
/// initial is approx or calculated. Indices out of range in `derivatives` are skipped.
pub(crate) fn required_initial_unknowns(
    vars: &[ScalarVariable],
    derivatives: &[Unknown],
) -> Vec<u32> {
    let unknown_at_init = |v: &ScalarVariable| {
        matches!(
            v.effective_initial(),
            Some(Initial::Approx | Initial::Calculated)
        )
    };
    let mut required = vec![false; vars.len()];
    for (i, v) in vars.iter().enumerate() {
        required[i] = match v.causality {
            Causality::Output => unknown_at_init(v),
            Causality::CalculatedParameter => true,
            _ => false,
        };
    }
    for d in derivatives {
        let Some(der) = index_into(vars, d.index) else {
            continue;
        };
        if unknown_at_init(&vars[der]) {
            required[der] = true;
        }
        if let Some(state) = derivative_of(&vars[der]).and_then(|s| index_into(vars, s)) {
            if unknown_at_init(&vars[state]) {
                required[state] = true;
            }
        }
    }
    required
        .iter()
        .enumerate()
        .filter(|(_, &r)| r)
        .map(|(i, _)| i as u32 + 1)
        .collect()
}

/// The 0-based position of a 1-based index, if in range.
pub(crate) fn index_into(vars: &[ScalarVariable], index: u32) -> Option<usize> {
    (index >= 1 && (index as usize) <= vars.len()).then(|| index as usize - 1)
}
