//! Velocities and accelerations from sampled positions: a zero-phase low-pass filter, then
//! central differences.
//!
//! The filter is a finite impulse response, a sinc of cut-off `f_c` under a Kaiser window designed
//! for 120 dB (`β = 12.26`, Kaiser's formulas), over a transition band from `0.5 f_c` to `1.5 f_c`:
//! odd length `L ≈ 7.8 f_s / f_c`, normalised to unit gain at zero frequency. Its taps are
//! symmetric about the centre, so it delays every frequency by the same `(L - 1) / 2` samples,
//! which the differentiator takes back: the output is aligned with the input, with no phase lag
//! (what a forward–backward filter achieves, without holding the whole signal). It passes
//! frequencies below `0.5 f_c` with a gain within 2e-6 of one, and attenuates those above `1.5 f_c`
//! by at least 110 dB (a test holds both).
//!
//! Then `q̇_k = (q̂_{k+1} - q̂_{k-1}) / 2Δt` and `q̈_k = (q̂_{k+1} - 2 q̂_k + q̂_{k-1}) / Δt²`
//! on the filtered positions `q̂`, whose error for a motion of frequency `f` is about
//! `(2π f Δt)² / 6` relatively. The first and last `(L - 1) / 2 + 1` samples, which have no
//! full window, are dropped. Torques pass unfiltered: their noise is white, which is what
//! the least-squares standard deviations assume (a filtered torque's noise is not).
//!
//! The sampling must be uniform: each step within 1% of the first.

use std::collections::VecDeque;

use super::data::Row;

/// The stopband attenuation the window is designed for (dB).
const ATTENUATION: f64 = 120.0;

/// The modified Bessel function `I₀`, by its power series (converges for every `x`).
fn bessel_i0(x: f64) -> f64 {
    let (mut sum, mut term, mut m) = (1.0, 1.0, 1.0);
    while term > 1e-17 * sum {
        term *= (x / (2.0 * m)).powi(2);
        sum += term;
        m += 1.0;
    }
    sum
}

/// The Kaiser window's `k`-th of `len` weights, of shape `beta`.
fn kaiser(k: usize, len: usize, beta: f64) -> f64 {
    let r = 2.0 * k as f64 / (len - 1) as f64 - 1.0;
    bessel_i0(beta * (1.0 - r * r).max(0.0).sqrt()) / bessel_i0(beta)
}

/// The low-pass filter's taps; see the module documentation.
#[derive(Debug, Clone, PartialEq)]
pub struct LowPass {
    taps: Vec<f64>,
}

impl LowPass {
    /// The filter of cut-off `cutoff` Hz for data sampled at `rate` Hz. An error, saying what
    /// is accepted, for a cut-off that is not below the Nyquist frequency `rate / 2` or not
    /// positive.
    pub fn new(cutoff: f64, rate: f64) -> Result<LowPass, String> {
        if !(cutoff > 0.0 && cutoff.is_finite()) {
            return Err(format!(
                "cut-off {cutoff} Hz; accepted: a positive frequency below half the sampling rate ({:.6} Hz)",
                rate / 2.0
            ));
        }
        if cutoff >= rate / 2.0 {
            return Err(format!(
                "cut-off {cutoff} Hz is not below the Nyquist frequency {:.6} Hz of data sampled at {rate:.6} Hz; accepted: a lower cut-off",
                rate / 2.0
            ));
        }
        // Kaiser's design formulas, for a transition band one cut-off wide.
        let beta = 0.1102 * (ATTENUATION - 8.7);
        let transition = 2.0 * std::f64::consts::PI * cutoff / rate;
        let len = (((ATTENUATION - 8.0) / (2.285 * transition)).ceil() as usize + 1) | 1;
        let len = len.max(3);
        let centre = (len - 1) / 2;
        let wc = 2.0 * cutoff / rate;
        let mut taps: Vec<f64> = (0..len)
            .map(|k| {
                let x = k as f64 - centre as f64;
                let sinc = if x == 0.0 {
                    wc
                } else {
                    (std::f64::consts::PI * wc * x).sin() / (std::f64::consts::PI * x)
                };
                sinc * kaiser(k, len, beta)
            })
            .collect();
        let sum: f64 = taps.iter().sum();
        for t in &mut taps {
            *t /= sum;
        }
        Ok(LowPass { taps })
    }

    /// The number of taps, `L`.
    pub fn len(&self) -> usize {
        self.taps.len()
    }

    /// Never: a filter has at least three taps.
    pub fn is_empty(&self) -> bool {
        self.taps.is_empty()
    }

    /// The gain at `frequency` Hz for data sampled at `rate` Hz.
    pub fn gain(&self, frequency: f64, rate: f64) -> f64 {
        let centre = (self.len() - 1) / 2;
        let w = 2.0 * std::f64::consts::PI * frequency / rate;
        // Symmetric taps: the response is real, a cosine series about the centre.
        self.taps
            .iter()
            .enumerate()
            .map(|(k, h)| h * (w * (k as f64 - centre as f64)).cos())
            .sum()
    }
}

/// A streaming filter and differentiator: push samples in order, take aligned ones out.
#[derive(Debug, Clone)]
pub struct Differentiator {
    filter: LowPass,
    dof: usize,
    step: f64,
    /// Per joint, the last `L` positions twice over, so that a window is one contiguous slice.
    ring: Vec<Vec<f64>>,
    /// How many samples have been pushed.
    pushed: usize,
    /// The samples waiting for their window: line, time, torques.
    waiting: VecDeque<(usize, f64, Vec<f64>)>,
    /// The last three filtered samples: line, time, position, torques.
    filtered: VecDeque<(usize, f64, Vec<f64>, Vec<f64>)>,
    last_t: Option<f64>,
}

impl Differentiator {
    /// A differentiator for `dof` joints sampled every `step` seconds.
    pub fn new(filter: LowPass, dof: usize, step: f64) -> Differentiator {
        let len = filter.len();
        Differentiator {
            ring: vec![vec![0.0; 2 * len]; dof],
            filter,
            dof,
            step,
            pushed: 0,
            waiting: VecDeque::new(),
            filtered: VecDeque::new(),
            last_t: None,
        }
    }

    /// The samples dropped at each end.
    pub fn edge(&self) -> usize {
        (self.filter.len() - 1) / 2 + 1
    }

    /// Pushes the sample at `t` (read from `line`); returns the aligned sample that is now complete
    /// (filtered positions, their derivatives, the torques as logged), if any, or an error if the
    /// step from the previous sample is not within 1% of the sampling step.
    pub fn push(
        &mut self,
        line: usize,
        t: f64,
        q: &[f64],
        tau: &[f64],
    ) -> Result<Option<Row>, String> {
        if let Some(last) = self.last_t {
            let step = t - last;
            if (step - self.step).abs() > 0.01 * self.step {
                return Err(format!(
                    "the step from the previous sample is {step:e} s where the sampling step is {:e} s; filtering needs uniform sampling: resample the log, or give qd and qdd columns",
                    self.step
                ));
            }
        }
        self.last_t = Some(t);
        let len = self.filter.len();
        let at = self.pushed % len;
        for (j, ring) in self.ring.iter_mut().enumerate() {
            ring[at] = q[j];
            ring[at + len] = q[j];
        }
        self.pushed += 1;
        self.waiting.push_back((line, t, tau.to_vec()));
        // Kept: the window's centre and the (L - 1) / 2 samples after it; older ones are the
        // start's edge, which has no full window.
        while self.waiting.len() > (len - 1) / 2 + 1 {
            self.waiting.pop_front();
        }
        if self.pushed < len {
            return Ok(None);
        }
        // The window is the last `len` samples, oldest first: ring[at + 1 .. at + 1 + len].
        let start = (at + 1) % len;
        let centre: Vec<f64> = self
            .ring
            .iter()
            .map(|ring| {
                ring[start..start + len]
                    .iter()
                    .zip(&self.filter.taps)
                    .map(|(x, h)| x * h)
                    .sum()
            })
            .collect();
        let (line, t, tau) = self
            .waiting
            .pop_front()
            .expect("a sample waits for each window");
        self.filtered.push_back((line, t, centre, tau));
        if self.filtered.len() < 3 {
            return Ok(None);
        }
        let (before, now, after) = (&self.filtered[0], &self.filtered[1], &self.filtered[2]);
        let h = self.step;
        let out = Row {
            line: now.0,
            t: now.1,
            q: now.2.clone(),
            qd: (0..self.dof)
                .map(|j| (after.2[j] - before.2[j]) / (2.0 * h))
                .collect(),
            qdd: (0..self.dof)
                .map(|j| (after.2[j] - 2.0 * now.2[j] + before.2[j]) / (h * h))
                .collect(),
            tau: now.3.clone(),
        };
        self.filtered.pop_front();
        Ok(Some(out))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gain_is_flat_below_and_small_above_the_cut_off() {
        let f = LowPass::new(10.0, 1000.0).unwrap();
        assert!((f.gain(0.0, 1000.0) - 1.0).abs() < 1e-14);
        assert!(
            (f.len() as f64 - 7.8 * 1000.0 / 10.0).abs() < 5.0,
            "{} taps",
            f.len()
        );
        for hz in [0.5, 2.0, 4.5, 5.0] {
            assert!(
                (f.gain(hz, 1000.0) - 1.0).abs() < 2e-6,
                "{hz} Hz: {}",
                f.gain(hz, 1000.0)
            );
        }
        for hz in [15.0, 30.0, 100.0, 400.0] {
            assert!(
                f.gain(hz, 1000.0).abs() < 10f64.powf(-110.0 / 20.0),
                "{hz} Hz: {}",
                f.gain(hz, 1000.0)
            );
        }
    }

    #[test]
    fn rejects_cut_offs_at_or_above_nyquist() {
        assert!(LowPass::new(500.0, 1000.0).unwrap_err().contains("Nyquist"));
        assert!(LowPass::new(0.0, 1000.0).unwrap_err().contains("positive"));
        assert!(LowPass::new(f64::NAN, 1000.0).is_err());
    }

    #[test]
    fn non_uniform_steps_are_refused() {
        let mut d = Differentiator::new(LowPass::new(10.0, 1000.0).unwrap(), 1, 0.001);
        d.push(2, 0.0, &[0.0], &[0.0]).unwrap();
        d.push(3, 0.001, &[0.0], &[0.0]).unwrap();
        let e = d.push(4, 0.0025, &[0.0], &[0.0]).unwrap_err();
        assert!(e.contains("uniform sampling"), "{e}");
    }
}
