//! The names emitted code gives its inputs, outputs, angles and constants.

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use crate::graph::{Graph, Id, Node, VarKind};

/// The 1-based indices of an entry as a name's suffix: `12`, or `1_12` past nine joints.
fn index_suffix(indices: &[usize], dof: usize) -> String {
    let one_based: Vec<String> = indices.iter().map(|i| (i + 1).to_string()).collect();
    if dof >= 10 {
        one_based.join("_")
    } else {
        one_based.concat()
    }
}

/// A readable name for `sin`/`cos` of an angle: `c12` for `cos(q1 + q2)`, with `o` appended
/// when the angle has a constant offset.
pub(super) fn trig_name(graph: &Graph, angle: Id, dof: usize) -> Option<String> {
    let mut joints = Vec::new();
    let mut offset = false;
    match graph.node(angle) {
        Node::Var(v) if v.kind == VarKind::Q => joints.push(v.index),
        Node::Sum { terms, constant } => {
            offset = constant.get() != 0.0;
            for (t, c) in terms {
                match graph.node(*t) {
                    Node::Var(v) if v.kind == VarKind::Q && c.get() == 1.0 => joints.push(v.index),
                    _ => return None,
                }
            }
        }
        _ => return None,
    }
    joints.sort();
    Some(format!(
        "{}{}",
        index_suffix(&joints, dof),
        if offset { "o" } else { "" }
    ))
}

/// The binding of one input: `q1`, `qd2`, …
pub(super) fn var_ident(kind: VarKind, index: usize) -> Ident {
    let prefix = match kind {
        VarKind::Q => "q",
        VarKind::Qd => "qd",
        VarKind::Qdd => "qdd",
        VarKind::Tau => "tau",
        VarKind::Base => "base",
        // The pose's entries by row and column, 1-based: `pose12` is row 1, column 2.
        VarKind::Pose => return format_ident!("pose{}{}", index % 4 + 1, index / 4 + 1),
        VarKind::Position => return format_ident!("{}", ["x", "y", "z"][index]),
        VarKind::Branch => "beta",
    };
    format_ident!("{}{}", prefix, index + 1)
}

/// The trait method's parameter holding an input kind.
pub fn parameter(kind: VarKind) -> Ident {
    format_ident!(
        "{}",
        match kind {
            VarKind::Q => "q",
            VarKind::Qd => "qd",
            VarKind::Qdd => "qdd",
            VarKind::Tau => "tau",
            VarKind::Base => "base",
            VarKind::Pose => "pose",
            VarKind::Position => "position",
            VarKind::Branch => "branch",
        }
    )
}

/// The constants of `core::f64::consts` a literal is written as when it equals one exactly,
/// so that `alpha: FRAC_PI_2` reads as meant.
const NAMED: &[(&str, f64)] = &[
    ("PI", std::f64::consts::PI),
    ("TAU", std::f64::consts::TAU),
    ("FRAC_PI_2", std::f64::consts::FRAC_PI_2),
    ("FRAC_PI_3", std::f64::consts::FRAC_PI_3),
    ("FRAC_PI_4", std::f64::consts::FRAC_PI_4),
    ("FRAC_PI_6", std::f64::consts::FRAC_PI_6),
    ("FRAC_PI_8", std::f64::consts::FRAC_PI_8),
    ("SQRT_2", std::f64::consts::SQRT_2),
    ("FRAC_1_SQRT_2", std::f64::consts::FRAC_1_SQRT_2),
];

/// An `f64` literal that reads back to exactly `v`.
pub fn literal(v: f64) -> TokenStream {
    let magnitude = match NAMED.iter().find(|(_, c)| *c == v.abs()) {
        Some((name, _)) => {
            let name = format_ident!("{}", name);
            quote!(::core::f64::consts::#name)
        }
        None => {
            let lit = Literal::f64_unsuffixed(v.abs());
            quote!(#lit)
        }
    };
    if v < 0.0 {
        quote!(-#magnitude)
    } else {
        magnitude
    }
}

/// Names `prefix{i}{j}` (1-based) for a matrix's entries, row-major.
pub fn matrix_names(prefix: &str, rows: usize, cols: usize, dof: usize) -> Vec<String> {
    let mut out = Vec::with_capacity(rows * cols);
    for i in 0..rows {
        for j in 0..cols {
            out.push(format!("{prefix}{}", index_suffix(&[i, j], dof)));
        }
    }
    out
}

/// Names `prefix{i}` (1-based) for a vector's entries.
pub fn vector_names(prefix: &str, n: usize) -> Vec<String> {
    (1..=n).map(|i| format!("{prefix}{i}")).collect()
}
