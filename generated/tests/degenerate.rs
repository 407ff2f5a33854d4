//! A legal description whose mass matrix is singular at every configuration only after the
//! derivation's last simplification: joint 3's axis is joint 2's (link 2 has no length, twist
//! or offset, and no mass), so the two only ever add. Forward dynamics must then always be
//! `None` in the compiled code. It once divided by a constant zero and returned NaN, because
//! the zero pivot came to light only when the function was compacted, after the check for it.
//! A fuzz run of the command line found it (`verify/tests/cli_fuzz.rs`).

use dh_derive::DhRobot;
use dh_model::nalgebra::SVector;
use dh_model::{NumericModel, Robot};

#[derive(DhRobot)]
#[dh(name = "repeated-joint", convention = "standard", gravity = [0.0, 0.0, 9.8])]
#[dh(link(a = 1.0, mass = 1.0, com = [-0.5, 0.0, 0.0]))]
#[dh(link(a = 0.0))]
#[dh(link(a = 1.0, mass = 1.0, com = [-0.5, 0.0, 0.0]))]
struct RepeatedJoint;

#[test]
fn forward_dynamics_is_always_none_and_the_rest_still_holds() {
    let numeric = NumericModel::new(&RepeatedJoint.spec()).unwrap();
    assert!(
        numeric.degeneracy().is_some(),
        "the numeric model sees it singular"
    );
    for k in 0..20 {
        let x = k as f64 * 0.37;
        let q = SVector::<f64, 3>::new(x.sin(), 1.3 * x.cos(), -0.7 * x);
        let qd = SVector::<f64, 3>::new(0.2, -x.cos(), 0.5);
        let qdd = SVector::<f64, 3>::new(-0.4, 0.1 * x, 1.0);
        let tau = RepeatedJoint.inverse_dynamics(&q, &qd, &qdd);
        assert_eq!(RepeatedJoint.forward_dynamics(&q, &qd, &tau), None);
        let want = numeric.inverse_dynamics(q.as_slice(), qd.as_slice(), qdd.as_slice());
        for i in 0..3 {
            assert!(
                (tau[i] - want[i]).abs() < 1e-12,
                "joint {}: {} vs {}",
                i + 1,
                tau[i],
                want[i]
            );
        }
    }
}
