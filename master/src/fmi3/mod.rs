//! FMI 3.0 import (docs/design.md section 7.1): the bound C API ([`binding`]), the scalar
//! view that lets the rest of the master treat an FMI 3.0 FMU like an FMI 2.0 one
//! ([`view`]), and the typed values behind it ([`values`]).

pub mod binding;
pub mod values;
pub mod view;
