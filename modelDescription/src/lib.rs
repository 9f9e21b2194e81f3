//! Typed FMI 2.0 model description (`modelDescription.xml`): read, write, and check against
//! the rules of the standard (FMI 2.0.4, Modelica Association, 2022; chapter 2).
//!
//! This is the contract between the gust-uq units, which write their description from one
//! Rust variable table, and the co-simulation master, which imports any FMI 2.0 FMU.
//!
//! ```
//! use model_description::*;
//!
//! let mut md = ModelDescription {
//!     model_name: "Dahlquist".into(),
//!     guid: "{8c4e810f-3df3-4a00-8276-176fa3c9f000}".into(),
//!     co_simulation: Some(CoSimulation { model_identifier: "dahlquist".into(), ..Default::default() }),
//!     ..Default::default()
//! };
//! md.model_variables = vec![
//!     ScalarVariable::new("x", 0, VariableKind::Real(RealAttributes { start: Some(1.0), ..Default::default() }))
//!         .with(Causality::Output, Variability::Continuous)
//!         .with_initial(Some(Initial::Exact)),
//! ];
//! md.model_structure = ModelStructure::derive(&md.model_variables);
//! assert_eq!(md.validate(), Ok(()));
//! let back = ModelDescription::from_xml(&md.to_xml()).unwrap();
//! assert_eq!(back, md);
//! ```
//!
//! Reading uses quick-xml's pull parser (linear, with line/column in every error), the
//! FMI enumerations are (de)serialized through serde, and every type derives
//! `Serialize`/`Deserialize` for other formats (JSON reports, caches).

#![warn(missing_docs)]

mod error;
pub mod fmi3;
mod model;
mod structure;
pub mod validate;
mod variable;
mod xml;

pub use error::{ParseError, ParseErrorKind};
pub use model::{
    BaseUnit, Category, CoSimulation, DefaultExperiment, DisplayUnit, EnumItem, Lookup,
    ModelDescription, ModelExchange, NamingConvention, SimpleType, SimpleTypeKind, UnitDefinition,
};
pub use structure::{DependencyKind, ModelStructure, Unknown};
pub use validate::names::check_structured_name;
pub use validate::{Rule, RuleViolation};
pub use variable::{
    forbidden_reason, initial_rule, Causality, EnumerationAttributes, Initial, InitialRule,
    IntegerAttributes, RealAttributes, ScalarVariable, ValueKind, Variability, VariableKind,
};
pub use xml::writer as xml_writer;

impl ModelDescription {
    /// Reads a `modelDescription.xml` (UTF-8 text; a leading byte-order mark is ignored).
    ///
    /// Only well-formedness and the schema's structure and value types are checked here;
    /// the standard's further rules are checked by [`ModelDescription::validate`].
    pub fn from_xml(xml: &str) -> Result<Self, ParseError> {
        xml::read::read(xml)
    }

    /// Reads a `modelDescription.xml` from bytes, which must be UTF-8 as FMI 2.0 requires.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, ParseError> {
        match std::str::from_utf8(bytes) {
            Ok(text) => Self::from_xml(text),
            Err(e) => {
                let valid = std::str::from_utf8(&bytes[..e.valid_up_to()]).unwrap_or_default();
                Err(ParseError::at(
                    valid,
                    valid.len(),
                    ParseErrorKind::Encoding(e.to_string()),
                ))
            }
        }
    }

    /// Writes the description as a standard-conforming, indented, UTF-8 `modelDescription.xml`.
    ///
    /// Deterministic (the same description always gives the same text), and
    /// `from_xml(&md.to_xml()) == Ok(md)` for every description whose reals are not NaN and whose strings hold only characters XML 1.0 can carry.
    pub fn to_xml(&self) -> String {
        xml::write::write(self)
    }
}
