//! The base parameters of the bundled robots: as many inertial ones as the rank Pinocchio's own
//! regressor has (an independent count, `verify/anchors/pinocchio_rank.py`), the base regressor
//! of full column rank with every dropped column in its span, and `Y_b · to_base(π) = Y π` for
//! any parameters `π`.

use dh_generated::{Panda, Puma560, Puma560Motors, Stanford, TwoLink};
use dh_model::BaseParameters;
use dh_model::nalgebra::{DMatrix, SVector};
use dh_model::parameters::PER_JOINT;

/// A deterministic state or parameter vector, entries in [-2, 2].
fn draw<const K: usize>(seed: &mut u64) -> SVector<f64, K> {
    SVector::from_fn(|_, _| {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 4.0 - 2.0
    })
}

/// The numerical rank of `m` with its columns scaled to unit length (zero columns kept zero).
fn rank(mut m: DMatrix<f64>) -> usize {
    for mut c in m.column_iter_mut() {
        let norm = c.norm();
        if norm > 0.0 {
            c /= norm;
        }
    }
    let s = m.singular_values();
    let largest = s.max();
    s.iter().filter(|&&v| v > 1e-8 * largest).count()
}

fn check<const N: usize, const P: usize, const B: usize, R: BaseParameters<N, P, B>>(
    robot: R,
    pinocchio_rank: usize,
) {
    let name = R::NAME;
    let mut seed = 0x2545_F491_4F6C_DD1D_u64;
    let states = 20;
    let (mut full, mut base) = (Vec::new(), Vec::new());
    for _ in 0..states {
        let (q, qd, qdd) = (
            draw::<N>(&mut seed),
            draw::<N>(&mut seed),
            draw::<N>(&mut seed),
        );
        let y = robot.regressor(&q, &qd, &qdd);
        let yb = robot.base_regressor(&q, &qd, &qdd);
        // Any parameters: the base regressor and the map give the torques of the full ones.
        let p = draw::<P>(&mut seed);
        let (got, want) = (yb * robot.to_base(&p), y * p);
        let scale = want.amax().max(1.0);
        assert!((got - want).amax() <= 1e-9 * scale, "{name}: Y_b T π ≠ Y π");
        // The description's own: base regressor times base parameters is inverse dynamics.
        let tau = robot.inverse_dynamics(&q, &qd, &qdd);
        let back = yb * robot.base_parameters();
        assert!(
            (back - tau).amax() <= 1e-9 * tau.amax().max(1.0),
            "{name}: Y_b β ≠ τ"
        );
        for i in 0..N {
            full.extend(y.row(i).iter().copied());
            base.extend(yb.row(i).iter().copied());
        }
    }
    let full = DMatrix::from_row_slice(states * N, P, &full);
    let base = DMatrix::from_row_slice(states * N, B, &base);
    assert_eq!(
        rank(base.clone()),
        B,
        "{name}: the base regressor has full column rank"
    );
    assert_eq!(
        rank(full.clone()),
        B,
        "{name}: the full regressor has the base's rank"
    );
    // Adding any column to the base regressor does not raise its rank: each lies in the
    // span of the base's columns (the left singular vectors of its nonzero singular values).
    let u = base.clone().svd(true, false).u.expect("computed");
    for k in 0..P {
        let c = full.column(k).into_owned();
        let residual = &c - &u * (u.transpose() * &c);
        assert!(
            residual.norm() <= 1e-8 * c.norm().max(1e-300),
            "{name}: column {k} is outside the base's span by {:e}",
            residual.norm()
        );
    }
    // The inertial part, against Pinocchio's regressor (ten inertial parameters per body):
    // the armatures and friction columns are ours alone.
    let inertial: Vec<usize> = (0..P).filter(|k| k % PER_JOINT < 10).collect();
    let rigid = DMatrix::from_fn(states * N, inertial.len(), |r, c| full[(r, inertial[c])]);
    assert_eq!(
        rank(rigid),
        pinocchio_rank,
        "{name}: rank of the inertial columns"
    );
    let names = R::BASE_PARAMETER_NAMES;
    let inertial_base = names
        .iter()
        .filter(|n| !["Ia", "Fv", "Fc", "Fo"].iter().any(|k| n.starts_with(k)))
        .count();
    assert_eq!(
        inertial_base, pinocchio_rank,
        "{name}: inertial base parameters {names:?}"
    );
}

#[test]
fn bundled_robots_have_pinocchios_rank_and_a_complete_base() {
    check(TwoLink, 4);
    check(Puma560, 36);
    check(Puma560Motors, 36);
    check(Stanford, 33);
    check(Panda, 43);
}

/// Inverse dynamics with run-time base parameters: the description's own give its torques, any
/// parameters' give `Y p`, and a payload held by the last link gives the torques of the arm
/// with the payload lumped into that link, computed by the numeric model from a re-made spec.
fn with_parameters<const N: usize, const P: usize, const B: usize, R: BaseParameters<N, P, B>>(
    robot: R,
) {
    let name = R::NAME;
    let mut seed = 0x9E37_79B9_7F4A_7C15_u64;
    // A 2 kg payload off the last frame's origin, with an inertia of its own.
    let (mass, com) = (2.0, dh_model::nalgebra::Vector3::new(0.01, -0.02, 0.05));
    let inertia = dh_model::nalgebra::Matrix3::from_diagonal(&[3e-3, 4e-3, 2e-3].into());
    let mut lumped = robot.spec();
    {
        let last = lumped.links.last_mut().expect("a link");
        let total = last.mass + mass;
        let c = (last.com * last.mass + com * mass) / total;
        let about = |m: f64, d: dh_model::nalgebra::Vector3<f64>| {
            (dh_model::nalgebra::Matrix3::identity() * d.dot(&d) - d * d.transpose()) * m
        };
        last.inertia =
            last.inertia + about(last.mass, last.com - c) + inertia + about(mass, com - c);
        last.com = c;
        last.mass = total;
        last.lumped_inertia = true;
    }
    let numeric = dh_model::NumericModel::new(&lumped).unwrap();
    // The spec re-derived with the payload lumped in has exactly these base parameters.
    let rederived = dh_codegen::Generated::new(&lumped.clone().validated().unwrap());
    let base = rederived.base_parameters().expect("the feature is on");
    let lumped_base = base.to_base(&lumped.parameters());
    let added = robot.base_parameters() + robot.payload(mass, com, inertia);
    for (b, (x, y)) in lumped_base.iter().zip(added.iter()).enumerate() {
        assert!(
            (x - y).abs() <= 1e-12 * (1.0 + x.abs()),
            "{name}: base parameter {} re-derived {x}, with the payload {y}",
            R::BASE_PARAMETER_NAMES[b]
        );
    }
    let carrying = added;
    for _ in 0..20 {
        let (q, qd, qdd) = (
            draw::<N>(&mut seed),
            draw::<N>(&mut seed),
            draw::<N>(&mut seed),
        );
        let tau = robot.inverse_dynamics(&q, &qd, &qdd);
        let own = robot.inverse_dynamics_with(&q, &qd, &qdd, &robot.base_parameters());
        assert!(
            (own - tau).amax() <= 1e-9 * tau.amax().max(1.0),
            "{name}: own parameters"
        );
        let p = draw::<P>(&mut seed);
        let want = robot.regressor(&q, &qd, &qdd) * p;
        let got = robot.inverse_dynamics_with(&q, &qd, &qdd, &robot.to_base(&p));
        assert!(
            (got - want).amax() <= 1e-9 * want.amax().max(1.0),
            "{name}: Y p"
        );
        let with_payload = robot.inverse_dynamics_with(&q, &qd, &qdd, &carrying);
        let want = numeric.inverse_dynamics(q.as_slice(), qd.as_slice(), qdd.as_slice());
        let err = (with_payload - SVector::<f64, N>::from_column_slice(want.as_slice())).amax();
        assert!(
            err <= 1e-9 * want.amax().max(1.0),
            "{name}: payload, error {err:e}"
        );
        // Gravity and the mass matrix likewise, with the own and the payload's parameters.
        let own = robot.base_parameters();
        let g = robot.gravity_torques(&q);
        let g_with = robot.gravity_torques_with(&q, &own);
        assert!(
            (g_with - g).amax() <= 1e-9 * g.amax().max(1.0),
            "{name}: G with own"
        );
        let m = robot.mass_matrix(&q);
        let m_with = robot.mass_matrix_with(&q, &own);
        assert!(
            (m_with - m).amax() <= 1e-9 * m.amax().max(1.0),
            "{name}: M with own"
        );
        let g_load = numeric.gravity_torques(q.as_slice());
        let got = robot.gravity_torques_with(&q, &carrying);
        let err = (got - SVector::<f64, N>::from_column_slice(g_load.as_slice())).amax();
        assert!(
            err <= 1e-9 * g_load.amax().max(1.0),
            "{name}: G with payload {err:e}"
        );
        let m_load = numeric.mass_matrix(q.as_slice());
        let got = robot.mass_matrix_with(&q, &carrying);
        let err = (DMatrix::from_column_slice(N, N, got.as_slice()) - &m_load).amax();
        assert!(
            err <= 1e-9 * m_load.amax().max(1.0),
            "{name}: M with payload {err:e}"
        );
    }
}

#[test]
fn inverse_dynamics_with_run_time_parameters_and_a_payload() {
    with_parameters(TwoLink);
    with_parameters(Puma560);
    with_parameters(Puma560Motors);
    with_parameters(Stanford);
    with_parameters(Panda);
}
