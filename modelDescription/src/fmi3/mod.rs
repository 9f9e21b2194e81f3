//! FMI 3.0 model descriptions: the types ([`model`]), reading (`read`) and the rules of the
//! standard ([`validate`]). The master imports FMI 3.0 FMUs through these; the units write
//! their FMI 3.0 description with `fmi-export` from the same variable table as the 2.0 one.

pub mod model;

pub use model::{
    Causality3, CoSimulation3, Dimension, Interface3, ModelDescription3, ModelStructure3,
    Start3, Type3, TypeDefinition3, Unknown3, Variable3,
};
