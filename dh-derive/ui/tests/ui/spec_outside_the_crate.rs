use dh_derive::DhRobot;


#[derive(DhRobot)]
#[dh(spec = "/etc/robot.toml")]
struct Absolute;

#[derive(DhRobot)]
#[dh(spec = "robots/../../elsewhere/robot.toml")]
struct Climbing;

fn main() {}
