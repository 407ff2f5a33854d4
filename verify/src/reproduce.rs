//! The paper's experiments, reproduced: the FK example, IK tables for the line, a triangle and a
//! square (both elbow branches), the workspace under the servo limits (Fig. 5), and the joint
//! angles, velocities and torques along the line trace (Figs. 7, 10–12) with Table 1's
//! parameters. Written to a folder as a markdown report and SVG plots.

use std::fmt::Write as _;
use std::path::Path;

use dh_generated::{Paper2R, Paper2RPointMass};
use dh_model::Robot;
use dh_model::nalgebra::Vector2;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::audit::{self, Verdict};
use crate::paper::{self, R1, R2, SERVO_LIMITS_DEG};
use crate::trajectory::{Sample, line_trajectory};

/// Both inverse-kinematics branches of `(x, y)` (inch): `(θ1, θ2)` in degrees with
/// `θ2 >= 0` first, from eq. (5) and the MATLAB program's θ1 formula; `None` out of reach.
pub fn ik_branches(x: f64, y: f64) -> Option<[(f64, f64); 2]> {
    let c2 = (x * x + y * y - R1 * R1 - R2 * R2) / (2.0 * R1 * R2);
    if !(-1.0..=1.0).contains(&c2) {
        return None;
    }
    let branch = |t2: f64| {
        let t1 = y.atan2(x) - (R2 * t2.sin()).atan2(R1 + R2 * t2.cos());
        (t1.to_degrees(), t2.to_degrees())
    };
    let t2 = c2.acos();
    Some([branch(t2), branch(-t2)])
}

/// Whether a joint pair (degrees) is within the servo limits.
pub fn within_servo_limits((t1, t2): (f64, f64)) -> bool {
    let [(a, b), (c, d)] = SERVO_LIMITS_DEG;
    let eps = 1e-9;
    t1 >= a - eps && t1 <= b + eps && t2 >= c - eps && t2 <= d + eps
}

/// The corners of the triangle and the square traced here (inch). The paper gives no
/// coordinates; these lie inside the servo-limited workspace, near the line of the MATLAB
/// program.
pub const TRIANGLE: [(f64, f64); 3] = [(6.0, 7.0), (10.0, 7.0), (8.0, 10.5)];
/// The square's corners (inch).
pub const SQUARE: [(f64, f64); 4] = [(6.0, 7.0), (9.0, 7.0), (9.0, 10.0), (6.0, 10.0)];

/// Points along a closed polygon, `per_edge` per edge, as the MATLAB program samples a line.
pub fn polygon_points(corners: &[(f64, f64)], per_edge: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for k in 0..corners.len() {
        let (a, b) = (corners[k], corners[(k + 1) % corners.len()]);
        for i in 0..per_edge {
            let s = i as f64 / per_edge as f64;
            out.push((a.0 + s * (b.0 - a.0), a.1 + s * (b.1 - a.1)));
        }
    }
    out
}

/// The end-effector positions reachable within the servo limits (Fig. 5), inch, on a grid of
/// `n × n` joint pairs.
pub fn workspace(n: usize) -> Vec<(f64, f64)> {
    let [(a, b), (c, d)] = SERVO_LIMITS_DEG;
    let mut out = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            let t1 = (a + (b - a) * i as f64 / (n - 1) as f64).to_radians();
            let t2 = (c + (d - c) * j as f64 / (n - 1) as f64).to_radians();
            out.push(paper::eq3_4(R1, R2, t1, t2));
        }
    }
    out
}

type Series = (String, Vec<(f64, f64)>);

fn plot_lines(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<(), String> {
    let root = SVGBackend::new(path, (800, 480)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (_, pts) in series {
        for &(x, y) in pts {
            (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
        }
    }
    let pad = ((y1 - y0) * 0.08).max(1e-9);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .draw()
        .map_err(|e| e.to_string())?;
    for (k, (name, pts)) in series.iter().enumerate() {
        draw_labelled_line(&mut chart, name, pts.iter().copied(), Palette99::pick(k))?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}

/// One line series, two pixels wide, with its entry in the legend.
fn draw_labelled_line(
    chart: &mut ChartContext<'_, SVGBackend<'_>, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    name: &str,
    points: impl IntoIterator<Item = (f64, f64)>,
    color: PaletteColor<Palette99>,
) -> Result<(), String> {
    let color = color.to_rgba();
    chart
        .draw_series(LineSeries::new(points, color.stroke_width(2)))
        .map_err(|e| e.to_string())?
        .label(name)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
    Ok(())
}

fn plot_workspace(path: &Path, cloud: &[(f64, f64)], shapes: &[Series]) -> Result<(), String> {
    let root = SVGBackend::new(path, (640, 640)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let lim = R1 + R2 + 1.0;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Workspace under the servo limits (Fig. 5)",
            ("sans-serif", 20),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(-lim..lim, -2.0..lim)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("x (in)")
        .y_desc("y (in)")
        .draw()
        .map_err(|e| e.to_string())?;
    chart
        .draw_series(
            cloud
                .iter()
                .map(|&p| Circle::new(p, 1, RGBColor(150, 170, 220).filled())),
        )
        .map_err(|e| e.to_string())?;
    for (k, (name, pts)) in shapes.iter().enumerate() {
        let color = Palette99::pick(k + 1);
        let mut closed = pts.clone();
        if name != "line" {
            closed.push(pts[0]);
        }
        draw_labelled_line(&mut chart, name, closed, color)?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}

/// What `dh-verify paper` prints: one line per experiment and per finding.
#[derive(Debug, Default)]
pub struct Summary {
    /// Lines of the one-screen summary.
    pub lines: Vec<String>,
    /// How many audited claims fail.
    pub failing_claims: usize,
    /// How many claims were audited.
    pub claims: usize,
}

fn ik_table(md: &mut String, title: &str, points: &[(f64, f64)]) -> (usize, usize) {
    let _ = writeln!(md, "\n### {title}\n");
    let _ = writeln!(
        md,
        "| x (in) | y (in) | θ1, θ2 (elbow θ2 ≥ 0) | in servo limits | θ1, θ2 (elbow θ2 ≤ 0) | in servo limits |"
    );
    let _ = writeln!(md, "| --- | --- | --- | --- | --- | --- |");
    let (mut ok_pos, mut ok_neg) = (0, 0);
    for &(x, y) in points {
        match ik_branches(x, y) {
            Some([p, n]) => {
                let (a, b) = (within_servo_limits(p), within_servo_limits(n));
                ok_pos += usize::from(a);
                ok_neg += usize::from(b);
                let yes = |v: bool| if v { "yes" } else { "no" };
                let _ = writeln!(
                    md,
                    "| {x:.3} | {y:.3} | {:.4}°, {:.4}° | {} | {:.4}°, {:.4}° | {} |",
                    p.0,
                    p.1,
                    yes(a),
                    n.0,
                    n.1,
                    yes(b)
                );
            }
            None => {
                let _ = writeln!(
                    md,
                    "| {x:.3} | {y:.3} | out of reach | - | out of reach | - |"
                );
            }
        }
    }
    (ok_pos, ok_neg)
}

/// Writes the reproduction and the audit to `dir` (report.md and SVG plots).
pub fn write_report(dir: &Path) -> Result<Summary, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut md = String::new();
    let mut summary = Summary::default();
    let _ = writeln!(md, "# The paper, reproduced and audited\n");
    let _ = writeln!(
        md,
        "Biswal, Samnam and Mohanty (2020), \"Kinematic and dynamic analysis of a 2DOF serial manipulator by using MATLAB\". \
         Generated by `dh-verify paper`; every number below comes from the generated models of `paper-2r-point-mass` and `paper-2r`.\n"
    );

    // Experiment 1.
    let (x, y) = paper::eq3_4(R1, R2, 25f64.to_radians(), 45f64.to_radians());
    let fk =
        Paper2RPointMass.forward_kinematics(&Vector2::new(25f64.to_radians(), 45f64.to_radians()));
    let _ = writeln!(md, "## Experiment 1: forward kinematics\n");
    let _ = writeln!(
        md,
        "r1 = 8 in, r2 = 6.9 in, θ1 = 25°, θ2 = 45°: eq. (3)-(4) give X = {x:.4} in, Y = {y:.4} in; the generated FK gives ({:.4}, {:.4}) in.\n",
        fk[(0, 3)] / 0.0254,
        fk[(1, 3)] / 0.0254
    );
    summary.lines.push(format!(
        "FK example (25°, 45°): X = {x:.4} in, Y = {y:.4} in"
    ));

    // Experiment 2: IK tables.
    let _ = writeln!(md, "## Experiment 2: inverse kinematics\n");
    let _ = writeln!(
        md,
        "Both elbow branches of every point; the servo limits are 0 ≤ θ1 ≤ 90°, 0 ≤ θ2 ≤ 180°. The triangle and the square are this report's choice (the paper gives no coordinates): \
         triangle {TRIANGLE:?}, square {SQUARE:?} (inch), three points per edge."
    );
    let line = paper::line_points();
    let (lp, _) = ik_table(&mut md, "The line of the MATLAB program", &line);
    let tri = polygon_points(&TRIANGLE, 3);
    let (tp, _) = ik_table(&mut md, "A triangle", &tri);
    let sq = polygon_points(&SQUARE, 3);
    let (sp, _) = ik_table(&mut md, "A square", &sq);
    summary.lines.push(format!(
        "IK: line {lp}/{}, triangle {tp}/{}, square {sp}/{} points within the servo limits (elbow θ2 ≥ 0)",
        line.len(),
        tri.len(),
        sq.len()
    ));

    // Fig. 5.
    let cloud = workspace(60);
    plot_workspace(
        &dir.join("workspace.svg"),
        &cloud,
        &[
            ("line".into(), line.clone()),
            ("triangle".into(), TRIANGLE.to_vec()),
            ("square".into(), SQUARE.to_vec()),
        ],
    )?;
    let _ = writeln!(
        md,
        "\n## The workspace (Fig. 5)\n\n![workspace](workspace.svg)\n"
    );

    // Figs. 7, 10-12.
    let trace = line_trajectory(150);
    let deg = |v: f64| v.to_degrees();
    let series = |f: &dyn Fn(&Sample) -> [f64; 2], names: [&str; 2]| -> Vec<Series> {
        (0..2)
            .map(|j| {
                (
                    names[j].to_string(),
                    trace.iter().map(|s| (s.t, f(s)[j])).collect(),
                )
            })
            .collect()
    };
    plot_lines(
        &dir.join("line_angles.svg"),
        "Joint angles along the line (Figs. 7, 10)",
        "t (s)",
        "angle (deg)",
        &series(&|s| [deg(s.q[0]), deg(s.q[1])], ["θ1", "θ2"]),
    )?;
    plot_lines(
        &dir.join("line_velocities.svg"),
        "Joint velocities along the line (Fig. 11)",
        "t (s)",
        "velocity (deg/s)",
        &series(&|s| [deg(s.qd[0]), deg(s.qd[1])], ["θ̇1", "θ̇2"]),
    )?;
    let torque = |s: &Sample| {
        let t = Paper2R.inverse_dynamics(
            &Vector2::from(s.q),
            &Vector2::from(s.qd),
            &Vector2::from(s.qdd),
        );
        [t[0], t[1]]
    };
    let torques = series(&torque, ["τ1", "τ2"]);
    plot_lines(
        &dir.join("line_torques.svg"),
        "Joint torques along the line, Table 1 (Fig. 12)",
        "t (s)",
        "torque (N·m)",
        &torques,
    )?;
    let peak = |j: usize| torques[j].1.iter().fold(0.0_f64, |m, p| m.max(p.1.abs()));
    let _ = writeln!(
        md,
        "## The line trace (Figs. 7, 10-12)\n\n\
         The Arduino program holds each of the ten points for 1.5 s. Here each step is a smooth rest-to-rest move (quintic in time) taking the whole 1.5 s, from point 1 to point 10, \
         on the positive elbow branch; torques from the generated `paper-2r` model (Table 1, gravity along -y).\n\n\
         ![angles](line_angles.svg)\n\n![velocities](line_velocities.svg)\n\n![torques](line_torques.svg)\n\n\
         Peak torques: joint 1 {:.4} N·m, joint 2 {:.4} N·m (Fig. 12 claims 105 N·m and 60 N·m).\n",
        peak(0),
        peak(1)
    );
    summary.lines.push(format!(
        "line trace: peak torques {:.4} N·m, {:.4} N·m (Fig. 12 claims 105, 60)",
        peak(0),
        peak(1)
    ));

    // The audit.
    let _ = writeln!(
        md,
        "## The audit\n\n| claim | verdict | evidence |\n| --- | --- | --- |"
    );
    for f in audit::audit() {
        summary.claims += 1;
        let v = match f.verdict {
            Verdict::Holds => "holds",
            Verdict::Fails => {
                summary.failing_claims += 1;
                "fails"
            }
        };
        let _ = writeln!(
            md,
            "| {} | {v} | {} |",
            f.claim,
            f.evidence.replace('|', "\\|")
        );
        summary.lines.push(format!("{v:>5}  {}", f.claim));
    }
    std::fs::write(dir.join("report.md"), md).map_err(|e| format!("{}: {e}", dir.display()))?;
    Ok(summary)
}
