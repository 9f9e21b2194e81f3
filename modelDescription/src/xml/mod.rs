//! XML reading and writing of the model description.

pub(crate) mod pull;
pub(crate) mod read;
pub(crate) mod text;
pub(crate) mod write;
pub mod writer;
