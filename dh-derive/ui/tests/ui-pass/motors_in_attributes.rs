use dh_derive::DhRobot;
use dh_model::Robot;
use dh_model::nalgebra::Vector2;

// A motor table as a nested call, and the joint-side keys, in attributes.
#[derive(DhRobot)]
#[dh(name = "geared", convention = "standard", gravity = [0.0, 0.0, -9.81])]
#[dh(link(a = 1.0, mass = 2.0, com = [-0.5, 0.0, 0.0],
          motor(inertia = 2.0e-4, gear_ratio = -50.0, viscous = 1.0e-3, coulomb = [0.4, -0.2])))]
#[dh(link(a = 0.5, mass = 1.0, armature = 0.1, viscous = 0.5, coulomb = 0.3))]
struct Geared;

fn main() {
    let spec = Geared.spec();
    assert!((spec.links[0].armature - 0.5).abs() < 1e-15);
    assert_eq!(spec.links[1].coulomb, [0.3, -0.3]);
    let f = Geared.friction_torques(&Vector2::new(2.0_f64, -1.0));
    // 2500 · 1e-3 · 2 + 50 · 0.4, and 0.5 · -1 - 0.3.
    assert!((f[0] - 25.0).abs() < 1e-12 && (f[1] + 0.8).abs() < 1e-12, "{f}");
    assert_eq!(Geared.friction_torques(&Vector2::<f64>::zeros()), Vector2::zeros());
}
