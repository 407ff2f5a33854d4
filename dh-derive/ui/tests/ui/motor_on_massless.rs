use dh_derive::DhRobot;

#[derive(DhRobot)]
#[dh(name = "arm", convention = "standard", gravity = [0.0, 0.0, -9.81])]
#[dh(link(a = 1.0, motor(inertia = 2.0e-4, gear_ratio = 62.6)))]
#[dh(link(a = 0.5))]
struct Arm;

fn main() {}
