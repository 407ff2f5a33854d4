use dh_derive::DhRobot;


#[derive(DhRobot)]
#[dh(spec = "robot.toml", name = "arm")]
struct Arm;

fn main() {}
