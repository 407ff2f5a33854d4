//! The audit of the paper: each claim against the generated models of `paper-2r-point-mass`
//! (the arm of eq. (13)–(14)) and `paper-2r` (Table 1), with a verdict and the number that
//! shows it. `docs/paper-errata.md` lists the same findings; `verify/tests/paper_audit.rs`
//! asserts each verdict.

use std::f64::consts::PI;

use dh_codegen::SymbolicModel;
use dh_generated::{Paper2R, Paper2RPointMass};
use dh_model::nalgebra::{Matrix2, Matrix4, Vector2, Vector3};
use dh_model::{Convention, Robot, RobotSpec};

use crate::paper::{self, MatlabError, PointMassArm, R1, R2};
use crate::trajectory;

/// Whether a claim holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// It holds.
    Holds,
    /// It does not.
    Fails,
}

/// One audited claim.
#[derive(Debug, Clone)]
pub struct Finding {
    /// A short identifier (also the test's name).
    pub id: &'static str,
    /// What the paper says or does.
    pub claim: &'static str,
    /// The verdict.
    pub verdict: Verdict,
    /// The numbers that show it.
    pub evidence: String,
}

const INCH: f64 = 0.0254;

fn deg(d: f64) -> f64 {
    d * PI / 180.0
}

fn v2(a: [f64; 2]) -> Vector2<f64> {
    Vector2::new(a[0], a[1])
}

fn verdict(holds: bool) -> Verdict {
    if holds {
        Verdict::Holds
    } else {
        Verdict::Fails
    }
}

/// The point-mass arm of the generated models, in the paper's angles.
fn point_mass() -> (Paper2RPointMass, PointMassArm) {
    (Paper2RPointMass, PointMassArm::paper())
}

/// Eq. (2)–(4) against the generated forward kinematics.
pub fn forward_kinematics() -> Finding {
    let (robot, _) = point_mass();
    let mut worst: f64 = 0.0;
    for (a, b) in [(25.0, 45.0), (-130.0, 80.0), (10.0, -170.0), (77.0, 3.0)] {
        let (t1, t2) = (deg(a), deg(b));
        let printed = paper::eq2(R1 * INCH, R2 * INCH, t1, t2);
        let generated = robot.forward_kinematics(&Vector2::new(t1, t2));
        worst = worst.max((printed - generated).amax());
        let (x, y) = paper::eq3_4(R1, R2, t1, t2);
        worst = worst.max(
            (x * INCH - generated[(0, 3)])
                .abs()
                .max((y * INCH - generated[(1, 3)]).abs()),
        );
    }
    let (x, y) = paper::eq3_4(R1, R2, deg(25.0), deg(45.0));
    Finding {
        id: "forward_kinematics",
        claim: "eq. (2)-(4): the pose and position of the end effector",
        verdict: verdict(worst < 1e-12),
        evidence: format!(
            "eq. (2) and (3)-(4) equal the generated FK to {worst:.1e} m at four states; at 25°, 45°: x = {x:.4} in, y = {y:.4} in"
        ),
    }
}

/// Eq. (1) against Craig's `Rx Tx Rz Tz` product.
pub fn eq1_matrix() -> Finding {
    let (alpha, r, theta, d) = (0.3, 1.2, 0.7, 0.5);
    let printed = paper::eq1(alpha, r, theta, d);
    let product = Matrix4::new_rotation(Vector3::x() * alpha)
        * Matrix4::new_translation(&Vector3::new(r, 0.0, 0.0))
        * Matrix4::new_rotation(Vector3::z() * theta)
        * Matrix4::new_translation(&Vector3::new(0.0, 0.0, d));
    let diff = printed - product;
    let (i, j) = diff.iamax_full();
    Finding {
        id: "eq1_matrix",
        claim: "eq. (1): the matrix of Rot_x(α) Trans_x(r) Rot_z(θ) Trans_z(d)",
        verdict: verdict(diff.amax() < 1e-12),
        evidence: format!(
            "entry ({}, {}) is printed -cos(α) d = {:.4}; the product gives +cos(α) d = {:.4} (α = 0.3, d = 0.5); the other entries agree. With Table 2's d = 0 the slip has no effect.",
            i + 1,
            j + 1,
            printed[(i, j)],
            product[(i, j)]
        ),
    }
}

/// Whether eq. (1) with Table 2 yields eq. (2), and which convention does.
pub fn table2_convention() -> Finding {
    let (t1, t2) = (deg(25.0), deg(45.0));
    let chained = paper::eq1_with_table2(R1, R2, t1, t2);
    let eq2 = paper::eq2(R1, R2, t1, t2);
    // The generated models: standard DH with a_i = r_i (the bundled spec), and modified DH
    // reading Table 2's r_{i-1} column as printed.
    let standard = Paper2RPointMass.forward_kinematics(&Vector2::new(t1, t2)) / INCH;
    let mut modified_spec = Paper2RPointMass.spec();
    modified_spec.convention = Convention::Modified;
    let modified = SymbolicModel::new(&modified_spec)
        .expect("a valid spec")
        .forward_kinematics(&[t1, t2])
        / INCH;
    let pos = |m: &Matrix4<f64>| (m[(0, 3)], m[(1, 3)]);
    let (cx, cy) = pos(&chained);
    let (ex, ey) = pos(&eq2);
    let (sx, sy) = (standard[(0, 3)], standard[(1, 3)]);
    let (mx, my) = pos(&modified);
    Finding {
        id: "table2_convention",
        claim: "eq. (1) with Table 2 gives eq. (2)",
        verdict: verdict((chained - eq2).amax() < 1e-9),
        evidence: format!(
            "at 25°, 45°: eq. (1) chained over Table 2 puts the end effector at ({cx:.4}, {cy:.4}) in, eq. (2) at ({ex:.4}, {ey:.4}) in. \
             Eq. (1) is the modified (Craig) convention, whose r_(i-1) moves frame i before joint i turns; the generated modified-DH model of Table 2 agrees with the chain, ({mx:.4}, {my:.4}) in. \
             Eq. (2) is the standard (distal) convention with a_i = r_i: the generated standard model gives ({sx:.4}, {sy:.4}) in."
        ),
    }
}

/// Eq. (5) recovers the FK example's θ2.
pub fn eq5() -> Finding {
    let (x, y) = paper::eq3_4(R1, R2, deg(25.0), deg(45.0));
    let [a, b] = paper::eq5(x, y, R1, R2);
    Finding {
        id: "eq5",
        claim: "eq. (5): θ2 = ±acos((x² + y² - r1² - r2²) / 2 r1 r2)",
        verdict: verdict((a - deg(45.0)).abs() < 1e-12 && (b + deg(45.0)).abs() < 1e-12),
        evidence: format!(
            "at the FK example's point it gives θ2 = {:.6}° and {:.6}°",
            a.to_degrees(),
            b.to_degrees()
        ),
    }
}

/// Eq. (6) against the FK example and the MATLAB program.
pub fn eq6() -> Finding {
    let (t1, t2) = (deg(25.0), deg(45.0));
    let (x, y) = paper::eq3_4(R1, R2, t1, t2);
    let printed = paper::eq6(x, y, R1, R2, t2);
    let matlab = y.atan2(x) - (R2 * t2.sin()).atan2(R1 + R2 * t2.cos());
    // And through the generated FK: the recovered angles must reproduce the point.
    let back = Paper2RPointMass.forward_kinematics(&Vector2::new(printed, t2)) / INCH;
    Finding {
        id: "eq6",
        claim: "eq. (6): θ1 = atan2(x, y) - atan2(k1, k2), and the MATLAB program computes the same",
        verdict: verdict((printed - t1).abs() < 1e-9),
        evidence: format!(
            "at the FK example (θ1 = 25°) eq. (6) gives θ1 = {:.4}°, which the generated FK puts at ({:.3}, {:.3}) in instead of ({x:.3}, {y:.3}); \
             the MATLAB program's atan2(Y, X) - atan2(k2, k1) gives {:.4}°. Eq. (6) has both atan2 calls' arguments swapped, which in the first quadrant returns -θ1; the code is right.",
            printed.to_degrees(),
            back[(0, 3)],
            back[(1, 3)],
            matlab.to_degrees()
        ),
    }
}

/// The MATLAB forward-kinematics program.
pub fn matlab_fk() -> Finding {
    let printed = paper::matlab_fk(true);
    let (x, y) = paper::matlab_fk(false).expect("the unwrapped program runs");
    let generated = Paper2RPointMass.forward_kinematics(&Vector2::new(deg(25.0), deg(45.0))) / INCH;
    Finding {
        id: "matlab_fk",
        claim: "Experiment 1's MATLAB program computes X, Y",
        verdict: verdict(printed.is_ok() && (x - generated[(0, 3)]).abs() < 1e-12),
        evidence: format!(
            "as printed, the comment `% compute x` wraps and leaves `coordinates` on a line of its own: MATLAB stops ({printed:?}). \
             Read as a typesetting wrap it runs: X = {x:.4} in, Y = {y:.4} in, as the generated FK ({:.4}, {:.4}).",
            generated[(0, 3)],
            generated[(1, 3)]
        ),
    }
}

/// The MATLAB inverse-kinematics program.
pub fn matlab_ik() -> Finding {
    let printed = paper::matlab_ik(false);
    let (t1, t2) = paper::matlab_ik(true).expect("the corrected program runs");
    let mut worst: f64 = 0.0;
    for (k, (px, py)) in paper::line_points().into_iter().enumerate() {
        let pose =
            Paper2RPointMass.forward_kinematics(&Vector2::new(deg(t1[k]), deg(t2[k]))) / INCH;
        worst = worst.max((pose[(0, 3)] - px).abs().max((pose[(1, 3)] - py).abs()));
    }
    let error = match &printed {
        Err(MatlabError::NonSquarePower { line, rows, cols }) => {
            format!("`{line}` squares a {rows}×{cols} matrix with `^`")
        }
        other => format!("{other:?}"),
    };
    Finding {
        id: "matlab_ik",
        claim: "Experiment 2's MATLAB program runs as written",
        verdict: verdict(printed.is_ok()),
        evidence: format!(
            "it stops: {error}, and MATLAB's `^` needs a square matrix. With `c2.^2` it runs, and the generated FK puts its angles on the ten line points to {worst:.1e} in."
        ),
    }
}

/// The Arduino tables against the MATLAB program.
pub fn arduino_tables() -> Finding {
    let (t1, t2) = paper::matlab_ik(true).expect("the corrected program runs");
    let worst = (0..10)
        .map(|k| {
            (t1[k] - paper::ARDUINO_THETA1[k])
                .abs()
                .max((t2[k] - paper::ARDUINO_THETA2[k]).abs())
        })
        .fold(0.0, f64::max);
    Finding {
        id: "arduino_tables",
        claim: "the Arduino angle tables come from the MATLAB program",
        verdict: verdict(worst < 5e-5 + 1e-9),
        evidence: format!(
            "every entry equals the corrected MATLAB program's angle (θ2 on the positive elbow branch) in degrees, rounded to 4 decimals: largest difference {worst:.1e}°. \
             The program itself leaves radians in THETA1D and THETA2D; the conversion to degrees is not in the printed code."
        ),
    }
}

/// What storing the tables as `int` costs.
pub fn arduino_int() -> Finding {
    let mut worst_mm: f64 = 0.0;
    let mut worst_deg: f64 = 0.0;
    for k in 0..10 {
        let (a, b) = (paper::ARDUINO_THETA1[k], paper::ARDUINO_THETA2[k]);
        let (ia, ib) = (paper::as_int(a), paper::as_int(b));
        worst_deg = worst_deg.max((a - ia).max(b - ib));
        let exact = Paper2RPointMass.forward_kinematics(&Vector2::new(deg(a), deg(b)));
        let stored = Paper2RPointMass.forward_kinematics(&Vector2::new(deg(ia), deg(ib)));
        let err = ((exact[(0, 3)] - stored[(0, 3)]).powi(2)
            + (exact[(1, 3)] - stored[(1, 3)]).powi(2))
        .sqrt();
        worst_mm = worst_mm.max(err * 1000.0);
    }
    Finding {
        id: "arduino_int",
        claim: "`int theta1[10] = {8.5284, ...}` stores the angles",
        verdict: Verdict::Fails,
        evidence: format!(
            "an `int` keeps only the integer part (C++ truncates; a C++11 compiler may reject the narrowing outright): up to {worst_deg:.4}° lost per joint, \
             which moves the end effector by up to {worst_mm:.2} mm ({:.3} in) along the line. `Servo::write` takes whole degrees anyway; rounding instead of truncating would halve the angle error.",
            worst_mm / 25.4
        ),
    }
}

/// Eq. (10) against the generated Jacobian.
pub fn jacobian() -> Finding {
    let mut worst: f64 = 0.0;
    for (a, b) in [(25.0, 45.0), (-60.0, 120.0), (170.0, -20.0)] {
        let (t1, t2) = (deg(a), deg(b));
        let j = paper::eq10(R1 * INCH, R2 * INCH, t1, t2);
        let g = Paper2RPointMass.jacobian(&Vector2::new(t1, t2));
        for r in 0..2 {
            for c in 0..2 {
                worst = worst.max((j[r][c] - g[(r, c)]).abs());
            }
        }
    }
    Finding {
        id: "jacobian",
        claim: "eq. (10): the Jacobian of eq. (7)-(8)",
        verdict: verdict(worst < 1e-12),
        evidence: format!(
            "equals the generated Jacobian's linear x, y rows to {worst:.1e} m at three states"
        ),
    }
}

/// Eq. (13)–(14) against the generated dynamics, and the gravity direction they imply.
pub fn scalar_dynamics() -> Finding {
    let (robot, arm) = point_mass();
    let (th, thd, thdd) = ([0.4, 1.1], [0.9, -1.3], [0.5, 2.0]);
    let (q, qd, qdd) = (v2(th), v2(thd), v2(thdd));
    let printed = v2(arm.eq13_14(th, thd, thdd));
    let generated = robot.inverse_dynamics(&q, &qd, &qdd);
    let along_x = (printed - generated).amax();
    // The same arm with gravity along -y, the usual picture of a vertical planar arm.
    let mut down = robot.spec();
    down.gravity = Vector3::new(0.0, -9.81, 0.0);
    let down_tau = SymbolicModel::new(&down)
        .expect("a valid spec")
        .inverse_dynamics(&[th[0], th[1]], &[thd[0], thd[1]], &[thdd[0], thdd[1]]);
    let along_y = (printed - Vector2::new(down_tau[0], down_tau[1])).amax();
    Finding {
        id: "scalar_dynamics",
        claim: "eq. (13)-(14): the torques of the 2R arm with point masses at the link ends",
        verdict: verdict(along_x < 1e-12),
        evidence: format!(
            "inertia and velocity terms are right, and the gravity terms (sines of θ1, θ1 + θ2) are those of gravity along +x of the FK frame: with g = +9.81 x the generated model agrees to {along_x:.1e} N·m; \
             with gravity along -y (y up) it differs by {along_y:.3e} N·m, since the gravity terms would be cosines. The paper does not say which way gravity acts."
        ),
    }
}

/// The printed matrix form, and above all its Coriolis term.
pub fn matrix_form_coriolis() -> Finding {
    let (robot, arm) = point_mass();
    let (th, thd) = ([0.4, 1.1], [0.9, -1.3]);
    let form = arm.matrix_form(th, thd);
    let inertia = Matrix2::new(
        form.inertia[0][0],
        form.inertia[0][1],
        form.inertia[1][0],
        form.inertia[1][1],
    );
    let generated_m = robot.mass_matrix(&v2(th));
    let m_err = (inertia - generated_m).amax();
    let product = form.coriolis_product_as_printed();
    let velocity = robot.coriolis_matrix(&v2(th), &v2(thd)) * v2(thd);
    let printed_sq = Vector2::new(
        form.centrifugal[0][1] * form.squares[1],
        form.centrifugal[1][0] * form.squares[0],
    );
    // Read as a vector [θ̇1 θ̇2; θ̇2 θ̇1] the third term is B times it.
    let as_vector = Vector2::new(
        form.coriolis[0][0] * thd[0] * thd[1] + form.coriolis[0][1] * thd[1] * thd[0],
        0.0,
    );
    let vector_err = (printed_sq + as_vector - velocity).amax();
    let readings = coriolis_readings(&arm, th, thd);
    let christoffel = robot.coriolis_matrix(&v2(th), &v2(thd));
    let skew: Vec<&str> = readings.iter().filter(|r| r.skew).map(|r| r.name).collect();
    let christoffel_reading = readings
        .iter()
        .find(|r| (r.c - christoffel).amax() < 1e-12)
        .map(|r| r.name)
        .unwrap_or("none");
    let worst_skew = readings
        .iter()
        .filter(|r| !r.skew)
        .map(|r| format!("{} (|Ṁ - 2C + (Ṁ - 2C)ᵀ| = {:.3e})", r.name, r.asymmetry))
        .collect::<Vec<_>>()
        .join(", ");
    Finding {
        id: "matrix_form_coriolis",
        claim: "the matrix form writes eq. (13)-(14) as M θ̈ + A [θ̇1²; θ̇2²] + B [θ̇1 θ̇2; θ̇2 θ̇1] + G",
        verdict: Verdict::Fails,
        evidence: format!(
            "M is right (to {m_err:.1e}). The third term multiplies the 2×2 B by the printed 2×2 [[θ̇1, θ̇2], [θ̇2, θ̇1]]: the product is a 2×2 matrix, [[{:.4}, {:.4}], [{:.4}, {:.4}]], which cannot be added to 2×1 torques. \
             Only if that factor is read as the vector of products [θ̇1 θ̇2; θ̇2 θ̇1] do the two velocity terms give eq. (13)-(14)'s velocity torques (to {vector_err:.1e}). \
             Written as C(θ, θ̇) θ̇, each mixed product θ̇1 θ̇2 can be charged to either column; of the {} readings only {skew:?} make Ṁ - 2C skew-symmetric, and that one is the Christoffel C the generator emits ({christoffel_reading}); the others break it: {worst_skew}.",
            product[0][0],
            product[0][1],
            product[1][0],
            product[1][1],
            readings.len()
        ),
    }
}

/// One way of reading the printed velocity terms as `C(θ, θ̇) θ̇`.
#[derive(Debug, Clone)]
pub struct Reading {
    /// Which column each mixed product was charged to.
    pub name: &'static str,
    /// The matrix read.
    pub c: Matrix2<f64>,
    /// Whether `Ṁ - 2C` is skew-symmetric.
    pub skew: bool,
    /// The largest entry of `(Ṁ - 2C) + (Ṁ - 2C)ᵀ`.
    pub asymmetry: f64,
}

/// Every reading of the printed velocity terms as `C θ̇`: `A`'s squares are `C12 = -h θ̇2`,
/// `C21 = h θ̇1`; each of `B`'s two `-h θ̇1 θ̇2` terms is `C11 = -h θ̇2` (times θ̇1) or
/// `C12 = -h θ̇1` (times θ̇2). `Ṁ` is the generated mass matrix's, by dual numbers.
pub fn coriolis_readings(arm: &PointMassArm, th: [f64; 2], thd: [f64; 2]) -> Vec<Reading> {
    let h = arm.m2 * arm.r1 * arm.r2 * th[1].sin();
    let mdot = {
        use num_dual::Dual64;
        let q = dh_model::nalgebra::SVector::<Dual64, 2>::new(
            Dual64::new(th[0], thd[0]),
            Dual64::new(th[1], thd[1]),
        );
        Paper2RPointMass.mass_matrix(&q).map(|x| x.eps)
    };
    let base = Matrix2::new(0.0, -h * thd[1], h * thd[0], 0.0);
    let to_c11 = Matrix2::new(-h * thd[1], 0.0, 0.0, 0.0);
    let to_c12 = Matrix2::new(0.0, -h * thd[0], 0.0, 0.0);
    [
        ("both mixed terms in column 1", base + to_c11 + to_c11),
        ("one mixed term in each column", base + to_c11 + to_c12),
        ("both mixed terms in column 2", base + to_c12 + to_c12),
    ]
    .into_iter()
    .map(|(name, c)| {
        let s = mdot - 2.0 * c;
        let asymmetry = (s + s.transpose()).amax();
        Reading {
            name,
            c,
            skew: asymmetry < 1e-12,
            asymmetry,
        }
    })
    .collect()
}

/// Fig. 12's peak torques against Table 1's masses.
pub fn fig12_torques() -> Finding {
    let trace = trajectory::line_trajectory(200);
    let mut peak = [0.0_f64; 2];
    for s in &trace {
        let tau = Paper2R.inverse_dynamics(&v2(s.q), &v2(s.qd), &v2(s.qdd));
        peak[0] = peak[0].max(tau[0].abs());
        peak[1] = peak[1].max(tau[1].abs());
    }
    // No configuration of the arm at rest needs more than the gravity torque with both links
    // stretched along the horizontal: an upper bound on holding torque over the workspace.
    let spec: RobotSpec = Paper2R.spec();
    let reach_moment: f64 = {
        let l1 = &spec.links[0];
        let l2 = &spec.links[1];
        let c1 = (l1.a + l1.com[0]).hypot(l1.com[1]);
        let c2 = (l2.a + l2.com[0]).hypot(l2.com[1]);
        9.81 * (l1.mass * c1 + l2.mass * (l1.a + c2))
    };
    let [c1, c2] = paper::FIG12_CLAIMED_PEAK;
    Finding {
        id: "fig12_torques",
        claim: "Fig. 12: peak torques of 105 N·m (joint 1) and 60 N·m (joint 2) during the line trace",
        verdict: verdict(peak[0] > 0.5 * c1),
        evidence: format!(
            "with Table 1's parameters (21 g, 40 g, 200 mm, 180 mm) the line trace at the Arduino timing needs at most {:.4} N·m and {:.4} N·m: the claims are {:.0}× and {:.0}× too large. \
             Holding the arm anywhere needs at most {reach_moment:.3} N·m at joint 1. Torque is linear in the inertial parameters, so 105 N·m on this trace would take masses and inertias about {:.0} times Table 1's.",
            peak[0],
            peak[1],
            c1 / peak[0],
            c2 / peak[1],
            c1 / peak[0]
        ),
    }
}

/// Every finding, in the order of the paper.
pub fn audit() -> Vec<Finding> {
    vec![
        eq1_matrix(),
        table2_convention(),
        forward_kinematics(),
        eq5(),
        eq6(),
        jacobian(),
        scalar_dynamics(),
        matrix_form_coriolis(),
        matlab_fk(),
        matlab_ik(),
        arduino_tables(),
        arduino_int(),
        fig12_torques(),
    ]
}
