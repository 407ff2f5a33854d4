//! Every spelling the attributes accept, compiled and used.
use dh_derive::DhRobot;
use dh_model::Robot;
use dh_model::nalgebra::Vector2;

/// Constant expressions, degrees, integer literals, a prismatic joint with a fixed theta.
#[derive(DhRobot)]
#[dh(name = "demo", convention = "modified", gravity = [0, 0, -9.81])]
#[dh(units(length = "mm", mass = "g", angle = "deg"))]
#[dh(link(a = 0, alpha = 0, d = 100 + 50, mass = 2000 / 2, com = [0, 0, -10],
          inertia = [1e4, 1e4, 5e3, 0, 0, 0], limits = [-170, 170]))]
#[dh(link(joint = "prismatic", a = 25.0 * 2.0, alpha = -90, theta = 90, offset = -(10), mass = 500,
          inertia = [1e3, 1e3, 1e3, 0, 0, 0], lumped_inertia = false))]
struct Demo;

/// A generic struct gets a generic impl.
#[derive(DhRobot)]
#[dh(name = "pendulum", convention = "standard", gravity = [0.0, -9.81, 0.0])]
#[dh(link(a = 1.0, alpha = -FRAC_PI_2 + core::f64::consts::PI / 2.0 + std::f64::consts::FRAC_PI_4 - FRAC_PI_4, mass = 1.0))]
struct Pendulum<T> {
    _tag: core::marker::PhantomData<T>,
}

/// Generics named as the methods' own (`Real`, the scalar; `F`, whether arithmetic fuses) do
/// not collide with them.
#[derive(DhRobot)]
#[dh(name = "named-alike", convention = "standard", gravity = [0.0, -9.81, 0.0])]
#[dh(link(a = 1.0, mass = 1.0))]
struct NamedAlike<Real, const F: usize>(core::marker::PhantomData<Real>);

/// `Real` as the one generic: the rename must not depend on there being others.
#[derive(DhRobot)]
#[dh(name = "only-real", convention = "standard", gravity = [0.0, -9.81, 0.0])]
#[dh(link(a = 1.0, mass = 1.0))]
struct OnlyReal<Real>(core::marker::PhantomData<Real>);

fn main() {
    let q = Vector2::new(0.1, 0.02);
    let m = Demo.mass_matrix(&q);
    assert!(m[(0, 0)] > 0.0 && m[(1, 1)] > 0.0);
    assert_eq!(Demo.spec().links[0].d, 0.15);
    let p = Pendulum::<u8> { _tag: core::marker::PhantomData };
    let g = p.gravity_torques(&dh_model::nalgebra::Vector1::new(0.0_f64));
    assert!((g[0] - 9.81).abs() < 1e-12);
    let alike = NamedAlike::<u8, 3>(core::marker::PhantomData);
    let g = alike.gravity_torques(&dh_model::nalgebra::Vector1::new(0.0_f64));
    assert!((g[0] - 9.81).abs() < 1e-12);
    let only = OnlyReal::<u8>(core::marker::PhantomData);
    let g = only.gravity_torques(&dh_model::nalgebra::Vector1::new(0.0_f64));
    assert!((g[0] - 9.81).abs() < 1e-12);
}
