use dh_derive::DhRobot;


#[derive(DhRobot)]
#[dh(name = "arm", convention = "standard")]
#[dh(link(a = 1.0, mass = 1.0))]
struct Arm;

fn main() {}
