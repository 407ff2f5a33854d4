//! Robot descriptions and the numeric reference model of **dhrobot**.
//!
//! - [`RobotSpec`]: a Denavit–Hartenberg table and the links' inertia, parsed from TOML (or from
//!   `#[derive(DhRobot)]` attributes through [`raw::parse_raw`]), converted to SI units and
//!   validated with typed errors that name the place and say what is accepted.
//! - [`NumericModel`]: forward kinematics, Jacobian, Newton–Euler, `M`, Christoffel `C`, `G`,
//!   a Lagrangian by finite differences of the energies, forward dynamics: the reference that
//!   generated code is checked against.
//! - [`Robot`]: the trait the derive implements with straight-line code.
//!
//! `nalgebra` is re-exported, so a downstream crate needs no nalgebra of its own.

//!
//! Without the default `std` feature the crate is `no_std` (with `alloc`): it keeps the trait,
//! the description types and their validation, which is what generated code needs.

#![warn(missing_docs)]
#![cfg_attr(not(feature = "std"), no_std)]

extern crate alloc;

#[cfg(feature = "arbitrary")]
pub mod arbitrary;
pub mod closed_form;
pub mod error;
#[cfg(feature = "std")]
pub mod ik;
#[cfg(feature = "std")]
pub mod numeric;
pub mod parameters;
pub mod placement;
pub mod raw;
pub mod robot;
pub mod spec;
#[cfg(feature = "std")]
mod toml_source;

pub use closed_form::{ClosedFormIk, ClosedFormPositionIk, IkBranches};
pub use dh_runtime::{dispatches, set_dispatch};
#[cfg(feature = "std")]
pub use error::SpecError;
pub use error::{Diagnostic, LineColumn, Located, ModelError, Place, Problem, Unlocated};
pub use nalgebra;
#[cfg(feature = "std")]
pub use numeric::NumericModel;
pub use parameters::{BaseParameters, Parameters};
pub use placement::Placement;
pub use robot::{PIVOT_TOLERANCE, Robot};
pub use spec::{
    Convention, JointKind, LinkSpec, RobotSpec, ValidSpec, inertia_entries, inertia_from_entries,
};

/// What generated code names at run time (dh-runtime's arithmetic, sines and dispatch): not
/// part of the documented API, free to change in any release.
#[doc(hidden)]
pub mod __private {
    pub use dh_runtime::__private::*;
}
