use dh_derive::DhRobot;


#[derive(DhRobot)]
struct Arm;

fn main() {}
