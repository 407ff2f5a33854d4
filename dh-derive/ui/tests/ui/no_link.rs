use dh_derive::DhRobot;


#[derive(DhRobot)]
#[dh(name = "arm", convention = "standard", gravity = [0.0, 0.0, -9.81])]
struct Arm;

fn main() {}
