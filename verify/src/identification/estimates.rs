//! The identified base parameters as a file: written by `identify --out`, read by
//! `simulate --parameters` and by a user's own code, whose
//! `BaseParameters::inverse_dynamics_with` takes the values in the file's order (the
//! robot's `BASE_PARAMETER_NAMES`).
//!
//! ```toml
//! robot = "puma560-motors"
//!
//! [base_parameters]
//! YYR1 = 2.345
//! Fv1 = 5.79
//!
//! [relative_standard_deviation_percent]
//! YYR1 = 0.12
//! Fv1 = 0.4
//! ```

use std::fmt::Write as _;

use super::{Identifiable, IdentificationError};

/// Writes the estimates, with a comment saying where they come from.
pub fn to_toml(
    model: &Identifiable,
    estimate: &[f64],
    percent: &[f64],
    provenance: &str,
) -> String {
    let mut out = String::new();
    for line in provenance.lines() {
        let _ = writeln!(out, "# {line}");
    }
    let _ = writeln!(
        out,
        "# The values, in this order, are what BaseParameters::inverse_dynamics_with takes.\nrobot = {:?}\n\n[base_parameters]",
        model.spec().name
    );
    for (name, v) in model.names().iter().zip(estimate) {
        let _ = writeln!(out, "{name} = {v:?}");
    }
    let _ = writeln!(out, "\n[relative_standard_deviation_percent]");
    for (name, p) in model.names().iter().zip(percent) {
        // TOML has `inf`; an estimate of exactly zero has an infinite relative deviation.
        let text = if p.is_finite() {
            format!("{p:?}")
        } else {
            "inf".into()
        };
        let _ = writeln!(out, "{name} = {text}");
    }
    out
}

/// Reads the base parameters of `model` from `text` (the file `file`), in the order of
/// `model.names()`. Every name must be there, once, with a finite value; nothing else may.
pub fn from_toml(
    model: &Identifiable,
    text: &str,
    file: &str,
) -> Result<Vec<f64>, IdentificationError> {
    let bad = |m: String| IdentificationError::Option(format!("{file}: {m}"));
    let table: toml::Table = text
        .parse()
        .map_err(|e: toml::de::Error| bad(format!("not TOML: {e}")))?;
    for key in table.keys() {
        if ![
            "robot",
            "base_parameters",
            "relative_standard_deviation_percent",
        ]
        .contains(&key.as_str())
        {
            return Err(bad(format!(
                "unknown key `{key}`; accepted: robot, [base_parameters], [relative_standard_deviation_percent]"
            )));
        }
    }
    if let Some(robot) = table.get("robot") {
        let name = robot.as_str().unwrap_or_default();
        if name != model.spec().name {
            return Err(bad(format!(
                "key `robot`: the estimates are of `{name}`, the description is `{}`; accepted: the estimates of this robot",
                model.spec().name
            )));
        }
    }
    let values = table
        .get("base_parameters")
        .and_then(|v| v.as_table())
        .ok_or_else(|| {
            bad("no [base_parameters] table; accepted: the file `identify --out` writes".into())
        })?;
    for key in values.keys() {
        if !model.names().contains(key) {
            return Err(bad(format!(
                "key `base_parameters.{key}` is not a base parameter of `{}`; accepted: {}",
                model.spec().name,
                model.names().join(", ")
            )));
        }
    }
    model
        .names()
        .iter()
        .map(|name| {
            let v = values
                .get(name)
                .ok_or_else(|| bad(format!("key `base_parameters.{name}` is missing; accepted: every base parameter of the robot")))?;
            let x = v
                .as_float()
                .or_else(|| v.as_integer().map(|i| i as f64))
                .ok_or_else(|| bad(format!("key `base_parameters.{name}`: `{v}` is not a number")))?;
            if x.is_finite() {
                Ok(x)
            } else {
                Err(bad(format!("key `base_parameters.{name}`: {x} is not finite; accepted: a finite number")))
            }
        })
        .collect()
}
