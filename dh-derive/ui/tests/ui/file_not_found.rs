use dh_derive::DhRobot;


#[derive(DhRobot)]
#[dh(spec = "no/such/robot.toml")]
struct Arm;

fn main() {}
