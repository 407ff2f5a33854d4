//! SVG plots of a validation: measured against predicted torque, one panel per joint, and
//! the residuals (measured minus predicted), one panel per joint.

use std::path::Path;

use plotters::prelude::*;

use super::identify::{Point, Validation};

/// One panel per joint, stacked; `series(j)` gives the joint's named lines.
fn panels(
    path: &Path,
    title: &str,
    dof: usize,
    series: impl Fn(usize) -> Vec<(String, Vec<(f64, f64)>)>,
) -> Result<(), String> {
    let root = SVGBackend::new(path, (900, 200 * dof as u32 + 40)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let root = root
        .titled(title, ("sans-serif", 20))
        .map_err(|e| e.to_string())?;
    for (j, area) in root.split_evenly((dof, 1)).iter().enumerate() {
        let lines = series(j);
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for (_, pts) in &lines {
            for &(x, y) in pts {
                (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
            }
        }
        if x0 > x1 {
            continue;
        }
        let pad = ((y1 - y0) * 0.08).max(1e-9);
        let mut chart = ChartBuilder::on(area)
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1.max(x0 + 1e-9), (y0 - pad)..(y1 + pad))
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc(format!("joint {}", j + 1))
            .draw()
            .map_err(|e| e.to_string())?;
        for (k, (name, pts)) in lines.into_iter().enumerate() {
            let color = Palette99::pick(k).to_rgba();
            chart
                .draw_series(LineSeries::new(pts, color.stroke_width(1)))
                .map_err(|e| e.to_string())?
                .label(name)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| e.to_string())
}

/// Writes `torques.svg` (measured and predicted) and `residuals.svg` into `folder`.
pub fn validation_plots(v: &Validation, dof: usize, folder: &Path) -> Result<(), String> {
    std::fs::create_dir_all(folder).map_err(|e| format!("{}: {e}", folder.display()))?;
    let line = |pick: &dyn Fn(&Point) -> f64| -> Vec<(f64, f64)> {
        v.points.iter().map(|p| (p.t, pick(p))).collect()
    };
    panels(
        &folder.join("torques.svg"),
        &format!("{}: measured and predicted torques", v.file),
        dof,
        |j| {
            vec![
                ("measured".into(), line(&|p| p.measured[j])),
                ("predicted".into(), line(&|p| p.predicted[j])),
            ]
        },
    )?;
    panels(
        &folder.join("residuals.svg"),
        &format!("{}: measured minus predicted torque", v.file),
        dof,
        |j| vec![("residual".into(), line(&|p| p.measured[j] - p.predicted[j]))],
    )
}
