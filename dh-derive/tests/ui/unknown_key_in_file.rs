use dh_derive::DhRobot;


#[derive(DhRobot)]
#[dh(spec = "../../../../dh-derive/tests/ui/data/unknown_key.toml")]
struct Arm;

fn main() {}
