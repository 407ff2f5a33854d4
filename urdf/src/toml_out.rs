//! An imported spec as a TOML file: SI units, every number as Rust prints it (which reads back
//! to the same bits), each row commented with the URDF joint and links it comes from.

use std::fmt::Write as _;

use dh_model::{JointKind, Placement, inertia_entries};

use crate::Imported;

/// The TOML text of `imported`.
pub(crate) fn write(imported: &Imported) -> String {
    let spec = &imported.spec;
    let mut out = String::new();
    let source = if imported.source.is_empty() {
        "a URDF".to_string()
    } else {
        format!("`{}`", imported.source)
    };
    let _ = writeln!(
        out,
        "# Imported from {source} by dh-verify import: the serial chain from the root to the tip,\n\
         # SI units. The joint variables are the URDF's: same order, sign and zero."
    );
    for note in &imported.notes {
        let _ = writeln!(out, "# Note: {note}.");
    }
    let _ = writeln!(out, "name = {:?}", spec.name);
    let _ = writeln!(out, "convention = {:?}", spec.convention.as_str());
    let _ = writeln!(out, "gravity = {}", list(spec.gravity.as_slice()));
    placement(
        &mut out,
        "base",
        "frame 0, joint 1's frame at zero, in the URDF's root frame",
        &spec.base,
    );
    placement(
        &mut out,
        "tool",
        "the tip link's frame in the last link frame",
        &spec.tool,
    );
    for (i, (link, row)) in spec.links.iter().zip(&imported.rows).enumerate() {
        let _ = writeln!(
            out,
            "\n# Row {}: URDF joint `{}` ({}), carrying {}.\n# Its axis {}.",
            i + 1,
            row.joint,
            row.kind,
            if row.links.is_empty() {
                "no link".to_string()
            } else {
                row.links
                    .iter()
                    .map(|l| format!("`{l}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            },
            row.relation
        );
        let _ = writeln!(out, "[[link]]");
        let kind = match link.joint {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        };
        let _ = writeln!(out, "joint = {kind:?}");
        let _ = writeln!(out, "a = {:?}", link.a);
        let _ = writeln!(out, "alpha = {:?}", link.alpha);
        match link.joint {
            JointKind::Revolute => {
                let _ = writeln!(out, "d = {:?}", link.d);
            }
            JointKind::Prismatic => {
                let _ = writeln!(out, "theta = {:?}", link.theta);
            }
        }
        let _ = writeln!(out, "offset = {:?}", link.offset);
        let _ = writeln!(out, "mass = {:?}", link.mass);
        let _ = writeln!(out, "com = {}", list(link.com.as_slice()));
        let _ = writeln!(out, "inertia = {}", list(&inertia_entries(&link.inertia)));
        if let Some((lo, hi)) = link.limits {
            let _ = writeln!(out, "limits = {}", list(&[lo, hi]));
        }
        if link.lumped_inertia {
            let _ = writeln!(out, "lumped_inertia = true");
        }
        if link.viscous != 0.0 {
            let _ = writeln!(out, "viscous = {:?}", link.viscous);
        }
        if link.coulomb != [0.0, 0.0] {
            let _ = writeln!(out, "coulomb = {}", list(&link.coulomb));
        }
    }
    out
}

fn placement(out: &mut String, table: &str, what: &str, p: &Placement) {
    if p.is_identity() {
        return;
    }
    let _ = writeln!(out, "\n# {what}");
    let _ = writeln!(out, "[{table}]");
    let _ = writeln!(out, "xyz = {}", list(p.xyz.as_slice()));
    let _ = writeln!(out, "rpy = {}", list(p.rpy.as_slice()));
}

fn list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(", "))
}
