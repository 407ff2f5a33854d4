//! The robot as identification sees it: its base regressor flattened for fast evaluation, the
//! base parameters' names and expressions, and the values the description itself gives them.

use dh_codegen::{Method, SymbolicModel, Tape};
use dh_model::parameters::{PARAMETER_KINDS, PER_JOINT, parameter_names};
use dh_model::{JointKind, RobotSpec, ValidSpec};

use super::IdentificationError;

/// Full-parameter kinds that no physical arm has negative: the diagonal of a link's inertia
/// about its frame's origin, its mass, its armature, its viscous and Coulomb coefficients.
const NONNEGATIVE_KINDS: [&str; 7] = ["XX", "YY", "ZZ", "M", "Ia", "Fv", "Fc"];

/// A described robot, ready to identify: see the module documentation.
#[derive(Debug, Clone)]
pub struct Identifiable {
    spec: RobotSpec,
    names: Vec<String>,
    expressions: Vec<String>,
    spec_values: Vec<f64>,
    nonnegative: Vec<bool>,
    regressor: Tape,
}

impl Identifiable {
    /// Derives the base regressor of `spec`. An error if the description has no dynamics to
    /// identify (no mass, inertia, motor or friction anywhere).
    pub fn new(spec: &ValidSpec) -> Result<Identifiable, IdentificationError> {
        let model =
            SymbolicModel::new(spec).map_err(|e| IdentificationError::Spec(e.to_string()))?;
        let base = model
            .generated()
            .base_parameters()
            .expect("dh-verify builds dh-codegen with its base-parameters feature")
            .clone();
        if base.columns.is_empty() {
            return Err(IdentificationError::NothingToIdentify);
        }
        let full = parameter_names(spec.dof());
        let names = base.names();
        let expressions = base
            .combinations
            .iter()
            .map(|terms| expression(terms, &full))
            .collect();
        let nonnegative = base
            .combinations
            .iter()
            .map(|terms| {
                terms.iter().all(|&(k, c)| {
                    c > 0.0 && NONNEGATIVE_KINDS.contains(&PARAMETER_KINDS[k % PER_JOINT])
                })
            })
            .collect();
        Ok(Identifiable {
            spec_values: base.to_base(&spec.parameters()),
            spec: spec.spec().clone(),
            names,
            expressions,
            nonnegative,
            regressor: model.tape(Method::BaseRegressor),
        })
    }

    /// The description.
    pub fn spec(&self) -> &RobotSpec {
        &self.spec
    }

    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.spec.dof()
    }

    /// The number of base parameters.
    pub fn base_count(&self) -> usize {
        self.names.len()
    }

    /// The base parameters' names (`ZZR1`, `Fv2`, …), in the regressor's column order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Each base parameter in the full parameters: `ZZR1 = ZZ1 + Ia1 + YY2 + …`.
    pub fn expressions(&self) -> &[String] {
        &self.expressions
    }

    /// The base parameters of the description itself.
    pub fn spec_values(&self) -> &[f64] {
        &self.spec_values
    }

    /// Whether base parameter `b` is a positive sum of quantities that no physical arm has
    /// negative (masses, armatures, friction coefficients, diagonal inertias), so that a
    /// negative estimate of it is physically impossible.
    pub fn must_be_nonnegative(&self, b: usize) -> bool {
        self.nonnegative[b]
    }

    /// Whether joint `j`'s torque has a Coulomb friction term (`Fc` or `Fo` among the base
    /// parameters): its sign flips with the velocity's, so rows near zero speed are unreliable.
    pub fn has_coulomb(&self, j: usize) -> bool {
        let (c, o) = (format!("Fc{}", j + 1), format!("Fo{}", j + 1));
        self.names.iter().any(|n| *n == c || *n == o)
    }

    /// Each joint's range: the description's limits, else one turn either side for a
    /// revolute joint; `None` for a prismatic joint without limits.
    pub fn joint_ranges(&self) -> Vec<Option<(f64, f64)>> {
        self.spec
            .links
            .iter()
            .map(|l| match (l.limits, l.joint) {
                (Some(r), _) => Some(r),
                (None, JointKind::Revolute) => Some((-std::f64::consts::PI, std::f64::consts::PI)),
                (None, JointKind::Prismatic) => None,
            })
            .collect()
    }

    /// An evaluator of the base regressor with its own work space (one per thread).
    pub fn evaluator(&self) -> RegressorEvaluator<'_> {
        RegressorEvaluator {
            tape: &self.regressor,
            scratch: self.regressor.scratch(),
        }
    }
}

/// Evaluates `Y_b(q, q̇, q̈)` into a caller's buffer, without allocating.
#[derive(Debug)]
pub struct RegressorEvaluator<'a> {
    tape: &'a Tape,
    scratch: Vec<f64>,
}

impl RegressorEvaluator<'_> {
    /// `Y_b`, `n × B` row-major, into `out`.
    pub fn evaluate(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], out: &mut [f64]) {
        self.tape.evaluate(&[q, qd, qdd], &mut self.scratch, out);
    }
}

/// `ZZ1 + Ia1 + YY2 - 0.186451 M2`: a base parameter's combination, written for a reader.
fn expression(terms: &[(usize, f64)], names: &[String]) -> String {
    let mut out = String::new();
    for (k, &(p, c)) in terms.iter().enumerate() {
        let (sign, magnitude) = if c < 0.0 { ("-", -c) } else { ("+", c) };
        match (k, sign) {
            (0, "-") => out.push('-'),
            (0, _) => {}
            _ => {
                out.push(' ');
                out.push_str(sign);
                out.push(' ');
            }
        }
        // Six significant digits: fixed for everyday sizes, exponent for tiny or huge ones.
        if magnitude != 1.0 {
            if (1e-3..1e6).contains(&magnitude) {
                out.push_str(&format!("{magnitude:.6} "));
            } else {
                out.push_str(&format!("{magnitude:.5e} "));
            }
        }
        out.push_str(&names[p]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::expression;

    #[test]
    fn expressions_read_as_sums_with_their_coefficients() {
        let names: Vec<String> = ["ZZ1", "Ia1", "M2", "MX3"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        assert_eq!(
            expression(&[(0, 1.0), (1, 1.0), (2, -0.186451), (3, 2.5e-7)], &names),
            "ZZ1 + Ia1 - 0.186451 M2 + 2.50000e-7 MX3"
        );
        assert_eq!(expression(&[(2, -1.0)], &names), "-M2");
    }
}
