//! Biswal, Samnam and Mohanty (2020), "Kinematic and dynamic analysis of a 2DOF serial
//! manipulator by using MATLAB", transcribed as printed: every equation, the matrix form with
//! the shapes of its factors, the MATLAB programs (run with MATLAB's semantics for the
//! operations they use) and the Arduino angle tables. Nothing here is corrected; the audit
//! ([`crate::audit`]) compares it with the generated models.

use std::f64::consts::PI;

use dh_model::nalgebra::Matrix4;

/// Table 3: link lengths (inch).
pub const R1: f64 = 8.0;
/// Table 3: link lengths (inch).
pub const R2: f64 = 6.9;
/// Table 1: masses as printed (kg).
pub const M1: f64 = 0.021;
/// Table 1: masses as printed (kg).
pub const M2: f64 = 0.04;
/// Experiment 1: the joint angles of the forward-kinematics example (degrees).
pub const FK_EXAMPLE_DEG: (f64, f64) = (25.0, 45.0);
/// The servo limits of the experiment (degrees): `0 <= θ1 <= 90`, `0 <= θ2 <= 180`.
pub const SERVO_LIMITS_DEG: [(f64, f64); 2] = [(0.0, 90.0), (0.0, 180.0)];
/// The Arduino program's timing: 3 s at the home position, then 1.5 s per point.
pub const ARDUINO_HOME_MS: f64 = 3000.0;
/// The Arduino program's timing: 1.5 s per point.
pub const ARDUINO_STEP_MS: f64 = 1500.0;
/// Fig. 12's claimed peak torques (N·m), joint 1 and joint 2.
pub const FIG12_CLAIMED_PEAK: [f64; 2] = [105.0, 60.0];

/// The Arduino program's `theta1` table, the values as written.
pub const ARDUINO_THETA1: [f64; 10] = [
    8.5284, 10.6643, 12.9109, 15.2613, 17.7092, 20.2491, 22.8765, 25.5881, 28.3820, 31.2582,
];
/// The Arduino program's `theta2` table, the values as written.
pub const ARDUINO_THETA2: [f64; 10] = [
    72.3954, 72.6373, 72.6373, 72.3954, 71.9108, 71.1813, 70.2037, 68.9731, 67.4828, 65.7235,
];

/// Eq. (1): `Rot_x(α_{i-1}) Trans_x(r_{i-1}) Rot_z(θ_i) Trans_z(d_i)`, the matrix as printed.
pub fn eq1(alpha_prev: f64, r_prev: f64, theta: f64, d: f64) -> Matrix4<f64> {
    let (ct, st) = (theta.cos(), theta.sin());
    let (ca, sa) = (alpha_prev.cos(), alpha_prev.sin());
    Matrix4::new(
        ct,
        -st,
        0.0,
        r_prev, //
        st * ca,
        ct * ca,
        -sa,
        -sa * d, //
        st * sa,
        ct * sa,
        ca,
        -ca * d, // as printed: Craig's transform has +c(α) d here
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

/// Table 2 as printed: `(r_{i-1}, α_{i-1}, d_i)` for links 1 and 2, `θ_i` the joint variable.
pub fn table2(r1: f64, r2: f64) -> [(f64, f64, f64); 2] {
    [(r1, 0.0, 0.0), (r2, 0.0, 0.0)]
}

/// Eq. (1) chained over Table 2 as printed: `⁰T₂ = ⁰T₁ ¹T₂`.
pub fn eq1_with_table2(r1: f64, r2: f64, theta1: f64, theta2: f64) -> Matrix4<f64> {
    let [(ra, aa, da), (rb, ab, db)] = table2(r1, r2);
    eq1(aa, ra, theta1, da) * eq1(ab, rb, theta2, db)
}

/// Eq. (2): the printed `⁰T₂`.
pub fn eq2(r1: f64, r2: f64, theta1: f64, theta2: f64) -> Matrix4<f64> {
    let (c1, s1) = (theta1.cos(), theta1.sin());
    let (c12, s12) = ((theta1 + theta2).cos(), (theta1 + theta2).sin());
    Matrix4::new(
        c12,
        -s12,
        0.0,
        r1 * c1 + r2 * c12, //
        s12,
        c12,
        0.0,
        r1 * s1 + r2 * s12, //
        0.0,
        0.0,
        1.0,
        0.0, //
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

/// Eq. (3)–(4) (and (7)–(8)): the end-effector position.
pub fn eq3_4(r1: f64, r2: f64, theta1: f64, theta2: f64) -> (f64, f64) {
    (
        r1 * theta1.cos() + r2 * (theta1 + theta2).cos(),
        r1 * theta1.sin() + r2 * (theta1 + theta2).sin(),
    )
}

/// Eq. (5): `θ2 = ±acos((x² + y² - r1² - r2²) / (2 r1 r2))`, both signs.
pub fn eq5(x: f64, y: f64, r1: f64, r2: f64) -> [f64; 2] {
    let t = ((x * x + y * y - r1 * r1 - r2 * r2) / (2.0 * r1 * r2)).acos();
    [t, -t]
}

/// Eq. (6) as printed: `θ1 = atan2(x, y) - atan2(k1, k2)`, `k1 = r1 + r2 cos θ2`,
/// `k2 = r2 sin θ2` (arguments in the printed order; `atan2(a, b)` is the angle of `(b, a)`).
pub fn eq6(x: f64, y: f64, r1: f64, r2: f64, theta2: f64) -> f64 {
    let k1 = r1 + r2 * theta2.cos();
    let k2 = r2 * theta2.sin();
    x.atan2(y) - k1.atan2(k2)
}

/// Eq. (10) with eq. (7)–(8): `J = ∂(x, y)/∂(θ1, θ2)`.
pub fn eq10(r1: f64, r2: f64, theta1: f64, theta2: f64) -> [[f64; 2]; 2] {
    let (s1, c1) = theta1.sin_cos();
    let (s12, c12) = (theta1 + theta2).sin_cos();
    [
        [-r1 * s1 - r2 * s12, -r2 * s12],
        [r1 * c1 + r2 * c12, r2 * c12],
    ]
}

/// The point-mass arm of eq. (13)–(14): lengths (m), masses (kg) and `g` (m/s²).
#[derive(Debug, Clone, Copy)]
pub struct PointMassArm {
    /// Link 1 length.
    pub r1: f64,
    /// Link 2 length.
    pub r2: f64,
    /// Mass at the end of link 1.
    pub m1: f64,
    /// Mass at the end of link 2.
    pub m2: f64,
    /// Gravitational acceleration (magnitude).
    pub g: f64,
}

impl PointMassArm {
    /// Table 3's lengths (in, converted to m) and Table 1's masses.
    pub fn paper() -> Self {
        PointMassArm {
            r1: R1 * 0.0254,
            r2: R2 * 0.0254,
            m1: M1,
            m2: M2,
            g: 9.81,
        }
    }

    /// Eq. (13)–(14) as printed.
    pub fn eq13_14(&self, th: [f64; 2], thd: [f64; 2], thdd: [f64; 2]) -> [f64; 2] {
        let PointMassArm { r1, r2, m1, m2, g } = *self;
        let (c2, s2) = (th[1].cos(), th[1].sin());
        let (s1, s12) = (th[0].sin(), (th[0] + th[1]).sin());
        let tau1 = ((m1 + m2) * r1 * r1 + m2 * r2 * r2 + 2.0 * m2 * r1 * r2 * c2) * thdd[0]
            + (m2 * r2 * r2 + m2 * r1 * r2 * c2) * thdd[1]
            - m2 * r1 * r2 * s2 * thd[1] * thd[1]
            - 2.0 * m2 * r1 * r2 * s2 * thd[0] * thd[1]
            + (m1 + m2) * g * r1 * s1
            + m2 * g * r2 * s12;
        let tau2 = (m2 * r2 * r2 + m2 * r1 * r2 * c2) * thdd[0]
            + m2 * r2 * r2 * thdd[1]
            + m2 * r1 * r2 * s2 * thd[0] * thd[0]
            + m2 * g * r2 * s12;
        [tau1, tau2]
    }

    /// The matrix form's factors as printed, each with its printed shape.
    pub fn matrix_form(&self, th: [f64; 2], thd: [f64; 2]) -> MatrixForm {
        let PointMassArm { r1, r2, m1, m2, g } = *self;
        let (c2, s2) = (th[1].cos(), th[1].sin());
        let (s1, s12) = (th[0].sin(), (th[0] + th[1]).sin());
        let h = m2 * r1 * r2 * s2;
        MatrixForm {
            inertia: [
                [
                    (m1 + m2) * r1 * r1 + m2 * r2 * r2 + 2.0 * m2 * r1 * r2 * c2,
                    m2 * r2 * r2 + m2 * r1 * r2 * c2,
                ],
                [m2 * r2 * r2 + m2 * r1 * r2 * c2, m2 * r2 * r2],
            ],
            centrifugal: [[0.0, -h], [h, 0.0]],
            squares: [thd[0] * thd[0], thd[1] * thd[1]],
            coriolis: [[-h, -h], [0.0, 0.0]],
            products: [[thd[0], thd[1]], [thd[1], thd[0]]],
            gravity: [
                (m1 + m2) * g * r1 * s1 + m2 * g * r2 * s12,
                m2 * g * r2 * s12,
            ],
        }
    }
}

/// The printed matrix form `τ = M θ̈ + A [θ̇1²; θ̇2²] + B [θ̇1 θ̇2; θ̇2 θ̇1] + G`, its factors as
/// printed: `A`, `B` and the last factor are printed 2 × 2, the squares 2 × 1.
#[derive(Debug, Clone, Copy)]
pub struct MatrixForm {
    /// The 2 × 2 inertia matrix.
    pub inertia: [[f64; 2]; 2],
    /// `A = [[0, -h], [h, 0]]`, `h = m2 r1 r2 s2`.
    pub centrifugal: [[f64; 2]; 2],
    /// `[θ̇1²; θ̇2²]`, 2 × 1.
    pub squares: [f64; 2],
    /// `B = [[-h, -h], [0, 0]]`.
    pub coriolis: [[f64; 2]; 2],
    /// `[[θ̇1, θ̇2], [θ̇2, θ̇1]]`, printed 2 × 2.
    pub products: [[f64; 2]; 2],
    /// The 2 × 1 gravity vector.
    pub gravity: [f64; 2],
}

impl MatrixForm {
    /// The shape of each printed term: `M θ̈`, `A [θ̇²]`, `B [θ̇θ̇]`, `G` (rows, columns).
    pub fn term_shapes(&self) -> [(usize, usize); 4] {
        // 2×2 · 2×1, 2×2 · 2×1, 2×2 · 2×2, 2×1.
        [(2, 1), (2, 1), (2, 2), (2, 1)]
    }

    /// What the printed third term computes: the matrix product `B P`, a 2 × 2 matrix.
    pub fn coriolis_product_as_printed(&self) -> [[f64; 2]; 2] {
        let (b, p) = (self.coriolis, self.products);
        [0, 1].map(|i| [0, 1].map(|j| b[i][0] * p[0][j] + b[i][1] * p[1][j]))
    }
}

/// Why a transcribed MATLAB program stops.
#[derive(Debug, Clone, PartialEq)]
pub enum MatlabError {
    /// `A^2` of a non-square `A` (MATLAB's `mpower`): "Incorrect dimensions for raising a
    /// matrix to a power. Check that the matrix is square and the power is a scalar. To
    /// operate on each element of the matrix individually, use POWER (.^)".
    NonSquarePower {
        /// The line of the program.
        line: &'static str,
        /// The matrix's rows.
        rows: usize,
        /// The matrix's columns.
        cols: usize,
    },
    /// A name that is neither a variable nor a function.
    Unrecognized {
        /// The line of the program.
        line: &'static str,
        /// The name.
        name: &'static str,
    },
}

/// A MATLAB row vector (the only shape the programs make).
#[derive(Debug, Clone, PartialEq)]
pub struct Row(pub Vec<f64>);

impl Row {
    fn map(&self, f: impl Fn(f64) -> f64) -> Row {
        Row(self.0.iter().map(|x| f(*x)).collect())
    }
    fn zip(&self, other: &Row, f: impl Fn(f64, f64) -> f64) -> Row {
        Row(self
            .0
            .iter()
            .zip(&other.0)
            .map(|(a, b)| f(*a, *b))
            .collect())
    }
    /// `A^2` (`mpower`): defined for square matrices only; a 1 × 1 row is a scalar.
    fn mpower2(&self, line: &'static str) -> Result<Row, MatlabError> {
        if self.0.len() == 1 {
            Ok(self.map(|x| x * x))
        } else {
            Err(MatlabError::NonSquarePower {
                line,
                rows: 1,
                cols: self.0.len(),
            })
        }
    }
}

/// `linspace(a, b, n)`.
pub fn linspace(a: f64, b: f64, n: usize) -> Row {
    Row((0..n)
        .map(|k| {
            if n == 1 {
                b
            } else {
                a + (b - a) * k as f64 / (n - 1) as f64
            }
        })
        .collect())
}

/// Experiment 1's MATLAB program, line by line. As printed, the comment `% compute x` wraps
/// and leaves `coordinates` on a line of its own; `as_printed` runs it that way.
pub fn matlab_fk(as_printed: bool) -> Result<(f64, f64), MatlabError> {
    let (r1, r2) = (8.0, 6.9);
    let theta1 = 25.0 * PI / 180.0;
    let theta2 = 45.0 * PI / 180.0;
    let x = r1 * theta1.cos() + r2 * (theta1 + theta2).cos();
    if as_printed {
        return Err(MatlabError::Unrecognized {
            line: "coordinates",
            name: "coordinates",
        });
    }
    let y = r1 * theta1.sin() + r2 * (theta1 + theta2).sin();
    Ok((x, y))
}

/// Experiment 2's MATLAB program (tracing a line), line by line; `elementwise_square` replaces
/// the printed `c2^2` with `c2.^2`. Returns `(θ1, θ2)` in degrees for the ten points.
pub fn matlab_ik(elementwise_square: bool) -> Result<(Vec<f64>, Vec<f64>), MatlabError> {
    let (r1, r2) = (8.0, 6.9);
    let x = linspace(9.0, 6.0, 10);
    let y = linspace(8.0, 11.0, 10);
    // c2 = (X.^2 + Y.^2 - r1^2 - r2^2)/(2*r1*r2);
    let c2 = x.zip(&y, |a, b| {
        (a * a + b * b - r1 * r1 - r2 * r2) / (2.0 * r1 * r2)
    });
    // s2 = sqrt(1 - c2^2);
    let c2_sq = if elementwise_square {
        c2.map(|v| v * v)
    } else {
        c2.mpower2("s2 = sqrt(1 - c2^2);")?
    };
    let s2 = c2_sq.map(|v| (1.0 - v).sqrt());
    // THETA2D = atan2(s2,c2);
    let theta2 = s2.zip(&c2, f64::atan2);
    // k1 = r1 + r2.*cos(THETA2D); k2 = r2.*sin(THETA2D);
    let k1 = theta2.map(|t| r1 + r2 * t.cos());
    let k2 = theta2.map(|t| r2 * t.sin());
    // THETA1D = atan2(Y,X) - atan2(k2,k1);
    let theta1 = y
        .zip(&x, f64::atan2)
        .zip(&k2.zip(&k1, f64::atan2), |a, b| a - b);
    // The program stores radians under names ending in D; the Arduino tables are degrees.
    let deg = |r: Row| r.0.iter().map(|v| v.to_degrees()).collect();
    Ok((deg(theta1), deg(theta2)))
}

/// The MATLAB program's line: `X = linspace(9,6,10)`, `Y = linspace(8,11,10)` (inch).
pub fn line_points() -> Vec<(f64, f64)> {
    linspace(9.0, 6.0, 10)
        .0
        .into_iter()
        .zip(linspace(8.0, 11.0, 10).0)
        .collect()
}

/// What `int theta[10] = {8.5284, ...}` stores: C++ converts a floating value to `int` by
/// truncation toward zero (where a compiler accepts the narrowing at all).
pub fn as_int(v: f64) -> f64 {
    v.trunc()
}
