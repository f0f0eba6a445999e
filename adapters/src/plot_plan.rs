//! An SVG drawing of a plan (plotters, SVG backend): each vehicle's Dubins path with its start
//! and slot poses, the target formation through its slots, and the point of minimum separation;
//! below it, when the vehicles fly speed profiles, their speed over time
//! ([`crate::plot_speed`]).

use crate::error::AdapterError;
use plotters::prelude::*;
use reform_core::path::Path;
use reform_core::plan::Plan;
use reform_core::problem::Problem;
use reform_core::Pose;

/// Sampling step of the drawn paths, metres: a tenth of the paper's 150 m turning radius
/// keeps the arcs visibly smooth at the drawing's scale (a chord error below 2 cm per metre).
pub const DRAW_STEP_M: f64 = 5.0;

/// Width and height of the drawing, pixels.
pub const DRAWING_SIZE_PX: (u32, u32) = (900, 900);

/// Length of the heading arrows at the start and slot poses, as a fraction of the drawing's
/// span (visible, but short beside the paths).
const ARROW_FRACTION: f64 = 0.04;

fn plot_err<E: std::fmt::Display>(e: E) -> AdapterError {
    AdapterError::Plot(e.to_string())
}

fn arrow(p: &Pose, len: f64) -> Vec<(f64, f64)> {
    vec![
        (p.x, p.y),
        (p.x + len * p.heading.cos(), p.y + len * p.heading.sin()),
    ]
}

/// The SVG text of `plan` for `problem` (the problem names the vehicles' starts and the
/// formation; the plan holds the slots and the paths).
///
/// # Errors
/// [`AdapterError::Plot`] when plotters fails (non-finite coordinates).
pub fn plan_svg(plan: &Plan, problem: &Problem) -> Result<String, AdapterError> {
    let paths: Vec<Vec<(f64, f64)>> = plan
        .vehicles
        .iter()
        .map(|v| v.path.sample(DRAW_STEP_M).iter().map(|p| (p.x, p.y)).collect())
        .collect();
    let (mut x0, mut x1, mut y0, mut y1) =
        (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in paths.iter().flatten() {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !(x0.is_finite() && x1.is_finite() && y0.is_finite() && y1.is_finite()) {
        return Err(AdapterError::Plot("the plan has no finite path points".into()));
    }
    // Equal scales on both axes, with a margin.
    let span = (x1 - x0).max(y1 - y0).max(1.0) * 1.1;
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let (xr, yr) = (cx - span / 2.0..cx + span / 2.0, cy - span / 2.0..cy + span / 2.0);
    let arrow_len = ARROW_FRACTION * span;
    let mut buf = String::new();
    {
        // With speed profiles, the speed-over-time chart goes below the map.
        let profiles = crate::plot_speed::has_profiles(plan);
        let extra = if profiles {
            crate::plot_speed::SPEED_CHART_HEIGHT_PX
        } else {
            0
        };
        let full = SVGBackend::with_string(&mut buf, (DRAWING_SIZE_PX.0, DRAWING_SIZE_PX.1 + extra))
            .into_drawing_area();
        full.fill(&WHITE).map_err(plot_err)?;
        let (root, speed_area) = full.split_vertically(DRAWING_SIZE_PX.1);
        if profiles {
            crate::plot_speed::draw_speeds(&speed_area, plan)?;
        }
        let caption = format!(
            "T = {:.2} s, min separation {:.1} m{}",
            plan.formation_time_s,
            plan.min_separation_m(),
            if plan.success() { "" } else { " (infeasible)" }
        );
        let mut chart = ChartBuilder::on(&root)
            .caption(caption, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(35)
            .y_label_area_size(50)
            .build_cartesian_2d(xr, yr)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc("x east (m)")
            .y_desc("y north (m)")
            .draw()
            .map_err(plot_err)?;
        // The target formation: its slots joined in order (a polygon for closed formations).
        let mut slots: Vec<(usize, Pose)> = plan.vehicles.iter().map(|v| (v.slot, v.slot_pose)).collect();
        slots.sort_by_key(|s| s.0);
        if slots.len() > 1 {
            let mut ring: Vec<(f64, f64)> = slots.iter().map(|(_, p)| (p.x, p.y)).collect();
            ring.push(ring[0]);
            chart
                .draw_series(LineSeries::new(ring, BLACK.mix(0.3).stroke_width(1)))
                .map_err(plot_err)?
                .label("target formation")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.mix(0.3)));
        }
        for (k, (v, pts)) in plan.vehicles.iter().zip(&paths).enumerate() {
            let colour = Palette99::pick(k).to_rgba();
            chart
                .draw_series(LineSeries::new(pts.clone(), colour.stroke_width(2)))
                .map_err(plot_err)?
                .label(format!(
                    "{} {} rho {:.0} m",
                    v.id,
                    v.path.shape(),
                    v.path.min_radius_m()
                ))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
            let start = problem.vehicles.get(k).map_or(v.path.start(), |veh| veh.start);
            chart
                .draw_series(std::iter::once(Circle::new(
                    (start.x, start.y),
                    4,
                    colour.filled(),
                )))
                .map_err(plot_err)?;
            chart
                .draw_series(std::iter::once(PathElement::new(
                    arrow(&start, arrow_len),
                    colour.stroke_width(2),
                )))
                .map_err(plot_err)?;
            let slot = v.slot_pose;
            chart
                .draw_series(std::iter::once(TriangleMarker::new(
                    (slot.x, slot.y),
                    6,
                    colour.filled(),
                )))
                .map_err(plot_err)?;
            chart
                .draw_series(std::iter::once(PathElement::new(
                    arrow(&slot, arrow_len),
                    colour.stroke_width(2),
                )))
                .map_err(plot_err)?;
        }
        // The closest approach: both vehicles' positions at that time, joined.
        if let Some(s) = plan.min_separation {
            let a = plan.vehicles[s.pair[0]].pose_at_time(s.time_s);
            let b = plan.vehicles[s.pair[1]].pose_at_time(s.time_s);
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(a.x, a.y), (b.x, b.y)],
                    RED.stroke_width(2),
                )))
                .map_err(plot_err)?
                .label(format!(
                    "min separation {:.1} m at {:.1} s",
                    s.distance_m, s.time_s
                ))
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED.stroke_width(2)));
            chart
                .draw_series([a, b].map(|p| Cross::new((p.x, p.y), 6, RED.stroke_width(2))))
                .map_err(plot_err)?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(plot_err)?;
        root.present().map_err(plot_err)?;
    }
    Ok(buf)
}
