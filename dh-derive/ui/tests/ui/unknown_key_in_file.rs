use dh_derive::DhRobot;


#[derive(DhRobot)]
#[dh(spec = "data/unknown_key.toml")]
struct Arm;

fn main() {}
