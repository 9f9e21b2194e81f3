//! FMI 2.0 import: the bound C API of a loaded FMI 2.0 binary ([`binding`]), the twin of
//! [`crate::fmi3::binding`]. The rest of the master sees FMI 2.0 variables as they are (the
//! FMI 3.0 ones through [`crate::fmi3::view`]).

pub mod binding;
