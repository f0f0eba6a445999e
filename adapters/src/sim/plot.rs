//! The SVG of a run (plotters, SVG backend): planned against flown paths (top), the
//! cross-track error of every vehicle over time (middle) and the closest-pair distance over
//! time against `d_min` (bottom).

use super::report::SimReport;
use super::trace::Trace;
use crate::error::AdapterError;
use plotters::prelude::*;
use reform_core::path::Path;
use reform_core::plan::Plan;

/// Width of the figure, pixels.
const WIDTH_PX: u32 = 900;
/// Height of the figure, pixels (three panels).
const HEIGHT_PX: u32 = 1500;
/// Sampling step of the planned paths in the plot, metres: a tenth of the paper's 150 m
/// radius of curvature per sample keeps arcs smooth at this size.
const PATH_SAMPLE_M: f64 = 5.0;
/// At most this many samples per time-series line: enough for 900 pixels, and it keeps the
/// SVG small for long runs.
const MAX_SERIES_POINTS: usize = 3000;

fn plot_err<E: std::fmt::Display>(e: E) -> AdapterError {
    AdapterError::Plot(e.to_string())
}

/// Every `k`-th index so that a series has at most [`MAX_SERIES_POINTS`] points.
fn stride(n: usize) -> usize {
    n.div_ceil(MAX_SERIES_POINTS).max(1)
}

/// Range `[lo, hi]` of `values` widened by `pad` on each side (and to a non-empty span).
fn range(values: impl Iterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if lo > hi {
        return (-1.0, 1.0);
    }
    let span = (hi - lo).max(1.0);
    (lo - pad * span, hi + pad * span)
}

/// Draws the SVG of a run of `plan` and returns it as text.
///
/// # Errors
/// [`AdapterError::Plot`] when drawing fails.
pub fn svg(plan: &Plan, trace: &Trace, report: &SimReport) -> Result<String, AdapterError> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (WIDTH_PX, HEIGHT_PX)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let (top, rest) = root.split_vertically(HEIGHT_PX * 3 / 5);
        let (middle, bottom) = rest.split_vertically(HEIGHT_PX / 5);
        let planned: Vec<Vec<(f64, f64)>> = plan
            .vehicles
            .iter()
            .enumerate()
            .map(|(i, v)| {
                if plan.wind().is_calm() {
                    v.path.sample(PATH_SAMPLE_M).iter().map(|p| (p.x, p.y)).collect()
                } else {
                    // A plan made for a wind: its ground track (docs/model.md (23)), sampled in
                    // time at the spacing of the path samples at the plan's speed.
                    let t_end = plan.formation_time_s;
                    let n = ((v.length_m() / PATH_SAMPLE_M).ceil() as usize).clamp(1, 100_000);
                    (0..=n)
                        .filter_map(|k| plan.ground_pose_at_time(i, t_end * k as f64 / n as f64))
                        .map(|p| (p.x, p.y))
                        .collect()
                }
            })
            .collect();
        let xs = planned
            .iter()
            .flatten()
            .map(|p| p.0)
            .chain(trace.vehicles.iter().flat_map(|v| v.x_m.iter().copied()));
        let ys = planned
            .iter()
            .flatten()
            .map(|p| p.1)
            .chain(trace.vehicles.iter().flat_map(|v| v.y_m.iter().copied()));
        let (x0, x1) = range(xs, 0.05);
        let (y0, y1) = range(ys, 0.05);
        // Equal scales on both axes: widen the narrower range.
        let (w, h) = (f64::from(WIDTH_PX - 90), f64::from(HEIGHT_PX * 3 / 5 - 90));
        let scale = ((x1 - x0) / w).max((y1 - y0) / h);
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let (x0, x1) = (cx - 0.5 * scale * w, cx + 0.5 * scale * w);
        let (y0, y1) = (cy - 0.5 * scale * h, cy + 0.5 * scale * h);
        let mut chart = ChartBuilder::on(&top)
            .caption("planned (grey) and flown paths", ("sans-serif", 20))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(55)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc("east, m")
            .y_desc("north, m")
            .draw()
            .map_err(plot_err)?;
        for p in &planned {
            chart
                .draw_series(LineSeries::new(
                    p.iter().copied(),
                    RGBColor(160, 160, 160).stroke_width(3),
                ))
                .map_err(plot_err)?;
        }
        for (k, v) in trace.vehicles.iter().enumerate() {
            let colour = Palette99::pick(k).to_rgba();
            let step = stride(v.x_m.len());
            chart
                .draw_series(LineSeries::new(
                    v.x_m.iter().zip(&v.y_m).step_by(step).map(|(&x, &y)| (x, y)),
                    colour.stroke_width(1),
                ))
                .map_err(plot_err)?
                .label(v.id.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
            if let (Some(&x), Some(&y)) = (v.x_m.first(), v.y_m.first()) {
                chart
                    .draw_series(std::iter::once(Circle::new((x, y), 4, colour.filled())))
                    .map_err(plot_err)?;
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(plot_err)?;

        let t_end = trace.time_s.last().copied().unwrap_or(1.0).max(1e-9);
        let (e0, e1) = range(
            trace
                .vehicles
                .iter()
                .flat_map(|v| v.cross_track_m.iter().copied()),
            0.05,
        );
        let mut chart = ChartBuilder::on(&middle)
            .caption(
                format!(
                    "cross-track error (max {:.2} m after capture)",
                    report.max_cross_track_m
                ),
                ("sans-serif", 18),
            )
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(55)
            .build_cartesian_2d(0.0..t_end, e0..e1)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc("time, s")
            .y_desc("cross-track, m")
            .draw()
            .map_err(plot_err)?;
        for (k, v) in trace.vehicles.iter().enumerate() {
            let colour = Palette99::pick(k).to_rgba();
            let step = stride(v.cross_track_m.len());
            chart
                .draw_series(LineSeries::new(
                    trace
                        .time_s
                        .iter()
                        .zip(&v.cross_track_m)
                        .step_by(step)
                        .map(|(&t, &e)| (t, e)),
                    colour,
                ))
                .map_err(plot_err)?;
        }

        let d_min = report.thresholds.d_min_m;
        let (_, s1) = range(trace.min_separation_m.iter().copied().chain([d_min]), 0.05);
        let mut chart = ChartBuilder::on(&bottom)
            .caption(
                match report.min_separation_m {
                    Some(d) => format!("closest pair distance (min {d:.1} m; d_min {d_min} m dashed)"),
                    None => "closest pair distance (single vehicle)".to_string(),
                },
                ("sans-serif", 18),
            )
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(55)
            .build_cartesian_2d(0.0..t_end, 0.0..s1)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc("time, s")
            .y_desc("separation, m")
            .draw()
            .map_err(plot_err)?;
        let step = stride(trace.min_separation_m.len());
        chart
            .draw_series(LineSeries::new(
                trace
                    .time_s
                    .iter()
                    .zip(&trace.min_separation_m)
                    .step_by(step)
                    .map(|(&t, &d)| (t, d)),
                BLUE,
            ))
            .map_err(plot_err)?;
        chart
            .draw_series(DashedLineSeries::new(
                [(0.0, d_min), (t_end, d_min)],
                8,
                6,
                RED.stroke_width(2),
            ))
            .map_err(plot_err)?;
        root.present().map_err(plot_err)?;
    }
    Ok(out)
}
