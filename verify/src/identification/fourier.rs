//! A periodic joint trajectory as a finite Fourier series (Swevers' exciting trajectories),
//! starting and ending at rest.
//!
//! Joint `j` moves as `q_j(t) = c_j + Σ_{l=1..K} (α_jl sin(l ω t) + β_jl cos(l ω t))`, with
//! `ω = 2π / period`. Being periodic, it ends where it starts; at rest at `t = 0` means
//! `q̇_j(0) = ω Σ l α_jl = 0` and `q̈_j(0) = -ω² Σ l² β_jl = 0`, which
//! [`Fourier::come_to_rest`] enforces through the first harmonic.

/// The trajectory; see the module documentation.
#[derive(Debug, Clone, PartialEq)]
pub struct Fourier {
    /// The period (s).
    pub period: f64,
    /// Each joint's centre `c_j`.
    pub centres: Vec<f64>,
    /// `sines[j][l - 1] = α_jl`.
    pub sines: Vec<Vec<f64>>,
    /// `cosines[j][l - 1] = β_jl`.
    pub cosines: Vec<Vec<f64>>,
}

/// One instant: positions, velocities, accelerations.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Time (s).
    pub t: f64,
    /// `q`.
    pub q: Vec<f64>,
    /// `q̇`.
    pub qd: Vec<f64>,
    /// `q̈`.
    pub qdd: Vec<f64>,
}

impl Fourier {
    /// A trajectory of `dof` joints at rest at zero, with `harmonics` terms each.
    pub fn at_rest(dof: usize, harmonics: usize, period: f64) -> Fourier {
        Fourier {
            period,
            centres: vec![0.0; dof],
            sines: vec![vec![0.0; harmonics]; dof],
            cosines: vec![vec![0.0; harmonics]; dof],
        }
    }

    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.centres.len()
    }

    /// The number of harmonics.
    pub fn harmonics(&self) -> usize {
        self.sines.first().map_or(0, Vec::len)
    }

    /// The fundamental `ω` (rad/s).
    pub fn omega(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.period
    }

    /// Sets each joint's first harmonic so that velocity and acceleration vanish at `t = 0`
    /// (and so at every whole period).
    pub fn come_to_rest(&mut self) {
        for j in 0..self.dof() {
            let s: f64 = (2..=self.harmonics())
                .map(|l| l as f64 * self.sines[j][l - 1])
                .sum();
            let c: f64 = (2..=self.harmonics())
                .map(|l| (l * l) as f64 * self.cosines[j][l - 1])
                .sum();
            self.sines[j][0] = -s;
            self.cosines[j][0] = -c;
        }
    }

    /// Joint `j`'s oscillation about its centre, with its velocity and acceleration, at `t`.
    pub fn joint(&self, j: usize, t: f64) -> (f64, f64, f64) {
        let w = self.omega();
        let (mut q, mut qd, mut qdd) = (self.centres[j], 0.0, 0.0);
        for l in 1..=self.harmonics() {
            let lw = l as f64 * w;
            let (s, c) = (lw * t).sin_cos();
            let (a, b) = (self.sines[j][l - 1], self.cosines[j][l - 1]);
            q += a * s + b * c;
            qd += lw * (a * c - b * s);
            qdd -= lw * lw * (a * s + b * c);
        }
        (q, qd, qdd)
    }

    /// The state at `t`.
    pub fn state(&self, t: f64) -> State {
        let mut state = State {
            t,
            q: Vec::with_capacity(self.dof()),
            qd: Vec::with_capacity(self.dof()),
            qdd: Vec::with_capacity(self.dof()),
        };
        for j in 0..self.dof() {
            let (q, qd, qdd) = self.joint(j, t);
            state.q.push(q);
            state.qd.push(qd);
            state.qdd.push(qdd);
        }
        state
    }

    /// `count` states evenly over one period, the first at `t = 0`.
    pub fn samples(&self, count: usize) -> Vec<State> {
        (0..count)
            .map(|k| self.state(self.period * k as f64 / count as f64))
            .collect()
    }

    /// Per joint: the smallest and largest position and the largest speed and acceleration
    /// over `count` evenly spaced instants of a period.
    pub fn extremes(&self, count: usize) -> Vec<Extremes> {
        let mut out = vec![
            Extremes {
                lowest: f64::INFINITY,
                highest: f64::NEG_INFINITY,
                speed: 0.0,
                acceleration: 0.0,
            };
            self.dof()
        ];
        for k in 0..count {
            let t = self.period * k as f64 / count as f64;
            for (j, e) in out.iter_mut().enumerate() {
                let (q, qd, qdd) = self.joint(j, t);
                e.lowest = e.lowest.min(q);
                e.highest = e.highest.max(q);
                e.speed = e.speed.max(qd.abs());
                e.acceleration = e.acceleration.max(qdd.abs());
            }
        }
        out
    }
}

/// One joint's extremes over a period; see [`Fourier::extremes`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extremes {
    /// The lowest position.
    pub lowest: f64,
    /// The highest position.
    pub highest: f64,
    /// The largest |q̇|.
    pub speed: f64,
    /// The largest |q̈|.
    pub acceleration: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn example() -> Fourier {
        let mut f = Fourier::at_rest(2, 4, 7.0);
        f.centres = vec![0.3, -0.2];
        f.sines = vec![vec![0.0, 0.2, -0.1, 0.05], vec![0.0, -0.3, 0.1, 0.02]];
        f.cosines = vec![vec![0.0, 0.1, 0.04, -0.03], vec![0.0, 0.2, -0.05, 0.01]];
        f.come_to_rest();
        f
    }

    #[test]
    fn starts_and_ends_at_rest() {
        let f = example();
        for t in [0.0, f.period, 3.0 * f.period] {
            let s = f.state(t);
            for j in 0..2 {
                assert!(s.qd[j].abs() < 1e-12, "q̇ at {t}: {}", s.qd[j]);
                assert!(s.qdd[j].abs() < 1e-12, "q̈ at {t}: {}", s.qdd[j]);
            }
        }
        assert!((f.state(0.0).q[0] - f.state(f.period).q[0]).abs() < 1e-12);
    }

    #[test]
    fn derivatives_match_central_differences() {
        let f = example();
        let h = 1e-5;
        for t in [0.37, 1.9, 5.2] {
            for j in 0..2 {
                let (q, qd, qdd) = f.joint(j, t);
                let (qm, qdm, _) = f.joint(j, t - h);
                let (qp, qdp, _) = f.joint(j, t + h);
                assert!(((qp - qm) / (2.0 * h) - qd).abs() < 1e-8, "q̇ at {t}");
                assert!(((qdp - qdm) / (2.0 * h) - qdd).abs() < 1e-8, "q̈ at {t}");
                assert!(((qp - 2.0 * q + qm) / (h * h) - qdd).abs() < 1e-3);
            }
        }
    }
}
