use dh_derive::DhRobot;

#[derive(DhRobot)]
#[dh(name = "arm", convention = "standard", gravity = [0.0, 0.0, -9.81])]
#[dh(link(a = 1.0, mass = 2.5, motor(inertia = 2.0e-4, gear_ratio = 0.0)))]
struct Arm;

fn main() {}
