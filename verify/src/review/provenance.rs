//! Where each emitted constant comes from: the joint-frame parameters of the dynamics (Khalil's
//! names, regrouped where regrouping changed them), the DH lengths and gravity, as the shortest
//! product that reproduces the constant. A claim a reviewer can check by multiplying the
//! numbers the page lists; a constant no short product reproduces (a sum of several terms) is
//! said to be one.

use dh_codegen::{INERTIAL_NAMES, InertialParameters};
use dh_model::ValidSpec;

/// The named quantities a constant may be a product of.
pub struct Vocabulary {
    /// The regrouped inertial parameters that are not zero: `MXR2`, or `MX2` where regrouping
    /// left the parameter as the spec gives it.
    pub inertial: Vec<(String, f64)>,
    /// The DH lengths that are not zero: `a2`, `d4` (the spec's rows, 1-based).
    pub lengths: Vec<(String, f64)>,
    /// The magnitude of gravity, where it is not zero.
    pub gravity: Option<f64>,
}

/// Whether regrouping left parameter `k` of joint `j` as the spec gives it.
pub fn unchanged(parameters: &InertialParameters, j: usize, k: usize) -> bool {
    parameters.regrouping[j][k] == [(j, k, 1.0)]
}

/// The name of regrouped parameter `k` of joint `j` (0-based).
pub fn regrouped_name(parameters: &InertialParameters, j: usize, k: usize) -> String {
    let suffix = if unchanged(parameters, j, k) { "" } else { "R" };
    format!("{}{suffix}{}", INERTIAL_NAMES[k], j + 1)
}

impl Vocabulary {
    /// The quantities of `spec`.
    pub fn new(spec: &ValidSpec, parameters: &InertialParameters) -> Self {
        let mut inertial = Vec::new();
        for (j, values) in parameters.regrouped.iter().enumerate() {
            for (k, &v) in values.iter().enumerate() {
                if v != 0.0 {
                    inertial.push((regrouped_name(parameters, j, k), v));
                }
            }
        }
        let mut lengths = Vec::new();
        for (i, l) in spec.links.iter().enumerate() {
            for (name, v) in [("a", l.a), ("d", l.d)] {
                if v != 0.0 {
                    lengths.push((format!("{name}{}", i + 1), v));
                }
            }
        }
        let g = spec.gravity.norm();
        Vocabulary {
            inertial,
            lengths,
            gravity: (g != 0.0).then_some(g),
        }
    }

    /// The shortest products `±c · [P] · [L] · [L'] · [g]` (at most one inertial parameter,
    /// two lengths, gravity once; `c` one of 1, 2, 1/2) whose magnitude is `k` to 1e-12,
    /// written `2·MXR2·a1` (or `−XXR2` where the product is negative); several where several
    /// equally short ones do (a constant cannot tell them apart), none where none does.
    pub fn explain(&self, k: f64) -> Vec<String> {
        let one = (String::new(), 1.0);
        let inertial: Vec<&(String, f64)> = std::iter::once(&one).chain(&self.inertial).collect();
        let lengths: Vec<&(String, f64)> = std::iter::once(&one).chain(&self.lengths).collect();
        let g = ("g".to_string(), self.gravity.unwrap_or(0.0));
        let gravity: Vec<&(String, f64)> = match self.gravity {
            Some(_) => vec![&one, &g],
            None => vec![&one],
        };
        let mut best: Vec<(usize, String)> = Vec::new();
        for p in &inertial {
            for (a, l1) in lengths.iter().enumerate() {
                // The second length, if any, is not before the first: each product once.
                let second = std::iter::once(&one).chain(lengths[a.max(1)..].iter().copied());
                for l2 in second {
                    if l1.0.is_empty() && !l2.0.is_empty() {
                        continue;
                    }
                    for gv in &gravity {
                        let factors: Vec<&str> = [&p.0, &l1.0, &l2.0, &gv.0]
                            .into_iter()
                            .filter(|n| !n.is_empty())
                            .map(String::as_str)
                            .collect();
                        let value = p.1 * l1.1 * l2.1 * gv.1;
                        for (c, written) in [(1.0, ""), (2.0, "2·"), (0.5, "½·")] {
                            if (c * value.abs() - k).abs() > 1e-12 * k {
                                continue;
                            }
                            let size = factors.len() + usize::from(c != 1.0);
                            let sign = if value < 0.0 { "−" } else { "" };
                            let text = if factors.is_empty() {
                                format!("the number {c}")
                            } else {
                                format!("{sign}{written}{}", factors.join("·"))
                            };
                            if best.first().is_some_and(|b| size < b.0) {
                                best.clear();
                            }
                            if best.first().is_none_or(|b| size == b.0) {
                                best.push((size, text));
                            }
                        }
                    }
                }
            }
        }
        best.into_iter().map(|b| b.1).collect()
    }
}

/// A regrouped parameter as the sum of the spec's parameters it stands for:
/// `XX2 − YY2`, `ZZ1 + YY2 + 0.0625·M3`.
pub fn regrouped_expression(parameters: &InertialParameters, j: usize, k: usize) -> String {
    let mut out = String::new();
    for (n, &(joint, q, c)) in parameters.regrouping[j][k].iter().enumerate() {
        let name = format!("{}{}", INERTIAL_NAMES[q], joint + 1);
        let sign = if c < 0.0 { "−" } else { "+" };
        let magnitude = c.abs();
        let term = if magnitude == 1.0 {
            name
        } else {
            format!("{}·{name}", significant(magnitude))
        };
        if n == 0 {
            out = if c < 0.0 { format!("−{term}") } else { term };
        } else {
            out = format!("{out} {sign} {term}");
        }
    }
    out
}

/// `v` to 12 significant digits, in its shortest form: what the page prints of a number that
/// the generator computed (the expansion holds every digit).
pub fn significant(v: f64) -> f64 {
    format!("{v:.11e}").parse().unwrap_or(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vocabulary() -> Vocabulary {
        Vocabulary {
            inertial: vec![("MXR2".into(), 0.37), ("ZZ1".into(), -0.011)],
            lengths: vec![("a1".into(), 0.3), ("d3".into(), 0.15)],
            gravity: Some(9.81),
        }
    }

    #[test]
    fn constants_are_explained_by_their_shortest_product() {
        let v = vocabulary();
        assert_eq!(v.explain(0.37), ["MXR2"]);
        assert_eq!(v.explain(2.0 * 0.37 * 0.3), ["2·MXR2·a1"]);
        assert_eq!(v.explain(0.37 * 0.3 * 0.15 * 9.81), ["MXR2·a1·d3·g"]);
        assert_eq!(v.explain(0.3 * 0.3), ["a1·a1"]);
        assert_eq!(v.explain(0.011 * 0.15), ["−ZZ1·d3"]);
        // Of two true products the shorter is named: 2·a1·d3 is 0.09 = a1·a1.
        assert_eq!(v.explain(2.0 * 0.3 * 0.15), ["a1·a1"]);
        // Shorter wins over a coefficient: 0.15 is d3 before ½·a1.
        assert_eq!(v.explain(0.15), ["d3"]);
        // Equally short ones are all named.
        let mut tie = vocabulary();
        tie.lengths.push(("a4".into(), -0.15));
        assert_eq!(tie.explain(0.15), ["d3", "−a4"]);
        assert_eq!(v.explain(0.5), ["the number 0.5"]);
        // A sum of two products is no product of these.
        assert!(v.explain(0.37 * 0.3 + 0.011).is_empty());
        // Close is not enough: 1e-9 off is another number.
        assert!(v.explain(0.37 * (1.0 + 1e-9)).is_empty());
    }
}
