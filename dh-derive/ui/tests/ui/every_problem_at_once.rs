use dh_derive::DhRobot;


#[derive(DhRobot)]
#[dh(name = "arm", convention = "sideways", gravity = [0.0, 0.0, -9.81])]
#[dh(link(a = 1.0, masss = 1.0))]
#[dh(link(a = 1.0, mass = 1.0, joint = "ball"))]
struct Arm;

fn main() {}
