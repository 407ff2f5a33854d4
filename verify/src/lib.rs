//! The verification suite of dhrobot: the properties generated code must have, checked
//! against the numeric reference model and the physics ([`properties`]).

#![warn(missing_docs)]

pub mod properties;
