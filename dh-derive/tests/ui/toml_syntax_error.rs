use dh_derive::DhRobot;


#[derive(DhRobot)]
#[dh(spec = "../../../../dh-derive/tests/ui/data/syntax_error.toml")]
struct Arm;

fn main() {}
