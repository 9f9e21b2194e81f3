//! The `dependencies` of `ModelStructure` (FMI 2.0.4 section 2.2.8, FMI 3.0 section 2.4.8),
//! derived from what this layer and the unit do (docs/design.md section 2):
//!
//! - Outputs at communication points depend on no input: the layer computes outputs only in
//!   [`Unit::initialize`](crate::Unit::initialize) (Initialization Mode) and in
//!   [`Unit::do_step`](crate::Unit::do_step); an input set after a step is read by the next
//!   step, and the outputs keep their values until then. So every `Outputs/Unknown` (FMI 3.0
//!   `<Output>`) says `dependencies=""`: no direct feedthrough.
//! - Initial unknowns depend on what the unit's initialisation reads. A unit declares which
//!   inputs that is, per unknown ([`TableBuilder::depends_at_init`]); the unknown then depends
//!   on those inputs and on every variable with `initial="exact"` (the parameters: the layer
//!   cannot tell which the unit reads, and all of them is a safe superset), and in FMI 3.0 also
//!   on the independent variable `time` (the start time). An undeclared initial unknown keeps
//!   the attribute absent, which means "depends on all knowns" — except in a unit without
//!   inputs, where the parameters (and `time`) are all the knowns there are, so the list is
//!   written out for every initial unknown.

use crate::table::Handle;
use crate::TableBuilder;
use model_description::{Causality, Initial, ScalarVariable};

/// Whether `v` is an unknown of Initialization Mode that `ModelStructure/InitialUnknowns`
/// lists: an output computed at initialisation (initial approx or calculated) or a
/// calculated parameter.
pub(crate) fn is_initial_unknown(v: &ScalarVariable) -> bool {
    v.causality == Causality::CalculatedParameter
        || (v.causality == Causality::Output
            && matches!(
                v.effective_initial(),
                Some(Initial::Approx | Initial::Calculated)
            ))
}

impl TableBuilder {
    /// Declares that the initialisation computes each of `unknowns` (outputs, declared
    /// before) from the inputs `inputs` (declared before) and the parameters, and from no
    /// other input. Repeated calls for one unknown add inputs. Panics when an unknown is not
    /// an initial unknown or an input is not an input: that is a mistake in the unit's
    /// declaration.
    pub fn depends_at_init<U, I>(&mut self, unknowns: &[U], inputs: &[I])
    where
        U: Copy + Into<Handle>,
        I: Copy + Into<Handle>,
    {
        let inputs: Vec<usize> = inputs
            .iter()
            .map(|&i| {
                let p = self.position_of(i.into());
                let v = &self.variables()[p];
                assert!(
                    v.causality == Causality::Input,
                    "depends_at_init: `{}` is not an input",
                    v.name
                );
                p
            })
            .collect();
        for &u in unknowns {
            let p = self.position_of(u.into());
            let v = &self.variables()[p];
            assert!(
                is_initial_unknown(v),
                "depends_at_init: `{}` is not an initial unknown (an output with initial \
                 calculated or approx, or a calculated parameter)",
                v.name
            );
            self.init_inputs(p).extend(inputs.iter().copied());
        }
    }
}
