//! The FMI 3.0 Co-Simulation layer (FMI 3.0 standard, sections 2 and 4; docs/design.md
//! section 2): the same [`Unit`](crate::Unit), variable table, value store, state machine,
//! guards and FMU-state code as the FMI 2.0 layer, behind the `fmi3` C API.
//!
//! [`export_fmu!`](crate::export_fmu) exports these functions next to the `fmi2` ones from
//! the same library (the names do not clash), so one binary serves the 2.0 and the 3.0
//! archive. The 3.0 description differs from the 2.0 one in its variables only: the Real
//! arrays of the table ([`TableBuilder::array`](crate::TableBuilder::array)) are one
//! `Float64` with `<Dimension>`s each, there is the independent variable `time`, and value
//! references are unique across types ([`layout`]).

pub mod abi;
pub mod description;
pub mod entry;
mod export;
mod export_refused;
pub mod layout;

use crate::{UnitInfo, VariableTable};
use layout::Layout;
use std::ffi::{CStr, CString};

/// The FMI 3.0 face of a unit: its variables, `modelDescription.xml` and
/// `instantiationToken`.
pub struct Fmi3Description {
    layout: Layout,
    xml: CString,
    token: String,
}

impl Fmi3Description {
    /// Derives the 3.0 variables, description and token from the table.
    pub fn new(info: &UnitInfo, table: &VariableTable) -> Self {
        let layout = Layout::new(table);
        let (xml, token) = description::model_description(info, table, &layout);
        Fmi3Description {
            layout,
            xml: CString::new(xml).expect("XML has no NUL byte"),
            token,
        }
    }

    /// The 3.0 variables, by value reference.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// `modelDescription.xml` (FMI 3.0) as a C string.
    pub fn xml(&self) -> &CStr {
        &self.xml
    }

    /// The `instantiationToken` `fmi3InstantiateCoSimulation` must be given.
    pub fn token(&self) -> &str {
        &self.token
    }
}
