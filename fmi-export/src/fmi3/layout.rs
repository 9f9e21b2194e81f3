//! The FMI 3.0 view of a [`VariableTable`]: one 3.0 variable per scalar of the table, except
//! that the Real variables of an [`ArrayGroup`](crate::ArrayGroup) form one `Float64` array,
//! plus the independent variable `time` that FMI 3.0 requires (section 2.4.7.4). Value
//! references are unique across all types (section 2.4.7): `time` is 0, the others count up
//! from 1 in declaration order. Each 3.0 variable maps onto consecutive entries of the value
//! store, so both layers read and write the same store.

use crate::instance::CallError;
use crate::VariableTable;
use model_description::ScalarVariable;

/// The FMI 3.0 type names of the store's base types (Real, Integer, Boolean, String).
pub const TYPE_NAMES: [&str; 4] = ["Float64", "Int32", "Boolean", "String"];

/// One FMI 3.0 variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Its name: the scalar's name, or the array's (`Fz`, `tangent[1].Fx`).
    pub name: String,
    /// Its value reference.
    pub value_reference: u32,
    /// Where its values live.
    pub kind: VariableKind,
}

/// Where a 3.0 variable's values live.
#[derive(Debug, Clone, PartialEq)]
pub enum VariableKind {
    /// The independent variable `time` \[s\]: the instance's current communication point.
    Time,
    /// `len` consecutive store entries of base type `slot` (0 Real, 1 Integer, 2 Boolean,
    /// 3 String) from index `first`.
    Store {
        /// Base type of the store entries.
        slot: usize,
        /// Store index (the FMI 2.0 value reference) of the first element.
        first: u32,
        /// The array's dimensions, empty for a scalar.
        dims: Vec<usize>,
        /// The array's description (a scalar's is its table entry's).
        description: Option<String>,
    },
}

impl Variable {
    /// Number of values: 1 for a scalar and for `time`, the product of the dimensions for
    /// an array.
    pub fn len(&self) -> usize {
        match &self.kind {
            VariableKind::Time => 1,
            VariableKind::Store { dims, .. } => dims.iter().product(),
        }
    }

    /// Whether the variable holds no values (never: arrays have at least one element).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The 3.0 variables of a table, indexed by value reference.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    vars: Vec<Variable>,
}

/// One value of a 3.0 get or set call: `time`, or a store index.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Element {
    Time,
    Store(usize),
}

impl Layout {
    /// The 3.0 variables of `table`, in its declaration order after `time`.
    pub fn new(table: &VariableTable) -> Self {
        let mut vars = vec![Variable {
            name: "time".into(),
            value_reference: 0,
            kind: VariableKind::Time,
        }];
        let vars_of_table = table.variables();
        let arrays = table.arrays();
        let mut in_array = vec![false; vars_of_table.len()];
        let mut array_at = vec![None; vars_of_table.len()];
        for (k, a) in arrays.iter().enumerate() {
            for e in 0..a.len() as u32 {
                if let Some(p) = table.position(0, a.first + e) {
                    in_array[p] = true;
                    if e == 0 {
                        array_at[p] = Some(k);
                    }
                }
            }
        }
        let mut per_slot = [0u32; 4];
        for (p, v) in vars_of_table.iter().enumerate() {
            let slot = crate::table::slot(&v.kind);
            let vr_in_slot = per_slot[slot];
            per_slot[slot] += 1;
            let value_reference = vars.len() as u32;
            if let Some(k) = array_at[p] {
                let a = &arrays[k];
                vars.push(Variable {
                    name: a.name.clone(),
                    value_reference,
                    kind: VariableKind::Store {
                        slot: 0,
                        first: a.first,
                        dims: a.dims.clone(),
                        description: (!a.description.is_empty()).then(|| a.description.clone()),
                    },
                });
            } else if !in_array[p] {
                vars.push(Variable {
                    name: v.name.clone(),
                    value_reference,
                    kind: VariableKind::Store {
                        slot,
                        first: vr_in_slot,
                        dims: Vec::new(),
                        description: v.description.clone(),
                    },
                });
            }
        }
        Layout { vars }
    }

    /// The variables, in value-reference order.
    pub fn variables(&self) -> &[Variable] {
        &self.vars
    }

    /// The variable with value reference `vr`.
    pub fn get(&self, vr: u32) -> Option<&Variable> {
        self.vars.get(vr as usize)
    }

    /// The table entry of the first element of a store variable (its causality,
    /// variability, initial and unit are those of all its elements).
    pub fn first_scalar<'t>(
        &self,
        table: &'t VariableTable,
        v: &Variable,
    ) -> Option<&'t ScalarVariable> {
        match &v.kind {
            VariableKind::Time => None,
            VariableKind::Store { slot, first, .. } => table.lookup(*slot, *first),
        }
    }

    /// The values behind `vrs` for a call of `func` on type `slot`, in order: each 3.0
    /// variable's elements row-major. Refuses an unknown reference, a variable of another
    /// type, and a value count `n_values` other than the elements' total.
    pub(crate) fn elements(
        &self,
        func: &str,
        slot: usize,
        vrs: &[u32],
        n_values: usize,
    ) -> Result<Vec<Element>, CallError> {
        let mut out = Vec::with_capacity(n_values);
        for &vr in vrs {
            let var = self
                .get(vr)
                .ok_or_else(|| CallError::error(format!("{func}: unknown value reference {vr}")))?;
            match &var.kind {
                VariableKind::Time if slot == 0 => out.push(Element::Time),
                VariableKind::Store { slot: s, first, .. } if *s == slot => {
                    out.extend((0..var.len()).map(|e| Element::Store(*first as usize + e)))
                }
                other => {
                    let ty = match other {
                        VariableKind::Time => TYPE_NAMES[0],
                        VariableKind::Store { slot: s, .. } => TYPE_NAMES[*s],
                    };
                    return Err(CallError::error(format!(
                        "{func}: value reference {vr} is `{}`, a {ty} variable",
                        var.name
                    )));
                }
            }
        }
        if out.len() != n_values {
            return Err(CallError::error(format!(
                "{func}: nValues = {n_values}, but the {} value references hold {} values",
                vrs.len(),
                out.len()
            )));
        }
        Ok(out)
    }
}
