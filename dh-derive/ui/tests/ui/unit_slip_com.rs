use dh_derive::DhRobot;


#[derive(DhRobot)]
#[dh(name = "arm", convention = "standard", gravity = [0.0, 0.0, -9.81])]
#[dh(link(a = 0.5, mass = 1.0, com = [250.0, 0.0, 0.0]))]
struct Arm;

fn main() {}
