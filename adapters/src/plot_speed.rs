//! The speed-over-time chart of a plan flown along speed profiles: one line per
//! vehicle from its current speed to the formation speed, drawn below the map by
//! [`crate::plot_plan::plan_svg`].

use crate::error::AdapterError;
use plotters::coord::Shift;
use plotters::prelude::*;
use reform_core::plan::Plan;

/// Height of the speed chart below the map, pixels.
pub const SPEED_CHART_HEIGHT_PX: u32 = 350;

/// Margin above and below the speed range of the chart, m/s: half a metre per second keeps the
/// lines off the frame without flattening a change of one or two m/s.
const SPEED_MARGIN_MPS: f64 = 0.5;

fn plot_err<E: std::fmt::Display>(e: E) -> AdapterError {
    AdapterError::Plot(e.to_string())
}

/// Whether any vehicle of `plan` has a speed profile.
pub fn has_profiles(plan: &Plan) -> bool {
    plan.vehicles.iter().any(|v| v.profile.is_some())
}

/// Draws the speed of every vehicle over time on `area` (the acceleration is constant between
/// the profile's nodes, so the speed is linear in time between them and the lines are exact).
///
/// # Errors
/// [`AdapterError::Plot`] when plotters fails or no profile has finite numbers.
pub fn draw_speeds<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    plan: &Plan,
) -> Result<(), AdapterError> {
    let profiles: Vec<(&str, &reform_core::speed_profile::SpeedProfile)> = plan
        .vehicles
        .iter()
        .filter_map(|v| v.profile.as_ref().map(|p| (v.id.as_str(), p)))
        .collect();
    let t_max = profiles
        .iter()
        .map(|(_, p)| p.arrival_time_s())
        .fold(0.0, f64::max);
    let v_lo = profiles
        .iter()
        .flat_map(|(_, p)| p.speed_mps.iter().copied())
        .fold(f64::INFINITY, f64::min);
    let v_hi = profiles
        .iter()
        .flat_map(|(_, p)| p.speed_mps.iter().copied())
        .fold(f64::NEG_INFINITY, f64::max);
    if !(t_max > 0.0 && v_lo.is_finite() && v_hi.is_finite()) {
        return Err(AdapterError::Plot("no speed profile with finite numbers".into()));
    }
    let mut chart = ChartBuilder::on(area)
        .caption("speed over time", ("sans-serif", 18))
        .margin(15)
        .x_label_area_size(35)
        .y_label_area_size(50)
        .build_cartesian_2d(0.0..t_max, (v_lo - SPEED_MARGIN_MPS)..(v_hi + SPEED_MARGIN_MPS))
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc("speed (m/s)")
        .draw()
        .map_err(plot_err)?;
    for (k, v) in plan.vehicles.iter().enumerate() {
        let Some(p) = &v.profile else { continue };
        let colour = Palette99::pick(k).to_rgba();
        let pts: Vec<(f64, f64)> = p
            .time_s
            .iter()
            .copied()
            .zip(p.speed_mps.iter().copied())
            .collect();
        chart
            .draw_series(LineSeries::new(pts, colour.stroke_width(2)))
            .map_err(plot_err)?
            .label(format!("{} speed", v.id))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::LowerRight)
        .draw()
        .map_err(plot_err)?;
    Ok(())
}
