//! The log an arm would write along a trajectory: the torques of inverse dynamics (the
//! numeric Newton–Euler model, with rotors and friction, independent of the regressor that
//! identification fits), Gaussian noise on positions and torques, and positions rounded to an
//! encoder's steps. Seeded: the same seed writes the same file.

use std::io::{BufRead, Write};

use dh_model::NumericModel;

use super::data::{Needs, Reader, Row};
use super::{Identifiable, IdentificationError};

/// What the log's sensors add.
#[derive(Debug, Clone, PartialEq)]
pub struct Noise {
    /// Standard deviation of each position reading (rad or length units).
    pub position: f64,
    /// Standard deviation of each joint's torque reading (one per joint).
    pub torque: Vec<f64>,
    /// The encoder's step: logged positions are whole multiples of it (`None`: not rounded).
    pub resolution: Option<f64>,
    /// The seed of the noise.
    pub seed: u64,
}

impl Noise {
    /// No noise, no rounding.
    pub fn none(dof: usize) -> Noise {
        Noise {
            position: 0.0,
            torque: vec![0.0; dof],
            resolution: None,
            seed: 0,
        }
    }
}

/// Normal deviates: SplitMix64 for uniforms, Box–Muller for the pairs.
#[derive(Debug, Clone)]
pub struct Gaussian {
    state: u64,
    spare: Option<f64>,
}

impl Gaussian {
    /// A generator from `seed`.
    pub fn new(seed: u64) -> Gaussian {
        Gaussian {
            state: seed,
            spare: None,
        }
    }

    /// Uniform on (0, 1].
    fn uniform(&mut self) -> f64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) + 1) as f64 / (1u64 << 53) as f64
    }

    /// A standard normal deviate.
    pub fn sample(&mut self) -> f64 {
        if let Some(s) = self.spare.take() {
            return s;
        }
        let (u, v) = (self.uniform(), self.uniform());
        let r = (-2.0 * u.ln()).sqrt();
        let (s, c) = (2.0 * std::f64::consts::PI * v).sin_cos();
        self.spare = Some(r * s);
        r * c
    }
}

/// Where the torques come from.
pub enum Torques<'a> {
    /// The description's own dynamics (numeric Newton–Euler with rotors and friction).
    Description(&'a NumericModel),
    /// The base regressor times given base parameters (`inverse_dynamics_with`).
    BaseParameters(&'a Identifiable, &'a [f64]),
}

/// Reads a trajectory (`t`, `q`, `qd`, `qdd`) from `input` and writes the log to `out`:
/// `t, q1..qn, tau1..taun`, and `qd1..qdn, qdd1..qddn` (the trajectory's own, exact) when
/// `derivatives`. Returns the number of samples.
pub fn simulate<R: BufRead, W: Write>(
    torques: &Torques<'_>,
    dof: usize,
    input: R,
    file: &str,
    noise: &Noise,
    derivatives: bool,
    mut out: W,
) -> Result<usize, IdentificationError> {
    let io = |e: std::io::Error| IdentificationError::Io(format!("cannot write the log: {e}"));
    let mut reader = Reader::new(input, file, dof, Needs::Trajectory)?;
    let mut header = vec!["t".to_string()];
    header.extend((1..=dof).map(|j| format!("q{j}")));
    if derivatives {
        header.extend((1..=dof).map(|j| format!("qd{j}")));
        header.extend((1..=dof).map(|j| format!("qdd{j}")));
    }
    header.extend((1..=dof).map(|j| format!("tau{j}")));
    writeln!(out, "{}", header.join(",")).map_err(io)?;
    let mut gaussian = Gaussian::new(noise.seed);
    let mut row = Row::default();
    let mut count = 0;
    let (mut scratch, mut regressor) = match torques {
        Torques::BaseParameters(model, _) => {
            (Some(model.evaluator()), vec![0.0; dof * model.base_count()])
        }
        Torques::Description(_) => (None, Vec::new()),
    };
    let mut line = String::new();
    while reader.next_into(&mut row)? {
        let tau: Vec<f64> = match torques {
            Torques::Description(numeric) => numeric
                .inverse_dynamics(&row.q, &row.qd, &row.qdd)
                .iter()
                .copied()
                .collect(),
            Torques::BaseParameters(model, beta) => {
                let evaluator = scratch.as_mut().expect("made above");
                evaluator.evaluate(&row.q, &row.qd, &row.qdd, &mut regressor);
                let b = model.base_count();
                (0..dof)
                    .map(|j| (0..b).map(|k| regressor[j * b + k] * beta[k]).sum())
                    .collect()
            }
        };
        line.clear();
        line.push_str(&row.t.to_string());
        for &q in &row.q {
            let mut logged = q + noise.position * gaussian.sample();
            if let Some(step) = noise.resolution {
                logged = (logged / step).round() * step;
            }
            line.push(',');
            line.push_str(&logged.to_string());
        }
        if derivatives {
            for v in row.qd.iter().chain(&row.qdd) {
                line.push(',');
                line.push_str(&v.to_string());
            }
        }
        for (j, t) in tau.iter().enumerate() {
            line.push(',');
            line.push_str(&(t + noise.torque[j] * gaussian.sample()).to_string());
        }
        writeln!(out, "{line}").map_err(io)?;
        count += 1;
    }
    Ok(count)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaussian_has_unit_variance_and_is_seeded() {
        let mut g = Gaussian::new(7);
        let xs: Vec<f64> = (0..200_000).map(|_| g.sample()).collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64;
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((var - 1.0).abs() < 0.01, "{var}");
        let within = xs.iter().filter(|x| x.abs() < 1.96).count() as f64 / xs.len() as f64;
        assert!((within - 0.95).abs() < 0.003, "{within}");
        let mut again = Gaussian::new(7);
        assert_eq!(again.sample(), xs[0]);
    }
}
