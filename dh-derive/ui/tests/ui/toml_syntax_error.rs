use dh_derive::DhRobot;


#[derive(DhRobot)]
#[dh(spec = "data/syntax_error.toml")]
struct Arm;

fn main() {}
