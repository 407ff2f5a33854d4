//! The code this crate compiles for `MyArm`, checked against an independent Newton–Euler
//! model and the physics on random states within the arm's joint limits.
//! `PROPTEST_CASES=2000 cargo test` checks more states.

use my_arm::MyArm;

#[test]
fn my_arm_holds() {
    dh_check::assert_parameters_hold(MyArm, &dh_check::Config::default());
}
