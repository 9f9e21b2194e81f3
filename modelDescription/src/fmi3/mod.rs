//! FMI 3.0 model descriptions: the types ([`model`]), reading
//! ([`ModelDescription3::from_xml`]) and the rules of the standard
//! ([`ModelDescription3::validate`]). The master imports FMI 3.0 FMUs through these; the units
//! write their FMI 3.0 description with `fmi-export` from the same variable table as the 2.0
//! one.

pub mod model;
mod read;
pub mod rules;
pub mod validate;

pub use model::{
    CoSimulation3, Dimension, Interface3, ModelDescription3, ModelStructure3, Start3, Type3,
    TypeDefinition3, Unknown3, Variable3,
};
pub use rules::{forbidden_reason3, initial_rule3, Causality3};
pub use validate::{Rule3, Violation3};

use crate::error::{utf8, ParseError};

impl ModelDescription3 {
    /// Reads an FMI 3.0 `modelDescription.xml` (UTF-8 text; a leading byte-order mark is
    /// ignored).
    ///
    /// The schema's structure and value types are checked here (numeric start values
    /// against their type's range, array dimensions, hexadecimal Binary starts); the
    /// standard's further rules are checked by [`ModelDescription3::validate`].
    ///
    /// ```
    /// use model_description::{Dimension, ModelDescription3, Start3, Type3};
    ///
    /// let md = ModelDescription3::from_xml(r#"<fmiModelDescription fmiVersion="3.0"
    ///     modelName="m" instantiationToken="{1}">
    ///   <CoSimulation modelIdentifier="m"/>
    ///   <ModelVariables>
    ///     <Float64 name="time" valueReference="0" causality="independent"/>
    ///     <Int8 name="k" valueReference="1" causality="output" variability="discrete"
    ///           initial="exact" start="-3 4">
    ///       <Dimension start="2"/>
    ///     </Int8>
    ///   </ModelVariables>
    ///   <ModelStructure><Output valueReference="1"/></ModelStructure>
    /// </fmiModelDescription>"#).unwrap();
    /// let k = md.variable("k").unwrap();
    /// assert_eq!((k.ty, &k.dimensions), (Type3::Int8, &vec![Dimension::Start(2)]));
    /// assert_eq!(k.start, Some(Start3::Integer(vec![-3, 4])));
    /// ```
    pub fn from_xml(xml: &str) -> Result<Self, ParseError> {
        read::read(xml)
    }

    /// Reads an FMI 3.0 `modelDescription.xml` from bytes, which must be UTF-8.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, ParseError> {
        Self::from_xml(utf8(bytes)?)
    }
}
