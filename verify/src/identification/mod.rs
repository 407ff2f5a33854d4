//! Identification: from logged joint data to identified base parameters, and the exciting
//! trajectory that makes the problem well posed (Gautier; Swevers; Khalil & Dombre, ch. 12).
//!
//! The chain, each step its own file:
//! - [`fourier`]: periodic joint trajectories, at rest at the start and end of each period;
//! - [`excitation`]: their coefficients chosen to make the stacked base regressor well
//!   conditioned, within joint, velocity and acceleration bounds;
//! - [`simulate`]: the torques an arm would log along one, with noise and an encoder's steps;
//! - [`data`]: logged CSV, read one line at a time;
//! - [`filter`]: velocities and accelerations from positions (zero-phase low-pass, central
//!   differences);
//! - [`least_squares`]: weighted least squares on the stacked base regressor, streamed
//!   through faer's QR;
//! - [`identify`]: the whole run, its table, validation on a second log, the estimates file;
//! - [`plot`]: measured against predicted torques, and the residuals, as SVG;
//! - `search` (private): the excitation's optimiser, CMA-ES.
//!
//! [`model`] holds the robot: its base regressor as a [`dh_codegen::Tape`], evaluated per
//! sample without compiling anything, so that any description can be identified from the
//! command line.

pub mod data;
pub mod estimates;
pub mod excitation;
pub mod filter;
pub mod fourier;
pub mod identify;
pub mod least_squares;
pub mod model;
pub mod plot;
mod search;
pub mod simulate;

use std::fmt;

pub use data::DataError;
pub use model::Identifiable;

/// Why identification cannot go on; each says what is accepted.
#[derive(Debug, Clone, PartialEq)]
pub enum IdentificationError {
    /// The description cannot be modelled.
    Spec(String),
    /// The description has no mass, inertia, motor or friction: nothing to identify.
    NothingToIdentify,
    /// Bad data, at a file and line.
    Data(DataError),
    /// A bad option.
    Option(String),
    /// Too few samples for the unknowns.
    TooFewSamples {
        /// The file.
        file: String,
        /// Equations (joint rows) that reached the fit.
        rows: usize,
        /// Base parameters.
        base: usize,
    },
    /// The data do not excite every base parameter.
    RankDeficient {
        /// The file.
        file: String,
        /// The stacked regressor's condition number.
        condition_number: f64,
        /// The names weighing most in the combination left unexcited.
        direction: Vec<String>,
    },
    /// A file cannot be read or written.
    Io(String),
}

impl fmt::Display for IdentificationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IdentificationError::Spec(e) => write!(f, "{e}"),
            IdentificationError::NothingToIdentify => write!(
                f,
                "the description has no mass, inertia, motor or friction on any link, so there is nothing to identify; accepted: a description with its links' dynamic parameters (any values: they are what identification estimates)"
            ),
            IdentificationError::Data(e) => write!(f, "{e}"),
            IdentificationError::Option(e) => write!(f, "{e}"),
            IdentificationError::TooFewSamples { file, rows, base } => write!(
                f,
                "{file}: {rows} equations (one per joint and sample, after the filter's edges and the rows near zero speed are left out) for {base} base parameters; accepted: more equations than unknowns (many more, for estimates worth having)"
            ),
            IdentificationError::RankDeficient {
                file,
                condition_number,
                direction,
            } => write!(
                f,
                "{file}: the motion does not excite every base parameter (the stacked regressor's condition number is {condition_number:.3e}); the combination left unexcited is mostly {}. Accepted: a motion that moves every joint with varied velocities and accelerations, such as `dh-verify excite` writes",
                direction.join(", ")
            ),
            IdentificationError::Io(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for IdentificationError {}

impl From<DataError> for IdentificationError {
    fn from(e: DataError) -> Self {
        IdentificationError::Data(e)
    }
}
