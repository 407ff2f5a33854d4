use dh_derive::DhRobot;


#[derive(DhRobot)]
#[dh(name = "arm", convention = "standard", gravity = [0.0, 0.0, -9.81])]
#[dh(link(a = 1.0 / 0.0, mass = 1.0))]
struct Arm;

fn main() {}
