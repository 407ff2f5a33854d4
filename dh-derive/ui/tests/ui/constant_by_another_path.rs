use dh_derive::DhRobot;

mod my {
    pub mod weird {
        pub mod path {
            pub const PI: f64 = 3.0;
        }
    }
}

#[derive(DhRobot)]
#[dh(name = "arm", convention = "standard", gravity = [0.0, 0.0, -9.81])]
#[dh(link(a = 1.0, mass = 1.0, alpha = my::weird::path::PI))]
#[dh(link(a = 1.0, mass = 1.0, alpha = core::f32::consts::PI))]
struct Arm;

fn main() {}
