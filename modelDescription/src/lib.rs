//! Typed FMI 2.0 model description (`modelDescription.xml`): read, write, and check against
//! the rules of the standard (FMI 2.0.4, Modelica Association, 2022; chapter 2); and the
//! FMI 3.0 description ([`fmi3`]: read with [`ModelDescription3::from_xml`], checked with
//! [`ModelDescription3::validate`]; FMI 3.0.2, 2024, section 2.4). [`sniff_fmi_version`]
//! tells which of the two readers a file needs.
//!
//! This is the contract between the gust-uq units, which write their description from one
//! Rust variable table, and the co-simulation master, which imports any FMI 2.0 or 3.0 FMU.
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
//!
//! Names: the folder keeps the standard's file name (`modelDescription.xml`); Cargo
//! package names are lowercase with dashes, hence the package `model-description` and the
//! library `model_description`.

#![warn(missing_docs)]

mod error;
pub mod fmi3;
mod model;
mod structure;
pub mod validate;
mod variable;
mod xml;

pub use error::{ParseError, ParseErrorKind};
pub use fmi3::{
    forbidden_reason3, initial_rule3, Causality3, CoSimulation3, Dimension, Interface3,
    ModelDescription3, ModelStructure3, Rule3, Start3, Type3, TypeDefinition3, Unknown3, Variable3,
    Violation3,
};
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

/// The `fmiVersion` of a model description (e.g. "2.0" or "3.0"), read from the root
/// element's start tag without parsing the rest, so that an importer can choose
/// [`ModelDescription::from_xml`] or [`ModelDescription3::from_xml`].
///
/// ```
/// let xml = r#"<?xml version="1.0" encoding="UTF-8"?>
/// <fmiModelDescription fmiVersion="3.0" modelName="m" instantiationToken="t">
///   <this is="not read"/>"#;
/// assert_eq!(model_description::sniff_fmi_version(xml).unwrap(), "3.0");
/// ```
pub fn sniff_fmi_version(xml: &str) -> Result<String, ParseError> {
    xml::pull::root_version(xml)
}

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
        Self::from_xml(error::utf8(bytes)?)
    }

    /// Writes the description as a standard-conforming, indented, UTF-8 `modelDescription.xml`.
    ///
    /// Deterministic (the same description always gives the same text), and
    /// `from_xml(&md.to_xml()) == Ok(md)` for every description whose reals are not NaN and whose strings hold only characters XML 1.0 can carry.
    pub fn to_xml(&self) -> String {
        xml::write::write(self)
    }
}
