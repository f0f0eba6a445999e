//! `convergence.svg`: on the left, the gap of the best T so far to the best T known for the
//! problem, against evaluations (median over problems, with the quartiles thinner); on the
//! right, the distribution of final gaps (share of problems within a gap, per method).
//!
//! T differs from problem to problem, so the traces are compared as relative gaps; a problem
//! counts in a method's median at an evaluation count only once that method has a feasible
//! point there (before that its gap is infinite, which the median handles as a value above all).

use crate::error::BenchError;
use crate::record::{RunRecord, TracePoint};
use crate::stats::quantile;
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;

/// Smallest gap drawn on the logarithmic axes: a gap of 1e-6 is a microsecond in a second,
/// below anything the planner resolves; smaller gaps (and exact zeros) are drawn at it.
pub const GAP_FLOOR: f64 = 1e-6;

/// Number of evaluation counts at which the traces are sampled.
const SAMPLES: usize = 60;

/// Width and height of the SVG, pixels.
const SIZE: (u32, u32) = (1200, 500);

fn palette(i: usize) -> RGBColor {
    const COLOURS: [RGBColor; 8] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
    ];
    COLOURS[i % COLOURS.len()]
}

/// Best T so far of a trace (sorted by evaluations) after `e` evaluations.
fn best_at(trace: &[&TracePoint], e: usize) -> Option<f64> {
    trace
        .iter()
        .take_while(|t| t.evaluations <= e)
        .map(|t| t.best_t_s)
        .fold(None, |a: Option<f64>, t| Some(a.map_or(t, |a| a.min(t))))
}

/// Draws the plot.
///
/// # Errors
/// [`BenchError::Plot`] when the file cannot be drawn.
pub fn draw_convergence(path: &Path, records: &[RunRecord], traces: &[TracePoint]) -> Result<(), BenchError> {
    let err = |e: &dyn std::fmt::Display| BenchError::Plot {
        path: path.display().to_string(),
        reason: e.to_string(),
    };
    let mut best = BTreeMap::<&str, f64>::new();
    for r in records.iter().filter(|r| r.success) {
        if let Some(t) = r.t_s {
            let b = best.entry(r.problem.as_str()).or_insert(t);
            *b = b.min(t);
        }
    }
    let mut methods: Vec<&str> = vec![];
    for r in records {
        if !methods.contains(&r.optimizer.as_str()) {
            methods.push(&r.optimizer);
        }
    }
    let mut by_run = BTreeMap::<(&str, &str), Vec<&TracePoint>>::new();
    for t in traces {
        by_run
            .entry((t.optimizer.as_str(), t.problem.as_str()))
            .or_default()
            .push(t);
    }
    for v in by_run.values_mut() {
        v.sort_by_key(|t| t.evaluations);
    }
    let max_eval = records.iter().map(|r| r.evaluations).max().unwrap_or(1).max(1);
    let gap_of = |t: Option<f64>, b: f64| match t {
        Some(t) => ((t - b) / b).max(GAP_FLOOR),
        None => f64::INFINITY,
    };

    let root = SVGBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let (left, right) = root.split_horizontally(SIZE.0 / 2);

    let mut chart = ChartBuilder::on(&left)
        .caption(
            "gap to best known T vs evaluations (median; quartiles thin)",
            ("sans-serif", 16),
        )
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0f64..max_eval as f64, (GAP_FLOOR..1.0f64).log_scale())
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc("evaluations")
        .y_desc("relative gap")
        .draw()
        .map_err(|e| err(&e))?;
    for (k, m) in methods.iter().enumerate() {
        let colour = palette(k);
        let mut lines: [Vec<(f64, f64)>; 3] = [vec![], vec![], vec![]];
        for s in 1..=SAMPLES {
            let e = max_eval * s / SAMPLES;
            let gaps: Vec<f64> = best
                .iter()
                .map(|(p, &b)| {
                    let trace = by_run.get(&(*m, *p)).map(Vec::as_slice).unwrap_or(&[]);
                    gap_of(best_at(trace, e), b)
                })
                .collect();
            for (line, q) in lines.iter_mut().zip([0.25, 0.5, 0.75]) {
                let g = quantile(&gaps, q);
                if g.is_finite() {
                    line.push((e as f64, g.min(1.0)));
                }
            }
        }
        let [q1, median, q3] = lines;
        for q in [q1, q3] {
            chart
                .draw_series(LineSeries::new(q, colour.mix(0.35).stroke_width(1)))
                .map_err(|e| err(&e))?;
        }
        chart
            .draw_series(LineSeries::new(median, colour.stroke_width(2)))
            .map_err(|e| err(&e))?
            .label(*m)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| err(&e))?;

    let mut cdf = ChartBuilder::on(&right)
        .caption(
            "final gap distribution (share of problems within gap)",
            ("sans-serif", 16),
        )
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d((GAP_FLOOR..1.0f64).log_scale(), 0f64..1.0)
        .map_err(|e| err(&e))?;
    cdf.configure_mesh()
        .x_desc("relative gap (failures never reach 1)")
        .y_desc("share of problems")
        .draw()
        .map_err(|e| err(&e))?;
    for (k, m) in methods.iter().enumerate() {
        let colour = palette(k);
        let mut gaps: Vec<f64> = records
            .iter()
            .filter(|r| r.optimizer == *m && best.contains_key(r.problem.as_str()))
            .map(|r| gap_of(r.t_s.filter(|_| r.success), best[r.problem.as_str()]))
            .collect();
        gaps.sort_by(|a, b| a.total_cmp(b));
        let n = gaps.len().max(1) as f64;
        let steps: Vec<(f64, f64)> = gaps
            .iter()
            .enumerate()
            .filter(|(_, g)| g.is_finite())
            .map(|(i, g)| (g.min(1.0), (i + 1) as f64 / n))
            .collect();
        cdf.draw_series(LineSeries::new(steps, colour.stroke_width(2)))
            .map_err(|e| err(&e))?
            .label(*m)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
    }
    cdf.configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}
