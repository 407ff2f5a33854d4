//! The verification suite of dhrobot: the properties generated code must have, checked
//! against the numeric reference model and the physics ([`properties`]); the paper the
//! project starts from, transcribed ([`paper`]), audited ([`audit`]) and reproduced
//! ([`reproduce`]) along its line trace ([`trajectory`]).

#![warn(missing_docs)]

pub mod audit;
pub mod identification;
pub mod paper;
/// The properties generated code must have ([`dh_check::properties`], re-exported).
pub use dh_check::properties;
pub mod reproduce;
pub mod review;
pub mod states;
pub mod trajectory;
